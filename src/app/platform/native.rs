//! The desktop side of the platform seam ([`super`]): a worker thread, the app's own file
//! dialog (no system picker), exports written into the export folder, PNGs rendered at once,
//! bone meshes embedded in the program, and a window of its own.
//!
//! In: jobs, export bytes, scenes to render. Out: finished jobs from the thread; files
//! written; images; the window.

use std::path::Path;
use std::sync::mpsc::{channel, Receiver, Sender};
use std::time::Duration;
pub use std::time::Instant;

use super::{AppCreator, PickedFile, Picker, SaveError, SaveFile, WindowError};
use crate::export::Writer;
use crate::render::{GpuContext, Offscreen, RenderError};
use crate::scene::image::RgbaImage;
use crate::scene::Scene;

/// Exports go into a folder, and image sequences can be written.
pub const HAS_FOLDERS: bool = true;
/// The form File ▸ Save scenario writes: TOML (`crate::scenario::file`).
pub const SCENARIO_FORMAT: crate::scenario::file::Format = crate::scenario::file::Format::Toml;
/// The menus' verb for saving an export.
pub const SAVE_VERB: &str = "Export";
/// The status line's verb for a saved export.
pub const SAVED_VERB: &str = "wrote";
/// The largest side of an exported image [px].
pub const MAX_IMAGE_SIDE: u32 = 8192;
/// Lines of the reach envelope's grid per worker step: all of them (the worker thread spreads
/// them over the cores).
pub const ENVELOPE_LINES_PER_STEP: usize = usize::MAX;
/// How long the app's first frames wait for the first solve: not at all (the answer comes
/// through a channel the frame reads; the window shows "solving…" meanwhile).
pub const FIRST_ANSWER_WAIT: Option<std::time::Duration> = None;

/// The anatomical bone meshes are embedded in the program (the solver reads them).
pub const EMBEDS_BONE_MESHES: bool = true;

/// Free `value` (at once: the desktop frees a result in well under a millisecond).
pub fn drop_later<T: 'static>(value: T) {
    drop(value);
}

/// A warning for the console: stderr.
pub fn warn(message: &str) {
    eprintln!("shoulderlab: warning: {message}");
}

/// The file of the remembered settings: `$XDG_CONFIG_HOME/shoulderlab/settings.json`, else
/// `$HOME/.config/shoulderlab/settings.json`; None without either.
fn settings_path() -> Option<std::path::PathBuf> {
    let config = std::env::var_os("XDG_CONFIG_HOME")
        .map(std::path::PathBuf::from)
        .filter(|p| p.is_absolute())
        .or_else(|| {
            std::env::var_os("HOME")
                .map(std::path::PathBuf::from)
                .filter(|p| p.is_absolute())
                .map(|h| h.join(".config"))
        })?;
    Some(config.join("shoulderlab").join("settings.json"))
}

/// The remembered settings (None: none yet, or no home folder to keep them in).
pub fn load_settings() -> Result<Option<super::StoredSettings>, String> {
    let Some(path) = settings_path() else {
        return Ok(None);
    };
    match std::fs::read_to_string(&path) {
        Ok(text) => Ok(Some(super::StoredSettings {
            text,
            place: path.display().to_string(),
        })),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(format!("{}: {e}", path.display())),
    }
}

/// Remember the settings (written to a temporary file beside, then renamed over the old ones).
pub fn save_settings(text: &str) -> Result<(), String> {
    let path = settings_path().ok_or("neither XDG_CONFIG_HOME nor HOME is set")?;
    let failed = |e: std::io::Error| format!("{}: {e}", path.display());
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(failed)?;
    }
    let tmp = path.with_extension("json.writing");
    std::fs::write(&tmp, text).map_err(failed)?;
    std::fs::rename(&tmp, &path).map_err(failed)
}

/// Keep unreadable remembered settings beside, as `settings.json.unreadable` (the next save
/// writes new ones); returns where.
pub fn set_settings_aside(_text: &str) -> Result<String, String> {
    let path = settings_path().ok_or("neither XDG_CONFIG_HOME nor HOME is set")?;
    let aside = path.with_extension("json.unreadable");
    std::fs::rename(&path, &aside).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(aside.display().to_string())
}

/// The desktop keeps nothing of its own in the app.
#[derive(Default)]
pub struct PlatformState;

impl PlatformState {
    /// Nothing to set up.
    pub fn new() -> Self {
        Self
    }

