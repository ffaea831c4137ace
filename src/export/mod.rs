//! Every file ShoulderLab writes, and the one writer that writes them: the command line, the
//! app and the browser build all call these functions, so a table has one layout wherever it
//! comes from.
//!
//! In: an [`Evaluation`](crate::pipeline::Evaluation) (and the
//! [`Scenario`](crate::scenario::Scenario) that made it), an
//! [`InverseDynamics`](crate::dynamics::InverseDynamics), a study's
//! rows, a frame's force problem, a geometry frame. Out: the text of each file, and
//! [`write::Writer`], which writes them (atomically, never over an input, never over an
//! existing file unless asked to).
//!
//! # Schema (version [`SCHEMA_VERSION`])
//! The JSON documents carry `"schema": 3`; the CSV tables keep their header on the first line
//! (spreadsheets and `pandas.read_csv` read them as they are) and follow the same version of
//! this documentation. Numbers are written with Rust's shortest round-trip formatting, so two
//! runs give byte-identical files. Element columns are named `NN_snake_name` (Appendix F number
//! and name, [`element_stem`]).
//!
//! | file | written by | rows | columns |
//! |---|---|---|---|
//! | frames CSV ([`frames_csv`]; `run --out`: `frames.csv`, app: `shoulderlab_frames.csv`) | `run`, app, browser | one per frame | `time_s, phase, status, relative_residual, shoulder_torque_nm, static_shoulder_torque_nm, shoulder_mx_nm, shoulder_my_nm, shoulder_mz_nm, elbow_flexion_torque_nm`, the joint angles \[deg\] ([`trial::JOINT_ANGLE_COLUMNS`]: `humerus_plane_of_elevation_deg, humerus_elevation_deg, humerus_axial_rotation_deg` (the model's Euler (3, −2, 1) humerothoracic sequence), `elbow_flexion_deg, forearm_rotation_deg, torso_lean_deg, torso_lean_direction_deg, torso_twist_deg, clavicle_alpha/beta/gamma_deg, scapula_alpha/beta/gamma_deg`), `force_n_NN_name` × 38, `nmfp_pct_NN_name` × 38, `gh/ac/sc_contact_x/y/z_n`, `scapulothoracic_superior_n, scapulothoracic_inferior_n`, `stability_c1_n` … `c8`, `gh_compression_n, gh_superior_shear_n, gh_anterior_shear_n, infeasible_rows` |
//! | forces STO ([`forces_sto`]; `forces.sto`) | `run`, app, browser | one per frame | OpenSim storage: `time` and the 38 element forces \[N\] |
//! | summary JSON ([`summary_json`]; `summary.json`) | `run`, app, browser | one document | `schema`, `scenario` (the scenario file's document, [`crate::scenario::file`]), `command` (the `shoulderlab run` line, or for a posture the `shoulderlab pose` line, that parses back to the same scenario), `frames`, `status`, `unsolved` (null, or frames, which, rows, advice, message), `summary` ([`crate::pipeline::TrialSummary`]; the static torque summary under `static`), `motion` (`axes`: null for a synthesized reach, else up, forward, source `given`/`detected`/`default`, note; `hand`: null, or where a file had no hand markers placed_from_forearm, hand_length_m, forearm_length_m, ratio, note), `elements` (number, name, fmax_n, peak_nmfp, hold_nmfp, status) |
//! | summary CSV ([`summary_csv`]; `summary.csv`) | `run` | one per element | `element, name, fmax_n, peak_nmfp, hold_nmfp, window_start_s, window_end_s, status` |
//! | torques CSV ([`torques_csv`]) | `torques --csv` | one per frame | `time_s`, shoulder force and moment (lab), resultant shoulder torque dynamic and static, elbow flexion torque dynamic and static, elbow and wrist force (lab), `status` |
//! | study table ([`study_header`], [`study_row`]) | `study` | one per trial | condition, normalised torques and effort over the exertion window, frames not solved, residual, the window (`window_start_s, window_end_s`), peak and hold nMFP per element ([`study`] module docs) |
//! | envelope table ([`envelope_csv`]) | `envelope --out`, app | one per grid point | `subject`, the target, `status`, the grip at the hold, the hold posture, `load_kg, shoulder_torque_nm, effort_eq7, effort_eq8, max_nmfp, max_nmfp_element, max_nmfp_name, gh_contact_n, stability_margin, reason` ([`envelope`] module docs) |
//! | system CSV ([`system_csv`]; `system_frameN.csv`) | `run --dump-system N` | one per equilibrium row, then `lower`, `upper` | `row, rhs`, one column per unknown |
//! | pose report ([`pose::PoseReport`]) | `pose --json` | one document | scale, rhythm, bone angles, segment frames, per element length, wrap state and moment arms; `static_hold` ([`static_hold::StaticHoldReport`]): the posture solved as a static hold with the load and hand force — `status`, `unsolved` (rows, advice, message), the static shoulder load, per element `fmax_n, force_n, nmfp`, the `contacts` (GH, AC, SC lab \[N\], GH on the glenoid, scapulothoracic) |
//! | model tables ([`describe::markdown`]) | `describe` | — | the element table and the equilibrium system's unknowns and rows (Markdown) |
//! | SVG drawing ([`svg::draw`]) | `pose --svg` | — | front, side and top views |
//! | moment-arm table ([`moment_arms_csv`]) | `moment-arms --out` | one per swept angle and element | `subject, swept, angle_deg`, the posture, `element, name, length_m, flexion_arm_m, abduction_arm_m, internal_rotation_arm_m, gh_x/y/z_m, elbow_flexion_arm_m, excursion_arm_m` ([`moment_arms`] module docs) |
//! | contact comparison ([`contact_csv`]) | `evaluate --contact --out` | one per motion frame | `time_s, measured_time_s, predicted_x/y/z_n, predicted_n, measured_x/y/z_n, measured_n, status` ([`contact`] module docs) |
//! | contact plot ([`contact_svg`]) | `evaluate --contact --out` | — | predicted and measured |F| over time, the measures in the title |
//!
//! # Failures are never values
//! A frame that is not solved keeps its `status` (frames CSV) and has empty cells where forces,
//! nMFP and contact forces would be; a summary value that no solved frame gives is an empty
//! cell with a `status` column (`ok`, `no frame solved`, `hold window not solved`) in the
//! summary CSV and `null` with a `status` in the JSON (`"status"` of the trial, `"unsolved"`:
//! frames, which, rows, advice); the .sto leaves unsolved frames out; the torques CSV has a
//! `status` column (`ok`, `not finite`). No table or document holds NaN or inf. The command
//! line's exit status is 1 when a run finished with unsolved frames (0 all solved, 2 error,
//! 141 standard output closed; `cli/mod.rs` and the README).
//!
//! Units are in the column names (`_n`, `_nm`, `_s`, `_pct`); nMFP columns of the study and
//! summary are fractions of F_max, those of the frames CSV percent.

