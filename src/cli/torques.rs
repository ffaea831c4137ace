//! `shoulderlab torques`: inverse dynamics of a motion file (TRC, C3D or CSV): the shoulder
//! torque summary, dynamic and static side by side, and optionally the per-frame loads as CSV
//! (`--csv -`: to standard output, the summary then on standard error). The CSV is written
//! before the summary is printed.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use shoulderlab::export::format::{eng, quantity};
use shoulderlab::export::write::is_stdout;
use shoulderlab::export::{torques_csv, Writer};
use shoulderlab::motion::joint_centres::HhcSource;
use shoulderlab::pipeline::windowed_torques;
use shoulderlab::scenario::Load;

use super::args::{is_scenario_file, ScenarioArgs};
use super::{say, Console, Status};

#[derive(Args, Clone)]
pub struct TorquesArgs {
    /// Motion file (.trc, .c3d or .csv); or a scenario file (.toml, .json) that names one.
    pub file: PathBuf,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Write per-frame loads to this CSV file (`-`: standard output).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Overwrite an existing CSV file.
    #[arg(long)]
    pub force: bool,
}

pub fn torques(a: &TorquesArgs) -> Result<Status> {
    let from_file = is_scenario_file(&a.file);
    let mut scenario = a.scenario.base(from_file.then_some(a.file.as_path()))?;
    if !from_file {
        scenario.file = Some(a.file.clone());
    }
    a.scenario.apply(&mut scenario)?;
    // The motion file's trial, whatever the mode of a scenario file.
    scenario.mode = shoulderlab::scenario::Mode::Trial;
    let Some(motion_file) = scenario.file.clone() else {
        anyhow::bail!(
            "{}: the scenario names no motion file (`file = \"trial.trc\"`); torques are of a motion file",
            a.file.display()
        );
    };
    super::args::finish(&scenario)?;
    let writer = Writer::new(a.force).protect_all(super::args::inputs(&scenario));
    if let Some(out) = &a.csv {
        writer.check(out)?;
    }
    let c = Console::new(a.csv.as_deref().is_some_and(is_stdout));
    super::args::check_plausible(
        scenario.load,
        scenario.hand_force,
        None,
        a.scenario.allow_implausible,
    )?;
    let mut pipeline = scenario.pipeline()?;
    super::args::check_rate(&mut pipeline, a.scenario.allow_implausible)?;
    let report = pipeline.motion_report()?.clone();
    let rate = pipeline.motion()?.sample_rate_hz;
    let (id, load_kg) = pipeline.dynamics()?;
    if let Some(out) = &a.csv {
        writer.write(out, torques_csv(id).as_bytes())?;
    }
    say!(
        c,
        "{}: {} frames at {} Hz",
        motion_file.display(),
        id.len(),
        rate
    )?;
    if let Some(n) = &report.unit_note {
        say!(c, "  {n}")?;
    }
    if !report.gaps.is_empty() {
        say!(c, "  filled gaps: {}", report.gaps)?;
    }
    if let HhcSource::Estimated {
        frame_from,
        lab_vertical,
    } = &report.hhc
    {
        say!(
            c,
            "  HHC estimated from AC and the sternum frame ({}){}",
            frame_from.join(", "),
            if *lab_vertical {
                "; no L5S1: lab vertical used as the trunk axis"
            } else {
                ""
            }
        )?;
    }
    let subject = &scenario.subject;
    say!(
        c,
        "  subject {} (τS {:.1} N·m), hand load {}{}",
        subject.name,
        subject.strength_nm,
        quantity(load_kg, "kg"),
        match scenario.load {
            Load::PercentOfStrength(p) => format!(" ({} % of strength)", eng(p)),
            Load::Kg(_) => String::new(),
        }
    )?;
    if !id.hand_force.is_zero() {
        say!(
            c,
            "  hand force {} N on the hand, lab frame (|F| {})",
            id.hand_force,
            quantity(id.hand_force.magnitude_n(), "N")
        )?;
    }
    let window = scenario
        .trial()?
        .exertion_window(&id.times_s)
        .filter(|w| !w.indices(&id.times_s).is_empty())
        .ok_or_else(|| anyhow::anyhow!("the window holds no frame of the motion"))?;
    let (d, s) = windowed_torques(id, &window);
    let (d, s) = (&d, &s);
    say!(
        c,
        "  window {window} s ({} frames)",
        window.indices(&id.times_s).len()
    )?;
    say!(c, "  resultant shoulder torque      dynamic      static")?;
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
    let overflowed = rows.iter().any(|r| !r.1.is_finite() || !r.2.is_finite());
    for (name, dv, sv, digits) in rows {
        let show = |v: f64| {
            if !v.is_finite() {
                format!("{:>9}", "—")
            } else if v.abs() < 1e6 {
                format!("{v:>9.digits$}")
            } else {
                format!("{:>9}", eng(v))
            }
        };
        say!(c, "    {name:<26}{}   {}", show(dv), show(sv))?;
    }
    if overflowed {
        say!(
            c,
            "  —: the value overflowed (the hand load is beyond what can be computed); lower --load"
        )?;
    }
    if !id.straight_elbow_frames.is_empty() {
        say!(
            c,
            "  {} frames with a nearly straight elbow (flexion axis held)",
            id.straight_elbow_frames.len()
        )?;
    }
    if let Some(out) = a.csv.as_deref().filter(|p| !is_stdout(p)) {
        say!(c, "  wrote {}", out.display())?;
    }
    Ok(Status::Done)
}