    /// File ▸ Open: there is no system picker here; the app shows its own dialog.
    pub fn open_picker(&mut self) -> Result<Picker, super::BrowserError> {
        Ok(Picker::OwnDialog)
    }

    /// Files arrive only through the app's dialog.
    pub fn take_picked(&mut self, _ctx: &egui::Context) -> Vec<PickedFile> {
        Vec::new()
    }

    /// Write the files into `dir` through `writer` (every target checked first); returns
    /// their paths as shown to the user.
    pub fn save_all(
        &mut self,
        writer: &Writer,
        dir: &Path,
        files: &[SaveFile<'_>],
    ) -> Result<Vec<String>, SaveError> {
        let set: Vec<(&str, &[u8])> = files.iter().map(|f| (f.name, f.bytes)).collect();
        Ok(writer
            .write_all(dir, &set)?
            .iter()
            .map(|p| p.display().to_string())
            .collect())
    }

    /// Render `scene` at `size` [px]: at once on the desktop.
    pub fn render_png(
        &mut self,
        gpu: GpuContext,
        scene: &Scene,
        size: [u32; 2],
    ) -> Result<Option<RgbaImage>, RenderError> {
        let mut off = Offscreen::with_gpu(gpu, 1);
        off.render(scene, size[0], size[1]).map(Some)
    }

    /// Nothing is ever pending on the desktop.
    pub fn poll_png(&mut self, _ctx: &egui::Context) -> Option<Result<RgbaImage, RenderError>> {
        None
    }

    /// Nothing arrives: the bone meshes are embedded ([`EMBEDS_BONE_MESHES`]).
    pub fn take_bone_meshes(
        &mut self,
        _ctx: &egui::Context,
    ) -> Option<Result<Vec<u8>, super::BrowserError>> {
        None
    }
}

/// Runs jobs on a thread of its own: only the newest queued job runs (older queued ones are
/// dropped), and `run` may answer `None` for a job whose answer is no longer wanted.
pub struct Worker<J, D> {
    jobs: Sender<J>,
    done: Receiver<D>,
}

impl<J: Send + 'static, D: Send + 'static> Worker<J, D> {
    /// Start the thread; it keeps `run` (and what it captures, such as a cached pipeline)
    /// between jobs.
    pub fn new(mut run: impl FnMut(J) -> Option<D> + Send + 'static) -> Self {
        let (jobs, job_rx) = channel::<J>();
        let (done_tx, done) = channel::<D>();
        std::thread::Builder::new()
            .name("shoulderlab-worker".into())
            .spawn(move || {
                while let Ok(mut job) = job_rx.recv() {
                    // Only the newest request matters.
                    while let Ok(newer) = job_rx.try_recv() {
                        job = newer;
                    }
                    if let Some(d) = run(job) {
                        if done_tx.send(d).is_err() {
                            break;
                        }
                    }
                }
            })
            .ok();
        Self { jobs, done }
    }

    /// A worker for jobs that, in the browser, cross to a worker of their own as bytes
    /// (`script` beside the module there); on the desktop the same thread as
    /// [`Worker::new`], with the jobs as they are.
    pub fn remote(_script: &str, run: impl FnMut(J) -> Option<D> + Send + 'static) -> Self
    where
        J: super::RemoteJob,
        D: super::Wire,
    {
        Self::new(run)
    }

    /// Whether the jobs sent have reached the thread that runs them: always (the browser's
    /// Web Worker gets them only once the page's thread has a moment).
    pub fn started(&self) -> bool {
        true
    }

    /// Queue a job.
    pub fn send(&mut self, job: J) {
        let _ = self.jobs.send(job);
    }

    /// A finished job, if one is waiting.
    pub fn try_recv(&mut self) -> Option<D> {
        self.done.try_recv().ok()
    }

    /// Wait up to `timeout` for a finished job.
    pub fn recv_timeout(&mut self, timeout: Duration) -> Option<D> {
        self.done.recv_timeout(timeout).ok()
    }
}

/// Open a window titled `title` of `inner_size` [points] drawn with wgpu, showing the app that
/// `create` makes.
pub fn run_window(
    title: &str,
    inner_size: [f32; 2],
    create: AppCreator,
) -> Result<(), WindowError> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title(title)
            .with_inner_size(inner_size),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    eframe::run_native(title, options, Box::new(|cc| Ok(create(cc))))
        .map_err(|e| WindowError(e.to_string()))
}
