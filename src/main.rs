//! The `shoulderlab` command line: parses the arguments and dispatches to the subcommands in
//! `cli/` (one file each). Without a subcommand it opens the app on the default scenario (or,
//! built without the `gui` feature, prints that scenario's summary).

use std::process::ExitCode;

use anyhow::Result;
use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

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
    Pose(cli::pose::PoseArgs),
    /// Moment arms and muscle lengths against one joint angle (plane, elevation, axial rotation
    /// or elbow flexion swept, the others held), about the anatomical axes; a table or CSV.
    MomentArms(cli::moment_arms::MomentArmsArgs),
    /// Synthesize a seated reach to a target (minimum-jerk reach, hold, return at 25 Hz) and
    /// write it as a TRC motion file.
    Reach(cli::reach::ReachArgs),
    /// Inverse dynamics of a motion file (TRC, C3D or CSV): shoulder torque summary, dynamic and
    /// static side by side.
    Torques(cli::torques::TorquesArgs),
    /// Muscle forces of one trial (a motion file or a synthesized reach): per-frame CSV, summary
    /// JSON and CSV, OpenSim .sto of the element forces.
    Run(cli::run::RunArgs),
    /// Run every condition of a grid (targets × loads × subjects × ϑ) and write one row per trial.
    Study(cli::study::StudyArgs),
    /// The reach envelope: the static hold at every target of a grid over the reachable space
    /// (effort, largest nMFP, GH contact force, stability margin), one row per target.
    Envelope(cli::envelope::EnvelopeArgs),
    /// A scenario (the default, or --scenario FILE with flags over it) solved and summarised
    /// without the app window.
    Summary(cli::summary::SummaryArgs),
    /// Draw a trial offscreen (GPU, or a CPU adapter such as llvmpipe): one PNG at a time, a
    /// frame-exact image sequence, or a video through ffmpeg.
    #[cfg(feature = "gui")]
    Render(Box<cli::render::RenderArgs>),
    /// Fit the dissertation's effort models to a user's rated trials (CSV).
    FitEffort(cli::fit_effort::FitEffortArgs),
    /// The built-in model as tables (elements; the equilibrium system's unknowns and rows),
    /// as docs/model.md embeds them.
    Describe(cli::describe::DescribeArgs),
    /// Compare model trials with EMG (docs/model.md §7): on/off concordance and correlations.
    Evaluate(cli::evaluate::EvaluateArgs),
    /// Regression checks: solve every scenario file of a folder and compare it with its
    /// expected numbers and images (one line per case; exit 1 when a case fails).
    Check(cli::check::CheckArgs),
    /// Regenerate the model asset from ../shared/reference (or --reference DIR).
    #[cfg(feature = "derive")]
    DeriveAsset(cli::derive_asset::DeriveAssetArgs),
}

/// The exit statuses are documented in `cli/mod.rs` (and the README): 0 done, 1 finished with
/// frames not solved, 2 error, 141 standard output closed.
fn main() -> ExitCode {
    match run() {
        Ok(status) => ExitCode::from(status.code()),
        Err(e) if cli::is_broken_pipe(&e) => ExitCode::from(cli::EXIT_BROKEN_PIPE),
        Err(e) => {
            eprintln!("error: {}", cli::one_cause_each(&e));
            ExitCode::from(cli::EXIT_ERROR)
        }
    }
}

fn run() -> Result<cli::Status> {
    // The scenario flags' help shows the default scenario's values (cli::args).
    let matches = cli::args::with_scenario_defaults(Cli::command()).get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    match cli.command {
        #[cfg(feature = "gui")]
        None => {
            shoulderlab::app::run_native()?;
            Ok(cli::Status::Done)
        }
        #[cfg(not(feature = "gui"))]
        None => {
            eprintln!(
                "ShoulderLab default scenario: mean male, forward reach (azimuth 0°, elevation 35°, 85 % of reach), \
                 25 % load, ϑ = 1.0 (built without the `gui` feature: the summary only; run \
                 `shoulderlab --help` for more)"
            );
            cli::summary::summary(&Default::default())
        }
        Some(Command::Pose(a)) => cli::pose::pose(&a),
        Some(Command::MomentArms(a)) => cli::moment_arms::moment_arms(&a),
        Some(Command::Reach(a)) => cli::reach::reach(&a),
        Some(Command::Torques(a)) => cli::torques::torques(&a),
        Some(Command::Run(a)) => cli::run::run(&a),
        Some(Command::Study(a)) => cli::study::study(&a),
        Some(Command::Envelope(a)) => cli::envelope::envelope(&a),
        Some(Command::Summary(a)) => cli::summary::summary(&a),
        #[cfg(feature = "gui")]
        Some(Command::Render(a)) => cli::render::render(&a),
        Some(Command::FitEffort(a)) => cli::fit_effort::fit_effort(&a),
        Some(Command::Describe(a)) => cli::describe::describe(&a),
        Some(Command::Evaluate(a)) => cli::evaluate::evaluate_cmd(&a),
        Some(Command::Check(a)) => cli::check::check(&a),
        #[cfg(feature = "derive")]
        Some(Command::DeriveAsset(a)) => cli::derive_asset::derive(&a),
    }
}
