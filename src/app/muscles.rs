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
            ui.text_edit_singleline(&mut self.muscle_list.search)
                .labelled_by(l.id);
        });
        ui.horizontal(|ui| {
            let list = &mut self.muscle_list;
            // A new order asked for is shown at once, under the pointer or not.
            if ui
                .radio_value(&mut list.sort, MuscleSort::PeakForce, "by peak force")
                .changed()
                | ui.radio_value(&mut list.sort, MuscleSort::Number, "by number")
                    .changed()
            {
                list.shown_order = None;
            }
        });
        let needle = self.muscle_list.search.to_lowercase();
        let mut order: Vec<usize> = (0..ELEMENT_NAMES.len()).collect();
        if self.muscle_list.sort == MuscleSort::PeakForce {
            order.sort_by(|a, b| e.summary.peak_nmfp[*b].total_cmp(&e.summary.peak_nmfp[*a]));
        }
        // While the pointer is over the list, its rows keep their places: disabling an element
        // re-solves and re-sorts, and the row clicked would jump away from the pointer. The new
        // order is shown once the pointer leaves.
        let under_pointer = self.muscle_list.pointer_over;
        let order = match &self.muscle_list.shown_order {
            Some(kept) if under_pointer && kept.len() == order.len() => kept.clone(),
            _ => order,
        };
        self.muscle_list.shown_order = Some(order.clone());
        let rows: Vec<usize> = order
            .into_iter()
            .filter(|i| needle.is_empty() || ELEMENT_NAMES[*i].to_lowercase().contains(&needle))
            .collect();
        let mut hovered = None;
        let mut disabled = self.settings.scenario.disabled.clone();
        let list_top = ui.cursor().top();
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
        let rows_rect = egui::Rect::from_min_max(
            egui::pos2(ui.max_rect().left(), list_top),
            egui::pos2(ui.max_rect().right(), ui.cursor().top()),
        );
        self.muscle_list.pointer_over = ui.rect_contains_pointer(rows_rect);
        self.hovered_in_list = hovered;
        if disabled != self.settings.scenario.disabled {
            let mut sc = self.settings.scenario.clone();
            sc.disabled = disabled;
            self.set_scenario(sc);
        }
    }
}
