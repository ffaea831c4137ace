//! `shoulderlab run`: muscle forces of one trial (a motion file or a synthesized reach), its
//! summary printed, and with `--out DIR` the trial's files (per-frame CSV, summary JSON and
//! CSV, OpenSim .sto; `shoulderlab::export`), written as a set before anything is printed.

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::export::{system_csv, write_trial_files, Writer};
use shoulderlab::model::asset::ELEMENT_NAMES;
use shoulderlab::pipeline::{Evaluation, Pipeline};
use shoulderlab::scenario::file as scenario_file;
use shoulderlab::scenario::{explain_unsolved, Scenario};

use super::args::TrialArgs;
use super::{say, Console, Status};

#[derive(Args, Clone)]
pub struct RunArgs {
    #[command(flatten)]
    pub trial: TrialArgs,
    /// Output directory (created). The files are written as a set: all to temporaries, then
    /// renamed, so a failure leaves an older set as it was. Without it the summary is printed
    /// and nothing is written.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace the files of an earlier run in --out (and an earlier --save-scenario file).
    #[arg(long)]
    pub force: bool,
    /// Also write the scenario as a scenario file (.toml or .json; docs/scenario.md) that
    /// `shoulderlab run FILE` runs again; its motion file is written relative to its folder.
    #[arg(long, value_name = "FILE")]
    pub save_scenario: Option<PathBuf>,
    /// Also write the equilibrium system A, b and the bounds of this frame (1-based) to
    /// system_frameN.csv in --out (unknown ordering in `shoulderlab::equilibrium`).
    #[arg(long, requires = "out")]
    pub dump_system: Option<usize>,
}

/// The files of a `run --out` set, for checking them before the run.
const TRIAL_FILE_NAMES: [&str; 4] = ["frames.csv", "summary.json", "summary.csv", "forces.sto"];

pub fn run(a: &RunArgs) -> Result<Status> {
    let scenario = a.trial.scenario()?;
    let out = match (&a.out, a.dump_system) {
        (None, Some(_)) => bail!("--dump-system needs --out DIR (the file is written there)"),
        (_, Some(0)) => bail!("--dump-system 0: frames are numbered from 1"),
        (Some(dir), k) => {
            let writer = Writer::new(a.force).protect_all(super::args::inputs(&scenario));
            let dump = k.map(|k| format!("system_frame{k}.csv"));
            writer.check_set(dir, TRIAL_FILE_NAMES.iter().copied().chain(dump.as_deref()))?;
            Some((dir.as_path(), writer))
        }
        (None, None) => None,
    };
    if let Some(path) = &a.save_scenario {
        let format = scenario_file::format_of(path)?;
        let writer = Writer::new(a.force).protect_all(super::args::inputs(&scenario));
        writer.check(path)?;
        let text =
            scenario_file::to_string(&scenario_file::relative_to_file(&scenario, path), format);
        writer.write(path, text.as_bytes())?;
        eprintln!("wrote {}", path.display());
    }
    run_scenario(
        &scenario,
        out,
        a.dump_system,
        a.trial.scenario.allow_implausible,
    )
}

/// Evaluate `scenario`, write its files into `out` (if given, with its writer) and print its
/// summary.
pub fn run_scenario(
    scenario: &Scenario,
    out: Option<(&Path, Writer)>,
    dump_system: Option<usize>,
    allow_implausible: bool,
) -> Result<Status> {
    let mut p = scenario.pipeline()?;
    // Nothing is drawn: each frame's geometry is dropped once its frame is solved, which
    // bounds the memory a long trial holds (the results are the same).
    p.keep_geometry = false;
    super::args::check_rate(&mut p, allow_implausible)?;
    // The system to dump is made (and a frame past the end refused) before the solve.
    let dump = match dump_system {
        Some(k) => {
            let Some(sys) = p.system(k.wrapping_sub(1))? else {
                bail!(
                    "--dump-system {k}: the trial has frames 1–{} (nothing written)",
                    p.motion()?.times_s.len()
                );
            };
            Some((k, sys))
        }
        None => None,
    };
    let started = std::time::Instant::now();
    // Moved out of the pipeline, not copied: a long trial's results are held once.
    let eval = p.take_evaluation()?;
    let elapsed = started.elapsed();
    let written = match out {
        Some((dir, writer)) => Some(write_outputs(scenario, dir, &writer, dump, &eval)?),
        None => None,
    };
    let c = Console::stdout();
    if let Some(lines) = written {
        for l in lines {
            say!(c, "{l}")?;
        }
    }
    print_summary(&c, &p, &eval, elapsed.as_secs_f64())?;
    Ok(Status::unsolved(eval.summary.infeasible_frames))
}

