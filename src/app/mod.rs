//! The interactive app (eframe/egui): the 3D view of the posture beside time-series of torques,
//! muscle forces, joint contact forces and GH stability (the dissertation's Fig. 6.1, live); a
//! timeline; parameters that re-solve off the UI thread; a muscle list linked to the 3D view;
//! files in and out.
//!
//! In: a [`Scenario`] (the default, the last one remembered, or a motion file). Out: what the
//! user sees, and exports (CSV, JSON, STO, PNG, image sequences).
//!
//! One file per part: [`state`] (settings), [`actions`] (solving, scenario, files, cursor,
//! scene), [`playback`] (keys, play), [`panels`] (the layout), [`menu`], [`parameters`],
//! [`summary`], [`compare`] (A against B), [`muscles`], [`envelope`] (the reach envelope) with
//! [`envelope_panel`] (its section and hooks), [`view`] (the 3D view panel)
//! over [`viewport`] (its GPU texture), [`plots`], [`timeline`], [`file_dialog`], [`exports`],
//! [`solver`] (the background solve); posture mode (one posture held still, posed by sliders or
//! by dragging the hand) in [`posture`] (its panel and the hand's handle) and [`posture_plots`]
//! (its bars and tables).
//! What differs between the desktop and the browser lives behind one seam, [`platform`].

pub mod actions;
pub mod compare;
pub mod envelope;
pub mod envelope_panel;
pub mod exports;
pub mod file_dialog;
pub mod fonts;
pub mod glossary;
pub mod menu;
pub mod muscles;
pub mod panels;
pub mod parameters;
pub mod platform;
pub mod playback;
pub mod plots;
pub mod posture;
pub mod posture_plots;
pub mod settings_store;
pub mod solver;
pub mod solver_worker;
pub mod state;
pub mod summary;
pub mod timeline;
pub mod view;
pub mod viewport;
pub mod wire;

use std::time::Duration;

pub use crate::scenario::{Load, Scenario};
use crate::scene::{self, Scene};
pub use solver::{Solved, Solver};
pub use state::{
    DialogPurpose, FileDialog, FileMenu, HandDrag, MeasuredForce, MuscleList, MuscleSort, Playback,
    Settings,
};

/// The app's state (public so that tests can drive and inspect it).
pub struct ShoulderApp {
    /// Remembered settings (the scenario is what the sliders show).
    pub settings: Settings,
    /// Background solver.
    pub solver: Solver,
    /// The shown result.
    pub current: Option<Solved>,
    /// The result before the last change (ghost curves).
    pub previous: Option<Solved>,
    /// A result pinned as "A" to compare the shown one against ([`compare`]); while pinned it
    /// is the plots' ghost instead of the previous result.
    pub pinned: Option<Solved>,
    /// A measured GH contact force drawn on the contact plot (opened beside the motion file).
    pub measured: Option<MeasuredForce>,
    /// The last error (bad file, infeasible setting, …).
    pub error: Option<String>,
    /// Status line.
    pub status: String,
    /// The timeline: the cursor, playing or not, and the clock it plays on.
    pub playback: Playback,
    /// Selected muscle (Appendix F number).
    pub selected: Option<usize>,
    /// Muscle under the cursor in the 3D view.
    pub hovered: Option<usize>,
    /// Muscle under the cursor in the list.
    pub hovered_in_list: Option<usize>,
    /// The muscle list: its filter, order and the order it shows under the pointer.
    pub muscle_list: MuscleList,
    /// Presentation mode (View menu): larger text, higher contrast, the left panel folded, the
    /// posture presets and a reset of the view in a bar at the top.
    pub presentation: bool,
    /// The look before presentation mode (Some while its style is applied).
    presentation_saved: Option<egui::Visuals>,
    /// Help overlay shown.
    pub help: bool,
    /// The File menu: the desktop's file dialog (open, or save the view's PNG) and the export
    /// image size.
    pub files: FileMenu,
    /// Camera (orbit/zoom by the user); None: the framed one ([`ShoulderApp::framing`]).
    pub camera: Option<scene::OrbitCamera>,
    /// The camera the view was framed with, fitted once and kept as the posture and the trial
    /// change (`state::Framing`); `reset_view` frames again.
    pub framing: Option<state::Framing>,
    /// Show solve times in the status line (off for reproducible snapshots).
    pub show_timings: bool,
    /// The reach envelope: its controls, the one being computed, the last result.
    pub envelope: envelope::EnvelopeState,
    /// Where the 3D view was last drawn [points] (the browser build publishes it for its test).
    pub viewport_rect: Option<egui::Rect>,
    /// Where the rail of the θ slider was last drawn [points] (the browser build publishes it
    /// for its test, which drags it).
    pub theta_slider_rect: Option<egui::Rect>,
    /// A drag of the hand's handle in progress (posture mode).
    pub hand_drag: Option<HandDrag>,
    gpu: Option<egui_wgpu::RenderState>,
    viewport: Option<viewport::Viewport>,
    last_scene: Option<Scene>,
    viewport_size: [f32; 2],
    /// What differs between the desktop and the browser (the browser's file picker and a PNG
    /// export waiting for the GPU; nothing on the desktop).
    pub platform: platform::PlatformState,
    /// A sentence the status line shows before the next result's (the settings brought into
    /// range at start-up).
    notice: Option<String>,
    /// The trial's reach target while a hold with another target (an envelope point) is shown
    /// in posture mode, and the target that hold set: (trial's, hold's).
    trial_target: Option<(crate::motion::reach::Target, crate::motion::reach::Target)>,
    /// Where the settings are remembered (None: nowhere, as in the tests).
    settings_store: Option<settings_store::SettingsStore>,
    /// Until when the first frames wait for the first answer (the browser's; None: they do not,
    /// or no longer).
    first_answer_by: Option<platform::Instant>,
}

