//! The one argument grammar of the scenario (issue 32): the flags every command that builds a
//! scenario shares, and their conversion to a [`Scenario`]. The command line is one of the
//! ways a scenario is written (`shoulderlab::scenario`); the others are the scenario file
//! (`--scenario FILE`, `shoulderlab::scenario::file`), the app and the share link.
//!
//! Every flag is optional and has no clap default: the flags given are applied over the
//! scenario file, or over [`Scenario::default`], the one place the defaults live. `--help`
//! shows those defaults, computed from it at start-up ([`with_scenario_defaults`]).
//! [`Scenario::command_args`] writes a scenario back as these flags; a test here parses them
//! back to the same scenario.
//!
//! The groups: [`ScenarioArgs`] (the scenario file, the subject and its measures, the load,
//! the hand force, the model settings, the motion options, `--allow-implausible`) on every
//! command; [`SourceArgs`] (a motion file or the reach target) where a trial is defined;
//! [`PostureArgs`] (posture mode's angles) where a posture is.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use shoulderlab::analysis::exertion::TimeWindow;
use shoulderlab::model::subject::{Sex, Subject};
use shoulderlab::pipeline::{MotionSource, Pipeline};
use shoulderlab::scenario::file::{self as scenario_file, Format, ScenarioDocument};
use shoulderlab::scenario::{
    alpha_c_name, implausible_rate, implausible_settings, objective_name, parse_alpha_c,
    parse_objective, parse_solver, HandForce, Load, Mode, Scenario,
};
use shoulderlab::solve::SolverKind;

/// How a motion file is read (every command that reads one).
#[derive(Args, Clone, Debug, Default)]
pub struct MotionArgs {
    /// Marker-name overrides (TOML, `[landmarks] IJ = "CLAV"`).
    #[arg(long)]
    pub landmarks: Option<PathBuf>,
    /// Longest gap filled by linear interpolation [frames].
    #[arg(long)]
    pub max_gap: Option<usize>,
    /// The file's axis convention: zup (+Z up, +Y forward; ShoulderLab's), isb or opensim
    /// (+Y up, +X forward, +Z right), vicon/qualisys/c3d/visual3d (+Z up), motive/optitrack/yup
    /// (+Y up; forward from the thorax markers), or up=±x|y|z,forward=±x|y|z. Default: read
    /// from the thorax markers (C7 above T8, IJ above PX), else zup (docs/lab-files.md).
    #[arg(long, value_parser = shoulderlab::motion::Axes::parse)]
    pub axes: Option<shoulderlab::motion::Axes>,
    /// Low-pass cut-off [Hz] of the zero-phase filter applied to the landmarks before they are
    /// differentiated (docs/model.md §2.4), below half the sample rate; `none` for landmarks
    /// that are already filtered.
    #[arg(long, value_parser = parse_cutoff, allow_negative_numbers = true)]
    pub cutoff: Option<Cutoff>,
    /// Exertion window START:END [s] for the per-trial torque summaries and effort (unset:
    /// lift-off to return for a synthesized reach, the whole file for a motion file).
    #[arg(long)]
    pub window: Option<TimeWindow>,
}

impl MotionArgs {
    /// Apply the options given to `s`.
    pub fn apply(&self, s: &mut Scenario) {
        let m = &mut s.motion_options;
        if let Some(l) = &self.landmarks {
            m.landmarks = Some(l.clone());
        }
        if let Some(g) = self.max_gap {
            m.max_gap_frames = g;
        }
        if let Some(c) = self.cutoff {
            m.cutoff_hz = c.0;
        }
        if let Some(a) = self.axes {
            m.axes = Some(a);
        }
        if let Some(w) = self.window {
            s.window = Some(w);
        }
    }
}

/// `--cutoff`: a frequency [Hz] or `none`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cutoff(pub Option<f64>);

impl std::fmt::Display for Cutoff {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(hz) => write!(f, "{hz}"),
            None => f.write_str("none"),
        }
    }
}

fn parse_cutoff(s: &str) -> Result<Cutoff, String> {
    if s.trim().eq_ignore_ascii_case("none") {
        return Ok(Cutoff(None));
    }
    match s.trim().parse::<f64>() {
        Ok(hz) if hz.is_finite() && hz > 0.0 => Ok(Cutoff(Some(hz))),
        _ => Err(format!(
            "`{s}` is not a cut-off: give a frequency in Hz above 0 (e.g. 6), or `none` for \
             landmarks that are already filtered"
        )),
    }
}

/// `--disable`: element numbers, or `none`.
#[derive(Clone, Debug, PartialEq)]
pub struct Disabled(pub Vec<usize>);

