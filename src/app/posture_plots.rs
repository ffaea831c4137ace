//! Posture mode's values beside the view, where trial mode has time series: the static
//! shoulder torque's components as bars, the muscle forces sorted (the highest, with names, N
//! and % of capacity), the GH, AC and SC contact forces as a table, and the GH contact force's
//! direction as one point in the stability polygon. A posture that is not solved says so and
//! why, and shows no forces.
//!
//! In: the shown result (a posture, with its [`StaticHoldReport`]), the previous one (its
//! torques as grey bars). Out: the panels; a click on a muscle selects it.

use egui::{Color32, RichText};
use egui_plot::{Bar, BarChart, Plot, PlotPoint, Text};

use super::plots::{signed_whole, stability_plot};
use super::ShoulderApp;
use crate::export::static_hold::StaticHoldReport;
use crate::pipeline::Evaluation;

/// How many muscle elements the table lists.
pub const TOP_MUSCLES: usize = 10;

/// The colour of "not solved".
const UNSOLVED: Color32 = Color32::from_rgb(190, 30, 30);

/// The shoulder torque components of a posture [N·m]: lab x, y, z, the resultant, and the
/// elbow flexion torque (static loads, the first frame).
fn torques(e: &Evaluation) -> Option<[f64; 5]> {
    let l = e.dynamics.static_loads.first()?;
    let m = l.shoulder.moment_lab;
    Some([
        m.x,
        m.y,
        m.z,
        l.shoulder_torque_nm,
        l.elbow_flexion_torque_nm,
    ])
}

/// Names of the torque bars: the lab axes with the motion a positive moment drives in a right
/// arm hanging at the side (docs/model.md D70), the resultant and the elbow's.
const TORQUE_NAMES: [&str; 5] = ["x flex+", "y add+", "z int.rot+", "|M|", "elbow"];

/// The torque bars: the shown posture's in colour with their values, the previous posture's
/// (if the previous result was one) as thin grey bars beside them.
fn torque_bars(ui: &mut egui::Ui, e: &Evaluation, ghost: Option<(&Evaluation, &str)>, height: f32) {
    let Some(now) = torques(e) else {
        return;
    };
    let text_colour = ui.visuals().strong_text_color();
    let colours = [
        Color32::from_rgb(200, 60, 60),
        Color32::from_rgb(60, 150, 60),
        Color32::from_rgb(60, 90, 200),
        Color32::from_gray(150),
        Color32::from_rgb(150, 100, 40),
    ];
    let bars: Vec<Bar> = (0..5)
        .map(|k| {
            Bar::new(k as f64, now[k])
                .name(TORQUE_NAMES[k])
                .fill(colours[k])
                .width(0.55)
        })
        .collect();
    let ghost_name = ghost.map_or("previous", |(_, n)| n);
    let ghost_bars: Option<Vec<Bar>> = ghost.and_then(|(g, _)| torques(g)).map(|g| {
        (0..5)
            .map(|k| {
                Bar::new(k as f64 + 0.36, g[k])
                    .name(TORQUE_NAMES[k])
                    .fill(Color32::from_rgba_unmultiplied(210, 210, 210, 110))
                    .width(0.14)
            })
            .collect()
    });
    let lo = now.iter().copied().fold(0.0_f64, f64::min);
    let hi = now.iter().copied().fold(0.0_f64, f64::max);
    let pad = (hi - lo).max(1.0) * 0.18;
    Plot::new("posture torques")
        .height(height)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .show_x(false)
        .include_y(lo - pad)
        .include_y(hi + pad)
        .include_x(-0.6)
        .include_x(4.7)
        // A mark under every bar, however narrow the plot (egui's own spacing drops some).
        .x_grid_spacer(|_| {
            (0..5)
                .map(|k| egui_plot::GridMark {
                    value: k as f64,
                    step_size: 1.0,
                })
                .collect()
        })
        .x_axis_formatter(|m, _| {
            let k = m.value.round();
            if (m.value - k).abs() < 1e-6 && (0.0..5.0).contains(&k) {
                TORQUE_NAMES[k as usize].to_string()
            } else {
                String::new()
            }
        })
        .show(ui, |p| {
            p.bar_chart(BarChart::new("static", bars));
            if let Some(g) = ghost_bars {
                p.bar_chart(BarChart::new(ghost_name, g));
            }
            for (k, v) in now.iter().enumerate() {
                let y = if *v >= 0.0 {
                    v + pad * 0.45
                } else {
                    v - pad * 0.45
                };
                p.text(Text::new(
                    "",
                    PlotPoint::new(k as f64, y),
                    RichText::new(format!("{v:.1}"))
                        .size(13.0)
                        .color(text_colour),
                ));
            }
        });
}

