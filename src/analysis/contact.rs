//! Predicted against measured glenohumeral contact force (issue 31): the force an instrumented
//! shoulder implant measured (OrthoLoad; Bergmann et al.), read from its text file or a plain
//! CSV, aligned in time with a trial's predicted force, and compared.
//!
//! In: a measured force file ([`read_contact`]: the OrthoLoad text format or the plain CSV
//! below) and the predicted force per motion frame (the head's force on the glenoid, in the
//! same [`ContactFrame`], `None` for an unsolved frame; the pipeline's
//! `Evaluation::gh_contact_in` gives it). Out: a [`ContactComparison`]: the aligned rows and
//! RMSE [N and % body weight], the peak ratio, Pearson's correlation and the lag of best match
//! of the force magnitudes.
//!
//! # Files
//! - **OrthoLoad text** (the reference folder's `S8R_…_tx.txt`): free text, then a tab-separated
//!   header `Time Fgx Fgy Fgz Fg … Marker` and a units line `[s] [N] …`, then one row per
//!   sample. The forces are in the glenoid frame (Xg forward, Yg up, Zg lateral). `Marker`: 1 =
//!   kinematics exist (0 none, 2 jumps, 3 NaN in the kinematics); by default the motion's t = 0
//!   is the first row whose Marker is 1 (as the dataset's analysis takes it; Hasan et al. 2025).
//! - **CSV**: a header `time_s,fx_n,fy_n,fz_n` (time also `time_ms`; forces also `_kn`, or
//!   `_pct_bw` in percent of body weight, which needs the body weight), `#` comments before the
//!   header, one row per sample; the frame is given by the user (`--frame glenoid|thorax|lab`).
//!   Without `--offset` the CSV's t = 0 is the motion's t = 0.
//!
//! # Frames
//! - `glenoid`: OrthoLoad's glenoid frame, X anterior, Y superior, Z lateral (the model's
//!   glenoid frame, docs/model.md §5.4: anterior shear, superior shear, −compression);
//! - `thorax`: the ISB thorax frame (Wu et al. 2005: X anterior, Y superior, Z right);
//! - `lab`: the motion file's own axes (the force is turned with the motion by `--axes`).
//!
//! Both forces are the humeral head's force **on the glenoid** (an OrthoLoad Fgz < 0 pushes
//! medially, into the glenoid).
//!
//! # Alignment and measures
//! A measured sample at file time `t_f` is at motion time `t_f − offset`. The measured force is
//! interpolated linearly at each motion frame inside its span; frames outside it, unsolved
//! frames and measured samples with missing values are left out (and counted). Over the frames
//! compared, with `p`, `m` the magnitudes: RMSE = √(mean (p − m)²), also as % of body weight;
//! peak ratio = max p / max m; Pearson's r of p and m; and the **lag of best match**: the shift
//! τ (within ± [`MAX_LAG_S`], in steps of the motion's frame interval) that maximises r between
//! p(t) and m(t − τ); τ > 0 means the prediction lags the measurement.

use std::path::Path;

use crate::math::Vec3;
use crate::textfile::is_missing_cell;

/// The largest lag searched for the best match \[s\].
pub const MAX_LAG_S: f64 = 1.0;

/// The frame a force's components are in (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactFrame {
    /// OrthoLoad's glenoid frame: X anterior, Y superior, Z lateral.
    Glenoid,
    /// The ISB thorax frame: X anterior, Y superior, Z right.
    Thorax,
    /// The motion file's own axes.
    Lab,
}

impl ContactFrame {
    /// Parse `glenoid`, `thorax` or `lab`.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim().to_ascii_lowercase().as_str() {
            "glenoid" => Ok(Self::Glenoid),
            "thorax" => Ok(Self::Thorax),
            "lab" => Ok(Self::Lab),
            _ => Err(format!(
                "`{text}` is not a frame: use glenoid (X anterior, Y superior, Z lateral), \
                 thorax (ISB: X anterior, Y superior, Z right) or lab (the motion file's axes)"
            )),
        }
    }

    /// The name (`glenoid`, `thorax`, `lab`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Glenoid => "glenoid",
            Self::Thorax => "thorax",
            Self::Lab => "lab",
        }
    }
}

