//! The reach envelope in the app (docs/model.md §8.1): computed for the current subject, load,
//! hand force and model settings off the UI thread, with progress and a cancel button, drawn
//! around the subject in the 3D view (points by the chosen measure, grey where not solved, +
//! where out of reach, an iso-surface at a chosen level), a point's values under the cursor,
//! and a click on a point opening its hold in posture mode (the envelope stays shown there;
//! the panel section and the hooks into the app are in [`super::envelope_panel`]).
//!
//! In: the app's scenario; the platform's [`Worker`]. Out: [`EnvelopeState`] (the result and
//! the controls), the scene decorated with it.
//!
//! Work: the worker keeps an [`EnvelopeCache`] (docs/model.md §8.1, D64: each hold's posture,
//! geometry and no-load dynamics, and its last solution), so that after the first computation a
//! change of load, hand force, ϑ or model settings re-solves each hold warm. Once an envelope is
//! shown it follows the setting ([`EnvelopeState::live`]): every change while a slider is dragged
//! starts a new pass, which cancels what was left of the one before (the step in flight finishes
//! and is shown: it is of a setting only a frame old). A pass goes coarse to fine: the lines of
//! every other azimuth and elevation first, then the rest, the shown envelope taking each step's
//! lines as they come (marked as updating until the pass is done). The lines go to the worker in
//! steps ([`LINES_PER_STEP`]: the whole coarse or fine part at once on the desktop, where the
//! worker thread runs them in parallel; a few per frame in the browser, so that the page stays
//! responsive).

use std::sync::Arc;
use std::time::Duration;

use super::platform::Worker;
use crate::envelope::{
    envelope_of, Envelope, EnvelopeCache, EnvelopeError, EnvelopeGrid, EnvelopePoint,
    EnvelopeProgress, Measure, PointStatus,
};
use crate::model::asset::{ModelAsset, ELEMENT_NAMES};
use crate::model::geometry::Posture;
use crate::pipeline::{MotionSource, PopulationSpec, Trial};
use crate::scenario::Scenario;
use crate::scene::envelope::{add_envelope, EnvelopeView};
use crate::scene::Scene;
use crate::solve::SolveOptions;

/// Lines of the grid per worker step: the whole coarse or fine part of a pass on the desktop
/// (its thread spreads them over the cores), a few in the browser (one step per frame).
pub const LINES_PER_STEP: usize = super::platform::ENVELOPE_LINES_PER_STEP;

/// Subjects per sex of the app's percent capable measure (docs/model.md §8.2): fewer than the
/// command line's 200, since every point solves each subject's hold (a 2 % resolution).
pub const APP_CAPABLE_SUBJECTS: usize = 50;

/// One step of an envelope for the worker.
pub struct EnvelopeJob {
    id: u64,
    template: Trial,
    options: SolveOptions,
    grid: EnvelopeGrid,
    capable: Option<PopulationSpec>,
    lines: Vec<usize>,
    progress: EnvelopeProgress,
}

/// A step's answer: each line's points.
pub struct EnvelopeStep {
    id: u64,
    result: Result<Vec<(usize, Vec<EnvelopePoint>)>, EnvelopeError>,
}

/// An envelope being computed.
struct Running {
    id: u64,
    template: Trial,
    options: SolveOptions,
    grid: EnvelopeGrid,
    capable: Option<PopulationSpec>,
    /// The lines still to send, in order (coarse first).
    todo: Vec<usize>,
    /// Whether a step is with the worker.
    in_flight: bool,
    /// Lines done in this pass.
    lines_done: usize,
    /// The points by grid index: this pass's where it has got to, else the shown envelope's
    /// (None for a first pass without one).
    points: Vec<Option<EnvelopePoint>>,
    progress: EnvelopeProgress,
}

/// The lines of `grid` coarse to fine: every other azimuth and elevation first, then the rest.
fn coarse_to_fine(grid: &EnvelopeGrid) -> Vec<usize> {
    let [na, ne, _] = grid.dims();
    let coarse = |n: usize| (n / ne) % 2 == 0 && (n % ne) % 2 == 0;
    let all = 0..na * ne;
    all.clone()
        .filter(|&n| coarse(n))
        .chain(all.filter(|&n| !coarse(n)))
        .collect()
}