impl ShoulderApp {
    /// The plots of posture mode (module docs), in `height` points.
    pub(super) fn ui_posture_plots(&mut self, ui: &mut egui::Ui, height: f32) {
        let Some(s) = self.current.clone() else {
            ui.label("solving…");
            return;
        };
        let e = &*s.evaluation;
        let reference = self.reference();
        let ghost = reference
            .as_ref()
            .filter(|(p, _)| p.scenario.is_posture())
            .map(|(p, name)| (&*p.evaluation, *name));
        let hold = s.hold.as_deref();
        let solved = hold.is_some_and(|h| h.unsolved.is_none() && h.status == "solved");
        egui::ScrollArea::vertical()
            .id_salt("posture plots")
            .auto_shrink([false, false])
            .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
            .show(ui, |ui| {
                ui.label(format!(
                    "shoulder moment, static [N·m] (lab: x right, y forward, z up) and elbow \
                     flexion torque{}",
                    match ghost {
                        Some((_, "A")) => "; grey: A, the pinned posture",
                        Some(_) => "; grey: the previous posture",
                        None => "",
                    }
                ));
                let h = (height * 0.2).clamp(110.0, 180.0);
                torque_bars(ui, e, ghost, h);
                ui.separator();
                super::envelope::capable_line(ui, &self.envelope.capable, &s.scenario);
                match hold.filter(|_| solved) {
                    Some(h) => {
                        self.muscle_table(ui, h);
                        ui.separator();
                        contact_table(ui, h);
                    }
                    None => {
                        ui.colored_label(
                            UNSOLVED,
                            "the posture is not solved: no muscle or contact forces",
                        );
                    }
                }
                ui.separator();
                ui.label(
                    "GH stability: the contact force's direction in the glenoid plane \
                     (shear / compression)",
                );
                let rest = (ui.available_height() - 8.0).max(140.0);
                stability_plot(ui, e, s.scenario.theta, 0, rest, true);
            });
    }

    /// The highest muscle forces of the posture: number, name, N and % of capacity with a
    /// bar; sorted by % of capacity (or by N when the muscle plots show N). A click selects.
    fn muscle_table(&mut self, ui: &mut egui::Ui, h: &StaticHoldReport) {
        let percent = self.settings.percent;
        ui.horizontal(|ui| {
            ui.label(format!(
                "muscle forces, the {TOP_MUSCLES} highest (by {})",
                if percent { "% of capacity" } else { "N" }
            ));
            ui.checkbox(&mut self.settings.percent, "by %");
        });
        let mut rows: Vec<_> = h
            .elements
            .iter()
            .filter_map(|m| Some((m, m.force_n?, m.nmfp?)))
            .collect();
        if percent {
            rows.sort_by(|a, b| b.2.total_cmp(&a.2));
        } else {
            rows.sort_by(|a, b| b.1.total_cmp(&a.1));
        }
        rows.truncate(TOP_MUSCLES);
        egui::Grid::new("posture muscles")
            .num_columns(4)
            .striped(true)
            .show(ui, |ui| {
                ui.label(RichText::new("element").strong());
                ui.label(RichText::new("force [N]").strong());
                ui.label(RichText::new("% of capacity").strong())
                    .on_hover_text(super::glossary::CAPACITY);
                ui.label("");
                ui.end_row();
                for (m, force, nmfp) in rows {
                    let chosen = self.selected == Some(m.number);
                    let text = format!("{:2} {}", m.number, m.name);
                    if ui.selectable_label(chosen, text).clicked() {
                        self.selected = if chosen { None } else { Some(m.number) };
                    }
                    ui.label(format!("{force:.0}"));
                    ui.label(format!("{:.1}", nmfp * 100.0));
                    let (r, _) =
                        ui.allocate_exact_size(egui::vec2(60.0, 10.0), egui::Sense::hover());
                    ui.painter().rect_filled(r, 1.0, Color32::from_gray(225));
                    let mut full = r;
                    full.set_width(r.width() * nmfp.clamp(0.0, 1.0) as f32);
                    ui.painter()
                        .rect_filled(full, 1.0, Color32::from_rgb(60, 110, 190));
                    ui.end_row();
                }
            });
    }
}

/// The joint contact forces of a solved posture [N], lab frame, and the GH force on the
/// glenoid in its own axes.
fn contact_table(ui: &mut egui::Ui, h: &StaticHoldReport) {
    ui.label("joint contact forces [N] (lab)");
    let c = &h.contacts;
    let norm = |v: [f64; 3]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    egui::Grid::new("posture contacts")
        .num_columns(5)
        .striped(true)
        .show(ui, |ui| {
            for head in ["joint", "x", "y", "z", "|F|"] {
                ui.label(RichText::new(head).strong());
            }
            ui.end_row();
            for (name, v) in [
                ("GH (scapula on humerus)", c.gh_n),
                ("AC (clavicle on scapula)", c.ac_n),
                ("SC (thorax on clavicle)", c.sc_n),
            ] {
                ui.label(name);
                match v {
                    Some(v) => {
                        for x in v {
                            ui.label(signed_whole(x));
                        }
                        ui.label(RichText::new(format!("{:.0}", norm(v))).strong());
                    }
                    None => {
                        ui.colored_label(UNSOLVED, "not solved");
                    }
                }
                ui.end_row();
            }
        });
    if let Some([comp, sup, ant]) = c.gh_on_glenoid_n {
        ui.label(format!(
            "GH on the glenoid: compression {comp:.0} N, superior shear {} N, anterior shear {} N",
            signed_whole(sup),
            signed_whole(ant)
        ));
    }
}
