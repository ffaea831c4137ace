//! The browser side of the platform seam ([`super`]), wasm only: the page's file picker feeds
//! picked motion files to the app, exports leave as downloads, a PNG of the view is read back
//! from the GPU without blocking, the anatomical bone meshes are fetched beside the module, and
//! the solve runs inline on the page's one thread.
//!
//! In: the `<input type="file" id="motion-file">` of `web/index.html` (made here if the page
//! has none); its files are read asynchronously and wait in an inbox that the app empties once
//! per frame. `bones.slbm` ([`BONE_MESHES_FILE`]), fetched when the app starts from beside the
//! module's JS (`pkg/`, where `web/build.sh` copies it; the URL is resolved against the
//! module's own, so a site under a sub-path works), waits likewise. Out: a download (a Blob
//! behind a temporary object URL and an `<a download>`); jobs, one frame after their request.

use std::cell::RefCell;
use std::path::Path;
use std::rc::Rc;
use std::time::Duration;

pub use web_time::Instant;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;

use super::{AppCreator, BrowserError, PickedFile, Picker, SaveError, SaveFile, WindowError};
use crate::export::Writer;
use crate::render::{GpuContext, Offscreen, PendingImage, RenderError};
use crate::scene::image::RgbaImage;
use crate::scene::Scene;

/// Id of the file input element.
pub const FILE_INPUT_ID: &str = "motion-file";

/// The anatomical bone meshes' file, beside the module (`web/build.sh` copies
/// `assets/model/bones.slbm` into `pkg/`).
pub const BONE_MESHES_FILE: &str = "bones.slbm";

/// The bone meshes are not in the wasm: the page fetches them ([`BONE_MESHES_FILE`]).
pub const EMBEDS_BONE_MESHES: bool = false;

/// Free `value` in a task of its own after this one (a trial's result is thousands of
/// allocations, a few milliseconds to free in the browser: not within the frame that shows the
/// next one).
pub fn drop_later<T: 'static>(value: T) {
    let mut value = Some(value);
    let free = Closure::once_into_js(move || drop(value.take()));
    // Without a timer (no window) the closure, and the value with it, is freed here.
    if let Some(w) = web_sys::window() {
        let _ = w.set_timeout_with_callback_and_timeout_and_arguments_0(free.unchecked_ref(), 0);
    }
}

/// A warning for the browser's console.
pub fn warn(message: &str) {
    log::warn!("{message}");
}

#[wasm_bindgen]
extern "C" {
    /// The URL of the module's JS glue (`pkg/shoulderlab.js`), which the bone meshes lie beside.
    #[wasm_bindgen(thread_local_v2, js_namespace = ["import", "meta"], js_name = url)]
    static MODULE_URL: String;
}

/// What the fetch of the bone meshes delivered (taken once), and whom to wake then.
#[derive(Default)]
struct BoneMeshFetch {
    arrived: Rc<RefCell<Option<Result<Vec<u8>, BrowserError>>>>,
    wake: Rc<RefCell<Option<egui::Context>>>,
}

impl BoneMeshFetch {
    /// Start fetching [`BONE_MESHES_FILE`] beside the module.
    fn start() -> Self {
        let fetch = Self::default();
        let (arrived, wake) = (fetch.arrived.clone(), fetch.wake.clone());
        wasm_bindgen_futures::spawn_local(async move {
            let got = fetch_beside_module(BONE_MESHES_FILE).await;
            *arrived.borrow_mut() = Some(got);
            if let Some(ctx) = wake.borrow().as_ref() {
                ctx.request_repaint();
            }
        });
        fetch
    }
}

