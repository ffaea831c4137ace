//! One trial through every stage (docs/model.md §0): motion → geometry → inverse dynamics →
//! equilibrium system → muscle forces → summaries, with stage caching so that changing ϑ or a
//! bound re-runs only the solve, and changing the load or the hand force re-runs dynamics and
//! the solve.
//!
//! In: a [`Trial`] (subject, motion source, load, parameters). Out: an [`Evaluation`], or just
//! the solved frames ([`Pipeline::frames`], no copies) for a live view.
//!
//! Stages and caches: the motion stage (reach synthesis or a motion file, postures, geometry and
//! each frame's [`GeometrySystem`], the part of the equilibrium system that depends on the
//! geometry alone) re-runs only for a new subject or motion; dynamics for a new load or hand
//! force; the solve stage for new muscle parameters (ϑ, bounds, objective), and then it only
//! completes each frame's system ([`assemble_from`], no allocation) and solves it.
//!
//! Solving: by default with the warm-started fast solver ([`crate::solve::FastSolver`]). The
//! frames are cut into chunks of [`Pipeline::warm_start_chunk`] consecutive frames, each solved
//! in time order with the previous frame's solution as the warm start; on native targets the
//! chunks run in parallel (rayon). The chunks do not depend on the number of threads, so the
//! results equal the serial (and browser) ones bit for bit.

pub mod capable;
pub mod error;
pub mod evaluation;
pub mod hold;
pub mod progress;
pub mod trial;
mod window;

pub use crate::dynamics::Load;
pub use capable::{
    percent_capable, CapablePopulation, CapableShare, PercentCapable, PopulationSpec,
};
pub use error::PipelineError;
pub use evaluation::{summarise, windowed_torques, Evaluation, FrameResult, TrialSummary};
pub use hold::{HoldResult, HoldStages, Start};
pub use progress::Progress;
pub use trial::{
    MotionReport, MotionSource, ReachReport, Trial, STATIC_POSTURE_FRAMES, STATIC_POSTURE_RATE_HZ,
};

use crate::dynamics::{inverse_dynamics, DynamicsOptions, FrameLoads, HandForce, InverseDynamics};
use crate::equilibrium::{
    assemble_from, empty_problem, geometry_system, GeometrySystem, SystemParameters, N_UNKNOWNS,
};
use crate::math::Vec3;
use crate::model::asset::ModelAsset;
use crate::model::geometry::{GeometryFrame, Model, Posture};
use crate::model::rhythm::DickersonRhythm;
use crate::model::subject::Subject;
use crate::motion::gaps::GapReport;
use crate::motion::hand::place_hand_from_forearm;
use crate::motion::joint_centres::{add_hhc, HhcSource};
use crate::motion::postures_from_landmarks;
use crate::motion::reach::{landmark_motion, synthesize_reach, Phase};
use crate::motion::{load_motion_file_in, LandmarkMap, Motion};
use crate::solve::{FastSolver, ForceProblem, SolveOptions};
use evaluation::{external_loads, frame_result};

/// The motion stage's cache: landmarks (with HHC), postures, phases and the target point
/// (synthesized reaches), and how the motion was read.
#[derive(Debug)]
struct MotionStage {
    motion: Motion,
    postures: Vec<Posture>,
    phases: Option<Vec<Phase>>,
    target_point: Option<Vec3>,
    report: MotionReport,
}

/// The geometry stage's cache: each frame's geometry and the geometric part of its equilibrium
/// system.
#[derive(Debug, Default)]
struct GeometryStage {
    geometry: Vec<GeometryFrame>,
    systems: Vec<GeometrySystem>,
}

/// A paused evaluation's unfinished stage ([`PipelineError::Paused`]).
#[derive(Debug, Default)]
struct Partial {
    /// The geometry of the first frames.
    geometry: Option<GeometryStage>,
    /// The solved frames of the first chunks (whole chunks only).
    frames: Vec<FrameResult>,
}

/// Frames per warm-start chunk ([`Pipeline::warm_start_chunk`]).
pub const DEFAULT_WARM_START_CHUNK: usize = 16;

