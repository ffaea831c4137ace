//! One trial through every stage (MODEL.md §0): motion → geometry → inverse dynamics →
//! equilibrium system → muscle forces → summaries, with stage caching so that changing ϑ or a
//! bound re-runs only the solve, and changing the load re-runs dynamics and the solve.
//!
//! In: a [`Trial`] (subject, motion source, load, parameters). Out: an [`Evaluation`], or just
//! the solved frames ([`Pipeline::frames`], no copies) for a live view.
//!
//! Stages and caches: the motion stage (reach synthesis or a motion file, postures, geometry and
//! each frame's [`GeometrySystem`], the part of the equilibrium system that depends on the
//! geometry alone) re-runs only for a new subject or motion; dynamics for a new load; the solve
//! stage for new muscle parameters (ϑ, bounds, objective), and then it only completes each
//! frame's system ([`assemble_from`], no allocation) and solves it.
//!
//! Solving: by default with the warm-started fast solver ([`crate::solve::FastSolver`]). The
//! frames are cut into chunks of [`Pipeline::warm_start_chunk`] consecutive frames, each solved
//! in time order with the previous frame's solution as the warm start; on native targets the
//! chunks run in parallel (rayon). The chunks do not depend on the number of threads, so the
//! results equal the serial (and browser) ones bit for bit.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use crate::dynamics::{
    inverse_dynamics, load_from_strength_percent, DynamicsError, DynamicsOptions, InverseDynamics,
    TorqueSummary,
};
use crate::effort::{effort_eq7, effort_eq8, EffortInputs};
use crate::math::{Euler321, Rot, Vec3};
use crate::model::asset::{AssetError, ModelAsset, N_ELEMENTS};
use crate::model::geometry::{GeometryFrame, Model, Posture};
use crate::model::rhythm::{AlphaCForm, DickersonRhythm};
use crate::model::subject::{Subject, SubjectError};
use crate::motion::joint_centres::{add_hhc, sternum_frame};
use crate::motion::reach::{synthesize_reach, Phase, ReachError, ReachTiming, Target};
use crate::motion::{load_motion_file, LandmarkMap, Motion, MotionError, DEFAULT_MAX_GAP_FRAMES};
use crate::solve::equilibrium::{
    assemble_from, empty_problem, geometry_system, ExternalLoads, GeometrySystem, ParameterError,
    SystemParameters, GH, N_UNKNOWNS, ROW_NAMES,
};
use crate::solve::{
    solve_with, FastSolver, ForceProblem, SolveError, SolveOptions, SolveStatus, SolverKind,
};

/// Where a trial's motion comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionSource {
    /// A synthesized reach (MODEL.md §2.3).
    Reach {
        /// Target.
        target: Target,
        /// Timing.
        timing: ReachTiming,
    },
    /// A motion file (TRC, C3D, CSV), with optional marker-name overrides.
    File {
        /// The file.
        path: PathBuf,
        /// Landmark config (TOML), if any.
        landmarks: Option<PathBuf>,
    },
    /// Landmark trajectories already in memory.
    Motion(Motion),
}

/// The hand load.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub enum Load {
    /// A mass [kg].
    Kg(f64),
    /// A percentage of the subject's static shoulder strength (MODEL.md §2.2).
    PercentOfStrength(f64),
}

/// A trial: everything that defines one evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Subject.
    pub subject: Subject,
    /// Motion source.
    pub source: MotionSource,
    /// Hand load.
    pub load: Load,
    /// Muscle model parameters (ϑ, bounds, disabled elements, objective).
    pub params: SystemParameters,
    /// Clavicle α_c form of the rhythm.
    pub alpha_c: AlphaCForm,
    /// Solve against the dynamic (true) or static loads.
    pub dynamic: bool,
}

impl Trial {
    /// A synthesized reach with the subject's default parameters.
    pub fn reach(subject: Subject, target: Target, load: Load) -> Self {
        let params = SystemParameters::for_strength(subject.strength_nm);
        Self {
            subject,
            source: MotionSource::Reach {
                target,
                timing: ReachTiming::default(),
            },
            load,
            params,
            alpha_c: AlphaCForm::Decision,
            dynamic: true,
        }
    }
}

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
    /// [`Progress::cancel`] was called while the trial was being evaluated. The stages that
    /// finished stay cached; the solve stage is left empty (nothing half-solved is kept).
    #[error(
        "the evaluation was cancelled before every frame was solved (a newer request replaced it)"
    )]
    Cancelled,
    /// The solver refused a problem (a bug rather than bad input).
    #[error("frame {frame}: {source}")]
    Solve {
        /// Frame (1-based).
        frame: usize,
        /// Cause.
        source: SolveError,
    },
}

