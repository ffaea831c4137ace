//! The expected numbers of a check case (module docs of [`crate::check`]): named values of an
//! evaluation, each with an absolute and a relative tolerance.
//!
//! In: an [`Evaluation`] ([`values_of`]: every value a case can name) and an expectation file's
//! text ([`Expected::from_json`]). Out: the values that differ ([`Expected::compare`]), the
//! file's new text with the actual values ([`Expected::updated`], [`Expected::to_json`]).

use std::collections::BTreeMap;
use std::path::Path;

use super::image::ImageSpec;
use super::CheckError;
use crate::export::element_stem;
use crate::model::asset::N_ELEMENTS;
use crate::pipeline::Evaluation;

/// The version of the expectation file this build writes and reads (a newer one is refused).
pub const EXPECTED_SCHEMA: u32 = 1;

/// The values a new expectation names (module docs of [`crate::check`]), by prefix: the
/// summary's torques, effort by eqs 7 and 8, the peak nMFP of every element, the peak GH
/// contact force and the number of frames not solved.
pub const DEFAULT_VALUES: [&str; 5] = [
    "torque.",
    "effort.",
    "peak_nmfp.",
    "gh_contact.peak_n",
    "frames.unsolved",
];

/// Every value a case can name, with its meaning and unit, in the order [`values_of`] gives
/// them (`NN_name` stands for each element's Appendix F number and snake-case name).
pub const VALUE_DOCS: [(&str, &str); 12] = [
    (
        "torque.dynamic.max_nm",
        "largest resultant shoulder torque over the exertion window, dynamic [N·m]",
    ),
    (
        "torque.dynamic.mean_nm",
        "mean resultant shoulder torque over the window, dynamic [N·m]",
    ),
    (
        "torque.dynamic.integrated_nms",
        "time integral of the resultant shoulder torque over the window, dynamic [N·m·s]",
    ),
    ("torque.static.max_nm", "the same, static [N·m]"),
    ("torque.static.mean_nm", "the same, static [N·m]"),
    ("torque.static.integrated_nms", "the same, static [N·m·s]"),
    (
        "effort.eq7, effort.eq8",
        "predicted effort by eqs 7 and 8 (Borg CR-10; synthesized reaches only, else null)",
    ),
    (
        "peak_nmfp.NN_name",
        "an element's largest force over the trial as a fraction of its F_max (38 values)",
    ),
    (
        "hold_nmfp.NN_name",
        "an element's mean nMFP in the hold window (38 values; not in the default set)",
    ),
    (
        "gh_contact.peak_n",
        "largest GH contact force |G| over the solved frames [N]",
    ),
    ("frames.unsolved", "frames not solved"),
    (
        "frames.total",
        "frames of the trial (not in the default set)",
    ),
];

/// Every value of `eval` that a case can name (module docs of [`crate::check`]), in a fixed
/// order; `None` where no solved frame gives the value.
pub fn values_of(eval: &Evaluation) -> Vec<(String, Option<f64>)> {
    let s = &eval.summary;
    let finite = |v: f64| Some(v).filter(|v| v.is_finite());
    let mut out: Vec<(String, Option<f64>)> = Vec::new();
    for (name, t) in [("dynamic", &s.dynamic), ("static", &s.static_)] {
        out.push((format!("torque.{name}.max_nm"), finite(t.max_nm)));
        out.push((format!("torque.{name}.mean_nm"), finite(t.mean_nm)));
        out.push((
            format!("torque.{name}.integrated_nms"),
            finite(t.integrated_nms),
        ));
    }
    out.push(("effort.eq7".into(), s.effort_eq7.and_then(finite)));
    out.push(("effort.eq8".into(), s.effort_eq8.and_then(finite)));
    for i in 0..N_ELEMENTS {
        let v = s.peak_nmfp.get(i).copied().and_then(finite);
        out.push((format!("peak_nmfp.{}", element_stem(i)), v));
    }
    for i in 0..N_ELEMENTS {
        let v = s.hold_nmfp.get(i).copied().and_then(finite);
        out.push((format!("hold_nmfp.{}", element_stem(i)), v));
    }
    let gh = eval
        .frames
        .iter()
        .filter(|f| f.status.is_solved())
        .map(|f| f.gh_contact_n())
        .filter(|v| v.is_finite())
        .reduce(f64::max);
    out.push(("gh_contact.peak_n".into(), gh));
    out.push(("frames.unsolved".into(), Some(s.infeasible_frames as f64)));
    out.push(("frames.total".into(), Some(eval.frames.len() as f64)));
    out
}

