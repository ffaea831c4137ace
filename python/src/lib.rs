//! `shoulderlab._native`: the ShoulderLab library (`shoulderlab`, without its GUI crates) for
//! Python. The package `shoulderlab` (python/shoulderlab/) re-exports it; its type stubs are
//! python/shoulderlab/__init__.pyi and docs/python.md is the user's guide.
//!
//! Every computation goes through the library's own entry points, as the command line's do,
//! so that a result is the command line's bit for bit: [`Scenario`] holds a
//! `shoulderlab::scenario::Scenario` (validated with its messages), [`solve`] is
//! `Scenario::pipeline` and `Pipeline::take_evaluation` (as `shoulderlab run`), [`pose`] the
//! static posture of `shoulderlab pose`, [`envelope`] `envelope::compute_envelope` (as
//! `shoulderlab envelope`), [`study`] `study::dissertation_study_shard` (as `shoulderlab
//! study`). The GIL is released while the library computes (`Python::detach`), so Python
//! threads (and Dask's threaded workers) run in parallel.

use std::path::PathBuf;

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::{PyImportError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use shoulderlab::analysis::exertion::TimeWindow;
use shoulderlab::envelope::{compute_envelope, EnvelopeGrid, EnvelopeProgress, GridAxis};
use shoulderlab::equilibrium::{Axis, Joint, Unknown};
use shoulderlab::export::static_hold::StaticHoldReport;
use shoulderlab::export::{element_stem, envelope_csv, write_trial_files, Writer};
use shoulderlab::model::asset::{ModelAsset, ELEMENT_NAMES, N_ELEMENTS};
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::{LandmarkMap, LengthUnit, MarkerData, Motion as LabMotion};
use shoulderlab::pipeline::{
    percent_capable, Evaluation, MotionSource, PercentCapable, Pipeline, PopulationSpec,
};
use shoulderlab::scenario::file::{Format, ScenarioDocument, ScenarioFileError};
use shoulderlab::scenario::{
    parse_alpha_c, parse_objective, parse_solver, subject_preset, HandForce, Load, Scenario as Sc,
};
use shoulderlab::study::{
    dissertation_condition_count, dissertation_study_shard, left_out_note, merge_parts, part_table,
    population_for_study, population_label, table, PopulationSex, Shard, StudySpec,
};

pyo3::create_exception!(
    shoulderlab,
    ShoulderLabError,
    pyo3::exceptions::PyException,
    "An error of ShoulderLab: a file that cannot be read or written, a model that cannot be \
     evaluated. The message is the command line's."
);
pyo3::create_exception!(
    shoulderlab,
    ScenarioError,
    PyValueError,
    "A scenario the model cannot use (a field out of range, a name that is not a choice): the \
     message names the field, the value and what to do, as the command line's does."
);

/// A library error as [`ShoulderLabError`], with its causes (as the command line prints them).
fn lib_err(e: impl std::error::Error) -> PyErr {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let c_text = c.to_string();
        if !text.contains(&c_text) {
            text.push_str(": ");
            text.push_str(&c_text);
        }
        cause = c.source();
    }
    ShoulderLabError::new_err(text)
}

/// A scenario's error as [`ScenarioError`].
fn scenario_err(e: impl std::fmt::Display) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

