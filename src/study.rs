//! Batch studies and result tables (MODEL.md §8): one row per trial with a documented, stable
//! schema, and the per-frame tables of one trial (CSV and OpenSim `.sto`).
//!
//! # Study table schema (one row per trial, in this column order)
//! `subject, azimuth, elevation, distance, load_pct, load_kg, theta`, then
//! `norm_max_torque, norm_mean_torque, norm_integrated_torque` (dynamic resultant shoulder torque
//! over τS; the integrated one in s), `static_norm_max_torque, static_norm_mean_torque,
//! static_norm_integrated_torque`, `effort_eq7, effort_eq8` (MODEL.md §6), `infeasible_frames,
//! max_residual`, then for every element NN = 01…38 (Appendix F number, snake-case name)
//! `peak_nmfp_NN_name` and then `hold_nmfp_NN_name` (nMFP as a fraction of F_max).
//! Numbers are written with Rust's shortest round-trip formatting, so two runs of the same
//! study give byte-identical tables.

use std::fmt::Write as _;

use crate::model::asset::{snake_case, ELEMENT_NAMES, N_ELEMENTS};
use crate::model::subject::Subject;
use crate::motion::reach::{dissertation_targets, Target, DISSERTATION_LOADS_PCT};
use crate::pipeline::{Evaluation, Load, Pipeline, PipelineError, Trial};
use crate::solve::equilibrium::N_UNKNOWNS;
use crate::solve::SolverKind;

/// The condition columns of a study row.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// Subject preset name.
    pub subject: String,
    /// Target (synthesized reach).
    pub target: Target,
    /// Load as given [% of strength] (NaN when given in kg).
    pub load_pct: f64,
    /// Stability multiplier ϑ.
    pub theta: f64,
}

/// Element column stem `NN_snake_name` (Appendix F number and name).
pub fn element_stem(i: usize) -> String {
    format!("{:02}_{}", i + 1, snake_case(ELEMENT_NAMES[i]))
}