/// The solved state of one frame (MODEL.md §5.6).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameResult {
    /// The 60 unknowns (ordering in [`crate::solve::equilibrium`]).
    pub x: Vec<f64>,
    /// Normalised muscle force f / F_max (nMFP, eq 4.2), 38 values (0 for disabled elements).
    pub nmfp: Vec<f64>,
    /// Force of the humeral head on the glenoid in glenoid coordinates [N]: (compression along
    /// n_g, superior shear, anterior shear).
    pub gh_force_glenoid: [f64; 3],
    /// Solver status.
    pub status: SolveStatus,
    /// Relative equilibrium residual.
    pub relative_residual: f64,
    /// Equality rows that cannot be met (infeasible frames): (row name, residual).
    pub infeasible_rows: Vec<(&'static str, f64)>,
    /// The solver whose answer this is (Clarabel also where the fast solver fell back to it).
    pub solver: SolverKind,
}

/// Per-trial summaries (MODEL.md §8).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TrialSummary {
    /// Hand load [kg].
    pub load_kg: f64,
    /// Dynamic resultant shoulder torque summary.
    pub dynamic: TorqueSummary,
    /// Static resultant shoulder torque summary.
    pub static_: TorqueSummary,
    /// Effort by eq 7 (0–10 Borg CR-10, raw regression value), synthesized reaches only.
    pub effort_eq7: Option<f64>,
    /// Effort by eq 8 (0–10 Borg CR-10, raw regression value), synthesized reaches only.
    pub effort_eq8: Option<f64>,
    /// Frames not solved (infeasible or not converged).
    pub infeasible_frames: usize,
    /// Largest relative equilibrium residual of the solved frames.
    pub max_residual: f64,
    /// Peak nMFP per element over the trial (solved frames).
    pub peak_nmfp: Vec<f64>,
    /// Mean nMFP per element in the hold window (midpoint ± 0.5 s; MODEL.md §7).
    pub hold_nmfp: Vec<f64>,
}

/// Everything a user reads about one trial.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// The reach target [m], lab frame (synthesized reaches only).
    pub target_point: Option<Vec3>,
    /// Sample times [s].
    pub times_s: Vec<f64>,
    /// Phase of each frame (synthesized reaches only).
    pub phases: Option<Vec<Phase>>,
    /// Posture of each frame.
    pub postures: Vec<Posture>,
    /// Geometry of each frame.
    pub geometry: Vec<GeometryFrame>,
    /// Inverse dynamics (dynamic and static).
    pub dynamics: InverseDynamics,
    /// Solved frames.
    pub frames: Vec<FrameResult>,
    /// Summaries.
    pub summary: TrialSummary,
    /// Maximum isometric force of each element [N] (the bounds used).
    pub fmax_n: Vec<f64>,
}

