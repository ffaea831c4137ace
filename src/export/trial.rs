//! The files of one trial (schema in [`crate::export`]): the per-frame table, the element
//! forces as OpenSim storage, and the summary as JSON and CSV.
//!
//! In: an [`Evaluation`] and the [`Scenario`] that made it. Out: file texts; [`trial_files`]
//! gives the set that `shoulderlab run --out` and the app's export write.
//!
//! A failure is never a value: a frame that is not solved has its `status` and empty cells in
//! place of forces, nMFP and contact forces in the frames CSV, is left out of the .sto (OpenSim
//! storage has no empty cell), and a summary value that has no solved frame behind it is an
//! empty cell with a `status` in the summary CSV and `null` with a `status` in the JSON.

use std::fmt::Write as _;

use super::format::cell;
use super::study::element_stem;
use super::SCHEMA_VERSION;
use crate::equilibrium::{GH, N_UNKNOWNS};
use crate::model::asset::{ELEMENT_NAMES, N_ELEMENTS};
use crate::pipeline::Evaluation;
use crate::scenario::Scenario;

/// Per-frame table of one trial: time, phase, solver status, residual, external loads, the
/// joint angles \[deg\] ([`JOINT_ANGLE_COLUMNS`]), every element's force \[N\] and nMFP [%],
/// contact forces \[N\], stability coefficients, GH force in glenoid coordinates \[N\].
pub fn frames_csv(eval: &Evaluation) -> String {
    let mut out = Vec::new();
    // Writing into memory cannot fail.
    let _ = write_frames_csv(eval, &mut out);
    String::from_utf8(out).unwrap_or_default()
}

/// [`frames_csv`] written row by row into `w` (a long trial's table is never held whole).
pub fn write_frames_csv(eval: &Evaluation, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let mut h = vec![
        "time_s".to_string(),
        "phase".into(),
        "status".into(),
        "relative_residual".into(),
        "shoulder_torque_nm".into(),
        "static_shoulder_torque_nm".into(),
        "shoulder_mx_nm".into(),
        "shoulder_my_nm".into(),
        "shoulder_mz_nm".into(),
        "elbow_flexion_torque_nm".into(),
    ];
    h.extend(JOINT_ANGLE_COLUMNS.iter().map(|c| c.to_string()));
    for i in 0..N_ELEMENTS {
        h.push(format!("force_n_{}", element_stem(i)));
    }
    for i in 0..N_ELEMENTS {
        h.push(format!("nmfp_pct_{}", element_stem(i)));
    }
    for name in ["gh", "ac", "sc"] {
        for ax in ["x", "y", "z"] {
            h.push(format!("{name}_contact_{ax}_n"));
        }
    }
    h.extend([
        "scapulothoracic_superior_n".into(),
        "scapulothoracic_inferior_n".into(),
    ]);
    for j in 0..8 {
        h.push(format!("stability_c{}_n", j + 1));
    }
    h.extend([
        "gh_compression_n".into(),
        "gh_superior_shear_n".into(),
        "gh_anterior_shear_n".into(),
        "infeasible_rows".into(),
    ]);
    let mut out = h.join(",");
    out.push('\n');
    for (i, f) in eval.frames.iter().enumerate() {
        w.write_all(out.as_bytes())?;
        out.clear();
        let l = &eval.dynamics.dynamic_loads[i];
        let m = l.shoulder.moment_lab;
        let phase = eval
            .phases
            .as_ref()
            .and_then(|p| p.get(i))
            .and_then(|p| serde_json::to_value(p).ok())
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        let solved = f.status.is_solved();
        let _ = write!(
            out,
            "{},{},{:?},{},{},{},{},{},{},{}",
            cell(eval.times_s[i]),
            phase,
            f.status,
            if solved {
                cell(f.relative_residual)
            } else {
                String::new()
            },
            cell(l.shoulder_torque_nm),
            cell(eval.dynamics.static_loads[i].shoulder_torque_nm),
            cell(m.x),
            cell(m.y),
            cell(m.z),
            cell(l.elbow_flexion_torque_nm)
        );
        for a in joint_angles_deg(eval, i) {
            let _ = write!(out, ",{}", a.map(cell).unwrap_or_default());
        }
        // An unsolved frame has no forces: empty cells (its status says why).
        let solver_cell = |v: f64| if solved { cell(v) } else { String::new() };
        for k in 0..N_ELEMENTS {
            let _ = write!(out, ",{}", solver_cell(f.x[k]));
        }
        for k in 0..N_ELEMENTS {
            let _ = write!(out, ",{}", solver_cell(100.0 * f.nmfp[k]));
        }
        for k in GH..N_UNKNOWNS {
            let _ = write!(out, ",{}", solver_cell(f.x[k]));
        }
        let g = f.gh_force_glenoid.map(solver_cell);
        let rows: Vec<String> = f
            .infeasible_rows
            .iter()
            .map(|(r, v)| format!("{r}: {}", super::format::eng(*v)))
            .collect();
        let _ = writeln!(out, ",{},{},{},\"{}\"", g[0], g[1], g[2], rows.join("; "));
    }
    w.write_all(out.as_bytes())
}

