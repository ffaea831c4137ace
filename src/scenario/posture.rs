//! Posture mode: the arm posed by angles and held still, one frame against the static loads
//! (docs/model.md §3.4, D56), instead of the timed trial (a synthesized reach or a motion file).
//!
//! In: the angles a user sets (the app's sliders, the share link, the settings file) or a
//! posture to read them from (the reach synthesis' hold, the arm IK of a dragged hand). Out:
//! [`PostureAngles`] and the model's [`Posture`] they give, and the [`Mode`] that says whether
//! a [`super::Scenario`] is a trial or a posture. The ranges are [`super::ranges`]' (those of
//! `shoulderlab pose`, the elbow and the torso lean within the reach synthesis' limits, and
//! the axial rotation γ_h over the whole turn: D56).

use crate::math::deg;
#[cfg(test)]
use crate::model::geometry::Torso;
use crate::model::geometry::{Model, Posture};
use crate::motion::reach::{hold_posture, Target};

use super::ranges::{
    FieldRange, ARM_ELEVATION_RANGE, ELBOW_RANGE, FOREARM_RANGE, LEAN_AZIMUTH_RANGE, PLANE_RANGE,
    ROTATION_RANGE, TORSO_RANGE, TWIST_RANGE,
};

/// An angle of posture mode outside its range: the field, the value and the range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: outside {} to {} {}", range.min, range.max, range.unit)]
pub struct AngleError {
    /// Field.
    pub field: &'static str,
    /// Value [deg].
    pub value: f64,
    /// The range it takes.
    pub range: FieldRange,
}

/// What a scenario evaluates: the timed trial or one posture held still.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The synthesized reach to the target, or the motion file when one is open.
    #[default]
    Trial,
    /// The posture of [`super::Scenario::posture`] held still (one frame, static loads).
    Posture,
}

impl Mode {
    /// The name a user types and a link carries (`trial`, `posture`).
    pub fn name(self) -> &'static str {
        match self {
            Mode::Trial => "trial",
            Mode::Posture => "posture",
        }
    }
}

/// The angles of posture mode [deg]: those of `shoulderlab pose` and the direction of the
/// torso lean. Fields missing from a settings file take their defaults.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PostureAngles {
    /// Plane of elevation α_h: 0 = abduction in the frontal plane, 90 = forward flexion.
    pub plane_deg: f64,
    /// Elevation β_h + 90: 0 = arm hanging, 90 = horizontal.
    pub elevation_deg: f64,
    /// Humeral axial rotation γ_h, positive = external.
    pub rotation_deg: f64,
    /// Elbow flexion, 0 = extended.
    pub elbow_deg: f64,
    /// Forearm rotation about its long axis, 0 = the reference (palm forward when hanging).
    pub forearm_deg: f64,
    /// Torso lean about L5/S1, positive = towards [`PostureAngles::lean_azimuth_deg`].
    pub torso_deg: f64,
    /// Direction of the torso lean from straight ahead, positive to the right (0 = forward
    /// flexion, the only lean `shoulderlab pose` takes).
    pub lean_azimuth_deg: f64,
    /// Torso twist about its long axis, positive = turned to the right (D58: the reach
    /// synthesis turns towards targets behind the frontal plane).
    pub twist_deg: f64,
}

/// The default posture: the arm raised 60° forward with the elbow flexed 30°, upright.
pub const DEFAULT_POSTURE: PostureAngles = PostureAngles {
    plane_deg: 90.0,
    elevation_deg: 60.0,
    rotation_deg: 0.0,
    elbow_deg: 30.0,
    forearm_deg: 0.0,
    torso_deg: 0.0,
    lean_azimuth_deg: 0.0,
    twist_deg: 0.0,
};

impl Default for PostureAngles {
    fn default() -> Self {
        DEFAULT_POSTURE
    }
}

