//! From lab marker names to the model's landmarks (docs/model.md §2.3), and the joint centres that
//! follow from marker pairs.
//!
//! A [`LandmarkMap`] lists, for each model landmark, the marker names that may carry it, tried
//! in order. The defaults cover common lab names (Vicon Plug-in Gait / upper-limb sets, ISB
//! names); a small TOML file overrides or adds entries:
//! ```toml
//! [landmarks]
//! IJ = "CLAV"              # one marker name
//! AC = ["RACR", "RSHO"]    # or candidates, tried in order
//! ```
//! Matching a candidate to a file's marker: exact name first, then ignoring ASCII case, then
//! ignoring a `Subject:` prefix (as Vicon writes `Subject:RSHO`).
//!
//! Derived joint centres (when no marker carries them directly):
//! - `EJC` = midpoint of the epicondyles `EL` and `EM`;
//! - `WJC` = midpoint of the styloids `RS` and `US`.
//!
//! A marker set with only a lateral epicondyle (docs/model.md §2.3 allows EJC "or lateral
//! epicondyle") is mapped explicitly in the config (`EJC = "RELB"`), never by a silent
//! fallback. The glenohumeral centre (HHC) is estimated from the acromion and the thorax frame
//! by the caller (docs/model.md §2.3, dissertation §3.2.1). `STRN` (Plug-in Gait: xiphoid process)
//! maps to `PX`, not to `IJ`, because it is ~15–20 cm below the jugular notch.

use std::collections::BTreeMap;
use std::path::Path;

use super::{read_bytes, MarkerData, Motion, MotionError};
use crate::math::Vec3;

/// Default candidates, model landmark → marker names in order of preference.
pub const DEFAULT_LANDMARKS: &[(&str, &[&str])] = &[
    ("SCJ", &["SCJ", "SC", "RSC", "RSCJ"]),
    ("IJ", &["IJ", "SJN", "CLAV", "SUP"]),
    ("PX", &["PX", "XP", "STRN", "SXS"]),
    ("C7", &["C7", "CV7", "VC7"]),
    ("T8", &["T8", "TV8", "T08"]),
    ("L5S1", &["L5S1", "L5", "S1"]),
    ("AC", &["AC", "RAC", "RACR", "RAA", "RSHO"]),
    ("HHC", &["HHC", "GH", "RGH", "RHHC", "RGJC"]),
    ("EL", &["EL", "REL", "RLE", "RLEL", "RELB", "RLHE"]),
    ("EM", &["EM", "REM", "RME", "RMEL", "RMHE"]),
    ("EJC", &["EJC", "REJC"]),
    ("RS", &["RS", "RRS", "RRSP", "RWRA"]),
    ("US", &["US", "RUS", "RUSP", "RWRB"]),
    ("WJC", &["WJC", "RWJC"]),
    ("grip", &["grip", "GRIP", "RGRIP", "RFIN", "RHAND", "RHND"]),
    ("MCP2", &["MCP2", "RMCP2", "RMH2", "RM2"]),
    ("MCP5", &["MCP5", "RMCP5", "RMH5", "RM5"]),
];

/// Landmarks that may be derived as the midpoint of two others when no marker carries them.
pub const MIDPOINT_LANDMARKS: &[(&str, &str, &str)] = &[("EJC", "EL", "EM"), ("WJC", "RS", "US")];

/// Model landmark → candidate marker names (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct LandmarkMap {
    /// Candidates per landmark, tried in order.
    pub candidates: BTreeMap<String, Vec<String>>,
    /// Where the overrides came from (config path), for messages; `None` = defaults only.
    pub config: Option<String>,
}

impl Default for LandmarkMap {
    fn default() -> Self {
        Self {
            candidates: DEFAULT_LANDMARKS
                .iter()
                .map(|(k, v)| (k.to_string(), v.iter().map(|s| s.to_string()).collect()))
                .collect(),
            config: None,
        }
    }
}

// The config file's form (read with TOML; not in the browser build, see `from_config_str`).
#[cfg(not(target_arch = "wasm32"))]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ConfigFile {
    #[serde(default)]
    landmarks: BTreeMap<String, OneOrMany>,
}

#[cfg(not(target_arch = "wasm32"))]
#[derive(serde::Deserialize)]
#[serde(untagged)]
enum OneOrMany {
    One(String),
    Many(Vec<String>),
}

impl LandmarkMap {
    /// The defaults with the overrides of a TOML config file (module docs) applied.
    pub fn from_config_file(path: &Path) -> Result<Self, MotionError> {
        let file = path.display().to_string();
        let bytes = read_bytes(path)?;
        let text = std::str::from_utf8(&bytes).map_err(|_| MotionError::Config {
            file: file.clone(),
            message: "not UTF-8 text".to_string(),
        })?;
        Self::from_config_str(text, &file)
    }

