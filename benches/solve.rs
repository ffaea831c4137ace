//! Benchmark: one frame's muscle force prediction on random 22 × 60 problems shaped like the
//! shoulder system of docs/model.md §5 (38 cubic-stress muscles with bounds [0, 88·PCSA], 3 fixed-zero
//! ligaments, 9 free contact components, 2 scapulothoracic + 8 stability unknowns ≥ 0).
//! Clarabel (with and without polishing) and the fast solver (cold: these problems are unrelated,
//! so there is nothing to warm-start from).
//! Run: `cargo bench --no-default-features --bench solve`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

#[path = "../tests/support/solve_problems.rs"]
mod support;

use shoulderlab::solve::{check_kkt, solve, solve_with, FastSolver, ForceProblem, SolveOptions};

fn problems() -> Vec<ForceProblem> {
    (0..16).map(support::shoulder_shaped).collect()
}

fn solve_frame(c: &mut Criterion) {
    let problems = problems();
    let mut k = 0;
    c.bench_function("solve_22x60_cubic", |b| {
        b.iter(|| {
            k = (k + 1) % problems.len();
            solve(black_box(&problems[k]))
        })
    });
    let no_polish = SolveOptions {
        polish: false,
        ..SolveOptions::default()
    };
    c.bench_function("solve_22x60_cubic_no_polish", |b| {
        b.iter(|| {
            k = (k + 1) % problems.len();
            solve_with(black_box(&problems[k]), &no_polish)
        })
    });
    let fast = SolveOptions::fast();
    let mut solver = FastSolver::new();
    c.bench_function("fast_solve_22x60_cubic_cold", |b| {
        b.iter(|| {
            k = (k + 1) % problems.len();
            solver.reset();
            solver.solve(black_box(&problems[k]), &fast)
        })
    });
    let solutions: Vec<_> = problems.iter().filter_map(|p| solve(p).ok()).collect();
    c.bench_function("check_kkt_22x60", |b| {
        b.iter(|| {
            k = (k + 1) % solutions.len();
            check_kkt(black_box(&problems[k]), &solutions[k], 1e-6)
        })
    });
}

criterion_group!(benches, solve_frame);
criterion_main!(benches);
