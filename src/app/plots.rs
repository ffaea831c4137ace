//! The plots beside the view: shoulder torques, muscle forces, joint contact forces and the GH
//! contact force against the stability polygon, with a shared time cursor and ghost curves of
//! the reference result (A when pinned, `compare`; else the previous result); the phase shading shared with the timeline, and the frames outside the
//! exertion window (rest) greyed.
//!
//! The muscle and contact-force plots can take a joint angle for their x axis instead of time
//! ([`PlotAxis`]: the GH force against arm elevation, as in-vivo studies plot it).
//!
//! A posture (posture mode) has no time series: its values are in [`super::posture_plots`].
//!
//! In: the shown and the previous result, the cursor. Out: the plots; a new cursor time when a
//! plot is clicked or dragged.

use egui::{Color32, RichText};
use egui_plot::{Line, Plot, PlotPoints, Polygon, VLine};

use super::state::PlotAxis;
use super::ShoulderApp;
use crate::equilibrium::{AC, GH, SC, STABILITY_RATIOS};
use crate::export::trial::joint_angles_deg;
use crate::model::asset::ELEMENT_NAMES;
use crate::motion::reach::Phase;
use crate::pipeline::Evaluation;

pub(super) fn phase_colour(p: Phase) -> Color32 {
    match p {
        Phase::Reach => Color32::from_rgba_unmultiplied(80, 140, 220, 28),
        Phase::Hold => Color32::from_rgba_unmultiplied(240, 170, 40, 40),
        Phase::Return => Color32::from_rgba_unmultiplied(120, 180, 120, 28),
        _ => Color32::TRANSPARENT,
    }
}

/// A phase in the words the timeline shows.
pub(super) fn phase_name(p: Phase) -> &'static str {
    match p {
        Phase::RestBefore => "at rest before the reach",
        Phase::Reach => "reaching",
        Phase::Hold => "holding at the target",
        Phase::Return => "returning",
        Phase::RestAfter => "at rest after the return",
    }
}

/// Grey over the frames outside the exertion window (the rest before lift-off and after the
/// return: not in the trial's summaries, docs/model.md §2.3.5).
pub(super) const OUTSIDE_WINDOW: Color32 = Color32::from_rgba_premultiplied(60, 60, 60, 60);

/// The time spans [s] of a result outside its exertion window: before its start and after its
/// end, where there are frames.
pub(super) fn outside_window(e: &Evaluation) -> Vec<(f64, f64)> {
    let (Some(&t0), Some(&t1)) = (e.times_s.first(), e.times_s.last()) else {
        return Vec::new();
    };
    let w = e.summary.window;
    let mut out = Vec::new();
    if w.start_s > t0 {
        out.push((t0, w.start_s.min(t1)));
    }
    if w.end_s < t1 {
        out.push((w.end_s.max(t0), t1));
    }
    out
}

/// Phase spans: (phase, start, end) [s].
pub(super) fn phase_spans(times: &[f64], phases: &[Phase]) -> Vec<(Phase, f64, f64)> {
    let mut out: Vec<(Phase, f64, f64)> = Vec::new();
    for (t, p) in times.iter().zip(phases) {
        match out.last_mut() {
            Some(last) if last.0 == *p => last.2 = *t,
            _ => out.push((*p, *t, *t)),
        }
    }
    out
}

/// A plot's x–y points over a result's frames, x its times or one of its joint angles.
fn series(ev: &Evaluation, axis: PlotAxis, f: &dyn Fn(usize) -> f64) -> Vec<[f64; 2]> {
    (0..ev.times_s.len())
        .map(|i| [x_of(ev, axis, i), f(i)])
        .collect()
}

/// Frame `i`'s value on `axis`: its time \[s\] or its joint angle \[deg\] (the frames CSV's,
/// [`joint_angles_deg`]).
pub(super) fn x_of(ev: &Evaluation, axis: PlotAxis, i: usize) -> f64 {
    match axis.angle_index() {
        None => ev.times_s[i],
        Some(k) => joint_angles_deg(ev, i)[k].unwrap_or(f64::NAN),
    }
}

