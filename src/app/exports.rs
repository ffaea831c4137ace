//! Exports from the app: the trial's tables (through [`crate::export`], the same files as
//! `shoulderlab run --out`), a PNG of the view at any size (rendered offscreen, not a screen
//! grab) and, where the platform has folders, an image sequence; and the File menu's items for
//! them.
//!
//! In: the shown result. Out: files in the export folder (desktop) or downloads (browser),
//! through [`super::platform::PlatformState::save_all`].

use std::path::Path;

use super::platform::{SaveError, SaveFile, HAS_FOLDERS, MAX_IMAGE_SIDE, SAVED_VERB, SAVE_VERB};
use super::ShoulderApp;
use crate::export::{WriteError, Writer};
use crate::render::{GpuContext, Offscreen, RenderError};
use crate::scene::image::RgbaImage;

/// The trial files the app exports ([`crate::export::trial_files`] names).
const APP_EXPORTS: [&str; 3] = ["frames.csv", "summary.json", "forces.sto"];

/// The file name of the view's PNG (the first free one of `shoulderlab_view.png`,
/// `shoulderlab_view_2.png`, … is offered).
const VIEW_PNG: &str = "shoulderlab_view.png";

/// The first name of `shoulderlab_view.png`, `shoulderlab_view_2.png`, … that is not a file in
/// `dir` (the save dialog's suggestion: an earlier export is never the default target).
pub fn free_png_name(dir: &Path) -> String {
    (1..10_000)
        .map(|k| match k {
            1 => VIEW_PNG.to_string(),
            k => format!("shoulderlab_view_{k}.png"),
        })
        .find(|n| !dir.join(n).exists())
        .unwrap_or_else(|| VIEW_PNG.to_string())
}

