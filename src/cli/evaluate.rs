//! `shoulderlab evaluate`: model trials against EMG (docs/model.md §7): on/off concordance and
//! correlations; or, with `--contact FILE`, one trial's predicted glenohumeral contact force
//! against the force an instrumented implant measured ([`shoulderlab::analysis::contact`]).
//!
//! Before comparing: an EMG trial whose azimuth differs from its model trial's is refused (it
//! is another trial), EMG outside 0–200 % MVC is refused unless `--allow-implausible`, and a
//! model trial's unsolved frames are left out with a warning (a trial with none solved is left
//! out entirely), so no failure is compared as a value. The contact comparison leaves unsolved
//! frames out too, and counts them.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use clap::Args;

use shoulderlab::analysis::contact::{compare_contact, read_contact, ContactFrame};
use shoulderlab::analysis::evaluate::{evaluate, EvaluationOptions, ModelTrial};
use shoulderlab::analysis::{read_emg_csv, read_trials_csv, EmgData, TrialRow};
use shoulderlab::export::{contact_csv, contact_measures_line, contact_svg, Writer};
use shoulderlab::model::asset::N_ELEMENTS;
use shoulderlab::scenario::{explain_unsolved, subject_preset, Scenario};

use super::args::TrialArgs;
use super::{say, Console, Status};

/// Plausible EMG amplitudes [% MVC] (an envelope can exceed an MVC trial's, not by 2×).
pub const PLAUSIBLE_EMG_PCT_MVC: std::ops::RangeInclusive<f64> = 0.0..=200.0;

/// Largest difference between an EMG trial's azimuth and its model trial's [deg].
const AZIMUTH_TOLERANCE_DEG: f64 = 0.5;

/// Standard gravity [m/s²], for a body weight given in kilograms.
const G: f64 = 9.81;

/// The files `evaluate --contact --out DIR` writes.
const CONTACT_FILES: [&str; 3] = ["contact.csv", "contact.svg", "contact.png"];

#[derive(Args, Clone)]
pub struct EvaluateArgs {
    /// EMG CSV in % MVC (layout in `shoulderlab::analysis::emg`), with --trials.
    #[arg(long, requires = "trials", conflicts_with = "contact")]
    pub emg: Option<PathBuf>,
    /// Trials CSV: `trial,subject,azimuth,elevation,distance,load` (load as 25% or 2.4kg).
    #[arg(long, requires = "emg")]
    pub trials: Option<PathBuf>,
    /// A measured glenohumeral contact force to compare the trial's with: an OrthoLoad text file
    /// (Time, Fgx, Fgy, Fgz in the glenoid frame, the Marker column), or a CSV
    /// `time_s,fx_n,fy_n,fz_n` with --frame. Give the motion file (and its options) as for
    /// `run`.
    #[arg(long)]
    pub contact: Option<PathBuf>,
    /// The frame of a contact CSV's components: glenoid (X anterior, Y superior, Z lateral),
    /// thorax (ISB: X anterior, Y superior, Z right) or lab (the motion file's own axes).
    #[arg(long, value_parser = ContactFrame::parse, requires = "contact")]
    pub frame: Option<ContactFrame>,
    /// The measured file's time [s] at the motion's t = 0 (default: OrthoLoad, the first
    /// sample marked as having kinematics; CSV, 0).
    #[arg(long, allow_negative_numbers = true, requires = "contact")]
    pub offset: Option<f64>,
    /// Body weight for the % BW figures: newtons (830) or kilograms (84.6kg); default: the
    /// subject's mass × 9.81 m/s².
    #[arg(long, value_parser = parse_body_weight, requires = "contact")]
    pub body_weight: Option<f64>,
    /// Output directory (created) for contact.csv (the time-aligned forces), contact.svg (the
    /// plot, with its numbers) and contact.png (the same plot, without text).
    #[arg(long, requires = "contact")]
    pub out: Option<PathBuf>,
    /// Replace the files of an earlier comparison in --out.
    #[arg(long, requires = "out")]
    pub force: bool,
    #[command(flatten)]
    pub trial: TrialArgs,
}

