//! Offscreen rendering on the machine's adapter (llvmpipe without a GPU): one 1280×720 frame of
//! the default scenario's hold, scene building and readback included.
//!
//! `cargo bench --bench render`

use criterion::{criterion_group, criterion_main, Criterion};
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::render::Offscreen;
use shoulderlab::scene::{self, BoneMeshes, SceneOptions, SceneSource};

fn bench(c: &mut Criterion) {
    let subject = Subject::preset("male-mean").expect("preset");
    let trial = Trial::reach(
        subject,
        Target {
            azimuth_deg: 0.0,
            elevation_deg: 35.0,
            distance_pct: 85.0,
        },
        Load::PercentOfStrength(25.0),
    );
    let mut p = Pipeline::new(trial).expect("trial");
    let e = p.evaluate().expect("evaluate");
    let bones = BoneMeshes::of_style(p.model(), shoulderlab::scene::BoneStyle::Anatomical).0;
    let src = SceneSource {
        model: p.model(),
        evaluation: &e,
        bones: &bones,
        stability_multiplier: 1.0,
        first_frame: 0,
    };
    let mut gpu = match Offscreen::new() {
        Ok(g) => g,
        Err(err) => {
            eprintln!("skipping the render benchmark: {err}");
            return;
        }
    };
    eprintln!("adapter: {}", gpu.gpu.describe());
    let options = SceneOptions::default();
    let mut g = c.benchmark_group("render");
    g.sample_size(20);
    g.bench_function("scene_build_hold_frame", |b| {
        b.iter(|| scene::build(&src, 87, &options).expect("scene"))
    });
    g.bench_function("offscreen_1280x720_with_readback", |b| {
        b.iter(|| {
            let s = scene::build(&src, 87, &options).expect("scene");
            gpu.render(&s, 1280, 720).expect("render")
        })
    });
    // The same frame at a sixteenth of the pixels: what is left is the per-frame CPU work
    // (scene, vertex baking and upload) and the per-triangle cost, not the per-pixel cost.
    g.bench_function("offscreen_320x180_with_readback", |b| {
        b.iter(|| {
            let s = scene::build(&src, 87, &options).expect("scene");
            gpu.render(&s, 320, 180).expect("render")
        })
    });
    // The CPU side of a frame alone: every item baked into world-space vertices and uploaded.
    let mut renderer = shoulderlab::render::Renderer::new(
        &gpu.gpu.device,
        shoulderlab::render::OFFSCREEN_FORMAT,
        1,
    );
    let s = scene::build(&src, 87, &options).expect("scene");
    g.bench_function("renderer_prepare_hold_frame", |b| {
        b.iter(|| renderer.prepare(&gpu.gpu.device, &gpu.gpu.queue, &s, 16.0 / 9.0))
    });
    // The procedural fallback bones, and 4× MSAA (the app's setting), for comparison.
    let procedural = BoneMeshes::procedural(p.model());
    let src_p = SceneSource {
        bones: &procedural,
        ..src
    };
    g.bench_function("offscreen_1280x720_with_readback_procedural", |b| {
        b.iter(|| {
            let s = scene::build(&src_p, 87, &options).expect("scene");
            gpu.render(&s, 1280, 720).expect("render")
        })
    });
    if let Ok(mut msaa) = Offscreen::with_msaa(4) {
        g.bench_function("offscreen_1280x720_with_readback_msaa4", |b| {
            b.iter(|| {
                let s = scene::build(&src, 87, &options).expect("scene");
                msaa.render(&s, 1280, 720).expect("render")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
