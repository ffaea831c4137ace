//! What the app does besides drawing: solving (through the background [`super::Solver`]),
//! taking results, changing the scenario, opening motion files, moving the time cursor, and
//! building the scene at the cursor.
//!
//! In: user actions (from the panels, keys and tests). Out: the app's state changes.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use super::platform::{self, BrowserError};
use super::{solver, MeasuredForce, ShoulderApp};
use crate::model::bone_mesh::BoneMeshAsset;
use crate::scenario::Scenario;
use crate::scene::{self, BoneMeshes, BoneStyle, Scene, SceneOptions, SceneSource};

impl ShoulderApp {
    /// Ask for the current scenario to be solved (superseding any solve in flight).
    pub fn resolve(&mut self) {
        self.solver.request(self.settings.scenario.clone());
        self.status = match &self.notice {
            Some(n) => format!("{n} Solving…"),
            None => "solving…".into(),
        };
    }

    /// Whether a solve is awaited.
    pub fn solving(&self) -> bool {
        self.solver.pending.is_some()
    }

    /// Take a finished solve, if any: it becomes the shown result (the old one the ghost).
    pub fn poll_solver(&mut self) -> bool {
        match self.solver.poll() {
            Some(d) => {
                self.accept(d);
                true
            }
            None => false,
        }
    }

    /// Block until the awaited solve finishes (tests, exports).
    pub fn wait_for_solve(&mut self, timeout: Duration) -> bool {
        let done = match self.solver.wait(timeout) {
            Some(d) => {
                self.accept(d);
                true
            }
            None => !self.solving(),
        };
        if done {
            // Posture mode's percent capable too, so that what a test sees is complete.
            let s = self.settings.scenario.clone();
            self.envelope.capable.wait_for(&s, timeout);
        }
        done
    }

    pub(super) fn accept(&mut self, d: solver::Done) {
        match d.result {
            Ok(mut solved) => {
                // A job sent before the bone meshes arrived (the browser) comes without them.
                if solved.anatomical.is_none() {
                    solved.anatomical = self.solver.anatomical_for(&solved.model);
                }
                let e = &solved.evaluation;
                let bad = e.summary.infeasible_frames;
                let posture_unsolved =
                    solved
                        .hold
                        .as_ref()
                        .and_then(|h| h.unsolved.as_ref())
                        .map(|u| {
                            let rows = if u.rows.is_empty() {
                                String::new()
                            } else {
                                format!("; the rows that cannot be met: {}", u.rows.join(", "))
                            };
                            format!(
                                "the posture could not be solved with these settings (infeasible: \
                             the muscles cannot balance the load within the stability \
                             cone{rows}). Lower the load or raise θ."
                            )
                        });
                self.error = posture_unsolved.or_else(|| {
                    (bad > 0 && solved.hold.is_none()).then(|| {
                        // Which frames, the rows that cannot be met and what to change, as
                        // `run` prints them, naming the app's controls.
                        let report = solved.scenario.trial().ok().and_then(|t| {
                            crate::scenario::explain_unsolved_in(
                                &t,
                                e,
                                crate::scenario::Surface::App,
                            )
                        });
                        match report {
                            Some(r) => format!("{r} They are marked red on the timeline."),
                            None => format!(
                                "{bad} of {} frames could not be solved with these settings; \
                                 they are marked red on the timeline. Lower the load or raise θ.",
                                e.frames.len()
                            ),
                        }
                    })
                });
                self.status = if solved.scenario.is_posture() {
                    if self.error.is_some() {
                        "the posture is not solved".to_string()
                    } else if self.show_timings {
                        format!(
                            "solved the posture in {:.0} ms",
                            solved.elapsed.as_secs_f64() * 1e3
                        )
                    } else {
                        "solved the posture".to_string()
                    }
                } else if self.show_timings {
                    format!(
                        "solved {} frames in {:.0} ms",
                        e.frames.len(),
                        solved.elapsed.as_secs_f64() * 1e3
                    )
                } else {
                    format!("solved {} frames", e.frames.len())
                };
                let (t0, t1) = (
                    e.times_s.first().copied().unwrap_or(0.0),
                    e.times_s.last().copied().unwrap_or(0.0),
                );
                // A posture's frames are all the same: show the first, the one reported.
                self.playback.time_s = if solved.scenario.is_posture() {
                    t0
                } else {
                    self.playback.time_s.clamp(t0, t1)
                };
                if let Some(old) = self.current.take() {
                    // The ghost it replaces goes after this frame (freeing a trial's thousands
                    // of allocations is a few milliseconds in the browser).
                    if let Some(gone) = self.previous.replace(old) {
                        platform::drop_later(gone);
                    }
                }
                self.current = Some(solved);
                self.last_scene = None;
            }
            Err(failure) => {
                self.error = Some(failure.to_string());
                self.status = "not solved".into();
            }
        }
        if let Some(n) = self.notice.take() {
            self.status = format!("{n} {}", upper_first(&self.status));
        }
    }