/// Every name [`values_of`] gives.
pub fn value_names() -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for kind in ["dynamic", "static"] {
        for v in ["max_nm", "mean_nm", "integrated_nms"] {
            names.push(format!("torque.{kind}.{v}"));
        }
    }
    names.extend(["effort.eq7".into(), "effort.eq8".into()]);
    for prefix in ["peak_nmfp", "hold_nmfp"] {
        names.extend((0..N_ELEMENTS).map(|i| format!("{prefix}.{}", element_stem(i))));
    }
    names.extend([
        "gh_contact.peak_n".into(),
        "frames.unsolved".into(),
        "frames.total".into(),
    ]);
    names
}

/// Whether `name` is in the default set ([`DEFAULT_VALUES`]).
pub fn is_default(name: &str) -> bool {
    DEFAULT_VALUES.iter().any(|d| {
        if d.ends_with('.') {
            name.starts_with(d)
        } else {
            name == *d
        }
    })
}

/// The default tolerances (absolute, relative) of a value: below what a change of the model
/// moves, above the rounding of another CPU or libm. Torques 0.001 N·m + 0.01 %, effort 0.001
/// Borg, nMFP 0.0001 of F_max + 0.1 %, the GH force 0.01 N + 0.01 %, frame counts exact.
pub fn default_tolerance(name: &str) -> (f64, f64) {
    if name.starts_with("torque.") {
        (1e-3, 1e-4)
    } else if name.starts_with("effort.") {
        (1e-3, 0.0)
    } else if name.starts_with("peak_nmfp.") || name.starts_with("hold_nmfp.") {
        (1e-4, 1e-3)
    } else if name.starts_with("gh_contact.") {
        (1e-2, 1e-4)
    } else {
        (0.0, 0.0)
    }
}

/// One expected value and its tolerances.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExpectedValue {
    /// The expected value; `null` where no solved frame gives it.
    pub value: Option<f64>,
    /// Absolute tolerance, in the value's unit (default: [`default_tolerance`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub abs: Option<f64>,
    /// Relative tolerance, a fraction of |expected| (default: [`default_tolerance`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rel: Option<f64>,
}

/// An expectation file (module docs of [`crate::check`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Expected {
    /// [`EXPECTED_SCHEMA`].
    pub schema: u32,
    /// The values compared, by name ([`value_names`]).
    #[serde(default)]
    pub values: BTreeMap<String, ExpectedValue>,
    /// The images compared.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub images: Vec<ImageSpec>,
}

/// A value outside its tolerance.
#[derive(Clone, Debug, PartialEq)]
pub struct Mismatch {
    /// The value's name.
    pub name: String,
    /// Expected.
    pub expected: Option<f64>,
    /// Actual.
    pub actual: Option<f64>,
    /// The allowed difference, abs + rel · |expected|.
    pub allowed: f64,
}

impl std::fmt::Display for Mismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let show = |v: Option<f64>| v.map_or_else(|| "null".to_string(), |v| format!("{v}"));
        write!(
            f,
            "{}: {} (expected {} ± {}",
            self.name,
            show(self.actual),
            show(self.expected),
            self.allowed
        )?;
        if let (Some(a), Some(e)) = (self.actual, self.expected) {
            write!(f, "; off by {:.3e}", a - e)?;
        }
        f.write_str(")")
    }
}

impl Default for Expected {
    fn default() -> Self {
        Self {
            schema: EXPECTED_SCHEMA,
            values: BTreeMap::new(),
            images: Vec::new(),
        }
    }
}

