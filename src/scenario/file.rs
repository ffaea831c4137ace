//! The scenario as a file: one versioned document ([`ScenarioDocument`]) that a scenario file
//! (`task.toml`, or `task.json` — the same keys), the summary JSON's `scenario` block and the
//! app's remembered settings all hold, and that the share link converts to and from
//! ([`super::link`]).
//!
//! In: a file (`shoulderlab run task.toml`, `--scenario FILE` on every command, the app's File
//! menu) or its text. Out: a validated [`Scenario`], or an error naming the file, the key and
//! the accepted range ([`ScenarioFileError`]); and the document written back
//! ([`to_string`], [`to_file`]).
//!
//! # The document (version [`SCENARIO_FILE_VERSION`])
//! ```toml
//! version = 1
//! mode = "trial"              # or "posture": [posture] held still (docs/model.md §3.4)
//! # file = "trial.trc"        # a motion file instead of the reach to [target] (relative to
//!                             # this file's folder)
//! load = "25%"                # "2.4kg" or "25%" of strength
//! hand_force_n = [0.0, 0.0, 0.0]  # FX, FY, FZ on the hand, lab frame (docs/model.md D54)
//! theta = 1.0                 # stability multiplier ϑ, (0, 1]
//! objective = "cubic"         # cubic, squared-stress, squared-force
//! disabled = []               # Appendix F numbers of disabled elements, 1–38
//! bound_scale = 1.0           # every muscle bound × this
//! loads = "dynamic"           # or "static"
//! alpha_c = "decision"        # or "literal" (docs/model.md §4.3)
//! solver = "fast"             # or "clarabel"
//! # window = { start_s = 1.0, end_s = 2.0 }   # the exertion window (default: lift-off to
//!                                             # return, or the whole file)
//! [subject]
//! name = "male-mean"          # a preset; the measures below edit it. Another name needs all four.
//! sex = "male"
//! stature_m = 1.82
//! mass_kg = 78.2
//! strength_nm = 52.3
//! [target]
//! azimuth_deg = 0.0
//! elevation_deg = 35.0
//! distance_pct = 85.0
//! [motion]                    # how the motion file is read
//! max_gap_frames = 10
//! cutoff_hz = 6.0             # or "none" for landmarks already filtered
//! # landmarks = "map.toml"
//! [posture]                   # posture mode's angles [deg] (kept in trial mode)
//! plane_deg = 90.0
//! elevation_deg = 60.0
//! rotation_deg = 0.0
//! elbow_deg = 30.0
//! forearm_deg = 0.0
//! torso_deg = 0.0
//! lean_azimuth_deg = 0.0
//! twist_deg = 0.0
//! ```
//! Every key may be left out (the default scenario's value, `Scenario::default`); a key
//! the document does not have, a version newer than this build reads and a value outside
//! its range ([`super::ranges`]' `*_KEY` constants, the angles' [`super::posture::ANGLE_FIELDS`])
//! are refused, naming the file and the key.
//!
//! The browser build has no TOML parser (its module size, docs/web.md): there the same
//! document is read and written as JSON only (`.json`); the desktop and the command line read
//! both, by the file's extension.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::analysis::exertion::TimeWindow;
use crate::equilibrium::ObjectiveKind;
use crate::model::asset::N_ELEMENTS;
use crate::model::rhythm::AlphaCForm;
use crate::model::subject::{Sex, Subject};
use crate::motion::reach::Target;
use crate::solve::SolverKind;

use super::posture::ANGLE_FIELDS;
use super::ranges::{
    KeyRange, BOUND_SCALE_KEY, CUTOFF_KEY, LOAD_KEY, SUBJECT_MASS_KEY, SUBJECT_STATURE_KEY,
    SUBJECT_STRENGTH_KEY, TARGET_AZIMUTH_KEY, TARGET_DISTANCE_KEY, TARGET_ELEVATION_KEY, THETA_KEY,
};
use super::{HandForce, Load, Mode, MotionOptions, PostureAngles, Scenario};