impl ShoulderApp {
    /// The app from eframe's creation context with the default settings (the app's tests): its
    /// fonts ([`fonts`]), the GPU if eframe has a wgpu render state; the first solve starts at
    /// once. Nothing is remembered.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        cc.egui_ctx.set_fonts(fonts::definitions());
        Self::with_settings(Settings::default(), cc.wgpu_render_state.clone())
    }

    /// As [`ShoulderApp::new`], from the settings remembered from the last run, which it keeps
    /// from now on ([`settings_store`]: a file on the desktop, the page's local storage in the
    /// browser): the desktop app.
    pub fn remembering(cc: &eframe::CreationContext<'_>) -> Self {
        let mut early = EarlyStart::remembered();
        early.solve();
        Self::from_early(cc, early)
    }

    /// The app from what was done before its window had a GPU ([`EarlyStart`]: the remembered
    /// settings read and, usually, their first solve requested), which it keeps remembering.
    pub fn from_early(cc: &eframe::CreationContext<'_>, early: EarlyStart) -> Self {
        cc.egui_ctx.set_fonts(fonts::definitions());
        let EarlyStart {
            settings,
            notes,
            store,
            solver,
        } = early;
        let mut app = Self::assemble(settings, notes, cc.wgpu_render_state.clone(), solver);
        app.settings_store = Some(store);
        app.first_answer_by = platform::FIRST_ANSWER_WAIT.map(|d| platform::Instant::now() + d);
        app
    }

    /// The app with given settings and GPU (tests).
    /// Values outside the sliders' ranges are brought into them, and the status line says so
    /// ([`Settings::checked`]).
    pub fn with_settings(settings: Settings, gpu: Option<egui_wgpu::RenderState>) -> Self {
        let (settings, notes) = settings.checked();
        Self::assemble(settings, notes, gpu, Solver::new())
    }

    /// The app with checked settings (and the notes of what the check changed), its GPU and its
    /// solver; the first solve is requested unless `solver` already awaits this scenario's.
    fn assemble(
        settings: Settings,
        notes: Vec<String>,
        gpu: Option<egui_wgpu::RenderState>,
        solver: Solver,
    ) -> Self {
        let viewport = gpu.as_ref().map(|rs| viewport::Viewport::new(&rs.device));
        let mut app = Self {
            settings,
            solver,
            current: None,
            previous: None,
            pinned: None,
            measured: None,
            error: None,
            status: String::new(),
            playback: Playback::at(3.5),
            selected: None,
            hovered: None,
            hovered_in_list: None,
            muscle_list: MuscleList::default(),
            presentation: false,
            presentation_saved: None,
            help: false,
            files: FileMenu::default(),
            camera: None,
            framing: None,
            show_timings: true,
            envelope: envelope::EnvelopeState::new(),
            viewport_rect: None,
            theta_slider_rect: None,
            hand_drag: None,
            gpu,
            viewport,
            last_scene: None,
            viewport_size: [800.0, 450.0],
            platform: platform::PlatformState::new(),
            notice: None,
            trial_target: None,
            settings_store: None,
            first_answer_by: None,
        };
        if !notes.is_empty() {
            app.notice = Some(format!("{}.", notes.join("; ")));
        }
        if app.solver.awaits(&app.settings.scenario) {
            app.status = match &app.notice {
                Some(n) => format!("{n} Solving…"),
                None => "solving…".into(),
            };
        } else {
            app.resolve();
        }
        app
    }
}

