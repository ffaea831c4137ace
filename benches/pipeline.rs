//! Benchmarks of the muscle force stage on real frames (issues "Numeric core III" and 8, "Live
//! speed"), all on one core, for the default trial (mean male, forward reach: azimuth 0°,
//! elevation 35°, 85 % of reach, 25 % load):
//! - one hold frame solved by Clarabel and by the fast solver (cold; and two consecutive frames
//!   warm-started from each other);
//! - one whole frame in time order: geometry (rhythm, wrapping, moment arms), the geometric part
//!   of the equilibrium system, assembly and the warm-started fast solve (goal ≤ 0.5 ms);
//! - the whole trial from scratch (reach synthesis, geometry, inverse dynamics, systems, 175
//!   solves, summaries), to divide by 175 frames;
//! - the 175-frame re-solve after a ϑ change (goal ≤ 50 ms), through `Pipeline::frames` (what a
//!   live view needs) and through `Pipeline::evaluate` (which also copies the cached stages into
//!   an `Evaluation`), with both solvers.
//!
//! Run: `cargo bench --no-default-features --bench pipeline`; with `SHOULDERLAB_BENCH_CPU=1`
//! the figures are the process's CPU time (`support/cpu_time.rs`), which a shared machine's load
//! does not inflate.

use criterion::measurement::Measurement;
use criterion::Criterion;

#[path = "support/cpu_time.rs"]
mod cpu_time;
use std::hint::black_box;

use shoulderlab::equilibrium::{assemble_from, empty_problem, geometry_system, ExternalLoads};
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::{solve, FastSolver, SolveOptions, SolverKind};

fn default_trial() -> Trial {
    let target = Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    Trial::reach(Subject::male_mean(), target, Load::PercentOfStrength(25.0))
}

fn bench<M: Measurement + 'static>(c: &mut Criterion<M>, group: &str) {
    let mut p = Pipeline::new(default_trial()).expect("pipeline");
    p.parallel = false;
    let eval = p.evaluate().expect("evaluates");
    let n = eval.frames.len();
    let i = 100; // mid-hold
    let problem = p.system(i).expect("system").expect("frame");
    let previous = p.system(i - 1).expect("system").expect("frame");
    let fast = SolveOptions::fast();

    let mut g = c.benchmark_group(group);
    g.sample_size(20);
    g.bench_function("clarabel_solve_hold_frame", |b| {
        b.iter(|| solve(black_box(&problem)))
    });
    g.bench_function("fast_solve_hold_frame_cold", |b| {
        let mut solver = FastSolver::new();
        b.iter(|| {
            solver.reset();
            solver.solve(black_box(&problem), &fast)
        })
    });
    g.bench_function("fast_solve_two_hold_frames_warm", |b| {
        // Frames 99 and 100 in turn, each warm-started from the other's solution as the
        // pipeline warm-starts from the previous frame: half the time is one warm solve.
        let mut solver = FastSolver::new();
        let _ = solver.solve(&previous, &fast);
        b.iter(|| {
            let _ = solver.solve(black_box(&problem), &fast);
            solver.solve(black_box(&previous), &fast)
        })
    });

    // One frame after another, in time order: what the pipeline does per frame once the motion
    // is known (the warm start comes from the frame before).
    let params = p.trial().params.clone();
    let loads: Vec<ExternalLoads> = eval
        .dynamics
        .dynamic_loads
        .iter()
        .map(|l| ExternalLoads {
            shoulder_force: l.shoulder.force_lab,
            shoulder_moment: l.shoulder.moment_lab,
            elbow_flexion_torque: l.elbow_flexion_torque_nm,
        })
        .collect();
    let postures = eval.postures.clone();
    g.bench_function("frame_geometry_system_assembly_fast_solve", |b| {
        let mut solver = FastSolver::new();
        let mut prob = empty_problem();
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % n;
            if k == 0 {
                solver.reset();
            }
            let model = p.model();
            let frame = model.frame(black_box(&postures[k]));
            let system = geometry_system(model, &frame);
            assemble_from(model, &system, &loads[k], &params, &mut prob);
            solver.solve(&prob, &fast)
        })
    });
    g.bench_function("frame_geometry_assembly_clarabel_solve", |b| {
        let mut prob = empty_problem();
        let mut k = 0;
        b.iter(|| {
            k = (k + 1) % n;
            let model = p.model();
            let frame = model.frame(black_box(&postures[k]));
            let system = geometry_system(model, &frame);
            assemble_from(model, &system, &loads[k], &params, &mut prob);
            solve(&prob)
        })
    });
    g.sample_size(10);
    g.bench_function("trial_175_frames_from_scratch_one_core", |b| {
        b.iter(|| {
            let mut q = Pipeline::new(default_trial()).expect("pipeline");
            q.parallel = false;
            q.evaluate().expect("evaluates").summary.max_residual
        })
    });
    for (name, solver) in [
        ("fast", SolverKind::Fast),
        ("clarabel", SolverKind::Clarabel),
    ] {
        let mut q = Pipeline::new(default_trial()).expect("pipeline");
        q.parallel = false;
        q.solve_options.solver = solver;
        q.evaluate().expect("evaluates");
        let mut theta = 1.0;
        let mut flip = move |q: &mut Pipeline| {
            theta = if theta == 1.0 { 0.7 } else { 1.0 };
            let mut params = q.trial().params.clone();
            params.stability_multiplier = theta;
            q.set_params(params).expect("valid");
        };
        g.bench_function(
            format!("resolve_175_frames_after_theta_change_one_core_{name}"),
            |b| {
                b.iter(|| {
                    flip(&mut q);
                    q.frames().expect("solves").len()
                })
            },
        );
        if solver == SolverKind::Fast {
            g.bench_function(
                "resolve_175_frames_after_theta_change_one_core_fast_evaluate",
                |b| {
                    b.iter(|| {
                        flip(&mut q);
                        q.evaluate().expect("evaluates").summary.max_residual
                    })
                },
            );
        }
    }
    g.finish();
}

fn main() {
    cpu_time::main_with(bench, bench, "muscle_forces");
}