impl Expected {
    /// Read an expectation file's text; `path` names it in errors. Refused: a newer schema,
    /// an unknown key or value name, a negative or non-finite tolerance, an image whose name
    /// is not a plain word or is given twice, an image setting out of range.
    pub fn from_json(text: &str, path: &Path) -> Result<Self, CheckError> {
        let bad = |message: String| CheckError::Expected {
            path: path.to_path_buf(),
            message,
        };
        let e: Expected = serde_json::from_str(text).map_err(|e| {
            bad(format!(
                "not an expectation file ({e}); `shoulderlab check DIR --update --force` rewrites it"
            ))
        })?;
        if e.schema > EXPECTED_SCHEMA {
            return Err(bad(format!(
                "schema {} is newer than this shoulderlab reads ({EXPECTED_SCHEMA}): update shoulderlab",
                e.schema
            )));
        }
        if e.schema == 0 {
            return Err(bad(format!(
                "schema 0: expectation files start at schema 1 (this build writes {EXPECTED_SCHEMA})"
            )));
        }
        let known = value_names();
        for (name, v) in &e.values {
            if !known.contains(name) {
                return Err(bad(format!(
                    "values: unknown value {name:?}; the values are {} (NN_name: an element's \
                     Appendix F number and snake-case name, e.g. peak_nmfp.20_middle_deltoid)",
                    VALUE_DOCS.map(|(n, _)| n).join(", ")
                )));
            }
            for (key, t) in [("abs", v.abs), ("rel", v.rel)] {
                if let Some(t) = t {
                    if !(t.is_finite() && t >= 0.0) {
                        return Err(bad(format!(
                            "values.{name}.{key} = {t}: a tolerance is a finite number ≥ 0"
                        )));
                    }
                }
            }
            if v.value.is_some_and(|x| !x.is_finite()) {
                return Err(bad(format!("values.{name}.value: not a finite number")));
            }
        }
        let mut seen = Vec::new();
        for (k, img) in e.images.iter().enumerate() {
            img.validate()
                .map_err(|m| bad(format!("images[{k}] ({:?}): {m}", img.name)))?;
            if seen.contains(&&img.name) {
                return Err(bad(format!(
                    "images[{k}]: the name {:?} is given twice (each image is the file NAME.{}.png)",
                    img.name, img.name
                )));
            }
            seen.push(&img.name);
        }
        Ok(e)
    }

    /// Read the expectation file `path`.
    pub fn read(path: &Path) -> Result<Self, CheckError> {
        let text = std::fs::read_to_string(path).map_err(|e| CheckError::Expected {
            path: path.to_path_buf(),
            message: format!("cannot read it ({e})"),
        })?;
        Self::from_json(&text, path)
    }

