//! The trial summary panel: torque maximum, mean and integrated (dynamic and static, and over
//! τS), predicted effort (eqs 7 and 8), frames not solved; for a posture (posture mode) its
//! static torques and whether it is solved.
//!
//! In: the shown result. Out: the panel.

use egui::Color32;

use super::ShoulderApp;

impl ShoulderApp {
    pub(super) fn ui_summary(&mut self, ui: &mut egui::Ui) {
        if self
            .current
            .as_ref()
            .is_some_and(|c| c.scenario.is_posture())
        {
            return self.ui_posture_summary(ui);
        }
        ui.heading("Trial");
        let Some(s) = &self.current else {
            ui.label("solving…");
            return;
        };
        let e = &s.evaluation;
        let m = &e.summary;
        egui::Grid::new("summary").num_columns(3).show(ui, |ui| {
            ui.label("");
            ui.label("dynamic");
            ui.label("static");
            ui.end_row();
            ui.label("max torque [N·m]");
            ui.label(format!("{:.1}", m.dynamic.max_nm));
            ui.label(format!("{:.1}", m.static_.max_nm));
            ui.end_row();
            ui.label("mean torque [N·m]");
            ui.label(format!("{:.1}", m.dynamic.mean_nm));
            ui.label(format!("{:.1}", m.static_.mean_nm));
            ui.end_row();
            ui.label("integrated [N·m·s]");
            ui.label(format!("{:.1}", m.dynamic.integrated_nms));
            ui.label(format!("{:.1}", m.static_.integrated_nms));
            ui.end_row();
            ui.label("max / τS")
                .on_hover_text(super::glossary::STRENGTH);
            ui.label(format!("{:.3}", m.dynamic.max_fraction));
            ui.label(format!("{:.3}", m.static_.max_fraction));
            ui.end_row();
        });
        match (m.effort_eq7, m.effort_eq8) {
            (Some(a), Some(b)) => {
                // A failure is never a value: a regression outside the scale is not a rating.
                let show = |v: f64| {
                    if crate::effort::within_scale(v) {
                        format!("{v:.1}")
                    } else {
                        "outside the scale".to_string()
                    }
                };
                ui.label(format!(
                    "predicted effort (Borg CR-10): eq 7 {}, eq 8 {}",
                    show(a),
                    show(b)
                ))
                .on_hover_text(super::glossary::EFFORT);
            }
            _ => {
                ui.label("predicted effort: for synthesized reaches only");
            }
        }
        let bad = m.infeasible_frames;
        if bad > 0 {
            ui.colored_label(
                Color32::from_rgb(190, 30, 30),
                format!("{bad} frames not solved (red on the timeline)"),
            );
        } else {
            ui.label(format!(
                "all {} frames solved; load {:.2} kg",
                e.frames.len(),
                m.load_kg
            ));
        }
    }

    /// The posture's summary: its static shoulder torque (and over τS), the elbow flexion
    /// torque, the load, and whether it is solved.
    fn ui_posture_summary(&mut self, ui: &mut egui::Ui) {
        ui.heading("Posture");
        let Some(s) = &self.current else {
            return;
        };
        let Some(h) = &s.hold else {
            ui.label("no frame (a bug)");
            return;
        };
        egui::Grid::new("posture summary")
            .num_columns(2)
            .show(ui, |ui| {
                ui.label("shoulder torque |M| [N·m]");
                ui.label(format!("{:.1}", h.shoulder_torque_nm));
                ui.end_row();
                ui.label("|M| / τS");
                ui.label(format!(
                    "{:.3}",
                    h.shoulder_torque_nm / s.scenario.subject.strength_nm
                ));
                ui.end_row();
                ui.label("elbow flexion torque [N·m]");
                ui.label(format!("{:.1}", h.elbow_flexion_torque_nm));
                ui.end_row();
            });
        // The effort of holding the posture, as the reach envelope gives it (D55): eq 7 with
        // τn the static |M| over τS. Eq 8 needs a reach target; a posture has none.
        let held = crate::effort::effort_eq7(h.shoulder_torque_nm / s.scenario.subject.strength_nm);
        ui.label(format!(
            "effort of holding (eq 7, τn = |M| / τS): {}",
            crate::export::format::effort(held)
        ))
        .on_hover_text(
            "the dissertation's eq 7 with the posture's static torque as τn (docs/model.md D55); \
             eq 8 needs a reach target",
        );
        match &h.unsolved {
            Some(_) => {
                ui.colored_label(
                    Color32::from_rgb(190, 30, 30),
                    format!("not solved ({})", h.solver_status),
                );
            }
            None => {
                ui.label(format!("solved, static loads; load {:.2} kg", h.load_kg));
            }
        }
    }
}