/// Staged evaluation with caches (module docs).
#[derive(Debug)]
pub struct Pipeline {
    trial: Trial,
    model: Model,
    motion: Option<MotionStage>,
    geometry: Option<GeometryStage>,
    dynamics: Option<(InverseDynamics, f64)>,
    solved: Option<Vec<FrameResult>>,
    /// What a paused evaluation ([`Progress::set_budget`]) has done of the stage it paused in:
    /// the first frames' geometry, or the first whole chunks of the solve.
    partial: Partial,
    /// Solver options (default [`SolveOptions::fast`]: the fast solver, warm-started within
    /// each chunk of frames; [`SolverKind::Clarabel`](crate::solve::SolverKind::Clarabel) solves every frame cold).
    pub solve_options: SolveOptions,
    /// Solve frames in parallel (native only; results are identical).
    pub parallel: bool,
    /// Frames per warm-start chunk: the frames of a trial are cut into consecutive chunks of
    /// this many, each solved in time order with the fast solver warm-started from the
    /// previous frame (docs/model.md §5.5: "the previous frame's solution may seed the next") and
    /// its first frame cold. Chunks are the unit of parallel work, and they do not depend on
    /// the number of threads, so parallel, serial and browser results are identical.
    pub warm_start_chunk: usize,
    /// Progress of the current evaluation and its cancel switch (give it a clone to watch or
    /// stop an evaluation from another thread; replace it with a fresh one for the next job).
    pub progress: Progress,
    /// Keep every frame's geometry and its geometric system (default). Off, for long trials in
    /// batch (`run`): each chunk's geometry is computed where it is solved and dropped, so the
    /// memory held per frame is the motion, dynamics and result only, and the evaluation has no
    /// geometry (nothing to draw); the results are the same bit for bit (the same arithmetic
    /// in the same chunks), but a change of ϑ recomputes the geometry.
    pub keep_geometry: bool,
}

/// What solving one chunk of frames needs: a borrow of the pipeline's stages.
struct ChunkJob<'a> {
    model: &'a Model,
    postures: &'a [Posture],
    loads: &'a [FrameLoads],
    /// Cached geometric systems, the first of them frame `first`'s (none: each frame's is made
    /// where it is solved).
    systems: Option<&'a [GeometrySystem]>,
    first: usize,
    params: &'a SystemParameters,
    opts: &'a SolveOptions,
    chunk: usize,
    progress: &'a Progress,
}

impl ChunkJob<'_> {
    /// Every chunk of the trial's `n` frames after those already in `done` (whole chunks,
    /// from a paused solve), appended to `done`: in time order, pausing between chunks when
    /// the progress has a budget; else all at once (in parallel on native targets when
    /// `parallel`).
    fn solve_all(
        &self,
        n: usize,
        done: &mut Vec<FrameResult>,
        parallel: bool,
    ) -> Result<(), PipelineError> {
        let chunk = self.chunk;
        let n_chunks = n.div_ceil(chunk);
        let first_chunk = done.len() / chunk;
        done.truncate(first_chunk * chunk);
        self.progress.start(n, done.len());
        if self.progress.is_budgeted() {
            for k in first_chunk..n_chunks {
                self.progress.check_pause()?;
                let frames = self.solve(k)?;
                self.progress.spend(frames.len());
                done.extend(frames);
            }
            return Ok(());
        }
        let solve_chunk = |k: usize| self.solve(k);
        #[cfg(not(target_arch = "wasm32"))]
        let results: Vec<Result<Vec<FrameResult>, PipelineError>> = if parallel {
            use rayon::prelude::*;
            (first_chunk..n_chunks)
                .into_par_iter()
                .map(solve_chunk)
                .collect()
        } else {
            (first_chunk..n_chunks).map(solve_chunk).collect()
        };
        #[cfg(target_arch = "wasm32")]
        let results: Vec<Result<Vec<FrameResult>, PipelineError>> = {
            let _ = parallel;
            (first_chunk..n_chunks).map(solve_chunk).collect()
        };
        for r in results {
            done.extend(r?);
        }
        Ok(())
    }

    /// Chunk `k` of the trial's frames in time order, warm-starting the fast solver
    /// ([`crate::solve::FastSolver`]); the problem buffer and the solver's workspace are reused.
    fn solve(&self, k: usize) -> Result<Vec<FrameResult>, PipelineError> {
        let mut solver = FastSolver::new();
        let mut problem = empty_problem();
        let n = self.postures.len();
        let frames = k * self.chunk..(k * self.chunk + self.chunk).min(n);
        let mut out = Vec::with_capacity(frames.len());
        for i in frames {
            self.progress.check()?;
            let cached = self
                .systems
                .and_then(|c| i.checked_sub(self.first).and_then(|j| c.get(j)));
            let system = frame_system(self.model, cached, &self.postures[i]);
            let system = system.as_ref();
            let ext = external_loads(&self.loads[i]);
            assemble_from(self.model, system, &ext, self.params, &mut problem);
            let s = solver
                .solve_selected(&problem, self.opts)
                .map_err(|source| PipelineError::Solve {
                    frame: i + 1,
                    source,
                })?;
            out.push(frame_result(&problem, system, self.params, s));
            self.progress.frame_done();
        }
        Ok(out)
    }
}

