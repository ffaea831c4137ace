//! The desktop's file dialog: a folder listing with motion files (TRC, C3D, CSV) and scenario
//! files (TOML, JSON) and a typed name (the browser uses its own picker instead).
//!
//! In: the folder and the typed name. Out: a motion file opened ([`ShoulderApp::open_motion_file`])
//! or a scenario file ([`ShoulderApp::open_scenario_file`]), by the extension.

use std::path::PathBuf;

use super::ShoulderApp;

impl ShoulderApp {
    pub(super) fn ui_file_dialog(&mut self, ctx: &egui::Context) {
        let Some((dir, typed)) = self.file_dialog.clone() else {
            return;
        };
        let mut open = true;
        let mut chosen: Option<PathBuf> = None;
        let mut next_dir = None;
        let mut typed_now = typed.clone();
        egui::Window::new("Open a motion file (TRC, C3D, CSV) or a scenario (TOML, JSON)")
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label(dir.display().to_string());
                ui.horizontal(|ui| {
                    let l = ui.label("file");
                    ui.text_edit_singleline(&mut typed_now).labelled_by(l.id);
                    if ui.button("Open").clicked() && !typed_now.is_empty() {
                        chosen = Some(dir.join(&typed_now));
                    }
                });
                egui::ScrollArea::vertical()
                    .max_height(300.0)
                    .show(ui, |ui| {
                        if let Some(parent) = dir.parent() {
                            if ui.button(".. (up)").clicked() {
                                next_dir = Some(parent.to_path_buf());
                            }
                        }
                        let mut entries: Vec<(bool, PathBuf)> = std::fs::read_dir(&dir)
                            .map(|rd| {
                                rd.filter_map(|e| e.ok())
                                    .map(|e| (e.path().is_dir(), e.path()))
                                    .collect()
                            })
                            .unwrap_or_default();
                        entries.sort();
                        for (is_dir, p) in entries {
                            let name = p
                                .file_name()
                                .map(|n| n.to_string_lossy().into_owned())
                                .unwrap_or_default();
                            if is_dir {
                                if ui.button(format!("{name}/")).clicked() {
                                    next_dir = Some(p.clone());
                                }
                            } else if ["trc", "c3d", "csv", "toml", "json"]
                                .iter()
                                .any(|x| name.to_lowercase().ends_with(x))
                                && ui.button(&name).clicked()
                            {
                                chosen = Some(p.clone());
                            }
                        }
                    });
            });
        if let Some(p) = chosen {
            self.file_dialog = None;
            if crate::scenario::file::Format::of_path(&p).is_some() {
                self.open_scenario_file(&p);
            } else {
                self.open_motion_file(&p);
            }
            return;
        }
        if !open {
            self.file_dialog = None;
            return;
        }
        self.file_dialog = Some((next_dir.unwrap_or(dir), typed_now));
    }
}