/// The version of the scenario document this build writes and the newest it reads. 1: the
/// first (issue 32).
pub const SCENARIO_FILE_VERSION: u32 = 1;

/// How a scenario file is written: TOML (the desktop's and the command line's default) or
/// JSON (the browser's; the same keys).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// TOML (`.toml`); not in the browser build.
    Toml,
    /// JSON (`.json`).
    Json,
}

impl Format {
    /// The format a path's extension names (`.toml`, `.json`, any case); `None` otherwise.
    pub fn of_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "toml" => Some(Format::Toml),
            "json" => Some(Format::Json),
            _ => None,
        }
    }

    /// The extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Toml => "toml",
            Format::Json => "json",
        }
    }
}

/// Solve against the dynamic or the static loads (the document's `loads`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LoadsKind {
    /// With the segments' accelerations (the default).
    Dynamic,
    /// Gravity only.
    Static,
}

/// The subject: a preset's name and its measures (module docs).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SubjectDocument {
    /// A preset ([`Subject::PRESETS`]) whose measures the others edit, or a name of the user's
    /// with all four measures given.
    #[serde(default = "default_subject_name")]
    pub name: String,
    /// Sex (`male`, `female`).
    #[serde(default)]
    pub sex: Option<Sex>,
    /// Stature \[m\].
    #[serde(default)]
    pub stature_m: Option<f64>,
    /// Body mass \[kg\].
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// Shoulder torque strength τS [N·m].
    #[serde(default)]
    pub strength_nm: Option<f64>,
}

fn default_subject_name() -> String {
    Scenario::default().subject.name
}

/// The reach target (docs/model.md §2.2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TargetDocument {
    /// Azimuth \[deg\], positive to the right.
    pub azimuth_deg: f64,
    /// Elevation \[deg\] above the horizontal.
    pub elevation_deg: f64,
    /// Distance [% of maximum reach].
    pub distance_pct: f64,
}

impl Default for TargetDocument {
    fn default() -> Self {
        Scenario::default().target.into()
    }
}

impl From<Target> for TargetDocument {
    fn from(t: Target) -> Self {
        Self {
            azimuth_deg: t.azimuth_deg,
            elevation_deg: t.elevation_deg,
            distance_pct: t.distance_pct,
        }
    }
}

/// The exertion window \[s\].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WindowDocument {
    /// Start \[s\].
    pub start_s: f64,
    /// End \[s\].
    pub end_s: f64,
}

/// One scenario as a document (module docs): the scenario file, the summary JSON's
/// `scenario` block, the app's remembered scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioDocument {
    /// The document's version ([`SCENARIO_FILE_VERSION`]).
    pub version: u32,
    /// Trial or posture mode.
    pub mode: Mode,
    /// A motion file instead of the synthesized reach.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<PathBuf>,
    /// Hand load (`2.4kg` or `25%`).
    pub load: String,
    /// External hand force \[N\], lab frame.
    pub hand_force_n: HandForce,
    /// Stability multiplier ϑ.
    pub theta: f64,
    /// Objective.
    pub objective: ObjectiveKind,
    /// Disabled elements by Appendix F number.
    pub disabled: Vec<usize>,
    /// Muscle bound scale.
    pub bound_scale: f64,
    /// Dynamic or static loads.
    pub loads: LoadsKind,
    /// Clavicle α_c form of the rhythm.
    pub alpha_c: AlphaCForm,
    /// Muscle force solver.
    pub solver: SolverKind,
    /// The exertion window.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub window: Option<WindowDocument>,
    /// The subject.
    pub subject: SubjectDocument,
    /// The reach target.
    pub target: TargetDocument,
    /// How the motion file is read.
    pub motion: MotionOptions,
    /// Posture mode's angles.
    pub posture: PostureAngles,
}

impl Default for ScenarioDocument {
    fn default() -> Self {
        Self::from(&Scenario::default())
    }
}

