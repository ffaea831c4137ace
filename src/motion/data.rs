//! The data every motion reader produces and every consumer reads: raw marker data (metres,
//! missing samples as `None`), landmark trajectories without gaps ([`Motion`]), length units,
//! and the checks and cell parsers the readers share.
//!
//! In: what a reader parsed. Out: validated [`MarkerData`] and [`Motion`], or a
//! [`MotionError`] naming the file, line, frame and marker.

use std::collections::BTreeMap;

use super::error::MotionError;
use crate::math::Vec3;

/// Length unit of marker coordinates in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LengthUnit {
    /// Metres.
    M,
    /// Centimetres.
    Cm,
    /// Millimetres.
    Mm,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn to_metres(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Cm => 0.01,
            LengthUnit::Mm => 0.001,
        }
    }
}

/// Which of a file's markers to read: given the header's marker names, one flag per name
/// (`true` = read it). The readers skip the others' columns without parsing them.
pub type MarkerSelect<'a> = &'a dyn Fn(&[String]) -> Vec<bool>;

/// Raw marker data as read from a file, before mapping to model landmarks: coordinates
/// already converted to metres, missing samples as `None`.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerData {
    /// Where it came from (file path), for messages.
    pub source: String,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Sample times \[s\], strictly increasing.
    pub times_s: Vec<f64>,
    /// Marker trajectories by the file's marker name \[m\]; `None` = missing sample.
    pub markers: BTreeMap<String, Vec<Option<Vec3>>>,
}

/// Landmark trajectories in the lab frame \[m\], one sample per frame, no gaps.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Motion {
    /// Where it came from (file path or "synthesized …"), for messages.
    pub source: String,
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// Sample times \[s\], strictly increasing.
    pub times_s: Vec<f64>,
    /// Trajectories by model landmark name (SCJ, IJ, C7, L5S1, AC, EJC, WJC, grip, …) \[m\].
    pub landmarks: BTreeMap<String, Vec<Vec3>>,
}

impl Motion {
    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }
    /// True if there are no frames.
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }
}

/// The fewest frames a trial may have: central differences need a neighbour on each side.
pub const MIN_FRAMES: usize = 3;

/// Checks that a time base is usable: at least [`MIN_FRAMES`] samples, all finite, strictly
/// increasing. `at(i)` describes frame index `i` for messages (e.g. `line 12 (frame 3)`).
pub(crate) fn check_times(
    file: &str,
    times_s: &[f64],
    at: impl Fn(usize) -> String,
) -> Result<(), MotionError> {
    if times_s.len() < MIN_FRAMES {
        return Err(MotionError::TooFewFrames {
            file: file.to_string(),
            frames: times_s.len(),
            min: MIN_FRAMES,
        });
    }
    for (i, t) in times_s.iter().enumerate() {
        if !t.is_finite() {
            return Err(MotionError::Time {
                file: file.to_string(),
                at: at(i),
                message: format!("time `{t}` is not finite; every frame needs a time in seconds"),
            });
        }
        if i > 0 {
            let prev = times_s[i - 1];
            if *t == prev {
                return Err(MotionError::Time {
                    file: file.to_string(),
                    at: at(i),
                    message: format!(
                        "duplicate time {t} s (the same as the previous frame); remove the \
                         repeated frame"
                    ),
                });
            }
            if *t < prev {
                return Err(MotionError::Time {
                    file: file.to_string(),
                    at: at(i),
                    message: format!(
                        "time {t} s is earlier than the previous frame's {prev} s; times must \
                         increase strictly (sort the rows or fix the time column)"
                    ),
                });
            }
        }
    }
    Ok(())
}

/// `frame N` (1-based) for index `i`.
pub(crate) fn frame_at(i: usize) -> String {
    format!("frame {}", i + 1)
}

/// Farthest a marker may plausibly be from the middle of the others in its frame \[m\] (a seated
/// subject's markers are within about 2 m of each other; issue 16).
pub const PLAUSIBLE_MARKER_SPREAD_M: f64 = 5.0;

impl MarkerData {
    /// Markers with a sample farther than [`PLAUSIBLE_MARKER_SPREAD_M`] from the per-axis
    /// median of the frame's markers (a `1e308`, a marker in another unit), one sentence each,
    /// the first frame of each marker, at most three markers. Every marker read is checked,
    /// whether the calculation uses it or not (`load_motion_bytes` reads only the markers the
    /// landmark map uses).
    pub fn implausible_markers(&self) -> Vec<String> {
        let mut out = Vec::new();
        for frame in 0..self.len() {
            let present: Vec<(&String, Vec3)> = self
                .markers
                .iter()
                .filter_map(|(n, t)| t.get(frame).copied().flatten().map(|p| (n, p)))
                .collect();
            if present.len() < 2 {
                continue;
            }
            let median = |axis: usize| {
                let mut v: Vec<f64> = present.iter().map(|(_, p)| p[axis]).collect();
                v.sort_by(f64::total_cmp);
                v[v.len() / 2]
            };
            let mid = Vec3::new(median(0), median(1), median(2));
            for (name, p) in &present {
                let d = (p - mid).norm();
                let already = out.iter().any(|(n, _): &(String, String)| n == *name);
                let far = d.is_nan() || d > PLAUSIBLE_MARKER_SPREAD_M;
                if far && !already && out.len() < 3 {
                    out.push((
                        name.to_string(),
                        format!(
                            "{}: marker `{name}`, frame {}: {} m from the other markers (more than {PLAUSIBLE_MARKER_SPREAD_M} m)",
                            self.source,
                            frame + 1,
                            crate::math::eng(d)
                        ),
                    ));
                }
            }
            if out.len() >= 3 {
                break;
            }
        }
        out.into_iter().map(|(_, m)| m).collect()
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// True if there are no frames.
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }

