//! Infeasibility diagnosis (docs/model.md §5.5: "report it per frame with the reason (which
//! equilibrium rows cannot be met), never a silent zero").
//!
//! In: a problem the main solve could not solve, with its [`Scaling`]. Out: the equality rows
//! that no `x` within the bounds can meet, with their residuals ([`Infeasibility`]), and the
//! least-residual `x`. Phase 1 is the LP
//! `min Σ_k (p_k + q_k)` s.t. `r_k (a x − b)_k = p_k − q_k`, `p, q ≥ 0`, `lower ≤ x ≤ upper`
//! (rows scaled by `r_k` = 1 / their largest coefficient so that N and N·m rows weigh alike),
//! solved by Clarabel. The 1-norm concentrates the residual on few rows, which names them.

use clarabel::solver::{NonnegativeConeT, SolverStatus};
use nalgebra::DVector;

use super::conic::ConicBuilder;
use super::problem::{ForceProblem, Scaling, SolveError};
use super::solution::{Infeasibility, SolveOptions};

/// Solves phase 1. `None` when Clarabel could not solve the LP either (it always has a solution,
/// so this means numerical trouble); otherwise the diagnosis and the least-residual `x`,
/// clamped into the bounds.
pub(crate) fn diagnose(
    problem: &ForceProblem,
    scaling: &Scaling,
    options: &SolveOptions,
) -> Result<Option<(Infeasibility, DVector<f64>)>, SolveError> {
    let (m, n) = problem.a.shape();
    let fs = scaling.force_scale;
    // z = (y, p, q): y = x / force_scale, p, q ∈ R^m.
    let nz = n + 2 * m;
    let mut builder = ConicBuilder::new();
    builder.equalities_and_bounds(problem, scaling, &|k| vec![(n + k, -1.0), (n + m + k, 1.0)]);
    for k in 0..2 * m {
        builder.row(&[(n + k, -1.0)], 0.0);
    }
    if m > 0 {
        builder.cones.push(NonnegativeConeT(2 * m));
    }
    let mut q = vec![0.0; nz];
    for v in q.iter_mut().skip(n) {
        *v = 1.0;
    }
    let (z, status, _) = builder.solve(&vec![0.0; nz], &q, options)?;
    if !matches!(status, SolverStatus::Solved | SolverStatus::AlmostSolved) {
        return Ok(None);
    }
    let x = problem.clamp_to_bounds(&DVector::from_iterator(n, z.iter().take(n).map(|v| v * fs)));
    let r = &problem.a * &x - &problem.b;
    let mut rows = Vec::new();
    let mut l1 = 0.0;
    for k in 0..m {
        let size = problem.b[k]
            .abs()
            .max(problem.a.row(k).amax() * fs)
            .max(f64::MIN_POSITIVE);
        l1 += scaling.row_scale[k] * r[k].abs() / fs;
        if r[k].abs() > options.infeasibility_tol * size {
            rows.push((k, r[k]));
        }
    }
    Ok(Some((
        Infeasibility {
            rows,
            scaled_l1_residual: l1,
            tolerance: options.infeasibility_tol,
        },
        x,
    )))
}
