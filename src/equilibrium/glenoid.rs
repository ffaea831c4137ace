//! The glenoid frame and the GH stability cone (docs/model.md §5.4, dissertation eqs 3.16–3.17).
//!
//! In: the [`Model`] (its glenoid normal) and a frame's scapula pose, the stability multiplier
//! ϑ. Out: a [`GlenoidFrame`]: the compression direction n_g, the superior and anterior shear
//! directions, and the eight stability directions S_j = n_g + ϑ r_j d_j, d_j at compass angle
//! 45°·(j − 1) in the glenoid plane (0° superior, towards the acromion, away from the inferior
//! angle; 90° anterior; 180° inferior; 270° posterior), r_j the Lippitt & Matsen (1993) ratios.

use super::layout::N_STABILITY;
use crate::math::Vec3;
use crate::model::asset::Bone;
use crate::model::geometry::{GeometryFrame, Model};

/// Dislocation shear/compression ratios r_j at 0°, 45°, …, 315° (Lippitt & Matsen 1993, as
/// given in the dissertation; docs/model.md §5.4). **Source: dissertation.**
pub const STABILITY_RATIOS: [f64; N_STABILITY] = [0.51, 0.33, 0.29, 0.40, 0.56, 0.43, 0.30, 0.35];

/// The glenoid frame in the lab (docs/model.md §5.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlenoidFrame {
    /// Unit compression direction n_g, into the fossa.
    pub compression: Vec3,
    /// Unit superior shear direction (0°), in the glenoid plane.
    pub superior: Vec3,
    /// Unit anterior shear direction (90°), in the glenoid plane.
    pub anterior: Vec3,
    /// The eight stability directions S_j = n_g + ϑ r_j d_j (lab, not unit).
    pub directions: [Vec3; N_STABILITY],
}

/// The eight stability directions S_j = n_g + ϑ r_j d_j (docs/model.md §5.4, dissertation eqs
/// 3.16–3.17), d_j at compass angle 45°·(j − 1) from `superior` towards `anterior`.
pub fn stability_directions(
    compression: Vec3,
    superior: Vec3,
    anterior: Vec3,
    theta: f64,
) -> [Vec3; N_STABILITY] {
    let mut s = [Vec3::zeros(); N_STABILITY];
    for (j, sj) in s.iter_mut().enumerate() {
        let a = (45.0 * j as f64).to_radians();
        let d = superior * a.cos() + anterior * a.sin();
        *sj = compression + d * (theta * STABILITY_RATIOS[j]);
    }
    s
}

/// The glenoid frame and the eight stability directions S_j with ϑ = `theta` applied.
pub fn glenoid_frame(model: &Model, frame: &GeometryFrame, theta: f64) -> GlenoidFrame {
    let scap = frame.poses.get(Bone::Scapula);
    let n_g = (scap.rot * Vec3::from(model.asset.glenoid_normal)).normalize();
    // Superior: away from the inferior angle (scapula −x), in the glenoid plane.
    let up = -scap.rot.column(0).into_owned();
    let sup = (up - n_g * up.dot(&n_g)).normalize();
    let z_s = scap.rot.column(2).into_owned(); // anterior
    let mut ant = n_g.cross(&sup);
    if ant.dot(&z_s) < 0.0 {
        ant = -ant;
    }
    GlenoidFrame {
        compression: n_g,
        superior: sup,
        anterior: ant,
        directions: stability_directions(n_g, sup, ant, theta),
    }
}

impl GlenoidFrame {
    /// The same frame with the stability directions for another ϑ.
    pub fn with_multiplier(&self, theta: f64) -> GlenoidFrame {
        GlenoidFrame {
            directions: stability_directions(self.compression, self.superior, self.anterior, theta),
            ..*self
        }
    }
}
