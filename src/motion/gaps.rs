//! Gaps (missing samples) in marker trajectories (docs/model.md §2.4: "gaps … with a clear error or
//! an explicit, reported interpolation; never invent data silently").
//!
//! [`fill_gaps`] fills interior gaps of at most `max_gap_frames` frames by linear interpolation
//! in time between the last sample before and the first sample after the gap, and returns a
//! [`GapReport`] listing every filled gap. A longer gap, or a gap at the start or end of the
//! trial (nothing to interpolate from on one side), is an error naming the marker and the
//! frames; in that case nothing is modified.

use std::collections::BTreeMap;
use std::fmt;

use super::{MarkerData, MotionError};

/// One filled gap.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FilledGap {
    /// Marker name.
    pub marker: String,
    /// Index (0-based) of the first interpolated frame.
    pub start_index: usize,
    /// Number of interpolated frames.
    pub frames: usize,
}

/// What [`fill_gaps`] did: every filled gap, in marker then frame order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GapReport {
    /// The longest gap that was allowed \[frames\].
    pub max_gap_frames: usize,
    /// Filled gaps.
    pub filled: Vec<FilledGap>,
}

impl GapReport {
    /// True if nothing was filled.
    pub fn is_empty(&self) -> bool {
        self.filled.is_empty()
    }

    /// Total interpolated frames over all markers.
    pub fn total_frames(&self) -> usize {
        self.filled.iter().map(|g| g.frames).sum()
    }

    /// Interpolated frames per marker (markers without gaps are absent).
    pub fn frames_per_marker(&self) -> BTreeMap<String, usize> {
        let mut m = BTreeMap::new();
        for g in &self.filled {
            *m.entry(g.marker.clone()).or_insert(0) += g.frames;
        }
        m
    }
}

impl fmt::Display for GapReport {
    /// One line per filled gap, frames 1-based: `RSHO: frames 12–14 (3) interpolated`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.filled.is_empty() {
            return writeln!(f, "no gaps filled");
        }
        for g in &self.filled {
            writeln!(
                f,
                "{}: frames {}–{} ({}) interpolated linearly",
                g.marker,
                g.start_index + 1,
                g.start_index + g.frames,
                g.frames
            )?;
        }
        Ok(())
    }
}

/// Runs of missing samples, `(start index, length)`, in order.
fn runs(samples: &[Option<crate::math::Vec3>]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < samples.len() {
        if samples[i].is_none() {
            let start = i;
            while i < samples.len() && samples[i].is_none() {
                i += 1;
            }
            out.push((start, i - start));
        } else {
            i += 1;
        }
    }
    out
}

/// Fills the gaps of every marker (module docs). On error `data` is left unchanged.
pub fn fill_gaps(data: &mut MarkerData, max_gap_frames: usize) -> Result<GapReport, MotionError> {
    let all: Vec<String> = data.markers.keys().cloned().collect();
    let names: Vec<&str> = all.iter().map(String::as_str).collect();
    fill_gaps_of(data, &names, max_gap_frames)
}

/// [`fill_gaps`] for the named markers only (others are left as they are, gaps included); a
/// name that is not in `data` is an error.
pub fn fill_gaps_of(
    data: &mut MarkerData,
    markers: &[&str],
    max_gap_frames: usize,
) -> Result<GapReport, MotionError> {
    let file = data.source.clone();
    let n = data.times_s.len();
    // Check everything first, so that an error leaves the data untouched.
    let mut plan = Vec::new();
    for name in markers {
        let samples = data
            .markers
            .get(*name)
            .ok_or_else(|| MotionError::Invalid {
                file: file.clone(),
                message: format!("no marker `{name}` to fill gaps in"),
            })?;
        if samples.len() != n {
            return Err(MotionError::Invalid {
                file: file.clone(),
                message: format!(
                    "marker `{name}` has {} samples for {n} frames",
                    samples.len()
                ),
            });
        }
        for (start, len) in runs(samples) {
            let gap = |message: String| MotionError::Gap {
                file: file.clone(),
                marker: name.to_string(),
                first_frame: start + 1,
                last_frame: start + len,
                frames: len,
                message,
            };
            if start == 0 || start + len == n {
                let which = if len == n {
                    "the marker is never present"
                } else if start == 0 {
                    "the gap is at the start of the trial"
                } else {
                    "the gap is at the end of the trial"
                };
                return Err(gap(format!(
                    "{which}, so there is nothing to interpolate from on one side; trim the \
                     trial or fix the marker in the capture software"
                )));
            }
            if len > max_gap_frames {
                return Err(gap(format!(
                    "longer than the {max_gap_frames} frame(s) allowed for interpolation; fill \
                     it in the capture software or allow longer gaps (--max-gap N)"
                )));
            }
            plan.push((name.to_string(), start, len));
        }
    }
    let mut report = GapReport {
        max_gap_frames,
        filled: Vec::new(),
    };
    for (name, start, len) in plan {
        let times = &data.times_s;
        let Some(samples) = data.markers.get_mut(&name) else {
            continue;
        };
        let (Some(a), Some(b)) = (samples[start - 1], samples[start + len]) else {
            continue;
        };
        let (ta, tb) = (times[start - 1], times[start + len]);
        for (i, sample) in samples.iter_mut().enumerate().skip(start).take(len) {
            let w = (times[i] - ta) / (tb - ta);
            *sample = Some(a + (b - a) * w);
        }
        report.filled.push(FilledGap {
            marker: name,
            start_index: start,
            frames: len,
        });
    }
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vec3;

    fn data(samples: Vec<Option<Vec3>>) -> MarkerData {
        let n = samples.len();
        MarkerData {
            source: "t".into(),
            sample_rate_hz: 10.0,
            times_s: (0..n).map(|i| i as f64 * 0.1).collect(),
            markers: [("M".to_string(), samples)].into_iter().collect(),
        }
    }

    #[test]
    fn interior_gap_filled_linearly_and_reported() {
        let p = |x: f64| Some(Vec3::new(x, 0.0, 0.0));
        let mut d = data(vec![p(0.0), None, None, p(3.0), p(4.0)]);
        let r = fill_gaps(&mut d, 2).expect("fillable");
        assert_eq!(r.filled.len(), 1);
        assert_eq!(r.filled[0].start_index, 1);
        assert_eq!(r.total_frames(), 2);
        let x: Vec<f64> = d.markers["M"]
            .iter()
            .map(|s| s.map_or(-1.0, |v| v.x))
            .collect();
        for (a, b) in x.iter().zip([0.0, 1.0, 2.0, 3.0, 4.0]) {
            assert!((a - b).abs() < 1e-12);
        }
        assert!(r.to_string().contains("frames 2–3"));
    }

    #[test]
    fn long_and_end_gaps_refused_untouched() {
        let p = |x: f64| Some(Vec3::new(x, 0.0, 0.0));
        let mut d = data(vec![p(0.0), None, None, None, p(4.0)]);
        let before = d.clone();
        let e = fill_gaps(&mut d, 2)
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("`M`") && e.contains("frames 2–4"), "{e}");
        assert_eq!(d, before);
        let mut d = data(vec![p(0.0), p(1.0), p(2.0), None]);
        let e = fill_gaps(&mut d, 5)
            .expect_err("must be refused")
            .to_string();
        assert!(
            e.contains("end of the trial") && e.contains("frames 4–4"),
            "{e}"
        );
    }
}
