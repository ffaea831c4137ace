//! Marker trajectories in a plain CSV layout (docs/model.md §2.3), read into [`MarkerData`].
//!
//! # Layout
//! ```text
//! # units=mm
//! time,RSHO_x,RSHO_y,RSHO_z,RELB_x,RELB_y,RELB_z
//! 0.00,412.1,233.0,1301.5,,,
//! 0.04,412.3,233.1,1301.2,455.0,180.2,1020.7
//! ```
//! - Lines before the header that start with `#` are comments. A comment `# units=mm` (or `cm`,
//!   `m`; blanks around `=` allowed) declares the length unit.
//! - The header is `time` followed by three columns per marker, `<name>_x,<name>_y,<name>_z` in
//!   that order (the suffixes are case-insensitive). Time is in seconds.
//! - Every row has as many cells as the header (the one table reader, [`crate::textfile`]). An
//!   empty cell, or a missing-sample token (`NaN`, `nan`, `-nan(ind)`, `-1.#IND`, `1.#QNAN`,
//!   `#N/A`: [`crate::textfile::is_missing_token`]), is a missing sample; a marker's three
//!   cells are either all numbers or all missing. [`parse_csv_selected`] reads only the
//!   markers a landmark map uses (the others' cells are not read).
//!   Blank lines are skipped; after the header a `#` line is a row, not a comment.
//! - Times must increase strictly, with a uniform step (each step within 10 % of the median step;
//!   dropped frames belong in the file as rows with empty cells). The sample rate is
//!   `(frames − 1) / (t_last − t_first)`.
//!
//! # Units: declared, or detected only when unambiguous
//! A unit must be declared with `# units=…`, unless it can be detected from the data. With
//! `v` = the absolute values of all coordinates present in the file:
//! - every `v < 3` → metres (a lab volume in millimetres or centimetres has larger numbers);
//! - every `v > 50` → millimetres (no marker on a seated subject is 50 m away);
//! - anything else is **ambiguous** and refused, with a message saying to add `# units=mm`
//!   (or `cm`, `m`) before the header. Centimetres are never guessed.

use std::collections::BTreeMap;
use std::path::Path;

use super::{
    check_times, decode_text, parse_number, parse_sample, parse_unit, read_bytes, LengthUnit,
    MarkerData, MotionError,
};
use crate::math::Vec3;
use crate::textfile::{Comments, Table, TableFormat};

/// Largest |coordinate| for which undeclared data are taken as metres.
pub const METRES_IF_ALL_BELOW: f64 = 3.0;
/// Smallest |coordinate| for which undeclared data are taken as millimetres.
pub const MILLIMETRES_IF_ALL_ABOVE: f64 = 50.0;
/// Largest allowed relative deviation of a time step from the mean step.
pub const MAX_STEP_DEVIATION: f64 = 0.10;

/// How the length unit of a CSV file was established.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitSource {
    /// From a `# units=…` comment.
    Declared,
    /// Detected from the magnitudes of the coordinates (module docs give the rule).
    Detected,
}

/// A CSV file read: the data in metres and how the unit was found.
#[derive(Clone, Debug, PartialEq)]
pub struct CsvMarkers {
    /// The marker data \[m\].
    pub data: MarkerData,
    /// The unit of the numbers in the file.
    pub unit: LengthUnit,
    /// Whether the unit was declared or detected.
    pub unit_source: UnitSource,
}

/// Reads a CSV marker file (layout in the module docs).
pub fn read_csv(path: &Path) -> Result<CsvMarkers, MotionError> {
    let bytes = read_bytes(path)?;
    parse_csv_bytes(&bytes, &path.display().to_string())
}

/// Parses CSV bytes (UTF-8 text); `source` names the file in messages.
pub fn parse_csv_bytes(bytes: &[u8], source: &str) -> Result<CsvMarkers, MotionError> {
    parse_csv(decode_text(source, bytes)?, source)
}

/// How a marker CSV file is written (module docs): comments only before the header.
pub const CSV_FORMAT: TableFormat = TableFormat {
    what: "motion file",
    delimiter: ',',
    comments: Comments::BeforeHeader,
    quotes: false,
    header_rule: "the header is `time` followed by `<name>_x,<name>_y,<name>_z` per marker",
};

