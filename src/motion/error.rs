//! Why a motion file was refused or a motion cannot be used ([`MotionError`]), and the file
//! I/O of the readers that maps its failures to it.
//!
//! In: I/O and parse failures. Out: a [`MotionError`] naming the file, line or frame, marker
//! and what to do.

/// A refused motion file or a motion that cannot be used: which file, where, and what to do.
///
/// Frame numbers in messages are 1-based; `line` and `column` are 1-based file positions.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    /// The file could not be read.
    #[error("{file}: cannot read the motion file: {source}")]
    Io {
        /// File path.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The file could not be written.
    #[error("{file}: cannot write the motion file: {source}")]
    Write {
        /// File path.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The layout of the file is wrong (missing header line, wrong field count, truncated).
    #[error("{file}, line {line}: {message}")]
    Format {
        /// File path.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what to do.
        message: String,
    },
    /// A field that must be a number is not one.
    #[error(
        "{file}, line {line}, column {column} ({field}): `{text}` is not a number; \
         write a decimal number (e.g. 12.5) or leave the cell empty for a missing sample"
    )]
    Number {
        /// File path.
        file: String,
        /// 1-based line number.
        line: usize,
        /// 1-based column (field) number.
        column: usize,
        /// What the column holds (e.g. `RSHO_y`, `Time`).
        field: String,
        /// The offending text.
        text: String,
    },
    /// A sample is NaN or infinite.
    #[error(
        "{file}: {at}, marker `{marker}`: the coordinate is NaN or infinite; \
         mark a missing sample as an empty field instead"
    )]
    NonFinite {
        /// File path.
        file: String,
        /// Where: `frame N` or `line L (frame N)`.
        at: String,
        /// Marker name.
        marker: String,
    },
    /// Sample times are not strictly increasing, or not finite.
    #[error("{file}: {at}: {message}")]
    Time {
        /// File path.
        file: String,
        /// Where: `frame N` or `line L (frame N)`.
        at: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// Too few frames to differentiate.
    #[error(
        "{file}: {frames} frame(s); at least {min} are needed (central differences need a \
         neighbour on each side, docs/model.md §2.4)"
    )]
    TooFewFrames {
        /// File path.
        file: String,
        /// Frames found.
        frames: usize,
        /// Frames needed.
        min: usize,
    },
    /// Length units are missing, unknown or ambiguous.
    #[error("{file}: {message}")]
    Units {
        /// File path.
        file: String,
        /// What is wrong and how to declare the units.
        message: String,
    },
    /// A C3D file was refused (wrong magic, truncated, inconsistent parameters).
    #[error("{file}: not a readable C3D file: {reason}")]
    C3d {
        /// File path.
        file: String,
        /// What is wrong.
        reason: C3dError,
    },
    /// The file's axis convention is not the one given, or cannot be told
    /// ([`super::axes`]).
    #[error("{file}: {message}")]
    Axes {
        /// File path.
        file: String,
        /// What the markers showed and the `--axes` to pass.
        message: String,
    },
    /// Inconsistent data (e.g. a trajectory whose length differs from the time base).
    #[error("{file}: {message}")]
    Invalid {
        /// File path.
        file: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A required model landmark has no marker in the file.
    #[error(
        "{file}: required landmark `{landmark}` not found; looked for marker(s) {looked_for}; \
         map it in the landmark config (`[landmarks] {landmark} = \"YOUR_MARKER\"`)"
    )]
    MissingLandmark {
        /// File path.
        file: String,
        /// Model landmark name.
        landmark: String,
        /// The marker names tried, comma-separated and quoted.
        looked_for: String,
    },
    /// A gap that may not be filled (too long, or at the start or end of the trial).
    #[error(
        "{file}: marker `{marker}` is missing in frames {first_frame}–{last_frame} ({frames} \
         frame(s)): {message}"
    )]
    Gap {
        /// File path.
        file: String,
        /// Marker name.
        marker: String,
        /// First missing frame, 1-based.
        first_frame: usize,
        /// Last missing frame, 1-based.
        last_frame: usize,
        /// Length of the gap \[frames\].
        frames: usize,
        /// Why it was not filled and what to do.
        message: String,
    },
    /// A trajectory could not be filtered or differentiated.
    #[error("{file}: landmark `{landmark}`: {source}")]
    Signal {
        /// File path.
        file: String,
        /// Landmark name.
        landmark: String,
        /// Cause.
        source: FilterError,
    },
    /// The landmark config file is malformed.
    #[error("{file}: landmark config: {message}")]
    Config {
        /// File path.
        file: String,
        /// Parser message (names the key and line) or what is wrong.
        message: String,
    },
}