/// The bytes of `file`, resolved against the module's URL.
async fn fetch_beside_module(file: &str) -> Result<Vec<u8>, BrowserError> {
    use wasm_bindgen_futures::JsFuture;
    let base = MODULE_URL.with(Clone::clone);
    let url = web_sys::Url::new_with_base(file, &base)
        .map_err(|e| format!("cannot resolve {file} against {base}: {}", js_error(&e)))?
        .href();
    let failed = |e: String| BrowserError(format!("cannot fetch {url}: {e}"));
    let window = web_sys::window().ok_or_else(|| failed("no window".into()))?;
    let response: web_sys::Response = JsFuture::from(window.fetch_with_str(&url))
        .await
        .map_err(|e| failed(js_error(&e)))?
        .dyn_into()
        .map_err(|_| failed("the answer is not a Response".into()))?;
    if !response.ok() {
        return Err(failed(format!(
            "the server answered {} {}",
            response.status(),
            response.status_text()
        )));
    }
    let body = response.array_buffer().map_err(|e| failed(js_error(&e)))?;
    let buf = JsFuture::from(body)
        .await
        .map_err(|e| failed(js_error(&e)))?;
    Ok(js_sys::Uint8Array::new(&buf).to_vec())
}

/// The page's file input and what it has delivered.
pub struct WebIo {
    input: Option<web_sys::HtmlInputElement>,
    inbox: Rc<RefCell<Vec<PickedFile>>>,
    /// Woken when a file arrives (egui paints only when asked).
    wake: Rc<RefCell<Option<egui::Context>>>,
}

fn js_error(e: &JsValue) -> String {
    e.as_string()
        .or_else(|| {
            e.dyn_ref::<js_sys::Error>()
                .map(|e| String::from(e.message()))
        })
        .unwrap_or_else(|| format!("{e:?}"))
}

impl WebIo {
    /// Find (or make) the file input and listen to it. Without a document (a worker) there is
    /// no picker, and [`WebIo::open_picker`] says so.
    pub fn new() -> Self {
        let inbox: Rc<RefCell<Vec<PickedFile>>> = Rc::default();
        let wake: Rc<RefCell<Option<egui::Context>>> = Rc::default();
        let input = Self::attach(&inbox, &wake)
            .map_err(|e| log::warn!("no file input: {e}"))
            .ok();
        Self { input, inbox, wake }
    }

    fn attach(
        inbox: &Rc<RefCell<Vec<PickedFile>>>,
        wake: &Rc<RefCell<Option<egui::Context>>>,
    ) -> Result<web_sys::HtmlInputElement, BrowserError> {
        let document = web_sys::window()
            .and_then(|w| w.document())
            .ok_or("the page has no document")?;
        let input: web_sys::HtmlInputElement = match document.get_element_by_id(FILE_INPUT_ID) {
            Some(e) => e
                .dyn_into()
                .map_err(|_| format!("#{FILE_INPUT_ID} is not an <input>"))?,
            None => {
                let e: web_sys::HtmlInputElement = document
                    .create_element("input")
                    .map_err(|e| js_error(&e))?
                    .dyn_into()
                    .map_err(|_| "cannot make an <input>".to_string())?;
                e.set_id(FILE_INPUT_ID);
                e.set_hidden(true);
                document
                    .body()
                    .ok_or("the page has no body")?
                    .append_child(&e)
                    .map_err(|e| js_error(&e))?;
                e
            }
        };
        input.set_type("file");
        // Motion files, scenario files in their JSON form (`crate::scenario::file`) and
        // measured joint forces (OrthoLoad text, CSV).
        input.set_accept(".trc,.c3d,.csv,.json,.txt");
        let inbox = inbox.clone();
        let wake = wake.clone();
        let target = input.clone();
        let on_change = Closure::<dyn FnMut()>::new(move || {
            let Some(files) = target.files() else {
                return;
            };
            for i in 0..files.length() {
                let Some(file) = files.get(i) else {
                    continue;
                };
                let inbox = inbox.clone();
                let wake = wake.clone();
                wasm_bindgen_futures::spawn_local(async move {
                    let name = file.name();
                    let bytes = wasm_bindgen_futures::JsFuture::from(file.array_buffer())
                        .await
                        .map(|buf| js_sys::Uint8Array::new(&buf).to_vec())
                        .map_err(|e| {
                            BrowserError(format!(
                                "the browser could not read {name}: {}",
                                js_error(&e)
                            ))
                        });
                    inbox.borrow_mut().push(PickedFile { name, bytes });
                    if let Some(ctx) = wake.borrow().as_ref() {
                        ctx.request_repaint();
                    }
                });
            }
            // Picking the same file again must fire `change` again.
            target.set_value("");
        });
        input
            .add_event_listener_with_callback("change", on_change.as_ref().unchecked_ref())
            .map_err(|e| js_error(&e))?;
        // The listener lives as long as the page.
        on_change.forget();
        Ok(input)
    }