/// One angle of [`PostureAngles`]: its share-link key, its name as a field, its range.
#[derive(Clone, Copy, Debug)]
pub struct AngleField {
    /// Share-link key.
    pub key: &'static str,
    /// Field name in errors and labels.
    pub name: &'static str,
    /// Accepted range [deg].
    pub range: FieldRange,
}

/// The eight angles in [`PostureAngles`] order.
pub const ANGLE_FIELDS: [AngleField; 8] = [
    AngleField {
        key: "plane",
        name: "plane of elevation",
        range: PLANE_RANGE,
    },
    AngleField {
        key: "elev",
        name: "arm elevation",
        range: ARM_ELEVATION_RANGE,
    },
    AngleField {
        key: "rot",
        name: "axial rotation",
        range: ROTATION_RANGE,
    },
    AngleField {
        key: "elbow",
        name: "elbow flexion",
        range: ELBOW_RANGE,
    },
    AngleField {
        key: "forearm",
        name: "forearm rotation",
        range: FOREARM_RANGE,
    },
    AngleField {
        key: "torso",
        name: "torso lean",
        range: TORSO_RANGE,
    },
    AngleField {
        key: "leanaz",
        name: "torso lean direction",
        range: LEAN_AZIMUTH_RANGE,
    },
    AngleField {
        key: "twist",
        name: "torso twist",
        range: TWIST_RANGE,
    },
];

impl PostureAngles {
    /// The angles in [`ANGLE_FIELDS`] order [deg].
    pub fn values(&self) -> [f64; 8] {
        [
            self.plane_deg,
            self.elevation_deg,
            self.rotation_deg,
            self.elbow_deg,
            self.forearm_deg,
            self.torso_deg,
            self.lean_azimuth_deg,
            self.twist_deg,
        ]
    }

    /// The angles as mutable references, in [`ANGLE_FIELDS`] order.
    pub fn values_mut(&mut self) -> [&mut f64; 8] {
        [
            &mut self.plane_deg,
            &mut self.elevation_deg,
            &mut self.rotation_deg,
            &mut self.elbow_deg,
            &mut self.forearm_deg,
            &mut self.torso_deg,
            &mut self.lean_azimuth_deg,
            &mut self.twist_deg,
        ]
    }

    /// Refuse an angle that is not a finite number inside its range, naming it.
    pub fn validate(&self) -> Result<(), AngleError> {
        for (f, v) in ANGLE_FIELDS.iter().zip(self.values()) {
            if !f.range.contains(v) {
                return Err(AngleError {
                    field: f.name,
                    value: v,
                    range: f.range,
                });
            }
        }
        Ok(())
    }

    /// Each angle clamped into its range (a NaN becomes the default's).
    pub fn clamped(&self) -> Self {
        let mut out = *self;
        let defaults = DEFAULT_POSTURE.values();
        for (k, v) in out.values_mut().into_iter().enumerate() {
            let r = ANGLE_FIELDS[k].range;
            *v = if v.is_nan() {
                defaults[k]
            } else {
                v.clamp(r.min, r.max)
            };
        }
        out
    }

    /// Whether every angle is inside its range.
    pub fn within_ranges(&self) -> bool {
        self.validate().is_ok()
    }

    /// The model's posture for these angles ([`Posture::from_degrees`], with the lean's
    /// direction). Angles outside the ranges are clamped into them ([`PostureAngles::validate`]
    /// refuses them first where they come from a user).
    pub fn posture(&self) -> Posture {
        let a = self.clamped();
        Posture {
            humerus: crate::math::Euler321::from_degrees(
                a.plane_deg,
                a.elevation_deg - 90.0,
                a.rotation_deg,
            ),
            elbow_flexion: deg(a.elbow_deg),
            forearm_rotation: deg(a.forearm_deg),
            torso_flexion: deg(a.torso_deg),
            torso_azimuth: deg(a.lean_azimuth_deg),
            torso_twist: deg(a.twist_deg),
        }
    }

