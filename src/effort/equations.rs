//! The effort regressions of the dissertation (§2.4.5, eqs 7–8; docs/model.md §6) and the Borg
//! CR-10 clamp.
//!
//! In: τn, the subject (τS, stature) and the target (elevation above the seat pan, azimuth,
//! distance). Out: the raw regression value on the 0–10 Borg CR-10 scale, or a [`BorgEffort`].

use crate::dynamics::TorqueSummary;
use crate::math::Vec3;
use crate::model::subject::Subject;

/// Slope of the univariate effort regression, dissertation eq 7: Effort = 15.0 · τn \[Borg/1\].
pub const EQ7_SLOPE: f64 = 15.0;

/// Intercept of dissertation eq 8 \[Borg\].
pub const EQ8_INTERCEPT: f64 = 7.2;
/// Centre of the elevation square term of eq 8 \[cm\]: 0.001 · (E − 41)².
pub const EQ8_ELEVATION_CENTRE_CM: f64 = 41.0;
/// Centre of the azimuth square term of eq 8 \[deg\]: 0.0001 · (A − 55)².
pub const EQ8_AZIMUTH_CENTRE_DEG: f64 = 55.0;
/// r² the dissertation reports for eq 8.
pub const EQ8_R2: f64 = 0.70;

/// Lower end of the modified Borg CR-10 scale.
pub const BORG_MIN: f64 = 0.0;
/// Upper end of the modified Borg CR-10 scale.
pub const BORG_MAX: f64 = 10.0;

/// Whether `effort` is a finite rating on the Borg CR-10 scale ([`BORG_MIN`]–[`BORG_MAX`]);
/// a regression value outside it is an extrapolation, reported as such (issue 16).
pub fn within_scale(effort: f64) -> bool {
    effort.is_finite() && (BORG_MIN..=BORG_MAX).contains(&effort)
}

/// Inputs of the effort regressions (dissertation eqs 7–8), in the units eq 8 uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EffortInputs {
    /// τn: the trial's mean resultant shoulder torque divided by τS \[1\]
    /// ([`TorqueSummary::mean_fraction`]).
    pub tau_n: f64,
    /// τS: the subject's shoulder torque strength \[N·m\].
    pub strength_nm: f64,
    /// S: the subject's stature \[m\].
    pub stature_m: f64,
    /// E: the target's elevation (height) above the seat pan \[cm\]. Not the elevation angle
    /// of docs/model.md §2.2: eq 8 takes a height in centimetres.
    pub elevation_cm: f64,
    /// A: the target's azimuth from the sagittal plane, positive to the right \[deg\].
    pub azimuth_deg: f64,
    /// D: the target's distance from the seat-pan centre in % of maximum reach \[%\].
    pub distance_pct: f64,
}

impl EffortInputs {
    /// Inputs from a trial's torque summary (τn = `torque.mean_fraction`), the subject
    /// (τS, S), and the target: its position in the lab (seat) frame \[m\] (whose z, the
    /// height above the seat-pan centre, gives E in cm), its azimuth \[deg\] and its distance
    /// in % of maximum reach.
    pub fn from_trial(
        torque: &TorqueSummary,
        subject: &Subject,
        target_in_lab: &Vec3,
        azimuth_deg: f64,
        distance_pct: f64,
    ) -> Self {
        Self {
            tau_n: torque.mean_fraction,
            strength_nm: subject.strength_nm,
            stature_m: subject.stature_m,
            elevation_cm: elevation_cm_above_seat(target_in_lab),
            azimuth_deg,
            distance_pct,
        }
    }
}

/// Height of a lab-frame point above the seat pan \[cm\] (the lab origin is the seat-pan
/// centre, +Z superior; docs/model.md §1): eq 8's E.
pub fn elevation_cm_above_seat(point_in_lab: &Vec3) -> f64 {
    point_in_lab.z * 100.0
}

/// Dissertation eq 7: Effort = 15.0 · τn, with τn the normalised resultant **mean** shoulder
/// torque of the trial \[1\]. Raw regression value on the 0–10 Borg CR-10 scale (not clamped).
///
/// ```
/// assert!((shoulderlab::effort::effort_eq7(0.2) - 3.0).abs() < 1e-12);
/// ```
pub fn effort_eq7(tau_n: f64) -> f64 {
    EQ7_SLOPE * tau_n
}

/// Dissertation eq 8 (r² = 0.70):
/// `Effort = 7.2 + 18.1·τn + 0.1·τS − 8.6·S + 0.014·E + 0.001·(E − 41)² + 0.005·A
///  + 0.0001·(A − 55)² + 0.016·D`,
/// units as in [`EffortInputs`]. Raw regression value on the 0–10 Borg CR-10 scale (not
/// clamped; see [`BorgEffort`]).
///
/// ```
/// use shoulderlab::effort::{effort_eq8, EffortInputs};
/// let e = effort_eq8(&EffortInputs {
///     tau_n: 0.0, strength_nm: 0.0, stature_m: 0.0,
///     elevation_cm: 41.0, azimuth_deg: 55.0, distance_pct: 0.0,
/// });
/// assert!((e - (7.2 + 0.014 * 41.0 + 0.005 * 55.0)).abs() < 1e-12);
/// ```
pub fn effort_eq8(x: &EffortInputs) -> f64 {
    let de = x.elevation_cm - EQ8_ELEVATION_CENTRE_CM;
    let da = x.azimuth_deg - EQ8_AZIMUTH_CENTRE_DEG;
    EQ8_INTERCEPT + 18.1 * x.tau_n + 0.1 * x.strength_nm - 8.6 * x.stature_m
        + 0.014 * x.elevation_cm
        + 0.001 * de * de
        + 0.005 * x.azimuth_deg
        + 0.0001 * da * da
        + 0.016 * x.distance_pct
}

/// An effort value clamped to the 0–10 Borg CR-10 range, with the raw value kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BorgEffort {
    /// The regression value \[Borg\].
    pub raw: f64,
    /// `raw` clamped to 0…10 \[Borg\].
    pub value: f64,
    /// Whether clamping changed the value (the regression left the scale).
    pub clamped: bool,
}

impl BorgEffort {
    /// Clamps `raw` to 0…10 and records whether it had to (NaN stays NaN, not clamped).
    pub fn from_raw(raw: f64) -> Self {
        let value = raw.clamp(BORG_MIN, BORG_MAX);
        Self {
            raw,
            value,
            clamped: !raw.is_nan() && value != raw,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn borg_clamp_reports() {
        let b = BorgEffort::from_raw(-0.4);
        assert_eq!((b.value, b.clamped), (0.0, true));
        let b = BorgEffort::from_raw(4.0);
        assert_eq!((b.value, b.clamped), (4.0, false));
        assert!(BorgEffort::from_raw(12.0).clamped);
    }
}