/// What the app does before its window has a GPU: read the remembered settings (brought into
/// the sliders' ranges) and, once the scenario is final, request its first solve, so that the
/// solve runs while the window (in the browser, WebGPU or WebGL2) is set up.
pub struct EarlyStart {
    /// The settings to start from; edit the scenario before [`EarlyStart::solve`].
    pub settings: Settings,
    /// Sentences for the status line: what could not be read, what was brought into range.
    pub notes: Vec<String>,
    store: settings_store::SettingsStore,
    solver: Solver,
}

impl EarlyStart {
    /// The remembered settings (or the defaults); nothing requested yet.
    pub fn remembered() -> Self {
        let (settings, note, store) = settings_store::SettingsStore::open();
        let (settings, mut notes) = settings.unwrap_or_default().checked();
        if let Some(note) = note {
            notes.insert(0, note);
        }
        Self {
            settings,
            notes,
            store,
            solver: Solver::new(),
        }
    }

    /// Switch solving off ([`Solver::switch_off`]: the browser's `?solve=off`).
    pub fn switch_off_solving(&mut self) {
        self.solver.switch_off();
    }

    /// Request the solve of the settings' scenario (the app takes its answer).
    pub fn solve(&mut self) {
        self.solver.request(self.settings.scenario.clone());
    }

    /// Whether the request has reached the solver ([`Solver::started`]).
    pub fn solve_started(&self) -> bool {
        self.solver.started()
    }
}

impl eframe::App for ShoulderApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let ctx = ui.ctx().clone();
        // Bone meshes the platform fetched (the browser), taken once a result is shown (or
        // none is awaited), so that the first solved frame waits for nothing more.
        if self.current.is_some() || !self.solving() {
            if let Some(bytes) = self.platform.take_bone_meshes(&ctx) {
                self.receive_bone_meshes(bytes);
                ctx.request_repaint();
            }
        }
        if self.poll_solver() {
            ctx.request_repaint();
        }
        // The browser's first frames: small ones until the first answer is read, for a while
        // ([`platform::FIRST_ANSWER_WAIT`]), so that the first whole frame shows it.
        if let Some(by) = self.first_answer_by {
            if self.current.is_none() && self.solving() && platform::Instant::now() < by {
                let text = match self.solver.progress() {
                    Some((done, total)) if total > 0 => {
                        format!("Solving the first trial… ({done} of {total} frames)")
                    }
                    _ => "Solving the first trial…".to_owned(),
                };
                ui.centered_and_justified(|ui| ui.label(text));
                ctx.request_repaint_after(Duration::from_millis(10));
                return;
            }
            self.first_answer_by = None;
        }
        if self.solving() {
            ctx.request_repaint_after(Duration::from_millis(30));
        }
        for f in self.platform.take_picked(&ctx) {
            let scenario = crate::scenario::file::Format::of_path(f.name.as_ref()).is_some();
            let measured = std::mem::take(&mut self.files.picking_measured);
            match f.bytes {
                Ok(bytes) if measured => self.open_measured_force_bytes(&f.name, &bytes),
                Ok(bytes) if scenario => self.open_scenario_bytes(&f.name, &bytes),
                Ok(bytes) => self.open_motion_bytes(&f.name, &bytes),
                Err(e) => self.error = Some(format!("cannot open the file: {e}")),
            }
            ctx.request_repaint();
        }
        self.poll_envelope(&ctx);
        self.poll_png_export(&ctx);
        self.handle_keys(&ctx);
        self.advance_playback(&ctx);
        self.ui_all(ui);
        if let Some(store) = &mut self.settings_store {
            store.keep(&self.settings, &ctx);
        }
    }

    fn on_exit(&mut self) {
        if let Some(store) = &mut self.settings_store {
            store.flush(&self.settings);
        }
    }
}

/// Run the desktop app (eframe, wgpu) on the remembered or default scenario.
pub fn run_native() -> Result<(), platform::WindowError> {
    platform::run_window(
        "ShoulderLab",
        [1500.0, 900.0],
        Box::new(|cc| Box::new(ShoulderApp::remembering(cc))),
    )
}
