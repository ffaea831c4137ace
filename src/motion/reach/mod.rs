//! Reach synthesis (docs/model.md §2.2–§2.3): a seated subject reaches from a home position on the
//! bench to a target, holds, and returns; arm posture by inverse kinematics of the model's own
//! chain.
//!
//! In: a [`Model`](crate::model::geometry::Model) (scaled to the subject), a [`Target`],
//! [`ReachTiming`]. Out: a [`SynthesizedTrial`]: the same [`Motion`](crate::motion::Motion) a
//! file gives (landmark trajectories at 25 Hz) plus the posture angles of every frame.
//!
//! Stages, one file each: [`types`] (the data), [`limits`] (joint ranges, comfortable elbow
//! minimum, lean limits), [`arm`] (inverse kinematics with the elbow-swivel rule), [`lean`]
//! (how torso and arm share a reach, d_max, the home position), [`trial`] (the timed trial),
//! [`landmarks`] (landmark trajectories), [`grid`] (the study grid).
//!
//! Decisions (docs/model.md §2.3; each documented in its stage): the seat and manikin (the lab
//! origin is the seat-pan centre; the thorax stands on L5/S1 as the model asset places it,
//! scaled with the subject, so the shoulder sits about 0.6 m above the seat for the mean male);
//! the home position on the bench ([`lean::home_point`]); the elbow-swivel rule ([`arm`]); the
//! torso lean and d_max ([`lean`]); the joint ranges ([`limits`]).

pub mod arm;
pub mod grid;
pub mod landmarks;
pub mod lean;
pub mod limits;
pub mod trial;
pub mod types;

pub use arm::{
    grip_position, solve_arm, solve_arm_continuing, solve_arm_from, swivel_axis, swivel_out,
    SWIVEL_OUT_MAX_DEG,
};
pub use grid::{dissertation_targets, grid_targets, DISSERTATION_LOADS_PCT};
pub use landmarks::{landmark_motion, MOTION_LANDMARKS};
pub use lean::{home_point, max_reach, reach_posture};
pub use limits::{
    axial_rotation, bone_turns_deg, within_ranges, AXIAL_ROTATION_RANGE_DEG, COMFORT_ELBOW_MIN_DEG,
    ELBOW_RANGE_DEG, IK_TOLERANCE_M, MAX_TORSO_LEAN_AWAY_DEG, MAX_TORSO_LEAN_DEG,
};
pub use trial::{hold_posture, hold_posture_on_line, phase_at, synthesize_reach, HoldPosture};
pub use types::{ArmSolution, Phase, ReachError, ReachTiming, SynthesizedTrial, Target};
