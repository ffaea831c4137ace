//! The ratings CSV reader, on the one table reader ([`crate::textfile`]).
//!
//! In: a ratings CSV file or text (layout in [`read_ratings_csv`]). Out: a validated
//! [`RatingsTable`], or an [`EffortError`] naming the file, line and column.

use std::path::Path;

use super::error::EffortError;
use super::ratings::{PredictorColumn, RatingsTable, RATINGS_LABEL_COLUMNS};
use crate::textfile::{read_text, Comments, Table, TableFormat};

/// Reads a ratings CSV file.
///
/// # Layout
/// ```text
/// # lines starting with # are comments; blank lines are skipped
/// subject,trial,effort,tau_n,strength_nm,stature_m,elevation_cm,azimuth_deg,distance_pct,total_force
/// s01,t01,3.5,0.21,52.3,1.82,60,45,85,812.0
/// s01,t02,5.0,0.34,52.3,1.82,95,90,85,1140.5
/// ```
/// - The first non-comment line is the header; cells are separated by commas (no quoting),
///   surrounding blanks are ignored. Names are case-sensitive, none empty, none repeated (the
///   one table reader, [`crate::textfile`]).
/// - Required: `effort` (the rating, Borg CR-10) and at least one predictor column.
/// - Optional labels: `subject` (any text; counted, not modelled: fixed-effects fits) and
///   `trial` (any text, ignored).
/// - Every other column is a numeric predictor, in its own unit. The names the eq 8 fit needs
///   are `tau_n` \[1\], `strength_nm` \[N·m\], `stature_m` \[m\], `elevation_cm` (height above
///   the seat pan) \[cm\], `azimuth_deg` \[deg\], `distance_pct` \[% of max reach\]; muscle
///   columns such as `nmfp_20_middle_deltoid` or `total_force` \[N\] are free-form.
/// - Every data row has as many cells as the header, and every numeric cell is a finite number
///   (no empty cells, no `NaN`, no `inf`).
/// - At least [`MIN_RATED_TRIALS`](crate::effort::ratings::MIN_RATED_TRIALS) rows.
pub fn read_ratings_csv(path: &Path) -> Result<RatingsTable, EffortError> {
    let text = read_text(path, RATINGS_FORMAT.what)?;
    parse_ratings_csv(&text, &path.display().to_string())
}

/// How a ratings file is written ([`read_ratings_csv`]).
pub const RATINGS_FORMAT: TableFormat = TableFormat {
    what: "ratings file",
    delimiter: ',',
    comments: Comments::Anywhere,
    quotes: false,
    header_rule: "the header must name `effort` and at least one predictor (e.g. \
                  `effort,tau_n`), optionally `subject`",
};

/// Parses ratings CSV text (layout in [`read_ratings_csv`]); `source` names the file.
pub fn parse_ratings_csv(text: &str, source: &str) -> Result<RatingsTable, EffortError> {
    let table = Table::parse(text, source, RATINGS_FORMAT)?;
    let names = table.names();
    let effort_col = table.column("effort")?;
    let subject_col = table.find("subject");
    let predictor_cols: Vec<usize> = (0..names.len())
        .filter(|&i| !RATINGS_LABEL_COLUMNS.contains(&names[i].as_str()))
        .collect();
    if predictor_cols.is_empty() {
        return Err(EffortError::NoPredictor {
            file: source.to_string(),
        });
    }
    let mut effort = Vec::new();
    let mut subject = subject_col.map(|_| Vec::new());
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); predictor_cols.len()];
    for row in table.rows() {
        let row = row?;
        effort.push(row.f64(effort_col)?);
        if let (Some(s), Some(c)) = (subject.as_mut(), subject_col) {
            s.push(row.cell(c).to_string());
        }
        for (k, &c) in predictor_cols.iter().enumerate() {
            values[k].push(row.f64(c)?);
        }
    }
    let columns = predictor_cols
        .iter()
        .zip(values)
        .map(|(&c, values)| PredictorColumn {
            name: names[c].clone(),
            values,
        })
        .collect();
    RatingsTable::new(source, effort, subject, columns)
}
