//! Why the inverse dynamics of a trial could not be computed ([`DynamicsError`]).
//!
//! In: what the other files of the layer found wrong (a landmark, a frame, a parameter). Out:
//! one typed error naming the motion's source, the 1-based frame, the landmark or segment and
//! what to do.

use crate::dynamics::bsp::BspError;
use crate::model::subject::SubjectError;
use crate::motion::filter::FilterError;

/// Why the inverse dynamics of a trial could not be computed. Frame numbers are 1-based.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// A required landmark is not in the motion.
    #[error("{source_name}: landmark `{landmark}` is missing; {hint}")]
    MissingLandmark {
        /// Motion source.
        source_name: String,
        /// Landmark name.
        landmark: String,
        /// What it is needed for and what to do.
        hint: String,
    },
    /// A landmark sample is NaN or infinite.
    #[error(
        "{source_name}: frame {frame}, landmark `{landmark}`: the coordinate is NaN or infinite; \
         fill the gap (motion::fill_gaps) or trim the trial"
    )]
    NonFinite {
        /// Motion source.
        source_name: String,
        /// 1-based frame.
        frame: usize,
        /// Landmark name.
        landmark: String,
    },
    /// Too few frames to differentiate.
    #[error(
        "{source_name}: {frames} frame(s); at least {min} are needed (central differences need \
         a neighbour on each side, docs/model.md §2.4)"
    )]
    TooFewFrames {
        /// Motion source.
        source_name: String,
        /// Frames found.
        frames: usize,
        /// Frames needed.
        min: usize,
    },
    /// Inconsistent motion (trajectory length, sample rate, times).
    #[error("{source_name}: {message}")]
    Invalid {
        /// Motion source.
        source_name: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// Landmarks that coincide or line up so that a segment frame is undefined.
    #[error("{source_name}: frame {frame}: {segment} frame undefined: {message}")]
    Degenerate {
        /// Motion source.
        source_name: String,
        /// 1-based frame.
        frame: usize,
        /// Segment name.
        segment: &'static str,
        /// What is wrong.
        message: String,
    },
    /// Euler-angle differentiation requested at a gimbal lock.
    #[error(
        "{source_name}: frame {frame}: the {segment}'s Euler angles are at the gimbal lock \
         (second angle {angle_deg:.1}°); use AngularMethod::RotationMatrix"
    )]
    GimbalLock {
        /// Motion source.
        source_name: String,
        /// 1-based frame.
        frame: usize,
        /// Segment name.
        segment: &'static str,
        /// The second angle \[deg\].
        angle_deg: f64,
    },
    /// A trajectory could not be filtered or differentiated.
    #[error("{source_name}: `{what}`: {cause}")]
    Signal {
        /// Motion source.
        source_name: String,
        /// Landmark or segment.
        what: String,
        /// Cause.
        cause: FilterError,
    },
    /// The subject was refused.
    #[error("subject: {0}")]
    Subject(#[from] SubjectError),
    /// The body segment parameters could not be computed.
    #[error("body segment parameters: {0}")]
    Bsp(#[from] BspError),
    /// A bad hand load, option or strength percentage.
    #[error("{field} = {value}: {message}")]
    Parameter {
        /// Which parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        message: &'static str,
    },
    /// The subject cannot hold the extended arm, so no load is a percentage of strength.
    #[error(
        "τS = {strength_nm} N·m does not exceed the arm's own torque {arm_torque_nm:.2} N·m with \
         the arm extended horizontally; check the subject's strength"
    )]
    Strength {
        /// τS \[N·m\].
        strength_nm: f64,
        /// The arm's gravitational torque \[N·m\].
        arm_torque_nm: f64,
    },
}
