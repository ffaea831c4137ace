//! `shoulderlab torques`: inverse dynamics of a motion file (TRC, C3D or CSV): the shoulder
//! torque summary, dynamic and static side by side, and optionally the per-frame loads as CSV.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use shoulderlab::export::{torques_csv, Writer};
use shoulderlab::motion::joint_centres::HhcSource;
use shoulderlab::pipeline::windowed_torques;
use shoulderlab::scenario::{subject_preset, Load, Scenario};

use super::args::MotionArgs;

#[derive(Args, Clone)]
pub struct TorquesArgs {
    /// Motion file (.trc, .c3d or .csv).
    pub file: PathBuf,
    /// Subject preset.
    #[arg(long, default_value = "male-mean")]
    pub subject: String,
    /// Hand load: kilograms ("2.4kg") or percent of strength ("25%").
    #[arg(long, default_value = "0kg")]
    pub load: Load,
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Write per-frame loads to this CSV file.
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Overwrite an existing CSV file.
    #[arg(long)]
    pub force: bool,
}

pub fn torques(a: &TorquesArgs) -> Result<()> {
    let scenario = Scenario {
        subject: subject_preset(&a.subject)?,
        file: Some(a.file.clone()),
        motion_options: a.motion.options(),
        load: a.load,
        window: a.motion.window,
        ..Scenario::default()
    };
    let writer = Writer::new(a.force).protect(&a.file);
    if let Some(out) = &a.csv {
        writer.check(out)?;
    }
    let mut pipeline = scenario.pipeline()?;
    let report = pipeline.motion_report()?.clone();
    let rate = pipeline.motion()?.sample_rate_hz;
    let (id, load_kg) = pipeline.dynamics()?;
    println!("{}: {} frames at {} Hz", a.file.display(), id.len(), rate);
    if let Some(n) = &report.unit_note {
        println!("  {n}");
    }
    if !report.gaps.is_empty() {
        println!("  filled gaps: {}", report.gaps);
    }
    if let HhcSource::Estimated {
        frame_from,
        lab_vertical,
    } = &report.hhc
    {
        println!(
            "  HHC estimated from AC and the sternum frame ({}){}",
            frame_from.join(", "),
            if *lab_vertical {
                "; no L5S1: lab vertical used as the trunk axis"
            } else {
                ""
            }
        );
    }
    let subject = &scenario.subject;
    println!(
        "  subject {} (τS {:.1} N·m), hand load {:.3} kg{}",
        subject.name,
        subject.strength_nm,
        load_kg,
        match a.load {
            Load::PercentOfStrength(p) => format!(" ({p} % of strength)"),
            Load::Kg(_) => String::new(),
        }
    );
    let window = scenario
        .trial()?
        .exertion_window(&id.times_s)
        .filter(|w| !w.indices(&id.times_s).is_empty())
        .ok_or_else(|| anyhow::anyhow!("the window holds no frame of the motion"))?;
    let (d, s) = windowed_torques(id, &window);
    println!(
        "  window {window} s ({} frames)",
        window.indices(&id.times_s).len()
    );
    println!("  resultant shoulder torque      dynamic      static");
    let rows = [
        ("maximum [N·m]", d.max_nm, s.max_nm, 3),
        ("mean [N·m]", d.mean_nm, s.mean_nm, 3),
        ("integrated [N·m·s]", d.integrated_nms, s.integrated_nms, 3),
        ("maximum / τS", d.max_fraction, s.max_fraction, 4),
        ("mean / τS", d.mean_fraction, s.mean_fraction, 4),
        (
            "integrated / τS [s]",
            d.integrated_fraction_s,
            s.integrated_fraction_s,
            4,
        ),
    ];
    for (name, dv, sv, digits) in rows {
        println!("    {name:<26}{dv:>9.digits$}   {sv:>9.digits$}");
    }
    if !id.straight_elbow_frames.is_empty() {
        println!(
            "  {} frames with a nearly straight elbow (flexion axis held)",
            id.straight_elbow_frames.len()
        );
    }
    if let Some(out) = &a.csv {
        writer.write(out, torques_csv(id).as_bytes())?;
        println!("  wrote {}", out.display());
    }
    Ok(())
}