    /// Open the browser's file picker (it answers later, through [`WebIo::take_picked`]).
    pub fn open_picker(&self) -> Result<(), BrowserError> {
        match &self.input {
            Some(i) => {
                i.click();
                Ok(())
            }
            None => Err("this page has no file input".into()),
        }
    }

    /// The files read since the last call, in the order they arrived; `ctx` is woken when
    /// the next one arrives.
    pub fn take_picked(&self, ctx: &egui::Context) -> Vec<PickedFile> {
        if self.wake.borrow().is_none() {
            *self.wake.borrow_mut() = Some(ctx.clone());
        }
        std::mem::take(&mut *self.inbox.borrow_mut())
    }
}

impl Default for WebIo {
    fn default() -> Self {
        Self::new()
    }
}

/// Offer `bytes` as a download named `name` of type `mime`.
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), BrowserError> {
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let parts = js_sys::Array::new();
    parts.push(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)
        .map_err(|e| js_error(&e))?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(|e| js_error(&e))?;
    let a: web_sys::HtmlAnchorElement = document
        .create_element("a")
        .map_err(|e| js_error(&e))?
        .dyn_into()
        .map_err(|_| "cannot make an <a>".to_string())?;
    a.set_href(&url);
    a.set_download(name);
    a.set_hidden(true);
    let body = document.body().ok_or("no body")?;
    body.append_child(&a).map_err(|e| js_error(&e))?;
    a.click();
    let _ = body.remove_child(&a);
    // Revoke the URL once the download has had time to start.
    let revoke = Closure::once_into_js(move || {
        let _ = web_sys::Url::revoke_object_url(&url);
    });
    window
        .set_timeout_with_callback_and_timeout_and_arguments_0(revoke.unchecked_ref(), 10_000)
        .map_err(|e| js_error(&e))?;
    Ok(())
}

/// The local storage key of the remembered settings (JSON; eframe kept RON under
/// `shoulderlab-settings` before, which is left alone).
pub const SETTINGS_KEY: &str = "shoulderlab.settings.json";

/// The page's local storage (through `Reflect`: no web-sys feature needed), or why not.
fn local_storage() -> Result<JsValue, BrowserError> {
    let window = web_sys::window().ok_or("no window")?;
    let storage = js_sys::Reflect::get(&window, &JsValue::from_str("localStorage"))
        .map_err(|e| format!("no local storage: {}", js_error(&e)))?;
    if storage.is_null() || storage.is_undefined() {
        return Err("this page has no local storage".into());
    }
    Ok(storage)
}

/// `storage.method(args…)`.
fn call_storage(method: &str, args: &[&str]) -> Result<JsValue, BrowserError> {
    let storage = local_storage()?;
    let f: js_sys::Function = js_sys::Reflect::get(&storage, &JsValue::from_str(method))
        .map_err(|e| js_error(&e))?
        .dyn_into()
        .map_err(|_| format!("localStorage.{method} is not a function"))?;
    let args: js_sys::Array = args.iter().map(|a| JsValue::from_str(a)).collect();
    f.apply(&storage, &args)
        .map_err(|e| BrowserError(format!("localStorage.{method}: {}", js_error(&e))))
}

