//! OpenSim / Motion Analysis TRC marker files (docs/model.md §2.3): read into [`MarkerData`], write
//! from [`MarkerData`] or a [`Motion`](super::Motion) (via `MarkerData::from(&motion)`).
//!
//! The layout, tab-separated, as OpenSim's `TRCFileAdapter` writes it:
//! ```text
//! PathFileType  4  (X/Y/Z)  trial.trc
//! DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
//! 25.00  25.00  150  8  mm  25.00  1  150
//! Frame#  Time  RSHO      RELB      …
//!               X1  Y1  Z1  X2  Y2  Z2  …
//! (an optional blank line)
//! 1  0.000  x  y  z  x  y  z  …
//! ```
//! The header keys may come in any order; `DataRate`, `NumFrames`, `NumMarkers` and `Units`
//! (`mm`, `cm` or `m`) are required. The values may be separated by double tabs (as some labs'
//! OpenSim files have them) and a value may be empty; counts may be written `175.0`. A missing sample is three empty fields, or three
//! missing-sample tokens (`NaN`, `-nan(ind)`, `1.#QNAN`, `#N/A`, …:
//! [`crate::textfile::is_missing_token`]). [`parse_trc_selected`] reads only the markers a
//! landmark map uses: the others' columns are not read beyond the header. Every row must have
//! `Frame#`, `Time` and three fields per marker (a shorter row is refused as truncated; empty
//! fields after the last marker are allowed), and the number of rows must equal `NumFrames`.
//! The `Frame#` column is not interpreted; times come from the `Time` column and must increase
//! strictly. Coordinates are converted to metres.
//!
//! The writer uses the same layout with `Units` = `m`, every number in Rust's shortest
//! round-trip form (so write → read is exact), and writes to a temporary file that is renamed
//! over the target.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use super::{
    check_times, decode_text, parse_number, parse_sample, parse_unit, read_bytes, write_atomically,
    LengthUnit, MarkerData, MotionError,
};
use crate::math::Vec3;

/// Reads a TRC file. Coordinates in metres; missing samples `None`.
pub fn read_trc(path: &Path) -> Result<MarkerData, MotionError> {
    let bytes = read_bytes(path)?;
    parse_trc_bytes(&bytes, &path.display().to_string())
}

/// Parses TRC bytes (UTF-8 text); `source` names the file in messages.
pub fn parse_trc_bytes(bytes: &[u8], source: &str) -> Result<MarkerData, MotionError> {
    parse_trc(decode_text(source, bytes)?, source)
}

/// Parses TRC text; `source` names the file in messages.
pub fn parse_trc(text: &str, source: &str) -> Result<MarkerData, MotionError> {
    parse_trc_selected(text, source, &|names| vec![true; names.len()])
}

/// [`parse_trc_bytes`] reading only the markers `select` keeps (module docs).
pub fn parse_trc_bytes_selected(
    bytes: &[u8],
    source: &str,
    select: super::data::MarkerSelect<'_>,
) -> Result<MarkerData, MotionError> {
    parse_trc_selected(decode_text(source, bytes)?, source, select)
}

/// [`parse_trc`] reading only the markers `select` keeps: it is given the header's marker
/// names and answers one flag per name. The other markers' columns are counted (the row's
/// shape is checked) but not read, whatever they hold, and are absent from the result.
pub fn parse_trc_selected(
    text: &str,
    source: &str,
    select: super::data::MarkerSelect<'_>,
) -> Result<MarkerData, MotionError> {
    let mut lines = text
        .split('\n')
        .map(|l| l.strip_suffix('\r').unwrap_or(l))
        .enumerate()
        .map(|(i, l)| (i + 1, l));
    let header = parse_header(&mut lines, source, text.split('\n').count())?;
    let keep = select(&header.names);
    let rows = parse_rows(lines, &header, &keep, source)?;
    check_times(source, &rows.times_s, |i| {
        format!("line {} (frame {})", rows.lines[i], i + 1)
    })?;
    let data = MarkerData {
        source: source.to_string(),
        sample_rate_hz: header.rate_hz,
        times_s: rows.times_s,
        markers: header
            .names
            .into_iter()
            .zip(rows.tracks)
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(m, _)| m)
            .collect::<BTreeMap<_, _>>(),
    };
    data.validate()?;
    Ok(data)
}

