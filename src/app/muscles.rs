//! The muscle list: search, sort, enable or disable an element, hover and select (linked with
//! the 3D view and the muscle plot).
//!
//! In: the shown result and the cursor frame. Out: selection, hover, disabled elements.

use egui::Color32;

use super::{MuscleSort, ShoulderApp};
use crate::model::asset::ELEMENT_NAMES;

impl ShoulderApp {
    pub(super) fn ui_muscles(&mut self, ui: &mut egui::Ui) {
        ui.heading("Muscles");
        let Some(s) = self.current.clone() else {
            return;
        };
        let e = &s.evaluation;
        let frame = self.frame().unwrap_or(0);
        ui.horizontal(|ui| {
            let l = ui.label("search");
            ui.text_edit_singleline(&mut self.search).labelled_by(l.id);
        });
        ui.horizontal(|ui| {
            ui.radio_value(&mut self.sort, MuscleSort::PeakForce, "by peak force");
            ui.radio_value(&mut self.sort, MuscleSort::Number, "by number");
        });
        let needle = self.search.to_lowercase();
        let mut rows: Vec<usize> = (0..ELEMENT_NAMES.len())
            .filter(|i| needle.is_empty() || ELEMENT_NAMES[*i].to_lowercase().contains(&needle))
            .collect();
        if self.sort == MuscleSort::PeakForce {
            rows.sort_by(|a, b| e.summary.peak_nmfp[*b].total_cmp(&e.summary.peak_nmfp[*a]));
        }
        let mut hovered = None;
        let mut disabled = self.settings.scenario.disabled.clone();
        for i in rows {
            let n = i + 1;
            let nmfp = e.frames.get(frame).map(|f| f.nmfp[i]).unwrap_or(0.0);
            let force = nmfp * e.fmax_n[i];
            let colour = crate::scene::Colormap::Viridis
                .at(crate::scene::ColourRange::NMFP_DEFAULT.normalise(nmfp));
            let c32 = Color32::from_rgb(
                (colour[0] * 255.0) as u8,
                (colour[1] * 255.0) as u8,
                (colour[2] * 255.0) as u8,
            );
            ui.horizontal(|ui| {
                let mut on = !disabled[i];
                if ui
                    .checkbox(&mut on, "")
                    .on_hover_text("use this element")
                    .changed()
                {
                    disabled[i] = !on;
                }
                let (dot, _) = ui.allocate_exact_size(egui::vec2(10.0, 10.0), egui::Sense::hover());
                ui.painter().rect_filled(dot, 2.0, c32);
                let text = format!("{n:2} {}", ELEMENT_NAMES[i]);
                let r = ui
                    .selectable_label(self.selected == Some(n) || self.hovered == Some(n), text)
                    .on_hover_text({
                        let peak = e.summary.peak_nmfp[i];
                        let peak = if peak.is_finite() {
                            format!("peak {:.1} %", peak * 100.0)
                        } else {
                            "no frame solved".to_string()
                        };
                        format!(
                            "{}: {force:.0} N, {:.1} % of capacity now; {peak}",
                            ELEMENT_NAMES[i],
                            nmfp * 100.0
                        )
                    });
                if r.hovered() {
                    hovered = Some(n);
                }
                if r.clicked() {
                    self.selected = if self.selected == Some(n) {
                        None
                    } else {
                        Some(n)
                    };
                }
            });
        }
        self.hovered_in_list = hovered;
        if disabled != self.settings.scenario.disabled {
            let mut sc = self.settings.scenario.clone();
            sc.disabled = disabled;
            self.set_scenario(sc);
        }
    }
}