/// The envelope's controls and result.
pub struct EnvelopeState {
    /// Draw the envelope in the view.
    pub show: bool,
    /// What the points show.
    pub measure: Measure,
    /// Draw the iso-surface.
    pub surface: bool,
    /// The iso-surface's level, in the measure's shown unit (Borg, %, N, the margin).
    pub level: f64,
    /// The grid (the documented default).
    pub grid: EnvelopeGrid,
    /// The envelope shown, and the setting it was (or is being) computed for.
    pub result: Option<(Arc<Envelope>, Trial)>,
    /// Whether the shown envelope is partly of an earlier setting (a pass under way).
    pub updating: bool,
    /// Follow every change of the setting once an envelope is shown (module docs).
    pub live: bool,
    /// The grid point under the cursor in the view.
    pub hovered: Option<usize>,
    /// The last failure.
    pub error: Option<String>,
    /// Percent capable of posture mode's posture.
    pub capable: CapableState,
    running: Option<Running>,
    /// A step of a pass that was replaced, still with the worker (its answer is shown).
    orphan: Option<(u64, Trial, EnvelopeGrid)>,
    worker: Worker<EnvelopeJob, EnvelopeStep>,
    next_id: u64,
}

impl Default for EnvelopeState {
    fn default() -> Self {
        Self::new()
    }
}

impl EnvelopeState {
    /// Nothing computed; effort by eq 7 at level 3 when shown.
    pub fn new() -> Self {
        // The asset is parsed on the first job, not when the app starts; the cache keeps the
        // holds between jobs.
        let mut asset: Option<ModelAsset> = None;
        let mut cache = EnvelopeCache::new();
        let worker = Worker::new(move |job: EnvelopeJob| {
            if job.progress.is_cancelled() {
                return None;
            }
            let loaded = match asset.take() {
                Some(a) => Ok(a),
                None => ModelAsset::default_asset().map_err(|e| EnvelopeError::Pipeline(e.into())),
            };
            let result = loaded.and_then(|a| {
                cache.set_capable(job.capable);
                let r = cache.compute_line_list(
                    &job.template,
                    &a,
                    &job.grid,
                    &job.options,
                    &job.lines,
                    &job.progress,
                );
                asset = Some(a);
                r
            });
            Some(EnvelopeStep { id: job.id, result })
        });
        Self {
            show: true,
            measure: Measure::EffortEq7,
            surface: false,
            level: 3.0,
            grid: EnvelopeGrid::default(),
            result: None,
            updating: false,
            live: true,
            hovered: None,
            error: None,
            capable: CapableState::new(),
            running: None,
            orphan: None,
            worker,
            next_id: 1,
        }
    }

    /// Whether an envelope is being computed.
    pub fn running(&self) -> bool {
        self.running.is_some()
    }

    /// (points done, points in all) of the one being computed.
    pub fn progress(&self) -> Option<(usize, usize)> {
        let r = self.running.as_ref()?;
        let per_line = r.grid.dims()[2];
        Some((
            (r.lines_done * per_line).max(r.progress.done()),
            r.grid.len(),
        ))
    }

    /// The population of the percent capable measure, when it is shown.
    fn capable_spec(&self) -> Option<PopulationSpec> {
        self.measure.needs_population().then_some(PopulationSpec {
            n: APP_CAPABLE_SUBJECTS,
            ..PopulationSpec::default()
        })
    }

    /// Whether the envelope being computed, or else the one shown, is of another setting than
    /// `s`'s (or lacks the measure shown).
    fn behind(&self, s: &Scenario) -> bool {
        let Ok(now) = setting(s) else {
            return false;
        };
        let capable = self.capable_spec();
        match (&self.running, &self.result) {
            (Some(r), _) => r.template != now || r.grid != self.grid || r.capable != capable,
            (None, Some((env, t))) => {
                *t != now
                    || self.updating
                    || env.grid != self.grid
                    || (capable.is_some()
                        && env.points.iter().any(|p| {
                            p.posture.is_some()
                                && p.capable.is_none_or(|c| Some(c.population) != capable)
                        }))
            }
            (None, None) => false,
        }
    }

