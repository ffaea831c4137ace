//! `shoulderlab reach`: a synthesized seated reach to a target (minimum-jerk reach, hold,
//! return at 25 Hz), written as a TRC motion file.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use shoulderlab::export::write::is_stdout;
use shoulderlab::export::Writer;
use shoulderlab::motion::reach::Target;
use shoulderlab::motion::trc::format_trc;
use shoulderlab::motion::MarkerData;
use shoulderlab::scenario::{subject_preset, Load, Scenario};

#[derive(Args, Clone)]
pub struct ReachArgs {
    /// Target azimuth A [deg] from the sagittal plane, positive to the subject's right.
    #[arg(long, allow_negative_numbers = true)]
    pub azimuth: f64,
    /// Target elevation E [deg] above the horizontal, seen from the seat-pan centre.
    #[arg(long, allow_negative_numbers = true)]
    pub elevation: f64,
    /// Target distance D [% of maximum reach].
    #[arg(long)]
    pub distance: f64,
    /// Hand load: kilograms ("2.4kg" or "2.4") or percent of strength ("25%"). Recorded in the
    /// summary; the torques and muscle stages use it.
    #[arg(long, default_value = "0kg")]
    pub load: Load,
    /// Subject preset.
    #[arg(long, default_value = "male-mean")]
    pub subject: String,
    /// Output TRC file (refuses to overwrite an existing file unless --force; `-`: standard
    /// output, the summary then on standard error).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Let a hand load over 50 kg or 300 % of strength and a target closer than 30 % of reach
    /// through instead of refusing them.
    #[arg(long)]
    pub allow_implausible: bool,
}

pub fn reach(a: &ReachArgs) -> Result<super::Status> {
    let scenario = Scenario {
        subject: subject_preset(&a.subject)?,
        target: Target {
            azimuth_deg: a.azimuth,
            elevation_deg: a.elevation,
            distance_pct: a.distance,
        },
        load: a.load,
        ..Scenario::default()
    };
    scenario.validate()?;
    super::args::check_plausible(
        a.load,
        shoulderlab::scenario::HandForce::ZERO,
        Some(a.distance),
        a.allow_implausible,
    )?;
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
        a.azimuth,
        a.elevation,
        a.distance,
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
    let load_text = match a.load {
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
