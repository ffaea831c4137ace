//! The browser build's entry point (wasm32, `gui`): the same [`ShoulderApp`] as the desktop,
//! run by eframe's `WebRunner` on a `<canvas>` of `web/index.html`, drawn through wgpu (WebGPU
//! where the browser has it, else WebGL2).
//!
//! In: the page's canvas id; the scenario from the URL fragment (a shared link, see
//! [`crate::app::share`]) over the settings the app keeps in the browser's local storage (`app::settings_store`). Out: the
//! app on the canvas; the fragment rewritten as the user edits the scenario; and
//! `window.shoulderlab_state`, a JSON object the page and its end-to-end test read:
//! `solved` (solves shown so far), `frames`, `mode` (`trial` or `posture`), `backend` (`WebGPU` or `WebGL2`), `fragment`,
//! `error`, `status`, `bones` (the bones the 3D view shows: `anatomical` once the meshes fetched
//! beside the module have arrived and View ▸ Anatomical bones is on, else `procedural`; null
//! before the first solve), `solve_ms`, `first_solved_ms` (page clock [ms] when the first solve was
//! shown), `frame` (the cursor's frame), `nmfp_at_cursor` and `peak_nmfp` (38 muscles, the forces
//! the list, plots and colours show), `checksum` (their sum over all frames) and `viewport`
//! (where the 3D view is, `[x0, y0, x1, y1]` in CSS pixels at zoom 1), `theta_slider` (where
//! the rail of the θ slider is, likewise) and `camera` (`yaw`,
//! `pitch` [rad], `distance` [m] once the user has moved the view, else null).
//!
//! The solves run in a Web Worker with the module's second instance (`web/solver-worker.js`
//! drives [`SolverService`]; `src/app/platform/web.rs` starts it). `?solve=off` in the page's
//! URL switches solving off (nothing is solved: the end-to-end test measures the page's own
//! tasks with it).

use std::sync::Arc;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use crate::app::solver_worker::SolveService;
use crate::app::{EarlyStart, ShoulderApp};
use crate::scenario::link::{apply_fragment, scenario_to_fragment};

/// Start the app on the canvas with id `canvas_id`; rejects (with a message for the page) when
/// the canvas is missing or no GPU context can be made.
#[wasm_bindgen]
pub async fn start(canvas_id: String) -> Result<(), JsValue> {
    // Warnings and errors of wgpu and eframe go to the browser console (the levels below are
    // compiled out of the browser build: `log`'s `max_level_warn` in Cargo.toml).
    eframe::WebLogger::init(log::LevelFilter::Warn).ok();
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| JsValue::from_str("no document"))?;
    let canvas: web_sys::HtmlCanvasElement = document
        .get_element_by_id(&canvas_id)
        .ok_or_else(|| JsValue::from_str(&format!("the page has no element #{canvas_id}")))?
        .dyn_into()
        .map_err(|_| JsValue::from_str(&format!("#{canvas_id} is not a <canvas>")))?;
    let options = eframe::WebOptions {
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    // The first solve starts now, in the solver's worker, while the browser sets up the GPU:
    // the page waits until the worker has its messages, which would otherwise wait for the
    // page's thread to finish that setup (most of a second with WebGL2 on a software GPU).
    let (early, link_error) = early_start();
    wait_for(|| early.solve_started(), WORKER_START_WAIT_MS).await;
    eframe::WebRunner::new()
        .start(
            canvas,
            options,
            Box::new(move |cc| Ok(Box::new(WebApp::new(cc, early, link_error)))),
        )
        .await
}

/// How long the page waits at most for the solver's worker to start [ms] before it sets up the
/// GPU anyway (a worker that fails to load says so sooner; the page then solves inline).
const WORKER_START_WAIT_MS: f64 = 1000.0;

/// Yield to the browser (a 1 ms timer) until `done` holds or `limit_ms` have passed.
async fn wait_for(done: impl Fn() -> bool, limit_ms: f64) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let started = js_sys::Date::now();
    while !done() && js_sys::Date::now() - started < limit_ms {
        let tick = js_sys::Promise::new(&mut |resolve, _| {
            let _ = window.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, 1);
        });
        let _ = wasm_bindgen_futures::JsFuture::from(tick).await;
    }
}

