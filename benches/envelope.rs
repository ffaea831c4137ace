//! Benchmark: the reach envelope (docs/model.md §8.1) of the mean male with no load and no hand
//! force at ϑ = 1 over the default grid (azimuth −45…135° by 15°, elevation −30…90° by 15°,
//! distance 40…100 % by 10 %: 819 static holds, the posture of each by reach synthesis) — what
//! `shoulderlab envelope --out map.csv` computes — on rayon's default thread pool (set
//! `RAYON_NUM_THREADS=2` for the two-core figure of issue 17; goal < 10 s).
//!
//! Also (issue 34, goal ≤ 100 ms on 2 cores) the same envelope recomputed after a change of
//! load with an `EnvelopeCache` kept between the computations.
//!
//! Also (issue 34, goal ≤ 50 ms) percent capable of one posture (the default target's hold)
//! for the default population, 200 women and 200 men, with their models kept
//! (`CapablePopulation`, as posture mode keeps it).
//!
//! Run: `RAYON_NUM_THREADS=2 cargo bench --no-default-features --bench envelope`; with
//! `SHOULDERLAB_BENCH_CPU=1` the figures are the process's CPU time (`support/cpu_time.rs`:
//! over 2 for the wall time on two idle cores).

use criterion::measurement::Measurement;
use criterion::Criterion;

#[path = "support/cpu_time.rs"]
mod cpu_time;

use shoulderlab::envelope::{compute_envelope, EnvelopeCache, EnvelopeGrid, EnvelopeProgress};
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::scenario::{Load, Scenario};

fn bench<M: Measurement + 'static>(c: &mut Criterion<M>, group: &str) {
    let s = Scenario {
        load: Load::Kg(0.0),
        ..Scenario::default()
    };
    let template = s.trial().expect("trial");
    let asset = ModelAsset::default_asset().expect("asset");
    let grid = EnvelopeGrid::default();
    let mut g = c.benchmark_group(group);
    g.sample_size(10);
    g.bench_function("default_grid_819_holds_male_mean_no_load", |b| {
        b.iter(|| {
            let env = compute_envelope(
                &template,
                &asset,
                &grid,
                &s.solve_options(),
                &EnvelopeProgress::new(),
            )
            .expect("envelope");
            assert_eq!(env.points.len(), 819);
            env.counts()
        })
    });
    // Issue 34: the same envelope recomputed after a change of load, with the holds' stages
    // kept (EnvelopeCache) and each hold warm-started from its previous solution.
    // The cache lives outside the routine (criterion calls it once per sample) and is filled
    // once before: every timed computation is a recompute.
    let mut cache = EnvelopeCache::new();
    cache
        .compute(
            &template,
            &asset,
            &grid,
            &s.solve_options(),
            &EnvelopeProgress::new(),
        )
        .expect("envelope");
    let mut kg = 0.0;
    g.bench_function("default_grid_819_holds_recomputed_after_load_change", |b| {
        b.iter(|| {
            kg = if kg == 0.0 { 1.0 } else { 0.0 };
            let mut t = template.clone();
            t.load = shoulderlab::pipeline::Load::Kg(kg);
            let env = cache
                .compute(
                    &t,
                    &asset,
                    &grid,
                    &s.solve_options(),
                    &EnvelopeProgress::new(),
                )
                .expect("envelope");
            assert_eq!(env.points.len(), 819);
            env.counts()
        })
    });
    // Issue 34 item 3: percent capable of the default target's hold, 200 subjects per sex.
    {
        use shoulderlab::motion::reach::hold_posture;
        use shoulderlab::pipeline::{CapablePopulation, Pipeline, PopulationSpec};
        let t = Scenario::default().trial().expect("trial");
        let p = Pipeline::with_asset(t.clone(), asset.clone()).expect("pipeline");
        let hold = hold_posture(p.model(), &Scenario::default().target).expect("reachable");
        let pop = CapablePopulation::new(&asset, &t, PopulationSpec::default());
        let options = Scenario::default().solve_options();
        g.bench_function("percent_capable_default_hold_200_per_sex", |b| {
            b.iter(|| {
                pop.percent_capable(&hold.posture, &t, &options)
                    .expect("capable")
            })
        });
    }
    g.finish();
}

fn main() {
    cpu_time::main_with(bench, bench, "envelope");
}