/// A serde value as Python objects (through `json.loads`: dicts, lists, floats; NaN is None).
fn to_py<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Python objects as a serde value (through `json.dumps`).
fn from_py<T: serde::de::DeserializeOwned>(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<T> {
    let text: String = obj
        .py()
        .import("json")?
        .call_method1("dumps", (obj,))?
        .extract()?;
    serde_json::from_str(&text).map_err(|e| ScenarioError::new_err(format!("{what}: {e}")))
}

/// A load: `"25%"`, `"2.4kg"` (as on the command line) or a number of kilograms.
fn load_of(obj: &Bound<'_, PyAny>) -> PyResult<Load> {
    let load = if let Ok(text) = obj.extract::<String>() {
        text.parse::<Load>().map_err(scenario_err)?
    } else if let Ok(kg) = obj.extract::<f64>() {
        Load::Kg(kg)
    } else {
        return Err(ScenarioError::new_err(
            "load: give kilograms (2.4 or \"2.4kg\") or percent of strength (\"25%\")",
        ));
    };
    load.validate().map_err(scenario_err)?;
    Ok(load)
}

/// A subject: a preset name, or a dict of its fields (`name`, `sex`, `stature_m`, `mass_kg`,
/// `strength_nm`; the missing ones from the preset `name` or the mean male).
fn subject_of(obj: &Bound<'_, PyAny>) -> PyResult<Subject> {
    if let Ok(name) = obj.extract::<String>() {
        return subject_preset(&name).map_err(scenario_err);
    }
    let d = obj.cast::<PyDict>().map_err(|_| {
        ScenarioError::new_err("subject: give a preset name (\"male-mean\") or a dict of measures")
    })?;
    let base = match d.get_item("name")? {
        Some(n) => {
            let name: String = n.extract()?;
            Subject::preset(&name).unwrap_or(Subject {
                name,
                ..Subject::male_mean()
            })
        }
        None => Subject {
            name: "custom".into(),
            ..Subject::male_mean()
        },
    };
    let merged = to_py(obj.py(), &base)?;
    let merged = merged.cast::<PyDict>()?;
    merged.update(d.as_mapping())?;
    let s: Subject = from_py(merged.as_any(), "subject")?;
    s.validate().map_err(scenario_err)?;
    Ok(s)
}

/// Three numbers.
fn vec3_of(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<[f64; 3]> {
    let v: Vec<f64> = obj
        .extract()
        .map_err(|_| ScenarioError::new_err(format!("{what}: give three numbers (x, y, z)")))?;
    <[f64; 3]>::try_from(v)
        .map_err(|_| ScenarioError::new_err(format!("{what}: give three numbers (x, y, z)")))
}

/// Motion read or given in memory: the model's landmark trajectories (lab frame, metres),
/// from a file (`Motion.from_file`) or numpy arrays (`Motion.from_arrays`, time on the first
/// axis as kineticstoolkit holds them).
#[pyclass(module = "shoulderlab", name = "Motion", frozen)]
#[derive(Clone)]
pub struct Motion {
    motion: LabMotion,
    gaps: Vec<String>,
    implausible: Vec<String>,
}

fn landmark_map(landmarks: Option<PathBuf>) -> PyResult<LandmarkMap> {
    match landmarks {
        Some(p) => LandmarkMap::from_config_file(&p).map_err(lib_err),
        None => Ok(LandmarkMap::default()),
    }
}

#[pymethods]
impl Motion {
    /// Read a TRC, C3D or CSV motion file as `shoulderlab run FILE` does.
    #[staticmethod]
    #[pyo3(signature = (path, *, landmarks=None, max_gap_frames=shoulderlab::motion::DEFAULT_MAX_GAP_FRAMES))]
    fn from_file(
        py: Python<'_>,
        path: PathBuf,
        landmarks: Option<PathBuf>,
        max_gap_frames: usize,
    ) -> PyResult<Self> {
        let map = landmark_map(landmarks)?;
        let loaded = py
            .detach(|| shoulderlab::motion::load_motion_file(&path, &map, max_gap_frames))
            .map_err(lib_err)?;
        Ok(Self::of(loaded))
    }

    /// Marker trajectories as arrays: `time` [frames] in seconds, strictly increasing;
    /// `markers` a dict of marker name → [frames × 3] (or × 4, homogeneous, the fourth column
    /// ignored) in `unit` (m, cm or mm), NaN for a missing sample. The marker names are mapped
    /// to the model's landmarks as a file's are (`landmarks`: a TOML map, as `--landmarks`),
    /// gaps up to `max_gap_frames` filled. `rate_hz`: the sample rate, by default 1 / the
    /// mean step of `time` (as a CSV file's).
    #[staticmethod]
    #[pyo3(signature = (time, markers, *, unit="m", rate_hz=None, landmarks=None, max_gap_frames=shoulderlab::motion::DEFAULT_MAX_GAP_FRAMES, name="arrays"))]
    #[allow(clippy::too_many_arguments)]
    fn from_arrays(
        py: Python<'_>,
        time: PyReadonlyArray1<'_, f64>,
        markers: &Bound<'_, PyDict>,
        unit: &str,
        rate_hz: Option<f64>,
        landmarks: Option<PathBuf>,
        max_gap_frames: usize,
        name: &str,
    ) -> PyResult<Self> {
        let unit = match unit {
            "m" => LengthUnit::M,
            "cm" => LengthUnit::Cm,
            "mm" => LengthUnit::Mm,
            _ => {
                return Err(ScenarioError::new_err(format!(
                    "unit {unit:?}: use m, cm or mm"
                )))
            }
        };
        let times_s: Vec<f64> = time.as_array().iter().copied().collect();
        let n = times_s.len();
        let mut data = MarkerData {
            source: name.to_string(),
            sample_rate_hz: rate_hz.unwrap_or(match (times_s.first(), times_s.last()) {
                (Some(a), Some(b)) if n > 1 && b > a => 1.0 / ((b - a) / (n - 1) as f64),
                _ => f64::NAN,
            }),
            times_s,
            markers: Default::default(),
        };
        for (k, v) in markers.iter() {
            let marker: String = k.extract()?;
            let arr: PyReadonlyArray2<'_, f64> = v.extract().map_err(|_| {
                ScenarioError::new_err(format!(
                    "{name}: marker {marker}: give a float array of [frames × 3] (x, y, z)"
                ))
            })?;
            let a = arr.as_array();
            if a.nrows() != n || !(a.ncols() == 3 || a.ncols() == 4) {
                return Err(ScenarioError::new_err(format!(
                    "{name}: marker {marker} has shape {:?}; give [frames × 3] (or × 4) with \
                     frames = len(time) = {n}",
                    a.shape()
                )));
            }
            let s = unit.to_metres();
            let t = a
                .rows()
                .into_iter()
                .map(|r| {
                    let p = shoulderlab::math::Vec3::new(r[0] * s, r[1] * s, r[2] * s);
                    (p.iter().all(|c| c.is_finite())).then_some(p)
                })
                .collect();
            data.markers.insert(marker, t);
        }
        let map = landmark_map(landmarks)?;
        let loaded = py
            .detach(|| shoulderlab::motion::load_marker_data(data, &map, max_gap_frames))
            .map_err(lib_err)?;
        Ok(Self::of(loaded))
    }

    /// Sample times [s].
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.motion.times_s.clone().into_pyarray(py)
    }

    /// Sample rate [Hz].
    #[getter]
    fn sample_rate_hz(&self) -> f64 {
        self.motion.sample_rate_hz
    }

    /// Model landmark → [frames × 3] trajectory [m], lab frame.
    #[getter]
    fn landmarks<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, t) in &self.motion.landmarks {
            d.set_item(name, rows3(py, t.iter().map(|p| [p.x, p.y, p.z])))?;
        }
        Ok(d)
    }

    /// The gaps that were filled, one sentence each.
    #[getter]
    fn gaps(&self) -> Vec<String> {
        self.gaps.clone()
    }

    /// Markers implausibly far from the others, one sentence each (the command line refuses
    /// such a file unless --allow-implausible).
    #[getter]
    fn implausible(&self) -> Vec<String> {
        self.implausible.clone()
    }

    fn __len__(&self) -> usize {
        self.motion.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Motion({:?}, {} frames at {} Hz, landmarks {})",
            self.motion.source,
            self.motion.len(),
            self.motion.sample_rate_hz,
            self.motion
                .landmarks
                .keys()
                .cloned()
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

impl Motion {
    fn of(l: shoulderlab::motion::LoadedMotion) -> Self {
        Self {
            motion: l.motion,
            gaps: l
                .gaps
                .filled
                .iter()
                .map(|g| {
                    format!(
                        "{}: {} frames filled from frame {} (linear interpolation)",
                        g.marker,
                        g.frames,
                        g.start_index + 1
                    )
                })
                .collect(),
            implausible: l.implausible,
        }
    }
}

/// [rows × 3] array.
fn rows3<'py>(py: Python<'py>, rows: impl Iterator<Item = [f64; 3]>) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.flatten().collect();
    let n = flat.len() / 3;
    Array2::from_shape_vec((n, 3), flat)
        .unwrap_or_else(|_| Array2::zeros((0, 3)))
        .into_pyarray(py)
}

/// One scenario: everything that defines a trial (the library's `Scenario`), with keyword
/// arguments mirroring it; validated on construction (a [`ScenarioError`] otherwise).
#[pyclass(module = "shoulderlab", name = "Scenario", frozen)]
#[derive(Clone)]
pub struct Scenario {
    inner: Sc,
    /// Motion given in memory (`motion=Motion`), instead of a file.
    motion: Option<LabMotion>,
}

