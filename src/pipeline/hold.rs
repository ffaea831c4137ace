//! One static posture held still, with its stages kept (docs/model.md §3.4, §8.1): what the
//! reach envelope and percent capable solve many times over.
//!
//! In: a scaled [`Model`], a [`Posture`] and, per solve, the [`Trial`] (load, hand force,
//! parameters, cutoff). Out: a [`HoldResult`]: the first frame's [`FrameResult`] and static
//! loads, and the load in kg — the same numbers as [`Pipeline::evaluate`](super::Pipeline)
//! of a [`MotionSource::Posture`](super::MotionSource::Posture) trial reads from its first frame
//! (the frame `pose --json` and the envelope report), bit for bit when solved cold.
//!
//! What depends on the subject and the posture alone is computed once ([`HoldStages::new`]):
//! the landmark motion of the posture (its [`STATIC_POSTURE_FRAMES`] frames), the geometric
//! part of the equilibrium system, and the inverse dynamics at no load (the segment parameters
//! and lengths a load in % of strength is converted with). A change of load, hand force, ϑ,
//! bounds or objective then runs the inverse dynamics (at the new load) and one solve only,
//! which may start from this hold's previous solution ([`HoldStages::solve`] with `warm`: the
//! same optimum to the solver's tolerances, docs/model.md §5.5.4).

use crate::dynamics::{
    inverse_dynamics, BodySegmentParameters, DynamicsOptions, FrameLoads, HandForce, Load,
    SegmentLengths,
};
use crate::equilibrium::{assemble_from, geometry_system, GeometrySystem};
use crate::model::geometry::{Model, Posture};
use crate::motion::joint_centres::add_hhc;
use crate::motion::reach::landmark_motion;
use crate::motion::Motion;
use crate::solve::{FastSolver, ForceProblem, SavedStart, SolveOptions, SolverKind};

use super::evaluation::{external_loads, frame_result};
use super::{FrameResult, PipelineError, Trial, STATIC_POSTURE_FRAMES, STATIC_POSTURE_RATE_HZ};

/// The stages of one static posture that depend on the subject and the posture alone (module
/// docs), and its last solution for a warm start.
#[derive(Clone, Debug)]
pub struct HoldStages {
    motion: Motion,
    system: GeometrySystem,
    /// (cutoff, segment parameters, lengths) of the inverse dynamics at no load.
    zero_load: Option<(Option<f64>, BodySegmentParameters, SegmentLengths)>,
    saved: Option<SavedStart>,
}

/// Where [`HoldStages::solve`] starts the fast solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// Cold, as the pipeline solves a posture's first frame.
    Cold,
    /// From this hold's last solution when it has one, else cold.
    Own,
    /// From whatever the solver solved last (another hold of the same structure), as the
    /// pipeline warm-starts a frame from the one before.
    Previous,
}

/// One solved static hold (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct HoldResult {
    /// The first frame's solution.
    pub frame: FrameResult,
    /// The first frame's static joint loads.
    pub loads: FrameLoads,
    /// The hand load \[kg\].
    pub load_kg: f64,
}

impl HoldStages {
    /// The motion and geometry of `posture` held still by `model`'s subject, as the pipeline's
    /// motion and geometry stages make them for a posture trial.
    pub fn new(model: &Model, posture: &Posture) -> Result<Self, PipelineError> {
        let postures = vec![*posture; STATIC_POSTURE_FRAMES];
        let mut motion =
            landmark_motion(model, &postures, STATIC_POSTURE_RATE_HZ, "static posture");
        add_hhc(&mut motion, model)?;
        let system = geometry_system(model, &model.frame(posture));
        Ok(Self {
            motion,
            system,
            zero_load: None,
            saved: None,
        })
    }

    /// The geometric part of the hold's equilibrium system.
    pub fn system(&self) -> &GeometrySystem {
        &self.system
    }

    /// Forget the saved solution: the next solve starts cold.
    pub fn forget_start(&mut self) {
        self.saved = None;
    }

    /// Solve the hold for `trial`'s load, hand force and parameters (its subject must be the
    /// one `model` is scaled to; its source is ignored) with `options`. `solver` and `problem`
    /// are reused buffers; `start` says where the fast solver starts.
    pub fn solve(
        &mut self,
        model: &Model,
        trial: &Trial,
        options: &SolveOptions,
        solver: &mut FastSolver,
        problem: &mut ForceProblem,
        start: Start,
    ) -> Result<HoldResult, PipelineError> {
        let opts = DynamicsOptions {
            cutoff_hz: trial.cutoff_hz,
            ..DynamicsOptions::default()
        };
        let subject = &trial.subject;
        let load_kg = match trial.load {
            Load::Kg(kg) => kg,
            Load::PercentOfStrength(_) => {
                let stale = self
                    .zero_load
                    .as_ref()
                    .is_none_or(|(c, _, _)| *c != trial.cutoff_hz);
                if stale {
                    let first =
                        inverse_dynamics(&self.motion, subject, 0.0, HandForce::ZERO, &opts)?;
                    self.zero_load = Some((trial.cutoff_hz, first.bsp, first.lengths));
                }
                let Some((_, bsp, lengths)) = &self.zero_load else {
                    unreachable!("filled above")
                };
                trial.load.kg(subject, bsp, lengths)?
            }
        };
        let id = inverse_dynamics(&self.motion, subject, load_kg, trial.hand_force, &opts)?;
        let loads = *id.static_loads.first().ok_or(PipelineError::Cancelled)?;
        assemble_from(
            model,
            &self.system,
            &external_loads(&loads),
            &trial.params,
            problem,
        );
        let fast = options.solver == SolverKind::Fast;
        match (start, &self.saved) {
            (Start::Own, Some(s)) if fast => solver.set_start(s),
            (Start::Previous, _) => {}
            _ => solver.reset(),
        }
        let s = solver
            .solve_selected(problem, options)
            .map_err(|source| PipelineError::Solve { frame: 1, source })?;
        self.saved = if fast { solver.saved_start() } else { None };
        let frame = frame_result(problem, &self.system, &trial.params, s);
        Ok(HoldResult {
            frame,
            loads,
            load_kg,
        })
    }
}
