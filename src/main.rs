//! The `shoulderlab` command line.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context, Result};
use clap::{Args, Parser, Subcommand};

use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::derive::{default_reference_dir, derive_asset};
use shoulderlab::model::geometry::{Model, Posture};
use shoulderlab::model::rhythm::{AlphaCForm, DickersonRhythm};
use shoulderlab::model::subject::Subject;
use shoulderlab::report::PoseReport;

mod cli;

#[derive(Parser)]
#[command(
    name = "shoulderlab",
    version,
    about = "Dickerson (2005) shoulder model: geometry, loads, muscle forces"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Pose the model from angles and print bone poses and per-element geometry.
    Pose(PoseArgs),
    /// Synthesize a seated reach to a target (minimum-jerk reach, hold, return at 25 Hz) and
    /// write it as a TRC motion file.
    Reach(ReachArgs),
    /// Inverse dynamics of a motion file (TRC, C3D or CSV): shoulder torque summary, dynamic and
    /// static side by side.
    Torques(TorquesArgs),
    /// Muscle forces of one trial (a motion file or a synthesized reach): per-frame CSV, summary
    /// JSON and CSV, OpenSim .sto of the element forces.
    Run(RunArgs),
    /// Run every condition of a grid (targets × loads × subjects × ϑ) and write one row per trial.
    Study(StudyArgs),
    /// The default scenario solved and summarised without the app window.
    Summary,
    /// Draw a trial offscreen (GPU, or a CPU adapter such as llvmpipe): one PNG at a time, a
    /// frame-exact image sequence, or a video through ffmpeg.
    #[cfg(feature = "gui")]
    Render(Box<cli::render::RenderArgs>),
    /// Fit the dissertation's effort models to a user's rated trials (CSV).
    FitEffort {
        /// Ratings CSV (see `shoulderlab::effort` docs for the layout).
        ratings: PathBuf,
    },
    /// Compare model trials with EMG (MODEL.md §7): on/off concordance and correlations.
    Evaluate {
        /// EMG CSV in % MVC (layout in `shoulderlab::analysis::emg`).
        #[arg(long)]
        emg: PathBuf,
        /// Trials CSV: `trial,subject,azimuth,elevation,distance,load` (load as 25% or 2.4kg).
        #[arg(long)]
        trials: PathBuf,
    },
    /// Regenerate the model asset from ../shared/reference (or --reference DIR).
    DeriveAsset {
        /// The reference data directory.
        #[arg(long)]
        reference: Option<PathBuf>,
        /// Where to write the asset (refuses to overwrite an existing file unless --force).
        #[arg(long, default_value = "assets/model/shoulder.toml")]
        out: PathBuf,
        /// Overwrite an existing file.
        #[arg(long)]
        force: bool,
    },
}