#[pymethods]
impl Scenario {
    /// Keyword arguments (all optional; the rest from the default scenario: mean male,
    /// forward reach azimuth 0°, elevation 35°, 85 % of reach, 25 % of strength, ϑ = 1):
    /// `subject` (preset name or dict of measures) and the measures `stature_m`, `mass_kg`,
    /// `strength_nm`, `sex` over it; `target` (azimuth°, elevation°, distance %) or `azimuth`,
    /// `elevation`, `distance`; `motion` (a path or a `Motion`), `landmarks`,
    /// `max_gap_frames`, `cutoff_hz` (None: already filtered), `window` (start, end) [s];
    /// `load` ("25%", "2kg" or kg), `hand_force` (fx, fy, fz) [N, lab]; `theta`,
    /// `objective`, `disable` (Appendix F numbers), `bound_scale`, `dynamic`, `alpha_c`,
    /// `solver`.
    #[new]
    #[pyo3(signature = (*, subject=None, stature_m=None, mass_kg=None, strength_nm=None, sex=None, target=None, azimuth=None, elevation=None, distance=None, motion=None, landmarks=None, max_gap_frames=None, cutoff_hz=CutoffArg::Default, window=None, load=None, hand_force=None, theta=None, objective=None, disable=None, bound_scale=None, dynamic=None, alpha_c=None, solver=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        subject: Option<&Bound<'_, PyAny>>,
        stature_m: Option<f64>,
        mass_kg: Option<f64>,
        strength_nm: Option<f64>,
        sex: Option<&str>,
        target: Option<(f64, f64, f64)>,
        azimuth: Option<f64>,
        elevation: Option<f64>,
        distance: Option<f64>,
        motion: Option<&Bound<'_, PyAny>>,
        landmarks: Option<PathBuf>,
        max_gap_frames: Option<usize>,
        cutoff_hz: CutoffArg,
        window: Option<(f64, f64)>,
        load: Option<&Bound<'_, PyAny>>,
        hand_force: Option<&Bound<'_, PyAny>>,
        theta: Option<f64>,
        objective: Option<&str>,
        disable: Option<Vec<usize>>,
        bound_scale: Option<f64>,
        dynamic: Option<bool>,
        alpha_c: Option<&str>,
        solver: Option<&str>,
    ) -> PyResult<Self> {
        let mut s = Self {
            inner: Sc::default(),
            motion: None,
        };
        s.apply(Changes {
            subject,
            stature_m,
            mass_kg,
            strength_nm,
            sex,
            target,
            azimuth,
            elevation,
            distance,
            motion,
            landmarks,
            max_gap_frames,
            cutoff_hz,
            window,
            load,
            hand_force,
            theta,
            objective,
            disable,
            bound_scale,
            dynamic,
            alpha_c,
            solver,
        })?;
        Ok(s)
    }

    /// A copy with these fields changed (the same keyword arguments as the constructor).
    #[pyo3(signature = (*, subject=None, stature_m=None, mass_kg=None, strength_nm=None, sex=None, target=None, azimuth=None, elevation=None, distance=None, motion=None, landmarks=None, max_gap_frames=None, cutoff_hz=CutoffArg::Default, window=None, load=None, hand_force=None, theta=None, objective=None, disable=None, bound_scale=None, dynamic=None, alpha_c=None, solver=None))]
    #[allow(clippy::too_many_arguments)]
    fn replace(
        &self,
        subject: Option<&Bound<'_, PyAny>>,
        stature_m: Option<f64>,
        mass_kg: Option<f64>,
        strength_nm: Option<f64>,
        sex: Option<&str>,
        target: Option<(f64, f64, f64)>,
        azimuth: Option<f64>,
        elevation: Option<f64>,
        distance: Option<f64>,
        motion: Option<&Bound<'_, PyAny>>,
        landmarks: Option<PathBuf>,
        max_gap_frames: Option<usize>,
        cutoff_hz: CutoffArg,
        window: Option<(f64, f64)>,
        load: Option<&Bound<'_, PyAny>>,
        hand_force: Option<&Bound<'_, PyAny>>,
        theta: Option<f64>,
        objective: Option<&str>,
        disable: Option<Vec<usize>>,
        bound_scale: Option<f64>,
        dynamic: Option<bool>,
        alpha_c: Option<&str>,
        solver: Option<&str>,
    ) -> PyResult<Self> {
        let mut s = self.clone();
        s.apply(Changes {
            subject,
            stature_m,
            mass_kg,
            strength_nm,
            sex,
            target,
            azimuth,
            elevation,
            distance,
            motion,
            landmarks,
            max_gap_frames,
            cutoff_hz,
            window,
            load,
            hand_force,
            theta,
            objective,
            disable,
            bound_scale,
            dynamic,
            alpha_c,
            solver,
        })?;
        Ok(s)
    }

    /// The scenario as a dict: its versioned scenario document (the keys of a scenario file
    /// and of the summary JSON's `scenario` block; docs/scenario.md).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &ScenarioDocument::from(&self.inner))
    }

    /// A scenario from a dict of its document ([`Scenario::to_dict`]); every key checked as a
    /// scenario file's.
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text: String = d
            .py()
            .import("json")?
            .call_method1("dumps", (d,))?
            .extract()?;
        Self::from_document(&text, "scenario dict")
    }

    /// Read a scenario file (`.toml` or `.json`, the versioned document of docs/scenario.md;
    /// its motion file and landmark map relative to the file's folder), or the
    /// `summary.json` of `shoulderlab run --out` (its `scenario` block).
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let name = path.display().to_string();
        if Format::of_path(&path) == Some(Format::Json) {
            let text = std::fs::read_to_string(&path).map_err(|e| {
                ShoulderLabError::new_err(format!("{name}: cannot read the scenario file: {e}"))
            })?;
            if let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) {
                if let (Some(block), Some(_)) = (v.get("scenario"), v.get("summary")) {
                    let mut s = Self::from_document(&block.to_string(), &name)?;
                    // Paths as the summary wrote them, relative to its folder.
                    s.inner = resolve_beside(s.inner, &path);
                    return Ok(s);
                }
            }
        }
        let inner = shoulderlab::scenario::file::from_file(&path).map_err(file_err)?;
        Ok(Self {
            inner,
            motion: None,
        })
    }

    /// Write the scenario file (`.toml` or `.json` by the extension; paths inside the file's
    /// folder written relative to it) through the library's writer, as the command line
    /// does: never over an input, an existing file only with `force`.
    #[pyo3(signature = (path, *, force=false))]
    fn to_file(&self, path: PathBuf, force: bool) -> PyResult<()> {
        if self.motion.is_some() {
            return Err(ScenarioError::new_err(
                "a scenario with motion from arrays cannot be written to a file: write the \
                 motion to a file (TRC, CSV) and give its path as motion=",
            ));
        }
        let format = shoulderlab::scenario::file::format_of(&path).map_err(file_err)?;
        let text = shoulderlab::scenario::file::to_string(
            &shoulderlab::scenario::file::relative_to_file(&self.inner, &path),
            format,
        );
        let writer = Writer::new(force).protect_all(
            self.inner
                .file
                .iter()
                .chain(self.inner.motion_options.landmarks.iter())
                .map(PathBuf::as_path),
        );
        writer.write(&path, text.as_bytes()).map_err(lib_err)
    }

    /// The command line that repeats this scenario (`shoulderlab run …`), or None where it
    /// cannot say it (an edited subject, motion from arrays).
    #[getter]
    fn command_line(&self) -> Option<String> {
        if self.motion.is_some() {
            return None;
        }
        Some(self.inner.command_line())
    }

    /// The subject as a dict.
    #[getter]
    fn subject<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.inner.subject)
    }

    /// Stability multiplier ϑ.
    #[getter]
    fn theta(&self) -> f64 {
        self.inner.theta
    }

    /// The hand load as the command line writes it ("25%", "2.4kg").
    #[getter]
    fn load(&self) -> String {
        self.inner.load.to_string()
    }

    /// Target (azimuth°, elevation°, distance %).
    #[getter]
    fn target(&self) -> (f64, f64, f64) {
        let t = self.inner.target;
        (t.azimuth_deg, t.elevation_deg, t.distance_pct)
    }

    /// External hand force [N], lab frame.
    #[getter]
    fn hand_force(&self) -> (f64, f64, f64) {
        let [x, y, z] = self.inner.hand_force.lab_n;
        (x, y, z)
    }

    /// The Appendix F numbers of the disabled elements.
    #[getter]
    fn disabled(&self) -> Vec<usize> {
        self.inner.disabled_numbers()
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner && self.motion == other.motion
    }

    fn __repr__(&self) -> String {
        match self.command_line() {
            Some(c) => format!("Scenario(<{c}>)"),
            None => format!(
                "Scenario({})",
                serde_json::to_string(&self.inner).unwrap_or_default()
            ),
        }
    }
}

