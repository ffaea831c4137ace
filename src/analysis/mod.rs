//! Evaluation methods (docs/model.md §7, dissertation chapter IV): trial phases, on/off
//! classification and its concordance with EMG, and correlation of hold-window nMFP with EMG;
//! and the predicted glenohumeral contact force against a measured one ([`contact`], issue 31).
//!
//! In: model trials as plain data ([`ModelTrial`]: times, resultant shoulder torque, nMFP of
//! the 38 elements per frame) and EMG trials ([`EmgData`], read by [`read_emg_csv`], % MVC).
//! Out: an [`EvaluationReport`] (printable with `Display`) from [`evaluate`](fn@evaluate):
//!
//! ```text
//! ModelTrial ── end_of_reach(torque) ──▶ reach phase [t_first, t_end] ── model_on / emg_on ──▶ OnOff
//!            ── hold_window (midpoint ± 0.5 s) ──▶ hold means of nMFP and EMG
//! OnOff over trials ── concordance (eqs 4.7–4.13) per muscle
//! hold means over trials ── pearson per muscle / composite group, subject, azimuth
//! ```
//!
//! Element numbers are the Appendix F numbers 1–38 ([`ELEMENT_NAMES`] `[k − 1]`).
//!
//! [`ELEMENT_NAMES`]: crate::model::asset::ELEMENT_NAMES

pub mod contact;
pub mod correlation;
pub mod emg;
pub mod evaluate;
pub mod exertion;
pub mod moment_arms;
pub mod muscle_names;
pub mod onoff;
pub mod trials;
pub mod window;

pub use correlation::{pearson, MuscleGroup, COMPOSITE_GROUPS};
pub use emg::{parse_emg_csv, read_emg_csv, EmgData, EmgTrial, EMG_FORMAT};
pub use evaluate::{
    evaluate, evaluate_emg_file, CorrelationRow, EvaluationOptions, EvaluationReport, ModelTrial,
    MuscleConcordance, MuscleTrial, TrialEvaluation,
};
pub use muscle_names::{muscle_from_name, muscle_key, MuscleNameError, MuscleNameProblem};
pub use onoff::{
    concordance, emg_on, model_on, Concordance, Measure, OnOff, Undefined,
    EMG_ON_THRESHOLD_PCT_MVC, MODEL_ON_THRESHOLD,
};
pub use trials::{parse_trials_csv, read_trials_csv, TrialRow, TRIALS_COLUMNS};
pub use window::{
    end_of_reach, hold_mean, hold_window, mean_in_window, HoldWindow, ReachEnd, ReachEndOptions,
};

use crate::textfile::{FileError, FileErrorKind};

/// Reading EMG or evaluating trials failed.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// The file could not be read.
    #[error("{file}: cannot read the {what}: {source}")]
    Io {
        /// File path.
        file: String,
        /// What the file is (`EMG file`, `trials file`).
        what: &'static str,
        /// Cause.
        source: std::io::Error,
    },
    /// The layout is wrong (no header, wrong number of cells, empty label, not UTF-8).
    #[error("{file}, line {line}: {message}")]
    Format {
        /// File path.
        file: String,
        /// 1-based line number.
        line: usize,
        /// What is wrong and what to do.
        message: String,
    },
    /// A required column is missing from the header.
    #[error(
        "{file}, line {line}: the header has no `{column}` column; an EMG file needs \
         `trial,subject,azimuth_deg,time_s` and one column per muscle"
    )]
    MissingColumn {
        /// File path.
        file: String,
        /// Line of the header.
        line: usize,
        /// The missing column.
        column: String,
    },
    /// A header column names no muscle element.
    #[error("{file}, line {line}, column {column}: `{name}` is not a muscle element; {hint}")]
    UnknownMuscle {
        /// File path.
        file: String,
        /// Line of the header.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The name given.
        name: String,
        /// What is wrong with the name and what to write instead.
        hint: muscle_names::MuscleNameError,
    },
    /// A cell that must be a finite number is not (text, empty, NaN or infinite).
    #[error(
        "{file}, line {line}, column {column} ({field}): `{text}` is not a finite number; \
         write a decimal number (EMG in % MVC, times in s, azimuth in deg)"
    )]
    Number {
        /// File path.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Column name.
        field: String,
        /// The cell's text.
        text: String,
    },
    /// Rows contradict each other (a trial with two subjects, times not increasing).
    #[error("{file}, line {line}: {message}")]
    Inconsistent {
        /// File path.
        file: String,
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A subject has no rest level.
    #[error(
        "{file}: no rest level for subject `{subject}`; add a row `rest,{subject},,,<rest % MVC \
         per muscle>` (or `rest,,,,…` for all subjects)"
    )]
    MissingRest {
        /// File path.
        file: String,
        /// Subject.
        subject: String,
    },
    /// A model trial passed to [`evaluate`](fn@evaluate) is malformed.
    #[error("model trial `{trial}`: {message}")]
    ModelTrial {
        /// Trial id.
        trial: String,
        /// What is wrong.
        message: String,
    },
    /// No EMG trial has a model trial of the same id.
    #[error(
        "{file}: none of its {n_emg} trials has a model trial of the same id (model trials: \
         {model}); the `trial` column must hold the model trials' ids"
    )]
    NoMatchedTrials {
        /// EMG file.
        file: String,
        /// EMG trials.
        n_emg: usize,
        /// The model trial ids (first few).
        model: String,
    },
}

impl From<FileError> for AnalysisError {
    /// A refused EMG or trials file as the variant callers match on: `Io`, `MissingColumn`,
    /// `Number` (a cell that is not a finite number), `Format` for the rest (not UTF-8, no
    /// header, a bad header, a wrong cell count, a refused cell).
    fn from(e: FileError) -> Self {
        let message = e.message();
        let line = e.line.unwrap_or(1);
        match (e.kind, e.column) {
            (FileErrorKind::Io { what, error }, _) => AnalysisError::Io {
                file: e.file,
                what,
                source: error,
            },
            (FileErrorKind::MissingColumn { name, .. }, _) => AnalysisError::MissingColumn {
                file: e.file,
                line,
                column: name,
            },
            (FileErrorKind::NotANumber { text }, Some(column)) => AnalysisError::Number {
                file: e.file,
                line,
                column: column.number,
                field: column.name,
                text,
            },
            _ => AnalysisError::Format {
                file: e.file,
                line,
                message,
            },
        }
    }
}
