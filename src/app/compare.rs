//! Compare two settings (issue 17): the shown result pinned as "A"; change anything, and the
//! result shown is "B" against it — A replaces the previous result as the plots' ghost, and a
//! small table gives both and their difference: peak and mean shoulder torque, effort (eqs 7
//! and 8), frames not solved, the largest GH contact force, and the most loaded muscles.
//!
//! In: the pinned and the shown [`Solved`]. Out: the comparison section of the left panel;
//! [`ShoulderApp::reference`], the result the plots draw as their ghost.
//!
//! Both a trial and a posture (posture mode) compare: each is summarised the same way over
//! its frames (a posture's frames are all the one posture); effort is given for synthesized
//! reaches only, as the trial summary gives it. A value not computed is a dash, never a
//! number.

use super::solver::Solved;
use super::ShoulderApp;
use crate::model::asset::{ELEMENT_NAMES, N_ELEMENTS};

/// How many muscles the table lists: the most loaded of A and of B together.
const TOP_MUSCLES: usize = 3;

/// What the table compares of one result.
#[derive(Clone, Debug, PartialEq)]
pub struct Measures {
    /// Largest resultant shoulder torque [N·m] (dynamic when the result was solved against the
    /// dynamic loads, static otherwise).
    pub peak_torque_nm: f64,
    /// Mean resultant shoulder torque over the exertion window [N·m] (same loads).
    pub mean_torque_nm: f64,
    /// Effort, eq 7 (synthesized reaches only).
    pub effort_eq7: Option<f64>,
    /// Effort, eq 8 (synthesized reaches only).
    pub effort_eq8: Option<f64>,
    /// Frames not solved.
    pub unsolved: usize,
    /// Largest |G| over the solved frames \[N\] (None when none is solved).
    pub peak_gh_n: Option<f64>,
    /// Peak nMFP per element over the solved frames (NaN when none is solved).
    pub peak_nmfp: Vec<f64>,
}

impl Measures {
    /// The measures of a solved result.
    pub fn of(s: &Solved) -> Self {
        let e = &s.evaluation;
        let m = &e.summary;
        let torque = if s.scenario.dynamic && !s.scenario.is_posture() {
            &m.dynamic
        } else {
            &m.static_
        };
        let peak_gh_n = e
            .frames
            .iter()
            .filter(|f| f.status.is_solved())
            .map(|f| f.gh_contact_n())
            .fold(None, |acc: Option<f64>, g| {
                Some(acc.map_or(g, |a| a.max(g)))
            });
        Self {
            peak_torque_nm: torque.max_nm,
            mean_torque_nm: torque.mean_nm,
            effort_eq7: m.effort_eq7,
            effort_eq8: m.effort_eq8,
            unsolved: m.infeasible_frames,
            peak_gh_n,
            peak_nmfp: m.peak_nmfp.clone(),
        }
    }

    /// The `n` elements with the highest peak nMFP (Appendix F numbers), highest first.
    pub fn top(&self, n: usize) -> Vec<usize> {
        let mut k: Vec<usize> = (0..N_ELEMENTS.min(self.peak_nmfp.len()))
            .filter(|&i| self.peak_nmfp[i].is_finite())
            .collect();
        k.sort_by(|&a, &b| self.peak_nmfp[b].total_cmp(&self.peak_nmfp[a]));
        k.into_iter().take(n).map(|i| i + 1).collect()
    }
}

/// One row of the table: (what, A, B, B − A), each cell text; a dash where a value is missing.
pub fn comparison_rows(a: &Measures, b: &Measures) -> Vec<[String; 4]> {
    let num = |v: Option<f64>, d: usize| match v {
        Some(x) if x.is_finite() => format!("{x:.d$}"),
        _ => "—".to_string(),
    };
    let diff = |x: Option<f64>, y: Option<f64>, d: usize| match (x, y) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() => {
            let pct = if x.abs() > 1e-9 {
                format!(" ({:+.0} %)", 100.0 * (y - x) / x.abs())
            } else {
                String::new()
            };
            format!("{:+.d$}{pct}", y - x)
        }
        _ => "—".to_string(),
    };
    let row = |what: &str, x: Option<f64>, y: Option<f64>, d: usize| {
        [what.to_string(), num(x, d), num(y, d), diff(x, y, d)]
    };
    let mut rows = vec![
        row(
            "peak shoulder torque [N·m]",
            Some(a.peak_torque_nm),
            Some(b.peak_torque_nm),
            1,
        ),
        row(
            "mean shoulder torque [N·m]",
            Some(a.mean_torque_nm),
            Some(b.mean_torque_nm),
            1,
        ),
        row("effort, eq 7 [Borg]", a.effort_eq7, b.effort_eq7, 2),
        row("effort, eq 8 [Borg]", a.effort_eq8, b.effort_eq8, 2),
        row("peak GH contact [N]", a.peak_gh_n, b.peak_gh_n, 0),
        row(
            "frames not solved",
            Some(a.unsolved as f64),
            Some(b.unsolved as f64),
            0,
        ),
    ];
    let mut muscles = a.top(TOP_MUSCLES);
    for k in b.top(TOP_MUSCLES) {
        if !muscles.contains(&k) {
            muscles.push(k);
        }
    }
    let pct = |m: &Measures, k: usize| m.peak_nmfp.get(k - 1).map(|v| v * 100.0);
    for k in muscles {
        rows.push(row(
            &format!("{k} {} [%]", ELEMENT_NAMES[k - 1]),
            pct(a, k),
            pct(b, k),
            1,
        ));
    }
    rows
}