fn parse_disabled(s: &str) -> Result<Disabled, String> {
    if s.trim().eq_ignore_ascii_case("none") {
        return Ok(Disabled(Vec::new()));
    }
    s.split(',')
        .map(|p| {
            p.trim().parse::<usize>().map_err(|_| {
                format!(
                    "`{s}`: give element numbers 1–38 separated by commas (e.g. 24,25), or `none`"
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Disabled)
}

fn parse_sex(s: &str) -> Result<Sex, String> {
    match s.trim() {
        "male" => Ok(Sex::Male),
        "female" => Ok(Sex::Female),
        _ => Err(format!("`{s}`: use male or female")),
    }
}

/// Dynamic or static loads.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoadsArg {
    /// With the segments' accelerations.
    Dynamic,
    /// Gravity only.
    Static,
}

/// Trial or posture mode.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModeArg {
    /// The synthesized reach or the motion file.
    Trial,
    /// The posture of the angles held still (what `pose` evaluates).
    Posture,
}

/// The scenario's flags on every command (module docs). None has a clap default: what is not
/// given is the scenario file's, or the default scenario's (shown in `--help`).
#[derive(Args, Clone, Debug, Default)]
pub struct ScenarioArgs {
    /// Start from this scenario file (.toml or .json; docs/scenario.md): the flags given
    /// override it.
    #[arg(long, value_name = "FILE")]
    pub scenario: Option<PathBuf>,
    /// Subject preset (male-mean, female-mean, female-5th, female-50th, female-95th,
    /// male-5th, male-50th, male-95th); --sex, --stature, --mass and --strength edit it. Another
    /// name is a subject of your own and needs all four.
    #[arg(long)]
    pub subject: Option<String>,
    /// The subject's sex: male or female (over the preset).
    #[arg(long, value_parser = parse_sex)]
    pub sex: Option<Sex>,
    /// The subject's stature [m] (over the preset; scales the model, docs/model.md §4.2).
    #[arg(long)]
    pub stature: Option<f64>,
    /// The subject's body mass [kg] (over the preset; the segments' masses, docs/model.md §3).
    #[arg(long)]
    pub mass: Option<f64>,
    /// The subject's shoulder torque strength τS [N·m] (over the preset; the muscle bounds
    /// and the load in % of strength).
    #[arg(long)]
    pub strength: Option<f64>,
    /// Hand load: kilograms ("2.4kg") or percent of strength ("25%").
    #[arg(long)]
    pub load: Option<Load>,
    /// External force on the hand at the grip centre, FX,FY,FZ [N] in the lab frame (+X right,
    /// +Y forward, +Z up): the force the environment applies to the hand, besides the load's
    /// weight (0,0,-9.81 acts as a 1 kg load; pushing a handle forward with 20 N: 0,-20,0).
    /// |F| over 500 N needs --allow-implausible.
    #[arg(
        long = "hand-force",
        value_name = "FX,FY,FZ",
        allow_hyphen_values = true
    )]
    pub hand_force: Option<HandForce>,
    /// Stability multiplier ϑ, in (0, 1] (0.4–1.0 in the study).
    #[arg(long)]
    pub theta: Option<f64>,
    /// Objective: cubic (Σ(f/PCSA)³), squared-stress or squared-force.
    #[arg(long)]
    pub objective: Option<String>,
    /// Disabled elements by Appendix F number (comma-separated, e.g. 24,25; `none` for none):
    /// replaces the scenario file's list.
    #[arg(long, value_parser = parse_disabled)]
    pub disable: Option<Disabled>,
    /// Scale every muscle bound by this factor.
    #[arg(long)]
    pub bound_scale: Option<f64>,
    /// Solve against the dynamic loads or the static ones.
    #[arg(long, value_enum)]
    pub loads: Option<LoadsArg>,
    /// The same as --loads static.
    #[arg(long, conflicts_with = "loads")]
    pub static_loads: bool,
    /// Clavicle α_c form of the rhythm: decision or literal (docs/model.md §4.3).
    #[arg(long)]
    pub alpha_c: Option<String>,
    /// Muscle force solver: fast (specialised, warm-started) or clarabel (the reference).
    #[arg(long)]
    pub solver: Option<String>,
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Let implausible values through (a hand load over 50 kg or 300 % of strength, a hand
    /// force over 500 N, a target closer than 30 % of reach, a motion file's sample rate
    /// outside 10–2000 Hz) instead of refusing them.
    #[arg(long)]
    pub allow_implausible: bool,
}

/// A motion file or the reach target (where a trial is defined: `run`, `render`, `pose`,
/// `summary`; `reach` takes the target alone).
#[derive(Args, Clone, Debug, Default)]
pub struct SourceArgs {
    /// Motion file (.trc, .c3d, .csv) instead of the synthesized reach; or a scenario file
    /// (.toml, .json), as --scenario.
    pub file: Option<PathBuf>,
    #[command(flatten)]
    pub target: TargetArgs,
}

/// The reach target.
#[derive(Args, Clone, Debug, Default)]
pub struct TargetArgs {
    /// Target azimuth [deg] (synthesized reach), positive to the subject's right.
    #[arg(long = "azimuth", id = "target_azimuth", allow_negative_numbers = true)]
    pub azimuth: Option<f64>,
    /// Target elevation [deg] above the horizontal, seen from the seat-pan centre. (The arm's
    /// elevation of a posture is --arm-elevation.)
    #[arg(
        long = "elevation",
        id = "target_elevation",
        allow_negative_numbers = true
    )]
    pub elevation: Option<f64>,
    /// Target distance [% of maximum reach].
    #[arg(long = "distance", id = "target_distance")]
    pub distance: Option<f64>,
}

