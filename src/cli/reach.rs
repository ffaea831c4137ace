//! `shoulderlab reach`: a synthesized seated reach to a target (minimum-jerk reach, hold,
//! return at 25 Hz), written as a TRC motion file.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use shoulderlab::export::write::is_stdout;
use shoulderlab::export::Writer;
use shoulderlab::motion::trc::format_trc;
use shoulderlab::motion::MarkerData;
use shoulderlab::scenario::{Load, Mode};

use super::args::{check_scenario_plausible, finish, ScenarioArgs, TargetArgs};

#[derive(Args, Clone)]
pub struct ReachArgs {
    #[command(flatten)]
    pub target: TargetArgs,
    /// The subject and the hand load (recorded in the summary; the torques and muscle stages
    /// use it), or a scenario file's.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output TRC file (refuses to overwrite an existing file unless --force; `-`: standard
    /// output, the summary then on standard error).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
}

pub fn reach(a: &ReachArgs) -> Result<super::Status> {
    let mut scenario = a.scenario.base(None)?;
    a.scenario.apply(&mut scenario)?;
    a.target.apply(&mut scenario);
    // The synthesized reach, whatever a scenario file holds.
    scenario.file = None;
    scenario.mode = Mode::Trial;
    finish(&scenario)?;
    check_scenario_plausible(&scenario, a.scenario.allow_implausible)?;
    let writer = Writer::new(a.force);
    writer.check(&a.out)?;
    let mut pipeline = scenario.pipeline()?;
    let reach = pipeline
        .motion_report()?
        .reach
        .context("a synthesized reach reports its target")?;
    let name = a
        .out
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let motion = pipeline.motion()?;
    let text = format_trc(&MarkerData::from(motion), &name)?;
    let frames = motion.len();
    let rate = motion.sample_rate_hz;
    writer.write(&a.out, text.as_bytes())?;
    let p = reach.target_point;
    let c = super::Console::new(is_stdout(&a.out));
    super::say!(
        c,
        "subject {}  target A {}° E {}° D {} %  d_max {:.3} m  target ({:+.3}, {:+.3}, {:+.3}) m  torso lean {:.1}°{}",
        scenario.subject.name,
        scenario.target.azimuth_deg,
        scenario.target.elevation_deg,
        scenario.target.distance_pct,
        reach.d_max_m,
        p.x,
        p.y,
        p.z,
        reach.torso_lean.to_degrees(),
        if reach.torso_twist == 0.0 {
            String::new()
        } else {
            format!(", twist {:.1}°", reach.torso_twist.to_degrees())
        }
    )?;
    let load_text = match scenario.load {
        Load::Kg(kg) => format!("{kg} kg"),
        Load::PercentOfStrength(p) => format!("{p} % of strength"),
    };
    super::say!(
        c,
        "{frames} frames at {rate} Hz, hand load {load_text} (used by `torques` and `run`); wrote {}",
        if is_stdout(&a.out) { "standard output".to_string() } else { a.out.display().to_string() }
    )?;
    Ok(super::Status::Done)
}
