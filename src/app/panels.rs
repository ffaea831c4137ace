//! The layout of the app's window: the menu bar, the timeline, the left panel (scenario, trial
//! summary, muscle list), the 3D view beside the plots, the help window and the file dialog.
//!
//! In: the app's state. Out: the panels drawn (each in its own file).

use egui::RichText;

use super::ShoulderApp;

impl ShoulderApp {
    pub(super) fn ui_all(&mut self, ui: &mut egui::Ui) {
        egui::Panel::top("menu").show(ui, |ui| self.ui_menu(ui));
        egui::Panel::bottom("timeline").show(ui, |ui| self.ui_timeline(ui));
        egui::Panel::left("parameters")
            .resizable(true)
            .default_size(300.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    self.ui_parameters(ui);
                    ui.separator();
                    self.ui_summary(ui);
                    ui.separator();
                    self.ui_compare(ui);
                    ui.separator();
                    self.ui_envelope(ui);
                    ui.separator();
                    self.ui_muscles(ui);
                });
            });
        egui::CentralPanel::default().show(ui, |ui| {
            let h = ui.available_height();
            let w = ui.available_width();
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| {
                    ui.set_width(w * 0.52);
                    self.ui_viewport(ui, egui::vec2(w * 0.52, h));
                });
                ui.vertical(|ui| {
                    ui.set_width(w * 0.46);
                    self.ui_plots(ui, h);
                });
            });
        });
        if self.help {
            egui::Window::new("Keyboard shortcuts (F1)")
                .collapsible(false)
                .show(ui.ctx(), |ui| {
                    egui::Grid::new("keys").show(ui, |ui| {
                        for (k, what) in [
                            ("Space", "play / pause"),
                            ("Left / Right", "step one frame"),
                            ("Home", "go to the start"),
                            ("F1", "this help"),
                            ("drag in the 3D view", "orbit"),
                            ("right-, middle- or shift-drag in the 3D view", "pan"),
                            (
                                "scroll or pinch in the 3D view",
                                "dolly in and out at the pointer",
                            ),
                            (
                                "\"reset view\" (bottom left of the view)",
                                "frame the model again",
                            ),
                            ("drag the hand's ring", "pose the arm (posture mode)"),
                            ("click a muscle", "select it (in the view or the list)"),
                            ("click or drag in a plot", "move the time cursor"),
                        ] {
                            ui.label(RichText::new(k).strong());
                            ui.label(what);
                            ui.end_row();
                        }
                    });
                });
        }
        if self.file_dialog.is_some() {
            self.ui_file_dialog(ui.ctx());
        }
    }
}
