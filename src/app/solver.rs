//! The solve that runs off the UI thread.
//!
//! In: a [`Scenario`] (and, for a motion file the browser read, its motion). Out: [`Solved`]
//! (the evaluation and the model it was evaluated with), or a [`SolveFailure`] naming the file,
//! frame or field. The [`Worker`] of the platform ([`super::platform`]) runs [`SolveCore`],
//! which keeps its [`Pipeline`]s between jobs (one for the trial, one for posture mode, so
//! that switching modes does not synthesize the reach again), so a ϑ or load change re-uses the
//! cached geometry and dynamics: on the desktop on a thread; in the browser in a Web Worker with
//! its own instance of the module ([`super::solver_worker`]), the job and its answer crossing
//! as bytes ([`super::wire`]), and, should that worker not start, inline on the page's thread.
//! A newer job cancels the one in flight at its next frame ([`Progress`]; in the browser's
//! worker after its current slice of about 12 ms) and replaces any queued one; the worker
//! reports how many frames are solved so far.
//!
//! The worker answers with the evaluation alone ([`Answer`]); where the answer is taken
//! ([`Solver::poll`]) it gets the model it is shown with (one per subject and rhythm form,
//! `ModelCache`), its bone meshes and, in posture mode, its [`StaticHoldReport`].
//!
//! Anatomical bone meshes: on the desktop the embedded asset gives every model its meshes; in
//! the browser the asset arrives later (fetched beside the module), and from then on
//! ([`FetchedBones`]) the cached model and every later one get their meshes (those the app
//! already built for a shown model are adopted, not built again).

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

use super::platform::{Instant, Worker, EMBEDS_BONE_MESHES};
use crate::export::static_hold::StaticHoldReport;
use crate::model::asset::{AssetError, ModelAsset};
use crate::model::bone_mesh::BoneMeshAsset;
use crate::model::geometry::Model;
use crate::model::rhythm::AlphaCForm;
use crate::model::subject::Subject;
use crate::motion::Motion;
use crate::pipeline::{Evaluation, MotionSource, Pipeline, PipelineError, Progress, Trial};
use crate::scenario::{Scenario, ScenarioError};
use crate::scene::{BoneMeshes, BoneStyle};

/// A solved scenario.
#[derive(Clone)]
pub struct Solved {
    /// What was solved.
    pub scenario: Scenario,
    /// The result.
    pub evaluation: Arc<Evaluation>,
    /// The model it was evaluated with.
    pub model: Arc<Model>,
    /// Procedural bone meshes for the model (the fallback).
    pub bones: Arc<BoneMeshes>,
    /// Anatomical bone meshes for the model (native: from the embedded asset; browser: none
    /// until the asset beside the module has arrived).
    pub anatomical: Option<Arc<BoneMeshes>>,
    /// Wall time of the evaluation.
    pub elapsed: Duration,
    /// In posture mode, the forces of the posture held still (its one frame, solved or not,
    /// with what to change when not); `None` for a trial.
    pub hold: Option<Arc<StaticHoldReport>>,
}

