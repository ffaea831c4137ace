//! `shoulderlab pose`: the scenario in posture mode (`shoulderlab::scenario::posture`: the
//! angles `--plane --arm-elevation --rotation --elbow --forearm --torso --lean-azimuth
//! --twist` over the scenario file's or the default posture, with the same scenario flags as
//! every command, `cli::args`): bone poses and, per element, length, wrap state and moment
//! arms, as a table or JSON, and an SVG drawing; and the posture solved as a static hold (one
//! frame, static loads: docs/model.md §3.4) with the scenario's load, hand force, ϑ and model
//! settings: the muscle forces (N and nMFP) and the joint contact forces (`static_hold` in the
//! JSON). The hold goes through the same pipeline as a trial ([`MotionSource::Posture`],
//! `Scenario::trial`). A posture that is not solved is reported as such, with the rows that
//! cannot be met and what to change, and the exit status is 1 (`cli/mod.rs`).

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::export::pose::PoseReport;
use shoulderlab::export::static_hold::StaticHoldReport;
use shoulderlab::export::write::is_stdout;
use shoulderlab::export::Writer;
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::pipeline::{percent_capable, MotionSource, Pipeline, PopulationSpec};
use shoulderlab::scenario::{Mode, Scenario};

use super::args::{
    check_scenario_plausible, finish, is_scenario_file, PostureArgs, ScenarioArgs, SourceArgs,
};

#[derive(Args, Clone)]
pub struct PoseArgs {
    #[command(flatten)]
    pub posture: PostureArgs,
    #[command(flatten)]
    pub source: SourceArgs,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Use this model asset instead of the built-in one.
    #[arg(long)]
    pub asset: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Also write an orthographic front/side/top SVG drawing to this file (`-`: standard
    /// output, the table or JSON then on standard error).
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Overwrite an existing SVG file.
    #[arg(long)]
    pub force: bool,
    /// Subjects per sex of the population percent capable counts (docs/model.md §8.2: the
    /// share of sampled women and men who can hold this posture with this load and hand force;
    /// 0: not computed).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(0..=100_000))]
    pub population: u32,
    /// Seed of the population sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
}

impl PoseArgs {
    /// The scenario in posture mode: the scenario file's (or the default) with these flags,
    /// validated and checked for plausibility. The motion file and the target are kept (the
    /// posture is what is evaluated).
    pub fn scenario(&self) -> Result<Scenario> {
        let file = self.source.file.as_deref();
        let t = &self.source.target;
        if t.elevation.is_some() && self.posture.arm_elevation.is_none() && !t.any_but_elevation() {
            bail!(
                "--elevation is the reach target's elevation in every command; the arm's \
                 elevation of the posture is --arm-elevation (e.g. pose --arm-elevation 90)"
            );
        }
        let mut s = self.scenario.base(file.filter(|f| is_scenario_file(f)))?;
        if let Some(f) = file.filter(|f| !is_scenario_file(f)) {
            s.file = Some(f.to_path_buf());
        }
        self.scenario.apply(&mut s)?;
        t.apply(&mut s);
        self.posture.apply(&mut s);
        s.mode = Mode::Posture;
        finish(&s)?;
        check_scenario_plausible(&s, self.scenario.allow_implausible)?;
        Ok(s)
    }
}

pub fn pose(a: &PoseArgs) -> Result<super::Status> {
    let writer = Writer::new(a.force).protect_all(a.asset.as_deref());
    if let Some(path) = &a.svg {
        writer.check(path)?;
    }
    let asset = match &a.asset {
        Some(p) => ModelAsset::from_file(p)?,
        None => ModelAsset::default_asset()?,
    };
    let scenario = a.scenario()?;
    // The posture as a static hold, through the trial pipeline (module docs).
    let trial = scenario.trial()?;
    debug_assert!(matches!(trial.source, MotionSource::Posture(_)) && !trial.dynamic);
    let mut pipeline = Pipeline::with_asset(trial, asset)?;
    pipeline.solve_options = scenario.solve_options();
    let subject = scenario.subject.clone();
    let p = scenario.posture;
    let eval = pipeline.evaluate()?;
    let model = pipeline.model();
    let Some(frame) = eval.geometry.first() else {
        anyhow::bail!("the static posture has no frame (a bug)");
    };
    // Percent capable of the posture with this load and hand force (docs/model.md §8.2).
    let capable = match (a.population, &pipeline.trial().source) {
        (0, _) => None,
        (n, MotionSource::Posture(posture)) => Some(percent_capable(
            &model.asset,
            posture,
            pipeline.trial(),
            &PopulationSpec {
                n: n as usize,
                seed: a.seed,
                ..PopulationSpec::default()
            },
            &pipeline.solve_options,
        )?),
        _ => None,
    };
    let hold = StaticHoldReport::new(pipeline.trial(), &eval).map(|h| h.with_capable(capable));
    let solved = hold.as_ref().is_some_and(|h| h.status == "solved");
    let report = PoseReport::new(model, frame).with_static_hold(hold);
    if let Some(path) = &a.svg {
        let title = format!(
            "ShoulderLab — {} — plane {}°, elevation {}°, rotation {}°, elbow {}°",
            subject.name, p.plane_deg, p.elevation_deg, p.rotation_deg, p.elbow_deg
        );
        writer.write(
            path,
            shoulderlab::export::svg::draw(model, frame, &title).as_bytes(),
        )?;
        if !is_stdout(path) {
            eprintln!("wrote {}", path.display());
        }
    }
    // The report after the file; on standard error when the SVG took standard output.
    let text = if a.json {
        serde_json::to_string_pretty(&report)? + "\n"
    } else {
        report.to_text()
    };
    if a.svg.as_deref().is_some_and(is_stdout) {
        std::io::stderr().lock().write_all(text.as_bytes())?;
    } else {
        let mut out = std::io::stdout().lock();
        out.write_all(text.as_bytes())?;
        out.flush()?;
    }
    Ok(if solved {
        super::Status::Done
    } else {
        super::Status::Unsolved(1)
    })
}