    /// Follow `s`'s setting (each frame, [`EnvelopeState::live`]): start a new pass when the
    /// shown envelope, or the one being computed, is of another setting. True when it started
    /// one.
    pub fn follow(&mut self, s: &Scenario) -> bool {
        if !(self.live && self.show && self.result.is_some() && self.error.is_none())
            || !self.behind(s)
        {
            return false;
        }
        self.start(s);
        true
    }

    /// Start computing the envelope of `s`'s setting, coarse to fine (module docs), replacing
    /// one under way: what it had not yet sent is dropped, a step in flight is still shown.
    pub fn start(&mut self, s: &Scenario) {
        self.replace_running();
        self.error = None;
        let template = match setting(s) {
            Ok(t) => t,
            Err(e) => {
                self.error = Some(format!("the envelope cannot be computed: {e}"));
                return;
            }
        };
        let id = self.next_id;
        self.next_id += 1;
        // The shown envelope's points stand in until this pass reaches them (same grid only).
        let points = match &self.result {
            Some((env, _)) if env.grid == self.grid => {
                env.points.iter().cloned().map(Some).collect()
            }
            _ => vec![None; self.grid.len()],
        };
        self.running = Some(Running {
            id,
            template,
            options: s.solve_options(),
            grid: self.grid,
            capable: self.capable_spec(),
            todo: coarse_to_fine(&self.grid),
            in_flight: false,
            lines_done: 0,
            points,
            progress: EnvelopeProgress::new(),
        });
        self.send_next();
    }

    /// Drop the pass under way: its step in flight, if any, is still taken and shown.
    fn replace_running(&mut self) {
        if let Some(r) = self.running.take() {
            if r.in_flight {
                self.orphan = Some((r.id, r.template, r.grid));
            }
        }
    }

    /// Stop the envelope being computed (the last finished one stays).
    pub fn cancel(&mut self) {
        if let Some(r) = self.running.take() {
            r.progress.cancel();
        }
        self.orphan = None;
    }

    /// Send the next step of the pass under way, unless a step is in flight (this pass's or the
    /// one before's).
    fn send_next(&mut self) {
        if self.orphan.is_some() {
            return;
        }
        let Some(r) = &mut self.running else {
            return;
        };
        if r.in_flight || r.todo.is_empty() {
            return;
        }
        // The first pass has nothing to show meanwhile: all at once on the desktop.
        let first = r.points.iter().all(Option::is_none);
        let per_step = if LINES_PER_STEP == usize::MAX && !first {
            // Desktop: the coarse part, then the rest.
            let [na, ne, _] = r.grid.dims();
            let coarse = na.div_ceil(2) * ne.div_ceil(2);
            if r.lines_done == 0 {
                coarse
            } else {
                usize::MAX
            }
        } else {
            LINES_PER_STEP
        };
        let take = per_step.min(r.todo.len());
        let lines: Vec<usize> = r.todo.drain(..take).collect();
        r.in_flight = true;
        self.worker.send(EnvelopeJob {
            id: r.id,
            template: r.template.clone(),
            options: r.options.clone(),
            grid: r.grid,
            capable: r.capable,
            lines,
            progress: r.progress.clone(),
        });
    }

    /// Take a finished step; true when something changed (repaint).
    pub fn poll(&mut self) -> bool {
        match self.worker.try_recv() {
            Some(step) => {
                self.accept(step);
                true
            }
            None => false,
        }
    }

    /// Block until the envelope being computed is finished (tests); false on a timeout.
    pub fn wait(&mut self, timeout: Duration) -> bool {
        let started = super::platform::Instant::now();
        while self.running.is_some() {
            let left = timeout.saturating_sub(started.elapsed());
            if left.is_zero() {
                return false;
            }
            match self.worker.recv_timeout(left) {
                Some(step) => self.accept(step),
                None => return self.running.is_none(),
            }
        }
        true
    }