/// The value on `axis` at time `t` \[s\], linear between the frames; `None` outside the trial.
pub(super) fn x_at_time(ev: &Evaluation, axis: PlotAxis, t: f64) -> Option<f64> {
    let ts = &ev.times_s;
    let (first, last) = (*ts.first()?, *ts.last()?);
    if !(first..=last).contains(&t) {
        return None;
    }
    if ts.len() == 1 {
        return Some(x_of(ev, axis, 0));
    }
    let j = ts.partition_point(|&x| x <= t).clamp(1, ts.len() - 1);
    let (t0, t1) = (ts[j - 1], ts[j]);
    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
    let (a, b) = (x_of(ev, axis, j - 1), x_of(ev, axis, j));
    Some(a + w * (b - a))
}

/// The time-series plots' shared cursor: the shown result's phases shaded, the cursor drawn,
/// and a click or drag in any plot moving it.
struct CursorPlots<'a> {
    e: &'a Evaluation,
    cursor: f64,
    /// The frame shown (the cursor's on a joint-angle axis).
    frame: usize,
    height: f32,
    new_time: Option<f64>,
}

/// An x axis titled `label` whose tick values show from 30 points apart (egui_plot's default
/// wants 60, which leaves a 7 s trial in 400 points with only its "0").
fn time_axis(label: &str) -> egui_plot::AxisHints<'static> {
    egui_plot::AxisHints::new_x()
        .label(label.to_string())
        .label_spacing(30.0..=45.0)
}

/// Names in their colours on one wrapped line: a plot's legend above it rather than over its
/// curves.
pub(super) fn legend_line(ui: &mut egui::Ui, title: &str, entries: &[(String, Color32)]) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 8.0;
        ui.label(title);
        for (name, colour) in entries {
            ui.label(RichText::new(name).color(*colour));
        }
    });
}

/// The width of every time plot's value axis [points]: the same for all, so that their time
/// axes (and the cursors) line up whatever their values' digits.
const VALUE_AXIS_WIDTH: f32 = 46.0;

impl CursorPlots<'_> {
    /// A time plot: the time axis in seconds with its ticks, the value axis as wide as the
    /// others', the same time range as the others; no legend over the curves (the names are
    /// a line above, [`legend_line`]). On a joint-angle axis the x range is the angle's over
    /// the trial, the cursor is drawn at the shown frame's angle and the phases are not shaded
    /// (a time span is no span of an angle that goes up and down); a click there does not move
    /// the cursor (the torque plot and the timeline do).
    fn show(
        &mut self,
        ui: &mut egui::Ui,
        id: &str,
        axis: PlotAxis,
        build: &mut dyn FnMut(&mut egui_plot::PlotUi),
    ) {
        let (e, cursor) = (self.e, self.cursor);
        let (t0, t1) = (
            e.times_s.first().copied().unwrap_or(0.0),
            e.times_s.last().copied().unwrap_or(1.0),
        );
        let mut plot = Plot::new(id)
            .height(self.height)
            .allow_drag(false)
            .allow_scroll(false)
            .allow_zoom(false)
            .allow_boxed_zoom(false)
            .allow_double_click_reset(false)
            .y_axis_min_width(VALUE_AXIS_WIDTH)
            .custom_x_axes(vec![time_axis(axis.title())]);
        if axis == PlotAxis::Time {
            plot = plot.include_x(t0).include_x(t1);
        }
        let frame = self.frame.min(e.times_s.len().saturating_sub(1));
        let r = plot.show(ui, |p| {
            if axis != PlotAxis::Time {
                build(p);
                if !e.times_s.is_empty() {
                    let x = x_of(e, axis, frame);
                    p.vline(VLine::new("", x).color(Color32::from_rgb(200, 40, 40)));
                }
                return None;
            }
            if let Some(phases) = &e.phases {
                for (ph, a, b) in phase_spans(&e.times_s, phases) {
                    if phase_colour(ph) != Color32::TRANSPARENT {
                        p.span(egui_plot::Span::new("", a..=b).fill(phase_colour(ph)));
                    }
                }
            }
            for (a, b) in outside_window(e) {
                // Unnamed, like the phases: no legend entry, no label over the span.
                p.span(egui_plot::Span::new("", a..=b).fill(OUTSIDE_WINDOW));
            }
            build(p);
            p.vline(VLine::new("", cursor).color(Color32::from_rgb(200, 40, 40)));
            if p.response().clicked() || p.response().dragged() {
                p.pointer_coordinate().map(|c| c.x)
            } else {
                None
            }
        });
        if let Some(x) = r.inner {
            self.new_time = Some(x);
        }
    }
}

