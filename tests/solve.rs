//! The optimisation layer (docs/model.md §5): closed-form optimum, cross-check against the dense
//! reference solver, KKT, monotonicity over nested feasible sets, infeasibility diagnosis,
//! input validation and determinism.

#[path = "support/solve_problems.rs"]
mod support;

use nalgebra::{DMatrix, DVector};
use shoulderlab::solve::{
    check_kkt, check_kkt_at, solve, solve_reference, FastSolver, ForceProblem, Objective,
    SolveError, SolveOptions, SolveStatus, SolverKind,
};
use support::{shoulder_shaped, small_problem};

fn rel_diff(a: f64, b: f64) -> f64 {
    (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
}

/// Two muscles with PCSAs a1, a2 [cm²] and moment arms r1, r2 [m] balance a torque τ [N·m]:
/// minimise (f1/a1)³ + (f2/a2)³ s.t. r1 f1 + r2 f2 = τ, f ≥ 0.
///
/// Lagrange (no bound active when r_i, τ > 0): ∂/∂f_i [Σ (f_j/a_j)³ − λ(Σ r_j f_j − τ)] = 0
/// gives 3 f_i² / a_i³ = λ r_i, so f_i = (λ/3)^{1/2} a_i^{3/2} r_i^{1/2} = k a_i^{3/2} r_i^{1/2}.
/// The constraint gives k Σ_j (a_j r_j)^{3/2} = τ, so k = τ / Σ_j (a_j r_j)^{3/2}, and the
/// optimum is Θ = Σ k³ a_i^{9/2} r_i^{3/2} / a_i³ = k³ Σ (a_i r_i)^{3/2} = τ³ / (Σ (a_i r_i)^{3/2})².
/// Convexity on f ≥ 0 makes this stationary point the global minimum.
#[test]
fn two_muscle_cubic_matches_closed_form() {
    for &(a1, a2, r1, r2, tau) in &[
        (4.0, 9.0, 0.02, 0.05, 10.0),
        (1.0, 25.0, 0.04, 0.01, 3.0),
        (12.0, 12.0, 0.03, 0.03, 20.0),
        (2.5, 18.0, 0.015, 0.045, 0.5),
    ] {
        let problem = ForceProblem {
            a: DMatrix::from_row_slice(1, 2, &[r1, r2]),
            b: DVector::from_vec(vec![tau]),
            lower: vec![0.0, 0.0],
            upper: vec![88.0 * a1, 88.0 * a2],
            objective: Objective::CubicStress {
                weights: vec![(0, 1.0 / a1), (1, 1.0 / a2)],
            },
        };
        let sum: f64 = [(a1, r1), (a2, r2)]
            .iter()
            .map(|(a, r)| (a * r as &f64).powf(1.5))
            .sum();
        let k = tau / sum;
        let f1 = k * a1.powf(1.5) * r1.sqrt();
        let f2 = k * a2.powf(1.5) * r2.sqrt();
        let theta = tau.powi(3) / (sum * sum);
        // Clarabel (the reference) and the fast solver, each checked against the closed form.
        let clarabel = solve(&problem).expect("valid problem");
        let fast = FastSolver::new()
            .solve(&problem, &SolveOptions::fast())
            .expect("valid problem");
        for (s, kind) in [(clarabel, SolverKind::Clarabel), (fast, SolverKind::Fast)] {
            assert_eq!((s.status, s.solver), (SolveStatus::Solved, kind));
            assert!(
                rel_diff(s.x[0], f1) < 1e-8,
                "{kind:?} f1 {} vs {f1}",
                s.x[0]
            );
            assert!(
                rel_diff(s.x[1], f2) < 1e-8,
                "{kind:?} f2 {} vs {f2}",
                s.x[1]
            );
            assert!(
                rel_diff(s.objective, theta) < 1e-8,
                "{kind:?} Θ {} vs {theta}",
                s.objective
            );
            assert!(check_kkt(&problem, &s, 1e-8).expect("valid").passed);
        }
    }
}

#[test]
fn random_cubic_instances_match_reference_and_pass_kkt() {
    for seed in 0..24 {
        let (problem, _) = small_problem(seed, 3);
        let s = solve(&problem).expect("valid problem");
        assert_eq!(s.status, SolveStatus::Solved, "seed {seed}");
        assert!(
            s.relative_residual < 1e-9,
            "seed {seed}: {}",
            s.relative_residual
        );
        let x_ref = solve_reference(&problem).expect("reference converges");
        let obj_ref = problem.objective_value(&x_ref);
        assert!(
            rel_diff(s.objective, obj_ref) < 1e-6,
            "seed {seed}: clarabel {} vs reference {obj_ref}",
            s.objective
        );
        let kkt = check_kkt(&problem, &s, 1e-6).expect("valid");
        assert!(kkt.passed, "seed {seed}: {kkt:?}");
        let kkt_ref = check_kkt_at(&problem, &x_ref, 1e-6).expect("valid");
        assert!(kkt_ref.passed, "seed {seed} (reference): {kkt_ref:?}");
    }
}

#[test]
fn quadratic_objectives_solve_match_reference_and_pass_kkt() {
    for seed in 0..12 {
        let (stress, _) = small_problem(100 + seed, 2);
        let mut force = stress.clone();
        force.objective = Objective::SquaredForce {
            indices: stress.objective.terms().iter().map(|t| t.0).collect(),
        };
        for problem in [stress, force] {
            let s = solve(&problem).expect("valid problem");
            let name = problem.objective.name();
            assert_eq!(s.status, SolveStatus::Solved, "seed {seed} {name}");
            let x_ref = solve_reference(&problem).expect("reference converges");
            let obj_ref = problem.objective_value(&x_ref);
            assert!(
                rel_diff(s.objective, obj_ref) < 1e-6,
                "seed {seed} {name}: {} vs {obj_ref}",
                s.objective
            );
            let kkt = check_kkt(&problem, &s, 1e-6).expect("valid");
            assert!(kkt.passed, "seed {seed} {name}: {kkt:?}");
        }
    }
}

#[test]
fn shoulder_shaped_problems_solve_and_pass_kkt() {
    for seed in 0..8 {
        let problem = shoulder_shaped(seed);
        let s = solve(&problem).expect("valid problem");
        assert_eq!(s.status, SolveStatus::Solved, "seed {seed}");
        assert!(
            s.relative_residual < 1e-9,
            "seed {seed}: {}",
            s.relative_residual
        );
        for j in 38..41 {
            assert_eq!(s.x[j], 0.0, "ligament {j} must stay exactly 0");
        }
        let kkt = check_kkt(&problem, &s, 1e-6).expect("valid");
        assert!(kkt.passed, "seed {seed}: {kkt:?}");
    }
}

#[test]
fn kkt_check_rejects_a_feasible_but_suboptimal_point() {
    let (problem, x_star) = small_problem(7, 3);
    let kkt = check_kkt_at(&problem, &x_star, 1e-6).expect("valid");
    assert!(kkt.equality_relative_residual < 1e-12 && kkt.bounds_ok);
    assert!(!kkt.passed, "x* is feasible but not optimal: {kkt:?}");
}

#[test]
fn tightening_upper_bounds_never_lowers_the_optimum() {
    for seed in 0..6 {
        let (base, x_star) = small_problem(200 + seed, 3);
        let cap = base
            .upper
            .iter()
            .filter(|u| u.is_finite())
            .fold(0.0f64, |a, u| a.max(*u));
        let mut previous = f64::NEG_INFINITY;
        // Each box contains x* and the next one, so every set is feasible and nested. (The
        // limit shrink = 0, where x* is a vertex and the set has no interior, is left out: an
        // interior-point method may report a numerical error there.)
        for shrink in [1.0, 0.7, 0.4, 0.2, 0.1, 0.05, 0.02, 0.005] {
            let mut p = base.clone();
            for j in 0..p.n() {
                let u = if base.upper[j].is_finite() {
                    base.upper[j]
                } else {
                    cap
                };
                if base.lower[j].is_finite() {
                    p.upper[j] = x_star[j] + shrink * (u - x_star[j]);
                }
            }
            let s = solve(&p).expect("valid problem");
            assert_eq!(s.status, SolveStatus::Solved, "seed {seed} shrink {shrink}");
            assert!(
                s.objective >= previous * (1.0 - 1e-9),
                "seed {seed}: shrink {shrink} lowered Θ from {previous} to {}",
                s.objective
            );
            assert!(
                check_kkt(&p, &s, 1e-6).expect("valid").passed,
                "seed {seed} {shrink}"
            );
            previous = s.objective;
        }
    }
}

#[test]
fn infeasible_rows_are_named() {
    // Row 0 is met by muscles 0 and 1; row 1 asks muscle 2 (f ≥ 0) for a negative moment; row 2
    // asks muscle 3 for more than its bound 88·PCSA = 176 N (5 N·m at 0.02 m needs 250 N).
    let problem = ForceProblem {
        a: DMatrix::from_row_slice(
            3,
            4,
            &[
                0.02, 0.03, 0.0, 0.0, //
                0.0, 0.0, 0.04, 0.0, //
                0.0, 0.0, 0.0, 0.02,
            ],
        ),
        b: DVector::from_vec(vec![5.0, -2.0, 5.0]),
        lower: vec![0.0; 4],
        upper: vec![88.0 * 5.0, 88.0 * 8.0, 88.0 * 3.0, 88.0 * 2.0],
        objective: Objective::CubicStress {
            weights: vec![(0, 0.2), (1, 0.125), (2, 1.0 / 3.0), (3, 0.5)],
        },
    };
    let s = solve(&problem).expect("valid problem");
    assert_eq!(s.status, SolveStatus::Infeasible);
    let inf = s.infeasibility.expect("diagnosis attached");
    let rows: Vec<usize> = inf.rows.iter().map(|r| r.0).collect();
    assert_eq!(rows, vec![1, 2], "{inf:?}");
    // Least residuals: muscle 2 at 0 leaves −(−2) = +2 N·m; muscle 3 at 176 N leaves −1.48 N·m.
    assert!((inf.rows[0].1 - 2.0).abs() < 1e-6, "{inf:?}");
    assert!(
        (inf.rows[1].1 - (0.02 * 176.0 - 5.0)).abs() < 1e-6,
        "{inf:?}"
    );
    assert!(s.x.iter().all(|v| v.is_finite()));
    assert!(s.residual_inf_norm > 1.0);
}

#[test]
fn infeasible_shoulder_shaped_problem_names_its_row() {
    // Remove every muscle and contact from the elbow row: its load can no longer be carried.
    let mut problem = shoulder_shaped(3);
    problem.b[0] += 5.0;
    for j in 0..problem.n() {
        problem.a[(0, j)] = 0.0;
    }
    let s = solve(&problem).expect("valid problem");
    assert_eq!(s.status, SolveStatus::Infeasible);
    let inf = s.infeasibility.expect("diagnosis attached");
    assert_eq!(inf.rows.len(), 1, "{inf:?}");
    assert_eq!(inf.rows[0].0, 0);
}

fn base_problem() -> ForceProblem {
    ForceProblem {
        a: DMatrix::from_row_slice(1, 2, &[0.02, 0.03]),
        b: DVector::from_vec(vec![10.0]),
        lower: vec![0.0, 0.0],
        upper: vec![352.0, 792.0],
        objective: Objective::CubicStress {
            weights: vec![(0, 0.25), (1, 1.0 / 9.0)],
        },
    }
}

fn refused(problem: ForceProblem) -> String {
    match solve(&problem) {
        Err(e @ (SolveError::Shape { .. } | SolveError::InvalidValue { .. })) => e.to_string(),
        other => panic!("expected a refusal, got {other:?}"),
    }
}

#[test]
fn bad_inputs_are_refused_naming_the_field() {
    let mut p = base_problem();
    p.b = DVector::from_vec(vec![1.0, 2.0]);
    assert!(refused(p).contains("`b`"));

    let mut p = base_problem();
    p.lower = vec![0.0];
    assert!(refused(p).contains("`lower`"));

    let mut p = base_problem();
    p.upper = vec![1.0, 2.0, 3.0];
    assert!(refused(p).contains("`upper`"));

    let mut p = base_problem();
    p.a[(0, 1)] = f64::NAN;
    assert!(refused(p).contains("`a[0, 1]`"));

    let mut p = base_problem();
    p.b[0] = f64::INFINITY;
    assert!(refused(p).contains("`b[0]`"));

    let mut p = base_problem();
    p.upper[1] = f64::NAN;
    assert!(refused(p).contains("`upper[1]`"));

    let mut p = base_problem();
    p.lower[0] = 500.0;
    let msg = refused(p);
    assert!(
        msg.contains("`lower[0]`") && msg.contains("exceeds"),
        "{msg}"
    );

    let mut p = base_problem();
    p.objective = Objective::CubicStress {
        weights: vec![(0, 0.25), (5, 1.0)],
    };
    let msg = refused(p);
    assert!(
        msg.contains("`objective.weights[1]`") && msg.contains("out of range"),
        "{msg}"
    );

    let mut p = base_problem();
    p.objective = Objective::SquaredStress {
        weights: vec![(0, f64::NAN)],
    };
    assert!(refused(p).contains("`objective.weights[0]`"));

    let mut p = base_problem();
    p.objective = Objective::SquaredForce {
        indices: vec![1, 1],
    };
    let msg = refused(p);
    assert!(
        msg.contains("`objective.indices[1]`") && msg.contains("twice"),
        "{msg}"
    );

    let mut p = base_problem();
    p.lower[1] = -1.0;
    let msg = refused(p);
    assert!(msg.contains("`lower[1]`") && msg.contains("cubic"), "{msg}");

    let p = base_problem();
    let x = DVector::from_vec(vec![1.0]);
    assert!(matches!(
        check_kkt_at(&p, &x, 1e-6),
        Err(SolveError::Shape { field: "x", .. })
    ));
}

#[test]
fn solving_twice_gives_bit_identical_x() {
    for problem in [
        shoulder_shaped(11),
        small_problem(5, 3).0,
        small_problem(6, 2).0,
    ] {
        let first = solve(&problem).expect("valid problem");
        let second = solve(&problem).expect("valid problem");
        let bits = |s: &shoulderlab::solve::Solution| -> Vec<u64> {
            s.x.iter().map(|v| v.to_bits()).collect()
        };
        assert_eq!(bits(&first), bits(&second));
        assert_eq!(first.objective.to_bits(), second.objective.to_bits());
    }
}