    fn accept(&mut self, step: EnvelopeStep) {
        // A step of a replaced pass: its lines go into the shown envelope and the newest pass's
        // stand-ins, then that pass goes on.
        if self
            .orphan
            .as_ref()
            .is_some_and(|(id, _, _)| *id == step.id)
        {
            let Some((_, _, grid)) = self.orphan.take() else {
                return;
            };
            if let Ok(lines) = step.result {
                self.merge_shown(&grid, &lines);
                if let Some(r) = self.running.as_mut().filter(|r| r.grid == grid) {
                    put_lines(&mut r.points, &grid, &lines);
                }
            }
            self.send_next();
            return;
        }
        let Some(r) = self.running.as_mut().filter(|r| r.id == step.id) else {
            return;
        };
        r.in_flight = false;
        match step.result {
            Ok(lines) => {
                r.lines_done += lines.len();
                put_lines(&mut r.points, &r.grid, &lines);
                let done = r.todo.is_empty();
                let complete = r.points.iter().all(Option::is_some);
                if done || complete {
                    // Show what there is; the pass is done when every line is this setting's.
                    let points: Option<Vec<EnvelopePoint>> = r.points.iter().cloned().collect();
                    let env = points.map(|p| envelope_of(&r.template, r.grid, p));
                    let template = r.template.clone();
                    if let Some(env) = env {
                        if self
                            .result
                            .as_ref()
                            .is_none_or(|(e, _)| e.points.len() != env.points.len())
                        {
                            self.hovered = None;
                        }
                        self.result = Some((Arc::new(env), template));
                    }
                    self.updating = !done;
                }
                if done {
                    self.running = None;
                } else {
                    self.send_next();
                }
            }
            Err(EnvelopeError::Cancelled) => self.running = None,
            Err(e) => {
                self.running = None;
                self.error = Some(format!("the envelope was not computed: {e}"));
            }
        }
    }

    /// Put a step's lines into the shown envelope (of the same grid), which is then updating.
    fn merge_shown(&mut self, grid: &EnvelopeGrid, lines: &[(usize, Vec<EnvelopePoint>)]) {
        let Some((env, t)) = &self.result else {
            return;
        };
        if env.grid != *grid {
            return;
        }
        let mut points: Vec<Option<EnvelopePoint>> = env.points.iter().cloned().map(Some).collect();
        put_lines(&mut points, grid, lines);
        let points: Vec<EnvelopePoint> = points.into_iter().flatten().collect();
        let env = Envelope {
            points,
            ..(**env).clone()
        };
        self.result = Some((Arc::new(env), t.clone()));
        self.updating = true;
    }

    /// Whether the shown envelope was computed (even in part) for another setting than `s`'s.
    pub fn stale(&self, s: &Scenario) -> bool {
        match (&self.result, setting(s)) {
            (Some((_, t)), Ok(now)) => *t != now || self.updating,
            _ => false,
        }
    }

    /// How to draw it.
    pub fn view(&self) -> EnvelopeView {
        EnvelopeView {
            level: self
                .surface
                .then(|| self.level / self.measure.display_factor()),
            highlight: self.hovered,
            ..EnvelopeView::new(self.measure)
        }
    }

    /// Add the envelope to `scene` when it is shown (the camera refitted unless the user
    /// moved it: `refit`).
    pub fn decorate(&self, scene: &mut Scene, refit: Option<(crate::scene::View, f32)>) {
        if let (true, Some((env, _))) = (self.show, &self.result) {
            add_envelope(scene, env, &self.view(), refit);
        }
    }