    /// Change the scenario and re-solve when it differs.
    ///
    /// Opening a hold in posture mode with another reach target (an envelope point) keeps the
    /// trial's own target: switching back to the trial restores it, unless the target was
    /// changed since.
    pub fn set_scenario(&mut self, mut scenario: Scenario) {
        use crate::scenario::Mode;
        let old = &self.settings.scenario;
        match (old.mode, scenario.mode) {
            (Mode::Trial, Mode::Posture) if scenario.target != old.target => {
                self.trial_target = Some((old.target, scenario.target));
            }
            (Mode::Posture, Mode::Posture) if scenario.target != old.target => {
                if let Some((_, set)) = &mut self.trial_target {
                    *set = scenario.target;
                }
            }
            (Mode::Posture, Mode::Trial) => {
                if let Some((trial, set)) = self.trial_target.take() {
                    if scenario.target == set && scenario.file.is_none() {
                        scenario.target = trial;
                    }
                }
            }
            _ => {}
        }
        if scenario != self.settings.scenario {
            self.settings.scenario = scenario;
            self.resolve();
        }
    }

    /// Open a motion file through the same code the dialog uses: the file is checked at once,
    /// and a bad one leaves the current trial as it was, with the error shown.
    pub fn open_motion_file(&mut self, path: &Path) {
        // The scenario's axis convention (`motion_options.axes`; None: read from the thorax).
        self.open_motion_file_with(path, self.settings.scenario.motion_options.axes);
    }

    /// [`ShoulderApp::open_motion_file`] with the file's axis convention (`--axes`, the file
    /// dialog's choice; `None`: read from the thorax markers, else +Z up), which the scenario
    /// takes with the file.
    pub fn open_motion_file_with(&mut self, path: &Path, axes: Option<crate::motion::Axes>) {
        let map = crate::motion::landmarks::LandmarkMap::default();
        let loaded = crate::motion::load_motion_file_in(
            path,
            &map,
            crate::motion::DEFAULT_MAX_GAP_FRAMES,
            axes,
        );
        self.accept_motion_file(path, axes, loaded.map(|_| ()));
    }

    pub(super) fn accept_motion_file(
        &mut self,
        path: &Path,
        axes: Option<crate::motion::Axes>,
        loaded: Result<(), crate::motion::MotionError>,
    ) {
        match loaded {
            Ok(()) => {
                let mut s = self.settings.scenario.clone();
                s.file = Some(path.to_path_buf());
                s.motion_options.axes = axes;
                // A file is a trial: show it.
                s.mode = crate::scenario::Mode::Trial;
                self.set_scenario(s);
                self.error = None;
            }
            Err(e) => {
                self.error = Some(format!("cannot open the motion file: {e}"));
            }
        }
    }

    /// Open a measured joint contact force to draw on the contact plot beside the predicted
    /// GH force: OrthoLoad text (`Time … Fgx Fgy Fgz`, its kinematics marker setting the
    /// motion's t = 0) or a CSV (`time_s, fx_n, fy_n, fz_n`), read as `evaluate --contact`
    /// reads it ([`crate::analysis::contact`]); `_pct_bw` columns with the subject's weight.
    /// A bad file leaves the plot as it was, with the error (file, line, column) shown.
    pub fn open_measured_force(&mut self, path: &Path) {
        match std::fs::read(path) {
            Ok(bytes) => self.open_measured_force_bytes(&path.display().to_string(), &bytes),
            Err(e) => {
                self.error = Some(format!(
                    "cannot open the measured force {}: {e}",
                    path.display()
                ))
            }
        }
    }