/// The solver's side of the page's Web Worker (`web/solver-worker.js`, which
/// `src/app/platform/web.rs` starts): the worker's own instance of the module runs
/// [`SolveService`] on the jobs the page sends as bytes, one slice per [`SolverService::step`].
#[wasm_bindgen]
pub struct SolverService(SolveService);

#[wasm_bindgen]
impl SolverService {
    /// Nothing cached yet; panics go to the worker's console with their message.
    #[wasm_bindgen(constructor)]
    #[allow(clippy::new_without_default)]
    pub fn new() -> Self {
        std::panic::set_hook(Box::new(|info| {
            web_sys::console::error_1(&JsValue::from_str(&format!("solver worker: {info}")));
        }));
        Self(SolveService::new())
    }

    /// A newer job (its bytes): it replaces the one in flight.
    pub fn submit(&mut self, job: &[u8]) {
        self.0.submit(job);
    }

    /// One slice of the job in flight: its answer's bytes when it finished, else nothing.
    pub fn step(&mut self) -> Option<Vec<u8>> {
        self.0.step()
    }

    /// Whether a job is in flight or an answer waits.
    pub fn busy(&self) -> bool {
        self.0.busy()
    }

    /// [frames solved, frames to solve] of the job in flight.
    pub fn progress(&self) -> Vec<u32> {
        let (done, total) = self.0.progress();
        [done, total]
            .map(|n| u32::try_from(n).unwrap_or(u32::MAX))
            .to_vec()
    }
}

/// The remembered settings with the link's scenario over them (a motion file remembered from an
/// earlier visit is gone with that page), and its first solve requested; or why the link was
/// refused (the remembered scenario is solved then).
fn early_start() -> (EarlyStart, Option<String>) {
    let mut early = EarlyStart::remembered();
    let mut scenario = early.settings.scenario.clone();
    scenario.file = None;
    let fragment = window_fragment().unwrap_or_default();
    let link_error = match apply_fragment(&scenario, &fragment) {
        Ok(s) => {
            scenario = s;
            None
        }
        Err(e) => Some(e.to_string()),
    };
    early.settings.scenario = scenario;
    if solving_off() {
        early.switch_off_solving();
    }
    early.solve();
    (early, link_error)
}

/// `?solve=off` in the page's URL: the page without its solves (the end-to-end test's baseline
/// for how long the page's own tasks are while a slider moves).
fn solving_off() -> bool {
    web_sys::window()
        .and_then(|w| w.location().search().ok())
        .is_some_and(|q| {
            q.trim_start_matches('?')
                .split('&')
                .any(|kv| kv == "solve=off")
        })
}

/// The app with what only the page has: the link in the URL and the published state.
struct WebApp {
    app: ShoulderApp,
    /// The fragment the URL has now, as last read or written (no `#`).
    fragment: String,
    /// `WebGPU` or `WebGL2` (or what else wgpu chose).
    backend: String,
    /// Solves shown so far.
    solved: u64,
    /// Page clock [ms] when the first solve was shown.
    first_solved_ms: Option<f64>,
    /// The evaluation shown at the last frame (to count new ones).
    shown: Option<Arc<crate::pipeline::Evaluation>>,
    /// The state last published.
    published: String,
}

fn window_fragment() -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    Some(hash.strip_prefix('#').unwrap_or(&hash).to_string())
}

fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| js_sys::Reflect::get(&w, &JsValue::from_str("performance")).ok())
        .and_then(|p| {
            let now = js_sys::Reflect::get(&p, &JsValue::from_str("now")).ok()?;
            now.dyn_ref::<js_sys::Function>()?.call0(&p).ok()?.as_f64()
        })
        .unwrap_or(0.0)
}

impl WebApp {
    fn new(
        cc: &eframe::CreationContext<'_>,
        early: EarlyStart,
        link_error: Option<String>,
    ) -> Self {
        let mut app = ShoulderApp::from_early(cc, early);
        let backend = match cc
            .wgpu_render_state
            .as_ref()
            .map(|rs| rs.adapter.get_info())
        {
            Some(info) => match info.backend {
                wgpu::Backend::BrowserWebGpu => "WebGPU".to_string(),
                wgpu::Backend::Gl => "WebGL2".to_string(),
                other => format!("{other:?}"),
            },
            None => "none".to_string(),
        };
        if link_error.is_some() {
            app.error = link_error;
        }
        let fragment = window_fragment().unwrap_or_default();
        if solving_off() {
            app.solver.switch_off();
            app.status = "solving is switched off (?solve=off)".into();
        }
        Self {
            app,
            fragment,
            backend,
            solved: 0,
            first_solved_ms: None,
            shown: None,
            published: String::new(),
        }
    }

