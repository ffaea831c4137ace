//! `shoulderlab run`: muscle forces of one trial (a motion file or a synthesized reach), its
//! summary printed, and with `--out DIR` the trial's files (per-frame CSV, summary JSON and
//! CSV, OpenSim .sto; `shoulderlab::export`).

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::export::{system_csv, trial_files, Writer};
use shoulderlab::model::asset::ELEMENT_NAMES;
use shoulderlab::pipeline::{Evaluation, Pipeline};
use shoulderlab::scenario::Scenario;

use super::args::TrialArgs;

#[derive(Args, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub trial: TrialArgs,
    /// Output directory (created; files in it are replaced atomically). Without it the summary
    /// is printed and nothing is written.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the equilibrium system A, b and the bounds of this frame (1-based) to
    /// system_frameN.csv (unknown ordering in `shoulderlab::equilibrium`).
    #[arg(long)]
    pub dump_system: Option<usize>,
}

pub fn run(a: &RunArgs) -> Result<()> {
    run_scenario(&a.trial.scenario()?, a.out.as_deref(), a.dump_system)
}

/// Evaluate `scenario`, write its files into `out` (if given) and print its summary.
pub fn run_scenario(
    scenario: &Scenario,
    out: Option<&Path>,
    dump_system: Option<usize>,
) -> Result<()> {
    let mut p = scenario.pipeline()?;
    let started = std::time::Instant::now();
    let eval = p.evaluate()?;
    let elapsed = started.elapsed();
    let s = &eval.summary;
    if let Some(out) = out {
        write_outputs(scenario, out, dump_system, &mut p, &eval)?;
    }
    println!(
        "{} frames solved in {:.2} s ({} not solved, max relative residual {:.1e}); load {:.3} kg",
        eval.frames.len(),
        elapsed.as_secs_f64(),
        s.infeasible_frames,
        s.max_residual,
        s.load_kg
    );
    if let (Some(e7), Some(e8)) = (s.effort_eq7, s.effort_eq8) {
        println!("predicted effort (Borg CR-10): eq 7 {e7:.2}, eq 8 {e8:.2}");
    }
    println!(
        "exertion window {} s ({} frames): shoulder torque / τS max {:.3}, mean {:.3} (dynamic); max {:.3}, mean {:.3} (static)",
        s.window,
        s.window_frames,
        s.dynamic.max_fraction,
        s.dynamic.mean_fraction,
        s.static_.max_fraction,
        s.static_.mean_fraction
    );
    let mut order: Vec<usize> = (0..ELEMENT_NAMES.len()).collect();
    order.sort_by(|x, y| s.hold_nmfp[*y].total_cmp(&s.hold_nmfp[*x]));
    println!("hold-window nMFP, highest first:");
    for &i in order.iter().take(8) {
        // A hold window with an unsolved frame has no mean: say so rather than print NaN.
        let value = if s.hold_nmfp[i].is_finite() {
            format!("{:5.1} %", 100.0 * s.hold_nmfp[i])
        } else {
            "not solved".to_string()
        };
        println!("  {:>2} {:<34} {value}", i + 1, ELEMENT_NAMES[i]);
    }
    for (i, f) in eval.frames.iter().enumerate() {
        if !f.status.is_solved() {
            println!(
                "  frame {} (t = {:.2} s): {:?}; rows that cannot be met: {:?}",
                i + 1,
                eval.times_s[i],
                f.status,
                f.infeasible_rows
            );
        }
    }
    Ok(())
}

fn write_outputs(
    scenario: &Scenario,
    out: &Path,
    dump_system: Option<usize>,
    p: &mut Pipeline,
    eval: &Evaluation,
) -> Result<()> {
    let mut writer = Writer::new(true);
    if let Some(f) = &scenario.file {
        writer = writer.protect(f);
        if out.exists() && std::fs::canonicalize(out).ok() == std::fs::canonicalize(f).ok() {
            bail!("--out is the input file");
        }
    }
    let files = trial_files(scenario, eval);
    let mut texts: Vec<(String, String)> = files
        .iter()
        .map(|f| (f.name.to_string(), f.text.clone()))
        .collect();
    if let Some(k) = dump_system {
        let Some(sys) = p.system(k.wrapping_sub(1))? else {
            bail!(
                "--dump-system {k}: the trial has frames 1–{}",
                eval.frames.len()
            );
        };
        texts.push((format!("system_frame{k}.csv"), system_csv(&sys)));
    }
    let refs: Vec<(&str, &[u8])> = texts
        .iter()
        .map(|(n, t)| (n.as_str(), t.as_bytes()))
        .collect();
    writer.write_all(out, &refs)?;
    if let Some(k) = dump_system {
        println!("wrote system_frame{k}.csv (22 rows × 60 unknowns, then the bounds)");
    }
    println!(
        "wrote frames.csv, summary.json, summary.csv, forces.sto in {}",
        out.display()
    );
    Ok(())
}
