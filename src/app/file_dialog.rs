//! The desktop's file dialog (the browser uses its own picker and downloads instead): a folder
//! listing and a typed name, for one of three purposes ([`DialogPurpose`]): open a motion file
//! (TRC, C3D, CSV, with its axis convention, `--axes`) or a scenario file (TOML, JSON); open a
//! measured joint contact force (OrthoLoad text or CSV) to draw beside the predicted one; or
//! save the view's PNG (a name, an existing file replaced only when asked).
//!
//! In: the dialog's state ([`FileDialog`]). Out: a motion file opened
//! ([`ShoulderApp::open_motion_file`]), a scenario ([`ShoulderApp::open_scenario_file`]), a
//! measured force ([`ShoulderApp::open_measured_force`]) or the PNG saved
//! ([`ShoulderApp::export_png_as`]).

use std::path::PathBuf;

use super::platform::SAVED_VERB;
use super::state::{DialogPurpose, FileDialog};
use super::ShoulderApp;

/// The axis conventions offered for a motion file: (`--axes` text, what it means); the empty
/// text reads the convention from the thorax markers ([`crate::motion::axes`]).
const AXES_CHOICES: [(&str, &str); 3] = [
    ("", "detect from the thorax markers (else +Z up)"),
    ("zup", "zup: X right, Y forward, Z up"),
    ("isb", "isb: X forward, Y up, Z right (OpenSim)"),
];

impl ShoulderApp {
    pub(super) fn ui_file_dialog(&mut self, ctx: &egui::Context) {
        let Some(mut d) = self.files.dialog.clone() else {
            return;
        };
        let mut open = true;
        let mut chosen: Option<PathBuf> = None;
        let title = match d.purpose {
            DialogPurpose::Open => "Open a motion file (TRC, C3D, CSV) or a scenario (TOML, JSON)",
            DialogPurpose::MeasuredForce => {
                "Open a measured joint force (OrthoLoad text, or CSV: time_s, fx_n, fy_n, fz_n)"
            }
            DialogPurpose::SavePng => "Save a PNG of the view",
        };
        let saving = d.purpose == DialogPurpose::SavePng;
        egui::Window::new(title).open(&mut open).show(ctx, |ui| {
            ui.label(d.dir.display().to_string());
            ui.horizontal(|ui| {
                let l = ui.label("file");
                ui.text_edit_singleline(&mut d.typed).labelled_by(l.id);
                let verb = if saving { "Save" } else { "Open" };
                if ui.button(verb).clicked() && !d.typed.trim().is_empty() {
                    chosen = Some(d.dir.join(d.typed.trim()));
                }
            });
            match d.purpose {
                DialogPurpose::Open => {
                    ui.horizontal(|ui| {
                        ui.label("motion file's axes");
                        let shown = AXES_CHOICES
                            .iter()
                            .find(|(k, _)| *k == d.axes)
                            .map_or(d.axes.as_str(), |(_, what)| what);
                        egui::ComboBox::from_id_salt("motion axes")
                            .selected_text(shown)
                            .show_ui(ui, |ui| {
                                for (key, what) in AXES_CHOICES {
                                    ui.selectable_value(&mut d.axes, key.to_string(), what);
                                }
                            });
                    })
                    .response
                    .on_hover_text(
                        "Which way the motion file's axes point (the command line's --axes): \
                             detected from C7 above T8, IJ above PX and the shoulder lateral of \
                             the sternum when not chosen",
                    );
                }
                DialogPurpose::SavePng => {
                    let size = self.files.export_size;
                    ui.label(format!(
                        "{} × {} px (the File menu's image size)",
                        size[0], size[1]
                    ));
                    if d.dir.join(d.typed.trim()).exists() {
                        ui.checkbox(&mut d.replace, "the file exists: replace it");
                    }
                }
                DialogPurpose::MeasuredForce => {
                    ui.label(
                        "drawn on the contact plot beside the predicted GH force; its time \
                             0 as evaluate --contact takes it",
                    );
                }
            }
            egui::ScrollArea::vertical()
                .max_height(300.0)
                .show(ui, |ui| {
                    if let Some(parent) = d.dir.parent() {
                        if ui.button(".. (up)").clicked() {
                            let up = parent.to_path_buf();
                            d.dir = up;
                        }
                    }
                    let mut entries: Vec<(bool, PathBuf)> = std::fs::read_dir(&d.dir)
                        .map(|rd| {
                            rd.filter_map(|e| e.ok())
                                .map(|e| (e.path().is_dir(), e.path()))
                                .collect()
                        })
                        .unwrap_or_default();
                    entries.sort();
                    let shown: &[&str] = match d.purpose {
                        DialogPurpose::Open => &["trc", "c3d", "csv", "toml", "json"],
                        DialogPurpose::MeasuredForce => &["txt", "csv", "tsv"],
                        DialogPurpose::SavePng => &["png"],
                    };
                    let mut next_dir = None;
                    for (is_dir, p) in entries {
                        let name = p
                            .file_name()
                            .map(|n| n.to_string_lossy().into_owned())
                            .unwrap_or_default();
                        if is_dir {
                            if ui.button(format!("{name}/")).clicked() {
                                next_dir = Some(p.clone());
                            }
                        } else if shown
                            .iter()
                            .any(|x| name.to_lowercase().ends_with(&format!(".{x}")))
                            && ui.button(&name).clicked()
                        {
                            if saving {
                                // A click on an existing image takes its name; Save
                                // replaces it only when asked.
                                d.typed = name.clone();
                            } else {
                                chosen = Some(p.clone());
                            }
                        }
                    }
                    if let Some(n) = next_dir {
                        d.dir = n;
                    }
                });
        });
        if !open {
            self.files.dialog = None;
            return;
        }
        if let Some(p) = chosen {
            if self.choose(&d, &p) {
                self.files.dialog = None;
                return;
            }
        }
        self.files.dialog = Some(d);
    }

    /// Act on the dialog's choice `p`; whether the dialog is done (a PNG not saved, or a
    /// motion file's axes not understood, keeps it open with the reason shown).
    fn choose(&mut self, d: &FileDialog, p: &std::path::Path) -> bool {
        match d.purpose {
            DialogPurpose::Open if crate::scenario::file::Format::of_path(p).is_some() => {
                self.open_scenario_file(p);
            }
            DialogPurpose::Open => {
                let axes = match d.axes.trim() {
                    "" => None,
                    text => match crate::motion::Axes::parse(text) {
                        Ok(a) => Some(a),
                        Err(e) => {
                            self.error = Some(format!("the motion file's axes: {e}"));
                            return false;
                        }
                    },
                };
                self.open_motion_file_with(p, axes);
            }
            DialogPurpose::MeasuredForce => self.open_measured_force(p),
            DialogPurpose::SavePng => {
                let size = self.files.export_size;
                match self.export_png_as(size, p, d.replace) {
                    Ok(Some(saved)) => self.status = format!("{SAVED_VERB} {saved}"),
                    Ok(None) => self.status = "rendering the PNG…".into(),
                    Err(super::exports::ExportFailure::Write(
                        crate::export::WriteError::Exists { path },
                    )) => {
                        self.error = Some(format!(
                            "the PNG was not saved: {} exists; tick \"replace it\" or type \
                             another name",
                            path.display()
                        ));
                        return false;
                    }
                    Err(e) => {
                        self.error = Some(format!("the PNG was not saved: {e}"));
                        return false;
                    }
                }
            }
        }
        true
    }
}