/// Posture angles from landmark trajectories (files): humerus from HHC, EJC, WJC in the sternum
/// frame (SCJ or IJ, C7, L5S1; the lab axes when they are missing), elbow flexion from the
/// humerus and forearm axes, torso lean from the sternum frame's tilt. Forearm rotation is not
/// measured by these landmarks and is 0.
pub fn postures_from_landmarks(motion: &Motion) -> Result<Vec<Posture>, MotionError> {
    let get = |n: &str| motion.landmarks.get(n);
    let need = |n: &str| {
        get(n).ok_or_else(|| MotionError::MissingLandmark {
            file: motion.source.clone(),
            landmark: n.to_string(),
            looked_for: format!("{n:?}"),
        })
    };
    let (hhc, ejc, wjc) = (need("HHC")?, need("EJC")?, need("WJC")?);
    // The sternum frame's directions need a midline point: IJ first (SCJ is the right joint).
    let origin = get("IJ").or_else(|| get("SCJ"));
    let (c7, l5) = (get("C7"), get("L5S1"));
    let mut out = Vec::with_capacity(motion.len());
    let mut prev_z: Option<Vec3> = None;
    let mut prev_alpha = 0.0;
    for i in 0..motion.len() {
        let sternum = match (origin, c7) {
            (Some(o), Some(c)) => {
                sternum_frame(&o[i], &c[i], l5.map(|l| &l[i])).unwrap_or_else(Rot::identity)
            }
            _ => Rot::identity(),
        };
        let xh = (ejc[i] - hhc[i]).try_normalize(1e-9);
        let xf = (wjc[i] - ejc[i]).try_normalize(1e-9);
        let (Some(xh), Some(xf)) = (xh, xf) else {
            return Err(MotionError::Invalid {
                file: motion.source.clone(),
                message: format!(
                    "frame {}: HHC, EJC and WJC coincide; the arm axes are undefined",
                    i + 1
                ),
            });
        };
        let c = xh.cross(&xf);
        let z = if c.norm() > 0.05 {
            c.normalize()
        } else {
            // Nearly straight elbow: keep the previous flexion axis (or the lateral lab axis).
            let p = prev_z.unwrap_or_else(|| sternum.column(0).into_owned());
            (p - xh * p.dot(&xh))
                .try_normalize(1e-9)
                .unwrap_or_else(|| xh.cross(&Vec3::y()).normalize())
        };
        prev_z = Some(z);
        let y = z.cross(&xh);
        let hum = Euler321::from_rot_near(
            &(sternum.transpose() * Rot::from_columns(&[xh, y, z])),
            prev_alpha,
        );
        prev_alpha = hum.alpha;
        let elbow = xh.dot(&xf).clamp(-1.0, 1.0).acos();
        let sz = sternum.column(2).into_owned();
        let lean = sz.z.clamp(-1.0, 1.0).acos();
        let azimuth = if lean > 1e-9 { sz.x.atan2(sz.y) } else { 0.0 };
        out.push(Posture {
            humerus: hum,
            elbow_flexion: elbow,
            forearm_rotation: 0.0,
            torso_flexion: lean,
            torso_azimuth: azimuth,
        });
    }
    Ok(out)
}

/// The loads the muscles must balance in one frame (MODEL.md §5.2 right-hand side).
fn external_loads(l: &crate::dynamics::FrameLoads) -> ExternalLoads {
    ExternalLoads {
        shoulder_force: l.shoulder.force_lab,
        shoulder_moment: l.shoulder.moment_lab,
        elbow_flexion_torque: l.elbow_flexion_torque_nm,
    }
}

/// One frame's [`FrameResult`] from its solution (MODEL.md §5.6).
fn frame_result(
    problem: &ForceProblem,
    system: &GeometrySystem,
    params: &SystemParameters,
    s: crate::solve::Solution,
) -> FrameResult {
    let nmfp = (0..N_ELEMENTS)
        .map(|k| {
            if problem.upper[k] > 0.0 {
                s.x[k] / problem.upper[k]
            } else {
                0.0
            }
        })
        .collect();
    let gf = system.glenoid.with_multiplier(params.stability_multiplier);
    // J_gh = −G: the head's force on the glenoid.
    let j = -Vec3::new(s.x[GH], s.x[GH + 1], s.x[GH + 2]);
    FrameResult {
        nmfp,
        gh_force_glenoid: [
            j.dot(&gf.compression),
            j.dot(&gf.superior),
            j.dot(&gf.anterior),
        ],
        status: s.status,
        relative_residual: s.relative_residual,
        infeasible_rows: s
            .infeasibility
            .map(|inf| inf.rows.iter().map(|(r, v)| (ROW_NAMES[*r], *v)).collect())
            .unwrap_or_default(),
        solver: s.solver,
        x: s.x.data.into(),
    }
}

/// Mean of `values` over the hold window: the middle second of the trial (midpoint ± 0.5 s,
/// MODEL.md §7).
pub fn hold_window_mean(times_s: &[f64], values: &[f64]) -> f64 {
    let (Some(first), Some(last)) = (times_s.first(), times_s.last()) else {
        return f64::NAN;
    };
    let mid = 0.5 * (first + last);
    let sel: Vec<f64> = times_s
        .iter()
        .zip(values)
        .filter(|(t, _)| (**t - mid).abs() <= 0.5 + 1e-9)
        .map(|(_, v)| *v)
        .collect();
    sel.iter().sum::<f64>() / sel.len() as f64
}

