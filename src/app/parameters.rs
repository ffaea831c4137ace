//! The scenario panel: the mode (trial or posture), subject, ϑ, hand load and hand force, the
//! target (trial) or the posture's angles ([`super::posture`]), objective, loads, exertion
//! window, rhythm form. Every change re-solves (a dragged slider asks on every change; each
//! request supersedes the last).
//!
//! In: the app's scenario. Out: a new scenario ([`ShoulderApp::set_scenario`]).

use super::ShoulderApp;
use crate::equilibrium::ObjectiveKind;
use crate::model::subject::Subject;
use crate::scenario::{
    Load, AZIMUTH_RANGE, DISTANCE_RANGE, ELEVATION_RANGE, LOAD_KG_RANGE, LOAD_PCT_RANGE,
    MASS_RANGE, STATURE_RANGE, STRENGTH_RANGE, THETA_RANGE,
};

impl ShoulderApp {
    pub(super) fn ui_parameters(&mut self, ui: &mut egui::Ui) {
        let mut s = self.settings.scenario.clone();
        ui.heading("Scenario");
        self.ui_mode(ui, &mut s);
        let posture = s.is_posture();
        egui::ComboBox::from_label("subject")
            .selected_text(s.subject.name.clone())
            .show_ui(ui, |ui| {
                for name in Subject::PRESETS {
                    if ui.selectable_label(s.subject.name == name, name).clicked() {
                        if let Some(p) = Subject::preset(name) {
                            s.subject = p;
                        }
                    }
                }
            });
        ui.horizontal(|ui| {
            use crate::model::subject::Sex;
            ui.label("sex");
            ui.radio_value(&mut s.subject.sex, Sex::Female, "female");
            ui.radio_value(&mut s.subject.sex, Sex::Male, "male");
        });
        ui.add(
            egui::Slider::new(&mut s.subject.stature_m, STATURE_RANGE.inclusive())
                .text("stature [m]")
                .fixed_decimals(3),
        );
        ui.add(egui::Slider::new(&mut s.subject.mass_kg, MASS_RANGE.inclusive()).text("mass [kg]"));
        ui.add(
            egui::Slider::new(&mut s.subject.strength_nm, STRENGTH_RANGE.inclusive())
                .text("strength τS [N·m]"),
        )
        .on_hover_text(super::glossary::STRENGTH);
        ui.separator();
        let theta = ui
            .add(
                egui::Slider::new(&mut s.theta, THETA_RANGE.inclusive())
                    .text("stability multiplier θ")
                    .fixed_decimals(2),
            )
            .on_hover_text(super::glossary::THETA);
        // The rail (the response covers the value box and the text too).
        let mut rail = theta.rect;
        rail.set_width(ui.spacing().slider_width.min(rail.width()));
        self.theta_slider_rect = Some(rail);
        let mut percent = matches!(s.load, Load::PercentOfStrength(_));
        ui.horizontal(|ui| {
            ui.label("hand load in");
            ui.radio_value(&mut percent, true, "% of strength");
            ui.radio_value(&mut percent, false, "kg");
        });
        let mut value = match s.load {
            Load::PercentOfStrength(p) | Load::Kg(p) => p,
        };
        if percent != matches!(s.load, Load::PercentOfStrength(_)) {
            value = if percent { 25.0 } else { 2.0 };
        }
        if percent {
            ui.add(
                egui::Slider::new(&mut value, LOAD_PCT_RANGE.inclusive()).text("load [% of τS]"),
            );
            s.load = Load::PercentOfStrength(value);
        } else {
            ui.add(egui::Slider::new(&mut value, LOAD_KG_RANGE.inclusive()).text("load [kg]"));
            s.load = Load::Kg(value);
        }
        ui_hand_force(ui, &mut s.hand_force, &mut self.settings.hand_force_entry);
        ui.separator();
        if posture {
            self.ui_posture_angles(ui, &mut s);
        } else {
            ui_target(ui, &mut s);
        }
        ui.separator();
        egui::ComboBox::from_label("objective")
            .selected_text(match s.objective {
                ObjectiveKind::Cubic => "Σ (f/PCSA)³",
                ObjectiveKind::SquaredStress => "Σ (f/PCSA)²",
                ObjectiveKind::SquaredForce => "Σ f²",
            })
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut s.objective, ObjectiveKind::Cubic, "Σ (f/PCSA)³");
                ui.selectable_value(
                    &mut s.objective,
                    ObjectiveKind::SquaredStress,
                    "Σ (f/PCSA)²",
                );
                ui.selectable_value(&mut s.objective, ObjectiveKind::SquaredForce, "Σ f²");
            });
        if posture {
            ui.label("static loads: a posture is held still (one frame)");
        } else {
            ui.checkbox(&mut s.dynamic, "dynamic loads (off: static)");
            self.ui_window(ui, &mut s);
        }
        ui.horizontal(|ui| {
            use crate::model::rhythm::AlphaCForm;
            ui.label("rhythm α_c");
            ui.radio_value(&mut s.alpha_c, AlphaCForm::Decision, "decision");
            ui.radio_value(&mut s.alpha_c, AlphaCForm::Literal, "literal");
        })
        .response
        .on_hover_text(
            "the two readings of the clavicle factor of the shoulder rhythm (docs/model.md §4.3)",
        );
        // A slider that is being dragged re-solves on every change: each request supersedes
        // the one before.
        self.set_scenario(s);
    }

    /// The exertion window the per-trial summaries run over (docs/model.md §2.3.5, the CLI's
    /// `--window`): the trial's own (lift-off to return, or the whole file), or one the user sets.
    fn ui_window(&self, ui: &mut egui::Ui, s: &mut crate::scenario::Scenario) {
        use crate::analysis::exertion::TimeWindow;
        let shown = self.current.as_ref().map(|c| c.evaluation.summary.window);
        // Keep the window over the trial's frames (an empty one is refused by the pipeline).
        let (t0, t1) = self
            .current
            .as_ref()
            .and_then(|c| {
                Some((
                    *c.evaluation.times_s.first()?,
                    *c.evaluation.times_s.last()?,
                ))
            })
            .unwrap_or((0.0, 3600.0));
        ui.horizontal(|ui| {
            let mut own = s.window.is_some();
            ui.checkbox(&mut own, "own exertion window").on_hover_text(
                "the per-trial torque summaries and effort run over this window; off: from \
                     lift-off to the return home for a synthesized reach, the whole file otherwise \
                     (the CLI's --window START:END)",
            );
            if !own {
                s.window = None;
                if let Some(w) = shown {
                    ui.label(format!("{:.2}–{:.2} s", w.start_s, w.end_s));
                }
                return;
            }
            let Some(w) = s.window.or(shown) else {
                return;
            };
            let (mut a, mut b) = (w.start_s, w.end_s);
            ui.add(
                egui::DragValue::new(&mut a)
                    .speed(0.05)
                    .range(t0.max(0.0)..=(b - 0.05).min(t1 - 0.05).max(0.0))
                    .fixed_decimals(2)
                    .suffix(" s"),
            );
            ui.label("to");
            ui.add(
                egui::DragValue::new(&mut b)
                    .speed(0.05)
                    .range((a + 0.05).max(t0 + 0.05)..=t1.max(a + 0.05))
                    .fixed_decimals(2)
                    .suffix(" s"),
            );
            s.window = Some(TimeWindow::new(a, b).unwrap_or(w));
        });
    }
}

