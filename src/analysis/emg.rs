//! EMG trials from a CSV file (values in % MVC), for the evaluation methods of docs/model.md §7.
//!
//! # Layout
//! ```text
//! # lines starting with # are comments; blank lines are skipped
//! trial,subject,azimuth_deg,time_s,20_middle_deltoid,22_anterior_deltoid,upper_trapezius
//! rest,,,,2.0,1.5,3.0
//! rest,s02,,,1.0,1.2,2.5
//! t01,s01,45,0.00,2.1,1.6,3.2
//! t01,s01,45,0.04,2.4,1.9,3.1
//! ```
//! - The first non-comment line is the header: `trial`, `subject`, `azimuth_deg`, `time_s`
//!   (any order), then one column per recorded muscle element. Cells are separated by commas
//!   (no quoting); blanks around cells are ignored.
//! - A muscle column is named by its Appendix F number and snake-case name
//!   (`20_middle_deltoid`, `5_pectoralis_major_i_sternal`; the name is
//!   [`snake_case`](crate::model::asset::snake_case) of [`ELEMENT_NAMES`](crate::model::asset::ELEMENT_NAMES)), by the snake-case name alone (`middle_deltoid`), or by
//!   one of the aliases in [`EMG_ALIASES`] (`upper_trapezius`, …). Anything else is an error, and
//!   so is a number whose name does not match (`20_anterior_deltoid`) or two columns for one
//!   element.
//! - Values are EMG amplitudes in **% MVC** (a processed envelope, not raw EMG).
//! - **Rest levels**: rows whose `trial` cell is `rest`. With an empty `subject` the row applies
//!   to every subject without a row of its own; with a subject it applies to that subject.
//!   Their `azimuth_deg` and `time_s` cells are ignored (may be empty). Every subject needs a
//!   rest level (its own or the shared one), and at most one row each.
//! - Every other row is one sample of a trial: `trial` and `subject` are non-empty text,
//!   `azimuth_deg` \[deg\], `time_s` \[s\] and the muscle cells are finite numbers (no empty
//!   cells, no NaN). A trial's rows share one subject and one azimuth; its times increase
//!   strictly (rows of one trial need not be adjacent, but their order is their time order).

use std::collections::BTreeMap;
use std::path::Path;

pub use super::muscle_names::{muscle_from_name, muscle_key, EMG_ALIASES};
use super::AnalysisError;
use crate::textfile::{read_text, Comments, Table, TableFormat};

/// Required columns of an EMG file, besides the muscle columns.
pub const EMG_LABEL_COLUMNS: [&str; 4] = ["trial", "subject", "azimuth_deg", "time_s"];

/// The `trial` cell that marks a rest-level row.
pub const REST_TRIAL: &str = "rest";

/// One trial's EMG.
#[derive(Clone, Debug, PartialEq)]
pub struct EmgTrial {
    /// Trial id (matches a model trial's id).
    pub id: String,
    /// Subject id.
    pub subject: String,
    /// Target azimuth \[deg\].
    pub azimuth_deg: f64,
    /// First line of the trial in the file.
    pub line: usize,
    /// Sample times \[s\], increasing.
    pub times_s: Vec<f64>,
    /// EMG \[% MVC\], one series per recorded muscle (order of [`EmgData::muscles`]).
    pub emg_pct_mvc: Vec<Vec<f64>>,
    /// Rest level of each recorded muscle for this trial's subject \[% MVC\].
    pub rest_pct_mvc: Vec<f64>,
}

/// An EMG file read.
#[derive(Clone, Debug, PartialEq)]
pub struct EmgData {
    /// The file, for messages.
    pub source: String,
    /// Recorded muscle elements, Appendix F numbers (1–38), in column order.
    pub muscles: Vec<usize>,
    /// Trials in order of first appearance.
    pub trials: Vec<EmgTrial>,
}

/// How an EMG file is written (module docs).
pub const EMG_FORMAT: TableFormat = TableFormat {
    what: "EMG file",
    delimiter: ',',
    comments: Comments::Anywhere,
    quotes: false,
    header_rule: "an EMG file needs `trial,subject,azimuth_deg,time_s` and one column per muscle",
};

/// Reads an EMG CSV file (layout in the module docs).
pub fn read_emg_csv(path: &Path) -> Result<EmgData, AnalysisError> {
    let text = read_text(path, EMG_FORMAT.what)?;
    parse_emg_csv(&text, &path.display().to_string())
}