    /// A point's values for a tooltip.
    pub fn describe(&self, k: usize) -> Option<String> {
        let (env, _) = self.result.as_ref()?;
        let p = env.points.get(k)?;
        let mut s = format!(
            "target: azimuth {}°, elevation {}°, {} % of reach",
            p.target.azimuth_deg, p.target.elevation_deg, p.target.distance_pct
        );
        match p.status {
            PointStatus::Unreachable => s.push_str("\nout of reach"),
            status => {
                let num = |v: Option<f64>, f: &dyn Fn(f64) -> String| v.map_or("—".into(), f);
                s.push_str(&format!(
                    "\neffort (eq 7): {}   (eq 8): {}",
                    num(p.effort_eq7, &|v| crate::export::format::effort(v)),
                    num(p.effort_eq8, &|v| crate::export::format::effort(v)),
                ));
                s.push_str(&format!(
                    "\nshoulder torque: {}",
                    num(p.shoulder_torque_nm, &|v| format!("{v:.1} N·m"))
                ));
                if status == PointStatus::Solved {
                    let top = p
                        .max_nmfp_element
                        .and_then(|k| ELEMENT_NAMES.get(k - 1))
                        .copied()
                        .unwrap_or("—");
                    s.push_str(&format!(
                        "\nlargest muscle force: {} ({top})\nGH contact: {}   stability margin: {}",
                        num(p.max_nmfp, &|v| format!("{:.0} % of capacity", v * 100.0)),
                        num(p.gh_contact_n, &|v| format!("{v:.0} N")),
                        num(p.stability_margin, &|v| format!("{v:.2}")),
                    ));
                } else if let Some(r) = &p.reason {
                    s.push_str(&format!("\nnot solved: {r}"));
                }
                s.push_str("\nclick: open this hold in posture mode");
            }
        }
        Some(s)
    }

    /// The hold posture of point `k`, if it was posed.
    pub fn posture_of(&self, k: usize) -> Option<Posture> {
        self.result.as_ref()?.0.points.get(k)?.posture
    }
}

/// Put each line's points into `points` (grid order) at their places.
fn put_lines(
    points: &mut [Option<EnvelopePoint>],
    grid: &EnvelopeGrid,
    lines: &[(usize, Vec<EnvelopePoint>)],
) {
    let nd = grid.dims()[2];
    for (n, line) in lines {
        for (k, p) in line.iter().enumerate() {
            if let Some(slot) = points.get_mut(n * nd + k) {
                *slot = Some(p.clone());
            }
        }
    }
}

/// The part of a scenario an envelope depends on: its trial with the motion source, the
/// loads' kind and the window fixed (the envelope holds static postures of its own).
fn setting(s: &Scenario) -> Result<Trial, crate::scenario::ScenarioError> {
    let t = s.trial()?;
    Ok(Trial {
        source: MotionSource::Posture(Posture::hanging()),
        dynamic: false,
        window: None,
        ..t
    })
}

/// Subjects per sex of posture mode's percent capable: the command line's 200 on the desktop
/// (a worker thread, in parallel), 50 in the browser, where the job runs on the page's thread
/// between frames.
pub const POSTURE_CAPABLE_SUBJECTS: usize = if LINES_PER_STEP == usize::MAX {
    200
} else {
    50
};

/// A posture's percent capable job: the posture trial and its options.
pub struct CapableJob {
    id: u64,
    trial: Trial,
    options: SolveOptions,
    spec: PopulationSpec,
}

/// Percent capable of posture mode's posture (docs/model.md §8.2), computed off the UI thread
/// for the setting shown, with the sampled subjects' models kept between postures.
pub struct CapableState {
    /// The last answer and the trial it is of.
    pub result: Option<(Trial, Result<crate::pipeline::PercentCapable, String>)>,
    asked: Option<(u64, Trial)>,
    worker: Worker<CapableJob, (u64, Trial, Result<crate::pipeline::PercentCapable, String>)>,
    next_id: u64,
}

impl Default for CapableState {
    fn default() -> Self {
        Self::new()
    }
}

impl CapableState {
    /// Nothing asked yet.
    pub fn new() -> Self {
        let mut asset: Option<ModelAsset> = None;
        let mut population: Option<crate::pipeline::CapablePopulation> = None;
        let worker = Worker::new(move |job: CapableJob| {
            let a = match asset.take() {
                Some(a) => a,
                None => match ModelAsset::default_asset() {
                    Ok(a) => a,
                    Err(e) => return Some((job.id, job.trial, Err(e.to_string()))),
                },
            };
            let MotionSource::Posture(posture) = job.trial.source.clone() else {
                asset = Some(a);
                return None;
            };
            let pop = match population.take() {
                Some(p) if p.fits(&job.trial, &job.spec) => p,
                _ => crate::pipeline::CapablePopulation::new(&a, &job.trial, job.spec),
            };
            let r = pop
                .percent_capable(&posture, &job.trial, &job.options)
                .map_err(|e| e.to_string());
            population = Some(pop);
            asset = Some(a);
            Some((job.id, job.trial, r))
        });
        Self {
            result: None,
            asked: None,
            worker,
            next_id: 1,
        }
    }

