//! One scenario: everything a user sets that defines a trial, and its default, written once.
//!
//! In: what a user sets — on the command line (`shoulderlab run …`, converted by the binary's
//! `cli::args`), in the app's panel and its settings file (serde), or in a share link
//! ([`link`]). Out: the pipeline's [`Trial`] ([`Scenario::trial`]) or a ready [`Pipeline`]
//! ([`Scenario::pipeline`]), the `shoulderlab run` arguments that give the same trial
//! ([`Scenario::command_args`]), and typed validation errors ([`ScenarioError`]) that name the
//! field, the value and what to do.
//!
//! [`Scenario::default`] is the default scenario of the app and of `shoulderlab summary`: the
//! mean male of dissertation Table 2.1, a forward reach (azimuth 0°, elevation 35°, 85 % of
//! maximum reach), a load of 25 % of strength, no hand force, ϑ = 1.0, the cubic-stress objective, dynamic
//! loads, the α_c decision form of the rhythm and the fast solver.
//!
//! A scenario is a trial (the synthesized reach, or a motion file when one is open) or, in
//! posture mode ([`Mode::Posture`], [`posture`]), one posture held still against the static
//! loads (docs/model.md §3.4, D56). The mode changes only what [`Scenario::trial`] evaluates:
//! the subject, the load, the hand force and the model settings are shared, and the target,
//! the file and the angles are all kept, so that switching back returns to what was there.
//!
//! The ranges of the app's sliders and of the share link are [`FieldRange`] constants here, so
//! that a link gives only what the panel can show.

pub mod file;
pub mod link;
pub mod posture;
pub mod ranges;
pub mod unsolved;

use crate::analysis::exertion::{TimeWindow, WindowError};
use std::path::PathBuf;

pub use crate::dynamics::{HandForce, HandForceError, Load, LoadError};
use crate::equilibrium::{ObjectiveKind, ParameterError, SystemParameters};
use crate::model::asset::N_ELEMENTS;
use crate::model::rhythm::AlphaCForm;
use crate::model::subject::{Subject, SubjectError};
use crate::motion::reach::{ReachTiming, Target};
use crate::motion::DEFAULT_MAX_GAP_FRAMES;
use crate::pipeline::{MotionSource, Pipeline, PipelineError, Trial};
use crate::solve::{SolveOptions, SolverKind};
pub use posture::{AngleError, Mode, PostureAngles, DEFAULT_POSTURE};
pub use ranges::*;
pub use unsolved::{explain_unsolved, explain_unsolved_in, Surface, UnsolvedReport};

/// How a motion file is read (every command that reads motion shares these); the `[motion]`
/// table of a scenario file ([`file`](mod@file)), so a new option here is a new key there.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MotionOptions {
    /// Marker-name overrides (TOML, `[landmarks] IJ = "CLAV"`), if any.
    pub landmarks: Option<PathBuf>,
    /// Longest gap filled by linear interpolation \[frames\].
    pub max_gap_frames: usize,
    /// Low-pass cut-off \[Hz\] for the landmarks before differentiation (docs/model.md §2.4);
    /// `None`: use them as given (already filtered); `"none"` in a file.
    #[serde(with = "cutoff_serde")]
    pub cutoff_hz: Option<f64>,
    /// The file's axis convention (`--axes`, [`crate::motion::axes`]); `None`: read it from the
    /// thorax markers, else `zup`. In a document its `--axes` text (`"isb"`, `"up=+y"`).
    #[serde(with = "axes_serde")]
    pub axes: Option<crate::motion::Axes>,
}

/// The axis convention in a document: its `--axes` text, or absent; in a binary form as it is.
mod axes_serde {
    use crate::motion::Axes;
    use serde::{Deserialize, Serialize};