    /// The angles of a model posture [deg] (not clamped: an IK posture may fall outside the
    /// ranges, which [`PostureAngles::within_ranges`] then says).
    pub fn of_posture(p: &Posture) -> Self {
        let [alpha, beta, gamma] = p.humerus.degrees();
        Self {
            plane_deg: alpha,
            elevation_deg: beta + 90.0,
            rotation_deg: gamma,
            elbow_deg: p.elbow_flexion.to_degrees(),
            forearm_deg: p.forearm_rotation.to_degrees(),
            torso_deg: p.torso_flexion.to_degrees(),
            lean_azimuth_deg: p.torso_azimuth.to_degrees(),
            twist_deg: p.torso_twist.to_degrees(),
        }
    }

    /// The hold posture of the synthesized reach to `target` for `model`'s subject (the posture
    /// the reach holds, docs/model.md §2.3), clamped into the ranges; `None` when the target is
    /// out of reach.
    pub fn of_reach_hold(model: &Model, target: &Target) -> Option<Self> {
        let hold = hold_posture(model, target).ok()?.posture;
        Some(Self::of_posture(&hold).clamped())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_posture_is_within_the_ranges_and_matches_pose() {
        assert!(DEFAULT_POSTURE.within_ranges());
        let p = DEFAULT_POSTURE.posture();
        let q = Posture::from_degrees(90.0, 60.0, 0.0, 30.0, 0.0, 0.0).expect("in range");
        assert_eq!(p, q);
        let back = PostureAngles::of_posture(&p);
        for (a, b) in back.values().iter().zip(DEFAULT_POSTURE.values()) {
            assert!((a - b).abs() < 1e-9, "{back:?}");
        }
    }

    #[test]
    fn an_angle_outside_its_range_is_named() {
        let bad = PostureAngles {
            elbow_deg: 170.0,
            ..DEFAULT_POSTURE
        };
        let e = bad.validate().expect_err("refused").to_string();
        assert!(
            e.contains("elbow flexion") && e.contains("0 to 150 °"),
            "{e}"
        );
        let nan = PostureAngles {
            torso_deg: f64::NAN,
            ..DEFAULT_POSTURE
        };
        assert!(nan
            .validate()
            .expect_err("refused")
            .to_string()
            .contains("torso lean"));
        assert_eq!(nan.clamped().torso_deg, 0.0);
        assert_eq!(bad.clamped().elbow_deg, 150.0);
    }

    #[test]
    fn every_range_but_the_rotations_is_inside_what_pose_takes() {
        use crate::model::geometry::POSTURE_RANGES;
        for (f, (name, lo, hi)) in ANGLE_FIELDS.iter().zip(POSTURE_RANGES) {
            if name == "rotation" {
                // D56: the whole turn, as the reach IK's γ_h may fall anywhere in it.
                assert!(f.range.min < lo && f.range.max > hi);
            } else {
                assert!(f.range.min >= lo && f.range.max <= hi, "{}", f.name);
            }
        }
    }

    #[test]
    fn the_reach_ik_can_give_a_rotation_beyond_what_pose_takes_and_posture_mode_holds_it() {
        use crate::motion::reach::{grip_position, solve_arm_from};
        let asset = crate::model::asset::ModelAsset::default_asset().expect("asset");
        let subject = crate::model::subject::Subject::male_mean();
        let m = Model::new(asset.clone(), subject.scale_factor(&asset));
        let p = DEFAULT_POSTURE.posture();
        let grip = grip_position(&m, &p);
        let sol = solve_arm_from(&m, &grip, Torso::UPRIGHT, &p).expect("the same grip");
        let a = PostureAngles::of_posture(&sol.posture);
        assert!(a.rotation_deg > 90.0, "{a:?}");
        assert!(a.within_ranges(), "{a:?}");
        let back = grip_position(&m, &a.posture());
        assert!((back - grip).norm() < 1e-6);
    }
}
