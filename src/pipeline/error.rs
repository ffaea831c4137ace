//! Why a trial could not be evaluated (per-frame numeric trouble is not an error: it is
//! recorded on the frame).

use crate::dynamics::DynamicsError;
use crate::equilibrium::ParameterError;
use crate::model::asset::AssetError;
use crate::model::subject::SubjectError;
use crate::motion::reach::ReachError;
use crate::motion::MotionError;
use crate::solve::SolveError;

/// Why a trial could not be evaluated (per-frame numeric trouble is not an error: it is
/// recorded on the frame).
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// The model asset.
    #[error(transparent)]
    Asset(#[from] AssetError),
    /// The subject.
    #[error(transparent)]
    Subject(#[from] SubjectError),
    /// The motion file or landmarks.
    #[error(transparent)]
    Motion(#[from] MotionError),
    /// Reach synthesis.
    #[error(transparent)]
    Reach(#[from] ReachError),
    /// Inverse dynamics.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// Muscle model parameters.
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// [`Progress::cancel`](crate::pipeline::Progress::cancel) was called while the trial was being evaluated. The stages that
    /// finished stay cached; the solve stage is left empty (nothing half-solved is kept).
    #[error(
        "the evaluation was cancelled before every frame was solved (a newer request replaced it)"
    )]
    Cancelled,
    /// The evaluation used up the frame budget its [`Progress`](crate::pipeline::Progress) was given
    /// ([`Progress::set_budget`](crate::pipeline::Progress::set_budget): the browser's solver worker evaluates in slices, so that it
    /// can read a newer request between them). What is done so far stays cached, whole solve
    /// chunks included; evaluating again continues from there.
    #[error("the evaluation paused after its frame budget; evaluate again to continue")]
    Paused,
    /// The exertion window holds no frame of the motion.
    #[error("the window {window} s holds no frame of the motion ({first_s} … {last_s} s); give --window inside it")]
    EmptyWindow {
        /// The window (`START:END`).
        window: String,
        /// First sample time \[s\].
        first_s: f64,
        /// Last sample time \[s\].
        last_s: f64,
    },
    /// The solver refused a problem (a bug rather than bad input).
    #[error("frame {frame}: {source}")]
    Solve {
        /// Frame (1-based).
        frame: usize,
        /// Cause.
        source: SolveError,
    },
}