/// Reads a whole file as bytes, mapping the error to [`MotionError::Io`].
pub(crate) fn read_bytes(path: &std::path::Path) -> Result<Vec<u8>, MotionError> {
    Ok(crate::textfile::read_bytes(path, "motion file")?)
}

/// Decodes text (UTF-8, a leading BOM dropped), mapping failure to a [`MotionError::Format`].
pub(crate) fn decode_text<'a>(file: &str, bytes: &'a [u8]) -> Result<&'a str, MotionError> {
    Ok(crate::textfile::decode(file, bytes)?)
}

impl From<crate::textfile::FileError> for MotionError {
    /// A refused text file (read by [`crate::textfile`]) as a motion error: `Io`, `Number`
    /// for a cell that is not a number, `Format` for the rest (not UTF-8, no header, an empty
    /// or repeated column name, a wrong cell count).
    fn from(e: crate::textfile::FileError) -> Self {
        use crate::textfile::FileErrorKind;
        let message = e.message();
        match (e.kind, e.line, e.column) {
            (FileErrorKind::Io { error, .. }, _, _) => MotionError::Io {
                file: e.file,
                source: error,
            },
            (FileErrorKind::NotANumber { text }, Some(line), Some(column)) => MotionError::Number {
                file: e.file,
                line,
                column: column.number,
                field: column.name,
                text,
            },
            (_, Some(line), _) => MotionError::Format {
                file: e.file,
                line,
                message,
            },
            (_, None, _) => MotionError::Invalid {
                file: e.file,
                message,
            },
        }
    }
}

/// Writes `contents` to `path` atomically: to a temporary file in the same folder, then renamed
/// over `path`, so that a reader never sees a half-written file.
pub(crate) fn write_atomically(path: &std::path::Path, contents: &[u8]) -> Result<(), MotionError> {
    crate::textfile::write_atomic(path, contents).map_err(|source| MotionError::Write {
        file: path.display().to_string(),
        source,
    })
}

