//! Why frames were not solved, in words a user can act on (issue 16: a failure is never a
//! value).
//!
//! In: a [`Trial`] and its [`Evaluation`]. Out: an [`UnsolvedReport`] (how many frames,
//! which, the equilibrium rows that could not be met most often, and what to change), or
//! `None` where every frame is solved.

use super::ranges::{LOAD_KG_RANGE, LOAD_PCT_RANGE, THETA_RANGE};
use crate::dynamics::Load;
use crate::pipeline::{Evaluation, Trial};

/// The frames of a trial that were not solved, and what to change.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct UnsolvedReport {
    /// Frames not solved.
    pub frames: usize,
    /// Frames in the trial.
    pub of: usize,
    /// Which (1-based, as ranges: `1–12, 40`).
    pub which: String,
    /// The equilibrium rows that could not be met, most frequent first, with their frame counts
    /// (at most five).
    pub rows: Vec<(String, usize)>,
    /// What to change.
    pub advice: String,
}

impl std::fmt::Display for UnsolvedReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} of {} frames not solved (frames {})",
            self.frames, self.of, self.which
        )?;
        if !self.rows.is_empty() {
            let rows: Vec<String> = self
                .rows
                .iter()
                .map(|(r, n)| format!("{r} ({n} frames)"))
                .collect();
            write!(f, "; rows that cannot be met: {}", rows.join(", "))?;
        }
        write!(f, ". {}", self.advice)
    }
}

/// Where the advice is read: it names the command line's options or the app's controls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {
    /// `--load`, `--theta`, …
    CommandLine,
    /// The app's sliders and lists.
    App,
}

/// The report on `eval`'s unsolved frames, its advice naming the command line's options;
/// `None` when every frame is solved.
pub fn explain_unsolved(trial: &Trial, eval: &Evaluation) -> Option<UnsolvedReport> {
    explain_unsolved_in(trial, eval, Surface::CommandLine)
}

/// As [`explain_unsolved`], the advice naming the options or controls of `surface`.
pub fn explain_unsolved_in(
    trial: &Trial,
    eval: &Evaluation,
    surface: Surface,
) -> Option<UnsolvedReport> {
    let unsolved: Vec<usize> = (0..eval.frames.len())
        .filter(|&i| !eval.frames[i].status.is_solved())
        .collect();
    if unsolved.is_empty() {
        return None;
    }
    let mut rows: Vec<(String, usize)> = Vec::new();
    for &i in &unsolved {
        for (name, _) in &eval.frames[i].infeasible_rows {
            match rows.iter_mut().find(|(n, _)| n == name) {
                Some((_, c)) => *c += 1,
                None => rows.push(((*name).to_string(), 1)),
            }
        }
    }
    rows.sort_by_key(|r| std::cmp::Reverse(r.1));
    rows.truncate(5);
    Some(UnsolvedReport {
        frames: unsolved.len(),
        of: eval.frames.len(),
        which: ranges(&unsolved),
        rows,
        advice: advice(trial, eval.summary.load_kg, surface),
    })
}

/// 0-based indices as 1-based ranges: `[0, 1, 2, 5]` → `1–3, 6`.
pub fn ranges(frames: &[usize]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut k = 0;
    while k < frames.len() {
        let start = frames[k];
        let mut end = start;
        while k + 1 < frames.len() && frames[k + 1] == end + 1 {
            k += 1;
            end = frames[k];
        }
        out.push(if end > start {
            format!("{}–{}", start + 1, end + 1)
        } else {
            format!("{}", start + 1)
        });
        k += 1;
    }
    out.join(", ")
}

/// What to change, from the scenario's settings that most likely cause it, naming the options
/// or controls of `surface`.
fn advice(s: &Trial, load_kg: f64, surface: Surface) -> String {
    let name = |cli: &'static str, app: &'static str| match surface {
        Surface::CommandLine => cli,
        Surface::App => app,
    };
    let mut causes: Vec<String> = Vec::new();
    let heavy = match s.load {
        Load::PercentOfStrength(p) => (p > LOAD_PCT_RANGE.max)
            .then(|| format!("the hand load of {p} % of strength ({load_kg:.1} kg)")),
        Load::Kg(kg) => (kg > LOAD_KG_RANGE.max).then(|| format!("the hand load of {kg} kg")),
    };
    if let Some(h) = heavy {
        causes.push(format!(
            "{h} needs more than the muscles can give: lower {} (the study goes to {} % of \
             strength)",
            name("--load", "the load"),
            LOAD_PCT_RANGE.max
        ));
    }
    if !s.hand_force.is_zero() {
        causes.push(format!(
            "the hand force of {} N ({}) may need more than the muscles can give: lower it",
            crate::math::eng(s.hand_force.magnitude_n()),
            match surface {
                Surface::CommandLine => format!("--hand-force {}", s.hand_force),
                Surface::App => "hand force".to_string(),
            }
        ));
    }
    let disabled = s.params.disabled.iter().filter(|d| **d).count();
    if disabled > 0 {
        causes.push(format!(
            "{disabled} of 38 elements are disabled ({}): enable some",
            name("--disable", "the muscle list's check boxes")
        ));
    }
    let scale = s
        .params
        .bound_scale
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    if scale < 1.0 {
        causes.push(format!(
            "the muscle bounds are scaled by {scale} ({}): raise it",
            name(
                "--bound-scale",
                "the bound scale of the settings (--bound-scale on the command line)"
            )
        ));
    }
    let theta = s.params.stability_multiplier;
    if theta < THETA_RANGE.min {
        causes.push(format!(
            "θ = {theta} narrows the stability cone below the study's {}–{} ({}): raise it",
            THETA_RANGE.min,
            THETA_RANGE.max,
            name("--theta", "the stability multiplier θ")
        ));
    }
    if causes.is_empty() {
        causes.push(match surface {
            Surface::CommandLine => "these frames need more than the muscles can give within \
                                     the stability cone: lower --load, or raise --bound-scale \
                                     or --theta"
                .to_string(),
            Surface::App => "these frames need more than the muscles can give within the \
                             stability cone: lower the load or raise the stability multiplier θ"
                .to_string(),
        });
    }
    let mut text = causes.join("; ");
    if let Some(first) = text.get(..1) {
        text = first.to_uppercase() + &text[1..];
    }
    text + "."
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_listed_as_ranges() {
        assert_eq!(ranges(&[0, 1, 2, 5, 7, 8]), "1–3, 6, 8–9");
        assert_eq!(ranges(&[4]), "5");
    }

    #[test]
    fn a_heavy_load_is_named_with_what_to_change() {
        let s = crate::scenario::Scenario {
            load: Load::PercentOfStrength(1000.0),
            ..Default::default()
        };
        let a = advice(&s.trial().expect("trial"), 65.9, Surface::CommandLine);
        assert!(
            a.contains("1000 % of strength") && a.contains("--load"),
            "{a}"
        );
        assert!(!a.contains("--hand-force"), "{a}");
    }

    #[test]
    fn a_hand_force_is_named_with_what_to_change() {
        let s = crate::scenario::Scenario {
            hand_force: crate::dynamics::HandForce::new(0.0, 0.0, -400.0),
            ..Default::default()
        };
        let a = advice(&s.trial().expect("trial"), 2.0, Surface::CommandLine);
        assert!(
            a.contains("hand force of 400") && a.contains("--hand-force 0,0,-400"),
            "{a}"
        );
    }
}
