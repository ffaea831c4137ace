//! Text input shared by every reader (motion files, ratings, EMG, trials, the reference tables)
//! and the atomic file write shared by every writer.
//!
//! In: a path or bytes. Out: UTF-8 text with a leading byte-order mark dropped ([`read_text`],
//! [`decode`]), a [`Table`] with named columns and typed cell access ([`table`]), or a
//! [`FileError`] naming the file, the 1-based line and the column. Readers with an error type of
//! their own (`MotionError`, `AnalysisError`, `EffortError`) convert a [`FileError`] into it.
//!
//! ```
//! use shoulderlab::textfile::{Comments, Table, TableFormat};
//! const FORMAT: TableFormat = TableFormat {
//!     what: "example file",
//!     delimiter: ',',
//!     comments: Comments::Anywhere,
//!     quotes: false,
//!     header_rule: "the header must name `time_s` and `force_n`",
//! };
//! let table = Table::parse("# a comment\ntime_s,force_n\n0.0,12.5\n0.1,oops\n", "f.csv", FORMAT)?;
//! let mut rows = table.rows();
//! let first = rows.next().expect("a row")?;
//! assert_eq!(first.f64("force_n")?, 12.5);
//! let second = rows.next().expect("a row")?;
//! let e = second.f64("force_n").expect_err("not a number");
//! assert_eq!(e.to_string(), "f.csv, line 4, column 2 (force_n): `oops` is not a finite number");
//! # Ok::<(), shoulderlab::textfile::FileError>(())
//! ```

pub mod error;
pub mod table;

pub use error::{ColumnAt, FileError, FileErrorKind, NOT_UTF8};
pub use table::{numbered_lines, ColumnKey, Comments, Row, Table, TableFormat};

use std::path::Path;

/// Decode `bytes` as UTF-8 with a leading byte-order mark dropped, or return the 1-based line
/// of the first invalid byte.
pub fn decode_utf8(bytes: &[u8]) -> Result<&str, usize> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        bytes[..e.valid_up_to()]
            .iter()
            .filter(|b| **b == b'\n')
            .count()
            + 1
    })?;
    Ok(text.strip_prefix('\u{feff}').unwrap_or(text))
}

/// [`decode_utf8`] with the failure as a [`FileErrorKind::NotUtf8`] error at its line; `file`
/// names the file in messages.
pub fn decode<'a>(file: &str, bytes: &'a [u8]) -> Result<&'a str, FileError> {
    decode_utf8(bytes).map_err(|line| FileError::at_line(file, line, FileErrorKind::NotUtf8))
}

/// Read a whole file as bytes; `what` says what the file is in the message of a failure
/// (`cannot read the EMG file: …`).
pub fn read_bytes(path: &Path, what: &'static str) -> Result<Vec<u8>, FileError> {
    std::fs::read(path).map_err(|error| FileError {
        file: path.display().to_string(),
        line: None,
        column: None,
        kind: FileErrorKind::Io { what, error },
    })
}

/// The spellings of a missing sample that lab software writes into text tables, besides an
/// empty cell (issue 31): `NaN` in any case with an optional sign (`nan`, `-nan`, `+NaN`), the
/// C runtime's `nan(ind)` / `-nan(ind)` / `nan(snan)` (glibc and the Universal CRT, e.g.
/// MATLAB on Windows), the older Microsoft runtime's `1.#IND`, `-1.#IND`, `1.#QNAN`,
/// `-1.#QNAN` (also with trailing digits, `-1.#IND00`), and the spreadsheet error `#N/A`.
/// Blanks around the token are ignored. Infinities are *not* missing samples (`inf` is a
/// broken value, refused by the readers).
///
/// ```
/// use shoulderlab::textfile::is_missing_token;
/// for t in ["NaN", "nan", "-nan(ind)", "-1.#IND", "1.#QNAN", "#N/A", " NAN "] {
///     assert!(is_missing_token(t), "{t}");
/// }
/// for t in ["", "0", "inf", "-1.5", "NaNa", "N/A?"] {
///     assert!(!is_missing_token(t), "{t}");
/// }
/// ```
pub fn is_missing_token(text: &str) -> bool {
    let t = text.trim();
    if t.eq_ignore_ascii_case("#N/A") {
        return true;
    }
    let unsigned = t.strip_prefix(['-', '+']).unwrap_or(t);
    let lower = unsigned.to_ascii_lowercase();
    match lower.as_str() {
        "nan" | "nan(ind)" | "nan(snan)" | "nan(qnan)" => return true,
        _ => {}
    }
    // The old Microsoft runtime: `1.#IND`, `1.#QNAN`, `1.#SNAN`, with optional trailing digits.
    for stem in ["1.#ind", "1.#qnan", "1.#snan"] {
        if let Some(rest) = lower.strip_prefix(stem) {
            return rest.bytes().all(|b| b.is_ascii_digit());
        }
    }
    false
}

/// Whether a cell is a missing sample: empty (blanks only) or a [`is_missing_token`] spelling.
pub fn is_missing_cell(text: &str) -> bool {
    text.trim().is_empty() || is_missing_token(text)
}

/// Read a whole file as UTF-8 text (a leading byte-order mark dropped); `what` says what the
/// file is in messages.
pub fn read_text(path: &Path, what: &'static str) -> Result<String, FileError> {
    let bytes = read_bytes(path, what)?;
    let text = decode(&path.display().to_string(), &bytes)?;
    Ok(text.to_string())
}

/// Write `bytes` to `path` atomically: to a temporary file in the same folder, synced, then
/// renamed over `path`, so that a reader never sees a half-written file and a failed write
/// leaves the old file as it was.
pub fn write_atomic(path: &std::path::Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".to_string());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