impl Pipeline {
    /// A pipeline for a trial, with the built-in model asset.
    pub fn new(trial: Trial) -> Result<Self, PipelineError> {
        Self::with_asset(trial, ModelAsset::default_asset()?)
    }

    /// A pipeline for a trial with this model asset (`shoulderlab pose --asset`).
    pub fn with_asset(trial: Trial, asset: ModelAsset) -> Result<Self, PipelineError> {
        trial.subject.validate()?;
        trial.params.validate()?;
        let model = Self::model_for(asset, &trial);
        Ok(Self {
            trial,
            model,
            motion: None,
            geometry: None,
            dynamics: None,
            solved: None,
            partial: Partial::default(),
            solve_options: SolveOptions::fast(),
            parallel: true,
            warm_start_chunk: DEFAULT_WARM_START_CHUNK,
            progress: Progress::new(),
            keep_geometry: true,
        })
    }

    /// The model of `trial`'s subject (scaled) and rhythm form, from `asset`.
    pub fn model_for(asset: ModelAsset, trial: &Trial) -> Model {
        let scale = trial.subject.scale_factor(&asset);
        let mut model = Model::new(asset, scale);
        model.rhythm = Box::new(DickersonRhythm {
            alpha_c: trial.alpha_c,
        });
        model
    }

    /// The model (scaled to the subject).
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The trial.
    pub fn trial(&self) -> &Trial {
        &self.trial
    }

    /// Forget the solve stage (and what a paused solve had done).
    fn drop_solved(&mut self) {
        self.solved = None;
        self.partial.frames.clear();
    }

    /// Forget the geometry stage (and what a paused one had done).
    fn drop_geometry(&mut self) {
        self.geometry = None;
        self.partial.geometry = None;
    }

    /// Change the muscle parameters: only the solve re-runs.
    pub fn set_params(&mut self, params: SystemParameters) -> Result<(), PipelineError> {
        params.validate()?;
        if params != self.trial.params {
            self.trial.params = params;
            self.drop_solved();
        }
        Ok(())
    }

    /// Change the solver options: the solve re-runs when they differ.
    pub fn set_solve_options(&mut self, options: SolveOptions) {
        if options != self.solve_options {
            self.solve_options = options;
            self.drop_solved();
        }
    }

    /// Change the load: dynamics and the solve re-run.
    pub fn set_load(&mut self, load: Load) {
        if load != self.trial.load {
            self.trial.load = load;
            self.dynamics = None;
            self.drop_solved();
        }
    }

    /// Change the external hand force: dynamics and the solve re-run.
    pub fn set_hand_force(&mut self, hand_force: HandForce) {
        if hand_force != self.trial.hand_force {
            self.trial.hand_force = hand_force;
            self.dynamics = None;
            self.drop_solved();
        }
    }

    /// Change the motion source: everything re-runs.
    pub fn set_source(&mut self, source: MotionSource) {
        if source != self.trial.source {
            self.trial.source = source;
            self.motion = None;
            self.drop_geometry();
            self.dynamics = None;
            self.drop_solved();
        }
    }

    /// Change the subject: everything re-runs.
    pub fn set_subject(&mut self, subject: Subject) -> Result<(), PipelineError> {
        subject.validate()?;
        if subject != self.trial.subject {
            self.trial.subject = subject;
            let asset = self.model.asset.clone();
            self.model = Self::model_for(asset, &self.trial);
            self.motion = None;
            self.drop_geometry();
            self.dynamics = None;
            self.drop_solved();
        }
        Ok(())
    }

    /// Which stages are cached: (motion and geometry, dynamics, solve).
    pub fn cached(&self) -> (bool, bool, bool) {
        (
            self.motion.is_some() && self.geometry.is_some(),
            self.dynamics.is_some(),
            self.solved.is_some(),
        )
    }