/// The remembered settings (None: none yet).
pub fn load_settings() -> Result<Option<super::StoredSettings>, String> {
    let v = call_storage("getItem", &[SETTINGS_KEY]).map_err(|e| e.0)?;
    Ok(v.as_string().map(|text| super::StoredSettings {
        text,
        place: format!("the browser's local storage ({SETTINGS_KEY})"),
    }))
}

/// Remember the settings.
pub fn save_settings(text: &str) -> Result<(), String> {
    call_storage("setItem", &[SETTINGS_KEY, text])
        .map(|_| ())
        .map_err(|e| e.0)
}

/// Keep unreadable remembered settings under another key; returns which.
pub fn set_settings_aside(text: &str) -> Result<String, String> {
    let aside = format!("{SETTINGS_KEY}.unreadable");
    call_storage("setItem", &[&aside, text]).map_err(|e| e.0)?;
    Ok(format!("local storage key {aside}"))
}

/// Exports leave as downloads: no folders, no image sequences.
pub const HAS_FOLDERS: bool = false;
/// The form File ▸ Save scenario downloads: JSON (the module has no TOML parser; the same
/// document, `crate::scenario::file`).
pub const SCENARIO_FORMAT: crate::scenario::file::Format = crate::scenario::file::Format::Json;
/// The menus' verb for saving an export.
pub const SAVE_VERB: &str = "Download";
/// The status line's verb for a saved export.
pub const SAVED_VERB: &str = "downloaded";
/// The largest side of an exported image [px] (WebGL2's usual texture limit).
pub const MAX_IMAGE_SIDE: u32 = 4096;
/// Lines of the reach envelope's grid per worker step: two (14 holds at the default grid), so
/// that a frame is drawn between steps and the page stays responsive.
pub const ENVELOPE_LINES_PER_STEP: usize = 2;
/// How long the app's first frames wait for the first solve before they draw the whole
/// app without it. The worker's answer is a message, which the page reads only between its
/// frames, and the browser starts a frame before it reads messages that came in during the
/// long task that set up the GPU: a whole first frame (most of a second with WebGL2 on a
/// software GPU) would push the answer to the second. Small frames meanwhile let it in.
pub const FIRST_ANSWER_WAIT: Option<std::time::Duration> = Some(std::time::Duration::from_secs(1));

/// What the browser keeps in the app: the file picker, a PNG export waiting for the GPU and
/// the fetch of the bone meshes.
pub struct PlatformState {
    io: WebIo,
    png: Option<(Offscreen, PendingImage)>,
    bones: BoneMeshFetch,
}

impl Default for PlatformState {
    fn default() -> Self {
        Self::new()
    }
}

impl PlatformState {
    /// Attach to the page's file input; start fetching the bone meshes.
    pub fn new() -> Self {
        Self {
            io: WebIo::new(),
            png: None,
            bones: BoneMeshFetch::start(),
        }
    }

    /// The bytes of the bone meshes fetched beside the module, or why they did not arrive,
    /// once; `ctx` is woken when they arrive.
    pub fn take_bone_meshes(
        &mut self,
        ctx: &egui::Context,
    ) -> Option<Result<Vec<u8>, BrowserError>> {
        if self.bones.wake.borrow().is_none() {
            *self.bones.wake.borrow_mut() = Some(ctx.clone());
        }
        self.bones.arrived.borrow_mut().take()
    }

    /// File ▸ Open: the browser's own picker; what it reads arrives through
    /// [`PlatformState::take_picked`].
    pub fn open_picker(&mut self) -> Result<Picker, BrowserError> {
        self.io.open_picker().map(|()| Picker::Opened)
    }

    /// The files the picker read since the last call; `ctx` is woken when the next arrives.
    pub fn take_picked(&mut self, ctx: &egui::Context) -> Vec<PickedFile> {
        self.io.take_picked(ctx)
    }