    pub fn serialize<S: serde::Serializer>(a: &Option<Axes>, s: S) -> Result<S::Ok, S::Error> {
        if !s.is_human_readable() {
            return a.serialize(s);
        }
        match a {
            Some(a) => s.serialize_some(&a.to_string()),
            None => s.serialize_none(),
        }
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Axes>, D::Error> {
        if !d.is_human_readable() {
            return Option::<Axes>::deserialize(d);
        }
        match Option::<String>::deserialize(d)? {
            None => Ok(None),
            Some(t) => Axes::parse(&t).map(Some).map_err(serde::de::Error::custom),
        }
    }
}

/// The cut-off in a document: a number, or `"none"` (TOML has no null); in a binary form
/// (the browser worker's postcard) an option as it is.
mod cutoff_serde {
    use serde::{Deserialize, Serialize};

    #[derive(Serialize, Deserialize)]
    #[serde(untagged)]
    enum Text {
        Hz(f64),
        Word(String),
        /// `null`: settings written before the document.
        Null(()),
    }

    pub fn serialize<S: serde::Serializer>(c: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        if !s.is_human_readable() {
            return c.serialize(s);
        }
        match c {
            Some(hz) => s.serialize_f64(*hz),
            None => s.serialize_str("none"),
        }
    }

    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        if !d.is_human_readable() {
            return Option::<f64>::deserialize(d);
        }
        match Text::deserialize(d)? {
            Text::Hz(hz) => Ok(Some(hz)),
            Text::Null(()) => Ok(None),
            Text::Word(w) if w.trim().eq_ignore_ascii_case("none") => Ok(None),
            Text::Word(w) => Err(serde::de::Error::custom(format!(
                "cutoff_hz = {w:?}: give a frequency in Hz above 0 (e.g. 6), or \"none\""
            ))),
        }
    }
}

impl Default for MotionOptions {
    fn default() -> Self {
        Self {
            landmarks: None,
            max_gap_frames: DEFAULT_MAX_GAP_FRAMES,
            cutoff_hz: Some(crate::motion::filter::DEFAULT_CUTOFF_HZ),
            axes: None,
        }
    }
}

/// Everything a user sets that defines a trial (module docs). Fields missing from a settings
/// file take their defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Scenario {
    /// Subject (a preset, possibly edited).
    pub subject: Subject,
    /// Target of the synthesized reach (docs/model.md §2.2); kept while a motion file is open, so
    /// that closing the file returns to it.
    pub target: Target,
    /// A motion file (TRC, C3D, CSV) instead of the synthesized reach.
    pub file: Option<PathBuf>,
    /// Trial or posture mode (module docs); a settings file without it is a trial.
    pub mode: Mode,
    /// The posture of posture mode; kept in trial mode, so that switching returns to it.
    pub posture: PostureAngles,
    /// How the motion file is read.
    pub motion_options: MotionOptions,
    /// Hand load.
    pub load: Load,
    /// External force on the hand at the grip \[N\], lab frame, applied by the environment to
    /// the hand (docs/model.md §3.4, D54); zero (the default) for none.
    pub hand_force: HandForce,
    /// Stability multiplier ϑ (docs/model.md §5.4).
    pub theta: f64,
    /// Objective (docs/model.md §5.5).
    pub objective: ObjectiveKind,
    /// Disabled elements, by Appendix F number − 1 (length 38).
    pub disabled: Vec<bool>,
    /// Every muscle bound scaled by this factor (docs/model.md §5.3).
    pub bound_scale: f64,
    /// Solve against the dynamic loads (false: the static ones).
    pub dynamic: bool,
    /// Clavicle α_c form of the rhythm (docs/model.md §4.3).
    pub alpha_c: AlphaCForm,
    /// Muscle force solver.
    pub solver: SolverKind,
    /// The exertion window \[s\] the per-trial summaries run over (`--window START:END`);
    /// `None`: lift-off to return for the synthesized reach, the whole file for a motion file
    /// ([`crate::analysis::exertion`]).
    pub window: Option<TimeWindow>,
}