    /// Checks the invariants every reader guarantees: a finite positive sample rate, at least
    /// [`MIN_FRAMES`] frames, strictly increasing finite times, one sample per frame for every
    /// marker, and no NaN or infinite coordinate (missing samples are `None`).
    pub fn validate(&self) -> Result<(), MotionError> {
        let file = &self.source;
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return Err(MotionError::Invalid {
                file: file.clone(),
                message: format!(
                    "sample rate {} Hz is not a positive number; set the data rate in the file",
                    self.sample_rate_hz
                ),
            });
        }
        check_times(file, &self.times_s, frame_at)?;
        for (name, samples) in &self.markers {
            if samples.len() != self.times_s.len() {
                return Err(MotionError::Invalid {
                    file: file.clone(),
                    message: format!(
                        "marker `{name}` has {} samples for {} frames",
                        samples.len(),
                        self.times_s.len()
                    ),
                });
            }
            if let Some(i) = samples
                .iter()
                .position(|s| s.is_some_and(|p| !p.iter().all(|c| c.is_finite())))
            {
                return Err(MotionError::NonFinite {
                    file: file.clone(),
                    at: frame_at(i),
                    marker: name.clone(),
                });
            }
        }
        Ok(())
    }
}

impl From<&Motion> for MarkerData {
    /// The landmarks of a motion as markers named after the landmarks (for writing a TRC).
    fn from(motion: &Motion) -> Self {
        MarkerData {
            source: motion.source.clone(),
            sample_rate_hz: motion.sample_rate_hz,
            times_s: motion.times_s.clone(),
            markers: motion
                .landmarks
                .iter()
                .map(|(k, v)| (k.clone(), v.iter().map(|p| Some(*p)).collect()))
                .collect(),
        }
    }
}

/// Parses a unit name as it appears in TRC, CSV and C3D files: `mm`, `cm`, `m` (also
/// `millimetres`, `meters`, …; case-insensitive, surrounding blanks ignored).
pub fn parse_unit(text: &str) -> Option<LengthUnit> {
    match text.trim().to_ascii_lowercase().as_str() {
        "mm" | "millimeter" | "millimeters" | "millimetre" | "millimetres" => Some(LengthUnit::Mm),
        "cm" | "centimeter" | "centimeters" | "centimetre" | "centimetres" => Some(LengthUnit::Cm),
        "m" | "meter" | "meters" | "metre" | "metres" => Some(LengthUnit::M),
        _ => None,
    }
}

/// Parses a decimal number in a text file; `field` names the column for the message. NaN and
/// infinities parse (callers refuse them with the marker's name).
pub(crate) fn parse_number(
    file: &str,
    line: usize,
    column: usize,
    field: impl FnOnce() -> String,
    text: &str,
) -> Result<f64, MotionError> {
    text.trim().parse::<f64>().map_err(|_| MotionError::Number {
        file: file.to_string(),
        line,
        column,
        field: field(),
        text: text.to_string(),
    })
}

/// One marker sample from three text cells: all missing (empty, or a missing-sample token such
/// as `NaN` or `-nan(ind)`, [`crate::textfile::is_missing_token`]) → missing (`None`); all
/// numbers → the point converted to metres; anything else (some coordinates missing, a number
/// that does not parse, an infinity) is an error naming line, column and marker.
#[allow(clippy::too_many_arguments)]
pub(crate) fn parse_sample(
    file: &str,
    line: usize,
    first_column: usize,
    frame: usize,
    marker: &str,
    cells: [&str; 3],
    axis_names: [&str; 3],
    metres_per_unit: f64,
) -> Result<Option<Vec3>, MotionError> {
    let empty = cells.map(crate::textfile::is_missing_cell);
    if empty.iter().all(|e| *e) {
        return Ok(None);
    }
    if empty.iter().any(|e| *e) {
        let missing: Vec<String> = (0..3)
            .filter(|&k| empty[k])
            .map(|k| match cells[k].trim() {
                "" => format!("{} empty", axis_names[k]),
                t => format!("{} `{t}`", axis_names[k]),
            })
            .collect();
        return Err(MotionError::Format {
            file: file.to_string(),
            line,
            message: format!(
                "frame {}: marker `{marker}` (columns {}–{}) has only some of its coordinates \
                 ({} missing); a missing sample has all three cells empty or NaN, a sample all \
                 three numbers",
                frame + 1,
                first_column,
                first_column + 2,
                missing.join(", ")
            ),
        });
    }
    let mut p = Vec3::zeros();
    for k in 0..3 {
        let v = parse_number(
            file,
            line,
            first_column + k,
            || format!("{marker} {}", axis_names[k]),
            cells[k],
        )?;
        if !v.is_finite() {
            return Err(MotionError::NonFinite {
                file: file.to_string(),
                at: format!("line {line} (frame {})", frame + 1),
                marker: marker.to_string(),
            });
        }
        p[k] = v * metres_per_unit;
    }
    Ok(Some(p))
}