    /// Ask for `s`'s posture when it is in posture mode and not yet asked for (each frame);
    /// take an answer that came. True when something changed (repaint).
    pub fn follow(&mut self, s: &Scenario) -> bool {
        let mut changed = false;
        while let Some((id, trial, r)) = self.worker.try_recv() {
            if self.asked.as_ref().is_some_and(|(a, _)| *a == id) {
                self.asked = None;
            }
            self.result = Some((trial, r));
            changed = true;
        }
        if !s.is_posture() {
            return changed;
        }
        let Ok(trial) = s.trial() else {
            return changed;
        };
        let known = self.result.as_ref().is_some_and(|(t, _)| *t == trial)
            || self.asked.as_ref().is_some_and(|(_, t)| *t == trial);
        // One job at a time: a newer posture waits for the one in flight.
        if !known && self.asked.is_none() {
            let id = self.next_id;
            self.next_id += 1;
            self.worker.send(CapableJob {
                id,
                trial: trial.clone(),
                options: s.solve_options(),
                spec: PopulationSpec {
                    n: POSTURE_CAPABLE_SUBJECTS,
                    ..PopulationSpec::default()
                },
            });
            self.asked = Some((id, trial));
        }
        changed
    }

    /// Block until `s`'s posture has its answer (tests, through `wait_for_solve`); false on a
    /// timeout. Nothing to wait for outside posture mode.
    pub fn wait_for(&mut self, s: &Scenario, timeout: Duration) -> bool {
        if !s.is_posture() {
            return true;
        }
        let started = super::platform::Instant::now();
        loop {
            self.follow(s);
            if self.for_scenario(s).is_some_and(|(current, _)| current) {
                return true;
            }
            let left = timeout.saturating_sub(started.elapsed());
            if left.is_zero() {
                return false;
            }
            match self.worker.recv_timeout(left) {
                Some((id, trial, r)) => {
                    if self.asked.as_ref().is_some_and(|(a, _)| *a == id) {
                        self.asked = None;
                    }
                    self.result = Some((trial, r));
                }
                None => return false,
            }
        }
    }

    /// Whether a job is with the worker.
    pub fn busy(&self) -> bool {
        self.asked.is_some()
    }

    /// The answer for `s`'s posture, if it is the one shown (else the last one, marked as of
    /// an earlier setting: `false`).
    pub fn for_scenario(
        &self,
        s: &Scenario,
    ) -> Option<(bool, &Result<crate::pipeline::PercentCapable, String>)> {
        let (t, r) = self.result.as_ref()?;
        let current = s.trial().is_ok_and(|now| now == *t);
        Some((current, r))
    }
}

/// Posture mode's line of percent capable (docs/model.md §8.2) for `s`'s posture.
pub fn capable_line(ui: &mut egui::Ui, c: &CapableState, s: &Scenario) {
    match c.for_scenario(s) {
        Some((current, Ok(pc))) => {
            let text = crate::export::static_hold::capable_text(pc);
            let r = if current {
                ui.label(text)
            } else {
                ui.weak(format!("{text} (updating…)"))
            };
            r.on_hover_text(
                "the share of sampled women and men (NHANES stature and mass, docs/model.md \
                 §2.1.1) whose muscles can hold this posture with this load and hand force: \
                 every muscle within its capacity and the GH force inside the stability cone",
            );
        }
        Some((_, Err(e))) => {
            ui.colored_label(
                egui::Color32::from_rgb(180, 30, 30),
                format!("percent capable not computed: {e}"),
            );
        }
        None => {
            ui.weak("percent capable: computing…");
        }
    }
}