impl TargetArgs {
    /// Whether any is given.
    pub fn any(&self) -> bool {
        self.azimuth.is_some() || self.elevation.is_some() || self.distance.is_some()
    }

    /// Whether the azimuth or the distance is given.
    pub fn any_but_elevation(&self) -> bool {
        self.azimuth.is_some() || self.distance.is_some()
    }

    /// Apply the ones given to `s`.
    pub fn apply(&self, s: &mut Scenario) {
        if let Some(v) = self.azimuth {
            s.target.azimuth_deg = v;
        }
        if let Some(v) = self.elevation {
            s.target.elevation_deg = v;
        }
        if let Some(v) = self.distance {
            s.target.distance_pct = v;
        }
    }
}

/// Posture mode's angles [deg] (`pose`; kept in trial mode).
#[derive(Args, Clone, Debug, Default)]
pub struct PostureArgs {
    /// Posture: plane of elevation α_h [deg], 0 = abduction in the frontal plane, 90 = forward
    /// flexion.
    #[arg(long, id = "posture_plane", allow_negative_numbers = true)]
    pub plane: Option<f64>,
    /// Posture: arm elevation β_h + 90 [deg], 0 = arm hanging.
    #[arg(long, id = "posture_elevation", allow_negative_numbers = true)]
    pub arm_elevation: Option<f64>,
    /// Posture: humeral axial rotation γ_h [deg], positive = external.
    #[arg(long, id = "posture_rotation", allow_negative_numbers = true)]
    pub rotation: Option<f64>,
    /// Posture: elbow flexion [deg], 0 = extended.
    #[arg(long, id = "posture_elbow", allow_negative_numbers = true)]
    pub elbow: Option<f64>,
    /// Posture: forearm rotation [deg] about the forearm axis, 0 = reference (palm forward when
    /// hanging).
    #[arg(long, id = "posture_forearm", allow_negative_numbers = true)]
    pub forearm: Option<f64>,
    /// Posture: torso lean [deg] about L5/S1, positive = towards --lean-azimuth (forward).
    #[arg(long, id = "posture_torso", allow_negative_numbers = true)]
    pub torso: Option<f64>,
    /// Posture: direction of the torso lean [deg] from straight ahead, positive to the right.
    #[arg(long, id = "posture_lean_azimuth", allow_negative_numbers = true)]
    pub lean_azimuth: Option<f64>,
    /// Posture: torso twist about its long axis [deg], positive = turned right.
    #[arg(long, id = "posture_twist", allow_negative_numbers = true)]
    pub twist: Option<f64>,
}

impl PostureArgs {
    /// The angles in `PostureAngles::values` order.
    fn values(&self) -> [Option<f64>; 8] {
        [
            self.plane,
            self.arm_elevation,
            self.rotation,
            self.elbow,
            self.forearm,
            self.torso,
            self.lean_azimuth,
            self.twist,
        ]
    }

    /// Apply the ones given to `s`.
    pub fn apply(&self, s: &mut Scenario) {
        for (v, slot) in self.values().into_iter().zip(s.posture.values_mut()) {
            if let Some(v) = v {
                *slot = v;
            }
        }
    }
}

/// Whether `path` names a scenario file (`.toml`, `.json`) rather than a motion file.
pub fn is_scenario_file(path: &Path) -> bool {
    Format::of_path(path).is_some()
}

impl ScenarioArgs {
    /// The scenario to apply the flags over: `--scenario FILE` (or `file`, a scenario file given
    /// where a motion file may be: `shoulderlab run task.toml`), else the default scenario.
    pub fn base(&self, file: Option<&Path>) -> Result<Scenario> {
        let from = match (&self.scenario, file) {
            (Some(a), Some(b)) => bail!(
                "two scenario files: --scenario {} and {}; give one",
                a.display(),
                b.display()
            ),
            (Some(a), None) => Some(a.as_path()),
            (None, b) => b,
        };
        Ok(match from {
            Some(p) => scenario_file::from_file(p)?,
            None => Scenario::default(),
        })
    }