impl From<&Scenario> for ScenarioDocument {
    fn from(s: &Scenario) -> Self {
        Self {
            version: SCENARIO_FILE_VERSION,
            mode: s.mode,
            file: s.file.clone(),
            load: s.load.to_string(),
            hand_force_n: s.hand_force,
            theta: s.theta,
            objective: s.objective,
            disabled: s.disabled_numbers(),
            bound_scale: s.bound_scale,
            loads: if s.dynamic {
                LoadsKind::Dynamic
            } else {
                LoadsKind::Static
            },
            alpha_c: s.alpha_c,
            solver: s.solver,
            window: s.window.map(|w| WindowDocument {
                start_s: w.start_s,
                end_s: w.end_s,
            }),
            subject: SubjectDocument {
                name: s.subject.name.clone(),
                sex: Some(s.subject.sex),
                stature_m: Some(s.subject.stature_m),
                mass_kg: Some(s.subject.mass_kg),
                strength_nm: Some(s.subject.strength_nm),
            },
            target: s.target.into(),
            motion: s.motion_options.clone(),
            posture: s.posture,
        }
    }
}

/// A key of the document that the scenario cannot take: the key and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("key `{key}`{}: {message}", value.as_ref().map(|v| format!(" = {v}")).unwrap_or_default())]
pub struct KeyError {
    /// The key (`target.azimuth_deg`).
    pub key: String,
    /// The value as written, where one was.
    pub value: Option<String>,
    /// What it takes.
    pub message: String,
}

impl KeyError {
    fn new(key: impl Into<String>, value: Option<String>, message: impl Into<String>) -> Self {
        Self {
            key: key.into(),
            value,
            message: message.into(),
        }
    }

    /// A number outside `range`.
    fn range(range: &KeyRange, key: &str, value: f64) -> Self {
        Self::new(
            key,
            Some(value.to_string()),
            format!("outside the accepted range, {}", range.describe()),
        )
    }
}

/// `value` in `range` (named by `range.key`).
fn in_range(range: &KeyRange, value: f64) -> Result<f64, KeyError> {
    if range.contains(value) {
        Ok(value)
    } else {
        Err(KeyError::range(range, range.key, value))
    }
}

impl ScenarioDocument {
    /// The scenario this document gives, every key checked (module docs).
    pub fn to_scenario(&self) -> Result<Scenario, KeyError> {
        if self.version == 0 || self.version > SCENARIO_FILE_VERSION {
            return Err(KeyError::new(
                "version",
                Some(self.version.to_string()),
                format!(
                    "this ShoulderLab reads scenario files of version 1 to {SCENARIO_FILE_VERSION}; \
                     a newer version was written by a newer ShoulderLab: update it"
                ),
            ));
        }
        let subject = self.subject.to_subject()?;
        let load: Load = self
            .load
            .parse()
            .map_err(|e: super::LoadError| KeyError::new("load", None, e.to_string()))?;
        in_range(&LOAD_KEY, load.value())?;
        for (k, v) in ["x", "y", "z"].iter().zip(self.hand_force_n.lab_n) {
            if !v.is_finite() {
                return Err(KeyError::new(
                    "hand_force_n",
                    Some(format!("{v} ({k})")),
                    "three finite numbers of newtons, [FX, FY, FZ]",
                ));
            }
        }
        let t = &self.target;
        let target = Target {
            azimuth_deg: in_range(&TARGET_AZIMUTH_KEY, t.azimuth_deg)?,
            elevation_deg: in_range(&TARGET_ELEVATION_KEY, t.elevation_deg)?,
            distance_pct: in_range(&TARGET_DISTANCE_KEY, t.distance_pct)?,
        };
        in_range(&THETA_KEY, self.theta)?;
        in_range(&BOUND_SCALE_KEY, self.bound_scale)?;
        if let Some(c) = self.motion.cutoff_hz {
            in_range(&CUTOFF_KEY, c)?;
        }
        let posture_keys = [
            "plane_deg",
            "elevation_deg",
            "rotation_deg",
            "elbow_deg",
            "forearm_deg",
            "torso_deg",
            "lean_azimuth_deg",
            "twist_deg",
        ];
        for ((f, v), key) in ANGLE_FIELDS
            .iter()
            .zip(self.posture.values())
            .zip(posture_keys)
        {
            if !f.range.contains(v) {
                return Err(KeyError::new(
                    format!("posture.{key}"),
                    Some(v.to_string()),
                    format!(
                        "outside the accepted range, {} to {} {}",
                        f.range.min, f.range.max, f.range.unit
                    ),
                ));
            }
        }
        let window = match self.window {
            Some(w) => Some(TimeWindow::new(w.start_s, w.end_s).map_err(|e| {
                KeyError::new(
                    "window",
                    Some(format!("{}:{}", w.start_s, w.end_s)),
                    e.to_string(),
                )
            })?),
            None => None,
        };
        let mut s = Scenario {
            subject,
            target,
            file: self.file.clone(),
            mode: self.mode,
            posture: self.posture,
            motion_options: self.motion.clone(),
            load,
            hand_force: self.hand_force_n,
            theta: self.theta,
            objective: self.objective,
            disabled: vec![false; N_ELEMENTS],
            bound_scale: self.bound_scale,
            dynamic: self.loads == LoadsKind::Dynamic,
            alpha_c: self.alpha_c,
            solver: self.solver,
            window,
        };
        s.disable_elements(&self.disabled).map_err(|e| {
            KeyError::new(
                "disabled",
                Some(format!("{:?}", self.disabled)),
                e.to_string(),
            )
        })?;
        // Anything the keys above do not cover (a bug if it fires).
        s.validate()
            .map_err(|e| KeyError::new("scenario", None, e.to_string()))?;
        Ok(s)
    }
}

