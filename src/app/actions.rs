//! What the app does besides drawing: solving (through the background [`super::Solver`]),
//! taking results, changing the scenario, opening motion files, moving the time cursor, and
//! building the scene at the cursor.
//!
//! In: user actions (from the panels, keys and tests). Out: the app's state changes.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use super::platform::{self, BrowserError};
use super::{solver, ShoulderApp};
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
        match self.solver.wait(timeout) {
            Some(d) => {
                self.accept(d);
                true
            }
            None => !self.solving(),
        }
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
                self.time_s = if solved.scenario.is_posture() {
                    t0
                } else {
                    self.time_s.clamp(t0, t1)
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
    pub fn set_scenario(&mut self, scenario: Scenario) {
        if scenario != self.settings.scenario {
            self.settings.scenario = scenario;
            self.resolve();
        }
    }

    /// Open a motion file through the same code the dialog uses: the file is checked at once,
    /// and a bad one leaves the current trial as it was, with the error shown.
    pub fn open_motion_file(&mut self, path: &Path) {
        let map = crate::motion::landmarks::LandmarkMap::default();
        // The scenario's axis convention (`motion_options.axes`; None: read from the thorax).
        let loaded = crate::motion::load_motion_file_in(
            path,
            &map,
            crate::motion::DEFAULT_MAX_GAP_FRAMES,
            self.settings.scenario.motion_options.axes,
        );
        self.accept_motion_file(path, loaded.map(|_| ()));
    }

    pub(super) fn accept_motion_file(
        &mut self,
        path: &Path,
        loaded: Result<(), crate::motion::MotionError>,
    ) {
        match loaded {
            Ok(()) => {
                let mut s = self.settings.scenario.clone();
                s.file = Some(path.to_path_buf());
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
        self.accept_motion_file(&path, loaded);
        if ok && same {
            // Same name, perhaps new contents: solve it again.
            self.resolve();
        }
    }

    /// Frame index of the time cursor.
    pub fn frame(&self) -> Option<usize> {
        let e = &self.current.as_ref()?.evaluation;
        scene::frame_at_time(&e.times_s, self.time_s).ok()
    }

    /// Move the time cursor (clamped to the trial).
    pub fn set_time(&mut self, t: f64) {
        if let Some(s) = &self.current {
            let ts = &s.evaluation.times_s;
            if let (Some(a), Some(b)) = (ts.first(), ts.last()) {
                self.time_s = t.clamp(*a, *b);
            }
        }
    }

    /// Step the cursor by `frames` samples.
    pub fn step(&mut self, frames: i64) {
        if let (Some(f), Some(s)) = (self.frame(), &self.current) {
            let n = s.evaluation.times_s.len() as i64;
            let g = (f as i64 + frames).clamp(0, n - 1) as usize;
            self.time_s = s.evaluation.times_s[g];
        }
    }

    /// The bone meshes of the shown result in the style chosen (View ▸ Anatomical bones), or
    /// its procedural ones while the anatomical are not there (the browser, before they arrive).
    fn shown_bones(&self) -> Option<&BoneMeshes> {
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
            camera: self.camera,
            aspect,
            highlight: self.hovered.or(self.hovered_in_list).or(self.selected),
            room: self.settings.room,
            labels: self.settings.labels,
            attachments: self.settings.attachments,
            moment_arms: self.settings.moment_arms,
            ..SceneOptions::default()
        };
        let mut scene = scene::build_at_time(&src, self.time_s, &options).ok()?;
        let refit = self
            .camera
            .is_none()
            .then_some((self.settings.view, aspect));
        self.envelope.decorate(&mut scene, refit);
        Some(scene)
    }
}

/// `s` with its first letter upper case (a status after a sentence).
fn upper_first(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}