    /// Apply the flags given to `s` (not validated: [`finish`]).
    pub fn apply(&self, s: &mut Scenario) -> Result<()> {
        if let Some(name) = &self.subject {
            s.subject = match Subject::preset(name) {
                Some(p) => p,
                None => match (self.sex, self.stature, self.mass, self.strength) {
                    (Some(sex), Some(stature_m), Some(mass_kg), Some(strength_nm)) => Subject {
                        name: name.clone(),
                        sex,
                        stature_m,
                        mass_kg,
                        strength_nm,
                    },
                    _ => bail!(
                        "unknown subject {name:?}; presets: {}; or a subject of your own with all of \
                         --sex, --stature, --mass and --strength",
                        Subject::PRESETS.join(", ")
                    ),
                },
            };
        }
        if let Some(v) = self.sex {
            s.subject.sex = v;
        }
        if let Some(v) = self.stature {
            s.subject.stature_m = v;
        }
        if let Some(v) = self.mass {
            s.subject.mass_kg = v;
        }
        if let Some(v) = self.strength {
            s.subject.strength_nm = v;
        }
        if let Some(v) = self.load {
            s.load = v;
        }
        if let Some(v) = self.hand_force {
            s.hand_force = v;
        }
        if let Some(v) = self.theta {
            s.theta = v;
        }
        if let Some(v) = &self.objective {
            s.objective = parse_objective(v).context("--objective")?;
        }
        if let Some(Disabled(list)) = &self.disable {
            s.disabled = vec![false; s.disabled.len().max(shoulderlab::model::asset::N_ELEMENTS)];
            s.disable_elements(list).context("--disable")?;
        }
        if let Some(v) = self.bound_scale {
            s.bound_scale = v;
        }
        if let Some(v) = self.loads {
            s.dynamic = v == LoadsArg::Dynamic;
        }
        if self.static_loads {
            s.dynamic = false;
        }
        if let Some(v) = &self.alpha_c {
            s.alpha_c = parse_alpha_c(v).map_err(|e| anyhow::anyhow!("--{e}"))?;
        }
        if let Some(v) = &self.solver {
            s.solver = solver_kind(v)?;
        }
        self.motion.apply(s);
        Ok(())
    }

    /// The scenario over the base with these flags, validated, without a target or angles
    /// (`envelope`, `study`, `torques`).
    pub fn scenario(&self) -> Result<Scenario> {
        let mut s = self.base(None)?;
        self.apply(&mut s)?;
        finish(&s)?;
        Ok(s)
    }
}

/// Validate `s` as the command line gives it: every value in its accepted range (the scenario
/// file's ranges, `shoulderlab::scenario::ranges`), named by its flag.
pub fn finish(s: &Scenario) -> Result<()> {
    if let Err(e) = ScenarioDocument::from(s).to_scenario() {
        let flag = flag_of_key(&e.key);
        let value = e.value.map(|v| format!(" {v}")).unwrap_or_default();
        bail!("{flag}{value}: {}", e.message);
    }
    Ok(())
}

/// The flag of a scenario file's key.
fn flag_of_key(key: &str) -> String {
    let flag = match key {
        "target.azimuth_deg" => "--azimuth",
        "target.elevation_deg" => "--elevation",
        "target.distance_pct" => "--distance",
        "subject.name" => "--subject",
        "subject.stature_m" => "--stature",
        "subject.mass_kg" => "--mass",
        "subject.strength_nm" => "--strength",
        "hand_force_n" => "--hand-force",
        "disabled" => "--disable",
        "bound_scale" => "--bound-scale",
        "motion.cutoff_hz" => "--cutoff",
        "posture.plane_deg" => "--plane",
        "posture.elevation_deg" => "--arm-elevation",
        "posture.rotation_deg" => "--rotation",
        "posture.elbow_deg" => "--elbow",
        "posture.forearm_deg" => "--forearm",
        "posture.torso_deg" => "--torso",
        "posture.lean_azimuth_deg" => "--lean-azimuth",
        "posture.twist_deg" => "--twist",
        other => return format!("--{}", other.replace('_', "-")),
    };
    flag.to_string()
}

/// What defines a trial on the command line (`run`, `render`, `summary`): the scenario's
/// flags, a motion file or the target, posture mode's angles and the mode.
#[derive(Args, Clone, Debug, Default)]
pub struct TrialArgs {
    #[command(flatten)]
    pub source: SourceArgs,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub posture: PostureArgs,
    /// Trial (the reach or the motion file) or posture (the angles held still, as `pose`).
    /// Unset: the scenario file's; a motion file or a target given makes it a trial.
    #[arg(long, value_enum)]
    pub mode: Option<ModeArg>,
}

