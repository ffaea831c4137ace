//! Why frames were not solved, in words a user can act on (issue 16: a failure is never a
//! value).
//!
//! In: a [`Trial`] and its [`Evaluation`]. Out: an [`UnsolvedReport`] (how many frames,
//! which, the equilibrium rows that could not be met most often, and what to change), or
//! `None` where every frame is solved.

use super::ranges::{LOAD_KG_RANGE, LOAD_PCT_RANGE, THETA_RANGE};
use crate::dynamics::Load;
use crate::model::asset::ELEMENT_NAMES;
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

/// Where the advice is read: it names the options or controls that surface has, and only
/// those.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {
    /// A trial's command line (`run`, `evaluate`): `--load`, `--hand-force`, `--theta`,
    /// `--bound-scale`, `--disable`.
    CommandLine,
    /// The `pose` command: since the one argument grammar (issue 32) it takes every scenario
    /// flag, so its advice is the command line's, said of a posture.
    Pose,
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
    // Elements at their upper bound in the unsolved frames' least-residual answers (the
    // phase-1 point of the diagnosis, docs/model.md §5.5.5), with their frame counts.
    let mut at_bounds: Vec<(usize, usize)> = Vec::new();
    for &i in &unsolved {
        for (name, _) in &eval.frames[i].infeasible_rows {
            match rows.iter_mut().find(|(n, _)| n == name) {
                Some((_, c)) => *c += 1,
                None => rows.push(((*name).to_string(), 1)),
            }
        }
        for (k, v) in eval.frames[i].nmfp.iter().enumerate() {
            if *v >= AT_BOUND {
                match at_bounds.iter_mut().find(|(e, _)| *e == k) {
                    Some((_, c)) => *c += 1,
                    None => at_bounds.push((k, 1)),
                }
            }
        }
    }
    rows.sort_by_key(|r| std::cmp::Reverse(r.1));
    rows.truncate(5);
    at_bounds.sort_by_key(|r| (std::cmp::Reverse(r.1), r.0));
    let at_bounds: Vec<usize> = at_bounds.iter().map(|(k, _)| *k).collect();
    let row_names: Vec<&str> = rows.iter().map(|(r, _)| r.as_str()).collect();
    Some(UnsolvedReport {
        frames: unsolved.len(),
        of: eval.frames.len(),
        which: ranges(&unsolved),
        advice: advice(
            trial,
            eval.summary.load_kg,
            surface,
            &Limits {
                rows: &row_names,
                at_bounds: &at_bounds,
            },
        ),
        rows,
    })
}

/// nMFP at or above which an element counts as at its bound in the least-residual answer.
const AT_BOUND: f64 = 0.999;

/// What limits the unsolved frames: the rows that cannot be met and the elements (0-based)
/// at their bounds, most frequent first.
struct Limits<'a> {
    rows: &'a [&'a str],
    at_bounds: &'a [usize],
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

/// What to change, from the scenario's settings that most likely cause it, naming only the
/// options or controls of `surface` and only changes that can change the outcome: no "lower the
/// load" without a load, no "raise ϑ" at its maximum, no option the surface does not have.
/// When no setting the user can change would help, it says that the model cannot hold the
/// posture, and why: the rows and the muscles at their bounds.
fn advice(s: &Trial, load_kg: f64, surface: Surface, limits: &Limits<'_>) -> String {
    let name = |cli: &'static str, app: &'static str| match surface {
        Surface::CommandLine | Surface::Pose => cli,
        Surface::App => app,
    };
    let mut causes: Vec<String> = Vec::new();
    let heavy = match s.load {
        Load::PercentOfStrength(p) => (p > LOAD_PCT_RANGE.max)
            .then(|| format!("the hand load of {p} % of strength ({load_kg:.1} kg)")),
        Load::Kg(kg) => (kg > LOAD_KG_RANGE.max).then(|| format!("the hand load of {kg} kg")),
    };
    let has_load = match s.load {
        Load::PercentOfStrength(p) => p > 0.0,
        Load::Kg(kg) => kg > 0.0,
    };
    if let Some(h) = &heavy {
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
                Surface::CommandLine | Surface::Pose => format!("--hand-force {}", s.hand_force),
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
        // Nothing out of the ordinary: propose what this surface can change and what can
        // still widen the muscles' reach (a load to lower, ϑ below its maximum).
        let mut changes: Vec<String> = Vec::new();
        if has_load {
            changes.push(format!(
                "lower {} (now {load_kg:.1} kg)",
                name("--load", "the load")
            ));
        }
        if theta < THETA_RANGE.max {
            changes.push(format!(
                "raise {} (now {theta}, at most {})",
                name("--theta", "the stability multiplier θ"),
                THETA_RANGE.max
            ));
        }
        if !changes.is_empty() {
            causes.push(format!(
                "these frames need more than the muscles can give within the stability cone: {}",
                changes.join(", or ")
            ));
        } else {
            causes.push(cannot_hold(limits));
        }
    }
    let mut text = causes.join("; ");
    if let Some(first) = text.chars().next() {
        text = first.to_uppercase().collect::<String>() + &text[first.len_utf8()..];
    }
    text + "."
}

