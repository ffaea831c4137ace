//! The study table (docs/model.md §8): one row per trial of a grid, with a documented, stable
//! schema.
//!
//! In: a trial's [`Condition`] and its [`Evaluation`]. Out: the header ([`study_header`]) and a
//! row ([`study_row`]), as cells.
//!
//! # Columns (in this order)
//! `subject, sex, stature_m, mass_kg, strength_nm` (the subject's name and measures: a preset's
//! or the user's own, issue 31), `azimuth, elevation, distance, load_pct, load_kg, theta`,
//! `hand_force_x_n, hand_force_y_n, hand_force_z_n` (the external hand force on the hand, lab
//! frame, docs/model.md §3.4; 0 when none), then
//! `norm_max_torque, norm_mean_torque, norm_integrated_torque` (dynamic resultant shoulder torque
//! over τS; the integrated one in s), `static_norm_max_torque, static_norm_mean_torque,
//! static_norm_integrated_torque`, `effort_eq7, effort_eq8` (docs/model.md §6), `infeasible_frames,
//! max_residual`, `window_start_s, window_end_s` (the exertion window the torques and effort
//! run over: lift-off to return, [`crate::analysis::exertion`]), then for every element
//! NN = 01…38 (Appendix F number, snake-case name)
//! `peak_nmfp_NN_name` and then `hold_nmfp_NN_name` (nMFP as a fraction of F_max).

use super::format::cell;
use crate::dynamics::HandForce;
use crate::model::asset::{snake_case, ELEMENT_NAMES, N_ELEMENTS};
use crate::model::subject::{Sex, Subject};
use crate::motion::reach::Target;
use crate::pipeline::Evaluation;

/// The condition columns of a study row.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// The subject (its name and measures).
    pub subject: Subject,
    /// Target (synthesized reach).
    pub target: Target,
    /// Load as given [% of strength] (NaN when given in kg).
    pub load_pct: f64,
    /// Stability multiplier ϑ.
    pub theta: f64,
    /// External hand force \[N\], lab frame (docs/model.md §3.4).
    pub hand_force: HandForce,
}

/// Element column stem `NN_snake_name` (Appendix F number and name).
pub fn element_stem(i: usize) -> String {
    format!("{:02}_{}", i + 1, snake_case(ELEMENT_NAMES[i]))
}

/// The study table header (module docs).
pub fn study_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "subject",
        "sex",
        "stature_m",
        "mass_kg",
        "strength_nm",
        "azimuth",
        "elevation",
        "distance",
        "load_pct",
        "load_kg",
        "theta",
        "hand_force_x_n",
        "hand_force_y_n",
        "hand_force_z_n",
        "norm_max_torque",
        "norm_mean_torque",
        "norm_integrated_torque",
        "static_norm_max_torque",
        "static_norm_mean_torque",
        "static_norm_integrated_torque",
        "effort_eq7",
        "effort_eq8",
        "infeasible_frames",
        "max_residual",
        "window_start_s",
        "window_end_s",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for i in 0..N_ELEMENTS {
        h.push(format!("peak_nmfp_{}", element_stem(i)));
    }
    for i in 0..N_ELEMENTS {
        h.push(format!("hold_nmfp_{}", element_stem(i)));
    }
    h
}

/// One study row, in [`study_header`] order.
pub fn study_row(c: &Condition, eval: &Evaluation) -> Vec<String> {
    let s = &eval.summary;
    let num = |v: Option<f64>| v.map_or_else(String::new, cell);
    let mut r = vec![
        c.subject.name.clone(),
        match c.subject.sex {
            Sex::Male => "male".to_string(),
            Sex::Female => "female".to_string(),
        },
        c.subject.stature_m.to_string(),
        c.subject.mass_kg.to_string(),
        c.subject.strength_nm.to_string(),
        c.target.azimuth_deg.to_string(),
        c.target.elevation_deg.to_string(),
        c.target.distance_pct.to_string(),
        c.load_pct.to_string(),
        cell(s.load_kg),
        c.theta.to_string(),
        c.hand_force.lab_n[0].to_string(),
        c.hand_force.lab_n[1].to_string(),
        c.hand_force.lab_n[2].to_string(),
        cell(s.dynamic.max_fraction),
        cell(s.dynamic.mean_fraction),
        cell(s.dynamic.integrated_fraction_s),
        cell(s.static_.max_fraction),
        cell(s.static_.mean_fraction),
        cell(s.static_.integrated_fraction_s),
        num(s.effort_eq7),
        num(s.effort_eq8),
        s.infeasible_frames.to_string(),
        cell(s.max_residual),
        s.window.start_s.to_string(),
        s.window.end_s.to_string(),
    ];
    r.extend(s.peak_nmfp.iter().map(|v| cell(*v)));
    r.extend(s.hold_nmfp.iter().map(|v| cell(*v)));
    r
}

/// The first line of a shard's table (`crate::study`): `# shoulderlab study part: shard K/N of
/// C conditions; STUDY` where STUDY is the study's identity (`crate::study::StudySpec::id`).
#[derive(Clone, Debug, PartialEq)]
pub struct PartPreamble {
    /// The study's identity.
    pub study: String,
    /// K.
    pub shard_index: usize,
    /// N.
    pub shard_count: usize,
    /// Conditions of the whole study.
    pub conditions: usize,
}

/// The prefix of a shard's first line.
pub const PART_PREFIX: &str = "# shoulderlab study part: shard ";

/// The preamble line of a shard's table, with its newline.
pub fn part_preamble(p: &PartPreamble) -> String {
    format!(
        "{PART_PREFIX}{}/{} of {} conditions; {}\n",
        p.shard_index, p.shard_count, p.conditions, p.study
    )
}

/// The preamble of a shard's first line ([`part_preamble`]); `None` if it is not one.
pub fn parse_part_preamble(line: &str) -> Option<PartPreamble> {
    let rest = line.strip_prefix(PART_PREFIX)?;
    let (shard, rest) = rest.split_once(" of ")?;
    let (k, n) = shard.split_once('/')?;
    let (conditions, study) = rest.split_once(" conditions; ")?;
    Some(PartPreamble {
        study: study.to_string(),
        shard_index: k.parse().ok()?,
        shard_count: n.parse().ok()?,
        conditions: conditions.parse().ok()?,
    })
}