impl TrialArgs {
    /// The scenario these arguments give, validated and checked for plausibility.
    pub fn scenario(&self) -> Result<Scenario> {
        let file = self.source.file.as_deref();
        let scenario_file = file.filter(|f| is_scenario_file(f));
        let mut s = self.scenario.base(scenario_file)?;
        if let Some(f) = file.filter(|f| !is_scenario_file(f)) {
            s.file = Some(f.to_path_buf());
            s.mode = Mode::Trial;
        }
        self.scenario.apply(&mut s)?;
        if self.source.target.any() && s.file.is_none() {
            s.mode = Mode::Trial;
        }
        self.source.target.apply(&mut s);
        self.posture.apply(&mut s);
        match self.mode {
            Some(ModeArg::Trial) => s.mode = Mode::Trial,
            Some(ModeArg::Posture) => s.mode = Mode::Posture,
            None => {}
        }
        finish(&s)?;
        check_scenario_plausible(&s, self.scenario.allow_implausible)?;
        Ok(s)
    }
}

/// `--solver` as a [`SolverKind`].
pub fn solver_kind(name: &str) -> Result<SolverKind> {
    parse_solver(name).map_err(|e| anyhow::anyhow!("--{e}"))
}

/// Refuse an implausible load, hand force or (for the synthesized reach) target distance
/// of `s` unless `allow`.
pub fn check_scenario_plausible(s: &Scenario, allow: bool) -> Result<()> {
    let reach = s.file.is_none() && !s.is_posture();
    check_plausible(
        s.load,
        s.hand_force,
        reach.then_some(s.target.distance_pct),
        allow,
    )
}

/// Refuse an implausible load, hand force or target distance unless `allow`
/// (`--allow-implausible`).
pub fn check_plausible(
    load: Load,
    hand_force: HandForce,
    distance_pct: Option<f64>,
    allow: bool,
) -> Result<()> {
    let found = implausible_settings(load, hand_force, distance_pct);
    if !allow && !found.is_empty() {
        bail!(
            "{}; pass --allow-implausible to use it anyway",
            found.join("; ")
        );
    }
    Ok(())
}

/// Refuse a motion file whose sample rate or marker coordinates are implausible unless
/// `allow`; print (on standard error) how the file was read where the user must know it: the
/// hand placed from the forearm (a warning) and the axis convention read from the markers or
/// defaulted (a note). Every command that reads a motion file calls it.
pub fn check_rate(p: &mut Pipeline, allow: bool) -> Result<()> {
    if !matches!(p.trial().source, MotionSource::File { .. }) {
        return Ok(());
    }
    let report = p.motion_report()?;
    for n in report.notes() {
        eprintln!("note: {n}");
    }
    for w in report.warnings() {
        eprintln!("warning: {w}");
    }
    if allow {
        return Ok(());
    }
    let rate = p.motion()?.sample_rate_hz;
    let mut found: Vec<String> = implausible_rate(rate).into_iter().collect();
    found.extend(p.motion_report()?.implausible.iter().cloned());
    if !found.is_empty() {
        bail!(
            "{}; pass --allow-implausible to use it anyway",
            found.join("; ")
        );
    }
    Ok(())
}

/// The files a scenario reads (its motion file and landmark map), which no output may replace.
pub fn inputs(s: &Scenario) -> Vec<&std::path::Path> {
    s.file
        .iter()
        .chain(s.motion_options.landmarks.iter())
        .map(PathBuf::as_path)
        .collect()
}