/// `cutoff_hz`: not given, None (already filtered), or a frequency.
#[derive(Clone, Copy)]
pub enum CutoffArg {
    Default,
    Given(Option<f64>),
}

impl<'a, 'py> FromPyObject<'a, 'py> for CutoffArg {
    type Error = PyErr;
    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if obj.is_none() {
            return Ok(CutoffArg::Given(None));
        }
        Ok(CutoffArg::Given(Some(obj.extract::<f64>()?)))
    }
}

/// The constructor's keyword arguments.
struct Changes<'a, 'py> {
    subject: Option<&'a Bound<'py, PyAny>>,
    stature_m: Option<f64>,
    mass_kg: Option<f64>,
    strength_nm: Option<f64>,
    sex: Option<&'a str>,
    target: Option<(f64, f64, f64)>,
    azimuth: Option<f64>,
    elevation: Option<f64>,
    distance: Option<f64>,
    motion: Option<&'a Bound<'py, PyAny>>,
    landmarks: Option<PathBuf>,
    max_gap_frames: Option<usize>,
    cutoff_hz: CutoffArg,
    window: Option<(f64, f64)>,
    load: Option<&'a Bound<'py, PyAny>>,
    hand_force: Option<&'a Bound<'py, PyAny>>,
    theta: Option<f64>,
    objective: Option<&'a str>,
    disable: Option<Vec<usize>>,
    bound_scale: Option<f64>,
    dynamic: Option<bool>,
    alpha_c: Option<&'a str>,
    solver: Option<&'a str>,
}

/// A scenario file's error: reading or writing it a [`ShoulderLabError`], its content a
/// [`ScenarioError`]; the message names the file.
fn file_err(e: ScenarioFileError) -> PyErr {
    match e {
        ScenarioFileError::Read { .. } | ScenarioFileError::Write { .. } => {
            ShoulderLabError::new_err(e.to_string())
        }
        _ => ScenarioError::new_err(e.to_string()),
    }
}

/// `s`'s relative motion file and landmark map read from `file`'s folder.
fn resolve_beside(mut s: Sc, file: &std::path::Path) -> Sc {
    if let Some(dir) = file.parent().filter(|d| !d.as_os_str().is_empty()) {
        for p in s
            .file
            .iter_mut()
            .chain(s.motion_options.landmarks.iter_mut())
        {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        }
    }
    s
}

impl Scenario {
    /// A scenario from a JSON document's text (every key checked).
    fn from_document(text: &str, origin: &str) -> PyResult<Self> {
        let inner =
            shoulderlab::scenario::file::from_str(text, Format::Json, origin).map_err(file_err)?;
        Ok(Self {
            inner,
            motion: None,
        })
    }

    fn apply(&mut self, c: Changes<'_, '_>) -> PyResult<()> {
        let s = &mut self.inner;
        if let Some(sub) = c.subject {
            s.subject = subject_of(sub)?;
        }
        let edited = c.stature_m.is_some()
            || c.mass_kg.is_some()
            || c.strength_nm.is_some()
            || c.sex.is_some();
        if let Some(v) = c.stature_m {
            s.subject.stature_m = v;
        }
        if let Some(v) = c.mass_kg {
            s.subject.mass_kg = v;
        }
        if let Some(v) = c.strength_nm {
            s.subject.strength_nm = v;
        }
        if let Some(v) = c.sex {
            s.subject.sex = from_py_str(v, "sex", "male or female")?;
        }
        if edited && Subject::preset(&s.subject.name).as_ref() != Some(&s.subject) {
            // An edited preset is not that preset any more (its name would say it is).
            if Subject::preset(&s.subject.name).is_some() {
                s.subject.name = format!("{} (edited)", s.subject.name);
            }
        }
        if let Some((a, e, d)) = c.target {
            s.target.azimuth_deg = a;
            s.target.elevation_deg = e;
            s.target.distance_pct = d;
        }
        if let Some(a) = c.azimuth {
            s.target.azimuth_deg = a;
        }
        if let Some(e) = c.elevation {
            s.target.elevation_deg = e;
        }
        if let Some(d) = c.distance {
            s.target.distance_pct = d;
        }
        if c.target.is_some()
            || c.azimuth.is_some()
            || c.elevation.is_some()
            || c.distance.is_some()
        {
            // A target means the synthesized reach.
            s.file = None;
            self.motion = None;
        }
        if let Some(m) = c.motion {
            if let Ok(m) = m.cast::<Motion>() {
                self.motion = Some(m.get().motion.clone());
                s.file = None;
            } else if m.is_none() {
                self.motion = None;
                s.file = None;
            } else {
                let p: PathBuf = m.extract().map_err(|_| {
                    ScenarioError::new_err("motion: give a file path or a shoulderlab.Motion")
                })?;
                s.file = Some(p);
                self.motion = None;
            }
        }
        if let Some(l) = c.landmarks {
            s.motion_options.landmarks = Some(l);
        }
        if let Some(g) = c.max_gap_frames {
            s.motion_options.max_gap_frames = g;
        }
        if let CutoffArg::Given(hz) = c.cutoff_hz {
            if let Some(v) = hz {
                if !(v.is_finite() && v > 0.0) {
                    return Err(ScenarioError::new_err(format!(
                        "cutoff_hz = {v}: give a frequency in Hz above 0 (e.g. 6), or None for \
                         landmarks that are already filtered"
                    )));
                }
            }
            s.motion_options.cutoff_hz = hz;
        }
        if let Some((a, b)) = c.window {
            s.window = Some(TimeWindow::new(a, b).map_err(scenario_err)?);
        }
        if let Some(l) = c.load {
            s.load = load_of(l)?;
        }
        if let Some(f) = c.hand_force {
            let [x, y, z] = vec3_of(f, "hand_force")?;
            s.hand_force = HandForce::new(x, y, z);
        }
        if let Some(t) = c.theta {
            s.theta = t;
        }
        if let Some(o) = c.objective {
            s.objective = parse_objective(o).map_err(scenario_err)?;
        }
        if let Some(d) = c.disable {
            s.disabled = vec![false; N_ELEMENTS];
            s.disable_elements(&d).map_err(scenario_err)?;
        }
        if let Some(b) = c.bound_scale {
            s.bound_scale = b;
        }
        if let Some(d) = c.dynamic {
            s.dynamic = d;
        }
        if let Some(a) = c.alpha_c {
            s.alpha_c = parse_alpha_c(a).map_err(scenario_err)?;
        }
        if let Some(v) = c.solver {
            s.solver = parse_solver(v).map_err(scenario_err)?;
        }
        check_ranges(s)?;
        s.validate().map_err(scenario_err)
    }

