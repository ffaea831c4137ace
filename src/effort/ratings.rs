//! The ratings table (a user's rated trials: the effort rating and the predictors of each) and
//! the regression terms built from its columns, eq 8's term set among them.
//!
//! In: columns (from [`super::read_ratings_csv`] or built by hand). Out: a validated
//! [`RatingsTable`]; a [`Term`]'s values over its rows.

use std::fmt;

use super::equations::{BORG_MAX, BORG_MIN, EQ8_AZIMUTH_CENTRE_DEG, EQ8_ELEVATION_CENTRE_CM};
use super::error::{EffortError, FitError};

/// One predictor column of a ratings table.
#[derive(Clone, Debug, PartialEq)]
pub struct PredictorColumn {
    /// Header name (e.g. `tau_n`, `nmfp_20_middle_deltoid`).
    pub name: String,
    /// One value per rated trial, in the column's own unit.
    pub values: Vec<f64>,
}

/// A user's rated trials: the effort rating of each trial and its predictors.
#[derive(Clone, Debug, PartialEq)]
pub struct RatingsTable {
    /// Where the table came from, for messages.
    pub source: String,
    /// The rated effort of each trial \[Borg CR-10\].
    pub effort: Vec<f64>,
    /// The subject of each trial, when the file has a `subject` column (not modelled: the fits
    /// are fixed-effects only).
    pub subject: Option<Vec<String>>,
    /// Predictor columns, in file order.
    pub columns: Vec<PredictorColumn>,
}

/// Column names of a ratings file that are not predictors.
pub const RATINGS_LABEL_COLUMNS: [&str; 3] = ["effort", "subject", "trial"];

/// The least number of rated trials a table must have: the smallest model (intercept + one
/// predictor) has two parameters and needs one residual degree of freedom.
pub const MIN_RATED_TRIALS: usize = 3;

impl RatingsTable {
    /// A validated table: every column as long as `effort`, every value finite, names unique
    /// and not reserved, at least one predictor and [`MIN_RATED_TRIALS`] rows.
    pub fn new(
        source: &str,
        effort: Vec<f64>,
        subject: Option<Vec<String>>,
        columns: Vec<PredictorColumn>,
    ) -> Result<Self, EffortError> {
        let file = source.to_string();
        let n = effort.len();
        if columns.is_empty() {
            return Err(EffortError::NoPredictor { file });
        }
        if n < MIN_RATED_TRIALS {
            return Err(EffortError::TooFewRows {
                file,
                rows: n,
                needed: MIN_RATED_TRIALS,
                model: "intercept + one predictor".into(),
            });
        }
        let bad = |message: String| EffortError::Table {
            file: source.to_string(),
            message,
        };
        if effort.iter().any(|v| !v.is_finite()) {
            return Err(bad("an effort rating is not a finite number".into()));
        }
        if effort.iter().all(|v| *v == effort[0]) {
            return Err(bad(format!(
                "every effort rating is {}: a fit needs ratings that differ (r² is undefined)",
                effort[0]
            )));
        }
        if let Some(s) = &subject {
            if s.len() != n {
                return Err(bad(format!(
                    "`subject` has {} rows, `effort` has {n}",
                    s.len()
                )));
            }
        }
        for (i, c) in columns.iter().enumerate() {
            if RATINGS_LABEL_COLUMNS.contains(&c.name.as_str()) || c.name.is_empty() {
                return Err(bad(format!("`{}` cannot be a predictor name", c.name)));
            }
            if columns[..i].iter().any(|o| o.name == c.name) {
                return Err(bad(format!("column `{}` appears twice", c.name)));
            }
            if c.values.len() != n {
                return Err(bad(format!(
                    "column `{}` has {} rows, `effort` has {n}",
                    c.name,
                    c.values.len()
                )));
            }
            if c.values.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!("column `{}` has a non-finite value", c.name)));
            }
        }
        Ok(Self {
            source: file,
            effort,
            subject,
            columns,
        })
    }

    /// What is implausible in the table (issue 16), one sentence each: ratings outside the
    /// Borg CR-10 scale 0–10 (the scale's "above 10", an absolute maximum beyond the strongest
    /// effort ever felt, is let through by `--allow-implausible` only), and the subject columns
    /// `stature_m` outside 1.0–2.5 m, `strength_nm` outside 5–300 N·m, `mass_kg` outside
    /// 25–250 kg (the presets' ranges widened; **Decision**, DECISIONS-hostile.md).
    pub fn implausible(&self) -> Vec<String> {
        let mut out = Vec::new();
        let first_outside = |values: &[f64], lo: f64, hi: f64| {
            values
                .iter()
                .position(|v| !(lo..=hi).contains(v))
                .map(|k| (k, values[k]))
        };
        if let Some((k, v)) = first_outside(&self.effort, BORG_MIN, BORG_MAX) {
            out.push(format!(
                "{}: rated trial {}: effort {v} is outside the Borg CR-10 scale (0–10)",
                self.source,
                k + 1
            ));
        }
        for (name, lo, hi, unit) in [
            ("stature_m", 1.0, 2.5, "m"),
            ("strength_nm", 5.0, 300.0, "N·m"),
            ("mass_kg", 25.0, 250.0, "kg"),
        ] {
            if let Some((k, v)) = self.column(name).and_then(|c| first_outside(c, lo, hi)) {
                out.push(format!(
                    "{}: rated trial {}: {name} {v} is outside {lo}–{hi} {unit}",
                    self.source,
                    k + 1
                ));
            }
        }
        out
    }

    /// Number of rated trials.
    pub fn n_rows(&self) -> usize {
        self.effort.len()
    }

    /// A predictor column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| c.values.as_slice())
    }

    /// Number of distinct subjects (0 without a `subject` column).
    pub fn n_subjects(&self) -> usize {
        self.subject.as_ref().map_or(0, |s| {
            let mut v: Vec<&String> = s.iter().collect();
            v.sort();
            v.dedup();
            v.len()
        })
    }

    /// The default stepwise candidates: every predictor column in file order, then eq 8's
    /// centred squares `(elevation_cm − 41)²` and `(azimuth_deg − 55)²` when those columns
    /// exist. (Other squares can be given as columns of their own, or through
    /// [`FitOptions::candidates`](crate::effort::fit::FitOptions::candidates).)
    pub fn candidate_terms(&self) -> Vec<Term> {
        let mut terms: Vec<Term> = self
            .columns
            .iter()
            .map(|c| Term::Column(c.name.clone()))
            .collect();
        for (col, centre) in [
            ("elevation_cm", EQ8_ELEVATION_CENTRE_CM),
            ("azimuth_deg", EQ8_AZIMUTH_CENTRE_DEG),
        ] {
            if self.column(col).is_some() {
                terms.push(Term::centred_square(col, centre));
            }
        }
        terms
    }
}