/// The default scenario's target: forward (azimuth 0°), 35° up, 85 % of maximum reach.
pub const DEFAULT_TARGET: Target = Target {
    azimuth_deg: 0.0,
    elevation_deg: 35.0,
    distance_pct: 85.0,
};

impl Default for Scenario {
    /// The default scenario (module docs).
    fn default() -> Self {
        Self {
            subject: Subject::male_mean(),
            target: DEFAULT_TARGET,
            file: None,
            mode: Mode::Trial,
            posture: DEFAULT_POSTURE,
            motion_options: MotionOptions::default(),
            load: Load::PercentOfStrength(25.0),
            hand_force: HandForce::ZERO,
            theta: 1.0,
            objective: ObjectiveKind::Cubic,
            disabled: vec![false; N_ELEMENTS],
            bound_scale: 1.0,
            dynamic: true,
            alpha_c: AlphaCForm::Decision,
            solver: SolverKind::Fast,
            window: None,
        }
    }
}

/// A scenario the model cannot use: the field, the value and what to do.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The subject.
    #[error(transparent)]
    Subject(#[from] SubjectError),
    /// The exertion window.
    #[error(transparent)]
    Window(#[from] WindowError),
    /// The hand load.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The hand force.
    #[error(transparent)]
    HandForce(#[from] HandForceError),
    /// A muscle model parameter (ϑ, bounds).
    #[error(transparent)]
    Parameter(#[from] ParameterError),
    /// A posture angle (posture mode) outside its range.
    #[error(transparent)]
    Posture(#[from] AngleError),
    /// A number outside what the field takes.
    #[error("{field} = {value}: {message}")]
    Field {
        /// Field.
        field: &'static str,
        /// Value.
        value: f64,
        /// What to do.
        message: &'static str,
    },
    /// An element number outside 1–38.
    #[error("element {number}: elements are numbered 1–38 (Appendix F)")]
    Element {
        /// The number given.
        number: usize,
    },
    /// A name that is not one of the choices.
    #[error("{field} {text:?}: use {choices}")]
    Name {
        /// Field.
        field: &'static str,
        /// What was given.
        text: String,
        /// The names it takes.
        choices: &'static str,
    },
}

impl Scenario {
    /// Refuse what the model cannot use (module docs): the subject's ranges, a negative or
    /// non-finite load, a non-finite hand force, a non-finite target, ϑ outside (0, 1], a bound
    /// scale that is not a positive number, a disabled list that is not one entry per element;
    /// in posture mode, an angle outside its range.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.subject.validate()?;
        self.load.validate()?;
        self.hand_force.validate()?;
        let t = &self.target;
        for (field, v) in [
            ("target azimuth [deg]", t.azimuth_deg),
            ("target elevation [deg]", t.elevation_deg),
            ("target distance [% of reach]", t.distance_pct),
        ] {
            if !v.is_finite() {
                return Err(ScenarioError::Field {
                    field,
                    value: v,
                    message: "must be a finite number",
                });
            }
        }
        if let Some(w) = self.window {
            TimeWindow::new(w.start_s, w.end_s)?;
        }
        if self.mode == Mode::Posture {
            self.posture.validate()?;
        }
        self.params()?;
        Ok(())
    }

    /// The muscle model parameters (docs/model.md §5.3–§5.5) for this subject and these edits.
    pub fn params(&self) -> Result<SystemParameters, ScenarioError> {
        let mut p = SystemParameters::for_strength(self.subject.strength_nm);
        p.stability_multiplier = self.theta;
        p.objective = self.objective;
        p.disabled = self.disabled.clone();
        p.bound_scale = vec![self.bound_scale; N_ELEMENTS];
        p.validate()?;
        Ok(p)
    }

    /// Disable the elements with these Appendix F numbers (1–38), in addition to those
    /// already disabled.
    pub fn disable_elements(&mut self, numbers: &[usize]) -> Result<(), ScenarioError> {
        for &n in numbers {
            if !(1..=N_ELEMENTS).contains(&n) {
                return Err(ScenarioError::Element { number: n });
            }
        }
        self.disabled.resize(N_ELEMENTS, false);
        for &n in numbers {
            self.disabled[n - 1] = true;
        }
        Ok(())
    }

    /// The Appendix F numbers of the disabled elements.
    pub fn disabled_numbers(&self) -> Vec<usize> {
        (0..self.disabled.len())
            .filter(|&i| self.disabled[i])
            .map(|i| i + 1)
            .collect()
    }

    /// Where the motion comes from: in posture mode the posture, else the file or the reach.
    pub fn motion_source(&self) -> MotionSource {
        if self.mode == Mode::Posture {
            return MotionSource::Posture(self.posture.posture());
        }
        match &self.file {
            Some(path) => MotionSource::File {
                path: path.clone(),
                landmarks: self.motion_options.landmarks.clone(),
                max_gap_frames: self.motion_options.max_gap_frames,
                axes: self.motion_options.axes,
            },
            None => MotionSource::Reach {
                target: self.target,
                timing: ReachTiming::default(),
            },
        }
    }

    /// Whether this is posture mode.
    pub fn is_posture(&self) -> bool {
        self.mode == Mode::Posture
    }

    /// The trial it defines, validated. In posture mode a static posture (one posture held
    /// over [`crate::pipeline::STATIC_POSTURE_FRAMES`] frames, static loads, no exertion
    /// window: the pipeline's [`Trial::static_posture`] with this scenario's settings).
    pub fn trial(&self) -> Result<Trial, ScenarioError> {
        self.validate()?;
        let posture = self.is_posture();
        Ok(Trial {
            subject: self.subject.clone(),
            source: self.motion_source(),
            load: self.load,
            hand_force: self.hand_force,
            params: self.params()?,
            alpha_c: self.alpha_c,
            dynamic: self.dynamic && !posture,
            window: if posture { None } else { self.window },
            cutoff_hz: self.motion_options.cutoff_hz,
        })
    }

    /// Solver options: the defaults with this scenario's solver.
    pub fn solve_options(&self) -> SolveOptions {
        SolveOptions {
            solver: self.solver,
            ..SolveOptions::default()
        }
    }

    /// A pipeline for this scenario (its trial and solver), nothing evaluated yet.
    pub fn pipeline(&self) -> Result<Pipeline, ScenarioPipelineError> {
        let mut p = Pipeline::new(self.trial()?)?;
        p.solve_options = self.solve_options();
        Ok(p)
    }

    /// The command that repeats this scenario and its arguments: `run` for a trial, `pose` for
    /// a posture, then every setting that defines what is evaluated, written out whatever the
    /// defaults are (the line never depends on them): the motion file or the target, the
    /// subject (a preset's name and the measures that differ from it, or a name of the user's
    /// with all four), `--load`, `--hand-force`, `--theta`, `--objective`, `--disable`,
    /// `--bound-scale`, `--loads`, `--alpha-c`, `--solver`, the motion options for a file, the
    /// window when set and, in posture mode, the eight angles. What the mode keeps but does not
    /// use (the target of a posture, the angles of a trial, a file's options for the reach) is
    /// written where it differs from [`Scenario::default`]. The command line parses these back
    /// to this scenario exactly (a test in the binary's `cli::args`).
    pub fn command_args(&self) -> (&'static str, Vec<String>) {
        let d = Scenario::default();
        let mut a: Vec<String> = Vec::new();
        // `--key=value` where the value starts with a minus sign, else `--key value`.
        let flag = |a: &mut Vec<String>, k: &str, v: String| {
            if v.starts_with('-') {
                a.push(format!("{k}={v}"));
            } else {
                a.push(k.to_string());
                a.push(v);
            }
        };
        let posture = self.is_posture();
        if let Some(f) = &self.file {
            a.push(f.display().to_string());
        }
        let target_used = !posture && self.file.is_none();
        for (k, v, dv) in [
            ("--azimuth", self.target.azimuth_deg, d.target.azimuth_deg),
            (
                "--elevation",
                self.target.elevation_deg,
                d.target.elevation_deg,
            ),
            (
                "--distance",
                self.target.distance_pct,
                d.target.distance_pct,
            ),
        ] {
            if target_used || v != dv {
                flag(&mut a, k, v.to_string());
            }
        }
        flag(&mut a, "--subject", self.subject.name.clone());
        let preset = Subject::preset(&self.subject.name);
        let sex = |s: &Subject| match s.sex {
            crate::model::subject::Sex::Male => "male",
            crate::model::subject::Sex::Female => "female",
        };
        if preset.as_ref().is_none_or(|p| p.sex != self.subject.sex) {
            flag(&mut a, "--sex", sex(&self.subject).into());
        }
        for (k, f) in [
            (
                "--stature",
                (|s: &Subject| s.stature_m) as fn(&Subject) -> f64,
            ),
            ("--mass", |s: &Subject| s.mass_kg),
            ("--strength", |s: &Subject| s.strength_nm),
        ] {
            if preset.as_ref().is_none_or(|p| f(p) != f(&self.subject)) {
                flag(&mut a, k, f(&self.subject).to_string());
            }
        }
        flag(&mut a, "--load", self.load.to_string());
        flag(&mut a, "--hand-force", self.hand_force.to_string());
        flag(&mut a, "--theta", self.theta.to_string());
        flag(&mut a, "--objective", objective_name(self.objective).into());
        let disabled: Vec<String> = self
            .disabled_numbers()
            .iter()
            .map(|n| n.to_string())
            .collect();
        let disabled = if disabled.is_empty() {
            "none".to_string()
        } else {
            disabled.join(",")
        };
        flag(&mut a, "--disable", disabled);
        flag(&mut a, "--bound-scale", self.bound_scale.to_string());
        flag(
            &mut a,
            "--loads",
            if self.dynamic { "dynamic" } else { "static" }.into(),
        );
        flag(&mut a, "--alpha-c", alpha_c_name(self.alpha_c).into());
        flag(&mut a, "--solver", self.solver.name().into());
        let m = &self.motion_options;
        let file_used = self.file.is_some();
        if let Some(l) = &m.landmarks {
            flag(&mut a, "--landmarks", l.display().to_string());
        }
        if file_used || m.max_gap_frames != d.motion_options.max_gap_frames {
            flag(&mut a, "--max-gap", m.max_gap_frames.to_string());
        }
        if file_used || m.cutoff_hz != d.motion_options.cutoff_hz {
            let c = m
                .cutoff_hz
                .map_or_else(|| "none".to_string(), |c| c.to_string());
            flag(&mut a, "--cutoff", c);
        }
        if let Some(axes) = m.axes {
            flag(&mut a, "--axes", axes.to_string());
        }
        if let Some(w) = self.window {
            flag(&mut a, "--window", w.to_string());
        }
        let keys = [
            "--plane",
            "--arm-elevation",
            "--rotation",
            "--elbow",
            "--forearm",
            "--torso",
            "--lean-azimuth",
            "--twist",
        ];
        for ((k, v), dv) in keys
            .iter()
            .zip(self.posture.values())
            .zip(d.posture.values())
        {
            if posture || v != dv {
                flag(&mut a, k, v.to_string());
            }
        }
        (if posture { "pose" } else { "run" }, a)
    }

    /// The command line that repeats this scenario, [`Scenario::command_args`] after
    /// `shoulderlab`, each argument quoted for a POSIX shell where it needs it.
    pub fn command_line(&self) -> String {
        let (command, args) = self.command_args();
        let mut line = format!("shoulderlab {command}");
        for a in args {
            line.push(' ');
            line.push_str(&shell_quote(&a));
        }
        line
    }
}

/// `text` as one word of a POSIX shell: as it is when it has only safe characters, else in
/// single quotes (a single quote inside written `'\''`).
pub fn shell_quote(text: &str) -> String {
    let safe = !text.is_empty()
        && text
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.,:/=%+@".contains(c));
    if safe {
        text.to_string()
    } else {
        format!("'{}'", text.replace('\'', "'\\''"))
    }
}

/// [`Scenario::pipeline`] failed: the scenario, or the pipeline (the model asset).
#[derive(Debug, thiserror::Error)]
pub enum ScenarioPipelineError {
    /// The scenario.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// The pipeline.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
}

/// The objective names a user types: `cubic`, `squared-stress`, `squared-force`.
pub const OBJECTIVE_NAMES: &str = "cubic, squared-stress or squared-force";

/// The name of an objective as a user types it.
pub fn objective_name(o: ObjectiveKind) -> &'static str {
    match o {
        ObjectiveKind::Cubic => "cubic",
        ObjectiveKind::SquaredStress => "squared-stress",
        ObjectiveKind::SquaredForce => "squared-force",
    }
}

/// The name of an α_c form as a user types it.
pub fn alpha_c_name(a: AlphaCForm) -> &'static str {
    match a {
        AlphaCForm::Decision => "decision",
        AlphaCForm::Literal => "literal",
    }
}

/// Parse an objective name ([`OBJECTIVE_NAMES`]).
pub fn parse_objective(text: &str) -> Result<ObjectiveKind, ScenarioError> {
    match text {
        "cubic" => Ok(ObjectiveKind::Cubic),
        "squared-stress" => Ok(ObjectiveKind::SquaredStress),
        "squared-force" => Ok(ObjectiveKind::SquaredForce),
        _ => Err(ScenarioError::Name {
            field: "objective",
            text: text.to_string(),
            choices: OBJECTIVE_NAMES,
        }),
    }
}

/// Parse a solver name (`fast` or `clarabel`).
pub fn parse_solver(text: &str) -> Result<SolverKind, ScenarioError> {
    match text {
        "fast" => Ok(SolverKind::Fast),
        "clarabel" => Ok(SolverKind::Clarabel),
        _ => Err(ScenarioError::Name {
            field: "solver",
            text: text.to_string(),
            choices: "fast or clarabel",
        }),
    }
}

/// Parse an α_c form name (`decision` or `literal`).
pub fn parse_alpha_c(text: &str) -> Result<AlphaCForm, ScenarioError> {
    match text {
        "decision" => Ok(AlphaCForm::Decision),
        "literal" => Ok(AlphaCForm::Literal),
        _ => Err(ScenarioError::Name {
            field: "alpha-c",
            text: text.to_string(),
            choices: "decision or literal",
        }),
    }
}

/// A subject preset by name, validated; the error lists the presets.
pub fn subject_preset(name: &str) -> Result<Subject, SubjectPresetError> {
    let s = Subject::preset(name).ok_or_else(|| SubjectPresetError::Unknown {
        name: name.to_string(),
    })?;
    s.validate()?;
    Ok(s)
}

/// [`subject_preset`] failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SubjectPresetError {
    /// No preset of that name.
    #[error("unknown subject {name:?}; presets: {}", Subject::PRESETS.join(", "))]
    Unknown {
        /// The name given.
        name: String,
    },
    /// The preset is out of range (a bug in the presets).
    #[error(transparent)]
    Invalid(#[from] SubjectError),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scenario_is_valid_and_its_trial_is_the_forward_reach() {
        let s = Scenario::default();
        let t = s.trial().expect("valid");
        assert_eq!(t.load, Load::PercentOfStrength(25.0));
        assert!(t.hand_force.is_zero());
        assert!(matches!(t.source, MotionSource::Reach { target, .. } if target == DEFAULT_TARGET));
        assert_eq!(t.params.stability_multiplier, 1.0);
    }

    #[test]
    fn a_settings_file_round_trips_and_missing_fields_take_defaults() {
        let mut s = Scenario {
            theta: 0.55,
            load: Load::Kg(2.5),
            hand_force: HandForce::new(0.0, -20.0, 4.5),
            ..Scenario::default()
        };
        s.disable_elements(&[24, 25]).expect("valid");
        let json = serde_json::to_string(&s).expect("serialises");
        let back: Scenario = serde_json::from_str(&json).expect("reads");
        assert_eq!(back, s);
        let partial: Scenario = serde_json::from_str(r#"{"theta": 0.7}"#).expect("reads");
        assert_eq!(
            partial,
            Scenario {
                theta: 0.7,
                ..Scenario::default()
            }
        );
    }

    #[test]
    fn posture_mode_is_a_static_posture_with_the_scenarios_settings() {
        let trial = Scenario {
            load: Load::Kg(2.0),
            hand_force: HandForce::new(0.0, -20.0, 0.0),
            theta: 0.6,
            window: Some(TimeWindow::new(1.0, 2.0).expect("window")),
            ..Scenario::default()
        };
        let posed = Scenario {
            mode: Mode::Posture,
            ..trial.clone()
        };
        let t = posed.trial().expect("valid");
        assert_eq!(t.source, MotionSource::Posture(DEFAULT_POSTURE.posture()));
        assert!(!t.dynamic, "a posture is held against the static loads");
        assert_eq!(t.window, None, "one frame has no exertion window");
        let r = trial.trial().expect("valid");
        assert_eq!(
            (t.subject, t.load, t.hand_force, t.params, t.alpha_c),
            (r.subject, r.load, r.hand_force, r.params, r.alpha_c),
            "the mode changes only the motion"
        );
        assert!(r.dynamic && r.window.is_some());
        assert_eq!(posed.command_args().0, "pose", "`pose` holds a posture");
    }

    #[test]
    fn switching_modes_keeps_the_target_the_file_and_the_angles() {
        let mut s = Scenario {
            file: Some("trial.trc".into()),
            ..Scenario::default()
        };
        s.target.azimuth_deg = 60.0;
        s.posture.elbow_deg = 80.0;
        let mut p = s.clone();
        p.mode = Mode::Posture;
        assert!(matches!(p.motion_source(), MotionSource::Posture(_)));
        let mut back = p.clone();
        back.mode = Mode::Trial;
        assert_eq!(back, s);
        assert!(matches!(back.motion_source(), MotionSource::File { .. }));
        back.file = None;
        assert!(matches!(
            back.motion_source(),
            MotionSource::Reach { target, .. } if target.azimuth_deg == 60.0
        ));
        assert_eq!(p.posture.elbow_deg, 80.0);
    }

    #[test]
    fn a_posture_is_repeated_by_pose_with_every_angle() {
        let mut s = Scenario {
            mode: Mode::Posture,
            hand_force: HandForce::new(0.0, -20.0, 0.0),
            ..Scenario::default()
        };
        s.posture.torso_deg = -10.0;
        s.posture.lean_azimuth_deg = 30.0;
        assert_eq!(
            s.command_line().as_str(),
            "shoulderlab pose --subject male-mean --load 25% --hand-force 0,-20,0 --theta 1 \
             --objective cubic --disable none --bound-scale 1 --loads dynamic --alpha-c decision \
             --solver fast --plane 90 --arm-elevation 60 --rotation 0 --elbow 30 --forearm 0 \
             --torso=-10 --lean-azimuth 30 --twist 0"
        );
        assert!(Scenario::default()
            .command_line()
            .starts_with("shoulderlab run --azimuth 0 --elevation 35 --distance 85"));
    }

    #[test]
    fn a_posture_out_of_range_is_refused_only_in_posture_mode() {
        let mut s = Scenario::default();
        s.posture.torso_deg = 60.0;
        assert!(s.validate().is_ok(), "trial mode does not use the angles");
        s.mode = Mode::Posture;
        let e = s.validate().expect_err("refused");
        assert!(
            matches!(e, ScenarioError::Posture(AngleError { field: "torso lean", value, .. }) if value == 60.0),
            "{e}"
        );
        assert!(e.to_string().contains("-30 to 45 °"), "{e}");
    }

    #[test]
    fn old_settings_read_as_trial_mode_and_a_posture_round_trips() {
        let old: Scenario =
            serde_json::from_str(r#"{"theta": 0.8, "target": {"azimuth_deg": 10.0, "elevation_deg": 0.0, "distance_pct": 70.0}}"#)
                .expect("reads");
        assert_eq!(old.mode, Mode::Trial);
        assert_eq!(old.posture, DEFAULT_POSTURE);
        let mut s = Scenario {
            mode: Mode::Posture,
            ..Scenario::default()
        };
        s.posture.plane_deg = 30.5;
        s.posture.lean_azimuth_deg = -20.0;
        let json = serde_json::to_string(&s).expect("serialises");
        assert!(json.contains(r#""mode":"posture""#), "{json}");
        assert_eq!(serde_json::from_str::<Scenario>(&json).expect("reads"), s);
    }

    #[test]
    fn bad_fields_are_named() {
        let bad = |s: Scenario| s.validate().expect_err("refused").to_string();
        assert!(bad(Scenario {
            theta: 1.5,
            ..Scenario::default()
        })
        .contains("stability_multiplier"));
        assert!(bad(Scenario {
            load: Load::Kg(f64::NAN),
            ..Scenario::default()
        })
        .contains("non-negative"));
        assert!(bad(Scenario {
            hand_force: HandForce::new(0.0, f64::INFINITY, 0.0),
            ..Scenario::default()
        })
        .contains("finite number of newtons"));
        assert!(bad(Scenario {
            bound_scale: 0.0,
            ..Scenario::default()
        })
        .contains("bound_scale"));
        let mut s = Scenario::default();
        assert_eq!(
            s.disable_elements(&[39]),
            Err(ScenarioError::Element { number: 39 })
        );
        assert!(parse_objective("quartic")
            .expect_err("refused")
            .to_string()
            .contains("cubic, squared-stress or squared-force"));
        assert!(subject_preset("giant")
            .expect_err("refused")
            .to_string()
            .contains("male-mean"));
    }

    #[test]
    fn run_arguments_say_every_setting_and_quote_what_a_shell_would_split() {
        let s = Scenario::default();
        assert_eq!(
            s.command_args().1.join(" "),
            "--azimuth 0 --elevation 35 --distance 85 --subject male-mean --load 25% \
             --hand-force 0,0,0 --theta 1 --objective cubic --disable none --bound-scale 1 \
             --loads dynamic --alpha-c decision --solver fast"
        );
        let mut f = Scenario {
            file: Some("lab/trial one.trc".into()),
            objective: ObjectiveKind::SquaredForce,
            hand_force: HandForce::new(-20.0, 0.0, 0.5),
            dynamic: false,
            ..Scenario::default()
        };
        f.disable_elements(&[3, 7]).expect("valid");
        f.subject.mass_kg = 84.6;
        assert_eq!(
            f.command_line(),
            "shoulderlab run 'lab/trial one.trc' --subject male-mean --mass 84.6 --load 25% \
             --hand-force=-20,0,0.5 --theta 1 --objective squared-force --disable 3,7 \
             --bound-scale 1 --loads static --alpha-c decision --solver fast --max-gap 10 \
             --cutoff 6"
        );
        assert_eq!(shell_quote("it's"), "'it'\\''s'");
    }
}