    /// The pipeline this scenario defines (motion from arrays replacing the file).
    fn pipeline(&self) -> PyResult<Pipeline> {
        let mut trial = self.inner.trial().map_err(scenario_err)?;
        if let Some(m) = &self.motion {
            trial.source = MotionSource::Motion(m.clone());
        }
        let mut p = Pipeline::new(trial).map_err(lib_err)?;
        p.solve_options = self.inner.solve_options();
        Ok(p)
    }
}

/// Every value of `s` in its accepted range, the check the command line makes (the scenario
/// file's ranges, `shoulderlab::scenario::ranges`), the value named by its keyword: the message
/// is the command line's with `--theta` written `theta`.
fn check_ranges(s: &Sc) -> PyResult<()> {
    match ScenarioDocument::from(s).to_scenario() {
        Ok(_) => Ok(()),
        Err(e) => {
            let keyword = match e.key.as_str() {
                "target.azimuth_deg" => "azimuth",
                "target.elevation_deg" => "elevation",
                "target.distance_pct" => "distance",
                "subject.name" => "subject",
                "hand_force_n" => "hand_force",
                "motion.cutoff_hz" => "cutoff_hz",
                other => other.rsplit('.').next().unwrap_or(other),
            };
            let value = e.value.map(|v| format!(" {v}")).unwrap_or_default();
            Err(ScenarioError::new_err(format!(
                "{keyword}{value}: {}",
                e.message
            )))
        }
    }
}

fn from_py_str<T: serde::de::DeserializeOwned>(
    text: &str,
    field: &str,
    choices: &str,
) -> PyResult<T> {
    serde_json::from_value(serde_json::Value::String(text.to_string()))
        .map_err(|_| ScenarioError::new_err(format!("{field} {text:?}: use {choices}")))
}

/// A solved trial: numpy arrays over its frames, the per-trial summary, the element names.
/// Values of a frame that is not solved (its `status`) are NaN.
#[pyclass(module = "shoulderlab", name = "Result", frozen)]
pub struct TrialResult {
    scenario: Sc,
    eval: Evaluation,
    /// `shoulderlab pose --json`'s report, for a posture.
    report: Option<String>,
    /// Percent capable of the posture (docs/model.md §8.2), for a posture.
    capable: Option<PercentCapable>,
}

impl TrialResult {
    fn solved_rows<'py>(
        &self,
        py: Python<'py>,
        cols: usize,
        f: impl Fn(&shoulderlab::pipeline::FrameResult, usize) -> f64,
    ) -> Bound<'py, PyArray2<f64>> {
        let n = self.eval.frames.len();
        let mut flat = Vec::with_capacity(n * cols);
        for fr in &self.eval.frames {
            let ok = fr.status.is_solved();
            for k in 0..cols {
                flat.push(if ok { f(fr, k) } else { f64::NAN });
            }
        }
        Array2::from_shape_vec((n, cols), flat)
            .unwrap_or_else(|_| Array2::zeros((0, cols)))
            .into_pyarray(py)
    }

    fn contact<'py>(&self, py: Python<'py>, joint: Joint) -> Bound<'py, PyArray2<f64>> {
        let axes = [Axis::X, Axis::Y, Axis::Z];
        self.solved_rows(py, 3, |f, k| f.x[Unknown::Contact(joint, axes[k]).index()])
    }
}

