//! `shoulderlab study`: every condition of a grid (targets × loads × subjects × ϑ), one row
//! of the study table per trial (`shoulderlab::export::study`); with `--shard K/N` every N-th
//! condition from K, in a table that names the study and the shard, and `shoulderlab study
//! merge PARTS… --out TABLE` joins the shards' tables into the whole study's
//! (`shoulderlab::study`).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};

use shoulderlab::export::{study_header, Writer};
use shoulderlab::model::subject::Subject;
use shoulderlab::scenario::{subject_preset, Load, Scenario};
use shoulderlab::study::{
    dissertation_condition_count, dissertation_study_shard, left_out_note, merge_parts, part_table,
    population_for_study, population_label, table, PopulationSex, Shard, StudySpec,
};

use super::args::{check_plausible, ScenarioArgs};

#[derive(Args, Clone)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    #[command(subcommand)]
    pub action: Option<StudyAction>,
    /// Grid: `dissertation` (the 78 reaches of docs/model.md §2.2).
    #[arg(long, default_value = "dissertation")]
    pub grid: String,
    /// Subject presets, comma-separated (unset: the one subject of --subject and its measures,
    /// or of the scenario file).
    #[arg(long, value_delimiter = ',', conflicts_with = "population")]
    pub subjects: Option<Vec<String>>,
    /// Stability multipliers ϑ, comma-separated (unset: the one of --theta, or of the scenario
    /// file).
    #[arg(long, value_delimiter = ',')]
    pub thetas: Option<Vec<f64>>,
    /// The subject, ϑ, the hand force and the solver of every trial (the grid's targets and
    /// loads are its own; other model settings are not applied by the study).
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Instead of --subjects, sample this many subjects (stature and mass drawn jointly from
    /// NHANES 2021–2023, strength by the sex default; docs/model.md §2.1.1): the same sample
    /// for the same --seed, on every machine and in every shard.
    #[arg(long, requires = "seed")]
    pub population: Option<usize>,
    /// The population sample's seed.
    #[arg(long, requires = "population")]
    pub seed: Option<u64>,
    /// Sexes of the population: both (the first ⌈N/2⌉ men, the rest women), male or female.
    #[arg(long, default_value = "both", requires = "population")]
    pub population_sex: String,
    /// Output CSV (one row per trial; schema in `shoulderlab::export::study`; `-`: standard
    /// output, the summary then on standard error).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing output.
    #[arg(long)]
    pub force: bool,
    /// Run one shard K/N of the study: the conditions K, K+N, K+2N, … (numbered from 0 in the
    /// table's order: subject, target, load, ϑ), K from 0 to N−1. The table's first line names
    /// the study and the shard; `study merge` joins the N tables into the whole study's.
    #[arg(long)]
    pub shard: Option<Shard>,
}

/// Refuse the settings the study does not apply (so that none is silently dropped).
fn check_applied(s: &Scenario) -> Result<()> {
    let d = Scenario::default();
    let mut dropped = Vec::new();
    if s.objective != d.objective {
        dropped.push("--objective");
    }
    if s.disabled != d.disabled {
        dropped.push("--disable");
    }
    if s.bound_scale != d.bound_scale {
        dropped.push("--bound-scale");
    }
    if s.dynamic != d.dynamic {
        dropped.push("--loads");
    }
    if s.alpha_c != d.alpha_c {
        dropped.push("--alpha-c");
    }
    if s.window.is_some() {
        dropped.push("--window");
    }
    if !dropped.is_empty() {
        bail!(
            "the study applies the subject, ϑ, the hand force and the solver to its own grid of \
             targets and loads; {} would not be applied: leave it out (or run the trials one by \
             one with `shoulderlab run`)",
            dropped.join(", ")
        );
    }
    Ok(())
}

#[derive(Subcommand, Clone)]
pub enum StudyAction {
    /// Join the tables of every shard of one study (`study … --shard K/N`) into the table of
    /// the whole study, the same byte for byte as the study run unsharded.
    Merge(MergeArgs),
}

#[derive(Args, Clone)]
pub struct MergeArgs {
    /// The shards' tables, in any order.
    #[arg(required = true)]
    pub parts: Vec<PathBuf>,
    /// Output CSV (`-`: standard output).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing output.
    #[arg(long)]
    pub force: bool,
}