    /// The file's text (pretty JSON, values sorted by name, a newline at the end).
    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).unwrap_or_default();
        text.push('\n');
        text
    }

    /// The tolerances (absolute, relative) of the value `name`: the file's, else the default.
    pub fn tolerance(&self, name: &str) -> (f64, f64) {
        let (abs, rel) = default_tolerance(name);
        match self.values.get(name) {
            Some(v) => (v.abs.unwrap_or(abs), v.rel.unwrap_or(rel)),
            None => (abs, rel),
        }
    }

    /// The values of `actual` ([`values_of`]) that differ from the expected ones by more than
    /// their tolerance, in the file's order; a value the file names that `actual` lacks is a
    /// mismatch with no actual value.
    pub fn compare(&self, actual: &[(String, Option<f64>)]) -> Vec<Mismatch> {
        let mut out = Vec::new();
        for (name, e) in &self.values {
            let a = actual.iter().find(|(n, _)| n == name).and_then(|(_, v)| *v);
            let (abs, rel) = self.tolerance(name);
            let allowed = abs + rel * e.value.map_or(0.0, f64::abs);
            let ok = match (e.value, a) {
                (None, None) => true,
                (Some(e), Some(a)) => (a - e).abs() <= allowed,
                _ => false,
            };
            if !ok {
                out.push(Mismatch {
                    name: name.clone(),
                    expected: e.value,
                    actual: a,
                    allowed,
                });
            }
        }
        out
    }

    /// This expectation with the values of `actual`: the names it has (all of the default set
    /// when it names none), each with its tolerances as given or, new, the defaults written out;
    /// the images' settings as they are.
    pub fn updated(&self, actual: &[(String, Option<f64>)]) -> Self {
        let fresh = self.values.is_empty();
        let mut values = BTreeMap::new();
        for (name, v) in actual {
            let old = self.values.get(name);
            if old.is_none() && !(fresh && is_default(name)) {
                continue;
            }
            let (abs, rel) = self.tolerance(name);
            values.insert(
                name.clone(),
                ExpectedValue {
                    value: *v,
                    abs: Some(old.and_then(|o| o.abs).unwrap_or(abs)),
                    rel: Some(old.and_then(|o| o.rel).unwrap_or(rel)),
                },
            );
        }
        Self {
            schema: EXPECTED_SCHEMA,
            values,
            images: self.images.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path() -> &'static Path {
        Path::new("case.expected.json")
    }

    fn actual() -> Vec<(String, Option<f64>)> {
        vec![
            ("torque.dynamic.max_nm".into(), Some(10.0)),
            ("effort.eq7".into(), None),
            ("frames.unsolved".into(), Some(0.0)),
            ("frames.total".into(), Some(175.0)),
        ]
    }

    #[test]
    fn a_value_passes_within_abs_plus_rel_of_the_expected_one() {
        let e = Expected::from_json(
            r#"{"schema": 1, "values": {
                "torque.dynamic.max_nm": {"value": 10.05, "abs": 0.01, "rel": 0.004},
                "effort.eq7": {"value": null},
                "frames.unsolved": {"value": 1}}}"#,
            path(),
        )
        .expect("reads");
        // 0.01 + 0.004 · 10.05 = 0.0502 ≥ 0.05: passes; frames.unsolved 0 ≠ 1 fails.
        let m = e.compare(&actual());
        assert_eq!(m.len(), 1, "{m:?}");
        assert_eq!(m[0].name, "frames.unsolved");
        assert!(m[0].to_string().contains("expected 1 ± 0"), "{}", m[0]);
        let tight = Expected::from_json(
            r#"{"schema": 1, "values": {"torque.dynamic.max_nm": {"value": 10.05, "abs": 0.01, "rel": 0.003}}}"#,
            path(),
        )
        .expect("reads");
        assert_eq!(tight.compare(&actual()).len(), 1);
        let null = Expected::from_json(
            r#"{"schema": 1, "values": {"effort.eq7": {"value": 3.0}}}"#,
            path(),
        )
        .expect("reads");
        let m = null.compare(&actual());
        assert!(
            m[0].to_string().contains("effort.eq7: null (expected 3"),
            "{}",
            m[0]
        );
    }

    #[test]
    fn bad_files_are_refused_with_the_file_and_the_key() {
        let err = |text: &str| {
            Expected::from_json(text, path())
                .expect_err("refused")
                .to_string()
        };
        let e = err(r#"{"schema": 2}"#);
        assert!(
            e.contains("case.expected.json") && e.contains("newer"),
            "{e}"
        );
        let e = err(r#"{"schema": 1, "valeus": {}}"#);
        assert!(e.contains("valeus"), "{e}");
        let e = err(r#"{"schema": 1, "values": {"torque.max": {"value": 1}}}"#);
        assert!(
            e.contains("\"torque.max\"") && e.contains("torque.dynamic.max_nm"),
            "{e}"
        );
        let e = err(r#"{"schema": 1, "values": {"frames.total": {"value": 1, "abs": -1}}}"#);
        assert!(e.contains("values.frames.total.abs = -1"), "{e}");
        let e = err(r#"{"schema": 1, "images": [{"name": "a"}, {"name": "a"}]}"#);
        assert!(e.contains("given twice"), "{e}");
    }

    #[test]
    fn an_update_keeps_the_names_and_tolerances_and_a_new_one_takes_the_default_set() {
        let fresh = Expected::default().updated(&actual());
        let names: Vec<&str> = fresh.values.keys().map(String::as_str).collect();
        assert_eq!(
            names,
            ["effort.eq7", "frames.unsolved", "torque.dynamic.max_nm"],
            "frames.total is not in the default set"
        );
        assert_eq!(fresh.values["torque.dynamic.max_nm"].abs, Some(1e-3));
        let mut kept = fresh.clone();
        kept.values.remove("effort.eq7");
        kept.values
            .get_mut("torque.dynamic.max_nm")
            .expect("there")
            .rel = Some(0.5);
        let again = kept.updated(&[("torque.dynamic.max_nm".into(), Some(11.0))]);
        assert_eq!(
            again.values.len(),
            1,
            "only the names it had (and that exist)"
        );
        let v = &again.values["torque.dynamic.max_nm"];
        assert_eq!((v.value, v.rel), (Some(11.0), Some(0.5)));
        let text = again.to_json();
        assert_eq!(Expected::from_json(&text, path()).expect("reads"), again);
    }

    #[test]
    fn every_value_name_is_documented_and_the_default_set_is_known() {
        let names = value_names();
        assert_eq!(names.len(), 6 + 2 + 2 * N_ELEMENTS + 3);
        for n in &names {
            let stem = n.split('.').next().unwrap_or("");
            assert!(
                VALUE_DOCS.iter().any(|(d, _)| d.contains(stem)),
                "{n} is not in VALUE_DOCS"
            );
        }
        assert_eq!(
            names.iter().filter(|n| is_default(n)).count(),
            6 + 2 + N_ELEMENTS + 2
        );
    }
}