impl SubjectDocument {
    /// The subject: the preset edited by the measures given, or all four measures under the
    /// user's name.
    fn to_subject(&self) -> Result<Subject, KeyError> {
        let mut s = match Subject::preset(&self.name) {
            Some(p) => p,
            None => {
                let missing: Vec<&str> = [
                    ("sex", self.sex.is_none()),
                    ("stature_m", self.stature_m.is_none()),
                    ("mass_kg", self.mass_kg.is_none()),
                    ("strength_nm", self.strength_nm.is_none()),
                ]
                .iter()
                .filter(|m| m.1)
                .map(|m| m.0)
                .collect();
                if !missing.is_empty() {
                    return Err(KeyError::new(
                        "subject.name",
                        Some(format!("{:?}", self.name)),
                        format!(
                            "not a preset ({}); a subject of your own needs all of sex, \
                             stature_m, mass_kg and strength_nm (missing: {})",
                            Subject::PRESETS.join(", "),
                            missing.join(", ")
                        ),
                    ));
                }
                Subject {
                    name: self.name.clone(),
                    ..Subject::male_mean()
                }
            }
        };
        if let Some(sex) = self.sex {
            s.sex = sex;
        }
        for (range, value, field) in [
            (&SUBJECT_STATURE_KEY, self.stature_m, &mut s.stature_m),
            (&SUBJECT_MASS_KEY, self.mass_kg, &mut s.mass_kg),
            (&SUBJECT_STRENGTH_KEY, self.strength_nm, &mut s.strength_nm),
        ] {
            if let Some(v) = value {
                *field = in_range(range, v)?;
            }
        }
        Ok(s)
    }
}

/// A scenario file that cannot be used: the file and what is wrong in it.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioFileError {
    /// The file could not be read.
    #[error("{file}: cannot read the scenario file: {source}")]
    Read {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// Not a document of the format (syntax, a key it does not have, a value of the wrong
    /// type): the parser's message names the key and the line.
    #[error("{file}: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// A key the scenario cannot take.
    #[error("{file}: {error}")]
    Key {
        /// The file.
        file: String,
        /// The key and why.
        error: KeyError,
    },
    /// An extension that is neither `.toml` nor `.json`, or TOML in the browser build.
    #[error("{file}: {message}")]
    Format {
        /// The file.
        file: String,
        /// What to do.
        message: String,
    },
    /// The file to write exists (and was not to be replaced), or is an input of the scenario.
    #[error("{file}: {message}")]
    Write {
        /// The file.
        file: String,
        /// Why, and what to do.
        message: String,
    },
}

