//! Benchmark: the 78-reach study of the dissertation (26 targets × 3 loads, MODEL.md §2.2) for
//! one subject (mean male) at ϑ = 1 — what `shoulderlab study --subjects male-mean` computes,
//! 13 650 frames — with rayon's default thread pool (set `RAYON_NUM_THREADS=2` for the two-core
//! figure of issue 8; goal ≤ 10 s). Each target's pipeline re-uses its motion and geometry for the
//! three loads, as the CLI does.
//!
//! Run: `RAYON_NUM_THREADS=2 cargo bench --no-default-features --bench study`.

use criterion::{criterion_group, criterion_main, Criterion};

use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{dissertation_targets, DISSERTATION_LOADS_PCT};
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::study::{study_row, Condition};

/// The study table's rows (as the CLI writes them), for one subject and ϑ.
fn study(subject: &Subject, theta: f64) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for target in dissertation_targets() {
        let first = Trial::reach(subject.clone(), target, Load::PercentOfStrength(0.0));
        let mut pipe = Pipeline::new(first).expect("pipeline");
        for pct in DISSERTATION_LOADS_PCT {
            pipe.set_load(Load::PercentOfStrength(pct));
            let mut params = pipe.trial().params.clone();
            params.stability_multiplier = theta;
            pipe.set_params(params).expect("valid");
            let eval = pipe.evaluate().expect("evaluates");
            let cond = Condition {
                subject: subject.name.clone(),
                target,
                load_pct: pct,
                theta,
            };
            rows.push(study_row(&cond, &eval));
        }
    }
    rows
}

fn bench(c: &mut Criterion) {
    let subject = Subject::male_mean();
    let mut g = c.benchmark_group("study");
    g.sample_size(10);
    g.bench_function("dissertation_78_reaches_male_mean_theta_1", |b| {
        b.iter(|| study(&subject, 1.0).len())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