pub mod contact;
pub mod describe;
pub mod envelope;
pub mod format;
pub mod moment_arms;
pub mod pose;
pub mod static_hold;
pub mod study;
pub mod svg;
pub mod system;
pub mod torques;
pub mod trial;
pub mod write;

pub use contact::{contact_csv, contact_measures_line, contact_svg, CONTACT_COLUMNS};
pub use envelope::{envelope_csv, ENVELOPE_COLUMNS};
pub use moment_arms::{moment_arms_csv, MOMENT_ARM_COLUMNS};
pub use study::{element_stem, study_header, study_row, Condition};
pub use system::system_csv;
pub use torques::torques_csv;
pub use trial::{
    forces_sto, frames_csv, summary_csv, summary_json, trial_files, write_forces_sto,
    write_frames_csv, write_trial_files, TrialFile,
};
pub use write::{WriteError, Writer};

/// The version of every table and document this module writes (module docs). 2 (issue 16):
/// `status` columns and fields, empty cells and nulls for failures, the JSON key `static`.
/// 3 (issues 31 and 32): the frames CSV's joint-angle columns after
/// `elbow_flexion_torque_nm`, the summary JSON's `motion` (axis convention, hand placed from the
/// forearm); the summary JSON's `scenario` is the scenario file's document
/// ([`crate::scenario::file::ScenarioDocument`]: `version`, `load` as `25%`/`2.4kg`,
/// `hand_force_n`, `disabled` as element numbers, `loads`, `subject`, `target`, `motion`,
/// `posture`), and `command` is a line that parses back to it; the study table names the
/// subject's measures (`sex, stature_m, mass_kg, strength_nm`).
pub const SCHEMA_VERSION: u32 = 3;
