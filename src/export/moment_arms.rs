//! The moment-arm table (`shoulderlab moment-arms --out arms.csv`; issue 33): one row per
//! swept angle and element, angle slowest, the elements in the order asked.
//!
//! In: a [`MomentArmSweep`] and the subject's name. Out: CSV text ([`moment_arms_csv`]).
//!
//! # Columns (in this order)
//! `subject`; `swept` (the angle walked: `plane`, `elevation`, `rotation`, `elbow`) and
//! `angle_deg` (its value); the whole posture of the row, `plane_deg, humeral_elevation_deg,
//! rotation_deg, elbow_deg` (as `shoulderlab pose` takes them: elevation 0 = hanging, rotation
//! positive = external; the swept one equals `angle_deg`); `element` (Appendix F number),
//! `name`; `length_m` (the path length); the GH moment arm about the anatomical axes
//! (`analysis::moment_arms`, docs/model.md §11 D79) `flexion_arm_m` (+ flexion, − extension:
//! about the thorax's +x), `abduction_arm_m` (+ abduction, − adduction: about the thorax's
//! −y), `internal_rotation_arm_m` (+ internal, − external: about the humerus' long axis, elbow
//! to GH); the same moment arm in the thorax (sternum) frame `gh_x_m, gh_y_m, gh_z_m` (x right,
//! y forward, z up: what `pose` reports); `elbow_flexion_arm_m` (+ flexor); and
//! `excursion_arm_m`, −dL/dq for the swept angle q [m per rad] (the tendon-excursion moment
//! arm, OpenSim's definition).
//!
//! Moment arms are the moment on the arm (about GH) or the forearm (about the elbow) per newton
//! of tension, in metres. The GH columns are empty for an element that does not cross GH, the
//! elbow's for one that does not cross the elbow; never a NaN.

use std::fmt::Write as _;

use super::format::cell;
use crate::analysis::moment_arms::MomentArmSweep;
use crate::model::asset::ELEMENT_NAMES;

/// The header (module docs).
pub const MOMENT_ARM_COLUMNS: [&str; 18] = [
    "subject",
    "swept",
    "angle_deg",
    "plane_deg",
    "humeral_elevation_deg",
    "rotation_deg",
    "elbow_deg",
    "element",
    "name",
    "length_m",
    "flexion_arm_m",
    "abduction_arm_m",
    "internal_rotation_arm_m",
    "gh_x_m",
    "gh_y_m",
    "gh_z_m",
    "elbow_flexion_arm_m",
    "excursion_arm_m",
];

/// The sweep as CSV (module docs), header first.
pub fn moment_arms_csv(sweep: &MomentArmSweep, subject: &str) -> String {
    let mut out = MOMENT_ARM_COLUMNS.join(",");
    out.push('\n');
    let opt = |v: Option<f64>| v.map_or_else(String::new, cell);
    let quoted = |s: &str| format!("\"{}\"", s.replace('"', "'"));
    let swept = sweep.angle.field_index();
    for s in &sweep.samples {
        let mut posture = sweep.held_deg;
        posture[swept] = s.angle_deg;
        let a = s.anatomical;
        let gh = s.gh_m;
        let cells: Vec<String> = [
            quoted(subject),
            sweep.angle.name().to_string(),
            cell(s.angle_deg),
        ]
        .into_iter()
        .chain(posture.map(cell))
        .chain([
            s.element.to_string(),
            quoted(ELEMENT_NAMES[s.element - 1]),
            cell(s.length_m),
            opt(a.map(|a| a.flexion_m)),
            opt(a.map(|a| a.abduction_m)),
            opt(a.map(|a| a.internal_rotation_m)),
            opt(gh.map(|g| g[0])),
            opt(gh.map(|g| g[1])),
            opt(gh.map(|g| g[2])),
            opt(s.elbow_m),
            opt(s.excursion_m),
        ])
        .collect();
        let _ = writeln!(out, "{}", cells.join(","));
    }
    out
}
