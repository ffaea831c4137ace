//! The dynamics stage's constants and options: gravity, the landmark names it reads and
//! [`DynamicsOptions`] (module docs of [`crate::dynamics`]).

use super::bsp::BspModel;
use crate::math::Vec3;

/// Gravitational acceleration \[m/s²\] (docs/model.md §1), acting along −Z.
pub const GRAVITY_M_S2: f64 = 9.81;

/// Glenohumeral joint centre landmark.
pub const HHC: &str = "HHC";
/// Elbow joint centre landmark.
pub const EJC: &str = "EJC";
/// Wrist joint centre landmark.
pub const WJC: &str = "WJC";
/// Grip centre landmark.
pub const GRIP: &str = "grip";
/// Fifth metacarpal head (ulnar side of the hand).
pub const MCP5: &str = "MCP5";
/// Second metacarpal head (radial side of the hand).
pub const MCP2: &str = "MCP2";
/// Ulnar styloid (fallback for the hand's ulnar side).
pub const US: &str = "US";
/// Radial styloid (fallback for the hand's radial side).
pub const RS: &str = "RS";

/// The gravity vector \[m/s²\].
pub fn gravity() -> Vec3 {
    Vec3::new(0.0, 0.0, -GRAVITY_M_S2)
}

/// How segment angular velocity and acceleration are obtained ([`kinematics`](crate::dynamics::kinematics)).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum AngularMethod {
    /// Axial vectors of `Ṙ Rᵀ` and `R̈ Rᵀ` (no singularity).
    #[default]
    RotationMatrix,
    /// Derivatives of the dissertation's Euler angles (3-2-1 / 2-3-1); refused near the
    /// gimbal lock.
    EulerAngles,
}

/// Options of [`inverse_dynamics`](crate::dynamics::inverse_dynamics).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DynamicsOptions {
    /// Which variant [`InverseDynamics::loads`](crate::dynamics::InverseDynamics::loads) and [`InverseDynamics::summary`](crate::dynamics::InverseDynamics::summary) return (both
    /// are always computed): `true` = dynamic (weights and inertia), `false` = static.
    pub dynamic: bool,
    /// Body-segment-parameter set.
    pub bsp: BspModel,
    /// Low-pass cut-off \[Hz\] applied (zero phase, [`crate::motion::filter::filtfilt`]) to the
    /// landmarks before differentiation; `None` = use them as given (already filtered).
    pub cutoff_hz: Option<f64>,
    /// Angular velocity / acceleration route.
    pub angular: AngularMethod,
    /// Elbow angles (deviation from straight) below which the flexion axis is blended with the
    /// previous frame's \[deg\] (module docs). Must be in (0, 45].
    pub straight_elbow_deg: f64,
}

impl Default for DynamicsOptions {
    fn default() -> Self {
        Self {
            dynamic: true,
            bsp: BspModel::default(),
            cutoff_hz: Some(crate::motion::filter::DEFAULT_CUTOFF_HZ),
            angular: AngularMethod::default(),
            straight_elbow_deg: 10.0,
        }
    }
}