/// What the five header lines of a TRC file say.
struct Header {
    rate_hz: f64,
    num_frames: usize,
    metres_per_unit: f64,
    names: Vec<String>,
    /// Line of the header values (for messages).
    values_line: usize,
    /// Line of the coordinate names (the last header line).
    last_line: usize,
}

/// The data rows read: times, their lines, and one track per marker.
struct Rows {
    times_s: Vec<f64>,
    lines: Vec<usize>,
    tracks: Vec<Vec<Option<Vec3>>>,
}

fn format_err(file: &str, line: usize, message: String) -> MotionError {
    MotionError::Format {
        file: file.to_string(),
        line,
        message,
    }
}

/// The header keys of line 2 paired with the values of line 3. Labs and OpenSim write the
/// values separated by one tab or by two (`100.0<TAB><TAB>100.0`), and may leave a cell empty:
/// where as many non-empty values as keys are given they pair in order (any tabbing);
/// otherwise by column (empty cells).
fn header_pairs<'a>(keys_line: &'a str, values_line: &'a str) -> Vec<(&'a str, &'a str)> {
    let keys: Vec<(usize, &str)> = keys_line
        .split('\t')
        .map(str::trim)
        .enumerate()
        .filter(|(_, k)| !k.is_empty())
        .collect();
    let raw: Vec<&str> = values_line.split('\t').map(str::trim).collect();
    let filled: Vec<&str> = raw.iter().copied().filter(|v| !v.is_empty()).collect();
    if filled.len() == keys.len() {
        keys.iter().map(|(_, k)| *k).zip(filled).collect()
    } else {
        keys.iter()
            .map(|&(col, k)| (k, raw.get(col).copied().unwrap_or("")))
            .collect()
    }
}

/// A count (NumFrames, NumMarkers): an integer, also written as `175.0`.
fn parse_count(text: &str) -> Option<usize> {
    if let Ok(n) = text.parse::<usize>() {
        return Some(n);
    }
    let v: f64 = text.parse().ok()?;
    (v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64).then_some(v as usize)
}

/// Lines 1–5: PathFileType, the header keys and values, the marker names, the coordinate names.
fn parse_header<'a>(
    lines: &mut impl Iterator<Item = (usize, &'a str)>,
    file: &str,
    total_lines: usize,
) -> Result<Header, MotionError> {
    let mut next_header = |what: &str| {
        lines.next().ok_or_else(|| {
            format_err(
                file,
                total_lines,
                format!("the file ends before the {what} line; the file is truncated"),
            )
        })
    };
    let (n1, l1) = next_header("PathFileType")?;
    if !l1.trim_start().starts_with("PathFileType") {
        return Err(format_err(
            file,
            n1,
            "not a TRC file: the first line must start with `PathFileType` \
             (e.g. `PathFileType\t4\t(X/Y/Z)\ttrial.trc`)"
                .to_string(),
        ));
    }
    let (n2, l2) = next_header("header keys (DataRate CameraRate NumFrames …)")?;
    let (n3, l3) = next_header("header values")?;
    let pairs = header_pairs(l2, l3);
    let value_of = |key: &str| -> Result<(usize, &str), MotionError> {
        let Some(col) = pairs.iter().position(|(k, _)| *k == key) else {
            return Err(format_err(
                file,
                n2,
                format!(
                    "header key `{key}` is missing; line {n2} must list DataRate, CameraRate, \
                     NumFrames, NumMarkers, Units, OrigDataRate, OrigDataStartFrame, \
                     OrigNumFrames"
                ),
            ));
        };
        match pairs[col].1 {
            "" => Err(format_err(
                file,
                n3,
                format!("no value for `{key}` (column {}) under line {n2}", col + 1),
            )),
            v => Ok((col + 1, v)),
        }
    };
    let (col, text) = value_of("DataRate")?;
    let rate_hz = parse_number(file, n3, col, || "DataRate".to_string(), text)?;
    if !(rate_hz.is_finite() && rate_hz > 0.0) {
        return Err(format_err(
            file,
            n3,
            format!("DataRate `{text}` must be a positive number of frames per second"),
        ));
    }
    let count = |key: &str| -> Result<usize, MotionError> {
        let (col, text) = value_of(key)?;
        parse_count(text).ok_or_else(|| MotionError::Number {
            file: file.to_string(),
            line: n3,
            column: col,
            field: key.to_string(),
            text: text.to_string(),
        })
    };
    let num_frames = count("NumFrames")?;
    let num_markers = count("NumMarkers")?;
    let (_, unit_text) = value_of("Units")?;
    let unit: LengthUnit = parse_unit(unit_text).ok_or_else(|| MotionError::Units {
        file: file.to_string(),
        message: format!(
            "line {n3}: Units `{unit_text}` is not one of mm, cm, m; set the Units field"
        ),
    })?;
    let (n4, l4) = next_header("marker names (Frame# Time …)")?;
    let names = marker_names(file, n4, l4, num_markers)?;
    // Line 5: X1 Y1 Z1 … (not interpreted beyond its presence).
    let (n5, l5) = next_header("coordinate names (X1 Y1 Z1 …)")?;
    if num_markers > 0 && !l5.contains("X1") {
        return Err(format_err(
            file,
            n5,
            "expected the coordinate-name line `\t\tX1\tY1\tZ1\tX2…` after the marker names"
                .to_string(),
        ));
    }
    Ok(Header {
        rate_hz,
        num_frames,
        metres_per_unit: unit.to_metres(),
        names,
        values_line: n3,
        last_line: n5,
    })
}

