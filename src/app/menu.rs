//! The menu bar: File (open a motion file or a scenario file, back to the synthesized reach,
//! save the scenario, exports), View
//! (named views, wrapping surfaces, anatomical or procedural bones, muscle colours), Help; the solve progress, the status line
//! and the warning line.
//!
//! In: the app's state. Out: menu actions.

use egui::containers::menu::{MenuButton, MenuConfig};
use egui::{Color32, PopupCloseBehavior, RichText};

use super::platform::{Picker, HAS_FOLDERS};
use super::state::{DialogPurpose, FileDialog};
use super::ShoulderApp;
use crate::scene::{BoneStyle, ColourSource, View};

impl ShoulderApp {
    pub(super) fn ui_menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            // File and View stay open while their fields and checkboxes are used (a click
            // outside, or an item that acts, closes them).
            let stay_open =
                MenuConfig::new().close_behavior(PopupCloseBehavior::CloseOnClickOutside);
            MenuButton::new("File")
                .config(stay_open.clone())
                .ui(ui, |ui| {
                    if ui
                    .button("Open motion or scenario file…")
                    .on_hover_text(
                        "A motion file (TRC, C3D, CSV), or a scenario file (TOML or JSON; in the \
                         browser JSON) that the File menu's Export of the scenario writes",
                    )
                    .clicked()
                {
                    self.files.picking_measured = false;
                    match self.platform.open_picker() {
                        Ok(Picker::OwnDialog) => {
                            let dir = std::env::current_dir().unwrap_or_else(|_| ".".into());
                            let mut d = FileDialog::new(DialogPurpose::Open, dir, String::new());
                            d.axes = self
                                .settings
                                .scenario
                                .motion_options
                                .axes
                                .map_or_else(String::new, |a| a.to_string());
                            self.files.dialog = Some(d);
                        }
                        Ok(Picker::Opened) => {}
                        Err(e) => self.error = Some(format!("cannot open the file picker: {e}")),
                    }
                    ui.close();
                }
                    if ui
                        .button("Open a measured joint force…")
                        .on_hover_text(
                            "The GH force an instrumented implant measured (OrthoLoad text, or a \
                         CSV time_s, fx_n, fy_n, fz_n), drawn dashed on the contact plot",
                        )
                        .clicked()
                    {
                        if HAS_FOLDERS {
                            let dir = std::env::current_dir().unwrap_or_else(|_| ".".into());
                            self.files.dialog = Some(FileDialog::new(
                                DialogPurpose::MeasuredForce,
                                dir,
                                String::new(),
                            ));
                        } else {
                            // The browser's picker; the file it gives is read as a force.
                            match self.platform.open_picker() {
                                Ok(_) => self.files.picking_measured = true,
                                Err(e) => {
                                    self.error = Some(format!("cannot open the file picker: {e}"))
                                }
                            }
                        }
                        ui.close();
                    }
                    if self.measured.is_some()
                        && ui.button("Hide the measured joint force").clicked()
                    {
                        self.measured = None;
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
            MenuButton::new("View").config(stay_open).ui(ui, |ui| {
                for v in View::ALL {
                    if ui
                        .selectable_label(self.settings.view == v, v.name())
                        .clicked()
                    {
                        self.settings.view = v;
                        self.reset_view();
                    }
                }
                if ui
                    .button("Reset view")
                    .on_hover_text("frame the model again from the named view")
                    .clicked()
                {
                    self.reset_view();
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
                ui.checkbox(&mut self.presentation, "Presentation mode (projector)")
                    .on_hover_text(
                        "Larger text, higher contrast, the left panel folded; the posture presets, \
                         θ and a reset of the view in a bar at the top",
                    );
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
        // The warning line has its place whether or not there is a warning, one line high
        // (the whole text on hover), so that a warning never moves the controls under the
        // pointer.
        let row = ui.spacing().interact_size.y;
        ui.allocate_ui_with_layout(
            egui::vec2(ui.available_width(), row),
            egui::Layout::left_to_right(egui::Align::Center),
            |ui| {
                ui.set_min_size(egui::vec2(ui.available_width(), row));
                if let Some(e) = &self.error {
                    ui.add(
                        egui::Label::new(
                            RichText::new(format!("Warning: {e}"))
                                .color(Color32::from_rgb(190, 30, 30)),
                        )
                        .truncate(),
                    )
                    .on_hover_text(e.as_str());
                }
            },
        );
    }
}