#[pymethods]
impl TrialResult {
    /// Percent capable of a posture (`pose`; docs/model.md §8.2): a dict with `female` and
    /// `male`, each `{"subjects", "capable", "excluded", "percent"}` (`percent` None when no
    /// subject was counted), and `population` (`n` per sex, `seed`); None for a trial or with
    /// `population=0`.
    #[getter]
    fn capable<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(c) = &self.capable else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        for (name, share) in [("female", c.female), ("male", c.male)] {
            let s = PyDict::new(py);
            s.set_item("subjects", share.subjects)?;
            s.set_item("capable", share.capable)?;
            s.set_item("excluded", share.excluded)?;
            s.set_item("percent", share.percent())?;
            d.set_item(name, s)?;
        }
        let pop = PyDict::new(py);
        pop.set_item("n", c.population.n)?;
        pop.set_item("seed", c.population.seed)?;
        d.set_item("population", pop)?;
        Ok(Some(d))
    }

    /// Sample times [s], [frames].
    #[getter]
    fn time<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.eval.times_s.clone().into_pyarray(py)
    }

    /// Element forces [N], [frames × 38] (Appendix F order).
    #[getter]
    fn forces_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.solved_rows(py, N_ELEMENTS, |f, k| f.x[k])
    }

    /// nMFP (f / F_max, a fraction), [frames × 38].
    #[getter]
    fn nmfp<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.solved_rows(py, N_ELEMENTS, |f, k| f.nmfp[k])
    }

    /// Resultant shoulder torque [N·m] of the dynamic loads, [frames].
    #[getter]
    fn shoulder_torque_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d = &self.eval.dynamics.dynamic_loads;
        d.iter()
            .map(|l| l.shoulder_torque_nm)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Resultant shoulder torque [N·m] of the static loads, [frames].
    #[getter]
    fn static_shoulder_torque_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d = &self.eval.dynamics.static_loads;
        d.iter()
            .map(|l| l.shoulder_torque_nm)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Shoulder moment of the dynamic loads [N·m], lab frame, [frames × 3].
    #[getter]
    fn shoulder_moment_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let d = &self.eval.dynamics.dynamic_loads;
        rows3(
            py,
            d.iter().map(|l| {
                let m = l.shoulder.moment_lab;
                [m.x, m.y, m.z]
            }),
        )
    }

    /// External elbow flexion torque [N·m] (dynamic loads), [frames].
    #[getter]
    fn elbow_flexion_torque_nm<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let d = &self.eval.dynamics.dynamic_loads;
        d.iter()
            .map(|l| l.elbow_flexion_torque_nm)
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// GH contact force G [N] (scapula on humerus), lab frame, [frames × 3].
    #[getter]
    fn gh_contact_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.contact(py, Joint::Gh)
    }

    /// AC contact force [N] (clavicle on scapula), lab frame, [frames × 3].
    #[getter]
    fn ac_contact_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.contact(py, Joint::Ac)
    }

    /// SC contact force [N] (thorax on clavicle), lab frame, [frames × 3].
    #[getter]
    fn sc_contact_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.contact(py, Joint::Sc)
    }

    /// Force of the humeral head on the glenoid [N]: (compression, superior shear, anterior
    /// shear), [frames × 3].
    #[getter]
    fn gh_force_glenoid_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.solved_rows(py, 3, |f, k| f.gh_force_glenoid[k])
    }

    /// Relative equilibrium residual, [frames].
    #[getter]
    fn relative_residual<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.eval
            .frames
            .iter()
            .map(|f| {
                if f.status.is_solved() {
                    f.relative_residual
                } else {
                    f64::NAN
                }
            })
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// The solver's status of each frame (`Solved`, `AlmostSolved`, `Infeasible`, …), as in
    /// the frames CSV.
    #[getter]
    fn status(&self) -> Vec<String> {
        self.eval
            .frames
            .iter()
            .map(|f| format!("{:?}", f.status))
            .collect()
    }

    /// Whether each frame is solved, [frames] (bool).
    #[getter]
    fn solved<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        self.eval
            .frames
            .iter()
            .map(|f| f.status.is_solved())
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// The reach phase of each frame (synthesized reaches), else None.
    #[getter]
    fn phase(&self) -> Option<Vec<String>> {
        self.eval.phases.as_ref().map(|p| {
            p.iter()
                .map(|ph| {
                    serde_json::to_value(ph)
                        .ok()
                        .and_then(|v| v.as_str().map(str::to_string))
                        .unwrap_or_default()
                })
                .collect()
        })
    }

    /// The 38 element names (Appendix F order).
    #[getter]
    fn element_names(&self) -> Vec<&'static str> {
        ELEMENT_NAMES.to_vec()
    }

    /// The Appendix F numbers, 1–38.
    #[getter]
    fn element_numbers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        (1..=N_ELEMENTS as i64).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Maximum isometric force of each element [N] (the bounds used), [38].
    #[getter]
    fn fmax_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.eval.fmax_n.clone().into_pyarray(py)
    }

    /// The per-trial summary (as the summary JSON's `summary` block; None for a value no
    /// solved frame gives).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(py, &self.eval.summary)
    }

    /// The whole summary document, as `shoulderlab run --out` writes summary.json.
    fn summary_json<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_py(
            py,
            &shoulderlab::export::trial::summary_json(&self.scenario, &self.eval),
        )
    }

    /// The scenario it was solved for.
    #[getter]
    fn scenario(&self) -> Scenario {
        Scenario {
            inner: self.scenario.clone(),
            motion: None,
        }
    }

    /// For a posture ([`pose`]): `shoulderlab pose --json`'s report as a dict; else None.
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        match &self.report {
            Some(r) => Ok(Some(py.import("json")?.call_method1("loads", (r,))?)),
            None => Ok(None),
        }
    }

    /// Write the files of `shoulderlab run --out DIR` (frames.csv, summary.json, summary.csv,
    /// forces.sto) into `dir`, through the library's writer (as a set; existing files only
    /// with `force`).
    #[pyo3(signature = (dir, *, force=false))]
    fn write(&self, py: Python<'_>, dir: PathBuf, force: bool) -> PyResult<()> {
        let writer = Writer::new(force).protect_all(
            self.scenario
                .file
                .iter()
                .chain(self.scenario.motion_options.landmarks.iter())
                .map(PathBuf::as_path),
        );
        py.detach(|| -> Result<(), shoulderlab::export::WriteError> {
            writer.check_set(
                &dir,
                ["frames.csv", "summary.json", "summary.csv", "forces.sto"],
            )?;
            let mut set = writer.set(&dir)?;
            write_trial_files(&self.scenario, &self.eval, &mut set)?;
            set.commit()?;
            Ok(())
        })
        .map_err(lib_err)
    }

    /// A pandas DataFrame, one row per frame, with the frames CSV's columns (`time_s`,
    /// `phase`, `status`, `force_n_NN_name`, `nmfp_NN_name` (a fraction), the contact
    /// forces, the shoulder torques). Needs pandas.
    fn to_dataframe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pd = py
            .import("pandas")
            .map_err(|_| PyImportError::new_err("to_dataframe needs pandas: pip install pandas"))?;
        let cols = PyDict::new(py);
        cols.set_item("time_s", self.time(py))?;
        if let Some(p) = self.phase() {
            cols.set_item("phase", p)?;
        }
        cols.set_item("status", self.status())?;
        cols.set_item("relative_residual", self.relative_residual(py))?;
        cols.set_item("shoulder_torque_nm", self.shoulder_torque_nm(py))?;
        cols.set_item(
            "static_shoulder_torque_nm",
            self.static_shoulder_torque_nm(py),
        )?;
        cols.set_item("elbow_flexion_torque_nm", self.elbow_flexion_torque_nm(py))?;
        let n = self.eval.frames.len();
        let forces = self.forces_n(py);
        let nmfp = self.nmfp(py);
        let col = |a: &Bound<'py, PyArray2<f64>>, k: usize| -> PyResult<Bound<'py, PyAny>> {
            a.as_any().get_item((pyo3::types::PySlice::full(py), k))
        };
        for k in 0..N_ELEMENTS {
            cols.set_item(format!("force_n_{}", element_stem(k)), col(&forces, k)?)?;
        }
        for k in 0..N_ELEMENTS {
            cols.set_item(format!("nmfp_{}", element_stem(k)), col(&nmfp, k)?)?;
        }
        for (name, a) in [
            ("gh", self.gh_contact_n(py)),
            ("ac", self.ac_contact_n(py)),
            ("sc", self.sc_contact_n(py)),
        ] {
            for (k, ax) in ["x", "y", "z"].iter().enumerate() {
                cols.set_item(format!("{name}_contact_{ax}_n"), col(&a, k)?)?;
            }
        }
        let g = self.gh_force_glenoid_n(py);
        for (k, name) in [
            "gh_compression_n",
            "gh_superior_shear_n",
            "gh_anterior_shear_n",
        ]
        .iter()
        .enumerate()
        {
            cols.set_item(*name, col(&g, k)?)?;
        }
        debug_assert_eq!(self.eval.times_s.len(), n);
        pd.call_method1("DataFrame", (cols,))
    }

    fn __len__(&self) -> usize {
        self.eval.frames.len()
    }

    fn __repr__(&self) -> String {
        let s = &self.eval.summary;
        format!(
            "Result({} frames, {} not solved, shoulder torque / τS max {:.3})",
            self.eval.frames.len(),
            s.infeasible_frames,
            s.dynamic.max_fraction
        )
    }
}

/// Solve one scenario (as `shoulderlab run`), the GIL released meanwhile.
#[pyfunction]
fn solve(py: Python<'_>, scenario: &Scenario) -> PyResult<TrialResult> {
    let mut p = scenario.pipeline()?;
    // As `shoulderlab run`: each frame's geometry dropped once solved (the results are the
    // same).
    p.keep_geometry = false;
    let eval = py.detach(|| p.take_evaluation()).map_err(lib_err)?;
    Ok(TrialResult {
        scenario: scenario.inner.clone(),
        eval,
        report: None,
        capable: None,
    })
}