/// Reading or comparing a measured contact force failed: the file, line and column, and what
/// to do.
#[derive(Debug, thiserror::Error)]
pub enum ContactError {
    /// The file could not be read.
    #[error("{file}: cannot read the measured force file: {source}")]
    Io {
        /// File path.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The layout or a value is wrong.
    #[error("{file}{}: {message}", .at.as_ref().map(|a| format!(", {a}")).unwrap_or_default())]
    Format {
        /// File path.
        file: String,
        /// `line L` or `line L, column C (name)`, if known.
        at: Option<String>,
        /// What is wrong and what to do.
        message: String,
    },
    /// Nothing to compare, or a setting that cannot be used.
    #[error("{0}")]
    Compare(String),
}

/// A measured contact force (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredContact {
    /// Where it came from.
    pub source: String,
    /// Sample times in the file's own time \[s\], strictly increasing.
    pub times_s: Vec<f64>,
    /// The force on the glenoid \[N\] in [`MeasuredContact::frame`]; `None` = missing sample.
    pub force_n: Vec<Option<Vec3>>,
    /// The frame of the components.
    pub frame: ContactFrame,
    /// The file time that is the motion's t = 0 unless `--offset` says otherwise (OrthoLoad:
    /// the first row whose Marker is 1; CSV: 0).
    pub default_offset_s: f64,
    /// How the default offset was found, for the printed report.
    pub offset_note: String,
}

fn format_err(file: &str, at: Option<String>, message: String) -> ContactError {
    ContactError::Format {
        file: file.to_string(),
        at,
        message,
    }
}

/// Read a measured force file: OrthoLoad text when it has a `Time … Fgx Fgy Fgz` header
/// (its frame is the glenoid; `frame`, if given, must say so), else the CSV layout in `frame`
/// (required then). `body_weight_n` converts `_pct_bw` columns.
pub fn read_contact(
    path: &Path,
    frame: Option<ContactFrame>,
    body_weight_n: Option<f64>,
) -> Result<MeasuredContact, ContactError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| ContactError::Io {
        file: file.clone(),
        source,
    })?;
    parse_contact_bytes(&bytes, &file, frame, body_weight_n)
}

/// [`read_contact`] for bytes in memory; `source` names the file.
pub fn parse_contact_bytes(
    bytes: &[u8],
    source: &str,
    frame: Option<ContactFrame>,
    body_weight_n: Option<f64>,
) -> Result<MeasuredContact, ContactError> {
    let text = crate::textfile::decode_utf8(bytes).map_err(|line| {
        format_err(
            source,
            Some(format!("line {line}")),
            "not UTF-8 text; save the file as UTF-8".into(),
        )
    })?;
    let lines: Vec<&str> = text.lines().collect();
    let header = lines.iter().position(|l| {
        let cells: Vec<&str> = l.split_whitespace().collect();
        cells.first() == Some(&"Time") && cells.contains(&"Fgx")
    });
    match header {
        Some(h) => {
            if let Some(f) = frame.filter(|f| *f != ContactFrame::Glenoid) {
                return Err(format_err(
                    source,
                    None,
                    format!(
                        "an OrthoLoad file's forces are in the glenoid frame; --frame {} does not \
                         apply (leave it out)",
                        f.name()
                    ),
                ));
            }
            parse_orthoload(&lines, h, source)
        }
        None => {
            let frame = frame.ok_or_else(|| {
                format_err(
                    source,
                    None,
                    "not an OrthoLoad file (no `Time Fgx Fgy Fgz` header), so it is read as \
                     CSV `time_s,fx_n,fy_n,fz_n`, whose frame must be given: --frame glenoid, \
                     thorax or lab"
                        .into(),
                )
            })?;
            parse_contact_csv(&lines, source, frame, body_weight_n)
        }
    }
}

/// A number in a cell, or `None` for a missing sample; an error names the line and column.
fn number(
    file: &str,
    line: usize,
    column: usize,
    name: &str,
    cell: &str,
) -> Result<Option<f64>, ContactError> {
    if is_missing_cell(cell) {
        return Ok(None);
    }
    match cell.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(format_err(
            file,
            Some(format!("line {line}, column {column} ({name})")),
            format!("`{}` is not a finite number", cell.trim()),
        )),
    }
}

