//! The documented limits of reach synthesis (docs/model.md §2.3): joint ranges, the comfortable
//! elbow minimum, the torso lean limits and the elbow-swivel parameters.
//!
//! In: nothing. Out: constants \[deg\] and [`within_ranges`], the check every synthesized
//! posture passes.

use crate::math::Vec3;
use crate::model::asset::Bone;
use crate::model::geometry::{BonePoses, Posture};

/// Comfortable minimum elbow flexion at the hold \[deg\]. The torso leans only as far as it must
/// to keep the hold's elbow flexion at or above it (up to [`MAX_TORSO_LEAN_DEG`]); only beyond
/// that (the last few per cent of the maximum reach) does the elbow open further. Source:
/// Sardelli, Tashjian & MacWilliams (2011), J Bone Joint Surg Am 93(5):471–477: functional tasks
/// needed a minimum of 23° ± 6° flexion, positional tasks 27° ± 7°; Morrey et al. (1981), J Bone
/// Joint Surg Am 63(6):872–877: most daily activities use 30–130°.
pub const COMFORT_ELBOW_MIN_DEG: f64 = 25.0;
/// Elbow flexion range \[deg\]: 0 (no hyperextension) to 150 (AAOS, as tabulated in Norkin &
/// White, *Measurement of Joint Motion*, Table A.1).
pub const ELBOW_RANGE_DEG: (f64, f64) = (0.0, 150.0);
/// Humeral axial rotation range \[deg\] ([`axial_rotation`], positive = external): medial
/// (internal) 70°, lateral (external) 90° (AAOS, Norkin & White Table A.1).
pub const AXIAL_ROTATION_RANGE_DEG: (f64, f64) = (-70.0, 90.0);
/// Largest torso lean towards a target \[deg\] (within the 74.7° ± 5.7° trunk flexion with the
/// pelvis stabilised of Patel & Parmar 2022; RULA scores ≥ 60° as its worst trunk class).
pub const MAX_TORSO_LEAN_DEG: f64 = 45.0;
/// Largest torso twist towards a target behind the frontal plane \[deg\] (D58; within the
/// 41.9° ± 3.4° seated trunk rotation to the right, 41.7° ± 3.4° to the left, of Patel &
/// Parmar 2022, goniometry of 137 adults).
pub const MAX_TORSO_TWIST_DEG: f64 = 40.0;
/// Elevation of a target from the seat-pan centre \[deg\] up to which the torso twists in full
/// towards a target behind the frontal plane; above it the twist fades to none straight
/// overhead (D59, [`crate::motion::reach::lean::torso_twist`]).
pub const TWIST_FULL_ELEVATION_DEG: f64 = 65.0;
/// Largest torso lean away from a target that is too close to fold the arm to \[deg\].
pub const MAX_TORSO_LEAN_AWAY_DEG: f64 = 30.0;
/// Inverse-kinematics tolerance on the grip position \[m\].
pub const IK_TOLERANCE_M: f64 = 1e-6;

/// Whether `p` lies inside the joint ranges reach synthesis keeps to (elbow, humeral axial
/// rotation, torso lean and twist); a small tolerance \[deg\] absorbs rounding.
pub fn within_ranges(p: &Posture) -> Result<(), (&'static str, f64)> {
    let tol = 1e-6;
    let checks = [
        ("elbow", p.elbow_flexion.to_degrees(), ELBOW_RANGE_DEG),
        (
            "rotation",
            axial_rotation(p).to_degrees(),
            AXIAL_ROTATION_RANGE_DEG,
        ),
        (
            "torso",
            p.torso_flexion.to_degrees(),
            (-MAX_TORSO_LEAN_AWAY_DEG, MAX_TORSO_LEAN_DEG),
        ),
        (
            "torso twist",
            p.torso_twist.to_degrees(),
            (-MAX_TORSO_TWIST_DEG, MAX_TORSO_TWIST_DEG),
        ),
    ];
    for (name, v, (lo, hi)) in checks {
        if !(v >= lo - tol && v <= hi + tol) {
            return Err((name, v));
        }
    }
    Ok(())
}

/// Humeral axial rotation \[rad\] of a posture, positive = external, free of the Euler angles'
/// gimbal lock at the hanging arm: the angle about the humerus long axis x_h from a reference
/// flexion axis to the posture's elbow flexion axis z_h. The reference is the hanging arm's
/// (z_h lateral, the forearm flexing forward; Euler angles all 0) carried to x_h by the least
/// rotation from the hanging direction, so that 0 is the clinical neutral at the side (forearm
/// forward) and at 90° abduction (forearm forward, horizontal). Undefined only for the arm
/// straight overhead.
pub fn axial_rotation(p: &Posture) -> f64 {
    let r = p.humerus.to_rot();
    let (x, z) = (r.column(0).into_owned(), r.column(2).into_owned());
    let x0 = -Vec3::z();
    let z0 = Vec3::x();
    // Least rotation x0 → x applied to z0 (Rodrigues, v = x0 × x, c = x0·x).
    let v = x0.cross(&x);
    let c = x0.dot(&x).max(-1.0 + 1e-9);
    let z_ref = z0 + v.cross(&z0) + v.cross(&v.cross(&z0)) / (1.0 + c);
    z_ref.cross(&z).dot(&x).atan2(z_ref.dot(&z))
}

/// How far `bone` turns between consecutive frames of `poses` \[deg\]: the angle of the relative
/// rotation `R_kᵀ R_{k+1}` (not Euler angles, which gimbal-lock), one value per pair of frames.
/// The acceptance of the reach synthesis compares it with its mean over the reach phase.
pub fn bone_turns_deg(poses: &[BonePoses], bone: Bone) -> Vec<f64> {
    poses
        .windows(2)
        .map(|w| {
            let r = w[0].get(bone).rot.transpose() * w[1].get(bone).rot;
            ((r.trace() - 1.0) / 2.0)
                .clamp(-1.0, 1.0)
                .acos()
                .to_degrees()
        })
        .collect()
}
