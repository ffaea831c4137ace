//! Posture from angles (docs/model.md §2.3 "angle-defined manner"): the humerus Euler angles in the
//! sternum frame, elbow flexion, forearm rotation and torso lean, with the ranges the model
//! covers.
//!
//! In: angles in degrees (the command line, the app) or radians. Out: a [`Posture`], or a
//! [`PostureError`] naming the field, the value and the range.

use crate::math::{deg, Euler321};

/// Posture from angles (docs/model.md §2.3 "angle-defined manner").
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Posture {
    /// Humerus orientation in the sternum frame, Euler (3, −2, 1) \[rad\]: α plane of elevation
    /// (0 = abduction in the frontal plane, 90° = forward flexion), β + 90° = elevation,
    /// γ axial rotation about the humerus long axis (positive = external rotation for this
    /// right arm: the anterior face turns laterally).
    pub humerus: Euler321,
    /// Elbow flexion \[rad\], 0 = forearm collinear with the humerus.
    pub elbow_flexion: f64,
    /// Forearm rotation \[rad\] of the hand about the forearm long axis, 0 = the reference
    /// (DAS4 zero pronation–supination, palm forward with the arm hanging).
    pub forearm_rotation: f64,
    /// Torso lean \[rad\] about a horizontal axis through L5/S1; positive = leaning towards
    /// `torso_azimuth` (forward flexion when that is 0).
    pub torso_flexion: f64,
    /// Direction of the torso lean \[rad\] from straight ahead, positive to the subject's right
    /// (0 = forward flexion, 90° = lateral bend to the right).
    pub torso_azimuth: f64,
    /// Torso twist \[rad\]: axial rotation of the thorax about its own long axis after the lean,
    /// positive = turning to the subject's right (the sternum faces right of straight ahead).
    /// A motion file's thorax takes whatever twist its landmarks give; the reach synthesis
    /// turns the torso towards targets behind the frontal plane (docs/model.md §2.3, D58).
    pub torso_twist: f64,
}

/// The torso's part of a [`Posture`]: lean, the lean's direction and twist \[rad\] (the posture's
/// `torso_flexion`, `torso_azimuth` and `torso_twist`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Torso {
    /// Lean about L5/S1 \[rad\], positive = towards `azimuth`.
    pub lean: f64,
    /// Direction of the lean \[rad\] from straight ahead, positive to the right.
    pub azimuth: f64,
    /// Twist about the thorax's long axis \[rad\], positive = turning right.
    pub twist: f64,
}

impl Torso {
    /// Upright and facing forward.
    pub const UPRIGHT: Torso = Torso {
        lean: 0.0,
        azimuth: 0.0,
        twist: 0.0,
    };

    /// The lean and the twist scaled by `s` (the lean's direction kept): the torso a share `s`
    /// of the way from upright.
    pub fn scaled(self, s: f64) -> Torso {
        Torso {
            lean: self.lean * s,
            twist: self.twist * s,
            ..self
        }
    }
}

/// A posture outside the range the model covers.
#[derive(Debug, thiserror::Error, PartialEq)]
#[error("posture field `{field}` = {value}° is outside {min}°…{max}°: {hint}")]
pub struct PostureError {
    /// Field name.
    pub field: &'static str,
    /// The value given [deg].
    pub value: f64,
    /// Lower limit [deg].
    pub min: f64,
    /// Upper limit [deg].
    pub max: f64,
    /// What to do.
    pub hint: &'static str,
}

/// Ranges accepted by [`Posture::from_degrees`] [deg]: (field, min, max).
pub const POSTURE_RANGES: [(&str, f64, f64); 6] = [
    ("plane", -90.0, 180.0),
    ("elevation", 0.0, 180.0),
    ("rotation", -90.0, 90.0),
    ("elbow", 0.0, 150.0),
    ("forearm", -90.0, 90.0),
    ("torso", -30.0, 90.0),
];

impl Posture {
    /// From the user's angles in degrees: plane of elevation, elevation (0 = hanging), axial
    /// rotation, elbow flexion, forearm rotation, torso flexion. Out-of-range or non-finite
    /// values are refused.
    pub fn from_degrees(
        plane: f64,
        elevation: f64,
        rotation: f64,
        elbow: f64,
        forearm: f64,
        torso: f64,
    ) -> Result<Self, PostureError> {
        let vals = [plane, elevation, rotation, elbow, forearm, torso];
        for ((field, min, max), v) in POSTURE_RANGES.iter().zip(vals) {
            if !(v.is_finite() && v >= *min && v <= *max) {
                return Err(PostureError {
                    field,
                    value: v,
                    min: *min,
                    max: *max,
                    hint: "give a finite angle in degrees inside the range",
                });
            }
        }
        Ok(Self {
            humerus: Euler321::from_degrees(plane, elevation - 90.0, rotation),
            elbow_flexion: deg(elbow),
            forearm_rotation: deg(forearm),
            torso_flexion: deg(torso),
            torso_azimuth: 0.0,
            torso_twist: 0.0,
        })
    }

    /// The torso's lean, its direction and twist.
    pub fn torso(&self) -> Torso {
        Torso {
            lean: self.torso_flexion,
            azimuth: self.torso_azimuth,
            twist: self.torso_twist,
        }
    }

    /// This posture with the torso `torso`.
    pub fn with_torso(self, torso: Torso) -> Self {
        Self {
            torso_flexion: torso.lean,
            torso_azimuth: torso.azimuth,
            torso_twist: torso.twist,
            ..self
        }
    }

    /// Arm hanging, elbow extended, upright.
    pub fn hanging() -> Self {
        Self {
            humerus: Euler321::from_degrees(0.0, -90.0, 0.0),
            elbow_flexion: 0.0,
            forearm_rotation: 0.0,
            torso_flexion: 0.0,
            torso_azimuth: 0.0,
            torso_twist: 0.0,
        }
    }
}
