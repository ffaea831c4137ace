//! The fast, warm-started solver (`solve::FastSolver`) against the Clarabel reference (issue 8):
//! random shoulder-shaped problems, small problems against the dense reference solver,
//! infeasible problems, warm against cold, and the acceptance test on every frame of the
//! 78-reach study grid for both mean subjects and ϑ ∈ {1.0, 0.7, 0.4}.

#[path = "support/solve_problems.rs"]
mod support;

use rayon::prelude::*;
use shoulderlab::equilibrium::STAB;
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{dissertation_targets, DISSERTATION_LOADS_PCT};
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::{
    check_kkt, check_kkt_at, solve, solve_reference, solve_with, FastSolver, SolveOptions,
    SolveStatus, SolverKind,
};
use support::{shoulder_shaped, small_problem};

fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

#[test]
fn shoulder_shaped_problems_match_clarabel() {
    let mut solver = FastSolver::new();
    for seed in 0..16 {
        let problem = shoulder_shaped(seed);
        let c = solve(&problem).expect("valid");
        let f = solver
            .solve(&problem, &SolveOptions::fast())
            .expect("valid");
        assert_eq!(c.status, SolveStatus::Solved, "seed {seed}");
        assert_eq!(
            (f.status, f.solver),
            (SolveStatus::Solved, SolverKind::Fast)
        );
        assert!(
            rel_diff(f.objective, c.objective) < 1e-8,
            "seed {seed}: fast {} vs clarabel {}",
            f.objective,
            c.objective
        );
        for j in 0..STAB {
            assert!(
                (f.x[j] - c.x[j]).abs() < 1e-6,
                "seed {seed} unknown {j}: fast {} vs clarabel {}",
                f.x[j],
                c.x[j]
            );
        }
        for j in 38..41 {
            assert_eq!(f.x[j], 0.0, "ligament {j} must stay exactly 0");
        }
        assert!(f.relative_residual < 1e-9, "seed {seed}");
        let kkt = check_kkt(&problem, &f, 1e-6).expect("valid");
        assert!(kkt.passed, "seed {seed}: {kkt:?}");
    }
}

#[test]
fn small_problems_match_the_reference_solver() {
    for power in [2, 3] {
        for seed in 0..24 {
            let (problem, _) = small_problem(seed, power);
            let f = solve_with(&problem, &SolveOptions::fast()).expect("valid");
            assert_eq!(f.status, SolveStatus::Solved, "seed {seed} power {power}");
            let x_ref = solve_reference(&problem).expect("reference converges");
            let obj_ref = problem.objective_value(&x_ref);
            assert!(
                rel_diff(f.objective, obj_ref) < 1e-6,
                "seed {seed} power {power}: fast {} vs reference {obj_ref}",
                f.objective
            );
            let kkt = check_kkt(&problem, &f, 1e-6).expect("valid");
            assert!(kkt.passed, "seed {seed} power {power}: {kkt:?}");
        }
    }
}

/// Raising the load beyond what the bounds allow makes a shoulder-shaped problem infeasible:
/// both solvers say so and name the same rows (the fast solver runs the same diagnosis).
#[test]
fn infeasible_shoulder_shaped_problems_are_found_with_the_same_rows() {
    for seed in 0..6 {
        let mut problem = shoulder_shaped(100 + seed);
        for k in 0..7 {
            problem.b[k] *= 40.0;
        }
        let c = solve(&problem).expect("valid");
        let f = FastSolver::new()
            .solve(&problem, &SolveOptions::fast())
            .expect("valid");
        assert_eq!(c.status, SolveStatus::Infeasible, "seed {seed}");
        assert_eq!(f.status, SolveStatus::Infeasible, "seed {seed}");
        let (ci, fi) = (
            c.infeasibility.expect("rows"),
            f.infeasibility.expect("rows"),
        );
        assert!(!fi.rows.is_empty());
        assert_eq!(ci.rows, fi.rows, "seed {seed}");
        assert_eq!(c.x, f.x, "seed {seed}: the same phase-1 point");
    }
}

/// Warm starts through a trial give the cold answers, frame by frame.
#[test]
fn warm_start_through_a_trial_gives_the_cold_answers() {
    let target = dissertation_targets()[7];
    let mut p = Pipeline::new(Trial::reach(
        Subject::female_mean(),
        target,
        Load::PercentOfStrength(25.0),
    ))
    .expect("pipeline");
    let n = p.frames().expect("evaluates").len();
    let opts = SolveOptions::fast();
    let mut warm = FastSolver::new();
    let mut warm_starts = 0;
    for i in 0..n {
        let problem = p.system(i).expect("system").expect("frame");
        let w = warm.solve(&problem, &opts).expect("valid");
        warm_starts += usize::from(warm.last_started_warm());
        let c = FastSolver::new().solve(&problem, &opts).expect("valid");
        assert_eq!(w.status, c.status, "frame {i}");
        if !c.status.is_solved() {
            continue;
        }
        assert!(rel_diff(w.objective, c.objective) < 1e-9, "frame {i}");
        for j in 0..STAB {
            assert!((w.x[j] - c.x[j]).abs() < 1e-5, "frame {i} unknown {j}");
        }
    }
    assert!(warm_starts > n / 2, "{warm_starts} of {n} frames warm");
}