/// Why a C3D file was refused: a header or parameter section this reader checks, or a failure
/// inside `c3dio`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum C3dError {
    /// Shorter than one header block.
    #[error("{0} bytes, shorter than the 512-byte header; the file is truncated or not C3D")]
    ShortHeader(usize),
    /// The second byte is not 0x50.
    #[error("wrong magic: byte 2 is 0x{0:02x}, a C3D file has 0x50 there; this is not a C3D file")]
    WrongMagic(u8),
    /// The header's parameter block pointer is 0.
    #[error("the header's parameter block pointer (byte 1) is 0")]
    NoParameterPointer,
    /// The parameter section starts past the end of the file.
    #[error(
        "the parameter section starts in block {block} but the file has only {bytes} bytes; \
         the file is truncated"
    )]
    ParametersPastEnd {
        /// The 1-based block.
        block: usize,
        /// File size \[bytes\].
        bytes: usize,
    },
    /// The processor byte is none of Intel, DEC, MIPS.
    #[error(
        "unknown processor type 0x{0:02x} in the parameter section (expected 0x54 Intel, 0x55 \
         DEC or 0x56 MIPS)"
    )]
    UnknownProcessor(u8),
    /// The data section does not follow the parameter section.
    #[error(
        "the data section (block {data_block}) does not start after the parameter section \
         (block {param_block})"
    )]
    DataBeforeParameters {
        /// Data section block.
        data_block: usize,
        /// Parameter section block.
        param_block: usize,
    },
    /// The data section starts past the end of the file.
    #[error(
        "the data section starts in block {block} but the file has only {bytes} bytes; the file \
         is truncated"
    )]
    DataPastEnd {
        /// The 1-based block.
        block: usize,
        /// File size \[bytes\].
        bytes: usize,
    },
    /// The last frame is before the first.
    #[error("the header's last frame {last} is before its first frame {first}")]
    FrameRange {
        /// First frame.
        first: usize,
        /// Last frame.
        last: usize,
    },
    /// Fewer data bytes than the header's frames need.
    #[error(
        "the header declares {frames} frames of {points} points ({needed} bytes of data) but \
         only {available} bytes follow the parameter section; the file is truncated"
    )]
    DataTruncated {
        /// Frames declared.
        frames: usize,
        /// Points declared.
        points: usize,
        /// Bytes they need.
        needed: usize,
        /// Bytes present.
        available: usize,
    },
    /// The parameters' counts need far more data than the file has.
    #[error(
        "the parameters declare {frames} frames of {points} points and {analog} analog channels \
         ({needed} bytes of data) but only {available} bytes follow; the file is malformed"
    )]
    ParameterCountsTooLarge {
        /// Frames declared.
        frames: usize,
        /// Points declared.
        points: usize,
        /// Analog channels declared.
        analog: usize,
        /// Bytes they need.
        needed: usize,
        /// Bytes present.
        available: usize,
    },
    /// A parameter record is cut or out of place.
    #[error("the parameter section is malformed ({0})")]
    Malformed(&'static str),
    /// A record's offset points past the section.
    #[error(
        "parameter record `{name}` points {offset} bytes on, past the end of the parameter \
         section; the file is malformed"
    )]
    RecordPastEnd {
        /// Record name (printable characters).
        name: String,
        /// The offset word.
        offset: usize,
    },
    /// A parameter's data type is not a C3D type.
    #[error(
        "parameter {name} has data type {ty} (a C3D type is -1, 1, 2 or 4); the file is malformed"
    )]
    BadType {
        /// Parameter name.
        name: String,
        /// The type byte.
        ty: i8,
    },
    /// A parameter's dimensions overflow when multiplied.
    #[error("parameter {0} has dimensions whose product overflows; the file is malformed")]
    DimensionsOverflow(String),
    /// A parameter's data size overflows.
    #[error("parameter {0} has a data size that overflows; the file is malformed")]
    SizeOverflow(String),
    /// A parameter's data do not fit in the section.
    #[error(
        "parameter {name} declares {size} bytes of data that do not fit in the parameter \
         section; the file is malformed"
    )]
    DataPastSection {
        /// Parameter name.
        name: String,
        /// Data size \[bytes\].
        size: usize,
    },
    /// A description runs past the section.
    #[error(
        "the description of `{0}` runs past the end of the parameter section; the file is \
         malformed"
    )]
    DescriptionPastEnd(String),
    /// `c3dio` returned an error (its debug text).
    #[error("c3dio: {0:?}; the file is malformed or truncated")]
    C3dio(String),
    /// `c3dio` panicked.
    #[error("c3dio could not parse the parameter or data section (it is malformed or truncated)")]
    C3dioPanic,
    /// The point rate is not positive.
    #[error("point rate {0} Hz is not a positive number (header word 11 / POINT:RATE)")]
    BadRate(f64),
    /// A point is missing in the data section.
    #[error("point {point} missing in frame {frame} of the data section")]
    MissingPoint {
        /// 1-based point.
        point: usize,
        /// 1-based frame.
        frame: usize,
    },
}

/// Why a signal could not be filtered or differentiated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilterError {
    /// The cut-off is not inside (0, f_s / 2).
    #[error(
        "the low-pass filter's cut-off {cutoff_hz} Hz must be positive and below half the \
         sample rate ({sample_rate_hz} Hz / 2): the motion is sampled too slowly for it; \
         lower it with --cutoff HZ (or --cutoff none for landmarks that are already \
         filtered), or record at more than twice the cut-off (library: \
         `DynamicsOptions::cutoff_hz`)"
    )]
    InvalidCutoff {
        /// Requested cut-off \[Hz\].
        cutoff_hz: f64,
        /// Sample rate \[Hz\].
        sample_rate_hz: f64,
    },
    /// The sample interval is not a positive number.
    #[error("sample interval {dt} s must be a positive number")]
    InvalidStep {
        /// Sample interval \[s\].
        dt: f64,
    },
    /// Too few samples.
    #[error("{len} sample(s); at least {min} are needed")]
    TooShort {
        /// Samples given.
        len: usize,
        /// Samples needed.
        min: usize,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} (0-based) is NaN or infinite; fill or remove it first")]
    NonFinite {
        /// Index of the first bad sample.
        index: usize,
    },
}