/// Why a scenario was not solved (shown in the app's warning line).
#[derive(Debug, thiserror::Error)]
pub enum SolveFailure {
    /// The scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A stage of the pipeline (a bad motion file, an unreachable target, …), or a newer
    /// request cancelled it.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// The model asset.
    #[error(transparent)]
    Asset(#[from] AssetError),
    /// What the browser's solver worker answered, in its words (any of the above, as text).
    #[error("{0}")]
    Remote(String),
}

/// One request to the worker.
pub struct Job {
    /// Job id.
    pub id: u64,
    /// What to solve.
    pub scenario: Scenario,
    /// The motion of the scenario's file when it was read in memory (the browser's picker).
    pub motion: Option<Motion>,
    /// Its progress and cancel switch.
    pub progress: Progress,
}

/// Anatomical bone meshes that arrived after the start (the browser fetches them beside its
/// module): the asset, for every later model, and the meshes built from it for the models the
/// app shows (each built once).
pub struct FetchedBones {
    /// The decoded asset.
    pub asset: Arc<BoneMeshAsset>,
    /// Meshes built for these models (compared by pointer).
    pub built: Vec<(Arc<Model>, Arc<BoneMeshes>)>,
}

impl FetchedBones {
    /// The anatomical meshes of `m`: the ones already built for it, or new ones, kept for the
    /// models of the results the app keeps (shown, ghost, pinned) at most.
    pub fn meshes_for(&mut self, m: &Arc<Model>) -> Arc<BoneMeshes> {
        if let Some((_, meshes)) = self.built.iter().find(|(b, _)| Arc::ptr_eq(b, m)) {
            return meshes.clone();
        }
        let meshes = Arc::new(BoneMeshes::anatomical(m, &self.asset));
        if self.built.len() >= 3 {
            self.built.remove(0);
        }
        self.built.push((m.clone(), meshes.clone()));
        meshes
    }
}

/// What the worker gives for a job: the evaluation and how long it took. The model it is shown
/// with, its bone meshes and a posture's report are added where the answer is taken
/// ([`Solver::poll`]), so that an answer can cross from the browser's Web Worker as bytes
/// ([`super::wire`]).
pub struct Answer {
    /// The result.
    pub evaluation: Evaluation,
    /// Wall time of the evaluation (in the browser's worker: from its first slice to its last).
    pub elapsed: Duration,
}

/// A finished job, as the worker gives it.
pub struct Reply {
    /// Job id.
    pub id: u64,
    /// Result.
    pub result: Result<Answer, SolveFailure>,
}

/// Keeps a pipeline per mode between jobs (trial, posture).
#[derive(Default)]
pub struct SolveCore {
    pipelines: [Option<Pipeline>; 2],
}

impl SolveCore {
    /// Nothing cached yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Evaluate a job's scenario, re-using cached stages where the pipeline allows; its
    /// progress counts the solved frames and can cancel the evaluation, or pause it after a
    /// budget of frames ([`Progress::set_budget`]: [`PipelineError::Paused`]; solving the same
    /// job again goes on where it paused).
    pub fn solve(&mut self, job: &Job) -> Result<Evaluation, SolveFailure> {
        let (scenario, progress) = (&job.scenario, &job.progress);
        let mut trial = scenario.trial()?;
        if let (MotionSource::File { .. }, Some(m)) = (&trial.source, &job.motion) {
            trial.source = MotionSource::Motion(m.clone());
        }
        let slot = &mut self.pipelines[usize::from(scenario.is_posture())];
        let reuse = slot.as_ref().is_some_and(|p| {
            let t = p.trial();
            t.subject == trial.subject && t.alpha_c == trial.alpha_c && t.dynamic == trial.dynamic
        });
        if reuse {
            let Some(p) = slot.as_mut() else {
                unreachable!("reuse needs a pipeline")
            };
            if p.trial().source != trial.source {
                p.set_source(trial.source.clone());
            }
            if p.trial().load != trial.load {
                p.set_load(trial.load);
            }
            if p.trial().hand_force != trial.hand_force {
                p.set_hand_force(trial.hand_force);
            }
            if p.trial().params != trial.params {
                p.set_params(trial.params.clone())?;
            }
        } else {
            *slot = None;
        }
        let p = match &mut *slot {
            Some(p) => p,
            none => none.insert(Pipeline::new(trial.clone())?),
        };
        p.set_solve_options(scenario.solve_options());
        p.progress = progress.clone();
        match p.evaluate() {
            Ok(e) => Ok(e),
            // The finished stages (and a paused stage's frames) stay valid for the next job.
            Err(e @ (PipelineError::Cancelled | PipelineError::Paused)) => Err(e.into()),
            Err(e) => {
                // Leave no half-updated pipeline behind.
                *slot = None;
                Err(e.into())
            }
        }
    }
}

/// The models results are shown with, one per subject and rhythm form, with their bone meshes,
/// kept where answers are taken ([`Solver::poll`]).
#[derive(Default)]
struct ModelCache {
    model: Option<(Subject, AlphaCForm, Arc<Model>, ModelBones)>,
}

impl ModelCache {
    /// The model of `trial`'s subject and rhythm, with its procedural meshes and (from the
    /// embedded asset, or from `fetched`) its anatomical ones.
    fn model_for(
        &mut self,
        trial: &Trial,
        fetched: Option<&mut FetchedBones>,
    ) -> Result<(Arc<Model>, ModelBones), SolveFailure> {
        if let Some((s, a, m, b)) = &mut self.model {
            if *s == trial.subject && *a == trial.alpha_c {
                // Meshes that arrived since the model was built.
                if let (None, Some(f)) = (&b.1, fetched) {
                    b.1 = Some(f.meshes_for(m));
                }
                return Ok((m.clone(), b.clone()));
            }
        }
        let m = Arc::new(Pipeline::model_for(ModelAsset::default_asset()?, trial));
        let anatomical = match fetched {
            Some(f) => Some(f.meshes_for(&m)),
            None => anatomical_meshes(&m),
        };
        let bones = (Arc::new(BoneMeshes::procedural(&m)), anatomical);
        self.model = Some((
            trial.subject.clone(),
            trial.alpha_c,
            m.clone(),
            bones.clone(),
        ));
        Ok((m, bones))
    }
}

/// The procedural and (where available) anatomical meshes of a model.
type ModelBones = (Arc<BoneMeshes>, Option<Arc<BoneMeshes>>);

/// The anatomical meshes of `m` from the embedded asset (none in the browser, which fetches
/// the asset, or if the asset cannot be read: the procedural bones are shown then).
fn anatomical_meshes(m: &Model) -> Option<Arc<BoneMeshes>> {
    if !EMBEDS_BONE_MESHES {
        return None;
    }
    match BoneMeshes::of_style(m, BoneStyle::Anatomical) {
        (b, None) if b.style == BoneStyle::Anatomical => Some(Arc::new(b)),
        _ => None,
    }
}

/// A finished job, ready to show.
pub struct Done {
    /// Job id.
    pub id: u64,
    /// Result.
    pub result: Result<Solved, SolveFailure>,
}

/// The worker's job: a [`SolveCore`] kept between jobs; a cancelled job is skipped, and a job
/// cancelled while it ran gives no answer (a newer job is queued).
fn solve_job() -> impl FnMut(Job) -> Option<Reply> {
    let mut core = SolveCore::new();
    move |job: Job| {
        if job.progress.is_cancelled() {
            return None;
        }
        let started = Instant::now();
        let result = core.solve(&job).map(|evaluation| Answer {
            evaluation,
            elapsed: started.elapsed(),
        });
        (!job.progress.is_cancelled()).then_some(Reply { id: job.id, result })
    }
}

/// The background solver: requests go to the platform's [`Worker`] (on the desktop a thread;
/// in the browser a Web Worker, [`super::solver_worker::SolveService`]); only the newest request's answer is taken,
/// and it is shown with the model of its subject (`ModelCache`).
pub struct Solver {
    worker: Worker<Job, Reply>,
    /// Motion files read in memory (the browser's picker: no file system): a scenario naming
    /// one of these paths solves the motion read from it.
    memory_files: Vec<(PathBuf, Motion)>,
    next_id: u64,
    /// The job whose result is awaited (None: idle).
    pub pending: Option<(u64, Instant)>,
    /// The scenario of the awaited job.
    requested: Option<Scenario>,
    /// Progress of the awaited job.
    progress: Option<Progress>,
    /// Anatomical bone meshes that arrived after the start.
    bone_meshes: Option<FetchedBones>,
    /// The models answers are shown with.
    models: ModelCache,
    /// Solving switched off ([`Solver::switch_off`]).
    off: bool,
}

impl Default for Solver {
    fn default() -> Self {
        Self::new()
    }
}

impl Solver {
    /// Start the worker.
    pub fn new() -> Self {
        Self {
            worker: Worker::remote(SOLVER_WORKER_SCRIPT, solve_job()),
            memory_files: Vec::new(),
            next_id: 0,
            pending: None,
            requested: None,
            progress: None,
            bone_meshes: None,
            models: ModelCache::default(),
            off: false,
        }
    }