    /// Offer the files as downloads (`writer` and `dir` are the desktop's); returns their
    /// names.
    pub fn save_all(
        &mut self,
        _writer: &Writer,
        _dir: &Path,
        files: &[SaveFile<'_>],
    ) -> Result<Vec<String>, SaveError> {
        for f in files {
            download(f.name, f.mime, f.bytes)?;
        }
        Ok(files.iter().map(|f| f.name.to_string()).collect())
    }

    /// Start rendering `scene` at `size` [px]; the image is read back without blocking and
    /// arrives through [`PlatformState::poll_png`].
    pub fn render_png(
        &mut self,
        gpu: GpuContext,
        scene: &Scene,
        size: [u32; 2],
    ) -> Result<Option<RgbaImage>, RenderError> {
        let mut off = Offscreen::with_gpu(gpu, 1);
        let pending = off.start_render(scene, size[0], size[1])?;
        self.png = Some((off, pending));
        Ok(None)
    }

    /// The PNG started by [`PlatformState::render_png`], once the GPU has handed it back.
    pub fn poll_png(&mut self, ctx: &egui::Context) -> Option<Result<RgbaImage, RenderError>> {
        let (mut off, pending) = self.png.take()?;
        let _ = off.gpu.device.poll(wgpu::PollType::Poll);
        match off.finish_render(&pending) {
            Ok(Some(img)) => Some(Ok(img)),
            Ok(None) => {
                self.png = Some((off, pending));
                ctx.request_repaint_after(Duration::from_millis(30));
                None
            }
            Err(e) => Some(Err(e)),
        }
    }
}

/// The browser starts the app from `src/web.rs` (eframe's `WebRunner`), not in a window of
/// its own.
pub fn run_window(
    _title: &str,
    _inner_size: [f32; 2],
    _create: AppCreator,
) -> Result<(), WindowError> {
    Err(WindowError(
        "the browser build starts the app from src/web.rs".into(),
    ))
}

/// Runs jobs: on the page's only thread ([`Worker::new`]), or in a Web Worker with a second
/// instance of the module ([`Worker::remote`]).
///
/// Inline, a job runs one frame after its request, so that the frame before shows "solving…",
/// and not while a slider is still moving (each change requests anew and so waits another
/// frame). `run` may answer `None` for a job whose answer is no longer wanted.
///
/// Remote, each job goes to the worker as bytes ([`super::Wire`]) at once and its answer comes
/// back as bytes between frames, the page's thread staying free meanwhile; the worker reports
/// the job's progress into the job's [`crate::pipeline::Progress`]. Should the worker fail
/// (its script missing from the server, the module not starting in it), the worker falls back
/// to running the jobs inline, the job in flight included, with a warning in the console.
pub struct Worker<J, D> {
    run: Box<dyn FnMut(J) -> Option<D>>,
    /// The job waiting, and whether a frame has been shown since it was queued.
    queued: Option<(J, bool)>,
    /// The Web Worker, when the jobs run there.
    remote: Option<Remote<J, D>>,
}

/// A Web Worker running jobs, and what it has sent back.
struct Remote<J, D> {
    worker: web_sys::Worker,
    /// Answers read (in the message's own task, not in the frame that shows them).
    inbox: Rc<RefCell<std::collections::VecDeque<D>>>,
    /// The progress of the job in flight, which the worker's reports update.
    progress: Rc<RefCell<Option<crate::pipeline::Progress>>>,
    /// Why the worker stopped, once it has.
    failed: Rc<RefCell<Option<String>>>,
    /// Whether the worker has answered at all (it says `started` when the module arrives, or
    /// failed to load).
    heard: Rc<std::cell::Cell<bool>>,
    /// The bytes of the job in flight (run inline if the worker fails).
    in_flight: Option<Vec<u8>>,
    encode: fn(&J) -> Vec<u8>,
    decode_job: fn(&[u8]) -> Result<J, BrowserError>,
    progress_of: fn(&J) -> crate::pipeline::Progress,
    /// The listeners, kept as long as the worker.
    _listeners: (
        Closure<dyn FnMut(web_sys::MessageEvent)>,
        Closure<dyn FnMut(web_sys::Event)>,
    ),
}

impl<J, D> Drop for Remote<J, D> {
    fn drop(&mut self) {
        self.worker.terminate();
    }
}

impl<J: 'static, D: 'static> Remote<J, D> {
    /// Start `script` (resolved against the module's URL) as a module worker and hand it this
    /// module, compiled, so that it instantiates its own copy without fetching or compiling.
    fn start(script: &str) -> Result<Self, BrowserError>
    where
        J: super::RemoteJob,
        D: super::Wire,
    {
        let base = MODULE_URL.with(Clone::clone);
        let url = web_sys::Url::new_with_base(script, &base)
            .map_err(|e| format!("cannot resolve {script} against {base}: {}", js_error(&e)))?
            .href();
        let options = web_sys::WorkerOptions::new();
        options.set_type(web_sys::WorkerType::Module);
        let worker = web_sys::Worker::new_with_options(&url, &options)
            .map_err(|e| format!("cannot start the worker {url}: {}", js_error(&e)))?;
        let inbox: Rc<RefCell<std::collections::VecDeque<D>>> = Rc::default();
        let progress: Rc<RefCell<Option<crate::pipeline::Progress>>> = Rc::default();
        let failed: Rc<RefCell<Option<String>>> = Rc::default();
        let heard: Rc<std::cell::Cell<bool>> = Rc::default();
        let on_message = {
            let (inbox, progress, failed) = (inbox.clone(), progress.clone(), failed.clone());
            let heard = heard.clone();
            Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                heard.set(true);
                let data = e.data();
                let get = |key: &str| js_sys::Reflect::get(&data, &JsValue::from_str(key)).ok();
                if let Some(bytes) = get("reply").filter(|v| !v.is_undefined()) {
                    match D::from_wire(&js_sys::Uint8Array::new(&bytes).to_vec()) {
                        Ok(d) => inbox.borrow_mut().push_back(d),
                        Err(e) => warn(&format!(
                            "an answer of the solver worker was unreadable: {e}"
                        )),
                    }
                } else if let Some(p) = get("progress").filter(|v| !v.is_undefined()) {
                    let p = js_sys::Uint32Array::new(&p).to_vec();
                    if let (Some(job), &[done, total]) = (progress.borrow().as_ref(), p.as_slice())
                    {
                        job.report(done as usize, total as usize);
                    }
                } else if let Some(why) = get("failed").filter(|v| !v.is_undefined()) {
                    *failed.borrow_mut() =
                        Some(why.as_string().unwrap_or_else(|| format!("{why:?}")));
                }
            })
        };
        let on_error = {
            let (failed, url, heard) = (failed.clone(), url.clone(), heard.clone());
            Closure::<dyn FnMut(web_sys::Event)>::new(move |e: web_sys::Event| {
                heard.set(true);
                let why = e
                    .dyn_ref::<web_sys::ErrorEvent>()
                    .map(|e| e.message())
                    .filter(|m| !m.is_empty())
                    .unwrap_or_else(|| format!("{url} did not load"));
                failed.borrow_mut().get_or_insert(why);
            })
        };
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        let hello = js_sys::Object::new();
        js_sys::Reflect::set(
            &hello,
            &JsValue::from_str("module"),
            &wasm_bindgen::module(),
        )
        .map_err(|e| js_error(&e))?;
        worker
            .post_message(&hello)
            .map_err(|e| format!("cannot send the module to {url}: {}", js_error(&e)))?;
        Ok(Self {
            worker,
            inbox,
            progress,
            failed,
            heard,
            in_flight: None,
            encode: |j: &J| j.to_wire(),
            decode_job: |b: &[u8]| J::from_wire(b),
            progress_of: |j: &J| j.progress().clone(),
            _listeners: (on_message, on_error),
        })
    }

    /// Send `bytes` (a job) to the worker.
    fn post(&self, bytes: &[u8]) -> Result<(), BrowserError> {
        let buf = js_sys::Uint8Array::from(bytes);
        let msg = js_sys::Object::new();
        js_sys::Reflect::set(&msg, &JsValue::from_str("job"), &buf).map_err(|e| js_error(&e))?;
        let transfer = js_sys::Array::of1(&buf.buffer());
        self.worker
            .post_message_with_transfer(&msg, &transfer)
            .map_err(|e| BrowserError(js_error(&e)))
    }
}