    fn ensure_motion(&mut self) -> Result<&MotionStage, PipelineError> {
        if self.motion.is_none() {
            self.progress.check()?;
            self.motion = Some(self.read_motion()?);
        }
        self.motion.as_ref().ok_or(PipelineError::Cancelled)
    }

    /// The motion stage: a synthesized reach or a file, HHC, postures.
    fn read_motion(&self) -> Result<MotionStage, PipelineError> {
        let mut report = MotionReport {
            gaps: GapReport::default(),
            unit_note: None,
            implausible: Vec::new(),
            hhc: HhcSource::Given,
            reach: None,
            axes: None,
            hand: None,
        };
        let (mut motion, postures, phases, target_point) = match &self.trial.source {
            MotionSource::Reach { target, timing } => {
                let t = synthesize_reach(&self.model, target, timing)?;
                report.reach = Some(ReachReport {
                    target_point: t.target_point,
                    d_max_m: t.d_max_m,
                    torso_lean: t.torso_lean,
                    torso_twist: t.torso_twist,
                });
                (
                    t.motion,
                    Some(t.postures),
                    Some(t.phases),
                    Some(t.target_point),
                )
            }
            MotionSource::File {
                path,
                landmarks,
                max_gap_frames,
                axes,
            } => {
                let map = match landmarks {
                    Some(p) => LandmarkMap::from_config_file(p)?,
                    None => LandmarkMap::default(),
                };
                let loaded = load_motion_file_in(path, &map, *max_gap_frames, *axes)?;
                report.gaps = loaded.gaps;
                report.unit_note = loaded.unit_note;
                report.implausible = loaded.implausible;
                report.axes = Some(loaded.axes);
                (loaded.motion, None, None, None)
            }
            MotionSource::Motion(m) => (m.clone(), None, None, None),
            MotionSource::Posture(p) => {
                let postures = vec![*p; STATIC_POSTURE_FRAMES];
                let motion = landmark_motion(
                    &self.model,
                    &postures,
                    STATIC_POSTURE_RATE_HZ,
                    "static posture",
                );
                (motion, Some(postures), None, None)
            }
        };
        // A capture without hand markers: the hand from the forearm (reported, never silent).
        if matches!(
            self.trial.source,
            MotionSource::File { .. } | MotionSource::Motion(_)
        ) {
            report.hand = place_hand_from_forearm(&mut motion, self.trial.subject.sex)?;
        }
        report.hhc = add_hhc(&mut motion, &self.model)?;
        let postures = match postures {
            Some(p) => p,
            None => postures_from_landmarks(&motion)?,
        };
        Ok(MotionStage {
            motion,
            postures,
            phases,
            target_point,
            report,
        })
    }

    fn ensure_geometry(&mut self) -> Result<(), PipelineError> {
        self.ensure_motion()?;
        if self.geometry.is_some() {
            return Ok(());
        }
        self.progress.check()?;
        let Some(m) = &self.motion else {
            return Ok(());
        };
        // Frame by frame, so that a budgeted evaluation can pause between frames and go on.
        let stage = self
            .partial
            .geometry
            .get_or_insert_with(GeometryStage::default);
        for p in &m.postures[stage.geometry.len()..] {
            self.progress.check_pause()?;
            let g = self.model.frame(p);
            stage.systems.push(geometry_system(&self.model, &g));
            stage.geometry.push(g);
            self.progress.spend(1);
        }
        self.geometry = self.partial.geometry.take();
        Ok(())
    }

    fn ensure_dynamics(&mut self) -> Result<(), PipelineError> {
        self.ensure_motion()?;
        if self.dynamics.is_some() {
            return Ok(());
        }
        self.progress.check()?;
        let Some(m) = &self.motion else {
            return Ok(());
        };
        let opts = DynamicsOptions {
            cutoff_hz: self.trial.cutoff_hz,
            ..DynamicsOptions::default()
        };
        let subject = &self.trial.subject;
        let load_kg = match self.trial.load {
            Load::Kg(kg) => kg,
            Load::PercentOfStrength(_) => {
                let first = inverse_dynamics(&m.motion, subject, 0.0, HandForce::ZERO, &opts)?;
                self.trial.load.kg(subject, &first.bsp, &first.lengths)?
            }
        };
        let id = inverse_dynamics(&m.motion, subject, load_kg, self.trial.hand_force, &opts)?;
        self.dynamics = Some((id, load_kg));
        Ok(())
    }