/// Ghost curves of the reference result (A when pinned, else the previous one).
const GHOST: Color32 = Color32::from_gray(175);

/// The ghost's evaluation and its name in the legends ("A", "previous").
type Ghost<'a> = Option<(&'a Evaluation, &'a str)>;

/// The shoulder moment's lab axes with the anatomical motion a positive moment drives in a
/// right arm hanging at the side (docs/model.md D70): x right (flexion + / extension −), y
/// forward (adduction + / abduction −), z up (internal + / external − rotation).
pub const TORQUE_AXES: [&str; 3] = [
    "x: flexion + / extension −",
    "y: adduction + / abduction −",
    "z: internal + / external − rotation",
];

/// The colours of x, y and z (the torque's axes; GH, AC and SC on the contact plot).
const AXIS_COLOURS: [Color32; 3] = [
    Color32::from_rgb(200, 60, 60),
    Color32::from_rgb(60, 150, 60),
    Color32::from_rgb(60, 90, 200),
];

/// The resultant's colour (mid grey: it reads on a light and a dark background).
const RESULTANT: Color32 = Color32::from_gray(128);

/// Shoulder torque: x, y, z and the resultant, dynamic (solid) and static (thin).
fn torque_lines(p: &mut egui_plot::PlotUi, e: &Evaluation, ghost: Ghost) {
    if let Some((ge, name)) = ghost {
        p.line(
            Line::new(
                name,
                series(ge, PlotAxis::Time, &|i| {
                    ge.dynamics.dynamic_loads[i].shoulder_torque_nm
                }),
            )
            .color(GHOST),
        );
    }
    let d = &e.dynamics;
    for (k, (name, colour)) in TORQUE_AXES.iter().zip(AXIS_COLOURS).enumerate() {
        p.line(
            Line::new(
                *name,
                series(e, PlotAxis::Time, &|i| {
                    d.dynamic_loads[i].shoulder.moment_lab[k]
                }),
            )
            .color(colour),
        );
        p.line(
            Line::new(
                "",
                series(e, PlotAxis::Time, &|i| {
                    d.static_loads[i].shoulder.moment_lab[k]
                }),
            )
            .color(colour)
            .width(0.5),
        );
    }
    p.line(
        Line::new(
            "resultant",
            series(e, PlotAxis::Time, &|i| {
                d.dynamic_loads[i].shoulder_torque_nm
            }),
        )
        .color(RESULTANT)
        .width(2.0),
    );
    p.line(
        Line::new(
            "",
            series(e, PlotAxis::Time, &|i| d.static_loads[i].shoulder_torque_nm),
        )
        .color(RESULTANT)
        .width(0.7),
    );
}

/// The chosen elements' forces, in % of capacity or N.
fn muscle_lines(
    p: &mut egui_plot::PlotUi,
    e: &Evaluation,
    ghost: Ghost,
    chosen: &[usize],
    percent: bool,
    axis: PlotAxis,
) {
    let value = |ev: &Evaluation, i: usize, k: usize| {
        let v = ev.frames[i].nmfp[k];
        if percent {
            v * 100.0
        } else {
            v * ev.fmax_n[k]
        }
    };
    for &k in chosen {
        if let Some((ge, _)) = ghost {
            // Unnamed: the ghost is said once, above the plot.
            p.line(Line::new("", series(ge, axis, &|i| value(ge, i, k))).color(GHOST));
        }
        p.line(
            Line::new(
                format!("{} {}", k + 1, ELEMENT_NAMES[k]),
                series(e, axis, &|i| value(e, i, k)),
            )
            .color(element_colour(k))
            .width(1.5),
        );
    }
}