impl<J: 'static, D: 'static> Worker<J, D> {
    /// Nothing queued yet; `run` is kept between jobs, which run inline.
    pub fn new(run: impl FnMut(J) -> Option<D> + 'static) -> Self {
        Self {
            run: Box::new(run),
            queued: None,
            remote: None,
        }
    }

    /// Jobs run in the Web Worker `script` (beside the module), which runs the same service
    /// in its own instance of the module; `run` runs them inline should the worker fail (or
    /// not start).
    pub fn remote(script: &str, run: impl FnMut(J) -> Option<D> + 'static) -> Self
    where
        J: super::RemoteJob,
        D: super::Wire,
    {
        let mut w = Self::new(run);
        match Remote::start(script) {
            Ok(r) => w.remote = Some(r),
            Err(e) => warn(&format!("solving on the page's thread: {e}")),
        }
        w
    }

    /// Whether the jobs sent so far have reached where they run: inline at once; a Web Worker
    /// once it has answered (its first message, `started`, or its failure). Until the page's
    /// thread has a moment after the worker's script ran, the messages posted to it (the
    /// module, the first job) wait in the page: `src/web.rs` waits for this before it sets up
    /// the GPU, a task of most of a second with WebGL2, so that the first solve runs meanwhile.
    pub fn started(&self) -> bool {
        self.remote.as_ref().is_none_or(|r| r.heard.get())
    }

    /// Queue a job (replacing any queued one); a remote worker gets it at once.
    pub fn send(&mut self, job: J) {
        if let Some(r) = &mut self.remote {
            let bytes = (r.encode)(&job);
            *r.progress.borrow_mut() = Some((r.progress_of)(&job));
            match r.post(&bytes) {
                Ok(()) => {
                    r.in_flight = Some(bytes);
                    return;
                }
                Err(e) => {
                    warn(&format!(
                        "the solver worker cannot be reached ({e}); solving on the page's thread"
                    ));
                    self.remote = None;
                }
            }
        }
        self.queued = Some((job, false));
    }

    /// The next answer: from the remote worker as soon as it has sent one; inline, the queued
    /// job's answer on the second call after its request (see [`Worker`]).
    pub fn try_recv(&mut self) -> Option<D> {
        if let Some(r) = &mut self.remote {
            let failed = r.failed.borrow_mut().take();
            if let Some(why) = failed {
                // Run the job in flight here instead.
                warn(&format!(
                    "the solver worker stopped ({why}); solving on the page's thread"
                ));
                let job = r.in_flight.take().map(|b| (r.decode_job)(&b));
                self.remote = None;
                if let Some(Ok(job)) = job {
                    self.queued = Some((job, false));
                }
            } else {
                return r.inbox.borrow_mut().pop_front();
            }
        }
        match &mut self.queued {
            Some((_, seen)) if !*seen => {
                *seen = true;
                None
            }
            Some(_) => self.run_queued(),
            None => None,
        }
    }

    /// Run the queued job now (tests and exports wait for it); from a remote worker, the
    /// answer if one has arrived (the page cannot block).
    pub fn recv_timeout(&mut self, _timeout: Duration) -> Option<D> {
        if self.remote.is_some() {
            return self.try_recv();
        }
        self.run_queued()
    }

    fn run_queued(&mut self) -> Option<D> {
        let (job, _) = self.queued.take()?;
        (self.run)(job)
    }
}
