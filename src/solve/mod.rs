//! Muscle force prediction as a generic convex program (MODEL.md §5; dissertation §3.2.3).
//!
//! In: a [`ForceProblem`]: an `m × n` equality system `a x = b` (for the shoulder, the 22 × 60
//! equilibrium system of MODEL.md §5.2: 38 muscle forces, 3 ligaments, 9 joint contact
//! components, 2 scapulothoracic contacts, 8 stability coefficients), bounds (§5.3) and an
//! [`Objective`] (§5.5: Σ (f_i/PCSA_i)³, Σ (f_i/PCSA_i)² or Σ f_i²).
//! Out: a [`Solution`] per frame, with a [`SolveStatus`] and, for an infeasible frame, the
//! equality rows that cannot be met ([`Infeasibility`]) — never a silent zero.
//!
//! This layer knows nothing of muscles: the caller maps rows and unknowns to names.
//!
//! - [`solve`] / [`solve_with`]: one problem with the solver that [`SolveOptions::solver`]
//!   names ([`SolverKind`]): the Clarabel interior-point adapter (the default and the reference:
//!   power cones for the cubic objective, a quadratic `P` for the squared ones, scaling,
//!   polishing and phase-1 diagnosis), or the specialised solver below, started cold.
//! - [`FastSolver`]: an interior-point method written for this structure (null-space
//!   elimination of the free contact forces, a 13 × 13 Schur complement, Mehrotra's
//!   predictor–corrector, active-set polishing), warm-started from the previous frame, with the
//!   same phase-1 diagnosis and Clarabel as its fallback; about 30× faster per frame. The
//!   pipeline uses it by default (`tests/fast_solver.rs` compares it with Clarabel on every frame
//!   of the study grid).
//! - [`check_kkt`]: an independent KKT verifier, cheap enough for every frame.
//! - [`solve_reference`]: a dense barrier method for small instances, to cross-check Clarabel.
//!
//! ```
//! use nalgebra::{DMatrix, DVector};
//! use shoulderlab::solve::{solve, check_kkt, ForceProblem, Objective, SolveStatus};
//!
//! // Two muscles (PCSA 4 and 9 cm², moment arms 0.02 and 0.03 m) balance 10 N·m.
//! let problem = ForceProblem {
//!     a: DMatrix::from_row_slice(1, 2, &[0.02, 0.03]),
//!     b: DVector::from_vec(vec![10.0]),
//!     lower: vec![0.0, 0.0],
//!     upper: vec![88.0 * 4.0, 88.0 * 9.0],
//!     objective: Objective::CubicStress { weights: vec![(0, 1.0 / 4.0), (1, 1.0 / 9.0)] },
//! };
//! let solution = solve(&problem)?;
//! assert_eq!(solution.status, SolveStatus::Solved);
//! assert!(solution.relative_residual < 1e-9);
//! assert!(check_kkt(&problem, &solution, 1e-6)?.passed);
//! # Ok::<(), shoulderlab::solve::SolveError>(())
//! ```

mod conic;
mod diagnose;
pub mod equilibrium;
mod fast;
mod kkt;
mod polish;
mod problem;
mod reference;

pub use conic::{
    solve, solve_with, Solution, SolveOptions, SolveStatus, SolverKind, MAX_SOLVED_RESIDUAL,
};
pub use diagnose::Infeasibility;
pub use fast::{
    FastSolver, FAST_DUAL_TOL, FAST_MAX_ITER, FAST_MU_TOL, POLISH_DUAL_TOL, POLISH_MU_TOL,
    POLISH_WARM_STEPS, WARM_MU, WARM_SLACK,
};
pub use kkt::{check_kkt, check_kkt_at, KktReport, ACTIVE_REL, BOUND_TOL};
pub use problem::{ForceProblem, Objective, SolveError};
pub use reference::{solve_reference, REFERENCE_MAX_N};
