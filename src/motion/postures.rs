//! Posture angles from landmark trajectories (motion files): the humerus Euler angles
//! (dissertation eq 3.1's (3, −2, 1) sequence in the sternum frame), elbow flexion and torso
//! lean and twist of every frame, so that a file drives the same geometry model as a synthesized reach.
//!
//! In: a [`Motion`] with HHC, EJC and WJC (and, for the sternum frame, IJ or SCJ, C7 and
//! L5S1). Out: one [`Posture`] per frame, or the [`MotionError`] naming the landmark or frame.

use crate::math::{Euler321, Rot, Vec3};
use crate::model::geometry::{torso_angles, Posture};
use crate::motion::joint_centres::sternum_frame;
use crate::motion::{Motion, MotionError};

/// Posture angles from landmark trajectories (files): humerus from HHC, EJC, WJC in the sternum
/// frame (SCJ or IJ, C7, L5S1; the lab axes when they are missing), elbow flexion from the
/// humerus and forearm axes, torso lean and twist from the sternum frame. Forearm rotation is not
/// measured by these landmarks and is 0.
pub fn postures_from_landmarks(motion: &Motion) -> Result<Vec<Posture>, MotionError> {
    let get = |n: &str| motion.landmarks.get(n);
    let need = |n: &str| {
        get(n).ok_or_else(|| MotionError::MissingLandmark {
            file: motion.source.clone(),
            landmark: n.to_string(),
            looked_for: format!("{n:?}"),
        })
    };
    let (hhc, ejc, wjc) = (need("HHC")?, need("EJC")?, need("WJC")?);
    // The sternum frame's directions need a midline point: IJ first (SCJ is the right joint).
    let origin = get("IJ").or_else(|| get("SCJ"));
    let (c7, l5) = (get("C7"), get("L5S1"));
    let mut out = Vec::with_capacity(motion.len());
    let mut prev_z: Option<Vec3> = None;
    let mut prev_alpha = 0.0;
    for i in 0..motion.len() {
        let sternum = match (origin, c7) {
            (Some(o), Some(c)) => {
                sternum_frame(&o[i], &c[i], l5.map(|l| &l[i])).unwrap_or_else(Rot::identity)
            }
            _ => Rot::identity(),
        };
        let xh = (ejc[i] - hhc[i]).try_normalize(1e-9);
        let xf = (wjc[i] - ejc[i]).try_normalize(1e-9);
        let (Some(xh), Some(xf)) = (xh, xf) else {
            return Err(MotionError::Invalid {
                file: motion.source.clone(),
                message: format!(
                    "frame {}: HHC, EJC and WJC coincide; the arm axes are undefined",
                    i + 1
                ),
            });
        };
        let c = xh.cross(&xf);
        let z = if c.norm() > 0.05 {
            c.normalize()
        } else {
            // Nearly straight elbow: keep the previous flexion axis (or the lateral lab axis).
            let p = prev_z.unwrap_or_else(|| sternum.column(0).into_owned());
            (p - xh * p.dot(&xh))
                .try_normalize(1e-9)
                .unwrap_or_else(|| xh.cross(&Vec3::y()).normalize())
        };
        prev_z = Some(z);
        let y = z.cross(&xh);
        let hum = Euler321::from_rot_near(
            &(sternum.transpose() * Rot::from_columns(&[xh, y, z])),
            prev_alpha,
        );
        prev_alpha = hum.alpha;
        let elbow = xh.dot(&xf).clamp(-1.0, 1.0).acos();
        // The whole thorax orientation: a subject facing any way in the lab (or turning)
        // poses the model the same way relative to gravity and to the markers.
        let (lean, azimuth, twist) = torso_angles(&sternum);
        out.push(Posture {
            humerus: hum,
            elbow_flexion: elbow,
            forearm_rotation: 0.0,
            torso_flexion: lean,
            torso_azimuth: azimuth,
            torso_twist: twist,
        });
    }
    Ok(out)
}
