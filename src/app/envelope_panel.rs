//! The reach envelope's section of the left panel and its hooks in the app (docs/model.md
//! §8.1): compute or cancel with progress, the measure, the surface and its level, what the
//! result is; taking finished worker steps each frame; opening a grid point in posture mode.
//!
//! In: the app's scenario and its [`super::envelope::EnvelopeState`]. Out: the section drawn;
//! a new scenario when a point is opened.

use std::time::Duration;

use super::ShoulderApp;
use crate::envelope::Measure;
use crate::scenario::{Mode, PostureAngles};

impl ShoulderApp {
    /// The envelope section of the left panel: show, measure, surface and level, compute or
    /// cancel with progress, and what the result is.
    pub(super) fn ui_envelope(&mut self, ui: &mut egui::Ui) {
        let scenario = self.settings.scenario.clone();
        let e = &mut self.envelope;
        ui.heading("Reach envelope");
        ui.horizontal(|ui| {
            if e.running() {
                if ui.button("Cancel").clicked() {
                    e.cancel();
                }
                if let Some((done, all)) = e.progress() {
                    ui.add(
                        egui::ProgressBar::new(done as f32 / all.max(1) as f32)
                            .text(format!("{done} / {all} holds"))
                            .desired_width(150.0),
                    );
                }
            } else {
                let label = if e.result.is_some() {
                    "Recompute"
                } else {
                    "Compute"
                };
                if ui
                    .button(label)
                    .on_hover_text(
                        "the static hold at 819 targets (azimuth −45…135°, elevation −30…90°, \
                         40…100 % of reach) with this subject, load, hand force and θ",
                    )
                    .clicked()
                {
                    e.start(&scenario);
                }
                ui.checkbox(&mut e.show, "show");
            }
            ui.checkbox(&mut e.live, "follow changes").on_hover_text(
                "once computed, the envelope is re-solved after every change of load, hand \
                 force, θ or model settings (each hold warm from its last solution, coarse to \
                 fine)",
            );
        });
        let before = e.measure;
        egui::ComboBox::from_label("colour points by")
            .selected_text(e.measure.label())
            .show_ui(ui, |ui| {
                for m in Measure::ALL {
                    ui.selectable_value(&mut e.measure, m, m.label());
                }
            });
        if e.measure != before {
            // A level in the new measure's unit: its midrange.
            if let Some((lo, hi)) = e.result.as_ref().and_then(|(r, _)| r.range(e.measure)) {
                let f = e.measure.display_factor();
                e.level = (0.5 * (lo + hi) * f * 100.0).round() / 100.0;
            }
        }
        ui.horizontal(|ui| {
            ui.checkbox(&mut e.surface, "surface");
            let (lo, hi) = e
                .result
                .as_ref()
                .and_then(|(r, _)| r.range(e.measure))
                .map(|(lo, hi)| {
                    let f = e.measure.display_factor();
                    (lo * f, hi * f)
                })
                .unwrap_or((0.0, 10.0));
            ui.add_enabled(
                e.surface,
                egui::Slider::new(&mut e.level, lo..=hi.max(lo + 1e-6))
                    .clamping(egui::SliderClamping::Never)
                    .text("level"),
            );
        });
        if let Some((env, _)) = &e.result {
            let (solved, unsolved, unreachable) = env.counts();
            ui.label(format!(
                "{solved} solved, {unsolved} not solved (grey), {unreachable} out of reach (+)"
            ));
            if e.updating || (e.running() && e.live) {
                ui.label("updating for this setting…");
            } else if e.stale(&scenario) {
                ui.colored_label(
                    egui::Color32::from_rgb(170, 90, 0),
                    "computed for an earlier setting: recompute for this one",
                );
            }
            if e.measure == Measure::Capable {
                ui.label(format!(
                    "percent capable over {} women and {} men sampled (seed 1; the command \
                     line's envelope --measure capable samples 200 each)",
                    super::envelope::APP_CAPABLE_SUBJECTS,
                    super::envelope::APP_CAPABLE_SUBJECTS
                ));
            }
        }
        if let Some(err) = &e.error {
            ui.colored_label(egui::Color32::from_rgb(180, 30, 30), err);
        }
    }

    /// Take finished envelope steps, and follow the setting (each frame).
    pub(super) fn poll_envelope(&mut self, ctx: &egui::Context) {
        if self.envelope.poll() {
            ctx.request_repaint();
        }
        if self.envelope.follow(&self.settings.scenario) {
            ctx.request_repaint();
        }
        if self.envelope.capable.follow(&self.settings.scenario) {
            ctx.request_repaint();
        }
        if self.envelope.capable.busy() {
            ctx.request_repaint_after(Duration::from_millis(30));
        }
        if self.envelope.running() {
            ctx.request_repaint_after(Duration::from_millis(50));
        }
    }

    /// Open grid point `k` (a click in the view) in posture mode: its hold posture, the reach
    /// target set to the point's (so that trial mode is the reach to it). A hold outside the
    /// posture sliders' ranges is opened clamped into them, and the status line says so.
    pub fn open_envelope_point(&mut self, k: usize) {
        let Some((env, _)) = &self.envelope.result else {
            return;
        };
        let Some((target, posture)) = env.points.get(k).and_then(|p| Some((p.target, p.posture?)))
        else {
            return;
        };
        let angles = PostureAngles::of_posture(&posture);
        let mut s = self.settings.scenario.clone();
        s.target = target;
        s.mode = Mode::Posture;
        s.posture = super::posture::on_slider_steps(angles.clamped());
        self.set_scenario(s);
        if !angles.within_ranges() {
            self.status = format!(
                "the hold at azimuth {}°, elevation {}°, {} % is outside the posture sliders' \
                 ranges ({}); it is shown clamped into them, so its values differ from the \
                 envelope's",
                target.azimuth_deg,
                target.elevation_deg,
                target.distance_pct,
                angles
                    .validate()
                    .err()
                    .map_or_else(String::new, |e| e.to_string())
            );
        }
    }

    /// Block until the envelope being computed is finished (tests).
    pub fn wait_for_envelope(&mut self, timeout: Duration) -> bool {
        self.envelope.wait(timeout)
    }
}