/// The joint-angle columns of the frames CSV, in order \[deg\] (module docs of
/// [`crate::export`]): the humerothoracic angles in the model's Euler (3, −2, 1) sequence in
/// the sternum frame (plane of elevation α_h, 0 = abduction in the frontal plane, 90 = forward
/// flexion; elevation β_h + 90; axial rotation γ_h, positive external), elbow flexion (0 =
/// straight), forearm rotation (0 = the reference, palm forward; 0 for motion files, which do
/// not measure it), the torso's lean, the lean's direction (0 = forward, 90 = to the right) and
/// twist (positive = turned right), and the clavicle and scapula Euler (3, −2, 1) angles in the
/// sternum frame as the rhythm and the ribcage constraint place them (docs/model.md §4.3).
pub const JOINT_ANGLE_COLUMNS: [&str; 14] = [
    "humerus_plane_of_elevation_deg",
    "humerus_elevation_deg",
    "humerus_axial_rotation_deg",
    "elbow_flexion_deg",
    "forearm_rotation_deg",
    "torso_lean_deg",
    "torso_lean_direction_deg",
    "torso_twist_deg",
    "clavicle_alpha_deg",
    "clavicle_beta_deg",
    "clavicle_gamma_deg",
    "scapula_alpha_deg",
    "scapula_beta_deg",
    "scapula_gamma_deg",
];

/// Frame `i`'s [`JOINT_ANGLE_COLUMNS`] \[deg\]; the girdle's six are `None` where the evaluation
/// carries no girdle (an evaluation read from an older file).
pub fn joint_angles_deg(eval: &Evaluation, i: usize) -> [Option<f64>; 14] {
    let mut out = [None; 14];
    if let Some(p) = eval.postures.get(i) {
        let h = p.humerus;
        let v = [
            h.alpha,
            h.beta + std::f64::consts::FRAC_PI_2,
            h.gamma,
            p.elbow_flexion,
            p.forearm_rotation,
            p.torso_flexion,
            p.torso_azimuth,
            p.torso_twist,
        ];
        for (o, a) in out.iter_mut().zip(v) {
            *o = Some(a.to_degrees());
        }
    }
    if let Some(g) = eval.girdle.get(i) {
        let v = [
            g.clavicle.alpha,
            g.clavicle.beta,
            g.clavicle.gamma,
            g.scapula.alpha,
            g.scapula.beta,
            g.scapula.gamma,
        ];
        for (o, a) in out[8..].iter_mut().zip(v) {
            *o = Some(a.to_degrees());
        }
    }
    out
}

/// OpenSim storage (`.sto`) of the element forces \[N\] over time (column labels = element
/// stems), readable by OpenSim's plotting tools. Frames that are not solved are left out (the
/// format has no empty cell; their times are missing rows).
pub fn forces_sto(eval: &Evaluation, name: &str) -> String {
    let mut out = Vec::new();
    // Writing into memory cannot fail.
    let _ = write_forces_sto(eval, name, &mut out);
    String::from_utf8(out).unwrap_or_default()
}

/// [`forces_sto`] written row by row into `w`.
pub fn write_forces_sto(
    eval: &Evaluation,
    name: &str,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    let mut out = String::new();
    let solved = |f: &&crate::pipeline::FrameResult| {
        f.status.is_solved() && f.x.iter().take(N_ELEMENTS).all(|v| v.is_finite())
    };
    let _ = writeln!(out, "{name}");
    let _ = writeln!(out, "version=1");
    let _ = writeln!(out, "nRows={}", eval.frames.iter().filter(solved).count());
    let _ = writeln!(out, "nColumns={}", N_ELEMENTS + 1);
    let _ = writeln!(out, "inDegrees=no");
    let _ = writeln!(out, "endheader");
    let mut h = vec!["time".to_string()];
    h.extend((0..N_ELEMENTS).map(element_stem));
    let _ = writeln!(out, "{}", h.join("\t"));
    for (i, f) in eval.frames.iter().enumerate() {
        if !solved(&f) {
            continue;
        }
        w.write_all(out.as_bytes())?;
        out.clear();
        let _ = write!(out, "{}", eval.times_s[i]);
        for v in f.x.iter().take(N_ELEMENTS) {
            let _ = write!(out, "\t{v}");
        }
        out.push('\n');
    }
    w.write_all(out.as_bytes())
}