/// What one trial of the grid contributes to the acceptance statistics.
#[derive(Default)]
struct Tally {
    frames: usize,
    clarabel_infeasible: usize,
    fast_infeasible: usize,
    clarabel_other: usize,
    fast_fallbacks: usize,
    reference_not_optimal: usize,
    max_objective_rel: f64,
    max_force_diff: f64,
    failures: Vec<String>,
}

impl Tally {
    fn add(&mut self, o: Tally) {
        self.frames += o.frames;
        self.clarabel_infeasible += o.clarabel_infeasible;
        self.fast_infeasible += o.fast_infeasible;
        self.clarabel_other += o.clarabel_other;
        self.fast_fallbacks += o.fast_fallbacks;
        self.reference_not_optimal += o.reference_not_optimal;
        self.max_objective_rel = self.max_objective_rel.max(o.max_objective_rel);
        self.max_force_diff = self.max_force_diff.max(o.max_force_diff);
        self.failures.extend(o.failures);
    }
}

/// Acceptance (issue 8): on every frame of the 78 reaches (26 targets × 3 loads) for both mean
/// subjects and ϑ ∈ {1.0, 0.7, 0.4} — 81 900 frames — the pipeline's fast solver (warm-started
/// in chunks) against a cold Clarabel solve of the same system: objective within 1e-6
/// relative, every force within 1e-3 N, and every frame Clarabel finds infeasible found
/// infeasible, with the same rows.
///
/// "Forces" are unknowns 0–51: muscles, ligaments, joint contacts and scapulothoracic contacts.
/// The eight stability coefficients are not unique (eight generators of a cone in three
/// dimensions: any c ≥ 0 with Σ c_j S_j = J_gh is optimal), so they are compared through the
/// force they make, Σ c_j S_j = −G, which the GH contact components and the equality rows
/// already pin down (the relative residual is checked too).
#[test]
fn fast_solver_matches_clarabel_on_every_frame_of_the_study_grid() {
    let subjects = [Subject::male_mean(), Subject::female_mean()];
    let jobs: Vec<_> = subjects
        .iter()
        .flat_map(|s| dissertation_targets().into_iter().map(move |t| (s, t)))
        .collect();
    let clarabel = SolveOptions::default();
    let tallies: Vec<Tally> = jobs
        .par_iter()
        .map(|(subject, target)| {
            let mut tally = Tally::default();
            let mut p = Pipeline::new(Trial::reach(
                (*subject).clone(),
                *target,
                Load::PercentOfStrength(0.0),
            ))
            .expect("pipeline");
            p.parallel = false; // the jobs are the parallel units
            for pct in DISSERTATION_LOADS_PCT {
                p.set_load(Load::PercentOfStrength(pct));
                for theta in [1.0, 0.7, 0.4] {
                    let mut params = p.trial().params.clone();
                    params.stability_multiplier = theta;
                    p.set_params(params).expect("valid");
                    let frames = p.frames().expect("evaluates").to_vec();
                    let what = |i: usize| {
                        format!("{} {:?} {pct}% ϑ {theta} frame {i}", subject.name, target)
                    };
                    for (i, f) in frames.iter().enumerate() {
                        tally.frames += 1;
                        let problem = p.system(i).expect("system").expect("frame");
                        let c = solve_with(&problem, &clarabel).expect("valid");
                        if f.status == SolveStatus::Infeasible {
                            tally.fast_infeasible += 1;
                        }
                        match c.status {
                            SolveStatus::Infeasible => {
                                tally.clarabel_infeasible += 1;
                                if f.status != SolveStatus::Infeasible {
                                    tally.failures.push(format!(
                                        "{}: Clarabel infeasible, fast {:?}",
                                        what(i),
                                        f.status
                                    ));
                                    continue;
                                }
                                let rows: Vec<&str> = c
                                    .infeasibility
                                    .iter()
                                    .flat_map(|inf| inf.rows.iter())
                                    .map(|(r, _)| shoulderlab::equilibrium::ROW_NAMES[*r])
                                    .collect();
                                let fast_rows: Vec<&str> =
                                    f.infeasible_rows.iter().map(|(r, _)| *r).collect();
                                if rows != fast_rows {
                                    tally.failures.push(format!(
                                        "{}: rows {rows:?} vs fast {fast_rows:?}",
                                        what(i)
                                    ));
                                }
                                continue;
                            }
                            s if !s.is_solved() => {
                                // Not solved, not infeasible: nothing to compare with.
                                tally.clarabel_other += 1;
                                continue;
                            }
                            _ => {}
                        }
                        if !f.status.is_solved() {
                            tally.failures.push(format!(
                                "{}: Clarabel solved, fast {:?}",
                                what(i),
                                f.status
                            ));
                            continue;
                        }
                        let x = nalgebra::DVector::from_column_slice(&f.x);
                        let objective = problem.objective_value(&x);
                        let r = rel_diff(objective, c.objective);
                        // The force that differs most (unknowns 0–51, see the doc comment).
                        let (jmax, d) = (0..STAB)
                            .map(|j| (j, (f.x[j] - c.x[j]).abs()))
                            .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
                        if r > 1e-6 || d > 1e-3 {
                            // Only where Clarabel's answer is no verified optimum (an unpolished
                            // "almost solved" iterate) is the fast answer judged on its own:
                            // it must pass the KKT check at 1e-9 and match the objective.
                            let reference_ok =
                                check_kkt(&problem, &c, 1e-6).is_ok_and(|k| k.passed);
                            let fast_ok = check_kkt_at(&problem, &x, 1e-9).is_ok_and(|k| k.passed);
                            if !reference_ok && fast_ok && r <= 1e-6 {
                                tally.reference_not_optimal += 1;
                                continue;
                            }
                            tally.failures.push(format!(
                                "{}: objective {objective} vs Clarabel {} (rel {r:.1e}); \
                                 unknown {jmax} = {} N vs Clarabel {} N",
                                what(i),
                                c.objective,
                                f.x[jmax],
                                c.x[jmax]
                            ));
                        }
                        tally.max_objective_rel = tally.max_objective_rel.max(r);
                        tally.max_force_diff = tally.max_force_diff.max(d);
                        if f.relative_residual > 1e-9 {
                            tally.failures.push(format!(
                                "{}: relative residual {}",
                                what(i),
                                f.relative_residual
                            ));
                        }
                    }
                    tally.fast_fallbacks += frames
                        .iter()
                        .filter(|f| f.solver == SolverKind::Clarabel)
                        .count();
                }
            }
            tally
        })
        .collect();
    let mut total = Tally::default();
    for t in tallies {
        total.add(t);
    }
    eprintln!(
        "{} frames: max objective rel diff {:.2e}, max force diff {:.2e} N; infeasible: \
         Clarabel {}, fast {}; Clarabel otherwise unsolved: {}; fast fell back to Clarabel: {}; \
         Clarabel's answer not a verified optimum (fast checked alone): {}",
        total.frames,
        total.max_objective_rel,
        total.max_force_diff,
        total.clarabel_infeasible,
        total.fast_infeasible,
        total.clarabel_other,
        total.fast_fallbacks,
        total.reference_not_optimal
    );
    assert_eq!(total.frames, 2 * 78 * 3 * 175);
    assert!(
        total.failures.is_empty(),
        "{} failures:\n{}",
        total.failures.len(),
        total.failures.join("\n")
    );
}

