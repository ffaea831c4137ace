//! Force distribution as a generic convex program (docs/model.md §5.5; dissertation §3.2.3), and the
//! solvers that run it.
//!
//! In: a [`ForceProblem`]: an `m × n` equality system `a x = b`, bounds `lower ≤ x ≤ upper`
//! and a separable [`Objective`] (Σ (w_i x_i)³, Σ (w_i x_i)² or Σ x_i²).
//! Out: a [`Solution`] per problem, with a [`SolveStatus`] and, for an infeasible one, the
//! equality rows that cannot be met ([`Infeasibility`]) — never a silent zero.
//!
//! This layer knows nothing of muscles: it imports nothing of the model, and the caller maps
//! rows and unknowns to names (for the shoulder, [`crate::equilibrium`] assembles the 22 × 60
//! system and names its rows and unknowns).
//!
//! - [`solve`] / [`solve_with`]: one problem with the solver that [`SolveOptions::solver`]
//!   names ([`SolverKind`]): the Clarabel interior-point adapter (the default and the reference:
//!   power cones for the cubic objective, a quadratic `P` for the squared ones, scaling,
//!   polishing, then the phase-1 diagnosis when it does not solve), or [`FastSolver`], started
//!   cold.
//! - [`FastSolver`]: an interior-point method written for this structure (null-space
//!   elimination of the free unknowns, a small Schur complement, Mehrotra's
//!   predictor–corrector, active-set polishing), warm-started from the previous frame, with the
//!   phase-1 diagnosis and Clarabel as its fallback; about 30× faster per frame on the
//!   shoulder. The pipeline uses it by default (`tests/fast_solver.rs` compares it with
//!   Clarabel on every frame of the study grid).
//! - [`check_kkt`]: an independent KKT verifier, cheap enough for every frame.
//! - [`solve_reference`]: a dense barrier method for small instances, to cross-check Clarabel.
//!
//! Files (each uses only those listed before it): `problem.rs` (the problem, its validation
//! and scaling), `solution.rs` (the solver-neutral result and options), `polish.rs` (Newton
//! polishing of Clarabel's answer), `conic.rs` (the Clarabel adapter), `diagnose.rs` (the
//! phase-1 diagnosis, built on the adapter), `fast/` (the fast engine, which knows nothing of
//! Clarabel or the diagnosis), `kkt.rs`, `reference.rs`; this file holds the dispatch.
//!
//! # Dispatch and fallback
//! The Clarabel path: Clarabel (with polishing); when the frame is not solved and
//! [`SolveOptions::diagnose_infeasibility`], the phase-1 diagnosis: rows that cannot be met
//! make it [`SolveStatus::Infeasible`], and its least-residual `x` replaces the unconverged
//! iterate either way.
//!
//! The fast path: the fast engine; when it does not converge (iteration limit, stalled steps,
//! or a diverging dual that satisfies the Farkas conditions of an infeasible system), the
//! phase-1 diagnosis (the same call, so the same [`Infeasibility`] rows): rows that cannot be
//! met make the frame [`SolveStatus::Infeasible`]; otherwise the frame falls back to the
//! Clarabel path, whose answer is returned (with [`Solution::solver`] =
//! [`SolverKind::Clarabel`]). So every frame the Clarabel path finds infeasible is found
//! infeasible here too.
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
mod fast;
mod kkt;
mod polish;
mod problem;
mod reference;
mod solution;
#[cfg(test)]
mod tests;

use self::conic::solve_clarabel;
use self::diagnose::diagnose;
use self::problem::Scaling;

pub use self::fast::{
    FAST_DUAL_TOL, FAST_MAX_ITER, FAST_MU_TOL, POLISH_DUAL_TOL, POLISH_MU_TOL, POLISH_WARM_STEPS,
    WARM_MU, WARM_SLACK,
};
pub use self::kkt::{check_kkt, check_kkt_at, KktReport, ACTIVE_REL, BOUND_TOL};
pub use self::problem::{ForceProblem, Objective, SolveError};
pub use self::reference::{solve_reference, REFERENCE_MAX_N};
pub use self::solution::{
    Infeasibility, Solution, SolveOptions, SolveStatus, SolverKind, MAX_SOLVED_RESIDUAL,
};

/// [`solve_with`] with [`SolveOptions::default`].
pub fn solve(problem: &ForceProblem) -> Result<Solution, SolveError> {
    solve_with(problem, &SolveOptions::default())
}

/// Validates and solves one problem with `options.solver` (the fast solver starts cold here;
/// keep a [`FastSolver`] to warm-start a sequence). `Err` only for refused input; an infeasible
/// or unconverged frame is an `Ok` with its [`SolveStatus`], so that a trial can record it and
/// go on.
pub fn solve_with(problem: &ForceProblem, options: &SolveOptions) -> Result<Solution, SolveError> {
    match options.solver {
        SolverKind::Clarabel => {
            problem.validate()?;
            clarabel_path(problem, &Scaling::of(problem), options)
        }
        SolverKind::Fast => FastSolver::new().solve(problem, options),
    }
}

