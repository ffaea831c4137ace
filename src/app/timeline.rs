//! The timeline: play / pause, step, speed, loop, scrub; reach, hold and return shaded, the
//! rest outside the exertion window greyed; frames that could not be solved marked red. A
//! posture (posture mode) is one frame: no timeline, a line that says so.
//!
//! In: the shown result and the cursor. Out: the cursor and the playing state.

use egui::Color32;

use super::plots::{outside_window, phase_colour, phase_name, phase_spans, OUTSIDE_WINDOW};
use super::ShoulderApp;

impl ShoulderApp {
    pub(super) fn ui_timeline(&mut self, ui: &mut egui::Ui) {
        let Some(s) = self.current.clone() else {
            ui.label("solving…");
            return;
        };
        if s.scenario.is_posture() {
            ui.add_space(4.0);
            ui.label(
                "posture mode: one posture held still (static loads), solved on every change — \
                 no timeline; switch the mode to \"trial\" for the reach",
            );
            ui.add_space(4.0);
            return;
        }
        let e = &s.evaluation;
        let (t0, t1) = (
            e.times_s.first().copied().unwrap_or(0.0),
            e.times_s.last().copied().unwrap_or(1.0),
        );
        ui.horizontal(|ui| {
            if ui
                .button(if self.playback.playing {
                    "Pause"
                } else {
                    "Play"
                })
                .clicked()
            {
                self.playback.toggle();
            }
            if ui.button("< step").clicked() {
                self.step(-1);
            }
            if ui.button("step >").clicked() {
                self.step(1);
            }
            ui.checkbox(&mut self.settings.looping, "loop");
            egui::ComboBox::from_label("speed")
                .selected_text(format!("{}×", self.settings.speed))
                .show_ui(ui, |ui| {
                    for v in [0.1, 0.25, 0.5, 1.0, 2.0] {
                        ui.selectable_value(&mut self.settings.speed, v, format!("{v}×"));
                    }
                });
            let mut t = self.playback.time_s;
            let w = (ui.available_width() - 120.0).max(100.0);
            ui.spacing_mut().slider_width = w;
            let r = ui.add(
                egui::Slider::new(&mut t, t0..=t1)
                    .text("s")
                    .fixed_decimals(2),
            );
            // Only the user's moves: the slider also rounds the value it shows to its two
            // decimals each frame, which would otherwise pull a playing cursor back (and
            // re-anchor the playback clock) on every frame.
            let by_user = r.is_pointer_button_down_on() || r.has_focus() || r.drag_stopped();
            if r.changed() && by_user {
                self.set_time(t);
            }
            // Phases and infeasible frames under the slider.
            let rect = r.rect;
            let painter = ui.painter();
            let x = |tt: f64| rect.left() + (w * ((tt - t0) / (t1 - t0).max(1e-9)) as f32);
            if let Some(phases) = &e.phases {
                for (ph, a, b) in phase_spans(&e.times_s, phases) {
                    painter.rect_filled(
                        egui::Rect::from_min_max(
                            egui::pos2(x(a), rect.bottom() - 4.0),
                            egui::pos2(x(b), rect.bottom()),
                        ),
                        0.0,
                        phase_colour(ph).gamma_multiply(3.0),
                    );
                }
            }
            for (a, b) in outside_window(e) {
                painter.rect_filled(
                    egui::Rect::from_min_max(
                        egui::pos2(x(a), rect.top()),
                        egui::pos2(x(b), rect.bottom()),
                    ),
                    0.0,
                    OUTSIDE_WINDOW,
                );
            }
            for (i, f) in e.frames.iter().enumerate() {
                if !f.status.is_solved() {
                    let xx = x(e.times_s[i]);
                    painter.line_segment(
                        [egui::pos2(xx, rect.top()), egui::pos2(xx, rect.bottom())],
                        egui::Stroke::new(2.0, Color32::from_rgb(210, 30, 30)),
                    );
                }
            }
        });
        if let Some(f) = self.frame() {
            let w = e.summary.window;
            let inside = if w.contains(e.times_s[f]) {
                "inside"
            } else {
                "outside"
            };
            let phase = e
                .phases
                .as_ref()
                .map_or(String::new(), |p| format!(" — {}", phase_name(p[f])));
            ui.label(format!(
                "frame {} of {}{phase} — {inside} the exertion window {w} s",
                f + 1,
                e.frames.len(),
            ))
            .on_hover_text(super::glossary::EXERTION_WINDOW);
        }
    }
}