#[derive(Args, Clone)]
struct ReachArgs {
    /// Target azimuth A [deg] from the sagittal plane, positive to the subject's right.
    #[arg(long, allow_negative_numbers = true)]
    azimuth: f64,
    /// Target elevation E [deg] above the horizontal, seen from the seat-pan centre.
    #[arg(long, allow_negative_numbers = true)]
    elevation: f64,
    /// Target distance D [% of maximum reach].
    #[arg(long)]
    distance: f64,
    /// Hand load: kilograms ("2.4kg" or "2.4") or percent of strength ("25%"). Recorded in the
    /// summary; the torques and muscle stages use it.
    #[arg(long, default_value = "0kg")]
    load: String,
    /// Subject preset.
    #[arg(long, default_value = "male-mean")]
    subject: String,
    /// Output TRC file (refuses to overwrite an existing file unless --force).
    #[arg(long)]
    out: PathBuf,
    /// Overwrite an existing output file.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Clone)]
struct TorquesArgs {
    /// Motion file (.trc, .c3d or .csv).
    file: PathBuf,
    /// Subject preset.
    #[arg(long, default_value = "male-mean")]
    subject: String,
    /// Hand load: kilograms ("2.4kg") or percent of strength ("25%").
    #[arg(long, default_value = "0kg")]
    load: String,
    /// Marker-name overrides (TOML, `[landmarks] IJ = "CLAV"`).
    #[arg(long)]
    landmarks: Option<PathBuf>,
    /// Longest gap filled by linear interpolation [frames].
    #[arg(long, default_value_t = shoulderlab::motion::DEFAULT_MAX_GAP_FRAMES)]
    max_gap: usize,
    /// Write per-frame loads to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Overwrite an existing CSV file.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Clone)]
struct ModelEditArgs {
    /// Stability multiplier ϑ (0.4–1.0 in the study).
    #[arg(long, default_value_t = 1.0)]
    theta: f64,
    /// Objective: cubic (Σ(f/PCSA)³), squared-stress or squared-force.
    #[arg(long, default_value = "cubic")]
    objective: String,
    /// Disable elements by Appendix F number (comma-separated, e.g. 24,25).
    #[arg(long, value_delimiter = ',')]
    disable: Vec<usize>,
    /// Scale every muscle bound by this factor.
    #[arg(long, default_value_t = 1.0)]
    bound_scale: f64,
    /// Solve against the static loads instead of the dynamic ones.
    #[arg(long)]
    static_loads: bool,
    /// Muscle force solver: fast (specialised, warm-started) or clarabel (the reference).
    #[arg(long, default_value = "fast")]
    solver: String,
}

/// `--solver` as a [`shoulderlab::solve::SolverKind`].
fn solver_kind(name: &str) -> Result<shoulderlab::solve::SolverKind> {
    use shoulderlab::solve::SolverKind;
    match name {
        "fast" => Ok(SolverKind::Fast),
        "clarabel" => Ok(SolverKind::Clarabel),
        o => bail!("--solver {o:?}: use fast or clarabel"),
    }
}

impl ModelEditArgs {
    fn params(
        &self,
        subject: &Subject,
    ) -> Result<shoulderlab::solve::equilibrium::SystemParameters> {
        use shoulderlab::solve::equilibrium::{ObjectiveKind, SystemParameters};
        let mut p = SystemParameters::for_strength(subject.strength_nm);
        p.stability_multiplier = self.theta;
        p.objective = match self.objective.as_str() {
            "cubic" => ObjectiveKind::Cubic,
            "squared-stress" => ObjectiveKind::SquaredStress,
            "squared-force" => ObjectiveKind::SquaredForce,
            o => bail!("--objective {o:?}: use cubic, squared-stress or squared-force"),
        };
        for &n in &self.disable {
            if !(1..=38).contains(&n) {
                bail!("--disable {n}: elements are numbered 1–38 (Appendix F)");
            }
            p.disabled[n - 1] = true;
        }
        p.bound_scale = vec![self.bound_scale; 38];
        p.validate()?;
        Ok(p)
    }
}

/// What defines a trial on the command line: a motion file or a target, subject, load, model
/// edits (shared by `run` and `render`).
#[derive(Args, Clone)]
struct TrialArgs {
    /// Motion file (.trc, .c3d, .csv); or give a target with --azimuth/--elevation/--distance.
    file: Option<PathBuf>,
    /// Target azimuth [deg] (synthesized reach).
    #[arg(long, allow_negative_numbers = true)]
    azimuth: Option<f64>,
    /// Target elevation [deg].
    #[arg(long, allow_negative_numbers = true)]
    elevation: Option<f64>,
    /// Target distance [% of maximum reach].
    #[arg(long)]
    distance: Option<f64>,
    /// Subject preset.
    #[arg(long, default_value = "male-mean")]
    subject: String,
    /// Hand load: kilograms ("2.4kg") or percent of strength ("25%").
    #[arg(long, default_value = "0kg")]
    load: String,
    #[command(flatten)]
    edits: ModelEditArgs,
}

impl TrialArgs {
    /// The default scenario: mean male, forward reach (azimuth 0°, elevation 35°, 85 % of
    /// maximum reach), 25 % load, ϑ = 1.0.
    fn default_scenario() -> Self {
        TrialArgs {
            file: None,
            azimuth: Some(0.0),
            elevation: Some(35.0),
            distance: Some(85.0),
            subject: "male-mean".into(),
            load: "25%".into(),
            edits: ModelEditArgs {
                theta: 1.0,
                objective: "cubic".into(),
                disable: Vec::new(),
                bound_scale: 1.0,
                static_loads: false,
                solver: "fast".into(),
            },
        }
    }