/// One posture held still against the static loads (`shoulderlab pose`): the static hold's
/// result (every frame the same posture) with `report`, the pose's JSON report.
#[pyfunction]
#[pyo3(signature = (*, plane=None, elevation=None, rotation=None, elbow=None, forearm=None, torso=None, subject=None, alpha_c=None, load=None, hand_force=None, theta=None, population=200, seed=1))]
#[allow(clippy::too_many_arguments)]
fn pose(
    py: Python<'_>,
    plane: Option<f64>,
    elevation: Option<f64>,
    rotation: Option<f64>,
    elbow: Option<f64>,
    forearm: Option<f64>,
    torso: Option<f64>,
    subject: Option<&Bound<'_, PyAny>>,
    alpha_c: Option<&str>,
    load: Option<&Bound<'_, PyAny>>,
    hand_force: Option<&Bound<'_, PyAny>>,
    theta: Option<f64>,
    population: usize,
    seed: u64,
) -> PyResult<TrialResult> {
    if population > 100_000 {
        return Err(ScenarioError::new_err(
            "population: at most 100000 subjects per sex (0: no percent capable)",
        ));
    }
    // As `shoulderlab pose`: the default scenario in posture mode, the arguments given over
    // it (the same defaults as the command line's), solved through the scenario's trial.
    let d = Sc::default();
    let mut posture = d.posture;
    for (value, field) in [
        (plane, &mut posture.plane_deg),
        (elevation, &mut posture.elevation_deg),
        (rotation, &mut posture.rotation_deg),
        (elbow, &mut posture.elbow_deg),
        (forearm, &mut posture.forearm_deg),
        (torso, &mut posture.torso_deg),
    ] {
        if let Some(v) = value {
            *field = v;
        }
    }
    let subject = match subject {
        Some(s) => subject_of(s)?,
        None => d.subject.clone(),
    };
    let alpha_c = match alpha_c {
        Some(a) => parse_alpha_c(a).map_err(scenario_err)?,
        None => d.alpha_c,
    };
    let load = match load {
        Some(l) => load_of(l)?,
        None => d.load,
    };
    let hand_force = match hand_force {
        Some(f) => {
            let [x, y, z] = vec3_of(f, "hand_force")?;
            HandForce::new(x, y, z)
        }
        None => d.hand_force,
    };
    let scenario = Sc {
        subject,
        mode: shoulderlab::scenario::Mode::Posture,
        posture,
        load,
        hand_force,
        theta: theta.unwrap_or(d.theta),
        alpha_c,
        ..d
    };
    scenario.validate().map_err(scenario_err)?;
    let trial = scenario.trial().map_err(scenario_err)?;
    let solve_options = scenario.solve_options();
    let (eval, report, capable) = py
        .detach(|| -> Result<_, shoulderlab::pipeline::PipelineError> {
            let mut pipeline = Pipeline::with_asset(trial, ModelAsset::default_asset()?)?;
            pipeline.solve_options = solve_options;
            let eval = pipeline.evaluate()?;
            // As `shoulderlab pose --population N --seed S`.
            let capable = match (population, &pipeline.trial().source) {
                (0, _) => None,
                (n, MotionSource::Posture(posture)) => Some(percent_capable(
                    &pipeline.model().asset,
                    posture,
                    pipeline.trial(),
                    &PopulationSpec {
                        n,
                        seed,
                        ..PopulationSpec::default()
                    },
                    &pipeline.solve_options,
                )?),
                _ => None,
            };
            let report = eval.geometry.first().map(|frame| {
                let hold =
                    StaticHoldReport::new(pipeline.trial(), &eval).map(|h| h.with_capable(capable));
                let r = shoulderlab::export::pose::PoseReport::new(pipeline.model(), frame)
                    .with_static_hold(hold);
                serde_json::to_string(&r).unwrap_or_default()
            });
            Ok((eval, report, capable))
        })
        .map_err(lib_err)?;
    Ok(TrialResult {
        scenario,
        eval,
        report,
        capable,
    })
}

/// The synthesized reach of a scenario (`shoulderlab reach`): a dict with `motion` (a
/// [`Motion`] of the model's landmarks), `target_point` [m], `d_max_m`, `torso_lean_deg`,
/// `torso_twist_deg`.
#[pyfunction]
fn reach<'py>(py: Python<'py>, scenario: &Scenario) -> PyResult<Bound<'py, PyDict>> {
    if scenario.inner.file.is_some() || scenario.motion.is_some() {
        return Err(ScenarioError::new_err(
            "reach: the scenario has a motion; give a target (azimuth, elevation, distance)",
        ));
    }
    let mut p = scenario.pipeline()?;
    let (motion, report) = py
        .detach(|| -> Result<_, shoulderlab::pipeline::PipelineError> {
            let report = p.motion_report()?.reach;
            Ok((p.motion()?.clone(), report))
        })
        .map_err(lib_err)?;
    let report =
        report.ok_or_else(|| PyRuntimeError::new_err("a synthesized reach reports its target"))?;
    let d = PyDict::new(py);
    d.set_item(
        "motion",
        Motion {
            motion,
            gaps: Vec::new(),
            implausible: Vec::new(),
        },
    )?;
    let t = report.target_point;
    d.set_item("target_point", vec![t.x, t.y, t.z].into_pyarray(py))?;
    d.set_item("d_max_m", report.d_max_m)?;
    d.set_item("torso_lean_deg", report.torso_lean.to_degrees())?;
    d.set_item("torso_twist_deg", report.torso_twist.to_degrees())?;
    Ok(d)
}

/// The reach envelope (`shoulderlab envelope`) of a scenario's subject, load, hand force and
/// model settings over a grid (`START:STOP:STEP` each): a dict of arrays over the points
/// (`azimuth`, `elevation`, `distance`, `status`, the measures, NaN where not computed) and
/// `table`, the command line's CSV text.
#[pyfunction]
#[pyo3(signature = (scenario, *, azimuth="-45:135:15", elevation="-30:90:15", distance="40:100:10"))]
fn envelope<'py>(
    py: Python<'py>,
    scenario: &Scenario,
    azimuth: &str,
    elevation: &str,
    distance: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let grid = EnvelopeGrid {
        azimuth: GridAxis::parse("azimuth", azimuth).map_err(scenario_err)?,
        elevation: GridAxis::parse("elevation", elevation).map_err(scenario_err)?,
        distance: GridAxis::parse("distance", distance).map_err(scenario_err)?,
    };
    grid.validate().map_err(scenario_err)?;
    let template = scenario.inner.trial().map_err(scenario_err)?;
    let options = scenario.inner.solve_options();
    let env = py
        .detach(|| -> Result<_, String> {
            let asset = ModelAsset::default_asset().map_err(|e| e.to_string())?;
            compute_envelope(&template, &asset, &grid, &options, &EnvelopeProgress::new())
                .map_err(|e| e.to_string())
        })
        .map_err(ShoulderLabError::new_err)?;
    let d = PyDict::new(py);
    let col = |f: &dyn Fn(&shoulderlab::envelope::EnvelopePoint) -> Option<f64>| {
        env.points
            .iter()
            .map(|p| f(p).unwrap_or(f64::NAN))
            .collect::<Vec<f64>>()
    };
    d.set_item(
        "azimuth",
        col(&|p| Some(p.target.azimuth_deg)).into_pyarray(py),
    )?;
    d.set_item(
        "elevation",
        col(&|p| Some(p.target.elevation_deg)).into_pyarray(py),
    )?;
    d.set_item(
        "distance",
        col(&|p| Some(p.target.distance_pct)).into_pyarray(py),
    )?;
    let status: Vec<&str> = env.points.iter().map(|p| p.status.name()).collect();
    d.set_item("status", PyList::new(py, status)?)?;
    d.set_item("load_kg", col(&|p| p.load_kg).into_pyarray(py))?;
    d.set_item(
        "shoulder_torque_nm",
        col(&|p| p.shoulder_torque_nm).into_pyarray(py),
    )?;
    d.set_item("effort_eq7", col(&|p| p.effort_eq7).into_pyarray(py))?;
    d.set_item("effort_eq8", col(&|p| p.effort_eq8).into_pyarray(py))?;
    d.set_item("max_nmfp", col(&|p| p.max_nmfp).into_pyarray(py))?;
    d.set_item(
        "max_nmfp_element",
        col(&|p| p.max_nmfp_element.map(|k| k as f64)).into_pyarray(py),
    )?;
    d.set_item("gh_contact_n", col(&|p| p.gh_contact_n).into_pyarray(py))?;
    d.set_item(
        "stability_margin",
        col(&|p| p.stability_margin).into_pyarray(py),
    )?;
    d.set_item(
        "target_point",
        rows3(
            py,
            env.points
                .iter()
                .map(|p| p.target_point.map_or([f64::NAN; 3], |t| [t.x, t.y, t.z])),
        ),
    )?;
    d.set_item("dims", grid.dims().to_vec())?;
    d.set_item("table", envelope_csv(&env))?;
    Ok(d)
}

