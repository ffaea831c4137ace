//! The four elements with no open model data (omohyoid, sternocleidomastoid, sternohyoid,
//! subclavius; docs/model.md §10: "place them by anatomy on the reference bones and take PCSA from a
//! cited table; mark them as estimated").
//!
//! In: the element number, the [`Frames`], the clavicle and scapula meshes, IJ. Out: the path,
//! the force [N] and a provenance line.

use super::frames::Frames;
use super::round::r3;
use crate::math::Vec3;
use crate::model::asset::{Attachment, Bone};

/// Mortensen, Vasavada & Merryweather (2018) PLOS ONE 13(6):e0199912, head–neck model with
/// hyoid muscles: maximum isometric forces per side [N] and hyoid/mastoid positions relative to
/// the jugular notch [m] (x right, y anterior, z up), read from its OpenSim model file.
const MORTENSEN_CLEIDO_SCM_N: f64 = 93.0825 + 93.0825;
const MORTENSEN_STERNOHYOID_N: f64 = 54.81;
const MORTENSEN_OMOHYOID_N: f64 = 70.875;
const MORTENSEN_MASTOID_FROM_IJ: [f64; 3] = [0.064, -0.037, 0.165];
const MORTENSEN_HYOID_STERNOHYOID_FROM_IJ: [f64; 3] = [0.006, 0.018, 0.086];
const MORTENSEN_HYOID_OMOHYOID_FROM_IJ: [f64; 3] = [0.013, 0.013, 0.095];
/// Subclavius: no open force or PCSA was found. **Estimate** (marked as such in the asset):
/// the size of the omohyoid.
const SUBCLAVIUS_ESTIMATE_N: f64 = 70.0;

/// Path, force [N] and provenance of estimated element `number` (4, 13, 14 or 15); `None` for
/// any other number or when a mesh has no vertex where one is looked for.
pub(super) fn estimated_element(
    number: usize,
    frames: &Frames,
    clav_mesh: &[Vec3],
    scap_mesh: &[Vec3],
    ij_in_thorax: &Vec3,
    ac_in_clavicle: &Vec3,
) -> Option<(Vec<Attachment>, f64, String)> {
    let sc_in_clavicle = &frames.sc_in_clavicle;
    // A point on the clavicle surface at fraction f from SC to AC: the mesh vertex nearest that
    // station that is most superior (+1), inferior (−1) along DAS y, or most posterior (DAS +z).
    let clav_station = |f: f64, pick: &str| -> Option<Vec3> {
        let x = sc_in_clavicle.x + f * (ac_in_clavicle.x - sc_in_clavicle.x);
        let near = clav_mesh.iter().filter(|v| (v.x - x).abs() < 0.006);
        let v = match pick {
            "superior" => near.max_by(|a, b| a.y.total_cmp(&b.y)),
            "inferior" => near.min_by(|a, b| a.y.total_cmp(&b.y)),
            _ => near.max_by(|a, b| a.z.total_cmp(&b.z)),
        }?;
        Some(frames.clavicle_point(v))
    };
    let th = |p: [f64; 3]| Attachment {
        bone: Bone::Thorax,
        point: r3(&(ij_in_thorax + Vec3::from(p))),
    };
    let cl = |p: Vec3| Attachment {
        bone: Bone::Clavicle,
        point: r3(&p),
    };
    let src = "Mortensen et al. (2018) head-neck model, maximum isometric force";
    Some(match number {
        4 => {
            // Omohyoid, inferior belly: superior border of the scapula next to the suprascapular
            // notch (highest mesh vertex within 3 cm medial of the coracoid) → hyoid.
            let cor = scap_mesh.iter().min_by(|a, b| a.z.total_cmp(&b.z))?;
            let notch = scap_mesh
                .iter()
                .filter(|v| v.x < cor.x && v.x > cor.x - 0.03)
                .max_by(|a, b| a.y.total_cmp(&b.y))?;
            (
                vec![
                    th(MORTENSEN_HYOID_OMOHYOID_FROM_IJ),
                    Attachment {
                        bone: Bone::Scapula,
                        point: r3(&frames.scapula_point(notch)),
                    },
                ],
                MORTENSEN_OMOHYOID_N,
                format!("estimated by anatomy (superior border of the scapula → hyoid); force: {src} (omohyoid)"),
            )
        }
        13 => (
            // Clavicular head(s): superior surface of the medial third → mastoid process.
            vec![th(MORTENSEN_MASTOID_FROM_IJ), cl(clav_station(0.2, "superior")?)],
            MORTENSEN_CLEIDO_SCM_N,
            format!("estimated by anatomy (medial third of the clavicle → mastoid); force: {src} (cleido-mastoid + cleido-occipital)"),
        ),
        14 => (
            // Posterior surface of the medial end of the clavicle → hyoid.
            vec![th(MORTENSEN_HYOID_STERNOHYOID_FROM_IJ), cl(clav_station(0.05, "posterior")?)],
            MORTENSEN_STERNOHYOID_N,
            format!("estimated by anatomy (medial clavicle, posterior → hyoid); force: {src} (sternohyoid)"),
        ),
        15 => (
            // First rib at its costochondral junction → subclavian groove (inferior middle third).
            vec![th([0.045, 0.005, -0.035]), cl(clav_station(0.5, "inferior")?)],
            SUBCLAVIUS_ESTIMATE_N,
            "estimated by anatomy (first rib → inferior middle third of the clavicle); force estimated (no open source found)".into(),
        ),
        _ => return None,
    })
}