/// The default of each scenario flag (by clap id), from [`Scenario::default`]: what `--help`
/// shows.
pub fn scenario_defaults() -> Vec<(&'static str, String)> {
    let d = Scenario::default();
    let sex = match d.subject.sex {
        Sex::Male => "male",
        Sex::Female => "female",
    };
    let m = &d.motion_options;
    let p = d.posture;
    vec![
        ("subject", d.subject.name.clone()),
        (
            "sex",
            format!("the subject's ({} is {sex})", d.subject.name),
        ),
        (
            "stature",
            format!(
                "the subject's ({}: {})",
                d.subject.name, d.subject.stature_m
            ),
        ),
        (
            "mass",
            format!("the subject's ({}: {})", d.subject.name, d.subject.mass_kg),
        ),
        (
            "strength",
            format!(
                "the subject's ({}: {})",
                d.subject.name, d.subject.strength_nm
            ),
        ),
        ("load", d.load.to_string()),
        ("hand_force", d.hand_force.to_string()),
        ("theta", d.theta.to_string()),
        ("objective", objective_name(d.objective).to_string()),
        ("disable", {
            let n = d.disabled_numbers();
            if n.is_empty() {
                "none".to_string()
            } else {
                n.iter()
                    .map(|k| k.to_string())
                    .collect::<Vec<_>>()
                    .join(",")
            }
        }),
        ("bound_scale", d.bound_scale.to_string()),
        (
            "loads",
            if d.dynamic { "dynamic" } else { "static" }.to_string(),
        ),
        ("alpha_c", alpha_c_name(d.alpha_c).to_string()),
        ("solver", d.solver.name().to_string()),
        ("max_gap", m.max_gap_frames.to_string()),
        (
            "cutoff",
            m.cutoff_hz
                .map_or_else(|| "none".to_string(), |c| c.to_string()),
        ),
        ("target_azimuth", d.target.azimuth_deg.to_string()),
        ("target_elevation", d.target.elevation_deg.to_string()),
        ("target_distance", d.target.distance_pct.to_string()),
        ("posture_plane", p.plane_deg.to_string()),
        ("posture_elevation", p.elevation_deg.to_string()),
        ("posture_rotation", p.rotation_deg.to_string()),
        ("posture_elbow", p.elbow_deg.to_string()),
        ("posture_forearm", p.forearm_deg.to_string()),
        ("posture_torso", p.torso_deg.to_string()),
        ("posture_lean_azimuth", p.lean_azimuth_deg.to_string()),
        ("posture_twist", p.twist_deg.to_string()),
        ("mode", d.mode.name().to_string()),
    ]
}

