//! Why a ratings table could not be read or built ([`EffortError`]) and why one model could
//! not be fitted ([`FitError`]).
//!
//! In: a refused ratings file ([`FileError`] from the one table reader) or a refused table. Out:
//! the error variants callers match on, naming the file, line and column.

use crate::textfile::{FileError, FileErrorKind};

/// Reading or building a ratings table failed.
#[derive(Debug, thiserror::Error)]
pub enum EffortError {
    /// The file could not be read.
    #[error("{file}: cannot read the ratings file: {source}")]
    Io {
        /// File path.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The layout is wrong (no header, wrong number of cells, not UTF-8).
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
        "{file}, line {line}: the header has no `{column}` column; the header must name \
         `effort` and at least one predictor (e.g. `effort,tau_n`), optionally `subject`"
    )]
    MissingColumn {
        /// File path.
        file: String,
        /// Line of the header.
        line: usize,
        /// The missing column.
        column: String,
    },
    /// The header has `effort` but no predictor column.
    #[error(
        "{file}: no predictor column; add at least one (e.g. `tau_n`, `strength_nm`, \
         `stature_m`, `elevation_cm`, `azimuth_deg`, `distance_pct`, `total_force`)"
    )]
    NoPredictor {
        /// File path.
        file: String,
    },
    /// A cell that must be a finite number is not (text, empty, NaN or infinite).
    #[error(
        "{file}, line {line}, column {column} ({field}): `{text}` is not a finite number; \
         every rated trial needs a number in every predictor column (remove the row or fill it)"
    )]
    Number {
        /// File path.
        file: String,
        /// 1-based line number.
        line: usize,
        /// 1-based column number.
        column: usize,
        /// Column name.
        field: String,
        /// The cell's text.
        text: String,
    },
    /// Fewer rated trials than a model has parameters (+1 residual degree of freedom).
    #[error("{file}: {rows} rated trials, but {model} needs at least {needed}; rate more trials")]
    TooFewRows {
        /// File path.
        file: String,
        /// Rows present.
        rows: usize,
        /// Rows needed.
        needed: usize,
        /// Which model.
        model: String,
    },
    /// The table's columns are inconsistent.
    #[error("{file}: {message}")]
    Table {
        /// File path (or source name).
        file: String,
        /// What is wrong.
        message: String,
    },
}

impl From<FileError> for EffortError {
    /// A refused ratings file as the variant callers match on: `Io`, `MissingColumn`,
    /// `Number` (a cell that is not a finite number), `Format` for the rest (not UTF-8, no
    /// header, an empty or repeated column name, a wrong cell count).
    fn from(e: FileError) -> Self {
        let message = e.message();
        let line = e.line.unwrap_or(1);
        match (e.kind, e.column) {
            (FileErrorKind::Io { error, .. }, _) => EffortError::Io {
                file: e.file,
                source: error,
            },
            (FileErrorKind::MissingColumn { name, .. }, _) => EffortError::MissingColumn {
                file: e.file,
                line,
                column: name,
            },
            (FileErrorKind::NotANumber { text }, Some(column)) => EffortError::Number {
                file: e.file,
                line,
                column: column.number,
                field: column.name,
                text,
            },
            _ => EffortError::Format {
                file: e.file,
                line,
                message,
            },
        }
    }
}

/// Why one model of a [`FitReport`](crate::effort::FitReport) could not be fitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FitError {
    /// A column the model needs is not in the table.
    #[error("the ratings have no `{column}` column, which this model needs")]
    MissingColumn {
        /// The column.
        column: String,
    },
    /// A column's length differs from the number of ratings (a table built by hand without
    /// [`RatingsTable::new`](crate::effort::ratings::RatingsTable::new)).
    #[error("column `{column}` has {rows} values for {expected} ratings")]
    ColumnLength {
        /// The column.
        column: String,
        /// Its length.
        rows: usize,
        /// The number of ratings.
        expected: usize,
    },
    /// Fewer rows than parameters + 1.
    #[error("{rows} rated trials for {params} parameters; at least {} are needed", params + 1)]
    TooFewRows {
        /// Rows.
        rows: usize,
        /// Parameters (intercept included).
        params: usize,
    },
    /// The design matrix is rank deficient (a term is constant or a combination of others).
    #[error(
        "the terms are linearly dependent (`{term}` is constant or a combination of the \
         others); vary it across trials or drop it"
    )]
    Singular {
        /// The first dependent term.
        term: String,
    },
}