/// The scenario in `text`, a document of `format`; `origin` names it in errors (a file name).
/// Relative paths in it stay as they are.
pub fn from_str(text: &str, format: Format, origin: &str) -> Result<Scenario, ScenarioFileError> {
    let parse = |message: String| ScenarioFileError::Parse {
        file: origin.to_string(),
        message,
    };
    let doc: ScenarioDocument = match format {
        Format::Json => serde_json::from_str(text).map_err(|e| parse(e.to_string()))?,
        #[cfg(not(target_arch = "wasm32"))]
        Format::Toml => {
            toml::from_str(text).map_err(|e| parse(e.to_string().trim().to_string()))?
        }
        #[cfg(target_arch = "wasm32")]
        Format::Toml => {
            return Err(ScenarioFileError::Format {
                file: origin.to_string(),
                message: "the browser reads scenario files as JSON (.json) only; save it as \
                          JSON from the desktop app or the command line"
                    .into(),
            })
        }
    };
    doc.to_scenario().map_err(|error| ScenarioFileError::Key {
        file: origin.to_string(),
        error,
    })
}

/// The document of `s` as text of `format` (TOML, or pretty JSON), ending in a newline.
pub fn to_string(s: &Scenario, format: Format) -> String {
    let doc = ScenarioDocument::from(s);
    match format {
        Format::Json => serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n",
        #[cfg(not(target_arch = "wasm32"))]
        Format::Toml => toml::to_string(&doc).unwrap_or_default(),
        #[cfg(target_arch = "wasm32")]
        Format::Toml => serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n",
    }
}

/// The format of `path` by its extension, or an error naming the file.
pub fn format_of(path: &Path) -> Result<Format, ScenarioFileError> {
    let f = Format::of_path(path).ok_or_else(|| ScenarioFileError::Format {
        file: path.display().to_string(),
        message: "a scenario file ends in .toml or .json".into(),
    })?;
    #[cfg(target_arch = "wasm32")]
    if f == Format::Toml {
        return Err(ScenarioFileError::Format {
            file: path.display().to_string(),
            message: "the browser reads scenario files as JSON (.json) only".into(),
        });
    }
    Ok(f)
}

/// The scenario in the file at `path` (`.toml` or `.json`), its motion file and landmark map
/// read relative to the file's folder.
pub fn from_file(path: &Path) -> Result<Scenario, ScenarioFileError> {
    let format = format_of(path)?;
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioFileError::Read {
        file: path.display().to_string(),
        source,
    })?;
    let mut s = from_str(&text, format, &path.display().to_string())?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        let resolve = |p: &mut PathBuf| {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        };
        if let Some(f) = s.file.as_mut() {
            resolve(f);
        }
        if let Some(l) = s.motion_options.landmarks.as_mut() {
            resolve(l);
        }
    }
    Ok(s)
}

/// `s` as it is written into a file at `path`: its motion file and landmark map relative to
/// the file's folder where they are inside it (so that a folder of cases moves as a whole),
/// else absolute (a relative path given from the working folder would be read from the file's
/// folder).
pub fn relative_to_file(s: &Scenario, path: &Path) -> Scenario {
    let mut s = s.clone();
    let absolute = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let dir = path.parent().map(absolute);
    let relative = |p: &mut PathBuf| {
        let abs = absolute(p);
        match dir.as_ref().and_then(|d| abs.strip_prefix(d).ok()) {
            Some(r) => *p = r.to_path_buf(),
            None => *p = abs,
        }
    };
    if let Some(f) = s.file.as_mut() {
        relative(f);
    }
    if let Some(l) = s.motion_options.landmarks.as_mut() {
        relative(l);
    }
    s
}

