//! The reach envelope table (`shoulderlab envelope --out map.csv`; docs/model.md §8.1): one row
//! per grid point, in grid order (azimuth slowest, distance fastest).
//!
//! In: an [`Envelope`]. Out: CSV text ([`envelope_csv`]).
//!
//! # Columns (in this order)
//! `subject`, `azimuth, elevation, distance` (the target: deg, deg, % of maximum reach), `status`
//! (`solved`, `not_solved`, `unreachable`), `target_x_m, target_y_m, target_z_m` (the grip at
//! the hold, lab frame), the hold posture `plane_deg, humeral_elevation_deg, rotation_deg,
//! elbow_deg, forearm_deg, torso_lean_deg, torso_lean_azimuth_deg, torso_twist_deg` (as `shoulderlab pose`
//! takes them: humeral elevation 0 = hanging), `load_kg, shoulder_torque_nm` (static resultant
//! at GH), `effort_eq7, effort_eq8` (Borg CR-10, raw regression values; τn the hold's static
//! torque over τS, D55), `max_nmfp` (fraction of F_max), `max_nmfp_element` (Appendix F number),
//! `max_nmfp_name`, `gh_contact_n` (|G|), `stability_margin` (1 − shear ratio over the
//! polygon's, docs/model.md §5.4), `capable_female_pct, capable_male_pct` (percent capable of
//! the hold posture, docs/model.md §8.2: the share of the sampled women and men who can hold
//! it; empty unless asked for, `shoulderlab envelope --measure capable` or `--capable`),
//! `reason` (why not solved or out of reach, quoted).
//!
//! An empty cell is a value that was not computed: out of reach, nothing but the target (and
//! the target point where the line has a maximum reach); not solved, no muscle measure.
//! Never a NaN.

use std::fmt::Write as _;

use super::format::cell;
use crate::envelope::Envelope;
use crate::model::asset::ELEMENT_NAMES;

/// The header (module docs).
pub const ENVELOPE_COLUMNS: [&str; 28] = [
    "subject",
    "azimuth",
    "elevation",
    "distance",
    "status",
    "target_x_m",
    "target_y_m",
    "target_z_m",
    "plane_deg",
    "humeral_elevation_deg",
    "rotation_deg",
    "elbow_deg",
    "forearm_deg",
    "torso_lean_deg",
    "torso_lean_azimuth_deg",
    "torso_twist_deg",
    "load_kg",
    "shoulder_torque_nm",
    "effort_eq7",
    "effort_eq8",
    "max_nmfp",
    "max_nmfp_element",
    "max_nmfp_name",
    "gh_contact_n",
    "stability_margin",
    "capable_female_pct",
    "capable_male_pct",
    "reason",
];

/// The envelope as CSV (module docs), header first.
pub fn envelope_csv(env: &Envelope) -> String {
    let mut out = ENVELOPE_COLUMNS.join(",");
    out.push('\n');
    let opt = |v: Option<f64>| v.map_or_else(String::new, cell);
    for p in &env.points {
        let tp = p.target_point;
        let angles: [Option<f64>; 8] = match &p.posture {
            Some(q) => [
                q.humerus.alpha.to_degrees(),
                q.humerus.beta.to_degrees() + 90.0,
                q.humerus.gamma.to_degrees(),
                q.elbow_flexion.to_degrees(),
                q.forearm_rotation.to_degrees(),
                q.torso_flexion.to_degrees(),
                q.torso_azimuth.to_degrees(),
                q.torso_twist.to_degrees(),
            ]
            .map(Some),
            None => [None; 8],
        };
        let mut cells: Vec<String> = vec![
            format!("\"{}\"", env.subject.replace('"', "'")),
            cell(p.target.azimuth_deg),
            cell(p.target.elevation_deg),
            cell(p.target.distance_pct),
            p.status.name().to_string(),
            opt(tp.map(|t| t.x)),
            opt(tp.map(|t| t.y)),
            opt(tp.map(|t| t.z)),
        ];
        cells.extend(angles.map(opt));
        cells.extend([
            opt(p.load_kg),
            opt(p.shoulder_torque_nm),
            opt(p.effort_eq7),
            opt(p.effort_eq8),
            opt(p.max_nmfp),
            p.max_nmfp_element
                .map_or_else(String::new, |k| k.to_string()),
            p.max_nmfp_element
                .and_then(|k| ELEMENT_NAMES.get(k - 1))
                .map_or_else(String::new, |n| format!("\"{n}\"")),
            opt(p.gh_contact_n),
            opt(p.stability_margin),
            opt(p.capable.and_then(|c| c.female.percent())),
            opt(p.capable.and_then(|c| c.male.percent())),
            p.reason
                .as_deref()
                .map_or_else(String::new, |r| format!("\"{}\"", r.replace('"', "'"))),
        ]);
        let _ = writeln!(out, "{}", cells.join(","));
    }
    out
}