/// A regression term built from the columns of a [`RatingsTable`].
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// A column as it is.
    Column(String),
    /// `(column − centre)²`, as eq 8's elevation and azimuth terms.
    CentredSquare {
        /// Column name.
        column: String,
        /// Centre, in the column's unit.
        centre: f64,
    },
}

impl Term {
    /// A plain column term.
    pub fn column(name: &str) -> Self {
        Term::Column(name.to_string())
    }

    /// A `(column − centre)²` term.
    pub fn centred_square(name: &str, centre: f64) -> Self {
        Term::CentredSquare {
            column: name.to_string(),
            centre,
        }
    }

    /// The column the term is built from.
    pub fn source_column(&self) -> &str {
        match self {
            Term::Column(c) | Term::CentredSquare { column: c, .. } => c,
        }
    }

    /// The term's values over the table's rows, checked against the number of ratings.
    pub fn checked_values(&self, table: &RatingsTable) -> Result<Vec<f64>, FitError> {
        let column = self.source_column().to_string();
        let v = self.values(table).ok_or_else(|| FitError::MissingColumn {
            column: column.clone(),
        })?;
        if v.len() != table.n_rows() {
            return Err(FitError::ColumnLength {
                column,
                rows: v.len(),
                expected: table.n_rows(),
            });
        }
        Ok(v)
    }

    /// The term's values over the table's rows, or `None` when its column is absent.
    pub fn values(&self, table: &RatingsTable) -> Option<Vec<f64>> {
        let col = table.column(self.source_column())?;
        Some(match self {
            Term::Column(_) => col.to_vec(),
            Term::CentredSquare { centre, .. } => {
                col.iter().map(|v| (v - centre) * (v - centre)).collect()
            }
        })
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Term::Column(c) => write!(f, "{c}"),
            Term::CentredSquare { column, centre } if *centre == 0.0 => write!(f, "{column}^2"),
            Term::CentredSquare { column, centre } => write!(f, "({column} - {centre})^2"),
        }
    }
}

/// The eq 8 terms and coefficients, in the dissertation's order (the intercept is
/// [`EQ8_INTERCEPT`](crate::effort::equations::EQ8_INTERCEPT)).
pub fn eq8_terms() -> [(Term, f64); 8] {
    [
        (Term::column("tau_n"), 18.1),
        (Term::column("strength_nm"), 0.1),
        (Term::column("stature_m"), -8.6),
        (Term::column("elevation_cm"), 0.014),
        (
            Term::centred_square("elevation_cm", EQ8_ELEVATION_CENTRE_CM),
            0.001,
        ),
        (Term::column("azimuth_deg"), 0.005),
        (
            Term::centred_square("azimuth_deg", EQ8_AZIMUTH_CENTRE_DEG),
            0.0001,
        ),
        (Term::column("distance_pct"), 0.016),
    ]
}