    /// Whether the requests sent so far have reached the worker ([`Worker::started`]: in the
    /// browser, once its Web Worker has answered).
    pub fn started(&self) -> bool {
        self.worker.started()
    }

    /// Ask for a scenario to be solved; any earlier request is superseded, and a solve in
    /// flight is cancelled at its next frame (in the browser's worker: after its current
    /// slice).
    pub fn request(&mut self, scenario: Scenario) -> u64 {
        self.next_id += 1;
        let id = self.next_id;
        if let Some(old) = self.progress.take() {
            old.cancel();
        }
        let progress = Progress::new();
        self.progress = Some(progress.clone());
        let motion = scenario.file.as_ref().and_then(|f| {
            self.memory_files
                .iter()
                .find(|(p, _)| p == f)
                .map(|(_, m)| m.clone())
        });
        if self.off {
            return id;
        }
        self.requested = Some(scenario.clone());
        self.worker.send(Job {
            id,
            scenario,
            motion,
            progress,
        });
        self.pending = Some((id, Instant::now()));
        id
    }

    /// Whether the awaited job is the solve of `scenario` (requested before the app was made:
    /// [`super::EarlyStart`]).
    pub fn awaits(&self, scenario: &Scenario) -> bool {
        self.pending.is_some() && self.requested.as_ref() == Some(scenario)
    }

    /// Switch solving off: later requests are dropped, nothing is solved (the browser's
    /// `?solve=off`, which measures the page without its solves; `src/web.rs`).
    pub fn switch_off(&mut self) {
        self.off = true;
        self.pending = None;
        if let Some(p) = self.progress.take() {
            p.cancel();
        }
    }

    /// (frames solved, frames to solve) of the awaited job; None when idle or before its
    /// solve stage starts.
    pub fn progress(&self) -> Option<(usize, usize)> {
        self.pending?;
        self.progress
            .as_ref()
            .map(Progress::frames)
            .filter(|&(_, total)| total > 0)
    }

    /// The newest finished result, if the awaited job is done (stale results are dropped).
    pub fn poll(&mut self) -> Option<Done> {
        let mut latest = None;
        while let Some(r) = self.worker.try_recv() {
            if self.pending.is_some_and(|(p, _)| p == r.id) {
                self.pending = None;
                latest = Some(r);
            }
        }
        latest.map(|r| self.finish(r))
    }