    /// The defaults with the overrides of TOML text applied; `source` names it in messages.
    ///
    /// The browser build has no TOML parser (issue 18: a smaller module; its page opens motion
    /// files as bytes, with the default names, and never a config file by path), so there it
    /// refuses the config and says where it is read.
    #[cfg(target_arch = "wasm32")]
    pub fn from_config_str(_text: &str, source: &str) -> Result<Self, MotionError> {
        Err(MotionError::Config {
            file: source.to_string(),
            message: "landmark config files are read by the desktop app and the command line, \
                      not in the browser"
                .to_string(),
        })
    }

    /// The defaults with the overrides of TOML text applied; `source` names it in messages.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn from_config_str(text: &str, source: &str) -> Result<Self, MotionError> {
        let cfg: ConfigFile = toml::from_str(text).map_err(|e| MotionError::Config {
            file: source.to_string(),
            message: format!("{e}; expected `[landmarks]` with entries like `IJ = \"CLAV\"`"),
        })?;
        let mut map = Self::default();
        let unknown: Vec<&String> = cfg
            .landmarks
            .keys()
            .filter(|k| !DEFAULT_LANDMARKS.iter().any(|(l, _)| l == k))
            .collect();
        if !unknown.is_empty() {
            let known: Vec<&str> = DEFAULT_LANDMARKS.iter().map(|(l, _)| *l).collect();
            return Err(MotionError::Config {
                file: source.to_string(),
                message: format!(
                    "unknown landmark{} {}: the model's landmarks are {} (names are case-sensitive)",
                    if unknown.len() > 1 { "s" } else { "" },
                    unknown
                        .iter()
                        .map(|k| format!("`{k}`"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    known.join(", ")
                ),
            });
        }
        for (landmark, v) in cfg.landmarks {
            let names = match v {
                OneOrMany::One(s) => vec![s],
                OneOrMany::Many(v) => v,
            };
            if names.is_empty() || names.iter().any(|n| n.trim().is_empty()) {
                return Err(MotionError::Config {
                    file: source.to_string(),
                    message: format!(
                        "landmarks.{landmark}: give one or more non-empty marker names"
                    ),
                });
            }
            map.candidates.insert(landmark, names);
        }
        map.config = Some(source.to_string());
        Ok(map)
    }

    /// Sets the candidates of one landmark (replacing the defaults).
    pub fn set(&mut self, landmark: &str, markers: &[&str]) {
        self.candidates.insert(
            landmark.to_string(),
            markers.iter().map(|s| s.to_string()).collect(),
        );
    }

    /// The file marker that carries `landmark`, if any (matching rules in the module docs).
    pub fn find_marker<'a>(&self, landmark: &str, data: &'a MarkerData) -> Option<&'a str> {
        let names: Vec<&'a str> = data.markers.keys().map(String::as_str).collect();
        self.find_name(landmark, &names)
    }

    /// The one of `names` that carries `landmark`, if any (matching rules in the module docs).
    pub fn find_name<'a>(&self, landmark: &str, names: &[&'a str]) -> Option<&'a str> {
        let cands = self.candidates.get(landmark)?;
        let strip = |s: &'a str| s.rsplit(':').next().unwrap_or(s);
        for c in cands {
            if let Some(k) = names.iter().copied().find(|k| *k == c.as_str()) {
                return Some(k);
            }
            if let Some(k) = names.iter().copied().find(|k| k.eq_ignore_ascii_case(c)) {
                return Some(k);
            }
            if let Some(k) = names
                .iter()
                .copied()
                .find(|k| strip(k).eq_ignore_ascii_case(c))
            {
                return Some(k);
            }
        }
        None
    }

    /// Which of a file's marker names this map uses (one flag per name): the marker each
    /// landmark resolves to ([`LandmarkMap::find_name`]). The readers read only these
    /// ([`super::MarkerSelect`]); a marker no landmark resolves to is never parsed.
    pub fn used_markers(&self, names: &[String]) -> Vec<bool> {
        let all: Vec<&str> = names.iter().map(String::as_str).collect();
        let used: Vec<&str> = self
            .candidates
            .keys()
            .filter_map(|l| self.find_name(l, &all))
            .collect();
        names.iter().map(|n| used.contains(&n.as_str())).collect()
    }

    /// The names tried for `landmark`, quoted and comma-separated, for messages.
    fn looked_for(&self, landmark: &str) -> String {
        let direct = match self.candidates.get(landmark) {
            Some(c) => c
                .iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", "),
            None => format!("`{landmark}`"),
        };
        match MIDPOINT_LANDMARKS.iter().find(|(l, _, _)| *l == landmark) {
            Some((_, a, b)) => format!(
                "{direct}, or both {a} ({}) and {b} ({}) for the midpoint",
                self.looked_for(a),
                self.looked_for(b)
            ),
            None => direct,
        }
    }
}