/// The muscle columns of an EMG header: the elements' Appendix F numbers and their 0-based
/// column indices, in column order.
fn muscle_columns(table: &Table<'_>) -> Result<(Vec<usize>, Vec<usize>), AnalysisError> {
    let file = || table.file().to_string();
    let header_line = table.header_line();
    let names = table.names();
    let format = |line: usize, message: String| AnalysisError::Format {
        file: file(),
        line,
        message,
    };
    let mut muscles = Vec::new();
    let mut muscle_cols = Vec::new();
    for (c, name) in names.iter().enumerate() {
        if EMG_LABEL_COLUMNS.contains(&name.as_str()) {
            continue;
        }
        let k = muscle_from_name(name).map_err(|hint| AnalysisError::UnknownMuscle {
            file: file(),
            line: header_line,
            column: c + 1,
            name: name.to_string(),
            hint,
        })?;
        if let Some(i) = muscles.iter().position(|&m| m == k) {
            return Err(format(
                header_line,
                format!(
                    "columns {} (`{}`) and {} (`{name}`) both name element {}",
                    muscle_cols[i] + 1,
                    names[muscle_cols[i]],
                    c + 1,
                    muscle_key(k)
                ),
            ));
        }
        muscles.push(k);
        muscle_cols.push(c);
    }
    if muscles.is_empty() {
        return Err(format(
            header_line,
            "no muscle column; add one per recorded muscle, e.g. `20_middle_deltoid`".into(),
        ));
    }
    Ok((muscles, muscle_cols))
}

/// Parses EMG CSV text (layout in the module docs); `source` names the file.
pub fn parse_emg_csv(text: &str, source: &str) -> Result<EmgData, AnalysisError> {
    let file = || source.to_string();
    let format = |line: usize, message: String| AnalysisError::Format {
        file: file(),
        line,
        message,
    };
    let table = Table::parse(text, source, EMG_FORMAT)?;
    let header_line = table.header_line();
    let mut label = [0; 4];
    for (slot, want) in label.iter_mut().zip(EMG_LABEL_COLUMNS) {
        *slot = table.column(want)?;
    }
    let [c_trial, c_subject, c_azimuth, c_time] = label;
    let (muscles, muscle_cols) = muscle_columns(&table)?;
    // Rest rows: subject ("" = shared) → (line, levels).
    let mut rest: BTreeMap<String, (usize, Vec<f64>)> = BTreeMap::new();
    let mut trials: Vec<EmgTrial> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    for row in table.rows() {
        let row = row?;
        let line = row.line();
        let values = muscle_cols
            .iter()
            .map(|&c| row.f64(c))
            .collect::<Result<Vec<f64>, _>>()?;
        let trial = row.cell(c_trial);
        let subject = row.cell(c_subject);
        if trial == REST_TRIAL {
            if let Some((first, _)) = rest.get(subject) {
                return Err(format(
                    line,
                    format!(
                        "a second rest row for {} (the first is on line {first})",
                        if subject.is_empty() {
                            "all subjects".to_string()
                        } else {
                            format!("subject `{subject}`")
                        }
                    ),
                ));
            }
            rest.insert(subject.to_string(), (line, values));
            continue;
        }
        for (c, what) in [(c_trial, "trial"), (c_subject, "subject")] {
            if row.cell(c).is_empty() {
                return Err(format(
                    line,
                    format!("column {} (`{what}`) is empty; name the {what}", c + 1),
                ));
            }
        }
        let azimuth_deg = row.f64(c_azimuth)?;
        let time_s = row.f64(c_time)?;
        let i = *index.entry(trial.to_string()).or_insert_with(|| {
            trials.push(EmgTrial {
                id: trial.to_string(),
                subject: subject.to_string(),
                azimuth_deg,
                line,
                times_s: Vec::new(),
                emg_pct_mvc: vec![Vec::new(); muscles.len()],
                rest_pct_mvc: Vec::new(),
            });
            trials.len() - 1
        });
        let t = &mut trials[i];
        if t.subject != subject {
            return Err(AnalysisError::Inconsistent {
                file: file(),
                line,
                message: format!(
                    "trial `{trial}` has subject `{subject}` here but `{}` on line {}; a trial \
                     belongs to one subject",
                    t.subject, t.line
                ),
            });
        }
        if t.azimuth_deg != azimuth_deg {
            return Err(AnalysisError::Inconsistent {
                file: file(),
                line,
                message: format!(
                    "trial `{trial}` has azimuth {azimuth_deg} here but {} on line {}",
                    t.azimuth_deg, t.line
                ),
            });
        }
        if let Some(&prev) = t.times_s.last() {
            if time_s <= prev {
                return Err(AnalysisError::Inconsistent {
                    file: file(),
                    line,
                    message: format!(
                        "time {time_s} s of trial `{trial}` does not follow its previous \
                         sample ({prev} s); times must increase within a trial"
                    ),
                });
            }
        }
        t.times_s.push(time_s);
        for (series, v) in t.emg_pct_mvc.iter_mut().zip(values) {
            series.push(v);
        }
    }
    if trials.is_empty() {
        return Err(format(header_line, "no trial rows after the header".into()));
    }
    for t in &mut trials {
        let levels = rest
            .get(&t.subject)
            .or_else(|| rest.get(""))
            .ok_or_else(|| AnalysisError::MissingRest {
                file: file(),
                subject: t.subject.clone(),
            })?;
        t.rest_pct_mvc = levels.1.clone();
    }
    Ok(EmgData {
        source: source.to_string(),
        muscles,
        trials,
    })
}