/// The motion stage's cache: landmarks, postures, phases (synthesized reaches), geometry, the
/// target point and each frame's geometric part of the equilibrium system.
type MotionStage = (
    Motion,
    Vec<Posture>,
    Option<Vec<Phase>>,
    Vec<GeometryFrame>,
    Option<Vec3>,
    Vec<GeometrySystem>,
);

/// Frames per warm-start chunk ([`Pipeline::warm_start_chunk`]).
pub const DEFAULT_WARM_START_CHUNK: usize = 16;

/// How far an evaluation has got, and a way to stop it: a live view that re-solves after every
/// slider move cancels the solve in flight. Clones share the same state, so one clone can be
/// given to [`Pipeline::progress`] and another read or cancelled from another thread.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    cancel: Arc<AtomicBool>,
    frames_done: Arc<AtomicUsize>,
    frames_total: Arc<AtomicUsize>,
}

impl Progress {
    /// Not cancelled, nothing solved.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stop the evaluation at the next frame (or stage): it returns
    /// [`PipelineError::Cancelled`]. Cancelling is permanent for this progress and its clones.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether [`Progress::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// (frames solved, frames to solve) of the solve stage; (0, 0) before it starts, and
    /// both equal to the trial's frame count once the solve is done or was cached.
    pub fn frames(&self) -> (usize, usize) {
        (
            self.frames_done.load(Ordering::Relaxed),
            self.frames_total.load(Ordering::Relaxed),
        )
    }

    fn check(&self) -> Result<(), PipelineError> {
        if self.is_cancelled() {
            Err(PipelineError::Cancelled)
        } else {
            Ok(())
        }
    }

    fn start(&self, total: usize, done: usize) {
        self.frames_total.store(total, Ordering::Relaxed);
        self.frames_done.store(done, Ordering::Relaxed);
    }
}

/// Staged evaluation with caches (module docs).
#[derive(Debug)]
pub struct Pipeline {
    trial: Trial,
    model: Model,
    motion: Option<MotionStage>,
    dynamics: Option<(InverseDynamics, f64)>,
    solved: Option<Vec<FrameResult>>,
    /// Solver options (default [`SolveOptions::fast`]: the fast solver, warm-started within
    /// each chunk of frames; [`SolverKind::Clarabel`] solves every frame cold).
    pub solve_options: SolveOptions,
    /// Solve frames in parallel (native only; results are identical).
    pub parallel: bool,
    /// Frames per warm-start chunk: the frames of a trial are cut into consecutive chunks of
    /// this many, each solved in time order with the fast solver warm-started from the
    /// previous frame (MODEL.md §5.5: "the previous frame's solution may seed the next") and
    /// its first frame cold. Chunks are the unit of parallel work, and they do not depend on
    /// the number of threads, so parallel, serial and browser results are identical.
    pub warm_start_chunk: usize,
    /// Progress of the current evaluation and its cancel switch (give it a clone to watch or
    /// stop an evaluation from another thread; replace it with a fresh one for the next job).
    pub progress: Progress,
}

impl Pipeline {
    /// A pipeline for a trial, with the built-in model asset.
    pub fn new(trial: Trial) -> Result<Self, PipelineError> {
        trial.subject.validate()?;
        trial.params.validate()?;
        let asset = ModelAsset::default_asset()?;
        let model = Self::model_for(asset, &trial);
        Ok(Self {
            trial,
            model,
            motion: None,
            dynamics: None,
            solved: None,
            solve_options: SolveOptions::fast(),
            parallel: true,
            warm_start_chunk: DEFAULT_WARM_START_CHUNK,
            progress: Progress::new(),
        })
    }