/// `--body-weight`: `830`, `830N` [N] or `84.6kg`.
fn parse_body_weight(s: &str) -> Result<f64, String> {
    let t = s.trim().to_ascii_lowercase();
    let (num, scale) = if let Some(kg) = t.strip_suffix("kg") {
        (kg, G)
    } else {
        (t.strip_suffix('n').unwrap_or(&t), 1.0)
    };
    match num.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * scale),
        _ => Err(format!(
            "`{s}` is not a body weight: give newtons (830) or kilograms (84.6kg), above 0"
        )),
    }
}

pub fn evaluate_cmd(a: &EvaluateArgs) -> Result<Status> {
    match (&a.contact, &a.emg, &a.trials) {
        (Some(contact), _, _) => contact_cmd(a, contact),
        (None, Some(emg), Some(trials)) => emg_cmd(a, emg, trials),
        _ => bail!(
            "give --emg FILE --trials FILE (model against EMG), or --contact FILE and a motion              file (predicted against measured contact force)"
        ),
    }
}

/// `evaluate --contact`: the trial solved as `run` solves it, its GH contact force compared
/// with the measured one.
fn contact_cmd(a: &EvaluateArgs, contact: &Path) -> Result<Status> {
    let scenario = a.trial.scenario()?;
    if scenario.file.is_none() {
        bail!("--contact needs the motion file the force was measured with (as for `run`)");
    }
    let mut inputs = super::args::inputs(&scenario);
    inputs.push(contact);
    let writer = Writer::new(a.force).protect_all(inputs);
    if let Some(dir) = &a.out {
        writer.check_set(dir, CONTACT_FILES.iter().copied())?;
    }
    let measured = read_contact(contact, a.frame, a.body_weight)?;
    let body_weight_n = a.body_weight.unwrap_or(scenario.subject.mass_kg * G);
    let bw_note = match a.body_weight {
        Some(_) => "given".to_string(),
        None => format!(
            "the subject's {} kg × {G} m/s²; pass --body-weight",
            scenario.subject.mass_kg
        ),
    };
    let offset_s = a.offset.unwrap_or(measured.default_offset_s);
    let mut p = scenario.pipeline()?;
    p.keep_geometry = false;
    super::args::check_rate(&mut p, a.trial.scenario.allow_implausible)?;
    let eval = p.take_evaluation()?;
    let predicted = eval.gh_contact_in(measured.frame, p.model());
    let cmp = compare_contact(
        &eval.times_s,
        &predicted,
        &measured,
        offset_s,
        body_weight_n,
    )
    .with_context(|| format!("comparing with {}", contact.display()))?;
    let c = Console::stdout();
    if let Some(dir) = &a.out {
        let title = format!(
            "{} against {} ({} frame)",
            scenario
                .file
                .as_deref()
                .map(|f| f.display().to_string())
                .unwrap_or_default(),
            contact.display(),
            measured.frame.name()
        );
        let mut set = writer.set(dir)?;
        set.add("contact.csv", contact_csv(&cmp).as_bytes())?;
        set.add("contact.svg", contact_svg(&cmp, &title).as_bytes())?;
        let png = shoulderlab::scene::contact_plot::contact_plot(&cmp, 900, 420).to_png();
        set.add("contact.png", &png)?;
        set.commit()?;
        say!(
            c,
            "wrote contact.csv, contact.svg, contact.png in {}",
            dir.display()
        )?;
    }
    let span = (
        measured.times_s.first().copied().unwrap_or(0.0),
        measured.times_s.last().copied().unwrap_or(0.0),
    );
    say!(
        c,
        "{}: {} samples, {}–{} s, {} frame; offset {offset_s} s ({})",
        measured.source,
        measured.times_s.len(),
        span.0,
        span.1,
        measured.frame.name(),
        if a.offset.is_some() {
            "given".to_string()
        } else {
            measured.offset_note.clone()
        }
    )?;
    say!(c, "body weight {body_weight_n:.1} N ({bw_note})")?;
    say!(c, "{}", contact_measures_line(&cmp))?;
    let [x, y, z] = cmp.rmse_components_n;
    say!(
        c,
        "RMSE of the components ({} frame): x {x:.1} N, y {y:.1} N, z {z:.1} N",
        measured.frame.name()
    )?;
    if let Some(report) = explain_unsolved(p.trial(), &eval) {
        say!(c, "{report}")?;
    }
    Ok(Status::unsolved(eval.summary.infeasible_frames))
}

