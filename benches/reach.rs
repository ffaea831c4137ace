//! Benchmark: synthesis of one reach trial (maximum reach, hold posture, home, 175 frames of
//! inverse kinematics, landmarks). Goal < 5 ms (issue 14). Run:
//! `cargo bench --no-default-features --bench reach`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::geometry::Model;
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{synthesize_reach, ReachTiming, Target};

fn synthesis(c: &mut Criterion) {
    let asset = ModelAsset::default_asset().expect("asset");
    let scale = Subject::male_mean().scale_factor(&asset);
    let model = Model::new(asset, scale);
    for (name, a, e, d) in [
        ("reach_synthesis_default", 45.0, 35.0, 85.0),
        ("reach_synthesis_behind_up", 120.0, 70.0, 60.0),
    ] {
        let t = Target {
            azimuth_deg: a,
            elevation_deg: e,
            distance_pct: d,
        };
        c.bench_function(name, |b| {
            b.iter(|| synthesize_reach(&model, black_box(&t), &ReachTiming::default()))
        });
    }
}

criterion_group!(benches, synthesis);
criterion_main!(benches);