    /// Wait (up to `timeout`) for the awaited job (tests and exports).
    pub fn wait(&mut self, timeout: Duration) -> Option<Done> {
        let end = Instant::now() + timeout;
        while let Some((id, _)) = self.pending {
            let left = end.saturating_duration_since(Instant::now());
            if left.is_zero() {
                return None;
            }
            match self.worker.recv_timeout(left) {
                Some(r) if r.id == id => {
                    self.pending = None;
                    return Some(self.finish(r));
                }
                Some(_) => {}
                None => return None,
            }
        }
        None
    }

    /// The awaited job's answer, ready to show: with the model of its subject, its bone meshes
    /// and, in posture mode, the forces of the posture held still.
    fn finish(&mut self, reply: Reply) -> Done {
        let scenario = self.requested.take().unwrap_or_default();
        let result = reply.result.and_then(|answer| {
            let trial = scenario.trial()?;
            let (model, (bones, anatomical)) =
                self.models.model_for(&trial, self.bone_meshes.as_mut())?;
            let hold = scenario
                .is_posture()
                .then(|| {
                    StaticHoldReport::new_in(
                        &trial,
                        &answer.evaluation,
                        crate::scenario::Surface::App,
                    )
                    .map(Arc::new)
                })
                .flatten();
            Ok(Solved {
                scenario,
                evaluation: Arc::new(answer.evaluation),
                model,
                bones,
                anatomical,
                elapsed: answer.elapsed,
                hold,
            })
        });
        Done {
            id: reply.id,
            result,
        }
    }

    /// Anatomical bone meshes that arrived after the start: every later answer's model gets
    /// its meshes from them. No job is requested.
    pub fn set_bone_meshes(&mut self, asset: Arc<BoneMeshAsset>) {
        self.bone_meshes = Some(FetchedBones {
            asset,
            built: Vec::new(),
        });
    }

    /// The anatomical meshes of `m` from the meshes that arrived after the start (None before
    /// they did), built once per model: the model cache adopts them with the next answer.
    pub fn anatomical_for(&mut self, m: &Arc<Model>) -> Option<Arc<BoneMeshes>> {
        Some(self.bone_meshes.as_mut()?.meshes_for(m))
    }

    /// Keep a motion read in memory, so that scenarios naming `path` solve it.
    pub fn add_memory_file(&mut self, path: PathBuf, motion: Motion) {
        self.memory_files.retain(|(p, _)| *p != path);
        self.memory_files.push((path, motion));
    }
}

/// The script of the browser's solver worker, beside the module (`web/build.sh` copies
/// `web/solver-worker.js` into `pkg/`).
pub const SOLVER_WORKER_SCRIPT: &str = "solver-worker.js";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::bone_mesh::DEFAULT_BONE_MESHES;
    use crate::scenario::Mode;

    /// As in the browser: the model is cached before the meshes arrive; then the cached model
    /// adopts the meshes the app built for it, and another subject's model gets its own.
    #[test]
    fn fetched_bone_meshes_reach_the_cached_model_and_later_ones() {
        let mut models = ModelCache::default();
        let posture = Scenario {
            mode: Mode::Posture,
            ..Scenario::default()
        };
        let trial = posture.trial().expect("trial");
        models.model_for(&trial, None).expect("model");
        // The browser has no embedded meshes: the cached model has none yet.
        if let Some((.., bones)) = &mut models.model {
            bones.1 = None;
        }
        let (first, (_, none)) = models.model_for(&trial, None).expect("model");
        assert!(none.is_none());
        // The meshes arrive; the app builds them for the model it shows.
        let mut solver = Solver::new();
        solver.set_bone_meshes(Arc::new(
            BoneMeshAsset::decode(DEFAULT_BONE_MESHES).expect("asset"),
        ));
        let built = solver.anatomical_for(&first).expect("meshes");
        let (again, (_, adopted)) = models
            .model_for(&trial, solver.bone_meshes.as_mut())
            .expect("model");
        assert!(Arc::ptr_eq(&again, &first));
        let adopted = adopted.expect("anatomical meshes");
        assert!(Arc::ptr_eq(&adopted, &built), "adopted, not built again");
        let other = Scenario {
            subject: Subject::female_mean(),
            ..posture
        };
        let (later, (_, meshes)) = models
            .model_for(&other.trial().expect("trial"), solver.bone_meshes.as_mut())
            .expect("model");
        let meshes = meshes.expect("anatomical meshes for a later model");
        assert_eq!(meshes.style, BoneStyle::Anatomical);
        assert!(!Arc::ptr_eq(&meshes, &built));
        assert!(later.scale < first.scale, "the other subject's own model");
    }
}
