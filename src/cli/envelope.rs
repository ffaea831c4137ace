//! `shoulderlab envelope`: the reach envelope (docs/model.md §8.1) — the static hold at every
//! point of a target grid for one subject, load, hand force and ϑ — written as a table
//! (`shoulderlab::export::envelope`), with a summary of the chosen measure.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use std::sync::atomic::{AtomicBool, Ordering};

use shoulderlab::envelope::{
    Envelope, EnvelopeCache, EnvelopeGrid, EnvelopeProgress, GridAxis, Measure, PointStatus,
};
use shoulderlab::export::write::is_stdout;
use shoulderlab::export::{envelope_csv, Writer};
use shoulderlab::model::asset::{ModelAsset, ELEMENT_NAMES};
use shoulderlab::pipeline::PopulationSpec;
use shoulderlab::scenario::Scenario;

use super::args::{check_plausible, ScenarioArgs};

#[derive(Args, Clone)]
pub struct EnvelopeArgs {
    /// The subject, the load held at every point, the hand force and the model settings (the
    /// holds are static whatever --loads says; a scenario file's target, motion file and
    /// posture are not used).
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Target azimuths START:STOP:STEP [deg], positive to the right.
    #[arg(long, default_value = "-45:135:15", allow_hyphen_values = true)]
    pub azimuth: String,
    /// Target elevations START:STOP:STEP [deg] above the horizontal.
    #[arg(long, default_value = "-30:90:15", allow_hyphen_values = true)]
    pub elevation: String,
    /// Target distances START:STOP:STEP [% of maximum reach].
    #[arg(long, default_value = "40:100:10")]
    pub distance: String,
    /// The measure the printed summary is about: effort-eq7, effort-eq8, max-nmfp, gh-contact,
    /// stability-margin, capable (percent capable, the lower of women and men; the table has
    /// them all, percent capable only with this or --capable).
    #[arg(long, default_value = "effort-eq7")]
    pub measure: String,
    /// Also give each point's percent capable (docs/model.md §8.2: the share of sampled women
    /// and of sampled men who can hold the point's posture with this load and hand force;
    /// columns capable_female_pct, capable_male_pct). Implied by --measure capable. It solves
    /// every subject's hold at every point (2 × --population holds per point).
    #[arg(long)]
    pub capable: bool,
    /// Subjects per sex percent capable counts (sampled jointly from NHANES stature and mass,
    /// docs/model.md §2.1.1).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub population: u32,
    /// Seed of the population sample.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Output CSV, one row per grid point (`-`: standard output, the summary then on standard
    /// error).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing output.
    #[arg(long)]
    pub force: bool,
}

/// The grid from the three `START:STOP:STEP` axes, validated.
pub fn grid_from(azimuth: &str, elevation: &str, distance: &str) -> Result<EnvelopeGrid> {
    let grid = EnvelopeGrid {
        azimuth: GridAxis::parse("azimuth", azimuth)?,
        elevation: GridAxis::parse("elevation", elevation)?,
        distance: GridAxis::parse("distance", distance)?,
    };
    grid.validate()?;
    Ok(grid)
}

/// The envelope of `s`'s subject, load, hand force and model settings over `grid`, with a
/// progress bar on standard error; with each point's percent capable over `capable`'s
/// population when given.
pub fn compute(
    s: &Scenario,
    grid: &EnvelopeGrid,
    capable: Option<PopulationSpec>,
) -> Result<Envelope> {
    // The holds are static whatever --static-loads says (docs/model.md §8.1).
    let template = s.trial()?;
    let asset = ModelAsset::default_asset()?;
    let bar = indicatif::ProgressBar::new(grid.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} points, ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let progress = EnvelopeProgress::new();
    let finished = AtomicBool::new(false);
    let env = std::thread::scope(|scope| {
        let (p, finished, bar) = (progress.clone(), &finished, &bar);
        scope.spawn(move || {
            while !finished.load(Ordering::Relaxed) {
                bar.set_position(p.done() as u64);
                std::thread::sleep(std::time::Duration::from_millis(100));
            }
        });
        // A fresh cache: every point is its hold solved on its own.
        let mut cache = EnvelopeCache::new();
        cache.set_capable(capable);
        let r = cache.compute(&template, &asset, grid, &s.solve_options(), &progress);
        finished.store(true, Ordering::Relaxed);
        r
    });
    bar.finish_and_clear();
    Ok(env?)
}

pub fn envelope(a: &EnvelopeArgs) -> Result<super::Status> {
    let writer = Writer::new(a.force);
    writer.check(&a.out)?;
    let grid = grid_from(&a.azimuth, &a.elevation, &a.distance)?;
    let measure = Measure::parse(&a.measure)?;
    let s = a.scenario.scenario()?;
    check_plausible(s.load, s.hand_force, None, a.scenario.allow_implausible)?;
    let total = grid.len();
    let started = std::time::Instant::now();
    let capable = (a.capable || measure.needs_population()).then(|| PopulationSpec {
        n: a.population as usize,
        seed: a.seed,
        ..PopulationSpec::default()
    });
    let env = compute(&s, &grid, capable)?;
    writer.write(&a.out, envelope_csv(&env).as_bytes())?;
    let console = super::Console::new(is_stdout(&a.out));
    let (solved, unsolved, unreachable) = env.counts();
    super::say!(
        console,
        "{total} points ({} azimuths × {} elevations × {} distances) in {:.1} s: {solved} solved, {unsolved} not solved, {unreachable} out of reach; wrote {}",
        grid.dims()[0],
        grid.dims()[1],
        grid.dims()[2],
        started.elapsed().as_secs_f64(),
        a.out.display()
    )?;
    let best_worst = |worst: bool| {
        env.points
            .iter()
            .filter(|p| p.status != PointStatus::Unreachable)
            .filter_map(|p| Some((p, p.value(measure)?)))
            .max_by(|x, y| {
                let o = x.1.total_cmp(&y.1);
                if worst == measure.larger_is_worse() {
                    o
                } else {
                    o.reverse()
                }
            })
    };
    for (what, worst) in [("lowest load", false), ("highest load", true)] {
        if let Some((p, v)) = best_worst(worst) {
            let top = p
                .max_nmfp_element
                .and_then(|k| ELEMENT_NAMES.get(k - 1))
                .map_or_else(String::new, |n| format!(", most loaded: {n}"));
            super::say!(
                console,
                "{what}: {} = {} at azimuth {}°, elevation {}°, distance {} %{top}",
                measure.label(),
                shoulderlab::export::format::eng(v),
                p.target.azimuth_deg,
                p.target.elevation_deg,
                p.target.distance_pct
            )?;
        }
    }
    if unsolved > 0 {
        eprintln!(
            "warning: {unsolved} of {total} holds not solved (status not_solved; column reason has the rows that cannot be met)"
        );
    }
    Ok(super::Status::unsolved(unsolved))
}