/// `cmd` with every scenario flag's help ending in its default from [`Scenario::default`]
/// (`[default: 25%]`), in every subcommand: the defaults are written once.
pub fn with_scenario_defaults(cmd: clap::Command) -> clap::Command {
    let defaults = scenario_defaults();
    let mut cmd = cmd;
    let names: Vec<String> = cmd
        .get_subcommands()
        .map(|c| c.get_name().to_string())
        .collect();
    for name in names {
        cmd = cmd.mut_subcommand(name, |mut sub| {
            for (id, text) in &defaults {
                if sub.get_arguments().any(|a| a.get_id().as_str() == *id) {
                    sub = sub.mut_arg(*id, |a| {
                        let help = a.get_help().map(|h| h.to_string()).unwrap_or_default();
                        let long = a.get_long_help().map(|h| h.to_string());
                        let a = a.help(format!("{help} [default: {text}]"));
                        match long {
                            Some(l) => a.long_help(format!("{l}\n\n[default: {text}]")),
                            None => a,
                        }
                    });
                }
            }
            sub
        });
    }
    cmd
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::{CommandFactory, FromArgMatches};
    use shoulderlab::equilibrium::ObjectiveKind;
    use shoulderlab::model::rhythm::AlphaCForm;
    use shoulderlab::motion::reach::Target;
    use shoulderlab::scenario::posture::ANGLE_FIELDS;
    use shoulderlab::scenario::{
        MotionOptions, PostureAngles, BOUND_SCALE_KEY, SUBJECT_MASS_KEY, SUBJECT_STATURE_KEY,
        SUBJECT_STRENGTH_KEY, TARGET_AZIMUTH_KEY, TARGET_DISTANCE_KEY, TARGET_ELEVATION_KEY,
    };

    /// A small deterministic generator (no test depends on a seed's luck: every draw is
    /// checked).
    struct Draw(u64);

    impl Draw {
        fn unit(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        /// A number in `lo..=hi`, rounded to a few digits half the time (as users type them),
        /// the edges a tenth of the time each.
        fn within(&mut self, lo: f64, hi: f64) -> f64 {
            let u = self.unit();
            if u < 0.1 {
                return lo;
            }
            if u > 0.9 {
                return hi;
            }
            let x = lo + (hi - lo) * self.unit();
            if self.unit() < 0.5 {
                ((x * 100.0).round() / 100.0).clamp(lo, hi)
            } else {
                x
            }
        }
        fn pick<T: Clone>(&mut self, items: &[T]) -> T {
            items[((self.unit() * items.len() as f64) as usize).min(items.len() - 1)].clone()
        }
        fn coin(&mut self) -> bool {
            self.unit() < 0.5
        }
    }

    /// Scenarios across the accepted ranges of every field.
    fn scenarios(n: usize) -> Vec<Scenario> {
        let mut r = Draw(0x5eed_0032);
        let mut out = vec![Scenario::default()];
        for k in 0..n {
            let mut s = Scenario {
                subject: Subject::preset(r.pick(&Subject::PRESETS)).expect("preset"),
                ..Scenario::default()
            };
            if r.coin() {
                s.subject.mass_kg = r.within(SUBJECT_MASS_KEY.min, SUBJECT_MASS_KEY.max);
            }
            if r.coin() {
                s.subject.stature_m = r.within(SUBJECT_STATURE_KEY.min, SUBJECT_STATURE_KEY.max);
            }
            if r.coin() {
                s.subject.strength_nm =
                    r.within(SUBJECT_STRENGTH_KEY.min, SUBJECT_STRENGTH_KEY.max);
            }
            if r.coin() {
                s.subject.sex = r.pick(&[Sex::Male, Sex::Female]);
            }
            if k % 7 == 3 {
                s.subject.name = format!("P{k:02}");
            }
            s.target = Target {
                azimuth_deg: r.within(TARGET_AZIMUTH_KEY.min, TARGET_AZIMUTH_KEY.max),
                elevation_deg: r.within(TARGET_ELEVATION_KEY.min, TARGET_ELEVATION_KEY.max),
                distance_pct: r.within(1e-3, TARGET_DISTANCE_KEY.max),
            };
            if r.coin() {
                s.file = Some(
                    r.pick(&["trial.trc", "lab/trial one.c3d", "it's.csv"])
                        .into(),
                );
            }
            s.mode = if r.unit() < 0.3 {
                Mode::Posture
            } else {
                Mode::Trial
            };
            let mut angles = PostureAngles::default();
            for (f, v) in ANGLE_FIELDS.iter().zip(angles.values_mut()) {
                if r.coin() {
                    *v = r.within(f.range.min, f.range.max);
                }
            }
            s.posture = angles;
            s.motion_options = MotionOptions {
                landmarks: r.coin().then(|| "map.toml".into()),
                max_gap_frames: r.pick(&[0, 3, 10, 250]),
                cutoff_hz: {
                    let any = r.within(0.5, 40.0);
                    r.pick(&[None, Some(6.0), Some(any)])
                },
                axes: r
                    .pick(&[None, Some("isb"), Some("zup"), Some("up=-x,forward=+z")])
                    .map(|t| shoulderlab::motion::Axes::parse(t).expect("a convention")),
            };
            s.load = if r.coin() {
                Load::Kg(r.within(0.0, 15.0))
            } else {
                Load::PercentOfStrength(r.within(0.0, 60.0))
            };
            s.hand_force = if r.coin() {
                HandForce::ZERO
            } else {
                HandForce::new(
                    r.within(-200.0, 200.0),
                    r.within(-200.0, 200.0),
                    r.within(-200.0, 200.0),
                )
            };
            s.theta = r.within(1e-3, 1.0);
            s.objective = r.pick(&[
                ObjectiveKind::Cubic,
                ObjectiveKind::SquaredStress,
                ObjectiveKind::SquaredForce,
            ]);
            for e in 1..=38 {
                if r.unit() < 0.05 {
                    s.disable_elements(&[e]).expect("valid");
                }
            }
            s.bound_scale = r.within(0.1, 5.0).max(BOUND_SCALE_KEY.min + 1e-6);
            s.dynamic = r.coin();
            s.alpha_c = r.pick(&[AlphaCForm::Decision, AlphaCForm::Literal]);
            s.solver = r.pick(&[SolverKind::Fast, SolverKind::Clarabel]);
            if r.coin() {
                let a = r.within(0.0, 3.0);
                s.window = Some(TimeWindow::new(a, a + r.within(0.01, 4.0)).expect("window"));
            }
            out.push(s);
        }
        out
    }

    /// Split a line the way a POSIX shell splits words with single quotes (all that
    /// `shell_quote` writes).
    fn shell_words(line: &str) -> Vec<String> {
        let mut words = Vec::new();
        let mut word = String::new();
        let mut in_word = false;
        let mut quoted = false;
        let mut escaped = false;
        for c in line.chars() {
            if escaped {
                word.push(c);
                escaped = false;
                continue;
            }
            match c {
                '\\' if !quoted => {
                    escaped = true;
                    in_word = true;
                }
                '\'' => {
                    quoted = !quoted;
                    in_word = true;
                }
                ' ' if !quoted => {
                    if in_word {
                        words.push(std::mem::take(&mut word));
                    }
                    in_word = false;
                }
                c => {
                    word.push(c);
                    in_word = true;
                }
            }
        }
        if in_word {
            words.push(word);
        }
        words
    }

    /// The scenario a command line gives, parsed by the binary's own parser.
    fn parse_line(line: &str) -> Scenario {
        // The line carries the scenario, not the command's permissions: a draw may be
        // implausible (a target at 5 % of reach).
        let mut words = shell_words(line);
        words.push("--allow-implausible".into());
        let matches = with_scenario_defaults(crate::Cli::command())
            .try_get_matches_from(&words)
            .unwrap_or_else(|e| panic!("{line}: {e}"));
        let cli = crate::Cli::from_arg_matches(&matches).unwrap_or_else(|e| panic!("{line}: {e}"));
        let s = match cli.command {
            Some(crate::Command::Run(a)) => a.trial.scenario(),
            Some(crate::Command::Pose(a)) => a.scenario(),
            _ => panic!("{line}: not run or pose"),
        };
        s.unwrap_or_else(|e| panic!("{line}: {e:#}"))
    }

    #[test]
    fn every_command_line_parses_back_to_its_scenario() {
        for s in scenarios(300) {
            let line = s.command_line();
            assert_eq!(parse_line(&line), s, "{line}");
        }
    }

    #[test]
    fn a_scenario_file_and_flags_over_it() {
        let dir = std::env::temp_dir().join(format!("shoulderlab-args-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("task.toml");
        let mut s = Scenario {
            theta: 0.6,
            ..Scenario::default()
        };
        s.subject.mass_kg = 84.6;
        s.load = Load::Kg(2.4);
        scenario_file::to_file(&s, &path, true).expect("writes");
        let p = path.display().to_string();
        // `run task.toml` is `run --scenario task.toml`.
        assert_eq!(parse_line(&format!("shoulderlab run {p}")), s);
        assert_eq!(parse_line(&format!("shoulderlab run --scenario {p}")), s);
        let over = parse_line(&format!("shoulderlab run {p} --theta 0.8 --sex female"));
        let mut want = s.clone();
        want.theta = 0.8;
        want.subject.sex = Sex::Female;
        assert_eq!(over, want);
        // pose holds the file's posture.
        let posed = parse_line(&format!("shoulderlab pose --scenario {p} --elbow 90"));
        assert!(posed.is_posture() && posed.posture.elbow_deg == 90.0 && posed.theta == 0.6);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn every_subcommands_help_names_the_default_scenarios_values() {
        let cmd = with_scenario_defaults(crate::Cli::command());
        let defaults = scenario_defaults();
        let mut seen = 0;
        for sub in cmd.get_subcommands() {
            let mut sub = sub.clone();
            let help = sub.render_long_help().to_string();
            for a in sub.get_arguments() {
                let Some((_, text)) = defaults.iter().find(|(id, _)| a.get_id().as_str() == *id)
                else {
                    // No other argument of a scenario's name has a default of its own.
                    continue;
                };
                let long = a.get_long().expect("a flag");
                let want = format!("[default: {text}]");
                // The flag's own entry: from `--long <VALUE>` to the next flag's.
                let at = help
                    .find(&format!("--{long} <"))
                    .unwrap_or_else(|| panic!("{}: --{long} not in the help", sub.get_name()));
                let after = &help[at..];
                let next = ["\n  -", "\n      --"]
                    .iter()
                    .filter_map(|m| after[2..].find(m))
                    .min()
                    .map_or(after.len(), |n| n + 2);
                let block = &after[..next];
                assert_eq!(
                    block.matches("[default:").count(),
                    1,
                    "{} --{long}: {block}",
                    sub.get_name()
                );
                assert!(
                    block.contains(&want),
                    "{} --{long}: {block}",
                    sub.get_name()
                );
                seen += 1;
            }
        }
        assert!(seen > 60, "{seen} scenario flags seen");
        let d = Scenario::default();
        assert!(defaults.contains(&("load", d.load.to_string())));
    }

    #[test]
    fn bad_flags_are_named() {
        let err = |line: &str| {
            let words = shell_words(line);
            let m = with_scenario_defaults(crate::Cli::command()).try_get_matches_from(&words);
            let m = match m {
                Ok(m) => m,
                Err(e) => return e.to_string(),
            };
            match crate::Cli::from_arg_matches(&m).expect("parses").command {
                Some(crate::Command::Run(a)) => {
                    format!("{:#}", a.trial.scenario().expect_err(line))
                }
                _ => unreachable!(),
            }
        };
        let e = err("shoulderlab run --azimuth 200");
        assert!(
            e.contains("--azimuth 200") && e.contains("-90 to 180"),
            "{e}"
        );
        let e = err("shoulderlab run --subject P1 --mass 80");
        assert!(e.contains("P1") && e.contains("--stature"), "{e}");
        let e = err("shoulderlab run --stature 18");
        assert!(
            e.contains("--stature 18") && e.contains("1 to 2.5 m"),
            "{e}"
        );
        let e = err("shoulderlab run --theta 0");
        assert!(e.contains("--theta 0"), "{e}");
        let e = err("shoulderlab run --disable 40");
        assert!(e.contains("1–38"), "{e}");
        let e = err("shoulderlab run --sex m");
        assert!(e.contains("male or female"), "{e}");
    }
}
