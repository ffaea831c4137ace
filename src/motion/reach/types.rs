//! The reach synthesis's data: a [`Target`], the [`ReachTiming`], the [`Phase`] of a frame,
//! the [`SynthesizedTrial`] and the [`ReachError`] (docs/model.md §2.2–§2.3).
//!
//! In: nothing (plain data). Out: the types the other stages of [`crate::motion::reach`] and the
//! pipeline share.

use crate::math::{deg, Vec3};
use crate::model::geometry::Posture;
use crate::motion::Motion;

/// A reach target (docs/model.md §2.2, dissertation §2.3.7).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Target {
    /// Azimuth A [deg] from the sagittal plane, positive to the subject's right.
    pub azimuth_deg: f64,
    /// Elevation E [deg] of the line from the seat-pan centre above the horizontal.
    pub elevation_deg: f64,
    /// Distance D [% of maximum reach] along that line.
    pub distance_pct: f64,
}

impl Target {
    /// Unit direction of the target line from the seat-pan centre: (cosE sinA, cosE cosA, sinE).
    pub fn direction(&self) -> Vec3 {
        let (a, e) = (deg(self.azimuth_deg), deg(self.elevation_deg));
        Vec3::new(e.cos() * a.sin(), e.cos() * a.cos(), e.sin())
    }
}

/// Timing of a synthesized trial \[s\] and its sample rate \[Hz\].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ReachTiming {
    /// Rest before the reach.
    pub rest_before_s: f64,
    /// Reach duration.
    pub reach_s: f64,
    /// Hold at the target.
    pub hold_s: f64,
    /// Return duration.
    pub return_s: f64,
    /// Total trial length (rest after the return fills it).
    pub total_s: f64,
    /// Sample rate.
    pub sample_rate_hz: f64,
}

impl Default for ReachTiming {
    fn default() -> Self {
        Self {
            rest_before_s: 0.5,
            reach_s: 1.5,
            hold_s: 3.0,
            return_s: 1.5,
            total_s: 7.0,
            sample_rate_hz: 25.0,
        }
    }
}

/// Phase of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// At home before the reach.
    RestBefore,
    /// Moving to the target.
    Reach,
    /// At the target.
    Hold,
    /// Moving home.
    Return,
    /// At home after the return.
    RestAfter,
}

/// A synthesized reach trial.
#[derive(Clone, Debug)]
pub struct SynthesizedTrial {
    /// The target.
    pub target: Target,
    /// Target point \[m\], lab frame.
    pub target_point: Vec3,
    /// Maximum reach along the target line \[m\].
    pub d_max_m: f64,
    /// Home grip position \[m\].
    pub home_point: Vec3,
    /// Torso lean at the target \[rad\] (negative: away from the target).
    pub torso_lean: f64,
    /// Direction of the torso lean \[rad\] (0 = forward, positive to the right).
    pub torso_lean_azimuth: f64,
    /// Torso twist at the target \[rad\], positive = turned right (D58: towards targets behind
    /// the frontal plane).
    pub torso_twist: f64,
    /// Landmark trajectories (same type as a motion file gives).
    pub motion: Motion,
    /// Posture of every frame.
    pub postures: Vec<Posture>,
    /// Phase of every frame.
    pub phases: Vec<Phase>,
}

/// Why a reach could not be synthesized.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ReachError {
    /// Distance over 100 % (or not positive), or angles out of range.
    #[error("target field `{field}` = {value}: {message}")]
    BadTarget {
        /// Field name.
        field: &'static str,
        /// Value.
        value: f64,
        /// What to do.
        message: String,
    },
    /// The arm cannot reach the point.
    #[error("target at azimuth {azimuth}°, elevation {elevation}°, {distance_m:.3} m from the seat centre is out of reach ({reason}); {advice}")]
    Unreachable {
        /// Azimuth [deg].
        azimuth: f64,
        /// Elevation [deg].
        elevation: f64,
        /// Distance \[m\].
        distance_m: f64,
        /// Why.
        reason: String,
        /// What to do.
        advice: &'static str,
    },
    /// No point of the target line is within reach: its maximum reach d_max is 0 (the line from
    /// the seat-pan centre passes nowhere the seated subject's hand gets to, such as straight
    /// behind at seat height), so no distance along it helps.
    #[error("no point of the target line at azimuth {azimuth}°, elevation {elevation}° is within reach of the seated subject (its maximum reach is 0); choose another azimuth or elevation")]
    LineOutOfReach {
        /// Azimuth [deg].
        azimuth: f64,
        /// Elevation [deg].
        elevation: f64,
    },
    /// Timing values that make no trial.
    #[error("timing field `{field}` = {value}: {message}")]
    BadTiming {
        /// Field.
        field: &'static str,
        /// Value.
        value: f64,
        /// What to do.
        message: &'static str,
    },
}

/// An arm posture found by inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmSolution {
    /// The posture (humerus angles, elbow flexion, torso lean; forearm rotation 0).
    pub posture: Posture,
    /// Remaining distance between the grip and the target \[m\].
    pub error_m: f64,
}
