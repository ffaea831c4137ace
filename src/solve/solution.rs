//! The solver-neutral result and settings of a solve (docs/model.md §5.5), shared by every solver.
//!
//! In: nothing. Out: [`SolveOptions`] (which solver, tolerances, polishing, diagnosis), the
//! [`Solution`] of one frame with its [`SolveStatus`], [`SolverKind`] and, for an infeasible
//! frame, the equality rows that cannot be met ([`Infeasibility`]).

use nalgebra::DVector;

/// The outcome of one solve (Clarabel's statuses are mapped onto these by the adapter).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum SolveStatus {
    /// Converged to the requested tolerances.
    Solved,
    /// Converged to Clarabel's reduced tolerances only (gap ~5e-5, feasibility ~1e-4).
    AlmostSolved,
    /// No `x` satisfies the equalities within the bounds (certified by Clarabel or by the
    /// phase-1 diagnosis); see [`Solution::infeasibility`].
    Infeasible,
    /// Clarabel reported the objective unbounded below (cannot happen for these objectives,
    /// which are ≥ 0; kept so that no status is lost).
    Unbounded,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// Clarabel stopped on a numerical error or for lack of progress.
    NumericalError,
}

impl SolveStatus {
    /// True for [`SolveStatus::Solved`] and [`SolveStatus::AlmostSolved`].
    pub fn is_solved(self) -> bool {
        matches!(self, SolveStatus::Solved | SolveStatus::AlmostSolved)
    }
}

/// Which solver runs a [`ForceProblem`](crate::solve::ForceProblem).
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "kebab-case")]
pub enum SolverKind {
    /// The Clarabel interior-point adapter (`conic.rs`): the reference.
    #[default]
    Clarabel,
    /// The specialised, warm-starting interior-point method of `fast/`
    /// ([`crate::solve::FastSolver`]), about 30× faster on the shoulder system, with the
    /// phase-1 diagnosis and Clarabel as its fallback.
    Fast,
}

impl SolverKind {
    /// A short name for messages and reports (`clarabel`, `fast`).
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Clarabel => "clarabel",
            SolverKind::Fast => "fast",
        }
    }
}

/// A frame that Clarabel reports solved but whose clamped `x` misses the rows by more than this
/// (relative residual, [`ForceProblem::residual`](crate::solve::ForceProblem::residual)) is
/// treated as not solved and diagnosed.
pub const MAX_SOLVED_RESIDUAL: f64 = 1e-6;

/// Solver settings. The defaults suit the 22 × 60 shoulder system.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveOptions {
    /// Which solver [`crate::solve::solve_with`] runs (default: Clarabel, the reference; the
    /// pipeline uses [`SolverKind::Fast`]).
    pub solver: SolverKind,
    /// Iteration limit (Clarabel's; the fast solver also stops at
    /// [`crate::solve::FAST_MAX_ITER`]).
    pub max_iter: u32,
    /// Gap (absolute and relative) and feasibility tolerance of the scaled problem.
    pub tol: f64,
    /// Refine a solved `x` by active-set Newton steps ([`crate::solve`] module docs,
    /// "polishing"); brings the cubic optimum from ~1e-5 to ~1e-12 relative accuracy.
    pub polish: bool,
    /// Run the phase-1 diagnosis when the solve does not succeed.
    pub diagnose_infeasibility: bool,
    /// A row fails when its phase-1 residual exceeds this fraction of the row's size
    /// (`max(|b_k|, max_j |a_kj| · force_scale)`).
    pub infeasibility_tol: f64,
}

impl SolveOptions {
    /// The defaults with [`SolverKind::Fast`].
    pub fn fast() -> Self {
        Self {
            solver: SolverKind::Fast,
            ..Self::default()
        }
    }
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            solver: SolverKind::Clarabel,
            max_iter: 200,
            tol: 1e-9,
            polish: true,
            diagnose_infeasibility: true,
            infeasibility_tol: 1e-6,
        }
    }
}

/// One frame's solution.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The unknowns, length `n`, clamped into their bounds. When the solve did not succeed, the
    /// least-residual `x` of the phase-1 diagnosis (feasible but not optimal unless the status
    /// is [`SolveStatus::Infeasible`]), or Clarabel's last iterate when there is no diagnosis.
    pub x: DVector<f64>,
    /// The objective at `x` (see
    /// [`ForceProblem::objective_value`](crate::solve::ForceProblem::objective_value)).
    pub objective: f64,
    /// What happened.
    pub status: SolveStatus,
    /// Whether `x` is the polished point (the active-set Newton refinement of Clarabel's or
    /// the fast solver's answer was kept); else the interior-point answer, clamped.
    pub polished: bool,
    /// Interior-point iterations of the main solve (Clarabel's or the fast solver's).
    pub iterations: u32,
    /// `‖a x − b‖∞` [units of b].
    pub residual_inf_norm: f64,
    /// The residual relative to the size of the terms (see
    /// [`ForceProblem::residual`](crate::solve::ForceProblem::residual)).
    pub relative_residual: f64,
    /// The equality rows that cannot be met, when the diagnosis found any.
    pub infeasibility: Option<Infeasibility>,
    /// The solver whose answer this is ([`SolverKind::Clarabel`] also when the fast solver fell
    /// back to it).
    pub solver: SolverKind,
}

/// The equality rows of an infeasible problem that cannot be met.
#[derive(Clone, Debug, PartialEq)]
pub struct Infeasibility {
    /// `(row index, residual (a x − b)_k [units of b])` of the least-residual `x`, for every row
    /// whose residual exceeds its tolerance; ordered by row.
    pub rows: Vec<(usize, f64)>,
    /// The phase-1 optimum Σ_k r_k |(a x − b)_k| in scaled units (dimensionless, relative to
    /// the force scale).
    pub scaled_l1_residual: f64,
    /// The relative tolerance the rows were judged by ([`SolveOptions::infeasibility_tol`]).
    pub tolerance: f64,
}