/// The Clarabel path of a validated problem (module docs): Clarabel, then the phase-1
/// diagnosis of a frame it did not solve.
fn clarabel_path(
    problem: &ForceProblem,
    scaling: &Scaling,
    options: &SolveOptions,
) -> Result<Solution, SolveError> {
    let mut solution = solve_clarabel(problem, scaling, options)?;
    if solution.status.is_solved() || !options.diagnose_infeasibility {
        return Ok(solution);
    }
    if let Some((infeasibility, x)) = diagnose(problem, scaling, options)? {
        if !infeasibility.rows.is_empty() {
            // The phase-1 LP is decisive: some row cannot be met.
            solution.status = SolveStatus::Infeasible;
        }
        if solution.status == SolveStatus::Infeasible {
            solution.infeasibility = Some(infeasibility);
        }
        // Infeasible or not, the phase-1 point meets the rows best within the bounds, which
        // beats an unconverged iterate.
        let (residual_inf_norm, relative_residual) = problem.residual(&x);
        solution.objective = problem.objective_value(&x);
        solution.residual_inf_norm = residual_inf_norm;
        solution.relative_residual = relative_residual;
        solution.x = x;
    }
    Ok(solution)
}

/// A converged solution of the fast solver, to seed a later solve ([`FastSolver::saved_start`]):
/// the unknowns and multipliers in the problem's units and the structure they belong to.
#[derive(Clone, Debug)]
pub struct SavedStart(fast::start::WarmStart);

/// A reusable, warm-starting solver: the fast interior-point engine (`fast/`) with the phase-1
/// diagnosis and the Clarabel path as its fallback (module docs, "Dispatch and fallback"). One
/// per sequence of frames; `Send`, so each worker thread can own one. All buffers live in it
/// and are sized on the first solve of a given shape; a solve allocates only its [`Solution`].
#[derive(Clone, Debug, Default)]
pub struct FastSolver {
    engine: fast::Engine,
}

impl FastSolver {
    /// An empty solver; buffers are sized on the first solve.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forget the warm start: the next solve starts cold.
    pub fn reset(&mut self) {
        self.engine.reset();
    }

    /// Whether the next solve of a problem with the same structure would start warm.
    pub fn has_warm_start(&self) -> bool {
        self.engine.has_warm_start()
    }

    /// Interior-point iterations of the last solve (0 when the active-set warm start sufficed).
    pub fn last_iterations(&self) -> u32 {
        self.engine.last_iterations()
    }

    /// Polishing (active-set Newton) steps of the last solve, warm start included.
    pub fn last_polish_steps(&self) -> u32 {
        self.engine.last_polish_steps()
    }

    /// Whether the last solve started from the previous solution.
    pub fn last_started_warm(&self) -> bool {
        self.engine.last_started_warm()
    }

    /// The last converged solution, kept to seed a later solve of the same problem shape
    /// (for a caller that solves many problems in turn and returns to each: the reach
    /// envelope's holds after a change of setting); None when the last solve did not converge.
    pub fn saved_start(&self) -> Option<SavedStart> {
        self.engine.saved_start().map(|w| SavedStart(w.clone()))
    }

    /// Seed the next solve with `start` (from [`FastSolver::saved_start`] of this or another
    /// solver): it is used when the next problem has the structure it was solved with (the
    /// same unknowns fixed, free and bounded), else the solve starts cold.
    pub fn set_start(&mut self, start: &SavedStart) {
        self.engine.set_start(&start.0);
    }

    /// Validates and solves one problem with the fast engine, warm-started from the previous
    /// solve when the structure matches, whatever `options.solver` says (module docs). `Err`
    /// only for refused input, as for [`solve_with`]; `options.max_iter` caps the iterations
    /// together with [`FAST_MAX_ITER`], `options.tol` is the feasibility tolerance of the
    /// scaled problem.
    pub fn solve(
        &mut self,
        problem: &ForceProblem,
        options: &SolveOptions,
    ) -> Result<Solution, SolveError> {
        problem.validate()?;
        if let Some(solution) = self.engine.solve(problem, options) {
            return Ok(solution);
        }
        self.fallback(problem, options)
    }

    /// Runs the solver that `options.solver` names: [`FastSolver::solve`] (warm-started) for
    /// [`SolverKind::Fast`], the Clarabel path of [`solve_with`] for [`SolverKind::Clarabel`].
    pub fn solve_selected(
        &mut self,
        problem: &ForceProblem,
        options: &SolveOptions,
    ) -> Result<Solution, SolveError> {
        match options.solver {
            SolverKind::Fast => self.solve(problem, options),
            SolverKind::Clarabel => solve_with(problem, options),
        }
    }

    /// The engine did not converge: phase-1 diagnosis, then the Clarabel path when the rows
    /// can all be met (module docs).
    fn fallback(
        &mut self,
        problem: &ForceProblem,
        options: &SolveOptions,
    ) -> Result<Solution, SolveError> {
        let scaling = Scaling::of(problem);
        if options.diagnose_infeasibility {
            if let Some((infeasibility, x)) = diagnose(problem, &scaling, options)? {
                if !infeasibility.rows.is_empty() {
                    let (residual_inf_norm, relative_residual) = problem.residual(&x);
                    return Ok(Solution {
                        objective: problem.objective_value(&x),
                        x,
                        status: SolveStatus::Infeasible,
                        polished: false,
                        iterations: self.engine.last_iterations(),
                        residual_inf_norm,
                        relative_residual,
                        infeasibility: Some(infeasibility),
                        solver: SolverKind::Fast,
                    });
                }
            }
        }
        clarabel_path(problem, &scaling, options)
    }
}
