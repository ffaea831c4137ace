//! `shoulderlab moment-arms`: moment arms and muscle lengths against one joint angle (issue 33;
//! `shoulderlab::analysis::moment_arms`): `--sweep ANGLE FROM:TO:STEP` walks the plane of
//! elevation, the arm elevation, the humeral axial rotation or the elbow flexion with the other
//! angles held (posture mode's flags `--plane --arm-elevation --rotation --elbow --forearm
//! --torso --lean-azimuth --twist`, over the scenario file's or the default posture, and the
//! scenario's subject and rhythm, the same grammar as every command: `cli::args`), for the
//! elements of `--elements` (numbers, ranges, names, groups; default `all`). It prints a table
//! (mm), or writes the CSV of `shoulderlab::export::moment_arms` with `--out` (`-`: standard
//! output, the messages then on standard error). The numbers are `pose`'s at the same posture.

use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::analysis::moment_arms::{
    element_snake_name, parse_elements, sweep, AngleSweep, MomentArmSweep,
};
use shoulderlab::export::write::is_stdout;
use shoulderlab::export::{moment_arms_csv, Writer};
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::pipeline::Pipeline;
use shoulderlab::scenario::posture::ANGLE_FIELDS;
use shoulderlab::scenario::{Mode, Scenario};

use super::args::{finish, PostureArgs, ScenarioArgs};
use super::{say, Console, Status};

#[derive(Args, Clone)]
pub struct MomentArmsArgs {
    /// The angle to walk and its range [deg]: `plane`, `elevation`, `rotation` or `elbow`, then
    /// FROM:TO:STEP (e.g. `--sweep elevation 0:150:5`); the other angles are held.
    #[arg(
        long,
        num_args = 2,
        value_names = ["ANGLE", "FROM:TO:STEP"],
        allow_hyphen_values = true,
        required = true
    )]
    pub sweep: Vec<String>,
    /// Elements: Appendix F numbers (20), ranges (20-22), names (middle_deltoid) or groups
    /// (deltoid, trapezius, rotator_cuff, biceps, triceps, …, all), separated by commas
    /// [default: all].
    #[arg(long)]
    pub elements: Option<String>,
    #[command(flatten)]
    pub posture: PostureArgs,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Use this model asset instead of the built-in one.
    #[arg(long)]
    pub asset: Option<PathBuf>,
    /// Write the table as CSV to this file (`-`: standard output); without it, print it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite an existing CSV file.
    #[arg(long)]
    pub force: bool,
}

impl MomentArmsArgs {
    /// The sweep, checked against the swept angle's range (posture mode's, as `pose` takes it).
    pub fn angle_sweep(&self) -> Result<AngleSweep> {
        let [angle, range] = self.sweep.as_slice() else {
            bail!("--sweep takes an angle and a range, e.g. --sweep elevation 0:150:5");
        };
        let s = AngleSweep::parse(angle, range).map_err(|e| anyhow::anyhow!("--sweep: {e}"))?;
        let field = ANGLE_FIELDS[s.angle.field_index()];
        for v in [s.from_deg, s.to_deg] {
            if v < field.range.min || v > field.range.max {
                bail!(
                    "--sweep {angle} {range}: {v}° is outside the {}'s range, {} to {} °",
                    field.name,
                    field.range.min,
                    field.range.max
                );
            }
        }
        let given = [
            self.posture.plane,
            self.posture.arm_elevation,
            self.posture.rotation,
            self.posture.elbow,
        ];
        if given[s.angle.field_index()].is_some() {
            let flag =
                ["--plane", "--arm-elevation", "--rotation", "--elbow"][s.angle.field_index()];
            bail!(
                "{flag} is the angle --sweep walks ({}); give it in the range, or sweep another angle",
                s.angle.name()
            );
        }
        Ok(s)
    }