/// Parses CSV text; `source` names the file in messages.
pub fn parse_csv(text: &str, source: &str) -> Result<CsvMarkers, MotionError> {
    parse_csv_selected(text, source, &|names| vec![true; names.len()])
}

/// [`parse_csv_bytes`] reading only the markers `select` keeps.
pub fn parse_csv_bytes_selected(
    bytes: &[u8],
    source: &str,
    select: super::data::MarkerSelect<'_>,
) -> Result<CsvMarkers, MotionError> {
    parse_csv_selected(decode_text(source, bytes)?, source, select)
}

/// [`parse_csv`] reading only the markers `select` keeps (given the header's marker names, one
/// flag per name): the other markers' cells are not read, whatever they hold, and those
/// markers are absent from the result. A detected unit is detected from the markers read.
pub fn parse_csv_selected(
    text: &str,
    source: &str,
    select: super::data::MarkerSelect<'_>,
) -> Result<CsvMarkers, MotionError> {
    let file = source;
    let table = Table::parse(text, source, CSV_FORMAT)?;
    let declared = declared_unit(file, &table)?;
    let names = marker_names(file, &table)?;
    let keep = select(&names);

    // Rows, parsed in file units (scale 1) and converted once the unit is known.
    let mut times_s = Vec::new();
    let mut row_lines = Vec::new();
    let mut tracks: Vec<Vec<Option<Vec3>>> = vec![Vec::new(); names.len()];
    for row in table.rows() {
        let row = row?;
        let n = row.line();
        if row.cell(0).is_empty() {
            return Err(MotionError::Format {
                file: file.to_string(),
                line: n,
                message: "the time cell (column 1) is empty; every row needs a time".to_string(),
            });
        }
        let frame = times_s.len();
        times_s.push(parse_number(
            file,
            n,
            1,
            || "time".to_string(),
            row.cell(0),
        )?);
        row_lines.push(n);
        for (m, name) in names.iter().enumerate() {
            if !keep.get(m).copied().unwrap_or(true) {
                continue;
            }
            let c = 1 + 3 * m;
            tracks[m].push(parse_sample(
                file,
                n,
                c + 1,
                frame,
                name,
                [row.cell(c), row.cell(c + 1), row.cell(c + 2)],
                ["x", "y", "z"],
                1.0,
            )?);
        }
    }
    let at = |i: usize| format!("line {} (frame {})", row_lines[i], i + 1);
    check_times(file, &times_s, at)?;
    let n = times_s.len();
    let span = times_s[n - 1] - times_s[0];
    let mean_step = span / (n - 1) as f64;
    let mut steps: Vec<f64> = times_s.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let typical_step = steps[(steps.len() - 1) / 2];
    for i in 1..n {
        let step = times_s[i] - times_s[i - 1];
        if (step - typical_step).abs() > MAX_STEP_DEVIATION * typical_step {
            return Err(MotionError::Time {
                file: file.to_string(),
                at: at(i),
                message: format!(
                    "time step {step} s differs from the typical (median) step {typical_step} s \
                     by more than \
                     {:.0} %; samples must be uniform (keep dropped frames as rows with empty \
                     cells)",
                    MAX_STEP_DEVIATION * 100.0
                ),
            });
        }
    }

    let (unit, unit_source) = match declared {
        Some(u) => (u, UnitSource::Declared),
        None => (detect_unit(file, &tracks)?, UnitSource::Detected),
    };
    let scale = unit.to_metres();
    for t in &mut tracks {
        for p in t.iter_mut().flatten() {
            *p *= scale;
        }
    }
    let data = MarkerData {
        source: source.to_string(),
        sample_rate_hz: 1.0 / mean_step,
        times_s,
        markers: names
            .into_iter()
            .zip(tracks)
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(m, _)| m)
            .collect::<BTreeMap<_, _>>(),
    };
    data.validate()?;
    Ok(CsvMarkers {
        data,
        unit,
        unit_source,
    })
}

/// The unit a `# units=…` comment before the header declares (the last one, if several).
fn declared_unit(file: &str, table: &Table<'_>) -> Result<Option<LengthUnit>, MotionError> {
    let mut declared = None;
    for (n, comment) in table.comments() {
        if let Some((key, value)) = comment.split_once('=') {
            if key.trim().eq_ignore_ascii_case("units") {
                let unit = parse_unit(value).ok_or_else(|| MotionError::Units {
                    file: file.to_string(),
                    message: format!(
                        "line {n}: unit `{}` is not one of mm, cm, m; write `# units=mm` \
                         (or cm, m)",
                        value.trim()
                    ),
                })?;
                declared = Some(unit);
            }
        }
    }
    Ok(declared)
}