    /// [`ShoulderApp::open_measured_force`] for a file read in memory; `name` names it.
    pub fn open_measured_force_bytes(&mut self, name: &str, bytes: &[u8]) {
        use crate::analysis::contact::{parse_contact_bytes, ContactFrame};
        let weight = self.settings.scenario.subject.mass_kg * crate::dynamics::GRAVITY_M_S2;
        // OrthoLoad files say their frame; a CSV needs one: the magnitude drawn is the same
        // in every frame, so the glenoid's is as good as any.
        let read = parse_contact_bytes(bytes, name, None, Some(weight)).or_else(|_| {
            parse_contact_bytes(bytes, name, Some(ContactFrame::Glenoid), Some(weight))
        });
        match read {
            Ok(m) => {
                let shown = MeasuredForce::of(&m);
                self.status = format!(
                    "the measured GH force of {} is drawn on the contact plot ({})",
                    shown.source, m.offset_note
                );
                self.measured = Some(shown);
                self.error = None;
            }
            Err(e) => self.error = Some(format!("cannot open the measured force: {e}")),
        }
    }

    /// Open a scenario file (`.toml` or `.json`, [`crate::scenario::file`]): the scenario
    /// replaces the current one; a bad file leaves it as it was, with the error (file, key,
    /// range) shown.
    pub fn open_scenario_file(&mut self, path: &Path) {
        match crate::scenario::file::from_file(path) {
            Ok(s) => {
                self.set_scenario(s);
                self.error = None;
                self.status = format!("opened the scenario {}", path.display());
            }
            Err(e) => self.error = Some(format!("cannot open the scenario: {e}")),
        }
    }

    /// Open a scenario file read in memory (the browser's picker: its JSON form), as
    /// [`ShoulderApp::open_scenario_file`]. A motion file it names is opened beside it with
    /// the picker.
    pub fn open_scenario_bytes(&mut self, name: &str, bytes: &[u8]) {
        let read = crate::scenario::file::format_of(Path::new(name)).and_then(|format| {
            let text = String::from_utf8_lossy(bytes);
            crate::scenario::file::from_str(&text, format, name)
        });
        match read {
            Ok(s) => {
                self.set_scenario(s);
                self.error = None;
                self.status = format!("opened the scenario {name}");
            }
            Err(e) => self.error = Some(format!("cannot open the scenario: {e}")),
        }
    }

    /// The current scenario as a scenario file's text, and its file name
    /// (`shoulderlab_scenario.toml`, or `.json` in the browser).
    pub fn scenario_file_text(&self) -> (String, String) {
        let format = super::platform::SCENARIO_FORMAT;
        let name = format!("shoulderlab_scenario.{}", format.extension());
        let s = crate::scenario::file::relative_to_file(
            &self.settings.scenario,
            &self.settings.export_dir.join(&name),
        );
        (name, crate::scenario::file::to_string(&s, format))
    }

    /// Open a motion file read in memory (the browser's picker) through the same parser and
    /// the same error path as [`ShoulderApp::open_motion_file`].
    pub fn open_motion_bytes(&mut self, name: &str, bytes: &[u8]) {
        let map = crate::motion::landmarks::LandmarkMap::default();
        let path = PathBuf::from(name);
        let loaded = crate::motion::load_motion_bytes_in(
            name,
            bytes,
            &map,
            crate::motion::DEFAULT_MAX_GAP_FRAMES,
            self.settings.scenario.motion_options.axes,
        )
        .map(|l| self.solver.add_memory_file(path.clone(), l.motion));
        let same = self.settings.scenario.file.as_deref() == Some(path.as_path());
        let ok = loaded.is_ok();
        let axes = self.settings.scenario.motion_options.axes;
        self.accept_motion_file(&path, axes, loaded);
        if ok && same {
            // Same name, perhaps new contents: solve it again.
            self.resolve();
        }
    }

    /// Frame index of the time cursor.
    pub fn frame(&self) -> Option<usize> {
        let e = &self.current.as_ref()?.evaluation;
        scene::frame_at_time(&e.times_s, self.playback.time_s).ok()
    }

    /// Move the time cursor (clamped to the trial).
    pub fn set_time(&mut self, t: f64) {
        if let Some(s) = &self.current {
            let ts = &s.evaluation.times_s;
            if let (Some(a), Some(b)) = (ts.first(), ts.last()) {
                self.playback.time_s = t.clamp(*a, *b);
            }
        }
    }