/// Regression (found by the grid comparison): Clarabel reported a nearly infeasible frame
/// (female mean, azimuth 120°, elevation 70°, 85 % reach, 50 % load, ϑ = 0.7, frame 146 of the
/// reach synthesis before issue 14) solved after 81 iterations with an iterate that, clamped
/// into its bounds, missed the rows by 74 % (relative residual). The adapter now diagnoses such
/// an answer. The new reach synthesis solves that frame, so the test now pins an infeasible
/// hold frame of the new grid (azimuth 90°, elevation 35°, 85 %, frame 101): both solvers must
/// diagnose it with the same rows (whether Clarabel's raw answer there also had a large
/// residual was not re-checked). The row that cannot be met was 5 (arm torque y) until D59
/// (2026-12-24) turned that hold's humerus from 85° to 71° of external rotation; it was 4 (arm
/// torque x) until D66 (2026-12-25) wrapped the rotator cuff about the humeral shaft, which
/// made that frame solvable. The frame pinned since is azimuth 120°, elevation 35°, 85 %,
/// frame 60 (the reach), where both solvers find rows 2 and 20 (arm force y, GH stability y)
/// unmet (Clarabel's unpolished answer misses the rows by an infinity norm of 29.5).
#[test]
fn clarabel_solved_with_a_large_residual_is_diagnosed_infeasible() {
    let target = shoulderlab::motion::reach::Target {
        azimuth_deg: 120.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let mut p = Pipeline::new(Trial::reach(
        Subject::female_mean(),
        target,
        Load::PercentOfStrength(50.0),
    ))
    .expect("pipeline");
    let mut params = p.trial().params.clone();
    params.stability_multiplier = 0.7;
    p.set_params(params).expect("valid");
    let problem = p.system(60).expect("system").expect("frame");
    let c = solve(&problem).expect("valid");
    assert_eq!(c.status, SolveStatus::Infeasible, "{c:?}");
    let f = FastSolver::new()
        .solve(&problem, &SolveOptions::fast())
        .expect("valid");
    assert_eq!(f.status, SolveStatus::Infeasible);
    let rows = |s: &shoulderlab::solve::Solution| {
        s.infeasibility
            .as_ref()
            .map(|i| i.rows.iter().map(|r| r.0).collect::<Vec<_>>())
    };
    assert_eq!(rows(&c), Some(vec![2, 20]));
    assert_eq!(rows(&f), rows(&c));
    let names = [2, 20].map(|r| shoulderlab::equilibrium::ROW_NAMES[r]);
    assert_eq!(names, ["arm force y", "GH stability y"]);
}