    /// A fragment the user (or a link) put in the URL: its scenario replaces the current one.
    fn follow_link(&mut self) {
        let Some(now) = window_fragment() else {
            return;
        };
        if now == self.fragment {
            return;
        }
        self.fragment = now;
        match apply_fragment(&self.app.settings.scenario, &self.fragment) {
            Ok(s) => {
                self.app.error = None;
                self.app.set_scenario(s);
            }
            Err(e) => self.app.error = Some(e.to_string()),
        }
    }

    /// The scenario as edited: written into the URL (without a new history entry).
    fn update_link(&mut self, ctx: &egui::Context) {
        // Not while a slider (or anything) is dragged: the browser takes milliseconds to
        // rewrite the URL, and the link is written once the drag ends.
        if ctx.input(|i| i.pointer.any_down()) {
            return;
        }
        let wanted = scenario_to_fragment(&self.app.settings.scenario);
        // A motion file cannot travel in a link; in posture mode the file is not shown.
        let s = &self.app.settings.scenario;
        if wanted == self.fragment || (s.file.is_some() && !s.is_posture()) {
            return;
        }
        let written = web_sys::window().and_then(|w| {
            w.history()
                .ok()?
                .replace_state_with_url(&JsValue::NULL, "", Some(&format!("#{wanted}")))
                .ok()
        });
        if written.is_some() {
            self.fragment = wanted;
        }
    }

    fn publish(&mut self) {
        let a = &self.app;
        let shown = a.current.as_ref().map(|c| c.evaluation.clone());
        let new = match (&shown, &self.shown) {
            (Some(now), Some(before)) => !Arc::ptr_eq(now, before),
            (Some(_), None) => true,
            _ => false,
        };
        if new {
            self.solved += 1;
            self.first_solved_ms.get_or_insert_with(now_ms);
        }
        self.shown = shown;
        let frame = a.frame();
        let (frames, solve_ms, nmfp, peak, checksum) = match &a.current {
            Some(c) => {
                let e = &c.evaluation;
                let nmfp = frame.and_then(|f| e.frames.get(f)).map(|f| f.nmfp.clone());
                let checksum: f64 = e
                    .frames
                    .iter()
                    .flat_map(|f| f.nmfp.iter())
                    .filter(|x| x.is_finite())
                    .sum();
                (
                    e.frames.len(),
                    Some(c.elapsed.as_secs_f64() * 1e3),
                    nmfp,
                    Some(e.summary.peak_nmfp.clone()),
                    Some(checksum),
                )
            }
            None => (0, None, None, None, None),
        };
        let s = &a.settings.scenario;
        let state = serde_json::json!({
            "solved": self.solved,
            "solving": a.solving(),
            "frames": frames,
            "backend": self.backend,
            "fragment": self.fragment,
            "theta": s.theta,
            "mode": s.mode.name(),
            "file": s.file.as_ref().map(|f| f.display().to_string()),
            "error": a.error,
            "status": a.status,
            "bones": a.bones_shown().map(|b| b.name()),
            "solve_ms": solve_ms,
            "first_solved_ms": self.first_solved_ms,
            "frame": frame,
            "nmfp_at_cursor": nmfp,
            "peak_nmfp": peak,
            "checksum": checksum,
            "viewport": a.viewport_rect.map(|r| [r.min.x, r.min.y, r.max.x, r.max.y]),
            "theta_slider": a.theta_slider_rect.map(|r| [r.min.x, r.min.y, r.max.x, r.max.y]),
            "camera": a.camera.map(|c| serde_json::json!({
                "yaw": c.yaw, "pitch": c.pitch, "distance": c.distance,
            })),
        })
        .to_string();
        if state == self.published {
            return;
        }
        if let Some(w) = web_sys::window() {
            if let Ok(v) = js_sys::JSON::parse(&state) {
                let _ = js_sys::Reflect::set(&w, &JsValue::from_str("shoulderlab_state"), &v);
            }
        }
        self.published = state;
    }
}

impl eframe::App for WebApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.follow_link();
        self.app.ui(ui, frame);
        self.update_link(ui.ctx());
        self.publish();
    }
}