/// A shard `(K, N)` or `"K/N"`.
fn shard_of(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Shard>> {
    let Some(obj) = obj else { return Ok(None) };
    if obj.is_none() {
        return Ok(None);
    }
    if let Ok(text) = obj.extract::<String>() {
        return text.parse::<Shard>().map(Some).map_err(scenario_err);
    }
    let (k, n): (usize, usize) = obj
        .extract()
        .map_err(|_| ScenarioError::new_err("shard: give (K, N) or \"K/N\""))?;
    Shard::new(k, n).map(Some).map_err(scenario_err)
}

/// The dissertation study (`shoulderlab study`): the table text, the whole study's, or with
/// `shard=(K, N)` the shard's (its first line names the study and the shard, as `study
/// --shard K/N` writes it; [`merge`] joins them). `threads`: solver threads for this call
/// (default: every core, as the command line).
#[pyfunction]
#[pyo3(signature = (*, subjects=None, theta=None, hand_force=None, solver="fast", shard=None, threads=None, population=None, seed=None, population_sex="both"))]
#[allow(clippy::too_many_arguments)]
fn study(
    py: Python<'_>,
    subjects: Option<Vec<String>>,
    theta: Option<Vec<f64>>,
    hand_force: Option<&Bound<'_, PyAny>>,
    solver: &str,
    shard: Option<&Bound<'_, PyAny>>,
    threads: Option<usize>,
    population: Option<usize>,
    seed: Option<u64>,
    population_sex: &str,
) -> PyResult<String> {
    let thetas = theta.unwrap_or_else(|| vec![1.0]);
    let (people, who): (Vec<Subject>, String) = match (population, seed, subjects) {
        (Some(_), _, Some(_)) => {
            return Err(ScenarioError::new_err(
                "give subjects= or population= (with seed=), not both",
            ))
        }
        (Some(0), _, _) => {
            return Err(ScenarioError::new_err(
                "population = 0: sample at least 1 subject",
            ))
        }
        (Some(n), Some(seed), None) => {
            let sex = PopulationSex::parse(population_sex).ok_or_else(|| {
                ScenarioError::new_err(format!(
                    "population_sex {population_sex:?}: use both, male or female"
                ))
            })?;
            let (kept, left_out) = population_for_study(n, seed, sex);
            if !left_out.is_empty() {
                // As the command line's warning, a Python UserWarning.
                let note = std::ffi::CString::new(left_out_note(n, &left_out)).unwrap_or_default();
                PyErr::warn(
                    py,
                    py.get_type::<pyo3::exceptions::PyUserWarning>().as_any(),
                    &note,
                    1,
                )?;
            }
            if kept.is_empty() {
                return Err(ScenarioError::new_err(format!(
                    "population = {n}: every sampled subject was left out"
                )));
            }
            (kept, population_label(n, seed, sex))
        }
        (Some(_), None, None) => {
            return Err(ScenarioError::new_err(
                "population= needs seed= (the same seed gives the same sample everywhere)",
            ))
        }
        (None, _, names) => {
            let names = names.unwrap_or_else(|| vec!["male-mean".into()]);
            let people = names
                .iter()
                .map(|n| subject_preset(n))
                .collect::<Result<_, _>>()
                .map_err(scenario_err)?;
            (people, names.join(","))
        }
    };
    let hand_force = match hand_force {
        Some(f) => {
            let [x, y, z] = vec3_of(f, "hand_force")?;
            HandForce::new(x, y, z)
        }
        None => HandForce::ZERO,
    };
    hand_force.validate().map_err(scenario_err)?;
    for &t in &thetas {
        let mut p = shoulderlab::equilibrium::SystemParameters::for_strength(50.0);
        p.stability_multiplier = t;
        p.validate().map_err(scenario_err)?;
    }
    let solver = parse_solver(solver).map_err(scenario_err)?;
    let shard = shard_of(shard)?;
    let spec = StudySpec {
        grid: "dissertation".into(),
        subjects: who,
        thetas: thetas.clone(),
        hand_force,
        solver,
    };
    let conditions = dissertation_condition_count(people.len(), thetas.len());
    let run = || {
        dissertation_study_shard(
            &people,
            &thetas,
            hand_force,
            solver,
            shard.unwrap_or(Shard::WHOLE),
            &|| {},
        )
    };
    let rows = match threads {
        // A pool of its own: `threads` solver threads for this call (a Dask task per core).
        Some(t) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t.max(1))
                .build()
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
            py.detach(|| pool.install(run))
        }
        None => py.detach(run),
    }
    .map_err(lib_err)?;
    Ok(match shard {
        Some(s) => part_table(&spec, s, conditions, &rows),
        None => table(&rows),
    })
}

/// The number of conditions (rows) of the dissertation study for these subjects and ϑ values.
#[pyfunction]
fn study_conditions(subjects: usize, thetas: usize) -> usize {
    dissertation_condition_count(subjects, thetas)
}

/// Join the shards' tables of one study (texts, or `(name, text)` pairs) into the whole
/// study's table, byte for byte what the study writes unsharded (`shoulderlab study merge`).
#[pyfunction]
fn merge(parts: &Bound<'_, PyAny>) -> PyResult<String> {
    let mut named: Vec<(String, String)> = Vec::new();
    for (i, p) in parts.try_iter()?.enumerate() {
        let p = p?;
        if let Ok(text) = p.extract::<String>() {
            named.push((format!("part {}", i + 1), text));
        } else {
            named.push(p.extract::<(String, String)>()?);
        }
    }
    merge_parts(&named).map_err(scenario_err)
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("ShoulderLabError", m.py().get_type::<ShoulderLabError>())?;
    m.add("ScenarioError", m.py().get_type::<ScenarioError>())?;
    m.add_class::<Scenario>()?;
    m.add_class::<Motion>()?;
    m.add_class::<TrialResult>()?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(pose, m)?)?;
    m.add_function(wrap_pyfunction!(reach, m)?)?;
    m.add_function(wrap_pyfunction!(envelope, m)?)?;
    m.add_function(wrap_pyfunction!(study, m)?)?;
    m.add_function(wrap_pyfunction!(study_conditions, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    m.add("ELEMENT_NAMES", ELEMENT_NAMES.to_vec())?;
    m.add("SUBJECT_PRESETS", Subject::PRESETS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