/// Line 4: `Frame#`, `Time` and the marker names, as many as NumMarkers, none twice.
fn marker_names(
    file: &str,
    n4: usize,
    l4: &str,
    num_markers: usize,
) -> Result<Vec<String>, MotionError> {
    let fields4: Vec<&str> = l4.split('\t').map(str::trim).collect();
    if fields4.first() != Some(&"Frame#") {
        return Err(format_err(
            file,
            n4,
            "the marker-name line must start with `Frame#\tTime`".to_string(),
        ));
    }
    let names: Vec<String> = fields4
        .iter()
        .skip(2)
        .filter(|f| !f.is_empty())
        .map(|f| f.to_string())
        .collect();
    if names.len() != num_markers {
        return Err(format_err(
            file,
            n4,
            format!(
                "{} marker names but the header says NumMarkers = {num_markers}; make them agree",
                names.len()
            ),
        ));
    }
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            return Err(format_err(
                file,
                n4,
                format!("marker name `{n}` appears twice; rename one of them"),
            ));
        }
    }
    Ok(names)
}

/// The data rows: `Frame#`, `Time` and three fields per marker each, NumFrames of them.
fn parse_rows<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    h: &Header,
    keep: &[bool],
    file: &str,
) -> Result<Rows, MotionError> {
    let num_markers = h.names.len();
    let expected_fields = 2 + 3 * num_markers;
    let mut rows = Rows {
        times_s: Vec::new(),
        lines: Vec::new(),
        tracks: vec![Vec::new(); num_markers],
    };
    let mut last_line = h.last_line;
    for (n, l) in lines {
        last_line = n;
        if l.trim().is_empty() {
            continue;
        }
        let frame = rows.times_s.len();
        if frame >= h.num_frames {
            return Err(format_err(
                file,
                n,
                format!(
                    "more data rows than NumFrames = {}; fix NumFrames in line {} or remove \
                     the extra rows",
                    h.num_frames, h.values_line
                ),
            ));
        }
        let fields: Vec<&str> = l.split('\t').collect();
        check_row_shape(file, n, &fields, expected_fields, num_markers)?;
        let t = parse_number(file, n, 2, || "Time".to_string(), fields[1])?;
        rows.times_s.push(t);
        rows.lines.push(n);
        for (m, name) in h.names.iter().enumerate() {
            if !keep.get(m).copied().unwrap_or(true) {
                continue;
            }
            let c = 2 + 3 * m;
            let s = parse_sample(
                file,
                n,
                c + 1,
                frame,
                name,
                [fields[c], fields[c + 1], fields[c + 2]],
                ["X", "Y", "Z"],
                h.metres_per_unit,
            )?;
            rows.tracks[m].push(s);
        }
    }
    if rows.times_s.len() < h.num_frames {
        return Err(format_err(
            file,
            last_line,
            format!(
                "the header says NumFrames = {} but only {} data rows follow; the file is \
                 truncated",
                h.num_frames,
                rows.times_s.len()
            ),
        ));
    }
    Ok(rows)
}