/// The sentence for frames that no setting the user can change would solve: no load, ϑ at its
/// maximum, every muscle enabled at full strength.
fn cannot_hold(limits: &Limits<'_>) -> String {
    let mut text = "the model cannot hold this posture: with no load, every element enabled at \
                    full strength and the widest stability cone (θ = 1), no set of muscle forces \
                    balances the arm"
        .to_string();
    if !limits.rows.is_empty() {
        text.push_str(&format!(" ({} cannot be met)", limits.rows.join(", ")));
    }
    if limits.at_bounds.is_empty() {
        text.push_str(
            "; no element is at its bound in the closest answer, so no muscle of the model \
             pulls the way these rows need (a limit of its geometry, docs/model.md §5.5.5)",
        );
    } else {
        let names: Vec<String> = limits
            .at_bounds
            .iter()
            .take(6)
            .map(|&k| format!("{} {}", k + 1, ELEMENT_NAMES[k]))
            .collect();
        let more = limits.at_bounds.len().saturating_sub(names.len());
        text.push_str(&format!(
            "; at their bounds in the closest answer: {}{}",
            names.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        ));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    const NO_LIMITS: Limits<'static> = Limits {
        rows: &[],
        at_bounds: &[],
    };

    fn posture_trial(load: Load, theta: f64) -> Trial {
        let mut t = Trial::static_posture(
            crate::model::subject::Subject::male_mean(),
            crate::model::geometry::Posture::from_degrees(90.0, 15.0, 0.0, 30.0, 0.0, 0.0)
                .expect("range"),
            load,
        );
        t.params.stability_multiplier = theta;
        t
    }

    #[test]
    fn no_load_and_theta_at_its_maximum_say_the_model_cannot_hold_it() {
        let limits = Limits {
            rows: &["arm torque z"],
            at_bounds: &[23],
        };
        let a = advice(
            &posture_trial(Load::Kg(0.0), 1.0),
            0.0,
            Surface::Pose,
            &limits,
        );
        assert!(a.contains("cannot hold this posture"), "{a}");
        assert!(
            a.contains("arm torque z") && a.contains("24 Infraspinatus"),
            "{a}"
        );
        for never in ["--load", "--theta", "--bound-scale", "--disable", "lower"] {
            assert!(!a.contains(never), "{never} in {a}");
        }
    }

    #[test]
    fn pose_advice_names_what_pose_takes() {
        // `pose` takes every scenario flag (one grammar), the muscle edits included.
        let mut t = posture_trial(Load::Kg(2.0), 0.7);
        t.params.bound_scale = vec![0.5; crate::model::asset::N_ELEMENTS];
        t.params.disabled[3] = true;
        // The edits that weakened the model are what to undo first, on `pose` as on `run`.
        let a = advice(&t, 2.0, Surface::Pose, &NO_LIMITS);
        assert!(
            a.contains("--bound-scale") && a.contains("--disable"),
            "{a}"
        );
        let b = advice(&t, 2.0, Surface::CommandLine, &NO_LIMITS);
        assert!(
            b.contains("--bound-scale") && b.contains("--disable"),
            "{b}"
        );
    }

    #[test]
    fn theta_at_its_maximum_is_not_proposed() {
        let a = advice(
            &posture_trial(Load::Kg(2.0), 1.0),
            2.0,
            Surface::Pose,
            &NO_LIMITS,
        );
        assert!(
            a.contains("lower --load (now 2.0 kg)") && !a.contains("--theta"),
            "{a}"
        );
    }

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
        let a = advice(
            &s.trial().expect("trial"),
            65.9,
            Surface::CommandLine,
            &NO_LIMITS,
        );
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
        let a = advice(
            &s.trial().expect("trial"),
            2.0,
            Surface::CommandLine,
            &NO_LIMITS,
        );
        assert!(
            a.contains("hand force of 400") && a.contains("--hand-force 0,0,-400"),
            "{a}"
        );
    }
}