/// An element's colour in the muscle plot and its names above it: the same colour for the
/// element whatever its rank (golden-angle hues over the 38 elements, so that neighbours in
/// number differ).
pub(super) fn element_colour(k: usize) -> Color32 {
    let hue = (k as f32 * 0.618_034).fract();
    egui::ecolor::Hsva::new(hue, 0.85, 0.72, 1.0).into()
}

/// A force or torque rounded to whole units with its sign, zero without one ("-0" is not a
/// value a reader should see).
pub(super) fn signed_whole(x: f64) -> String {
    let r = x.round();
    if r == 0.0 {
        "0".to_string()
    } else {
        format!("{r:+.0}")
    }
}

/// The joint contact forces' magnitudes (GH, AC, SC), and the measured GH force's (a file
/// opened beside the motion, [`super::MeasuredForce`]) where one is given.
fn contact_lines(
    p: &mut egui_plot::PlotUi,
    e: &Evaluation,
    ghost: Ghost,
    measured: Option<&super::MeasuredForce>,
    axis: PlotAxis,
) {
    let norm = |ev: &Evaluation, i: usize, a: usize| {
        let x = &ev.frames[i].x;
        if x.len() < a + 3 {
            return f64::NAN;
        }
        (x[a] * x[a] + x[a + 1] * x[a + 1] + x[a + 2] * x[a + 2]).sqrt()
    };
    if let Some((ge, name)) = ghost {
        p.line(
            Line::new(
                format!("GH ({name})"),
                series(ge, axis, &|i| norm(ge, i, GH)),
            )
            .color(GHOST),
        );
    }
    if let Some(m) = measured {
        // One line per run of samples: a missing sample is a gap, not a zero.
        // On a joint-angle axis each sample goes to the trial's angle at its time (samples
        // outside the trial are left out).
        let runs: Vec<Vec<[f64; 2]>> = if axis == PlotAxis::Time {
            m.runs()
        } else {
            m.runs()
                .into_iter()
                .map(|run| {
                    run.into_iter()
                        .filter_map(|[t, f]| x_at_time(e, axis, t).map(|x| [x, f]))
                        .collect::<Vec<_>>()
                })
                .filter(|run| !run.is_empty())
                .collect()
        };
        for (k, run) in runs.into_iter().enumerate() {
            let name = if k == 0 { "GH measured" } else { "" };
            p.line(
                Line::new(name, run)
                    .color(MEASURED)
                    .width(1.5)
                    .style(egui_plot::LineStyle::dashed_dense()),
            );
        }
    }
    for (k, a) in [GH, AC, SC].into_iter().enumerate() {
        p.line(
            Line::new(CONTACT_NAMES[k], series(e, axis, &|i| norm(e, i, a))).color(AXIS_COLOURS[k]),
        );
    }
}

/// The measured force's colour on the contact plot (mid grey-brown, dashed).
const MEASURED: Color32 = Color32::from_rgb(150, 110, 60);

/// The joints of the contact plot.
const CONTACT_NAMES: [&str; 3] = ["GH", "AC", "SC"];

/// The stability plot's colours: the polygon's edge, the trial's path, the point now.
const LIMIT_COLOUR: Color32 = Color32::from_rgb(230, 130, 40);
const TRIAL_PATH: Color32 = Color32::from_rgb(60, 90, 200);
const NOW_POINT: Color32 = Color32::from_rgb(200, 40, 40);

/// The stability plot's half extent [contact force ratio]: the largest shear ratio at ϑ = 1
/// and a margin, whatever ϑ is, so that a smaller ϑ shows as a smaller polygon.
fn stability_extent() -> f64 {
    STABILITY_RATIOS.iter().copied().fold(0.0, f64::max) * 1.15
}

/// The stability polygon's corners with ϑ applied: (anterior, superior) = ϑ r_j d_j.
fn stability_polygon(theta: f64) -> Vec<[f64; 2]> {
    (0..8)
        .map(|j| {
            let a = (45.0 * j as f64).to_radians();
            let r = theta * STABILITY_RATIOS[j];
            [r * a.sin(), r * a.cos()]
        })
        .collect()
}