/// A complete trajectory (no gaps) or the gap error.
fn complete(
    data: &MarkerData,
    marker: &str,
    landmark: &str,
) -> Result<Option<Vec<Vec3>>, MotionError> {
    let Some(samples) = data.markers.get(marker) else {
        return Ok(None);
    };
    let mut out = Vec::with_capacity(samples.len());
    for (i, s) in samples.iter().enumerate() {
        match s {
            Some(p) => out.push(*p),
            None => {
                let end = samples[i..]
                    .iter()
                    .position(Option::is_some)
                    .map_or(samples.len(), |k| i + k);
                return Err(MotionError::Gap {
                    file: data.source.clone(),
                    marker: marker.to_string(),
                    first_frame: i + 1,
                    last_frame: end,
                    frames: end - i,
                    message: format!(
                        "landmark `{landmark}` needs a sample in every frame; fill the gap \
                         first (motion::fill_gaps, reported) or trim the trial"
                    ),
                });
            }
        }
    }
    Ok(Some(out))
}

/// Maps marker data to model landmarks (module docs): every landmark of `map` that a marker
/// carries (or that follows as a midpoint) and every name in `required`.
///
/// A required landmark that cannot be found is a [`MotionError::MissingLandmark`] naming the
/// markers looked for; a required landmark whose marker has gaps is a [`MotionError::Gap`].
/// Optional landmarks whose markers have gaps are left out of the [`Motion`] (which holds only
/// complete trajectories); fill gaps first with [`super::fill_gaps`] to keep them.
pub fn to_motion(
    data: &MarkerData,
    map: &LandmarkMap,
    required: &[&str],
) -> Result<Motion, MotionError> {
    data.validate()?;
    let mut landmarks: BTreeMap<String, Vec<Vec3>> = BTreeMap::new();
    let mut wanted: Vec<&str> = map.candidates.keys().map(String::as_str).collect();
    for r in required {
        if !wanted.contains(r) {
            wanted.push(r);
        }
    }
    // Direct markers first, then midpoints (which may use the direct ones).
    for landmark in &wanted {
        let is_required = required.contains(landmark);
        if let Some(marker) = map.find_marker(landmark, data) {
            match complete(data, marker, landmark) {
                Ok(Some(t)) => {
                    landmarks.insert(landmark.to_string(), t);
                }
                Ok(None) => {}
                Err(e) if is_required => return Err(e),
                Err(_) => {}
            }
        }
    }
    for (landmark, a, b) in MIDPOINT_LANDMARKS {
        if landmarks.contains_key(*landmark) {
            continue;
        }
        let (Some(pa), Some(pb)) = (landmarks.get(*a), landmarks.get(*b)) else {
            continue;
        };
        let mid = pa.iter().zip(pb).map(|(p, q)| (p + q) * 0.5).collect();
        landmarks.insert(landmark.to_string(), mid);
    }
    for r in required {
        if !landmarks.contains_key(*r) {
            // A midpoint's endpoints may have gaps: report the gap, not a missing landmark.
            if let Some((_, a, b)) = MIDPOINT_LANDMARKS.iter().find(|(l, _, _)| l == r) {
                for end in [a, b] {
                    if let Some(m) = map.find_marker(end, data) {
                        complete(data, m, r)?;
                    }
                }
            }
            return Err(MotionError::MissingLandmark {
                file: data.source.clone(),
                landmark: r.to_string(),
                looked_for: map.looked_for(r),
            });
        }
    }
    Ok(Motion {
        source: data.source.clone(),
        sample_rate_hz: data.sample_rate_hz,
        times_s: data.times_s.clone(),
        landmarks,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn data(names: &[&str]) -> MarkerData {
        MarkerData {
            source: "lab.trc".into(),
            sample_rate_hz: 25.0,
            times_s: vec![0.0, 0.04, 0.08],
            markers: names
                .iter()
                .enumerate()
                .map(|(i, n)| (n.to_string(), vec![Some(Vec3::new(i as f64, 1.0, 2.0)); 3]))
                .collect(),
        }
    }

    #[test]
    fn defaults_and_midpoints() {
        let d = data(&["Sub:CLAV", "RSHO", "RELB", "RMEL", "RWRA", "RWRB"]);
        let m =
            to_motion(&d, &LandmarkMap::default(), &["IJ", "AC", "EJC", "WJC"]).expect("mapped");
        assert_eq!(m.landmarks["IJ"][0], Vec3::new(0.0, 1.0, 2.0));
        assert_eq!(m.landmarks["EJC"][0], Vec3::new(2.5, 1.0, 2.0));
        assert_eq!(m.landmarks["WJC"][0], Vec3::new(4.5, 1.0, 2.0));
    }

    #[test]
    fn config_overrides() {
        let map =
            LandmarkMap::from_config_str("[landmarks]\nIJ = \"MYIJ\"\n", "c.toml").expect("valid");
        assert_eq!(map.candidates["IJ"], vec!["MYIJ".to_string()]);
        let e = LandmarkMap::from_config_str("[landmark]\nIJ = 1\n", "c.toml")
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("c.toml"), "{e}");
    }

    #[test]
    fn missing_required_names_candidates() {
        let d = data(&["RSHO"]);
        let e = to_motion(&d, &LandmarkMap::default(), &["EJC"])
            .expect_err("must be refused")
            .to_string();
        assert!(
            e.contains("lab.trc") && e.contains("`EJC`") && e.contains("`RELB`"),
            "{e}"
        );
    }
}