    /// The inverse dynamics of the trial and its load mass \[kg\], running only the motion and
    /// dynamics stages (no geometry, no solve): what `shoulderlab torques` prints.
    pub fn dynamics(&mut self) -> Result<(&InverseDynamics, f64), PipelineError> {
        self.ensure_dynamics()?;
        let (id, kg) = self.dynamics.as_ref().ok_or(PipelineError::Cancelled)?;
        Ok((id, *kg))
    }

    /// The landmark trajectories of the trial (with HHC), running the motion stage only.
    pub fn motion(&mut self) -> Result<&Motion, PipelineError> {
        Ok(&self.ensure_motion()?.motion)
    }

    /// The phases of a synthesized reach (None for a motion file), running the motion stage
    /// only.
    pub fn phases(&mut self) -> Result<Option<&[Phase]>, PipelineError> {
        Ok(self.ensure_motion()?.phases.as_deref())
    }

    /// How the motion was read (gaps, unit, HHC), running the motion stage only.
    pub fn motion_report(&mut self) -> Result<&MotionReport, PipelineError> {
        Ok(&self.ensure_motion()?.report)
    }

    /// The stages a frame's system is made from: the geometry (cached when it is kept) or only
    /// the motion, and the dynamics.
    fn ensure_system_stages(&mut self) -> Result<(), PipelineError> {
        if self.keep_geometry {
            self.ensure_geometry()?;
        } else {
            self.ensure_motion()?;
        }
        self.ensure_dynamics()
    }