/// A data row has at least the expected fields, nothing after the last marker, and a time.
fn check_row_shape(
    file: &str,
    n: usize,
    fields: &[&str],
    expected_fields: usize,
    num_markers: usize,
) -> Result<(), MotionError> {
    if fields.len() < expected_fields {
        return Err(format_err(
            file,
            n,
            format!(
                "{} fields, expected {expected_fields} (Frame#, Time and 3 per marker); the \
                 row is incomplete or the file is truncated",
                fields.len()
            ),
        ));
    }
    if let Some(extra) = fields[expected_fields..]
        .iter()
        .position(|f| !f.trim().is_empty())
    {
        return Err(format_err(
            file,
            n,
            format!(
                "unexpected value in column {} after the last marker; NumMarkers = \
                 {num_markers}",
                expected_fields + extra + 1
            ),
        ));
    }
    if fields[1].trim().is_empty() {
        return Err(format_err(
            file,
            n,
            "the Time field (column 2) is empty; every row needs a time".to_string(),
        ));
    }
    Ok(())
}

/// The TRC text for `data` (units m, OpenSim layout); `file_name` goes into the first line.
/// Refuses marker names that would break the layout (empty, or containing tabs or newlines).
pub fn format_trc(data: &MarkerData, file_name: &str) -> Result<String, MotionError> {
    for name in data.markers.keys() {
        if name.trim().is_empty() || name.contains(['\t', '\n', '\r']) {
            return Err(MotionError::Invalid {
                file: data.source.clone(),
                message: format!(
                    "marker name `{}` cannot be written to a TRC file (empty or contains a tab \
                     or line break); rename it",
                    name.escape_debug()
                ),
            });
        }
    }
    for (name, samples) in &data.markers {
        if samples.len() != data.times_s.len() {
            return Err(MotionError::Invalid {
                file: data.source.clone(),
                message: format!(
                    "marker `{name}` has {} samples for {} frames",
                    samples.len(),
                    data.times_s.len()
                ),
            });
        }
    }
    let n = data.times_s.len();
    let m = data.markers.len();
    let rate = data.sample_rate_hz;
    let mut s = String::new();
    // Writing into a String cannot fail; the results are ignored deliberately.
    let _ = writeln!(s, "PathFileType\t4\t(X/Y/Z)\t{file_name}");
    let _ = writeln!(
        s,
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames"
    );
    let _ = writeln!(s, "{rate}\t{rate}\t{n}\t{m}\tm\t{rate}\t1\t{n}");
    s.push_str("Frame#\tTime");
    for name in data.markers.keys() {
        let _ = write!(s, "\t{name}\t\t");
    }
    s.push_str("\n\t");
    for i in 1..=m {
        let _ = write!(s, "\tX{i}\tY{i}\tZ{i}");
    }
    s.push_str("\n\n");
    for (f, t) in data.times_s.iter().enumerate() {
        let _ = write!(s, "{}\t{t}", f + 1);
        for samples in data.markers.values() {
            match samples[f] {
                Some(p) => {
                    let _ = write!(s, "\t{}\t{}\t{}", p.x, p.y, p.z);
                }
                None => s.push_str("\t\t\t"),
            }
        }
        s.push('\n');
    }
    Ok(s)
}

/// Writes `data` as a TRC file (units m, OpenSim layout) via a temporary file renamed over
/// `path`. A [`Motion`](super::Motion) is written with `write_trc(&MarkerData::from(&motion), path)`.
pub fn write_trc(data: &MarkerData, path: &Path) -> Result<(), MotionError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let text = format_trc(data, &name)?;
    write_atomically(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> String {
        "PathFileType\t4\t(X/Y/Z)\tt.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
         25\t25\t3\t2\tmm\t25\t1\t3\n\
         Frame#\tTime\tA\t\t\tB\t\t\n\
         \t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\
         \n\
         1\t0\t1\t2\t3\t4\t5\t6\n\
         2\t0.04\t1\t2\t3\t\t\t\n\
         3\t0.08\t1\t2\t3\t4\t5\t6\n"
            .to_string()
    }

    #[test]
    fn parses_and_converts_mm() {
        let d = parse_trc(&sample(), "t.trc").expect("valid");
        assert_eq!(d.len(), 3);
        assert_eq!(d.markers["A"][0], Some(Vec3::new(0.001, 0.002, 0.003)));
        assert_eq!(d.markers["B"][1], None);
    }

    #[test]
    fn missing_header_key_named() {
        let s = sample().replace("Units\t", "Unitz\t");
        let e = parse_trc(&s, "t.trc")
            .expect_err("must be refused")
            .to_string();
        assert!(e.contains("Units") && e.contains("line 2"), "{e}");
    }
}