/// Write `s` to `path` (format by its extension), atomically; an existing file only when
/// `replace`, and never the scenario's own motion file or landmark map. (The command line
/// writes through `export::Writer`, with [`to_string`] and [`relative_to_file`].)
pub fn to_file(s: &Scenario, path: &Path, replace: bool) -> Result<(), ScenarioFileError> {
    let format = format_of(path)?;
    let write_err = |message: String| ScenarioFileError::Write {
        file: path.display().to_string(),
        message,
    };
    let same = |p: &Path| match (p.canonicalize(), path.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => p == path,
    };
    if s.file
        .iter()
        .chain(s.motion_options.landmarks.iter())
        .any(|p| same(p))
    {
        return Err(write_err(
            "is an input of the scenario (its motion file or landmark map); choose another name"
                .into(),
        ));
    }
    if path.exists() && !replace {
        return Err(write_err(
            "exists; choose another name or replace it".into(),
        ));
    }
    let text = to_string(&relative_to_file(s, path), format);
    crate::textfile::write_atomic(path, text.as_bytes()).map_err(|e| write_err(e.to_string()))
}

/// Serde for a [`Scenario`] as its [`ScenarioDocument`] (the app's settings: `#[serde(with =
/// "crate::scenario::file::as_document")]`), read back with every key checked.
pub mod as_document {
    use super::{Scenario, ScenarioDocument};

