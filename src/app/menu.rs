//! The menu bar: File (open a motion file or a scenario file, back to the synthesized reach,
//! save the scenario, exports), View
//! (named views, wrapping surfaces, anatomical or procedural bones, muscle colours), Help; the solve progress, the status line
//! and the warning line.
//!
//! In: the app's state. Out: menu actions.

use egui::Color32;

use super::platform::Picker;
use super::ShoulderApp;
use crate::scene::{BoneStyle, ColourSource, View};

impl ShoulderApp {
    pub(super) fn ui_menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .button("Open motion or scenario file…")
                    .on_hover_text(
                        "A motion file (TRC, C3D, CSV), or a scenario file (TOML or JSON; in the \
                         browser JSON) that the File menu's Export of the scenario writes",
                    )
                    .clicked()
                {
                    match self.platform.open_picker() {
                        Ok(Picker::OwnDialog) => {
                            let dir = std::env::current_dir().unwrap_or_else(|_| ".".into());
                            self.file_dialog = Some((dir, String::new()));
                        }
                        Ok(Picker::Opened) => {}
                        Err(e) => self.error = Some(format!("cannot open the file picker: {e}")),
                    }
                    ui.close();
                }
                if ui.button("Back to the synthesized reach").clicked() {
                    let mut s = self.settings.scenario.clone();
                    s.file = None;
                    s.mode = crate::scenario::Mode::Trial;
                    self.set_scenario(s);
                    ui.close();
                }
                ui.separator();
                self.ui_exports(ui);
            });
            ui.menu_button("View", |ui| {
                for v in View::ALL {
                    if ui
                        .selectable_label(self.settings.view == v, v.name())
                        .clicked()
                    {
                        self.settings.view = v;
                        self.camera = None;
                    }
                }
                ui.separator();
                ui.checkbox(&mut self.settings.wraps, "Wrapping surfaces");
                let mut anatomical = self.settings.bones == BoneStyle::Anatomical;
                if ui
                    .checkbox(&mut anatomical, "Anatomical bones (DAS4 meshes)")
                    .on_hover_text("Off: the procedural bones built from the model's landmarks")
                    .changed()
                {
                    self.settings.bones = if anatomical {
                        BoneStyle::Anatomical
                    } else {
                        BoneStyle::Procedural
                    };
                }
                ui.checkbox(&mut self.settings.room, "Seat, workbench and floor");
                ui.checkbox(&mut self.settings.labels, "Muscle labels");
                ui.checkbox(&mut self.settings.attachments, "Origins and insertions")
                    .on_hover_text(
                        "Dots: dark red where each muscle element starts, dark blue where it ends",
                    );
                ui.checkbox(&mut self.settings.moment_arms, "Moment arm about GH")
                    .on_hover_text(
                        "For the selected or hovered muscle: the moment arm vector from GH and its \
                         x, y, z in the thorax frame (1 cm drawn as 4 cm)",
                    );
                ui.separator();
                for c in ColourSource::ALL {
                    if ui
                        .selectable_label(self.settings.colour_by == c, c.title())
                        .clicked()
                    {
                        self.settings.colour_by = c;
                    }
                }
            });
            if ui.button("Help (F1)").clicked() {
                self.help = !self.help;
            }
            ui.separator();
            if self.solving() {
                ui.spinner();
                if let Some((done, total)) = self.solver.progress() {
                    ui.add(
                        egui::ProgressBar::new(done as f32 / total as f32)
                            .desired_width(90.0)
                            .text(format!("{done}/{total} frames")),
                    );
                }
            }
            ui.label(&self.status);
        });
        if let Some(e) = &self.error {
            ui.colored_label(Color32::from_rgb(190, 30, 30), format!("Warning: {e}"));
        }
    }
}