/// The reach target (trial mode; greyed while a motion file is open, which is named).
fn ui_target(ui: &mut egui::Ui, s: &mut crate::scenario::Scenario) {
    ui.add_enabled_ui(s.file.is_none(), |ui| {
        let t = &mut s.target;
        ui.add(
            egui::Slider::new(&mut t.azimuth_deg, AZIMUTH_RANGE.inclusive())
                .text("target azimuth [°]"),
        );
        ui.add(
            egui::Slider::new(&mut t.elevation_deg, ELEVATION_RANGE.inclusive())
                .text("target elevation [°]"),
        );
        ui.add(
            egui::Slider::new(&mut t.distance_pct, DISTANCE_RANGE.inclusive())
                .text("target distance [% reach]"),
        );
    });
    if let Some(f) = &s.file {
        ui.label(format!("motion file: {}", f.display()));
    }
}

/// The external hand force (docs/model.md §3.4, the CLI's `--hand-force`): the force the
/// environment applies to the hand at the grip, lab frame [N] — x to the right, y forward, z up
/// (a forward push on a handle is y < 0) — entered as x, y, z or as the magnitude and a
/// direction (azimuth from straight ahead, positive to the right; elevation above the
/// horizontal), with presets, each component and the magnitude within the plausible one.
fn ui_hand_force(
    ui: &mut egui::Ui,
    f: &mut crate::scenario::HandForce,
    entry: &mut super::state::HandForceEntry,
) {
    use crate::scenario::HandForce;
    use crate::scenario::PLAUSIBLE_HAND_FORCE_N as MAX;
    ui.horizontal(|ui| {
        ui.label("hand force").on_hover_text(
            "a push, pull or press at the grip: the force on the hand, lab frame (x right, \
             y forward, z up); pushing forward on a handle is y < 0",
        );
        ui.radio_value(&mut entry.by_direction, false, "x, y, z");
        ui.radio_value(&mut entry.by_direction, true, "|F| and direction");
    });
    if entry.by_direction {
        // The direction of a force that is set; the remembered one while it is zero.
        if let Some((a, e)) = f.direction_deg() {
            (entry.azimuth_deg, entry.elevation_deg) = (a, e);
        }
        let mut n = f.magnitude_n();
        let mut changed = false;
        ui.horizontal(|ui| {
            changed |= ui
                .add(
                    egui::DragValue::new(&mut n)
                        .speed(1.0)
                        .range(0.0..=MAX)
                        .fixed_decimals(0)
                        .prefix("|F| ")
                        .suffix(" N"),
                )
                .changed();
            changed |= ui
                .add(
                    egui::DragValue::new(&mut entry.azimuth_deg)
                        .speed(1.0)
                        .range(-180.0..=180.0)
                        .fixed_decimals(0)
                        .prefix("azimuth ")
                        .suffix("°"),
                )
                .on_hover_text("0° forward (+y), 90° to the right (+x), 180° back")
                .changed();
            changed |= ui
                .add(
                    egui::DragValue::new(&mut entry.elevation_deg)
                        .speed(1.0)
                        .range(-90.0..=90.0)
                        .fixed_decimals(0)
                        .prefix("elevation ")
                        .suffix("°"),
                )
                .on_hover_text("above the horizontal: 90° up (+z), −90° down")
                .changed();
        });
        if changed {
            *f = HandForce::from_direction(n, entry.azimuth_deg, entry.elevation_deg);
        }
    } else {
        ui.horizontal(|ui| {
            ui.label("[N]");
            for (k, name) in ["x", "y", "z"].iter().enumerate() {
                ui.add(
                    egui::DragValue::new(&mut f.lab_n[k])
                        .speed(1.0)
                        .range(-MAX..=MAX)
                        .fixed_decimals(0)
                        .prefix(format!("{name} ")),
                );
            }
        });
    }
    egui::ComboBox::from_label("hand force preset")
        .selected_text(if f.is_zero() { "none" } else { "own" })
        .show_ui(ui, |ui| {
            for (label, v) in [
                ("none", [0.0, 0.0, 0.0]),
                ("push forward 40 N", [0.0, -40.0, 0.0]),
                ("pull back 40 N", [0.0, 40.0, 0.0]),
                ("press down 40 N", [0.0, 0.0, 40.0]),
                ("lift 40 N", [0.0, 0.0, -40.0]),
                ("push right 40 N", [-40.0, 0.0, 0.0]),
                ("push left 40 N", [40.0, 0.0, 0.0]),
            ] {
                if ui.selectable_label(f.lab_n == v, label).clicked() {
                    f.lab_n = v;
                }
            }
        });
    // Each component is within ±500 N; keep the magnitude plausible too.
    let n = f.magnitude_n();
    if n > MAX {
        for c in &mut f.lab_n {
            *c *= MAX / n;
        }
    }
}