/// The GH contact force's direction in the glenoid plane over the trial and at `frame`,
/// inside the stability polygon with ϑ applied (and the polygon at ϑ = 1 outlined, for
/// scale); for a posture (`posture`) only its one point. The axes are fixed (not fitted to ϑ)
/// and say which way is anterior and superior.
pub(super) fn stability_plot(
    ui: &mut egui::Ui,
    e: &Evaluation,
    theta: f64,
    frame: usize,
    height: f32,
    posture: bool,
) {
    let r = stability_extent();
    let mut names = vec![(format!("stability limit (θ = {theta:.2})"), LIMIT_COLOUR)];
    if theta < 1.0 {
        names.push((
            "dashed: the limit at θ = 1".to_string(),
            Color32::from_gray(150),
        ));
    }
    if !posture {
        names.push(("trial".to_string(), TRIAL_PATH));
    }
    names.push((
        if posture { "posture" } else { "now" }.to_string(),
        NOW_POINT,
    ));
    legend_line(ui, "", &names);
    // Square, so that the fixed extent fills it: a smaller θ shows as a smaller polygon.
    let side = height.min(ui.available_width());
    Plot::new("stability")
        .width(side)
        .height(side)
        .data_aspect(1.0)
        .include_x(-r)
        .include_x(r)
        .include_y(-r)
        .include_y(r)
        .allow_drag(false)
        .allow_scroll(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .allow_double_click_reset(false)
        .custom_x_axes(vec![time_axis("posterior (−) · anterior (+)")])
        .y_axis_label("inferior (−) · superior (+)")
        .show(ui, |p| {
            if theta < 1.0 {
                let mut full = stability_polygon(1.0);
                full.push(full[0]);
                p.line(
                    Line::new("limit at θ = 1", full)
                        .color(Color32::from_gray(150))
                        .style(egui_plot::LineStyle::dashed_loose()),
                );
            }
            p.polygon(
                Polygon::new(
                    format!("stability limit (θ = {theta:.2})"),
                    PlotPoints::from(stability_polygon(theta)),
                )
                .fill_color(Color32::from_rgba_unmultiplied(240, 140, 50, 40))
                .stroke(egui::Stroke::new(1.5, LIMIT_COLOUR)),
            );
            let dir = |i: usize| -> Option<[f64; 2]> {
                let [c, sup, ant] = e.frames[i].gh_force_glenoid;
                (c > 1e-9 && e.frames[i].status.is_solved()).then(|| [ant / c, sup / c])
            };
            if !posture {
                let path: Vec<[f64; 2]> = (0..e.frames.len()).filter_map(dir).collect();
                p.line(Line::new("trial", path).color(TRIAL_PATH));
            }
            if let Some(pt) = dir(frame) {
                p.points(
                    egui_plot::Points::new(if posture { "posture" } else { "now" }, vec![pt])
                        .radius(5.0)
                        .color(NOW_POINT),
                );
            }
        });
}

impl ShoulderApp {
    pub(super) fn ui_plots(&mut self, ui: &mut egui::Ui, height: f32) {
        let Some(s) = self.current.clone() else {
            ui.label("solving…");
            return;
        };
        if s.scenario.is_posture() {
            return self.ui_posture_plots(ui, height);
        }
        // The ghost: A when pinned (the comparison), else the previous result.
        let reference = self.reference();
        let ghost = reference.as_ref().map(|(g, name)| (&*g.evaluation, *name));
        let e = &*s.evaluation;
        // Four plots, each with a title line and a time axis, fit the height; below the
        // smallest readable plot the column scrolls (its bar shown) instead of hiding the last.
        // Per time plot a title line and its time axis (about 62 points), the stability
        // plot square at 1.3 plots' height with its title, names and axis (84); the muscle
        // names may take a second line.
        let h = ((height - 3.0 * 62.0 - 84.0 - 24.0) / 4.3).max(80.0);
        let mut plots = CursorPlots {
            e,
            cursor: self.playback.time_s,
            frame: self.frame().unwrap_or(0),
            height: h,
            new_time: None,
        };
        let mut axis = self.settings.plot_x;
        let percent = self.settings.percent;
        let chosen: Vec<usize> = match self.selected {
            Some(n) => vec![n - 1],
            None => {
                let mut idx: Vec<usize> = (0..ELEMENT_NAMES.len()).collect();
                idx.sort_by(|a, b| e.summary.peak_nmfp[*b].total_cmp(&e.summary.peak_nmfp[*a]));
                idx.truncate(5);
                idx
            }
        };
        let ghost_note = match ghost {
            Some((_, "A")) => "; grey: A, the pinned result",
            Some(_) => "; grey: the previous result",
            None => "",
        };
        let measured = self.measured.as_ref();
        let mut to_percent = percent;
        egui::ScrollArea::vertical()
            .id_salt("time plots")
            .auto_shrink([false, false])
            .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
            .show(ui, |ui| {
                let column_top = ui.cursor().top();
                ui.label("shoulder torque [N·m] (dynamic solid, static thin; lab axes)")
                    .on_hover_text(super::glossary::MOMENT_AXES);
                let mut names: Vec<(String, Color32)> = TORQUE_AXES
                    .iter()
                    .zip(AXIS_COLOURS)
                    .map(|(n, c)| (n.to_string(), c))
                    .collect();
                names.push(("resultant".into(), RESULTANT));
                if !ghost_note.is_empty() {
                    names.push((ghost_note[2..].to_string(), GHOST));
                }
                legend_line(ui, "", &names);
                plots.show(ui, "torques", PlotAxis::Time, &mut |p| {
                    torque_lines(p, e, ghost)
                });
                ui.horizontal_wrapped(|ui| {
                    ui.label(if percent {
                        "muscle force [% of capacity]:"
                    } else {
                        "muscle force [N]:"
                    })
                    .on_hover_text(super::glossary::CAPACITY);
                    // The legend as a line of names in their colours, above the plot, not
                    // over it.
                    for &k in &chosen {
                        ui.label(
                            RichText::new(format!("{} {}", k + 1, ELEMENT_NAMES[k]))
                                .color(element_colour(k)),
                        );
                    }
                    if !ghost_note.is_empty() {
                        ui.label(RichText::new(&ghost_note[2..]).color(GHOST));
                    }
                    ui.checkbox(&mut to_percent, "%");
                    egui::ComboBox::from_id_salt("plot x axis")
                        .selected_text(format!("x: {}", axis.title()))
                        .show_ui(ui, |ui| {
                            for a in PlotAxis::ALL {
                                ui.selectable_value(&mut axis, a, a.title());
                            }
                        })
                        .response
                        .on_hover_text(
                            "The x axis of the muscle and contact-force plots: time, or a joint \
                             angle of the trial (the frames CSV's), to read a force against arm \
                             elevation as in-vivo studies report it",
                        );
                });
                plots.show(ui, "muscles", axis, &mut |p| {
                    muscle_lines(p, e, ghost, &chosen, percent, axis)
                });
                let mut names: Vec<(String, Color32)> = CONTACT_NAMES
                    .iter()
                    .zip(AXIS_COLOURS)
                    .map(|(n, c)| (n.to_string(), c))
                    .collect();
                if let Some(m) = measured {
                    names.push((
                        format!("dashed: the GH force measured ({})", m.source),
                        MEASURED,
                    ));
                }
                if !ghost_note.is_empty() {
                    names.push((format!("GH {}", &ghost_note[2..]), GHOST));
                }
                legend_line(ui, "joint contact force [N]:", &names);
                plots.show(ui, "contacts", axis, &mut |p| {
                    contact_lines(p, e, ghost, measured, axis)
                });
                ui.label(
                    "GH stability: the contact force's direction in the glenoid plane (shear / \
                     compression)",
                );
                // The rest of the column (less its names line and axis), at least 1.3 plots.
                let rest = height - (ui.cursor().top() - column_top) - 70.0;
                stability_plot(
                    ui,
                    e,
                    s.scenario.theta,
                    self.frame().unwrap_or(0),
                    rest.max(1.3 * h).max(120.0),
                    false,
                );
            });
        self.settings.percent = to_percent;
        self.settings.plot_x = axis;
        if let Some(x) = plots.new_time {
            self.set_time(x);
        }
    }
}