impl ShoulderApp {
    /// The result the plots draw as their ghost, and its name: A when pinned, else the
    /// previous result.
    pub fn reference(&self) -> Option<(Solved, &'static str)> {
        match (&self.pinned, &self.previous) {
            (Some(a), _) => Some((a.clone(), "A")),
            (None, Some(p)) => Some((p.clone(), "previous")),
            _ => None,
        }
    }

    /// Pin the shown result as A (false when nothing is shown yet).
    pub fn pin_current(&mut self) -> bool {
        self.pinned = self.current.clone();
        self.pinned.is_some()
    }

    /// The comparison section: pin or unpin A; with A pinned, A against the shown result.
    pub(super) fn ui_compare(&mut self, ui: &mut egui::Ui) {
        ui.heading("Compare");
        ui.horizontal(|ui| {
            let label = if self.pinned.is_some() {
                "Pin this as A again"
            } else {
                "Pin this as A"
            };
            if ui
                .add_enabled(self.current.is_some(), egui::Button::new(label))
                .on_hover_text("keep this result as the reference: change anything, and what is shown is B against it")
                .clicked()
            {
                self.pin_current();
            }
            if self.pinned.is_some() && ui.button("Unpin A").clicked() {
                self.pinned = None;
            }
        });
        let (Some(a), Some(b)) = (&self.pinned, &self.current) else {
            ui.label("pin a result as A, then change a setting to compare");
            return;
        };
        let describe = |s: &Solved| {
            let sc = &s.scenario;
            let what = if sc.is_posture() {
                "posture".to_string()
            } else if let Some(f) = &sc.file {
                f.file_name()
                    .map_or("motion file".into(), |n| n.to_string_lossy().into_owned())
            } else {
                format!(
                    "reach {}°/{}°/{} %",
                    sc.target.azimuth_deg, sc.target.elevation_deg, sc.target.distance_pct
                )
            };
            format!(
                "{what}, {}, load {}, θ {:.2}",
                sc.subject.name, sc.load, sc.theta
            )
        };
        ui.add(egui::Label::new(format!("A: {}", describe(a))).wrap());
        ui.add(egui::Label::new(format!("B (shown): {}", describe(b))).wrap());
        let rows = comparison_rows(&Measures::of(a), &Measures::of(b));
        // The table scrolls sideways rather than widen the panel (muscle names are long).
        egui::ScrollArea::horizontal()
            .id_salt("compare table")
            .show(ui, |ui| {
                egui::Grid::new("compare")
                    .num_columns(4)
                    .striped(true)
                    .show(ui, |ui| {
                        for h in ["", "A", "B", "B − A"] {
                            ui.strong(h);
                        }
                        ui.end_row();
                        for r in rows {
                            for c in r {
                                ui.label(c);
                            }
                            ui.end_row();
                        }
                    });
            });
        ui.label("muscles: peak force, % of capacity");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn measures(peak: f64, eq7: Option<f64>, nmfp: &[(usize, f64)]) -> Measures {
        let mut peak_nmfp = vec![0.0; N_ELEMENTS];
        for &(k, v) in nmfp {
            peak_nmfp[k - 1] = v;
        }
        Measures {
            peak_torque_nm: peak,
            mean_torque_nm: peak / 2.0,
            effort_eq7: eq7,
            effort_eq8: None,
            unsolved: 0,
            peak_gh_n: Some(300.0),
            peak_nmfp,
        }
    }

    #[test]
    fn rows_give_both_values_and_the_signed_difference_with_dashes_for_missing_ones() {
        let a = measures(
            20.0,
            Some(3.0),
            &[(20, 0.30), (33, 0.25), (18, 0.2), (5, 0.1)],
        );
        let b = measures(15.0, None, &[(20, 0.20), (5, 0.40), (33, 0.1), (18, 0.05)]);
        let rows = comparison_rows(&a, &b);
        assert_eq!(
            rows[0],
            [
                "peak shoulder torque [N·m]".to_string(),
                "20.0".into(),
                "15.0".into(),
                "-5.0 (-25 %)".into()
            ]
        );
        // Effort missing for B: a dash, and no difference.
        assert_eq!(rows[2][1], "3.00");
        assert_eq!(rows[2][2], "—");
        assert_eq!(rows[2][3], "—");
        // The muscles: A's top three, then B's that A's do not have (element 5).
        let names: Vec<&str> = rows[6..].iter().map(|r| r[0].as_str()).collect();
        assert_eq!(names.len(), 4, "{names:?}");
        assert!(
            names[0].starts_with("20 ") && names[3].starts_with("5 "),
            "{names:?}"
        );
        assert_eq!(rows[9][1], "10.0");
        assert_eq!(rows[9][2], "40.0");
        assert_eq!(rows[9][3], "+30.0 (+300 %)");
        // Nothing here is a NaN.
        assert!(rows.iter().flatten().all(|c| !c.contains("NaN")));
    }

    #[test]
    fn unsolved_peaks_are_dashes() {
        let mut a = measures(20.0, None, &[]);
        a.peak_nmfp = vec![f64::NAN; N_ELEMENTS];
        a.peak_gh_n = None;
        let b = measures(20.0, None, &[(1, 0.5)]);
        let rows = comparison_rows(&a, &b);
        let gh = rows
            .iter()
            .find(|r| r[0].starts_with("peak GH"))
            .expect("row");
        assert_eq!((gh[1].as_str(), gh[3].as_str()), ("—", "—"));
        assert!(a.top(3).is_empty());
        let m = rows
            .iter()
            .find(|r| r[0].starts_with("1 "))
            .expect("B's top muscle");
        assert_eq!((m[1].as_str(), m[2].as_str()), ("—", "50.0"));
    }
}
