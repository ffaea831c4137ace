//! Hand load as a percentage of strength (docs/model.md §2.2).
//!
//! **Decision** (the dissertation sets loads as 0, 25 and 50 % of "static shoulder strength"
//! without a formula): percentage p gives the load mass `m = p/100 · F_S / g` with
//! `F_S = (τS − τ_arm) / L_grip`, where, with the arm extended horizontally (shoulder, elbow,
//! wrist and grip on one horizontal line), `L_grip = L_upper + L_fore + L_hand` is the
//! shoulder-to-grip distance and `τ_arm = g Σ m_k d_k` the arm's own gravitational torque
//! about the shoulder, `d_k` the horizontal distance of segment k's CoM from the shoulder
//! (`d_upper = f_upper L_upper`, `d_fore = L_upper + f_fore L_fore`,
//! `d_hand = L_upper + L_fore + f_hand L_hand`, f the CoM fractions of [`super::bsp`]).
//! F_S is then the largest force the subject can hold at the grip in that pose, so p = 100 %
//! loads the shoulder to exactly τS. τS includes the arm's own weight (docs/model.md §2.1), hence
//! the subtraction.

use super::bsp::{BodySegmentParameters, SegmentLengths};
use super::{DynamicsError, GRAVITY_M_S2};
use crate::model::subject::Subject;

/// The load of [`load_from_strength_percent`] and the quantities behind it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StrengthLoad {
    /// Shoulder-to-grip distance with the arm extended, L_grip \[m\].
    pub grip_distance_m: f64,
    /// The arm's own gravitational shoulder torque in that pose, τ_arm \[N·m\].
    pub arm_torque_nm: f64,
    /// Strength at the grip, F_S = (τS − τ_arm) / L_grip \[N\].
    pub strength_force_n: f64,
    /// Load mass m = p/100 · F_S / g \[kg\].
    pub load_kg: f64,
}

/// The hand load \[kg\] that is `percent` % (0…100, or above for overloads) of the subject's
/// static shoulder strength (module docs), with segment parameters `bsp` and joint-centre
/// `lengths`.
pub fn load_from_strength_percent(
    subject: &Subject,
    bsp: &BodySegmentParameters,
    lengths: &SegmentLengths,
    percent: f64,
) -> Result<StrengthLoad, DynamicsError> {
    subject.validate()?;
    lengths.validate()?;
    if !(percent.is_finite() && percent >= 0.0) {
        return Err(DynamicsError::Parameter {
            field: "percent",
            value: percent,
            message: "the load as a percentage of strength must be 0 % or more",
        });
    }
    let (lu, lf, lh) = (lengths.upper_arm_m, lengths.forearm_m, lengths.hand_m);
    let grip_distance_m = lu + lf + lh;
    let moment_arm_mass = bsp.upper_arm.mass_kg * bsp.upper_arm.com_fraction * lu
        + bsp.forearm.mass_kg * (lu + bsp.forearm.com_fraction * lf)
        + bsp.hand.mass_kg * (lu + lf + bsp.hand.com_fraction * lh);
    let arm_torque_nm = GRAVITY_M_S2 * moment_arm_mass;
    if subject.strength_nm <= arm_torque_nm {
        return Err(DynamicsError::Strength {
            strength_nm: subject.strength_nm,
            arm_torque_nm,
        });
    }
    let strength_force_n = (subject.strength_nm - arm_torque_nm) / grip_distance_m;
    Ok(StrengthLoad {
        grip_distance_m,
        arm_torque_nm,
        strength_force_n,
        load_kg: percent / 100.0 * strength_force_n / GRAVITY_M_S2,
    })
}

/// The hand load of a trial as a user gives it (docs/model.md §2.2): a mass, or a percentage of the
/// subject's static shoulder strength that [`load_from_strength_percent`] turns into one.
///
/// Written and read as text the way the command line, the settings and the reports show it:
/// `2.4kg` (or a bare `2.4`) and `25%`.
///
/// ```
/// use shoulderlab::dynamics::Load;
/// assert_eq!("2.4kg".parse::<Load>(), Ok(Load::Kg(2.4)));
/// assert_eq!(" 25 % ".parse::<Load>(), Ok(Load::PercentOfStrength(25.0)));
/// assert_eq!(Load::PercentOfStrength(25.0).to_string(), "25%");
/// assert!("-1kg".parse::<Load>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Load {
    /// A mass \[kg\].
    Kg(f64),
    /// A percentage of the subject's static shoulder strength (docs/model.md §2.2).
    PercentOfStrength(f64),
}

/// A hand load that is not a non-negative number of kilograms or percent.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// Not a number with a unit the load takes.
    #[error("load {text:?}: give kilograms (2.4kg) or percent of strength (25%)")]
    Syntax {
        /// What was given.
        text: String,
    },
    /// Negative, NaN or infinite.
    #[error("load {text:?}: must be a finite, non-negative number (beyond about 1.8e308 a number is infinite)")]
    Range {
        /// What was given.
        text: String,
    },
}

impl Load {
    /// The number as given (kilograms or percent).
    pub fn value(self) -> f64 {
        match self {
            Load::Kg(v) | Load::PercentOfStrength(v) => v,
        }
    }

    /// Refuse a negative, NaN or infinite value.
    pub fn validate(self) -> Result<(), LoadError> {
        let v = self.value();
        if v.is_finite() && v >= 0.0 {
            Ok(())
        } else {
            Err(LoadError::Range {
                text: self.to_string(),
            })
        }
    }

    /// The load mass \[kg\] for a subject: a mass as it is; a percentage through
    /// [`load_from_strength_percent`] with the segment parameters and lengths of the trial.
    pub fn kg(
        self,
        subject: &Subject,
        bsp: &BodySegmentParameters,
        lengths: &SegmentLengths,
    ) -> Result<f64, DynamicsError> {
        match self {
            Load::Kg(kg) => Ok(kg),
            Load::PercentOfStrength(p) => {
                Ok(load_from_strength_percent(subject, bsp, lengths, p)?.load_kg)
            }
        }
    }
}

impl std::fmt::Display for Load {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Load::Kg(kg) => write!(f, "{kg}kg"),
            Load::PercentOfStrength(p) => write!(f, "{p}%"),
        }
    }
}

impl std::str::FromStr for Load {
    type Err = LoadError;

    fn from_str(s: &str) -> Result<Self, LoadError> {
        let t = s.trim();
        let (num, pct) = if let Some(n) = t.strip_suffix('%') {
            (n, true)
        } else {
            (t.strip_suffix("kg").unwrap_or(t), false)
        };
        let v: f64 = num.trim().parse().map_err(|_| LoadError::Syntax {
            text: s.to_string(),
        })?;
        if !v.is_finite() || v < 0.0 {
            return Err(LoadError::Range {
                text: s.to_string(),
            });
        }
        Ok(if pct {
            Load::PercentOfStrength(v)
        } else {
            Load::Kg(v)
        })
    }
}