/// The printed summary: frames, effort (within its scale), torques, hold-window nMFP, and
/// the unsolved frames with what to change (never a NaN).
fn print_summary(c: &Console, p: &Pipeline, eval: &Evaluation, seconds: f64) -> Result<()> {
    let s = &eval.summary;
    let n = eval.frames.len();
    let solved = n - s.infeasible_frames;
    let residual = if solved > 0 {
        format!("max relative residual {:.1e}", s.max_residual)
    } else {
        "no residual".to_string()
    };
    say!(
        c,
        "{n} frames in {seconds:.2} s: {solved} solved, {} not solved ({residual}); load {}",
        s.infeasible_frames,
        shoulderlab::export::format::quantity(s.load_kg, "kg")
    )?;
    if let (Some(e7), Some(e8)) = (s.effort_eq7, s.effort_eq8) {
        say!(
            c,
            "predicted effort (Borg CR-10): eq 7 {}, eq 8 {}",
            shoulderlab::export::format::effort(e7),
            shoulderlab::export::format::effort(e8)
        )?;
        for (name, e) in [("7", e7), ("8", e8)] {
            if !shoulderlab::effort::within_scale(e) {
                eprintln!(
                    "warning: effort by eq {name} is {e:.2}, outside the Borg CR-10 scale (0–10): \
                     the regression is used outside the conditions it was fitted to; not reported"
                );
            }
        }
    }
    say!(
        c,
        "exertion window {} s ({} frames): shoulder torque / τS max {:.3}, mean {:.3} (dynamic); \
         max {:.3}, mean {:.3} (static)",
        s.window,
        s.window_frames,
        s.dynamic.max_fraction,
        s.dynamic.mean_fraction,
        s.static_.max_fraction,
        s.static_.mean_fraction
    )?;
    if s.hold_nmfp.iter().all(|v| v.is_finite()) {
        let mut order: Vec<usize> = (0..ELEMENT_NAMES.len()).collect();
        order.sort_by(|x, y| s.hold_nmfp[*y].total_cmp(&s.hold_nmfp[*x]));
        say!(c, "hold-window nMFP, highest first:")?;
        for &i in order.iter().take(8) {
            say!(
                c,
                "  {:>2} {:<34} {:5.1} %",
                i + 1,
                ELEMENT_NAMES[i],
                100.0 * s.hold_nmfp[i]
            )?;
        }
    } else {
        say!(
            c,
            "hold-window nMFP: none (frames in the hold window not solved)"
        )?;
    }
    if let Some(report) = explain_unsolved(p.trial(), eval) {
        say!(c, "{report}")?;
    }
    Ok(())
}

/// Write the set; returns the lines to print once it is written.
fn write_outputs(
    scenario: &Scenario,
    out: &Path,
    writer: &Writer,
    dump: Option<(usize, shoulderlab::solve::ForceProblem)>,
    eval: &Evaluation,
) -> Result<Vec<String>> {
    let mut lines = Vec::new();
    let dump = dump.map(|(k, sys)| {
        lines.push(format!(
            "wrote system_frame{k}.csv (22 rows × 60 unknowns, then the bounds)"
        ));
        (format!("system_frame{k}.csv"), system_csv(&sys))
    });
    let names = TRIAL_FILE_NAMES
        .iter()
        .copied()
        .chain(dump.as_ref().map(|(n, _)| n.as_str()));
    writer.check_set(out, names)?;
    // The per-frame files are written row by row into their temporaries; the set is put in
    // place only when every file is written.
    let mut set = writer.set(out)?;
    write_trial_files(scenario, eval, &mut set)?;
    if let Some((name, text)) = &dump {
        set.add(name, text.as_bytes())?;
    }
    set.commit()?;
    lines.push(format!(
        "wrote frames.csv, summary.json, summary.csv, forces.sto in {}",
        out.display()
    ));
    Ok(lines)
}