    fn trial(&self) -> Result<(shoulderlab::pipeline::Trial, Subject)> {
        use shoulderlab::motion::reach::{ReachTiming, Target};
        use shoulderlab::pipeline::{MotionSource, Trial};
        let subject = subject_preset(&self.subject)?;
        let load = parse_load(&self.load)?;
        let source = match (&self.file, self.azimuth, self.elevation, self.distance) {
            (Some(f), None, None, None) => MotionSource::File {
                path: f.clone(),
                landmarks: None,
            },
            (None, Some(az), Some(el), Some(d)) => MotionSource::Reach {
                target: Target {
                    azimuth_deg: az,
                    elevation_deg: el,
                    distance_pct: d,
                },
                timing: ReachTiming::default(),
            },
            _ => bail!("give either a motion file or all of --azimuth, --elevation and --distance"),
        };
        let params = self.edits.params(&subject)?;
        let trial = Trial {
            subject: subject.clone(),
            source,
            load: pipeline_load(load),
            params,
            alpha_c: AlphaCForm::Decision,
            dynamic: !self.edits.static_loads,
        };
        Ok((trial, subject))
    }
}

#[derive(Args, Clone)]
struct RunArgs {
    #[command(flatten)]
    trial: TrialArgs,
    /// Output directory (created; files in it are replaced atomically). Without it the summary
    /// is printed and nothing is written.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Also write the equilibrium system A, b and the bounds of this frame (1-based) to
    /// system_frameN.csv (unknown ordering in `shoulderlab::solve::equilibrium`).
    #[arg(long)]
    dump_system: Option<usize>,
}

#[derive(Args, Clone)]
struct StudyArgs {
    /// Grid: `dissertation` (the 78 reaches of MODEL.md §2.2).
    #[arg(long, default_value = "dissertation")]
    grid: String,
    /// Subject presets, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "male-mean")]
    subjects: Vec<String>,
    /// Stability multipliers ϑ, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "1.0")]
    theta: Vec<f64>,
    /// Output CSV (one row per trial; schema in `shoulderlab::study`).
    #[arg(long)]
    out: PathBuf,
    /// Overwrite an existing output.
    #[arg(long)]
    force: bool,
    /// Muscle force solver: fast (specialised, warm-started) or clarabel (the reference).
    #[arg(long, default_value = "fast")]
    solver: String,
}

#[derive(Args, Clone)]
struct PoseArgs {
    /// Plane of elevation α_h [deg]: 0 = abduction in the frontal plane, 90 = forward flexion.
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    plane: f64,
    /// Elevation β_h + 90 [deg]: 0 = arm hanging.
    #[arg(long, default_value_t = 90.0, allow_negative_numbers = true)]
    elevation: f64,
    /// Axial rotation γ_h [deg], positive = external.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    rotation: f64,
    /// Elbow flexion [deg], 0 = extended.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    elbow: f64,
    /// Forearm rotation [deg] about the forearm axis, 0 = reference (palm forward when hanging).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    forearm: f64,
    /// Torso flexion [deg] about L5/S1, positive = forward.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    torso: f64,
    /// Subject preset: male-mean, female-mean.
    #[arg(long, default_value = "male-mean")]
    subject: String,
    /// Clavicle α_c form of the rhythm: decision or literal (MODEL.md §4.3).
    #[arg(long, default_value = "decision")]
    alpha_c: String,
    /// Use this model asset instead of the built-in one.
    #[arg(long)]
    asset: Option<PathBuf>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write an orthographic front/side/top SVG drawing to this file.
    #[arg(long)]
    svg: Option<PathBuf>,
}

impl Default for PoseArgs {
    fn default() -> Self {
        Self {
            plane: 90.0,
            elevation: 90.0,
            rotation: 0.0,
            elbow: 0.0,
            forearm: 0.0,
            torso: 0.0,
            subject: "male-mean".into(),
            alpha_c: "decision".into(),
            asset: None,
            json: false,
            svg: None,
        }
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        #[cfg(feature = "gui")]
        None => shoulderlab::app::run_native().map_err(anyhow::Error::msg),
        #[cfg(not(feature = "gui"))]
        None => {
            eprintln!(
                "ShoulderLab default scenario: mean male, forward reach (azimuth 0°, elevation 35°, 85 % of reach), \
                 25 % load, ϑ = 1.0 (built without the `gui` feature: the summary only; run \
                 `shoulderlab --help` for more)"
            );
            run_trial(&RunArgs {
                trial: TrialArgs::default_scenario(),
                out: None,
                dump_system: None,
            })
        }
        Some(Command::Pose(a)) => pose(&a),
        Some(Command::Reach(a)) => reach(&a),
        Some(Command::Torques(a)) => torques(&a),
        Some(Command::Run(a)) => run_trial(&a),
        Some(Command::Study(a)) => study(&a),
        Some(Command::Summary) => run_trial(&RunArgs {
            trial: TrialArgs::default_scenario(),
            out: None,
            dump_system: None,
        }),
        #[cfg(feature = "gui")]
        Some(Command::Render(a)) => cli::render::render(&a),
        Some(Command::FitEffort { ratings }) => {
            let table = shoulderlab::effort::read_ratings_csv(&ratings)?;
            print!("{}", shoulderlab::effort::fit_effort(&table));
            Ok(())
        }
        Some(Command::Evaluate { emg, trials }) => evaluate(&emg, &trials),
        Some(Command::DeriveAsset {
            reference,
            out,
            force,
        }) => {
            let dir = match reference.or_else(default_reference_dir) {
                Some(d) => d,
                None => {
                    bail!("no reference data: pass --reference DIR (the shared/reference folder)")
                }
            };
            let asset = derive_asset(&dir)?;
            asset.validate("derived asset")?;
            if out.exists() && !force {
                bail!("{} exists; pass --force to overwrite it", out.display());
            }
            write_atomic(&out, asset.to_toml_string().as_bytes())?;
            eprintln!("wrote {} from {}", out.display(), dir.display());
            Ok(())
        }
    }
}

fn pose(a: &PoseArgs) -> Result<()> {
    let asset = match &a.asset {
        Some(p) => ModelAsset::from_file(p)?,
        None => ModelAsset::default_asset()?,
    };
    let subject = Subject::preset(&a.subject).with_context(|| {
        format!(
            "unknown subject {:?}; presets: {}",
            a.subject,
            Subject::PRESETS.join(", ")
        )
    })?;
    subject.validate()?;
    let alpha_c = match a.alpha_c.as_str() {
        "decision" => AlphaCForm::Decision,
        "literal" => AlphaCForm::Literal,
        other => bail!("--alpha-c {other:?}: use decision or literal"),
    };
    let posture = Posture::from_degrees(
        a.plane,
        a.elevation,
        a.rotation,
        a.elbow,
        a.forearm,
        a.torso,
    )?;
    let scale = subject.scale_factor(&asset);
    let mut model = Model::new(asset, scale);
    model.rhythm = Box::new(DickersonRhythm { alpha_c });
    let frame = model.frame(&posture);
    let report = PoseReport::new(&model, &frame);
    let mut stdout = std::io::stdout().lock();
    if a.json {
        serde_json::to_writer_pretty(&mut stdout, &report)?;
        writeln!(stdout)?;
    } else {
        write!(stdout, "{}", report.to_text())?;
    }
    if let Some(path) = &a.svg {
        let title = format!(
            "ShoulderLab — {} — plane {}°, elevation {}°, rotation {}°, elbow {}°",
            subject.name, a.plane, a.elevation, a.rotation, a.elbow
        );
        write_atomic(
            path,
            shoulderlab::svg::draw(&model, &frame, &title).as_bytes(),
        )?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

fn subject_preset(name: &str) -> Result<Subject> {
    let s = Subject::preset(name).with_context(|| {
        format!(
            "unknown subject {name:?}; presets: {}",
            Subject::PRESETS.join(", ")
        )
    })?;
    s.validate()?;
    Ok(s)
}

/// A hand load as given on the command line: kilograms or percent of strength.
#[derive(Clone, Copy, Debug, PartialEq)]
enum LoadArg {
    Kg(f64),
    Percent(f64),
}

fn parse_load(s: &str) -> Result<LoadArg> {
    let t = s.trim();
    let (num, pct) = if let Some(n) = t.strip_suffix('%') {
        (n, true)
    } else {
        (t.strip_suffix("kg").unwrap_or(t), false)
    };
    let v: f64 = num.trim().parse().with_context(|| {
        format!("--load {s:?}: give kilograms (2.4kg) or percent of strength (25%)")
    })?;
    if !v.is_finite() || v < 0.0 {
        bail!("--load {s:?}: must be a non-negative number");
    }
    Ok(if pct {
        LoadArg::Percent(v)
    } else {
        LoadArg::Kg(v)
    })
}

fn reach(a: &ReachArgs) -> Result<()> {
    use shoulderlab::motion::reach::{synthesize_reach, ReachTiming, Target};
    use shoulderlab::motion::{trc::write_trc, MarkerData};
    let subject = subject_preset(&a.subject)?;
    let load = parse_load(&a.load)?;
    if a.out.exists() && !a.force {
        bail!("{} exists; pass --force to overwrite it", a.out.display());
    }
    let asset = ModelAsset::default_asset()?;
    let scale = subject.scale_factor(&asset);
    let model = Model::new(asset, scale);
    let target = Target {
        azimuth_deg: a.azimuth,
        elevation_deg: a.elevation,
        distance_pct: a.distance,
    };
    let trial = synthesize_reach(&model, &target, &ReachTiming::default())?;
    write_trc(&MarkerData::from(&trial.motion), &a.out)?;
    let p = trial.target_point;
    println!(
        "subject {}  target A {}° E {}° D {} %  d_max {:.3} m  target ({:+.3}, {:+.3}, {:+.3}) m  torso lean {:.1}°",
        subject.name,
        a.azimuth,
        a.elevation,
        a.distance,
        trial.d_max_m,
        p.x,
        p.y,
        p.z,
        trial.torso_lean.to_degrees()
    );
    let load_text = match load {
        LoadArg::Kg(kg) => format!("{kg} kg"),
        LoadArg::Percent(p) => format!("{p} % of strength"),
    };
    println!(
        "{} frames at {} Hz, hand load {load_text} (used by `torques` and `run`); wrote {}",
        trial.motion.len(),
        trial.motion.sample_rate_hz,
        a.out.display()
    );
    Ok(())
}

fn torques(a: &TorquesArgs) -> Result<()> {
    use shoulderlab::dynamics::{inverse_dynamics, load_from_strength_percent, DynamicsOptions};
    use shoulderlab::motion::joint_centres::{add_hhc, HhcSource};
    use shoulderlab::motion::{load_motion_file, LandmarkMap};
    let subject = subject_preset(&a.subject)?;
    let load = parse_load(&a.load)?;
    if let Some(out) = &a.csv {
        if same_file(out, &a.file) {
            bail!(
                "--csv {} is the input file; choose another output",
                out.display()
            );
        }
        if out.exists() && !a.force {
            bail!("{} exists; pass --force to overwrite it", out.display());
        }
    }
    let map = match &a.landmarks {
        Some(p) => LandmarkMap::from_config_file(p)?,
        None => LandmarkMap::default(),
    };
    let mut loaded = load_motion_file(&a.file, &map, a.max_gap)?;
    let asset = ModelAsset::default_asset()?;
    let scale = subject.scale_factor(&asset);
    let model = Model::new(asset, scale);
    let hhc = add_hhc(&mut loaded.motion, &model)?;
    let options = DynamicsOptions::default();
    let load_kg = match load {
        LoadArg::Kg(kg) => kg,
        LoadArg::Percent(p) => {
            let first = inverse_dynamics(&loaded.motion, &subject, 0.0, &options)?;
            load_from_strength_percent(&subject, &first.bsp, &first.lengths, p)?.load_kg
        }
    };
    let id = inverse_dynamics(&loaded.motion, &subject, load_kg, &options)?;
    println!(
        "{}: {} frames at {} Hz",
        a.file.display(),
        id.len(),
        loaded.motion.sample_rate_hz
    );
    if let Some(n) = &loaded.unit_note {
        println!("  {n}");
    }
    if !loaded.gaps.is_empty() {
        println!("  filled gaps: {}", loaded.gaps);
    }
    if let HhcSource::Estimated {
        frame_from,
        lab_vertical,
    } = &hhc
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
    println!(
        "  subject {} (τS {:.1} N·m), hand load {:.3} kg{}",
        subject.name,
        subject.strength_nm,
        load_kg,
        match load {
            LoadArg::Percent(p) => format!(" ({p} % of strength)"),
            LoadArg::Kg(_) => String::new(),
        }
    );
    let (d, s) = (&id.dynamic_summary, &id.static_summary);
    println!("  resultant shoulder torque      dynamic      static");
    println!(
        "    maximum [N·m]             {:>9.3}   {:>9.3}",
        d.max_nm, s.max_nm
    );
    println!(
        "    mean [N·m]                {:>9.3}   {:>9.3}",
        d.mean_nm, s.mean_nm
    );
    println!(
        "    integrated [N·m·s]        {:>9.3}   {:>9.3}",
        d.integrated_nms, s.integrated_nms
    );
    println!(
        "    maximum / τS              {:>9.4}   {:>9.4}",
        d.max_fraction, s.max_fraction
    );
    println!(
        "    mean / τS                 {:>9.4}   {:>9.4}",
        d.mean_fraction, s.mean_fraction
    );
    println!(
        "    integrated / τS [s]       {:>9.4}   {:>9.4}",
        d.integrated_fraction_s, s.integrated_fraction_s
    );
    if !id.straight_elbow_frames.is_empty() {
        println!(
            "  {} frames with a nearly straight elbow (flexion axis held)",
            id.straight_elbow_frames.len()
        );
    }
    if let Some(out) = &a.csv {
        use std::fmt::Write as _;
        let mut text = String::from(
            "time_s,shoulder_fx_n,shoulder_fy_n,shoulder_fz_n,shoulder_mx_nm,shoulder_my_nm,shoulder_mz_nm,\
             shoulder_torque_nm,static_shoulder_torque_nm,elbow_flexion_torque_nm,static_elbow_flexion_torque_nm,\
             elbow_fx_n,elbow_fy_n,elbow_fz_n,wrist_fx_n,wrist_fy_n,wrist_fz_n\n",
        );
        for (i, t) in id.times_s.iter().enumerate() {
            let (dl, sl) = (&id.dynamic_loads[i], &id.static_loads[i]);
            let (f, m) = (dl.shoulder.force_lab, dl.shoulder.moment_lab);
            let (ef, wf) = (dl.elbow.force_lab, dl.wrist.force_lab);
            let _ = writeln!(
                text,
                "{t},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                f.x,
                f.y,
                f.z,
                m.x,
                m.y,
                m.z,
                dl.shoulder_torque_nm,
                sl.shoulder_torque_nm,
                dl.elbow_flexion_torque_nm,
                sl.elbow_flexion_torque_nm,
                ef.x,
                ef.y,
                ef.z,
                wf.x,
                wf.y,
                wf.z
            );
        }
        write_atomic(out, text.as_bytes())?;
        println!("  wrote {}", out.display());
    }
    Ok(())
}

fn pipeline_load(l: LoadArg) -> shoulderlab::pipeline::Load {
    match l {
        LoadArg::Kg(kg) => shoulderlab::pipeline::Load::Kg(kg),
        LoadArg::Percent(p) => shoulderlab::pipeline::Load::PercentOfStrength(p),
    }
}

fn run_trial(a: &RunArgs) -> Result<()> {
    use shoulderlab::pipeline::Pipeline;
    let (trial, subject) = a.trial.trial()?;
    let mut p = Pipeline::new(trial)?;
    p.solve_options.solver = solver_kind(&a.trial.edits.solver)?;
    let started = std::time::Instant::now();
    let eval = p.evaluate()?;
    let elapsed = started.elapsed();
    let s = &eval.summary;
    if let Some(out) = &a.out {
        write_run_outputs(a, out, &mut p, &eval, &subject)?;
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
        "shoulder torque / τS: max {:.3}, mean {:.3} (dynamic); max {:.3}, mean {:.3} (static)",
        s.dynamic.max_fraction,
        s.dynamic.mean_fraction,
        s.static_.max_fraction,
        s.static_.mean_fraction
    );
    let mut order: Vec<usize> = (0..38).collect();
    order.sort_by(|x, y| s.hold_nmfp[*y].total_cmp(&s.hold_nmfp[*x]));
    println!("hold-window nMFP, highest first:");
    for &i in order.iter().take(8) {
        println!(
            "  {:>2} {:<34} {:5.1} %",
            i + 1,
            shoulderlab::model::asset::ELEMENT_NAMES[i],
            100.0 * s.hold_nmfp[i]
        );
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

fn write_run_outputs(
    a: &RunArgs,
    out: &Path,
    p: &mut shoulderlab::pipeline::Pipeline,
    eval: &shoulderlab::pipeline::Evaluation,
    subject: &Subject,
) -> Result<()> {
    let s = &eval.summary;
    std::fs::create_dir_all(out).with_context(|| format!("cannot create {}", out.display()))?;
    if let Some(f) = &a.trial.file {
        if same_file(out, f) {
            bail!("--out is the input file");
        }
    }
    write_atomic(
        &out.join("frames.csv"),
        shoulderlab::study::frames_csv(eval).as_bytes(),
    )?;
    if let Some(k) = a.dump_system {
        let Some(sys) = p.system(k.wrapping_sub(1))? else {
            bail!(
                "--dump-system {k}: the trial has frames 1–{}",
                eval.frames.len()
            );
        };
        let name = format!("system_frame{k}.csv");
        write_atomic(
            &out.join(&name),
            shoulderlab::solve::equilibrium::system_csv(&sys).as_bytes(),
        )?;
        println!("wrote {name} (22 rows × 60 unknowns, then the bounds)");
    }
    write_atomic(
        &out.join("forces.sto"),
        shoulderlab::study::forces_sto(eval, "muscle_forces").as_bytes(),
    )?;
    let json = serde_json::json!({
        "subject": subject,
        "load_kg": s.load_kg,
        "theta": a.trial.edits.theta,
        "frames": eval.frames.len(),
        "summary": s,
        "elements": (0..38).map(|i| serde_json::json!({
            "number": i + 1,
            "name": shoulderlab::model::asset::ELEMENT_NAMES[i],
            "fmax_n": eval.fmax_n[i],
            "peak_nmfp": s.peak_nmfp[i],
            "hold_nmfp": s.hold_nmfp[i],
        })).collect::<Vec<_>>(),
    });
    write_atomic(
        &out.join("summary.json"),
        serde_json::to_string_pretty(&json)?.as_bytes(),
    )?;
    let mut csv = String::from("element,name,fmax_n,peak_nmfp,hold_nmfp\n");
    for i in 0..38 {
        csv.push_str(&format!(
            "{},{},{},{},{}\n",
            i + 1,
            shoulderlab::model::asset::ELEMENT_NAMES[i],
            eval.fmax_n[i],
            s.peak_nmfp[i],
            s.hold_nmfp[i]
        ));
    }
    write_atomic(&out.join("summary.csv"), csv.as_bytes())?;
    println!(
        "wrote frames.csv, summary.json, summary.csv, forces.sto in {}",
        out.display()
    );
    Ok(())
}

fn study(a: &StudyArgs) -> Result<()> {
    use shoulderlab::motion::reach::{dissertation_targets, DISSERTATION_LOADS_PCT};
    use shoulderlab::study::{dissertation_study, study_header};
    if a.grid != "dissertation" {
        bail!("--grid {:?}: only `dissertation` is available", a.grid);
    }
    if a.out.exists() && !a.force {
        bail!("{} exists; pass --force to overwrite it", a.out.display());
    }
    let subjects: Vec<Subject> = a
        .subjects
        .iter()
        .map(|n| subject_preset(n))
        .collect::<Result<_>>()?;
    let solver = solver_kind(&a.solver)?;
    let targets = dissertation_targets();
    let total = subjects.len() * targets.len() * DISSERTATION_LOADS_PCT.len() * a.theta.len();
    let bar = indicatif::ProgressBar::new(total as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} trials, {elapsed} elapsed, ETA {eta} {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut out = study_header().join(",");
    out.push('\n');
    let started = std::time::Instant::now();
    for row in dissertation_study(&subjects, &a.theta, solver, &|| bar.inc(1))? {
        out.push_str(&row.join(","));
        out.push('\n');
    }
    bar.finish_and_clear();
    write_atomic(&a.out, out.as_bytes())?;
    println!(
        "{total} trials in {:.1} s; wrote {}",
        started.elapsed().as_secs_f64(),
        a.out.display()
    );
    Ok(())
}

fn evaluate(emg: &Path, trials: &Path) -> Result<()> {
    use shoulderlab::analysis::evaluate::{evaluate_emg_file, ModelTrial};
    use shoulderlab::motion::reach::Target;
    use shoulderlab::pipeline::{Pipeline, Trial};
    let text = std::fs::read_to_string(trials)
        .with_context(|| format!("cannot read {}", trials.display()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
    let header: Vec<&str> = lines
        .next()
        .map(|(_, l)| l.split(',').map(str::trim).collect())
        .unwrap_or_default();
    let expect = [
        "trial",
        "subject",
        "azimuth",
        "elevation",
        "distance",
        "load",
    ];
    if header != expect {
        bail!(
            "{}: header must be `{}`",
            trials.display(),
            expect.join(",")
        );
    }
    let mut model_trials = Vec::new();
    for (ln, line) in lines {
        let c: Vec<&str> = line.split(',').map(str::trim).collect();
        if c.len() != 6 {
            bail!(
                "{} line {}: expected 6 fields, found {}",
                trials.display(),
                ln + 1,
                c.len()
            );
        }
        let num = |k: usize| -> Result<f64> {
            c[k].parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| {
                    format!(
                        "{} line {}, column `{}`: {:?} is not a number",
                        trials.display(),
                        ln + 1,
                        expect[k],
                        c[k]
                    )
                })
        };
        let subject = subject_preset(c[1])?;
        let trial = Trial::reach(
            subject,
            Target {
                azimuth_deg: num(2)?,
                elevation_deg: num(3)?,
                distance_pct: num(4)?,
            },
            pipeline_load(parse_load(c[5])?),
        );
        let eval = Pipeline::new(trial)?.evaluate()?;
        model_trials.push(ModelTrial {
            id: c[0].to_string(),
            times_s: eval.times_s.clone(),
            shoulder_torque_nm: eval
                .dynamics
                .dynamic_loads
                .iter()
                .map(|l| l.shoulder_torque_nm)
                .collect(),
            nmfp: eval
                .frames
                .iter()
                .map(|f| {
                    let mut a = [0.0; 38];
                    a.copy_from_slice(&f.nmfp);
                    a
                })
                .collect(),
        });
    }
    print!("{}", evaluate_emg_file(emg, &model_trials)?);
    Ok(())
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), std::fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Write to a temporary file beside `path`, then rename: never a half-written output.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    shoulderlab::textfile::write_atomic(path, bytes)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(())
}