fn emg_cmd(a: &EvaluateArgs, emg_path: &Path, trials: &Path) -> Result<Status> {
    let base = a.trial.scenario()?;
    let allow_implausible = a.trial.scenario.allow_implausible;
    let emg = read_emg_csv(emg_path)?;
    let rows = read_trials_csv(trials)?;
    check_emg(&emg, allow_implausible)?;
    check_matching(&emg, &rows)?;
    let mut model_trials = Vec::new();
    let mut unsolved = 0;
    for row in &rows {
        super::args::check_plausible(
            row.load,
            shoulderlab::scenario::HandForce::ZERO,
            Some(row.target.distance_pct),
            allow_implausible,
        )
        .map_err(|e| anyhow::anyhow!("{}: trial {}: {e}", trials.display(), row.id))?;
        let scenario = Scenario {
            subject: subject_preset(&row.subject)?,
            target: row.target,
            load: row.load,
            file: None,
            mode: shoulderlab::scenario::Mode::Trial,
            ..base.clone()
        };
        let mut p = scenario.pipeline()?;
        let eval = p.evaluate()?;
        if let Some(report) = explain_unsolved(p.trial(), &eval) {
            unsolved += report.frames;
            if report.frames == report.of {
                eprintln!("warning: trial {}: left out: {report}", row.id);
                continue;
            }
            eprintln!(
                "warning: trial {}: unsolved frames left out: {report}",
                row.id
            );
        }
        let keep: Vec<usize> = (0..eval.frames.len())
            .filter(|&i| eval.frames[i].status.is_solved())
            .collect();
        model_trials.push(ModelTrial {
            id: row.id.clone(),
            times_s: keep.iter().map(|&i| eval.times_s[i]).collect(),
            shoulder_torque_nm: keep
                .iter()
                .map(|&i| eval.dynamics.dynamic_loads[i].shoulder_torque_nm)
                .collect(),
            nmfp: keep
                .iter()
                .map(|&i| {
                    let mut a = [0.0; N_ELEMENTS];
                    a.copy_from_slice(&eval.frames[i].nmfp);
                    a
                })
                .collect(),
        });
    }
    if model_trials.is_empty() {
        bail!("no model trial has a solved frame: nothing to compare");
    }
    let report = evaluate(&model_trials, &emg, &EvaluationOptions::default())?.to_string();
    say!(Console::stdout(), "{}", report.trim_end())?;
    Ok(Status::unsolved(unsolved))
}

/// Refuse EMG outside [`PLAUSIBLE_EMG_PCT_MVC`] unless `allow`.
fn check_emg(emg: &EmgData, allow: bool) -> Result<()> {
    if allow {
        return Ok(());
    }
    for t in &emg.trials {
        for (series, &element) in t.emg_pct_mvc.iter().zip(&emg.muscles) {
            if let Some(v) = series.iter().find(|v| !PLAUSIBLE_EMG_PCT_MVC.contains(*v)) {
                bail!(
                    "{}: trial {} (line {}), element {element}: EMG of {} % MVC is outside 0–200 % MVC \
                     (values are % MVC, not volts or %·10); pass --allow-implausible to use it anyway",
                    emg.source,
                    t.id,
                    t.line,
                    shoulderlab::math::eng(*v)
                );
            }
        }
    }
    Ok(())
}

/// Refuse an EMG trial whose azimuth is not its model trial's (another trial under the same
/// id).
fn check_matching(emg: &EmgData, rows: &[TrialRow]) -> Result<()> {
    let mut wrong = Vec::new();
    for t in &emg.trials {
        if let Some(r) = rows.iter().find(|r| r.id == t.id) {
            if (r.target.azimuth_deg - t.azimuth_deg).abs() > AZIMUTH_TOLERANCE_DEG {
                wrong.push(format!(
                    "{} (EMG azimuth {}°, model {}°)",
                    t.id, t.azimuth_deg, r.target.azimuth_deg
                ));
            }
        }
    }
    if !wrong.is_empty() {
        bail!(
            "{}: trials whose EMG is of another target than the model trial of the same id: {}; \
             correct the trials file or the EMG ids",
            emg.source,
            wrong.join(", ")
        );
    }
    Ok(())
}