/// The marker names of the header `time,<name>_x,<name>_y,<name>_z,…`.
fn marker_names(file: &str, table: &Table<'_>) -> Result<Vec<String>, MotionError> {
    let header_line = table.header_line();
    let format_err = |message: String| MotionError::Format {
        file: file.to_string(),
        line: header_line,
        message,
    };
    let cols = table.names();
    if !cols[0].eq_ignore_ascii_case("time") {
        return Err(format_err(format!(
            "the first header column is `{}`; it must be `time` (seconds), followed by \
             `<name>_x,<name>_y,<name>_z` per marker",
            cols[0]
        )));
    }
    if (cols.len() - 1) % 3 != 0 {
        return Err(format_err(format!(
            "{} coordinate columns after `time`; there must be three per marker \
             (`<name>_x,<name>_y,<name>_z`)",
            cols.len() - 1
        )));
    }
    let mut names: Vec<String> = Vec::new();
    for m in 0..(cols.len() - 1) / 3 {
        let c = 1 + 3 * m;
        let mut name = None;
        for (k, suffix) in ["_x", "_y", "_z"].iter().enumerate() {
            let col = cols[c + k].as_str();
            let lower = col.to_ascii_lowercase();
            let stem = lower
                .ends_with(suffix)
                .then(|| &col[..col.len() - 2])
                .filter(|s| !s.is_empty());
            match (stem, name) {
                (Some(s), None) => name = Some(s),
                (Some(s), Some(prev)) if s == prev => {}
                _ => {
                    return Err(format_err(format!(
                        "column {} is `{col}`; expected `{}{suffix}` (three columns \
                         `<name>_x,<name>_y,<name>_z` per marker, in that order)",
                        c + k + 1,
                        name.unwrap_or("<name>")
                    )))
                }
            }
        }
        let name = name.unwrap_or_default().to_string();
        if names.contains(&name) {
            return Err(format_err(format!(
                "marker `{name}` appears twice in the header; rename one of them"
            )));
        }
        names.push(name);
    }
    Ok(names)
}

/// The rule of the module docs, applied to coordinates in file units.
fn detect_unit(file: &str, tracks: &[Vec<Option<Vec3>>]) -> Result<LengthUnit, MotionError> {
    let mut lo = f64::INFINITY;
    let mut hi = 0.0f64;
    for p in tracks.iter().flatten().flatten() {
        for v in p.iter() {
            lo = lo.min(v.abs());
            hi = hi.max(v.abs());
        }
    }
    let how = "add the line `# units=mm` (or `# units=cm`, `# units=m`) before the header";
    if lo > hi {
        return Err(MotionError::Units {
            file: file.to_string(),
            message: format!(
                "the length unit is not declared and there are no coordinates to detect it \
                 from; {how}"
            ),
        });
    }
    if hi < METRES_IF_ALL_BELOW {
        Ok(LengthUnit::M)
    } else if lo > MILLIMETRES_IF_ALL_ABOVE {
        Ok(LengthUnit::Mm)
    } else {
        Err(MotionError::Units {
            file: file.to_string(),
            message: format!(
                "the length unit is not declared and is ambiguous: |coordinates| range from \
                 {lo} to {hi}, which fits neither metres (all < {METRES_IF_ALL_BELOW}) nor \
                 millimetres (all > {MILLIMETRES_IF_ALL_ABOVE}); {how}"
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_suffix_mismatch_names_column() {
        let s = "# units=m\ntime,A_x,A_z,A_y\n0,1,2,3\n0.1,1,2,3\n0.2,1,2,3\n";
        let e = parse_csv(s, "f.csv")
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("column 3") && e.contains("A_y"), "{e}");
    }

    #[test]
    fn non_uniform_step_refused() {
        let s = "# units=m\ntime,A_x,A_y,A_z\n0,1,2,3\n0.1,1,2,3\n0.5,1,2,3\n";
        let e = parse_csv(s, "f.csv")
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("line 5") && e.contains("uniform"), "{e}");
    }
}