fn check_times(file: &str, times: &[f64], lines: &[usize]) -> Result<(), ContactError> {
    if times.len() < 2 {
        return Err(format_err(
            file,
            None,
            format!(
                "{} sample(s); a measured force needs at least 2 to be interpolated",
                times.len()
            ),
        ));
    }
    for i in 1..times.len() {
        if times[i] <= times[i - 1] {
            return Err(format_err(
                file,
                Some(format!("line {}", lines[i])),
                format!(
                    "time {} s is not after the previous sample's {} s; times must increase \
                     strictly",
                    times[i],
                    times[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

fn parse_orthoload(
    lines: &[&str],
    header: usize,
    file: &str,
) -> Result<MeasuredContact, ContactError> {
    let names: Vec<&str> = lines[header].split('\t').map(str::trim).collect();
    let col = |n: &str| names.iter().position(|c| *c == n);
    let (Some(ct), Some(cx), Some(cy), Some(cz)) =
        (col("Time"), col("Fgx"), col("Fgy"), col("Fgz"))
    else {
        return Err(format_err(
            file,
            Some(format!("line {}", header + 1)),
            "the header needs the tab-separated columns Time, Fgx, Fgy and Fgz".into(),
        ));
    };
    let cm = col("Marker");
    let mut first = header + 1;
    // The units line: `[s] [N] [N] [N] …`.
    if let Some(units) = lines.get(first).filter(|l| l.trim_start().starts_with('[')) {
        let u: Vec<&str> = units.split_whitespace().collect();
        for (c, name, want) in [(ct, "Time", "[s]"), (cx, "Fgx", "[N]"), (cy, "Fgy", "[N]")] {
            if let Some(got) = u.get(c) {
                if *got != want {
                    return Err(format_err(
                        file,
                        Some(format!("line {}", first + 1)),
                        format!(
                            "{name} is in {got}; ShoulderLab reads OrthoLoad files in {want} \
                             (convert the column)"
                        ),
                    ));
                }
            }
        }
        first += 1;
    }
    let mut times = Vec::new();
    let mut forces = Vec::new();
    let mut row_lines = Vec::new();
    let mut first_kinematic: Option<f64> = None;
    for (k, l) in lines.iter().enumerate().skip(first) {
        if l.trim().is_empty() {
            continue;
        }
        let n = k + 1;
        let cells: Vec<&str> = l.split('\t').collect();
        let need = [ct, cx, cy, cz].into_iter().max().unwrap_or(0) + 1;
        if cells.len() < need {
            return Err(format_err(
                file,
                Some(format!("line {n}")),
                format!(
                    "{} tab-separated cells, the header has {}; the row is incomplete or the \
                     file truncated",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let t = number(file, n, ct + 1, "Time", cells[ct])?.ok_or_else(|| {
            format_err(
                file,
                Some(format!("line {n}, column {} (Time)", ct + 1)),
                "the time is missing; every row needs one".into(),
            )
        })?;
        let f = [cx, cy, cz]
            .iter()
            .zip(["Fgx", "Fgy", "Fgz"])
            .map(|(c, name)| number(file, n, c + 1, name, cells[*c]))
            .collect::<Result<Vec<_>, _>>()?;
        let force = match (f[0], f[1], f[2]) {
            (Some(x), Some(y), Some(z)) => Some(Vec3::new(x, y, z)),
            _ => None,
        };
        if let Some(c) = cm {
            let marker = cells.get(c).map(|s| s.trim()).unwrap_or("");
            if marker == "1" && first_kinematic.is_none() {
                first_kinematic = Some(t);
            }
        }
        times.push(t);
        forces.push(force);
        row_lines.push(n);
    }
    check_times(file, &times, &row_lines)?;
    let (default_offset_s, offset_note) = match (cm, first_kinematic) {
        (Some(_), Some(t)) => (
            t,
            format!("the motion's t = 0 is the first sample marked as having kinematics (Marker 1, {t} s in the file)"),
        ),
        (Some(_), None) => {
            return Err(format_err(
                file,
                None,
                "no row has Marker 1 (kinematics exist), so the motion's start is not known; \
                 give --offset SECONDS (the file time of the motion's t = 0)"
                    .into(),
            ))
        }
        (None, _) => (
            times[0],
            format!(
                "no Marker column: the motion's t = 0 is the file's first sample ({} s)",
                times[0]
            ),
        ),
    };
    Ok(MeasuredContact {
        source: file.to_string(),
        times_s: times,
        force_n: forces,
        frame: ContactFrame::Glenoid,
        default_offset_s,
        offset_note,
    })
}

fn parse_contact_csv(
    lines: &[&str],
    file: &str,
    frame: ContactFrame,
    body_weight_n: Option<f64>,
) -> Result<MeasuredContact, ContactError> {
    let Some(h) = lines
        .iter()
        .position(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
    else {
        return Err(format_err(
            file,
            None,
            "no header; the file needs `time_s,fx_n,fy_n,fz_n` and one row per sample".into(),
        ));
    };
    let names: Vec<String> = lines[h]
        .split(',')
        .map(|c| c.trim().to_ascii_lowercase())
        .collect();
    let at_header = Some(format!("line {}", h + 1));
    let time = names
        .iter()
        .position(|c| c == "time_s" || c == "time_ms")
        .ok_or_else(|| {
            format_err(
                file,
                at_header.clone(),
                "the header has no `time_s` (or `time_ms`) column; expected \
                 `time_s,fx_n,fy_n,fz_n`"
                    .into(),
            )
        })?;
    let time_scale = if names[time] == "time_ms" { 1e-3 } else { 1.0 };
    let mut cols = [0usize; 3];
    let mut scale = [1.0; 3];
    for (k, axis) in ["fx", "fy", "fz"].iter().enumerate() {
        let found = names.iter().enumerate().find_map(|(i, c)| {
            let unit = c.strip_prefix(axis)?.strip_prefix('_')?;
            Some((i, unit.to_string()))
        });
        let Some((i, unit)) = found else {
            return Err(format_err(
                file,
                at_header.clone(),
                format!(
                    "the header has no `{axis}_n` column (or `{axis}_kn`, `{axis}_pct_bw`); \
                     expected `time_s,fx_n,fy_n,fz_n`"
                ),
            ));
        };
        cols[k] = i;
        scale[k] = match unit.as_str() {
            "n" => 1.0,
            "kn" => 1000.0,
            "pct_bw" => match body_weight_n {
                Some(bw) => bw / 100.0,
                None => {
                    return Err(format_err(
                        file,
                        at_header.clone(),
                        format!(
                            "`{axis}_pct_bw` is in percent of body weight; give --body-weight N \
                             to convert it"
                        ),
                    ))
                }
            },
            other => {
                return Err(format_err(
                    file,
                    Some(format!("line {}, column {}", h + 1, i + 1)),
                    format!(
                        "unit `{other}` of `{}` is not n, kn or pct_bw; name the column \
                         `{axis}_n`",
                        names[i]
                    ),
                ))
            }
        };
    }
    let mut times = Vec::new();
    let mut forces = Vec::new();
    let mut row_lines = Vec::new();
    for (k, l) in lines.iter().enumerate().skip(h + 1) {
        if l.trim().is_empty() {
            continue;
        }
        let n = k + 1;
        let cells: Vec<&str> = l.split(',').collect();
        if cells.len() != names.len() {
            return Err(format_err(
                file,
                Some(format!("line {n}")),
                format!(
                    "{} cells, the header has {}; every row needs as many",
                    cells.len(),
                    names.len()
                ),
            ));
        }
        let t = number(file, n, time + 1, &names[time], cells[time])?.ok_or_else(|| {
            format_err(
                file,
                Some(format!("line {n}, column {} ({})", time + 1, names[time])),
                "the time is missing; every row needs one".into(),
            )
        })?;
        let mut v = [None; 3];
        for ((out, c), s) in v.iter_mut().zip(cols).zip(scale) {
            *out = number(file, n, c + 1, &names[c], cells[c])?.map(|x| x * s);
        }
        times.push(t * time_scale);
        forces.push(match v {
            [Some(x), Some(y), Some(z)] => Some(Vec3::new(x, y, z)),
            _ => None,
        });
        row_lines.push(n);
    }
    check_times(file, &times, &row_lines)?;
    Ok(MeasuredContact {
        source: file.to_string(),
        times_s: times,
        force_n: forces,
        frame,
        default_offset_s: 0.0,
        offset_note: "the CSV's t = 0 is the motion's t = 0".into(),
    })
}

impl MeasuredContact {
    /// The force at file time `t` \[N\], linearly interpolated between the samples around it;
    /// `None` outside the samples' span or next to a missing sample.
    pub fn at(&self, t: f64) -> Option<Vec3> {
        let ts = &self.times_s;
        let inside = t >= *ts.first()? && t <= *ts.last()?;
        if !inside {
            return None;
        }
        let j = ts.partition_point(|x| *x <= t);
        if j == 0 {
            return self.force_n[0];
        }
        if j >= ts.len() {
            return self.force_n[ts.len() - 1];
        }
        let (a, b) = (self.force_n[j - 1]?, self.force_n[j]?);
        let w = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
        Some(a + (b - a) * w)
    }
}

/// One motion frame of the comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct AlignedRow {
    /// Motion time \[s\].
    pub time_s: f64,
    /// The measured file's time at this frame \[s\].
    pub measured_time_s: f64,
    /// Predicted force \[N\] (`None`: frame not solved).
    pub predicted_n: Option<Vec3>,
    /// Measured force \[N\] (`None`: outside the measurement, or a missing sample).
    pub measured_n: Option<Vec3>,
}

impl AlignedRow {
    /// `compared`, `not solved`, `no measurement` or `neither`.
    pub fn status(&self) -> &'static str {
        match (self.predicted_n.is_some(), self.measured_n.is_some()) {
            (true, true) => "compared",
            (false, true) => "not solved",
            (true, false) => "no measurement",
            (false, false) => "neither",
        }
    }
}

/// The comparison (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct ContactComparison {
    /// The frame of both forces.
    pub frame: ContactFrame,
    /// The offset used: the measured file's time at the motion's t = 0 \[s\].
    pub offset_s: f64,
    /// Body weight \[N\] the % BW figures are of.
    pub body_weight_n: f64,
    /// One row per motion frame.
    pub rows: Vec<AlignedRow>,
    /// Frames compared (solved and measured).
    pub compared: usize,
    /// Frames not solved (inside the measurement).
    pub unsolved: usize,
    /// Frames outside the measurement (or at a missing sample).
    pub unmeasured: usize,
    /// RMSE of the magnitudes \[N\].
    pub rmse_n: f64,
    /// RMSE of each component \[N\] (x, y, z of the frame).
    pub rmse_components_n: [f64; 3],
    /// Peak predicted magnitude \[N\].
    pub peak_predicted_n: f64,
    /// Peak measured magnitude \[N\].
    pub peak_measured_n: f64,
    /// Pearson's r of the magnitudes (`None` if either is constant).
    pub correlation: Option<f64>,
    /// The lag of best match \[s\] (τ > 0: the prediction lags) and its r.
    pub best_lag: Option<(f64, f64)>,
}

impl ContactComparison {
    /// RMSE of the magnitudes in % of body weight.
    pub fn rmse_pct_bw(&self) -> f64 {
        100.0 * self.rmse_n / self.body_weight_n
    }

    /// Peak predicted / peak measured magnitude.
    pub fn peak_ratio(&self) -> f64 {
        self.peak_predicted_n / self.peak_measured_n
    }
}

/// Compare `predicted` (one per motion frame at `times_s`, the head's force on the glenoid in
/// `measured.frame`, `None` unsolved) with `measured`, the motion's t = 0 at file time
/// `offset_s` (module docs). An error when no frame can be compared or the body weight is not
/// a positive number.
pub fn compare_contact(
    times_s: &[f64],
    predicted: &[Option<Vec3>],
    measured: &MeasuredContact,
    offset_s: f64,
    body_weight_n: f64,
) -> Result<ContactComparison, ContactError> {
    if !(body_weight_n.is_finite() && body_weight_n > 0.0) {
        return Err(ContactError::Compare(format!(
            "body weight {body_weight_n} N: give a positive number of newtons (--body-weight)"
        )));
    }
    if !offset_s.is_finite() {
        return Err(ContactError::Compare(format!(
            "offset {offset_s} s: give a finite number of seconds (--offset)"
        )));
    }
    if times_s.len() != predicted.len() {
        return Err(ContactError::Compare(format!(
            "{} predicted forces for {} frames",
            predicted.len(),
            times_s.len()
        )));
    }
    let rows: Vec<AlignedRow> = times_s
        .iter()
        .zip(predicted)
        .map(|(t, p)| AlignedRow {
            time_s: *t,
            measured_time_s: t + offset_s,
            predicted_n: *p,
            measured_n: measured.at(t + offset_s),
        })
        .collect();
    let pairs: Vec<(Vec3, Vec3)> = rows
        .iter()
        .filter_map(|r| Some((r.predicted_n?, r.measured_n?)))
        .collect();
    let unsolved = rows
        .iter()
        .filter(|r| r.predicted_n.is_none() && r.measured_n.is_some())
        .count();
    let unmeasured = rows.iter().filter(|r| r.measured_n.is_none()).count();
    if pairs.is_empty() {
        let span = (
            measured.times_s.first().copied().unwrap_or(0.0) - offset_s,
            measured.times_s.last().copied().unwrap_or(0.0) - offset_s,
        );
        return Err(ContactError::Compare(format!(
            "{}: no frame to compare: the measurement covers motion times {:.3}–{:.3} s with \
             offset {offset_s} s, the motion {:.3}–{:.3} s, and {unsolved} frame(s) inside it \
             are not solved; check --offset",
            measured.source,
            span.0,
            span.1,
            times_s.first().copied().unwrap_or(0.0),
            times_s.last().copied().unwrap_or(0.0)
        )));
    }
    let n = pairs.len() as f64;
    let mags: Vec<(f64, f64)> = pairs.iter().map(|(p, m)| (p.norm(), m.norm())).collect();
    let rmse_n = (mags.iter().map(|(p, m)| (p - m).powi(2)).sum::<f64>() / n).sqrt();
    let mut rmse_components_n = [0.0; 3];
    for (k, r) in rmse_components_n.iter_mut().enumerate() {
        *r = (pairs
            .iter()
            .map(|(p, m)| (p[k] - m[k]).powi(2))
            .sum::<f64>()
            / n)
            .sqrt();
    }
    let peak_predicted_n = mags.iter().map(|m| m.0).fold(0.0, f64::max);
    let peak_measured_n = mags.iter().map(|m| m.1).fold(0.0, f64::max);
    let (ps, ms): (Vec<f64>, Vec<f64>) = mags.iter().copied().unzip();
    let correlation = super::pearson(&ps, &ms).value();
    let best_lag = best_lag(&rows, measured, offset_s, times_s);
    Ok(ContactComparison {
        frame: measured.frame,
        offset_s,
        body_weight_n,
        rows,
        compared: pairs.len(),
        unsolved,
        unmeasured,
        rmse_n,
        rmse_components_n,
        peak_predicted_n,
        peak_measured_n,
        correlation,
        best_lag,
    })
}

/// The lag τ within ± [`MAX_LAG_S`] (steps of the median frame interval) maximising Pearson's
/// r between the predicted magnitude at t and the measured one at t − τ; `None` without a
/// defined r at any lag.
fn best_lag(
    rows: &[AlignedRow],
    measured: &MeasuredContact,
    offset_s: f64,
    times_s: &[f64],
) -> Option<(f64, f64)> {
    let mut steps: Vec<f64> = times_s.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let dt = *steps.get(steps.len() / 2)?;
    if dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let k_max = (MAX_LAG_S / dt).round() as i64;
    let mut best: Option<(f64, f64)> = None;
    for k in -k_max..=k_max {
        let tau = k as f64 * dt;
        let (ps, ms): (Vec<f64>, Vec<f64>) = rows
            .iter()
            .filter_map(|r| {
                let p = r.predicted_n?.norm();
                let m = measured.at(r.time_s - tau + offset_s)?.norm();
                Some((p, m))
            })
            .unzip();
        // At least half the frames overlap, so a lag is not chosen on a sliver of the trial.
        if ps.len() * 2 < rows.len().min(measured.times_s.len()) || ps.len() < 3 {
            continue;
        }
        if let Some(r) = super::pearson(&ps, &ms).value() {
            if best.is_none_or(|(_, b)| r > b) {
                best = Some((tau, r));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(rows: &str) -> String {
        format!("# synthetic\ntime_s,fx_n,fy_n,fz_n\n{rows}")
    }

    #[test]
    fn csv_units_and_missing() {
        let text = "time_ms,fx_kn,fy_pct_bw,fz_n\n0,0.1,10,NaN\n10,0.2,20,3\n20,0.3,30,4\n";
        let m = parse_contact_bytes(
            text.as_bytes(),
            "c.csv",
            Some(ContactFrame::Lab),
            Some(800.0),
        )
        .expect("read");
        assert!((m.times_s[1] - 0.01).abs() < 1e-12 && (m.times_s[2] - 0.02).abs() < 1e-12);
        assert_eq!(m.force_n[0], None);
        let f = m.force_n[1].expect("present");
        assert!((f - Vec3::new(200.0, 160.0, 3.0)).norm() < 1e-9, "{f:?}");
        let e = parse_contact_bytes(text.as_bytes(), "c.csv", Some(ContactFrame::Lab), None)
            .expect_err("needs body weight")
            .to_string();
        assert!(e.contains("--body-weight") && e.contains("c.csv"), "{e}");
    }

    #[test]
    fn bad_rows_name_line_and_column() {
        let text = csv("0,1,2,3\n0.1,1,x,3\n");
        let e = parse_contact_bytes(text.as_bytes(), "c.csv", Some(ContactFrame::Glenoid), None)
            .expect_err("bad")
            .to_string();
        assert!(
            e.contains("line 4, column 3 (fy_n)") && e.contains("`x`"),
            "{e}"
        );
        let text = csv("0,1,2,3\n0,1,2,3\n");
        let e = parse_contact_bytes(text.as_bytes(), "c.csv", Some(ContactFrame::Glenoid), None)
            .expect_err("bad")
            .to_string();
        assert!(e.contains("line 4") && e.contains("increase"), "{e}");
        let e = parse_contact_bytes(csv("0,1,2,3\n").as_bytes(), "c.csv", None, None)
            .expect_err("frame needed")
            .to_string();
        assert!(e.contains("--frame"), "{e}");
    }

    #[test]
    fn identical_forces_compare_perfectly_and_lag_is_found() {
        let times: Vec<f64> = (0..200).map(|i| i as f64 * 0.02).collect();
        let f = |t: f64| Vec3::new(0.0, 0.0, 300.0 + 200.0 * (t * 1.3).sin());
        // Measured in a file whose t = 0 is the motion's 0.5 s, delayed by 0.1 s.
        let mt: Vec<f64> = (0..500).map(|i| i as f64 * 0.01).collect();
        let m = MeasuredContact {
            source: "m".into(),
            times_s: mt.clone(),
            force_n: mt.iter().map(|t| Some(f(t + 0.5))).collect(),
            frame: ContactFrame::Glenoid,
            default_offset_s: 0.0,
            offset_note: String::new(),
        };
        let pred: Vec<Option<Vec3>> = times.iter().map(|t| Some(f(*t))).collect();
        let c = compare_contact(&times, &pred, &m, -0.5, 800.0).expect("compared");
        assert!(c.rmse_n < 1e-9, "{}", c.rmse_n);
        assert!((c.peak_ratio() - 1.0).abs() < 1e-9);
        assert!(c.correlation.expect("r") > 0.999_999);
        assert_eq!(c.best_lag.map(|l| l.0.abs() < 1e-9), Some(true));
        // Shift the prediction 0.1 s later: the best lag is +0.1 s.
        let late: Vec<Option<Vec3>> = times.iter().map(|t| Some(f(t - 0.1))).collect();
        let c = compare_contact(&times, &late, &m, -0.5, 800.0).expect("compared");
        let (lag, r) = c.best_lag.expect("lag");
        assert!((lag - 0.1).abs() < 1e-9 && r > 0.999, "{lag} {r}");
        assert!(c.rmse_n > 1.0);
        // A wrong offset leaves nothing to compare: an error naming the offset.
        let e = compare_contact(&times, &pred, &m, 100.0, 800.0)
            .expect_err("nothing")
            .to_string();
        assert!(e.contains("--offset"), "{e}");
    }
}