/// The summary of one trial as a JSON document (schema in [`crate::export`]): the scenario, the
/// command line that repeats it (`shoulderlab run …`, or `shoulderlab pose …` for a posture),
/// the frame count, the summary and the per-element peaks.
pub fn summary_json(scenario: &Scenario, eval: &Evaluation) -> serde_json::Value {
    let s = &eval.summary;
    let unsolved = scenario
        .trial()
        .ok()
        .and_then(|t| crate::scenario::explain_unsolved(&t, eval));
    serde_json::json!({
        "schema": SCHEMA_VERSION,
        "scenario": crate::scenario::file::ScenarioDocument::from(scenario),
        "command": scenario.command_line(),
        "frames": eval.frames.len(),
        "status": trial_status(eval),
        "unsolved": unsolved.map(|u| serde_json::json!({
            "frames": u.frames,
            "which": u.which,
            "rows": u.rows,
            "advice": u.advice,
            "message": u.to_string(),
        })),
        "summary": s,
        "motion": serde_json::json!({
            "axes": eval.axes.as_ref().map(|a| serde_json::json!({
                "up": a.up.to_string(),
                "forward": a.forward.to_string(),
                "source": a.source,
                "note": a.note,
            })),
            "hand": eval.hand.as_ref().map(|h| serde_json::json!({
                "placed_from_forearm": true,
                "hand_length_m": h.hand_length_m,
                "forearm_length_m": h.forearm_length_m,
                "ratio": h.ratio,
                "note": h.note,
            })),
        }),
        "elements": (0..N_ELEMENTS).map(|i| serde_json::json!({
            "number": i + 1,
            "name": ELEMENT_NAMES[i],
            "fmax_n": super::format::json_number(eval.fmax_n[i]),
            "peak_nmfp": super::format::json_number(s.peak_nmfp[i]),
            "hold_nmfp": super::format::json_number(s.hold_nmfp[i]),
            "status": element_status(s.peak_nmfp[i], s.hold_nmfp[i]),
        })).collect::<Vec<_>>(),
    })
}

/// The trial's `status`: `solved`, or `N of M frames not solved`.
fn trial_status(eval: &Evaluation) -> String {
    match eval.summary.infeasible_frames {
        0 => "solved".to_string(),
        n => format!("{n} of {} frames not solved", eval.frames.len()),
    }
}

/// An element row's `status`: `ok`, `no frame solved`, or `hold window not solved`.
fn element_status(peak: f64, hold: f64) -> &'static str {
    if !peak.is_finite() {
        "no frame solved"
    } else if !hold.is_finite() {
        "hold window not solved"
    } else {
        "ok"
    }
}

/// One row per element: `element, name, fmax_n, peak_nmfp, hold_nmfp, window_start_s,
/// window_end_s, status` (nMFP as a fraction of F_max; an empty cell where no solved frame gives
/// the value, the `status` saying why: `ok`, `no frame solved`, `hold window not solved`; the
/// exertion window of the trial's torque summaries, the same on every row).
pub fn summary_csv(eval: &Evaluation) -> String {
    let s = &eval.summary;
    let mut csv = String::from(
        "element,name,fmax_n,peak_nmfp,hold_nmfp,window_start_s,window_end_s,status\n",
    );
    for (i, name) in ELEMENT_NAMES.iter().enumerate() {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            i + 1,
            name,
            cell(eval.fmax_n[i]),
            cell(s.peak_nmfp[i]),
            cell(s.hold_nmfp[i]),
            s.window.start_s,
            s.window.end_s,
            element_status(s.peak_nmfp[i], s.hold_nmfp[i])
        );
    }
    csv
}

/// One file of a trial's set: its name in the output folder and its text.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialFile {
    /// File name (`frames.csv`, `summary.json`, `summary.csv`, `forces.sto`).
    pub name: &'static str,
    /// Contents.
    pub text: String,
}

/// Write the files of one trial ([`trial_files`]) into `set`, the per-frame ones row by row
/// (nothing the size of the trial is held in memory besides the evaluation).
pub fn write_trial_files(
    scenario: &Scenario,
    eval: &Evaluation,
    set: &mut super::write::FileSet<'_>,
) -> Result<(), super::write::WriteError> {
    set.add_with("frames.csv", &mut |w| write_frames_csv(eval, w))?;
    let json = serde_json::to_string_pretty(&summary_json(scenario, eval))
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    set.add("summary.json", json.as_bytes())?;
    set.add("summary.csv", summary_csv(eval).as_bytes())?;
    set.add_with("forces.sto", &mut |w| {
        write_forces_sto(eval, "muscle_forces", w)
    })
}

/// The files of one trial, in the order they are written: `frames.csv`, `summary.json`,
/// `summary.csv`, `forces.sto`.
pub fn trial_files(scenario: &Scenario, eval: &Evaluation) -> Vec<TrialFile> {
    let json = serde_json::to_string_pretty(&summary_json(scenario, eval))
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    vec![
        TrialFile {
            name: "frames.csv",
            text: frames_csv(eval),
        },
        TrialFile {
            name: "summary.json",
            text: json,
        },
        TrialFile {
            name: "summary.csv",
            text: summary_csv(eval),
        },
        TrialFile {
            name: "forces.sto",
            text: forces_sto(eval, "muscle_forces"),
        },
    ]
}