    /// The scenario whose subject, rhythm and posture the sweep starts from: the scenario file's
    /// (or the default) with these flags, in posture mode, validated.
    pub fn scenario(&self) -> Result<Scenario> {
        let mut s = self.scenario.base(None)?;
        self.scenario.apply(&mut s)?;
        self.posture.apply(&mut s);
        s.mode = Mode::Posture;
        finish(&s)?;
        Ok(s)
    }
}

pub fn moment_arms(a: &MomentArmsArgs) -> Result<Status> {
    let angle_sweep = a.angle_sweep()?;
    let elements = parse_elements(a.elements.as_deref().unwrap_or("all"))
        .map_err(|e| anyhow::anyhow!("--elements: {e}"))?;
    let scenario = a.scenario()?;
    let writer = Writer::new(a.force)
        .protect_all(a.asset.as_deref())
        .protect_all(a.scenario.scenario.as_deref());
    if let Some(out) = &a.out {
        writer.check(out)?;
    }
    let c = Console::new(a.out.as_deref().is_some_and(is_stdout));
    let asset = match &a.asset {
        Some(p) => ModelAsset::from_file(p)?,
        None => ModelAsset::default_asset()?,
    };
    let model = Pipeline::model_for(asset, &scenario.trial()?);
    let held = scenario.posture.posture();
    let result = sweep(&model, &held, &angle_sweep, &elements);
    if let Some(out) = &a.out {
        writer.write(
            out,
            moment_arms_csv(&result, &scenario.subject.name).as_bytes(),
        )?;
        say!(
            c,
            "{}: {} angles × {} elements ({}), {}",
            if is_stdout(out) {
                "standard output".to_string()
            } else {
                out.display().to_string()
            },
            angle_sweep.values().len(),
            elements.len(),
            angle_sweep.describe(),
            scenario.subject.name
        )?;
    } else {
        let text = table(&result, &scenario.subject.name);
        let mut o = std::io::stdout().lock();
        o.write_all(text.as_bytes())?;
        o.flush()?;
    }
    Ok(Status::Done)
}

/// The sweep for people: one line per angle and element, moment arms and lengths in mm.
fn table(r: &MomentArmSweep, subject: &str) -> String {
    use std::fmt::Write as _;
    let mm =
        |v: Option<f64>| v.map_or_else(|| format!("{:>7}", "-"), |v| format!("{:+7.1}", v * 1e3));
    let held: Vec<String> = ANGLE_FIELDS[..4]
        .iter()
        .zip(r.held_deg)
        .enumerate()
        .filter(|(i, _)| *i != r.angle.field_index())
        .map(|(_, (f, v))| format!("{} {v}°", f.name))
        .collect();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{subject}: moment arms [mm] against {} ({}), {} held",
        ANGLE_FIELDS[r.angle.field_index()].name,
        r.angle.name(),
        held.join(", ")
    );
    let _ = writeln!(
        s,
        "(flexion + flexes, abduction + abducts, int. rot. + rotates internally; elbow + flexes; \
         excursion = −dL/dq per rad)"
    );
    let _ = writeln!(
        s,
        "{:>7}  {:>2} {:<26} {:>9} {:>8} {:>8} {:>8} {:>7} {:>9}",
        "angle", "#", "element", "length", "flexion", "abduct.", "int.rot", "elbow", "excursion"
    );
    for x in &r.samples {
        let a = x.anatomical;
        let _ = writeln!(
            s,
            "{:>6.1}°  {:>2} {:<26} {:>9.1} {:>8} {:>8} {:>8} {:>7} {:>9}",
            x.angle_deg,
            x.element,
            element_snake_name(x.element),
            x.length_m * 1e3,
            mm(a.map(|a| a.flexion_m)),
            mm(a.map(|a| a.abduction_m)),
            mm(a.map(|a| a.internal_rotation_m)),
            mm(x.elbow_m),
            mm(x.excursion_m),
        );
    }
    s
}