pub fn study(a: &StudyArgs) -> Result<super::Status> {
    if let Some(StudyAction::Merge(m)) = &a.action {
        return merge(m);
    }
    let Some(out_path) = &a.out else {
        bail!("--out TABLE is needed (the study table's path, or - for standard output)");
    };
    if a.grid != "dissertation" {
        bail!("--grid {:?}: only `dissertation` is available", a.grid);
    }
    let writer = Writer::new(a.force);
    writer.check(out_path)?;
    let sc = &a.scenario;
    let one_subject = sc.subject.is_some()
        || sc.sex.is_some()
        || sc.stature.is_some()
        || sc.mass.is_some()
        || sc.strength.is_some();
    if (a.subjects.is_some() || a.population.is_some()) && one_subject {
        bail!("--subjects lists presets and --population samples subjects; --subject, --sex, --stature, --mass and --strength give one subject: use one or the other");
    }
    if a.thetas.is_some() && sc.theta.is_some() {
        bail!("--thetas is the grid's list of ϑ; --theta is one: use one or the other");
    }
    let base = sc.scenario()?;
    check_applied(&base)?;
    let (subjects, who): (Vec<Subject>, String) = match (a.population, a.seed, &a.subjects) {
        (Some(n), Some(seed), _) => {
            if n == 0 {
                bail!("--population 0: sample at least 1 subject");
            }
            let Some(sex) = PopulationSex::parse(&a.population_sex) else {
                bail!(
                    "--population-sex {:?}: use both, male or female",
                    a.population_sex
                );
            };
            let (kept, left_out) = population_for_study(n, seed, sex);
            if !left_out.is_empty() {
                eprintln!("warning: {}", left_out_note(n, &left_out));
            }
            if kept.is_empty() {
                bail!("--population {n}: every sampled subject was left out");
            }
            (kept, population_label(n, seed, sex))
        }
        (_, _, Some(names)) => (
            names
                .iter()
                .map(|n| subject_preset(n))
                .collect::<Result<_, _>>()?,
            names.join(","),
        ),
        _ => {
            let s = base.subject.clone();
            // A preset as it is goes by its name; an edited or own subject by its measures.
            let who = if subject_preset(&s.name).is_ok_and(|p| p == s) {
                s.name.clone()
            } else {
                format!(
                    "{} ({} {} m {} kg {} N·m)",
                    s.name,
                    format!("{:?}", s.sex).to_lowercase(),
                    s.stature_m,
                    s.mass_kg,
                    s.strength_nm
                )
            };
            (vec![s], who)
        }
    };
    let thetas = a.thetas.clone().unwrap_or_else(|| vec![base.theta]);
    for &t in &thetas {
        let mut s = base.clone();
        s.theta = t;
        super::args::finish(&s).map_err(|e| anyhow::anyhow!("--thetas: {e}"))?;
    }
    let solver = base.solver;
    let hand_force = base.hand_force;
    // The grid's own loads (0–50 % of strength) are plausible; the hand force is checked.
    check_plausible(
        Load::Kg(0.0),
        hand_force,
        None,
        a.scenario.allow_implausible,
    )?;
    let spec = StudySpec {
        grid: a.grid.clone(),
        subjects: who,
        thetas: thetas.clone(),
        hand_force,
        solver,
    };
    let shard = a.shard.unwrap_or(Shard::WHOLE);
    let conditions = dissertation_condition_count(subjects.len(), thetas.len());
    let total = shard.len_of(conditions);
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} trials, {elapsed} elapsed, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let started = std::time::Instant::now();
    let rows = dissertation_study_shard(&subjects, &thetas, hand_force, solver, shard, &|| {
        bar.inc(1)
    })?;
    bar.finish_and_clear();
    let unsolved_col = study_header().iter().position(|h| h == "infeasible_frames");
    let unsolved: usize = rows
        .iter()
        .filter_map(|row| unsolved_col.and_then(|c| row.get(c)))
        .filter_map(|v| v.parse::<usize>().ok())
        .sum();
    let text = match a.shard {
        Some(s) => part_table(&spec, s, conditions, &rows),
        None => table(&rows),
    };
    writer.write(out_path, text.as_bytes())?;
    let of = match a.shard {
        Some(s) => format!(" (shard {s} of {conditions} conditions)"),
        None => String::new(),
    };
    super::say!(
        super::Console::new(shoulderlab::export::write::is_stdout(out_path)),
        "{total} trials{of} in {:.1} s; wrote {}",
        started.elapsed().as_secs_f64(),
        out_path.display()
    )?;
    if unsolved > 0 {
        eprintln!("warning: {unsolved} frames not solved over the grid (column infeasible_frames)");
    }
    Ok(super::Status::unsolved(unsolved))
}

/// `study merge`: read every part, join them (`shoulderlab::study::merge_parts` checks that
/// they are the shards of one study, each once) and write the table.
fn merge(m: &MergeArgs) -> Result<super::Status> {
    let writer = Writer::new(m.force).protect_all(m.parts.iter().map(PathBuf::as_path));
    writer.check(&m.out)?;
    let mut parts = Vec::with_capacity(m.parts.len());
    for p in &m.parts {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?;
        parts.push((p.display().to_string(), text));
    }
    let merged = merge_parts(&parts)?;
    writer.write(&m.out, merged.as_bytes())?;
    let rows = merged.lines().count().saturating_sub(1);
    super::say!(
        super::Console::new(shoulderlab::export::write::is_stdout(&m.out)),
        "merged {} shards ({rows} trials); wrote {}",
        parts.len(),
        m.out.display()
    )?;
    Ok(super::Status::Done)
}
