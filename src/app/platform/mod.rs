//! The one seam between the desktop and the browser builds of the app: the services that
//! differ live in [`native`] (threads, the file system, a window of its own) or `web` (one
//! thread, the page's file picker, downloads), with the same names and signatures, and the
//! rest of the app calls them without `cfg`s. The platform knows nothing of the app: it moves
//! bytes, jobs and images.
//!
//! Both sides provide:
//! - [`PlatformState`]: picking a motion file ([`PlatformState::open_picker`]: the app's own
//!   dialog on the desktop, the page's picker in the browser, whose files arrive through
//!   [`PlatformState::take_picked`]), saving exports ([`PlatformState::save_all`]: into the
//!   export folder, or as downloads) and a PNG of the view ([`PlatformState::render_png`]:
//!   at once on the desktop; read back from the GPU without blocking in the browser, then
//!   [`PlatformState::poll_png`]) and the anatomical bone meshes
//!   ([`PlatformState::take_bone_meshes`]: nothing on the desktop, which embeds them
//!   ([`EMBEDS_BONE_MESHES`]); in the browser the bytes of `bones.slbm`, fetched beside the
//!   module, once they have arrived, or why they did not);
//! - [`Worker`]: a background job runner — a thread on the desktop; in the browser the same job
//!   inline, one frame after its request ([`Worker::new`]), or in a Web Worker that runs a
//!   second instance of the module, fed with the job as bytes ([`Worker::remote`], [`Wire`];
//!   the solver);
//! - [`drop_later`]: a value freed after the current frame (in the browser in a task of its
//!   own, at once on the desktop);
//! - the remembered settings ([`load_settings`], [`save_settings`], [`set_settings_aside`]):
//!   a file in the user's config folder on the desktop, the page's local storage in the
//!   browser;
//! - [`Instant`] (std's clock panics in the browser; web-time is the same API on the page's
//!   clock), [`run_window`], [`warn`] (a warning for the console: stderr, or the browser's
//!   console), and the constants [`HAS_FOLDERS`], [`SAVE_VERB`], [`SCENARIO_FORMAT`] (the
//!   form a saved scenario takes: TOML on the desktop, JSON in the browser),
//!   [`SAVED_VERB`] and [`MAX_IMAGE_SIDE`] that the menus show, and how many lines of the
//!   reach envelope one worker step takes ([`ENVELOPE_LINES_PER_STEP`]) and how long the first
//!   frames wait for the first answer ([`FIRST_ANSWER_WAIT`]).

#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(not(target_arch = "wasm32"))]
pub use native::{
    drop_later, load_settings, run_window, save_settings, set_settings_aside, warn, Instant,
    PlatformState, Worker, EMBEDS_BONE_MESHES, ENVELOPE_LINES_PER_STEP, FIRST_ANSWER_WAIT,
    HAS_FOLDERS, MAX_IMAGE_SIDE, SAVED_VERB, SAVE_VERB, SCENARIO_FORMAT,
};

#[cfg(target_arch = "wasm32")]
pub mod web;
#[cfg(target_arch = "wasm32")]
pub use web::{
    drop_later, load_settings, run_window, save_settings, set_settings_aside, warn, Instant,
    PlatformState, Worker, EMBEDS_BONE_MESHES, ENVELOPE_LINES_PER_STEP, FIRST_ANSWER_WAIT,
    HAS_FOLDERS, MAX_IMAGE_SIDE, SAVED_VERB, SAVE_VERB, SCENARIO_FORMAT,
};

/// A job or an answer as bytes: what crosses to a worker with a memory of its own (the
/// browser's Web Worker, a second instance of the module; [`Worker::remote`]).
pub trait Wire: Sized {
    /// The bytes (a value that cannot be written becomes bytes that read back as its failure).
    fn to_wire(&self) -> Vec<u8>;
    /// The value, or why these bytes are not one.
    fn from_wire(bytes: &[u8]) -> Result<Self, BrowserError>;
}

/// A job that a worker of its own runs ([`Worker::remote`]): its progress is reported back to
/// the job's [`Progress`] on this side.
pub trait RemoteJob: Wire {
    /// The job's progress and cancel switch.
    fn progress(&self) -> &crate::pipeline::Progress;
}

/// The remembered settings as stored ([`load_settings`]), and where they are (for messages).
pub struct StoredSettings {
    /// The text (JSON).
    pub text: String,
    /// The file, or the browser's local storage key.
    pub place: String,
}

/// How File ▸ Open was answered.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Picker {
    /// The platform has no picker of its own: the app shows its file dialog.
    OwnDialog,
    /// The platform's picker is open; what it reads arrives through `take_picked`.
    Opened,
}

/// A file the user picked: its name and its bytes, or why they could not be read.
pub struct PickedFile {
    /// File name as the platform gives it (no folder).
    pub name: String,
    /// Contents, or the platform's error.
    pub bytes: Result<Vec<u8>, BrowserError>,
}

/// One export to save: its file name, MIME type and bytes.
pub struct SaveFile<'a> {
    /// File name.
    pub name: &'a str,
    /// MIME type (for a download).
    pub mime: &'a str,
    /// Contents.
    pub bytes: &'a [u8],
}

/// Why an export was not saved.
#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    /// Writing into the export folder failed.
    #[error(transparent)]
    Write(#[from] crate::export::WriteError),
    /// The browser refused the download.
    #[error("the browser refused the download: {0}")]
    Browser(#[from] BrowserError),
}

/// What the browser refused (a DOM call, a file read, a download), in its own words.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct BrowserError(pub String);

impl From<&str> for BrowserError {
    fn from(s: &str) -> Self {
        Self(s.to_string())
    }
}

impl From<String> for BrowserError {
    fn from(s: String) -> Self {
        Self(s)
    }
}

/// The app's window could not be opened.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "cannot open the app window: {0}. It needs a display (X11) and a GPU adapter; without a GPU \
     install mesa-vulkan-drivers; without a display run it under Xvfb, or use the batch \
     commands (`shoulderlab run`, `render`)"
)]
pub struct WindowError(pub String);

/// The app a window shows, made once the window has its GPU.
pub type AppCreator = Box<dyn FnOnce(&eframe::CreationContext<'_>) -> Box<dyn eframe::App>>;