/// Why an export failed (shown in the status line).
#[derive(Debug, thiserror::Error)]
pub enum ExportFailure {
    /// There is no result to export yet.
    #[error("nothing solved yet")]
    NothingSolved,
    /// The GPU could not render or read back the image.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A file could not be written.
    #[error(transparent)]
    Write(#[from] WriteError),
    /// The export could not be saved (written or downloaded).
    #[error(transparent)]
    Save(#[from] SaveError),
}

impl ShoulderApp {
    /// The File menu's export items.
    pub(super) fn ui_exports(&mut self, ui: &mut egui::Ui) {
        if HAS_FOLDERS {
            ui.horizontal(|ui| {
                let l = ui.label("Export folder");
                let mut d = self.settings.export_dir.display().to_string();
                if ui.text_edit_singleline(&mut d).labelled_by(l.id).changed() {
                    self.settings.export_dir = d.into();
                }
            });
        }
        if ui
            .button(format!("{SAVE_VERB} CSV, JSON and STO"))
            .clicked()
        {
            self.status = match self.export_tables() {
                Ok(files) if HAS_FOLDERS => format!(
                    "wrote {} files in {}",
                    files.len(),
                    self.settings.export_dir.display()
                ),
                Ok(files) => format!("{SAVED_VERB} {} files", files.len()),
                Err(e) => format!("export failed: {e}"),
            };
            ui.close();
        }
        if ui
            .button(format!("{SAVE_VERB} the scenario (a scenario file)"))
            .on_hover_text(
                "The scenario as a file that `shoulderlab run FILE`, `--scenario FILE` and the File \
                 menu's Open read back",
            )
            .clicked()
        {
            self.status = match self.export_scenario() {
                Ok(files) => format!("{SAVED_VERB} {}", files.join(", ")),
                Err(e) => format!("export failed: {e}"),
            };
            ui.close();
        }
        ui.horizontal(|ui| {
            let l = ui.label("Image size");
            ui.add(egui::DragValue::new(&mut self.files.export_size[0]).range(16..=MAX_IMAGE_SIDE))
                .labelled_by(l.id);
            let x = ui.label("×");
            ui.add(egui::DragValue::new(&mut self.files.export_size[1]).range(16..=MAX_IMAGE_SIDE))
                .labelled_by(x.id);
        });
        if HAS_FOLDERS {
            // The save dialog: a folder, a name (the first free one offered), and an existing
            // file replaced only when asked.
            if ui.button("Save PNG of the view…").clicked() {
                let dir = self.settings.export_dir.clone();
                let name = free_png_name(&dir);
                self.files.dialog = Some(super::FileDialog::new(
                    super::DialogPurpose::SavePng,
                    dir,
                    name,
                ));
                ui.close();
            }
        } else if ui.button(format!("{SAVE_VERB} PNG of the view")).clicked() {
            self.status = match self.export_png(self.files.export_size) {
                Ok(Some(saved)) => format!("{SAVED_VERB} {saved}"),
                Ok(None) => "rendering the PNG…".into(),
                Err(e) => format!("export failed: {e}"),
            };
            ui.close();
        }
        if HAS_FOLDERS
            && ui
                .button("Export image sequence (one PNG per sample)")
                .clicked()
        {
            let dir = self.settings.export_dir.join("shoulderlab_frames");
            self.status = match self.export_sequence(&dir, self.files.export_size) {
                Ok(n) => format!("wrote {n} frames to {}", dir.display()),
                Err(e) => format!("export failed: {e}"),
            };
            ui.close();
        }
    }

    /// Render the view offscreen at any size (not a screen grab) and save it in the export
    /// folder under the first free name of `shoulderlab_view.png`, `shoulderlab_view_2.png`, …
    /// (a download in the browser): `Some(where)` when saved, `None` while the browser reads it
    /// back (then `ShoulderApp::poll_png_export` saves it).
    pub fn export_png(&mut self, size: [u32; 2]) -> Result<Option<String>, ExportFailure> {
        let name = free_png_name(&self.settings.export_dir);
        let path = self.settings.export_dir.join(name);
        self.export_png_as(size, &path, false)
    }

    /// As [`ShoulderApp::export_png`], into `path` (the save dialog's choice); an existing file
    /// there is replaced only when `replace` (else the writer refuses, and nothing is
    /// written); the trial's own files never.
    pub fn export_png_as(
        &mut self,
        size: [u32; 2],
        path: &Path,
        replace: bool,
    ) -> Result<Option<String>, ExportFailure> {
        let (dir, name) = match (path.parent(), path.file_name()) {
            (Some(d), Some(n)) => (d.to_path_buf(), n.to_string_lossy().into_owned()),
            _ => (self.settings.export_dir.clone(), VIEW_PNG.to_string()),
        };
        self.files.png_target = Some((dir, name, replace));
        let gpu = self.offscreen_gpu()?;
        let scene = self
            .scene(size[0] as f32 / size[1] as f32)
            .ok_or(ExportFailure::NothingSolved)?;
        match self.platform.render_png(gpu, &scene, size)? {
            Some(img) => self.save_png(&img).map(Some),
            None => Ok(None),
        }
    }

    /// Save a PNG that the platform finished reading back, if any (once per frame).
    pub(super) fn poll_png_export(&mut self, ctx: &egui::Context) {
        if let Some(done) = self.platform.poll_png(ctx) {
            self.status = match done
                .map_err(ExportFailure::from)
                .and_then(|img| self.save_png(&img))
            {
                Ok(saved) => format!("{SAVED_VERB} {saved}"),
                Err(e) => format!("export failed: {e}"),
            };
        }
    }

    /// Save a rendered PNG where [`ShoulderApp::export_png_as`] was asked to, under the
    /// writer's rules (an existing file only when asked to replace it).
    fn save_png(&mut self, img: &RgbaImage) -> Result<String, ExportFailure> {
        let png = img.to_png();
        let (dir, name, replace) = self.files.png_target.take().unwrap_or_else(|| {
            let dir = self.settings.export_dir.clone();
            let name = free_png_name(&dir);
            (dir, name, false)
        });
        let file = SaveFile {
            name: &name,
            mime: "image/png",
            bytes: &png,
        };
        let writer = self.writer_replacing(replace);
        let mut saved = self.platform.save_all(&writer, &dir, &[file])?;
        Ok(saved.pop().unwrap_or_default())
    }

    /// Render every frame (one image per sample) into `dir` (platforms with folders).
    pub fn export_sequence(&mut self, dir: &Path, size: [u32; 2]) -> Result<usize, ExportFailure> {
        let gpu = self.offscreen_gpu()?;
        let keep = self.playback.time_s;
        let n = self
            .current
            .as_ref()
            .map(|s| s.evaluation.times_s.clone())
            .ok_or(ExportFailure::NothingSolved)?;
        let writer = self.writer();
        let mut off = Offscreen::with_gpu(gpu, 1);
        let mut written = Ok(n.len());
        for (i, t) in n.iter().enumerate() {
            self.playback.time_s = *t;
            let Some(scene) = self.scene(size[0] as f32 / size[1] as f32) else {
                written = Err(ExportFailure::NothingSolved);
                break;
            };
            let png = match off.render(&scene, size[0], size[1]) {
                Ok(img) => img.to_png(),
                Err(e) => {
                    written = Err(e.into());
                    break;
                }
            };
            if let Err(e) = writer.write(&dir.join(format!("frame_{:05}.png", i + 1)), &png) {
                written = Err(e.into());
                break;
            }
        }
        self.playback.time_s = keep;
        written
    }

    /// The app's GPU for offscreen images, or a headless one (tests without a window).
    pub(super) fn offscreen_gpu(&self) -> Result<GpuContext, RenderError> {
        match &self.gpu {
            Some(rs) => Ok(GpuContext {
                adapter: rs.adapter.clone(),
                device: rs.device.clone(),
                queue: rs.queue.clone(),
            }),
            None => GpuContext::headless(),
        }
    }

    /// The writer of the app's exports: earlier exports are replaced, the trial's motion file
    /// never.
    fn writer(&self) -> Writer {
        self.writer_replacing(true)
    }

    /// The writer of an export that replaces an existing file only when `replace`; the
    /// trial's motion file never.
    fn writer_replacing(&self, replace: bool) -> Writer {
        let writer = Writer::new(replace);
        match &self.settings.scenario.file {
            Some(f) => writer.protect(f),
            None => writer,
        }
    }

    /// Save the current scenario as a scenario file (into the export folder, or as a
    /// download); returns where it went.
    pub fn export_scenario(&mut self) -> Result<Vec<String>, ExportFailure> {
        let (name, text) = self.scenario_file_text();
        let mime = if name.ends_with(".json") {
            "application/json"
        } else {
            "application/toml"
        };
        let files = [SaveFile {
            name: &name,
            mime,
            bytes: text.as_bytes(),
        }];
        let writer = self.writer();
        let dir = self.settings.export_dir.clone();
        Ok(self.platform.save_all(&writer, &dir, &files)?)
    }

    /// Save the current trial's frames CSV, summary JSON and forces STO (into the export
    /// folder, or as downloads); returns where each went.
    pub fn export_tables(&mut self) -> Result<Vec<String>, ExportFailure> {
        let files = self.export_table_texts()?;
        let set: Vec<SaveFile<'_>> = files
            .iter()
            .map(|(name, text)| SaveFile {
                name,
                mime: if name.ends_with(".json") {
                    "application/json"
                } else {
                    "text/plain"
                },
                bytes: text.as_bytes(),
            })
            .collect();
        let writer = self.writer();
        let dir = self.settings.export_dir.clone();
        Ok(self.platform.save_all(&writer, &dir, &set)?)
    }

    /// The current trial's frames CSV, summary JSON and forces STO (the files of
    /// [`crate::export::trial_files`] that the app offers, named `shoulderlab_…`): (file name,
    /// contents).
    pub fn export_table_texts(&self) -> Result<Vec<(String, String)>, ExportFailure> {
        let s = self.current.as_ref().ok_or(ExportFailure::NothingSolved)?;
        Ok(crate::export::trial_files(&s.scenario, &s.evaluation)
            .into_iter()
            .filter(|f| APP_EXPORTS.contains(&f.name))
            .map(|f| (format!("shoulderlab_{}", f.name), f.text))
            .collect())
    }
}