    fn model_for(asset: ModelAsset, trial: &Trial) -> Model {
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

    /// Change the muscle parameters: only the solve re-runs.
    pub fn set_params(&mut self, params: SystemParameters) -> Result<(), PipelineError> {
        params.validate()?;
        if params != self.trial.params {
            self.trial.params = params;
            self.solved = None;
        }
        Ok(())
    }

    /// Change the load: dynamics and the solve re-run.
    pub fn set_load(&mut self, load: Load) {
        if load != self.trial.load {
            self.trial.load = load;
            self.dynamics = None;
            self.solved = None;
        }
    }

    /// Change the motion source: everything re-runs.
    pub fn set_source(&mut self, source: MotionSource) {
        if source != self.trial.source {
            self.trial.source = source;
            self.motion = None;
            self.dynamics = None;
            self.solved = None;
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
            self.dynamics = None;
            self.solved = None;
        }
        Ok(())
    }

    /// Which stages are cached: (motion and geometry, dynamics, solve).
    pub fn cached(&self) -> (bool, bool, bool) {
        (
            self.motion.is_some(),
            self.dynamics.is_some(),
            self.solved.is_some(),
        )
    }

    fn ensure_motion(&mut self) -> Result<(), PipelineError> {
        if self.motion.is_some() {
            return Ok(());
        }
        self.progress.check()?;
        let (mut motion, postures, phases, target_point) = match &self.trial.source {
            MotionSource::Reach { target, timing } => {
                let t = synthesize_reach(&self.model, target, timing)?;
                (
                    t.motion,
                    Some(t.postures),
                    Some(t.phases),
                    Some(t.target_point),
                )
            }
            MotionSource::File { path, landmarks } => {
                let map = match landmarks {
                    Some(p) => LandmarkMap::from_config_file(p)?,
                    None => LandmarkMap::default(),
                };
                let motion = load_motion_file(path, &map, DEFAULT_MAX_GAP_FRAMES)?.motion;
                (motion, None, None, None)
            }
            MotionSource::Motion(m) => (m.clone(), None, None, None),
        };
        add_hhc(&mut motion, &self.model)?;
        let postures = match postures {
            Some(p) => p,
            None => postures_from_landmarks(&motion)?,
        };
        let geometry: Vec<GeometryFrame> = postures.iter().map(|p| self.model.frame(p)).collect();
        let systems = geometry
            .iter()
            .map(|g| geometry_system(&self.model, g))
            .collect();
        self.motion = Some((motion, postures, phases, geometry, target_point, systems));
        Ok(())
    }

    fn ensure_dynamics(&mut self) -> Result<(), PipelineError> {
        self.ensure_motion()?;
        if self.dynamics.is_some() {
            return Ok(());
        }
        self.progress.check()?;
        let Some((motion, ..)) = &self.motion else {
            return Ok(());
        };
        let opts = DynamicsOptions::default();
        let subject = &self.trial.subject;
        let load_kg = match self.trial.load {
            Load::Kg(kg) => kg,
            Load::PercentOfStrength(p) => {
                let first = inverse_dynamics(motion, subject, 0.0, &opts)?;
                load_from_strength_percent(subject, &first.bsp, &first.lengths, p)?.load_kg
            }
        };
        let id = inverse_dynamics(motion, subject, load_kg, &opts)?;
        self.dynamics = Some((id, load_kg));
        Ok(())
    }

    fn ensure_solved(&mut self) -> Result<(), PipelineError> {
        self.ensure_dynamics()?;
        if let Some(frames) = &self.solved {
            self.progress.start(frames.len(), frames.len());
            return Ok(());
        }
        let (Some((.., systems)), Some((id, _))) = (&self.motion, &self.dynamics) else {
            return Ok(());
        };
        let progress = &self.progress;
        progress.start(systems.len(), 0);
        let loads = if self.trial.dynamic {
            &id.dynamic_loads
        } else {
            &id.static_loads
        };
        let model = &self.model;
        let params = &self.trial.params;
        let opts = &self.solve_options;
        let n = systems.len();
        let chunk = self.warm_start_chunk.max(1);
        // One chunk of frames in time order, warm-starting the fast solver (module docs of
        // `solve::fast`); the problem buffer and the solver's workspace are reused.
        let solve_chunk = |k: usize| -> Result<Vec<FrameResult>, PipelineError> {
            let mut solver = FastSolver::new();
            let mut problem = empty_problem();
            let frames = k * chunk..(k * chunk + chunk).min(n);
            let mut out = Vec::with_capacity(frames.len());
            for i in frames {
                progress.check()?;
                let ext = external_loads(&loads[i]);
                assemble_from(model, &systems[i], &ext, params, &mut problem);
                let s = match opts.solver {
                    SolverKind::Fast => solver.solve(&problem, opts),
                    SolverKind::Clarabel => solve_with(&problem, opts),
                }
                .map_err(|source| PipelineError::Solve {
                    frame: i + 1,
                    source,
                })?;
                out.push(frame_result(&problem, &systems[i], params, s));
                progress.frames_done.fetch_add(1, Ordering::Relaxed);
            }
            Ok(out)
        };
        let n_chunks = n.div_ceil(chunk);
        #[cfg(not(target_arch = "wasm32"))]
        let results: Vec<Result<Vec<FrameResult>, PipelineError>> = if self.parallel {
            use rayon::prelude::*;
            (0..n_chunks).into_par_iter().map(solve_chunk).collect()
        } else {
            (0..n_chunks).map(solve_chunk).collect()
        };
        #[cfg(target_arch = "wasm32")]
        let results: Vec<Result<Vec<FrameResult>, PipelineError>> =
            (0..n_chunks).map(solve_chunk).collect();
        let mut frames = Vec::with_capacity(n);
        for r in results {
            frames.extend(r?);
        }
        self.solved = Some(frames);
        Ok(())
    }

    /// The assembled system of frame `i` (0-based) for inspection (`run --dump-system`).
    pub fn system(&mut self, i: usize) -> Result<Option<ForceProblem>, PipelineError> {
        self.ensure_dynamics()?;
        let (Some((.., systems)), Some((id, _))) = (&self.motion, &self.dynamics) else {
            return Ok(None);
        };
        let loads = if self.trial.dynamic {
            &id.dynamic_loads
        } else {
            &id.static_loads
        };
        let (Some(g), Some(l)) = (systems.get(i), loads.get(i)) else {
            return Ok(None);
        };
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
        let (
            Some((motion, postures, phases, geometry, target_point, _)),
            Some((id, load_kg)),
            Some(frames),
        ) = (&self.motion, &self.dynamics, &self.solved)
        else {
            unreachable!("ensure_solved fills every stage")
        };
        let fmax_n: Vec<f64> = self
            .model
            .elements
            .iter()
            .enumerate()
            .map(|(i, e)| {
                crate::solve::equilibrium::SPECIFIC_TENSION_N_PER_CM2
                    * e.pcsa_cm2
                    * self.trial.params.strength_scale
                    * self.trial.params.bound_scale[i]
            })
            .collect();
        let solved: Vec<&FrameResult> = frames.iter().filter(|f| f.status.is_solved()).collect();
        let peak_nmfp = (0..N_ELEMENTS)
            .map(|k| solved.iter().map(|f| f.nmfp[k]).fold(0.0, f64::max))
            .collect();
        let hold_nmfp = (0..N_ELEMENTS)
            .map(|k| {
                let v: Vec<f64> = frames
                    .iter()
                    .map(|f| {
                        if f.status.is_solved() {
                            f.nmfp[k]
                        } else {
                            f64::NAN
                        }
                    })
                    .collect();
                hold_window_mean(&motion.times_s, &v)
            })
            .collect();
        // Effort (MODEL.md §6) needs the target: synthesized reaches only.
        let effort = match (&self.trial.source, target_point) {
            (MotionSource::Reach { target, .. }, Some(tp)) => {
                let e = EffortInputs::from_trial(
                    &id.dynamic_summary,
                    &self.trial.subject,
                    tp,
                    target.azimuth_deg,
                    target.distance_pct,
                );
                Some((effort_eq7(e.tau_n), effort_eq8(&e)))
            }
            _ => None,
        };
        let summary = TrialSummary {
            load_kg: *load_kg,
            effort_eq7: effort.map(|e| e.0),
            effort_eq8: effort.map(|e| e.1),
            dynamic: id.dynamic_summary,
            static_: id.static_summary,
            infeasible_frames: frames.len() - solved.len(),
            max_residual: solved
                .iter()
                .map(|f| f.relative_residual)
                .fold(0.0, f64::max),
            peak_nmfp,
            hold_nmfp,
        };
        debug_assert_eq!(
            frames.first().map(|f| f.x.len()),
            Some(N_UNKNOWNS).filter(|_| !frames.is_empty())
        );
        Ok(Evaluation {
            target_point: *target_point,
            times_s: motion.times_s.clone(),
            phases: phases.clone(),
            postures: postures.clone(),
            geometry: geometry.clone(),
            dynamics: id.clone(),
            frames: frames.clone(),
            summary,
            fmax_n,
        })
    }
}
