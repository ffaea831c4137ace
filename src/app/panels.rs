//! The layout of the app's window: the menu bar, the timeline, the left panel (scenario, trial
//! summary, muscle list), the 3D view beside the plots, the help window and the file dialog.
//!
//! In: the app's state. Out: the panels drawn (each in its own file).

use egui::RichText;

use super::ShoulderApp;

impl ShoulderApp {
    pub(super) fn ui_all(&mut self, ui: &mut egui::Ui) {
        self.apply_presentation(ui.ctx());
        egui::Panel::top("menu").show(ui, |ui| self.ui_menu(ui));
        egui::Panel::bottom("timeline").show(ui, |ui| self.ui_timeline(ui));
        if self.presentation {
            egui::Panel::top("presentation").show(ui, |ui| self.ui_presentation_bar(ui));
        } else {
            self.ui_left_panel(ui);
        }
        self.ui_centre(ui);
        self.ui_windows(ui);
    }

    /// Presentation mode's style (larger text, darker text and lines for a projector), set
    /// when the mode changes.
    fn apply_presentation(&mut self, ctx: &egui::Context) {
        match (self.presentation, self.presentation_saved.is_some()) {
            (true, false) => {
                self.presentation_saved = Some(ctx.global_style().visuals.clone());
                ctx.set_zoom_factor(1.25);
                // Dark text and lines on white: a projector washes out greys.
                let mut v = egui::Visuals::light();
                v.override_text_color = Some(egui::Color32::BLACK);
                for w in [
                    &mut v.widgets.noninteractive,
                    &mut v.widgets.inactive,
                    &mut v.widgets.hovered,
                    &mut v.widgets.active,
                ] {
                    w.bg_stroke.color = egui::Color32::from_gray(40);
                    w.fg_stroke.color = egui::Color32::BLACK;
                }
                ctx.set_visuals(v);
            }
            (false, true) => {
                ctx.set_zoom_factor(1.0);
                if let Some(v) = self.presentation_saved.take() {
                    ctx.set_visuals(v);
                }
            }
            _ => {}
        }
    }

    /// Presentation mode's bar: the posture presets (posture mode at one click), θ, a reset of
    /// the view, and the way back.
    fn ui_presentation_bar(&mut self, ui: &mut egui::Ui) {
        let mut s = self.settings.scenario.clone();
        ui.horizontal_wrapped(|ui| {
            ui.strong("posture:");
            super::posture::ui_posture_presets(ui, &mut s);
            if ui.button("the reach (trial)").clicked() {
                s.mode = crate::scenario::Mode::Trial;
            }
            ui.separator();
            ui.add(
                egui::Slider::new(&mut s.theta, crate::scenario::THETA_RANGE.inclusive())
                    .text("θ")
                    .fixed_decimals(2),
            )
            .on_hover_text(super::glossary::THETA);
            ui.separator();
            if ui.button("reset the view").clicked() {
                self.camera = None;
            }
            if ui.button("leave presentation mode").clicked() {
                self.presentation = false;
            }
        });
        self.set_scenario(s);
    }

    /// The left panel: scenario, summary, compare, envelope, muscles.
    fn ui_left_panel(&mut self, ui: &mut egui::Ui) {
        // At a projector's 1024 px the left panel starts narrower; it can be widened (the
        // Compare table) up to half the window.
        let window_w = ui.ctx().content_rect().width();
        egui::Panel::left("parameters")
            .resizable(true)
            .default_size(if window_w < 1200.0 { 270.0 } else { 300.0 })
            .size_range(220.0..=(window_w * 0.5).max(300.0))
            .show(ui, |ui| {
                // Not shrunk to its content's width, so that the panel keeps the width it is
                // dragged to; the bar shows where the panel is cut.
                egui::ScrollArea::vertical()
                    .auto_shrink([false, false])
                    .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
                    .show(ui, |ui| {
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
    }

    /// The 3D view beside the plots.
    fn ui_centre(&mut self, ui: &mut egui::Ui) {
        egui::CentralPanel::default().show(ui, |ui| {
            let h = ui.available_height();
            let w = ui.available_width();
            // The plots need about 420 points for their tables and labels (posture mode's
            // muscle table with its bars); the view takes the rest, at least 240.
            let gap = ui.spacing().item_spacing.x;
            let plots_w = (w * 0.46).max(420.0).min((w - 240.0 - gap).max(0.0));
            let view_w = (w - plots_w - gap).max(0.0);
            ui.horizontal_top(|ui| {
                ui.vertical(|ui| {
                    ui.set_width(view_w);
                    self.ui_viewport(ui, egui::vec2(view_w, h));
                });
                ui.vertical(|ui| {
                    ui.set_width(plots_w);
                    ui.set_max_height(h);
                    self.ui_plots(ui, h);
                });
            });
        });
    }

    /// The help window and the file dialog, over the rest.
    fn ui_windows(&mut self, ui: &mut egui::Ui) {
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
        if self.files.dialog.is_some() {
            self.ui_file_dialog(ui.ctx());
        }
    }
}
