//! Benchmark: the reach envelope (docs/model.md §8.1) of the mean male with no load and no hand
//! force at ϑ = 1 over the default grid (azimuth −45…135° by 15°, elevation −30…90° by 15°,
//! distance 40…100 % by 10 %: 819 static holds, the posture of each by reach synthesis) — what
//! `shoulderlab envelope --out map.csv` computes — on rayon's default thread pool (set
//! `RAYON_NUM_THREADS=2` for the two-core figure of issue 17; goal < 10 s).
//!
//! Also (issue 34, goal ≤ 100 ms on 2 cores) the same envelope recomputed after a change of
//! load with an `EnvelopeCache` kept between the computations.
//!
//! Run: `RAYON_NUM_THREADS=2 cargo bench --no-default-features --bench envelope`.

use criterion::{criterion_group, criterion_main, Criterion};

use shoulderlab::envelope::{compute_envelope, EnvelopeCache, EnvelopeGrid, EnvelopeProgress};
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::scenario::{Load, Scenario};

fn bench(c: &mut Criterion) {
    let s = Scenario {
        load: Load::Kg(0.0),
        ..Scenario::default()
    };
    let template = s.trial().expect("trial");
    let asset = ModelAsset::default_asset().expect("asset");
    let grid = EnvelopeGrid::default();
    let mut g = c.benchmark_group("envelope");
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
    g.bench_function("default_grid_819_holds_recomputed_after_load_change", |b| {
        let mut cache = EnvelopeCache::new();
        let mut kg = 0.0;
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
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