/// The study table header (module docs).
pub fn study_header() -> Vec<String> {
    let mut h: Vec<String> = [
        "subject",
        "azimuth",
        "elevation",
        "distance",
        "load_pct",
        "load_kg",
        "theta",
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
    let num = |v: Option<f64>| v.map_or_else(String::new, |x| x.to_string());
    let mut r = vec![
        c.subject.clone(),
        c.target.azimuth_deg.to_string(),
        c.target.elevation_deg.to_string(),
        c.target.distance_pct.to_string(),
        c.load_pct.to_string(),
        s.load_kg.to_string(),
        c.theta.to_string(),
        s.dynamic.max_fraction.to_string(),
        s.dynamic.mean_fraction.to_string(),
        s.dynamic.integrated_fraction_s.to_string(),
        s.static_.max_fraction.to_string(),
        s.static_.mean_fraction.to_string(),
        s.static_.integrated_fraction_s.to_string(),
        num(s.effort_eq7),
        num(s.effort_eq8),
        s.infeasible_frames.to_string(),
        s.max_residual.to_string(),
    ];
    r.extend(s.peak_nmfp.iter().map(|v| v.to_string()));
    r.extend(s.hold_nmfp.iter().map(|v| v.to_string()));
    r
}

/// The dissertation's study (MODEL.md §2.2: 26 targets × 3 loads = 78 reaches) for each subject
/// and stability multiplier: one [`study_row`] per trial, ordered by subject, target, load, ϑ.
///
/// One pipeline per (subject, target) re-uses its motion, geometry and systems for the loads
/// and ϑ values. On native targets the (subject, target) jobs run in parallel (rayon; each job's
/// frames then run serially), which also spreads the motion synthesis over the cores; the rows
/// do not depend on the number of threads. `on_trial` is called after each trial (progress).
pub fn dissertation_study(
    subjects: &[Subject],
    thetas: &[f64],
    solver: SolverKind,
    on_trial: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<String>>, PipelineError> {
    let jobs: Vec<(&Subject, Target)> = subjects
        .iter()
        .flat_map(|s| dissertation_targets().into_iter().map(move |t| (s, t)))
        .collect();
    let job = |(subject, target): &(&Subject, Target)| -> Result<Vec<Vec<String>>, PipelineError> {
        let first = Trial::reach((*subject).clone(), *target, Load::PercentOfStrength(0.0));
        let mut pipe = Pipeline::new(first)?;
        pipe.solve_options.solver = solver;
        pipe.parallel = false;
        let mut rows = Vec::with_capacity(DISSERTATION_LOADS_PCT.len() * thetas.len());
        for &pct in &DISSERTATION_LOADS_PCT {
            pipe.set_load(Load::PercentOfStrength(pct));
            for &theta in thetas {
                let mut params = pipe.trial().params.clone();
                params.stability_multiplier = theta;
                pipe.set_params(params)?;
                let eval = pipe.evaluate()?;
                let cond = Condition {
                    subject: subject.name.clone(),
                    target: *target,
                    load_pct: pct,
                    theta,
                };
                rows.push(study_row(&cond, &eval));
                on_trial();
            }
        }
        Ok(rows)
    };
    #[cfg(not(target_arch = "wasm32"))]
    let results: Vec<Result<Vec<Vec<String>>, PipelineError>> = {
        use rayon::prelude::*;
        jobs.par_iter().map(job).collect()
    };
    #[cfg(target_arch = "wasm32")]
    let results: Vec<Result<Vec<Vec<String>>, PipelineError>> = jobs.iter().map(job).collect();
    let mut rows = Vec::with_capacity(jobs.len() * DISSERTATION_LOADS_PCT.len() * thetas.len());
    for r in results {
        rows.extend(r?);
    }
    Ok(rows)
}

/// Per-frame table of one trial: time, phase, solver status, residual, external loads, every
/// element's force [N] and nMFP [%], contact forces [N], stability coefficients, GH force in
/// glenoid coordinates [N].
pub fn frames_csv(eval: &Evaluation) -> String {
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
        let l = &eval.dynamics.dynamic_loads[i];
        let m = l.shoulder.moment_lab;
        let phase = eval
            .phases
            .as_ref()
            .and_then(|p| p.get(i))
            .and_then(|p| serde_json::to_value(p).ok())
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default();
        let _ = write!(
            out,
            "{},{},{:?},{},{},{},{},{},{},{}",
            eval.times_s[i],
            phase,
            f.status,
            f.relative_residual,
            l.shoulder_torque_nm,
            eval.dynamics.static_loads[i].shoulder_torque_nm,
            m.x,
            m.y,
            m.z,
            l.elbow_flexion_torque_nm
        );
        for k in 0..N_ELEMENTS {
            let _ = write!(out, ",{}", f.x[k]);
        }
        for k in 0..N_ELEMENTS {
            let _ = write!(out, ",{}", 100.0 * f.nmfp[k]);
        }
        for k in 41..N_UNKNOWNS {
            let _ = write!(out, ",{}", f.x[k]);
        }
        let g = f.gh_force_glenoid;
        let rows: Vec<String> = f
            .infeasible_rows
            .iter()
            .map(|(r, v)| format!("{r}: {v:.3}"))
            .collect();
        let _ = writeln!(out, ",{},{},{},\"{}\"", g[0], g[1], g[2], rows.join("; "));
    }
    out
}

/// OpenSim storage (`.sto`) of the element forces [N] over time (column labels = element
/// stems), readable by OpenSim's plotting tools.
pub fn forces_sto(eval: &Evaluation, name: &str) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{name}");
    let _ = writeln!(out, "version=1");
    let _ = writeln!(out, "nRows={}", eval.frames.len());
    let _ = writeln!(out, "nColumns={}", N_ELEMENTS + 1);
    let _ = writeln!(out, "inDegrees=no");
    let _ = writeln!(out, "endheader");
    let mut h = vec!["time".to_string()];
    h.extend((0..N_ELEMENTS).map(element_stem));
    let _ = writeln!(out, "{}", h.join("\t"));
    for (i, f) in eval.frames.iter().enumerate() {
        let mut row = vec![eval.times_s[i].to_string()];
        row.extend(f.x.iter().take(N_ELEMENTS).map(|v| v.to_string()));
        let _ = writeln!(out, "{}", row.join("\t"));
    }
    out
}