    /// The joint loads the solve balances: dynamic or static, as the trial asks.
    fn loads_of<'a>(&self, id: &'a InverseDynamics) -> &'a [FrameLoads] {
        if self.trial.dynamic {
            &id.dynamic_loads
        } else {
            &id.static_loads
        }
    }

    /// A job solving chunks of `postures` with the trial's loads, parameters and options;
    /// `systems` are cached geometric systems from frame `first` on, if any.
    fn chunk_job<'a>(
        &'a self,
        postures: &'a [Posture],
        id: &'a InverseDynamics,
        systems: Option<&'a [GeometrySystem]>,
        first: usize,
    ) -> ChunkJob<'a> {
        ChunkJob {
            model: &self.model,
            postures,
            loads: self.loads_of(id),
            systems,
            first,
            params: &self.trial.params,
            opts: &self.solve_options,
            chunk: self.warm_start_chunk.max(1),
            progress: &self.progress,
        }
    }

    fn ensure_solved(&mut self) -> Result<(), PipelineError> {
        self.ensure_system_stages()?;
        if let Some(frames) = &self.solved {
            self.progress.start(frames.len(), frames.len());
            return Ok(());
        }
        // A paused solve goes on after its last whole chunk.
        let mut done = std::mem::take(&mut self.partial.frames);
        let (Some(MotionStage { postures, .. }), Some((id, _))) = (&self.motion, &self.dynamics)
        else {
            return Ok(());
        };
        // The cached systems, or none: each frame's is then made where it is solved.
        let job = self.chunk_job(
            postures,
            id,
            self.geometry.as_ref().map(|g| g.systems.as_slice()),
            0,
        );
        let solved = job.solve_all(postures.len(), &mut done, self.parallel);
        match solved {
            Ok(()) => self.solved = Some(done),
            // A pause keeps its whole chunks; any other error (or a cancel) keeps nothing.
            Err(e) => {
                if matches!(e, PipelineError::Paused) {
                    self.partial.frames = done;
                }
                return Err(e);
            }
        }
        Ok(())
    }

    /// The assembled system of frame `i` (0-based) for inspection (`run --dump-system`).
    pub fn system(&mut self, i: usize) -> Result<Option<ForceProblem>, PipelineError> {
        self.ensure_system_stages()?;
        let (Some(m), Some((id, _))) = (&self.motion, &self.dynamics) else {
            return Ok(None);
        };
        let (Some(posture), Some(l)) = (m.postures.get(i), self.loads_of(id).get(i)) else {
            return Ok(None);
        };
        let cached = self.geometry.as_ref().and_then(|g| g.systems.get(i));
        let system = frame_system(&self.model, cached, posture);
        let g = system.as_ref();
        let mut problem = empty_problem();
        assemble_from(
            &self.model,
            g,
            &external_loads(l),
            &self.trial.params,
            &mut problem,
        );
        Ok(Some(problem))
    }

    /// The solved frames, running the stages that are not cached; unlike
    /// [`Pipeline::evaluate`] nothing is copied (for live use after a parameter change).
    pub fn frames(&mut self) -> Result<&[FrameResult], PipelineError> {
        self.ensure_solved()?;
        Ok(self.solved.as_deref().unwrap_or_default())
    }

    /// Run the stages that are not cached and return the evaluation.
    pub fn evaluate(&mut self) -> Result<Evaluation, PipelineError> {
        self.ensure_solved()?;
        let (Some(m), Some((id, load_kg)), Some(frames)) =
            (&self.motion, &self.dynamics, &self.solved)
        else {
            unreachable!("ensure_solved fills every stage")
        };
        let (summary, fmax_n) = self.summary_of(m, id, *load_kg, frames)?;
        let geometry = self
            .geometry
            .as_ref()
            .map(|g| g.geometry.clone())
            .unwrap_or_default();
        Ok(Evaluation {
            target_point: m.target_point,
            times_s: m.motion.times_s.clone(),
            phases: m.phases.clone(),
            girdle: self.girdles(&m.postures),
            postures: m.postures.clone(),
            geometry,
            dynamics: id.clone(),
            frames: frames.clone(),
            summary,
            fmax_n,
            hand_force: self.trial.hand_force,
            axes: m.report.axes.clone(),
            hand: m.report.hand.clone(),
        })
    }

    /// As [`Pipeline::evaluate`], moving the stages' results into the evaluation instead of
    /// copying them (half the memory for a long trial in batch); the pipeline's caches are
    /// empty afterwards, so a later call runs every stage again.
    pub fn take_evaluation(&mut self) -> Result<Evaluation, PipelineError> {
        self.ensure_solved()?;
        let (Some(m), Some((id, load_kg)), Some(frames)) =
            (self.motion.take(), self.dynamics.take(), self.solved.take())
        else {
            unreachable!("ensure_solved fills every stage")
        };
        let geometry = self.geometry.take().map(|g| g.geometry).unwrap_or_default();
        let (summary, fmax_n) = self.summary_of(&m, &id, load_kg, &frames)?;
        Ok(Evaluation {
            target_point: m.target_point,
            times_s: m.motion.times_s,
            phases: m.phases,
            girdle: self.girdles(&m.postures),
            postures: m.postures,
            geometry,
            dynamics: id,
            frames,
            summary,
            fmax_n,
            hand_force: self.trial.hand_force,
            axes: m.report.axes,
            hand: m.report.hand,
        })
    }

    /// The shoulder girdle of each posture as the model places it (the rhythm, then the
    /// ribcage constraint; docs/model.md §4.3).
    pub(crate) fn girdles(&self, postures: &[Posture]) -> Vec<crate::model::rhythm::Girdle> {
        postures.iter().map(|p| self.model.pose(p).1).collect()
    }

    /// The trial's summary over its exertion window (an empty window is an error).
    fn summary_of(
        &self,
        m: &MotionStage,
        id: &InverseDynamics,
        load_kg: f64,
        frames: &[FrameResult],
    ) -> Result<(TrialSummary, Vec<f64>), PipelineError> {
        let times = &m.motion.times_s;
        let (first_s, last_s) = (
            times.first().copied().unwrap_or(0.0),
            times.last().copied().unwrap_or(0.0),
        );
        let window = self
            .trial
            .exertion_window(times)
            .filter(|w| !w.indices(times).is_empty())
            .ok_or_else(|| PipelineError::EmptyWindow {
                window: self
                    .trial
                    .window
                    .map_or_else(|| "(none)".to_string(), |w| w.to_string()),
                first_s,
                last_s,
            })?;
        let (summary, fmax_n) = summarise(
            &self.model,
            &self.trial,
            times,
            m.target_point,
            id,
            load_kg,
            frames,
            window,
        );
        debug_assert_eq!(
            frames.first().map(|f| f.x.len()),
            Some(N_UNKNOWNS).filter(|_| !frames.is_empty())
        );
        Ok((summary, fmax_n))
    }
}

/// A frame's geometric system: the cached one, or made from its posture (when the pipeline keeps
/// no geometry, [`Pipeline::keep_geometry`]).
fn frame_system<'a>(
    model: &Model,
    cached: Option<&'a GeometrySystem>,
    posture: &Posture,
) -> std::borrow::Cow<'a, GeometrySystem> {
    match cached {
        Some(g) => std::borrow::Cow::Borrowed(g),
        None => std::borrow::Cow::Owned(geometry_system(model, &model.frame(posture))),
    }
}