    /// Write the document.
    pub fn serialize<S: serde::Serializer>(s: &Scenario, ser: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&ScenarioDocument::from(s), ser)
    }

    /// Read and check the document.
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(de: D) -> Result<Scenario, D::Error> {
        let doc: ScenarioDocument = serde::Deserialize::deserialize(de)?;
        doc.to_scenario().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::link::{apply_fragment, scenario_to_fragment};

    /// Scenarios over the ranges: presets and edited subjects, both load kinds, hand forces,
    /// files with motion options, windows, posture mode, every objective, solver and form.
    pub(crate) fn sample_scenarios() -> Vec<Scenario> {
        let mut out = vec![Scenario::default()];
        let mut s = Scenario {
            subject: Subject::preset("female-5th").expect("preset"),
            load: Load::Kg(2.25),
            hand_force: HandForce::new(0.0, -20.0, 12.5),
            theta: 0.45,
            objective: ObjectiveKind::SquaredForce,
            bound_scale: 1.5,
            dynamic: false,
            alpha_c: AlphaCForm::Literal,
            solver: SolverKind::Clarabel,
            window: Some(TimeWindow::new(0.5, 1.75).expect("window")),
            ..Scenario::default()
        };
        s.subject.mass_kg = 84.6;
        s.target = Target {
            azimuth_deg: -90.0,
            elevation_deg: 90.0,
            distance_pct: 100.0,
        };
        s.disable_elements(&[1, 24, 38]).expect("valid");
        out.push(s.clone());
        let mut f = Scenario {
            file: Some("lab/trial one.trc".into()),
            motion_options: MotionOptions {
                landmarks: Some("map.toml".into()),
                max_gap_frames: 3,
                cutoff_hz: None,
                axes: Some(crate::motion::Axes::parse("isb").expect("a preset")),
            },
            load: Load::PercentOfStrength(0.0),
            objective: ObjectiveKind::SquaredStress,
            ..Scenario::default()
        };
        f.subject = Subject {
            name: "P08".into(),
            sex: Sex::Female,
            stature_m: 1.675,
            mass_kg: 61.25,
            strength_nm: 33.5,
        };
        out.push(f.clone());
        f.motion_options.cutoff_hz = Some(4.5);
        f.motion_options.landmarks = None;
        out.push(f);
        let mut p = Scenario {
            mode: Mode::Posture,
            theta: 1e-3,
            ..s
        };
        p.posture = PostureAngles {
            plane_deg: -30.0,
            elevation_deg: 170.0,
            rotation_deg: -180.0,
            elbow_deg: 150.0,
            forearm_deg: 12.5,
            torso_deg: -30.0,
            lean_azimuth_deg: 90.0,
            twist_deg: -40.0,
        };
        out.push(p.clone());
        p.posture = PostureAngles {
            rotation_deg: 180.0,
            twist_deg: 40.0,
            torso_deg: 45.0,
            ..DEFAULT_POSTURE_FOR_TESTS
        };
        p.subject = Subject::preset("male-95th").expect("preset");
        out.push(p);
        out
    }

    const DEFAULT_POSTURE_FOR_TESTS: PostureAngles = crate::scenario::DEFAULT_POSTURE;

    #[test]
    fn the_sample_scenarios_are_valid() {
        for s in sample_scenarios() {
            s.validate().unwrap_or_else(|e| panic!("{e}: {s:?}"));
        }
    }

    #[test]
    fn a_file_round_trips_in_both_formats() {
        for s in sample_scenarios() {
            for format in [Format::Toml, Format::Json] {
                let text = to_string(&s, format);
                let back =
                    from_str(&text, format, "case").unwrap_or_else(|e| panic!("{e}\n{text}"));
                assert_eq!(back, s, "{text}");
                // file → scenario → file: the same text.
                assert_eq!(to_string(&back, format), text);
            }
        }
    }

    #[test]
    fn a_link_round_trips_through_the_file() {
        // link → scenario → file → scenario → link.
        let mut n = 0;
        for s in sample_scenarios().into_iter().filter(|s| s.file.is_none()) {
            let link = scenario_to_fragment(&s);
            // The link takes the sliders' ranges only (narrower than a file's).
            let Ok(from_link) = apply_fragment(&Scenario::default(), &link) else {
                continue;
            };
            n += 1;
            let text = to_string(&from_link, Format::Toml);
            let back = from_str(&text, Format::Toml, "case").expect("reads");
            assert_eq!(back, from_link);
            assert_eq!(scenario_to_fragment(&back), link);
        }
        assert!(n >= 1, "{n} links tried");
        let link = "subject=female-mean&mass=84.6&az=10&el=0&dist=70&loadkg=2.4&hf=0,-20,0&theta=0.6\
                    &window=0.5%3A1&mode=posture&plane=45&elev=80&rot=-10&elbow=100&forearm=5&torso=10";
        let s = apply_fragment(&Scenario::default(), link).expect("link");
        let back = from_str(&to_string(&s, Format::Json), Format::Json, "x.json").expect("reads");
        assert_eq!(scenario_to_fragment(&back), link);
    }

    #[test]
    fn the_subject_key_ranges_are_those_subject_validate_takes() {
        let mut s = Subject::male_mean();
        for (range, field) in [
            (&SUBJECT_STATURE_KEY, 0),
            (&SUBJECT_MASS_KEY, 1),
            (&SUBJECT_STRENGTH_KEY, 2),
        ] {
            let set = |s: &mut Subject, v: f64| {
                let mut t = Subject::male_mean();
                match field {
                    0 => t.stature_m = v,
                    1 => t.mass_kg = v,
                    _ => t.strength_nm = v,
                }
                *s = t;
            };
            for (v, ok) in [
                (range.min, true),
                (range.max, true),
                (range.min - 1e-9, false),
                (range.max + 1e-9, false),
            ] {
                set(&mut s, v);
                assert_eq!(s.validate().is_ok(), ok, "{} = {v}", range.key);
                assert_eq!(range.contains(v), ok, "{} = {v}", range.key);
            }
        }
    }

    #[test]
    fn missing_keys_take_the_default_scenarios_values() {
        assert_eq!(
            from_str("", Format::Toml, "empty.toml").expect("reads"),
            Scenario::default()
        );
        let s = from_str(
            "theta = 0.7\n[subject]\nname = \"male-mean\"\nmass_kg = 84.6\n[target]\nazimuth_deg = 30\n",
            Format::Toml,
            "t.toml",
        )
        .expect("reads");
        let mut want = Scenario {
            theta: 0.7,
            ..Scenario::default()
        };
        want.subject.mass_kg = 84.6;
        want.target.azimuth_deg = 30.0;
        assert_eq!(s, want);
        let s = from_str(
            r#"{"load": "2.4kg", "motion": {"cutoff_hz": "none"}}"#,
            Format::Json,
            "t.json",
        )
        .expect("reads");
        assert_eq!(s.load, Load::Kg(2.4));
        assert_eq!(s.motion_options.cutoff_hz, None);
    }

    #[test]
    fn unknown_keys_newer_versions_and_values_out_of_range_are_refused_by_file_and_key() {
        let err = |text: &str| {
            from_str(text, Format::Toml, "task.toml")
                .expect_err(text)
                .to_string()
        };
        let e = err("speed = 3\n");
        assert!(e.starts_with("task.toml:") && e.contains("speed"), "{e}");
        let e = err("[target]\nazimuth = 3\n");
        assert!(e.contains("azimuth"), "{e}");
        let e = err("[motion]\naxis = \"isb\"\n");
        assert!(e.contains("axis"), "{e}");
        let e = err("version = 2\n");
        assert!(
            e.contains("`version` = 2") && e.contains("version 1 to 1"),
            "{e}"
        );
        let e = err("[target]\nazimuth_deg = 200\n");
        assert!(
            e.contains("task.toml: key `target.azimuth_deg` = 200") && e.contains("-90 to 180 °"),
            "{e}"
        );
        let e = err("theta = 0\n");
        assert!(
            e.contains("`theta` = 0") && e.contains("above 0 to 1"),
            "{e}"
        );
        let e = err("[subject]\nstature_m = 18.2\n");
        assert!(
            e.contains("subject.stature_m") && e.contains("1 to 2.5 m"),
            "{e}"
        );
        let e = err("[posture]\nelbow_deg = 200\n");
        assert!(
            e.contains("posture.elbow_deg") && e.contains("0 to 150 °"),
            "{e}"
        );
        let e = err("load = \"2.4 stone\"\n");
        assert!(e.contains("`load`") && e.contains("kilograms"), "{e}");
        let e = err("disabled = [39]\n");
        assert!(e.contains("`disabled`") && e.contains("1–38"), "{e}");
        let e = err("[subject]\nname = \"P08\"\nmass_kg = 80\n");
        assert!(
            e.contains("subject.name") && e.contains("sex, stature_m, strength_nm"),
            "{e}"
        );
        let e = err("window = { start_s = 2, end_s = 1 }\n");
        assert!(e.contains("`window` = 2:1"), "{e}");
        let e = err("objective = \"quartic\"\n");
        assert!(e.contains("quartic"), "{e}");
        let e = err("[motion]\ncutoff_hz = -1\n");
        assert!(
            e.contains("motion.cutoff_hz") || e.contains("cutoff"),
            "{e}"
        );
        assert!(from_str("{\"thta\": 1}", Format::Json, "t.json")
            .expect_err("unknown")
            .to_string()
            .contains("thta"));
    }

    #[test]
    fn paths_are_relative_to_the_files_folder() {
        let dir = std::env::temp_dir().join(format!("shoulderlab-scenario-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("dir");
        let path = dir.join("case.toml");
        let s = Scenario {
            file: Some(dir.join("trial.trc")),
            ..Scenario::default()
        };
        to_file(&s, &path, false).expect("writes");
        let text = std::fs::read_to_string(&path).expect("reads");
        assert!(text.contains("file = \"trial.trc\""), "{text}");
        assert_eq!(from_file(&path).expect("reads"), s);
        assert!(to_file(&s, &path, false)
            .expect_err("exists")
            .to_string()
            .contains("exists"));
        to_file(&s, &path, true).expect("replaces");
        let over_input = Scenario {
            file: Some(path.clone()),
            ..Scenario::default()
        };
        assert!(to_file(&over_input, &path, true)
            .expect_err("an input")
            .to_string()
            .contains("input"));
        assert!(from_file(&dir.join("case.yaml"))
            .expect_err("format")
            .to_string()
            .contains(".toml or .json"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