    /// Step the cursor by `frames` samples.
    pub fn step(&mut self, frames: i64) {
        if let (Some(f), Some(s)) = (self.frame(), &self.current) {
            let n = s.evaluation.times_s.len() as i64;
            let g = (f as i64 + frames).clamp(0, n - 1) as usize;
            self.playback.time_s = s.evaluation.times_s[g];
        }
    }

    /// The bone meshes of the shown result in the style chosen (View ▸ Anatomical bones), or
    /// its procedural ones while the anatomical are not there (the browser, before they arrive).
    pub(super) fn shown_bones(&self) -> Option<&BoneMeshes> {
        let s = self.current.as_ref()?;
        Some(match (&s.anatomical, self.settings.bones) {
            (Some(a), BoneStyle::Anatomical) => a,
            _ => &s.bones,
        })
    }

    /// The style of the bones the 3D view shows (None: no result yet).
    pub fn bones_shown(&self) -> Option<BoneStyle> {
        self.shown_bones().map(|b| b.style)
    }

    /// The anatomical bone meshes that the platform delivered after the start (the browser
    /// fetches `bones.slbm` beside its module), or why they did not arrive. Decoded, they go to
    /// the solver for every later model, and the results kept (shown, ghost, pinned) get them
    /// for their models at once, without a new solve. Missing or unreadable meshes leave the
    /// procedural bones, with a warning in the console and the status line.
    pub fn receive_bone_meshes(&mut self, bytes: Result<Vec<u8>, BrowserError>) {
        let asset = match bytes.map_err(|e| e.to_string()).and_then(|b| {
            BoneMeshAsset::decode(&b).map_err(|e| format!("bones.slbm is unreadable: {e}"))
        }) {
            Ok(a) => Arc::new(a),
            Err(e) => {
                platform::warn(&format!(
                    "the anatomical bone meshes did not load, the procedural bones are shown: {e}"
                ));
                self.status = "procedural bones shown: the anatomical meshes did not load".into();
                return;
            }
        };
        self.solver.set_bone_meshes(asset);
        for s in [&mut self.current, &mut self.previous, &mut self.pinned]
            .into_iter()
            .flatten()
            .filter(|s| s.anatomical.is_none())
        {
            s.anatomical = self.solver.anatomical_for(&s.model);
        }
        self.last_scene = None;
    }

    /// The scene at the cursor.
    pub fn scene(&self, aspect: f32) -> Option<Scene> {
        let s = self.current.as_ref()?;
        let src = SceneSource {
            model: &s.model,
            evaluation: &s.evaluation,
            bones: self.shown_bones()?,
            stability_multiplier: s.scenario.theta,
            first_frame: 0,
        };
        let options = SceneOptions {
            colour_by: self.settings.colour_by,
            wrap_surfaces: self.settings.wraps,
            view: self.settings.view,
            camera: Some(self.view_camera(&src, aspect)),
            aspect,
            highlight: self.hovered.or(self.hovered_in_list).or(self.selected),
            room: self.settings.room,
            labels: self.settings.labels,
            attachments: self.settings.attachments,
            moment_arms: self.settings.moment_arms,
            ..SceneOptions::default()
        };
        let mut scene = scene::build_at_time(&src, self.playback.time_s, &options).ok()?;
        // The view's warning in the app's words: a posture has no frames to number, and a
        // solver status is said, not printed as a Rust name.
        if let Some(f) = s.evaluation.frames.get(scene.frame) {
            if !f.status.is_solved() {
                let status = status_words(&format!("{:?}", f.status));
                let mine = if s.scenario.is_posture() {
                    format!("the posture is not solved ({status}): muscles are shown grey")
                } else {
                    format!(
                        "frame {} ({:.2} s) is not solved ({status}): muscles are shown grey",
                        scene.frame + 1,
                        s.evaluation
                            .times_s
                            .get(scene.frame)
                            .copied()
                            .unwrap_or(0.0)
                    )
                };
                scene
                    .warnings
                    .retain(|w| !(w.starts_with("frame ") && w.contains("was not solved")));
                scene.warnings.insert(0, mine);
            }
        }
        // The framing holds the envelope already (`view_camera`): no refit.
        self.envelope.decorate(&mut scene, None);
        Some(scene)
    }
}

/// A solver status's Rust name (`MaxIterations`) in words (`max iterations`).
fn status_words(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_uppercase() && !out.is_empty() {
            out.push(' ');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// `s` with its first letter upper case (a status after a sentence).
fn upper_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}
