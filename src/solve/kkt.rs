//! An independent optimality check (no Clarabel): the Karush–Kuhn–Tucker conditions of a
//! [`ForceProblem`] at a given `x`, usable on every solved frame (STYLE.md: "KKT/bounds of every
//! solution").
//!
//! With the Lagrangian `L = f(x) + λᵀ(a x − b) + νᵀx`, a minimiser satisfies
//! - stationarity `∇f(x) + aᵀλ + ν = 0`,
//! - `ν_j ≤ 0` where `x_j` sits on its lower bound, `ν_j ≥ 0` on its upper bound, `ν_j` free for
//!   a fixed unknown and `ν_j = 0` elsewhere (dual feasibility and complementarity),
//! - `a x = b` and `lower ≤ x ≤ upper` (primal feasibility).
//!
//! The check estimates the multipliers from `x` alone: unknowns within
//! [`ACTIVE_REL`]` · scale` of a bound are active; `(λ, ν)` minimise `‖∇f + aᵀλ + ν‖₂` with `ν`
//! zero on the inactive unknowns and of the right sign on the active ones — a sign-constrained
//! least-squares problem, solved by projecting out the free multipliers and running
//! Lawson–Hanson NNLS (*Solving Least Squares Problems*, 1974, ch. 23) on the rest. The
//! remaining residual is the stationarity error.

use nalgebra::{DMatrix, DVector};

use super::problem::{ForceProblem, Scaling, SolveError};
use super::solution::Solution;

/// Unknowns closer than this fraction of the force scale to a bound count as active.
pub const ACTIVE_REL: f64 = 1e-6;

/// A bound counts as met when violated by at most `BOUND_TOL · max(1, |bound|)`.
pub const BOUND_TOL: f64 = 1e-9;

/// The KKT conditions at one `x`. Relative measures divide by
/// `max(‖∇f‖∞, ‖|a|ᵀ|λ|‖∞)` (stationarity) or by `‖∇f‖∞ · force scale` (complementarity).
#[derive(Clone, Debug, PartialEq)]
pub struct KktReport {
    /// Relative ∞-norm of `∇f + aᵀλ + ν` over all unknowns, with `ν` of the right signs
    /// (a bound that would need a wrong-sign multiplier shows up here).
    pub stationarity: f64,
    /// Σ |ν_j| · (distance of x_j from its active bound), relative.
    pub complementarity: f64,
    /// Largest bound violation [units of x] (absolute).
    pub bound_violation: f64,
    /// Whether every bound holds to [`BOUND_TOL`].
    pub bounds_ok: bool,
    /// `‖a x − b‖∞` relative to the size of the terms ([`ForceProblem::residual`]).
    pub equality_relative_residual: f64,
    /// Equality multipliers λ, length `m` [objective units per unit of b].
    pub lambda: DVector<f64>,
    /// `(unknown, ν_j)` for the active unknowns: `ν_j < 0` pushes against a lower bound, `> 0`
    /// against an upper bound.
    pub bound_multipliers: Vec<(usize, f64)>,
    /// The tolerance `passed` was judged by.
    pub tolerance: f64,
    /// Every relative measure ≤ `tolerance` and `bounds_ok`.
    pub passed: bool,
}

/// [`check_kkt_at`] at `solution.x`.
pub fn check_kkt(
    problem: &ForceProblem,
    solution: &Solution,
    tol: f64,
) -> Result<KktReport, SolveError> {
    check_kkt_at(problem, &solution.x, tol)
}

/// Checks the KKT conditions of `problem` at `x` (length `n`); `tol` is the relative tolerance
/// for `passed` (1e-6 suits solutions from [`crate::solve::solve`]).
pub fn check_kkt_at(
    problem: &ForceProblem,
    x: &DVector<f64>,
    tol: f64,
) -> Result<KktReport, SolveError> {
    problem.validate()?;
    let (m, n) = problem.a.shape();
    check_point(x, n)?;
    let scale_x = Scaling::of(problem).force_scale.max(x.amax());
    let act = ACTIVE_REL * scale_x;
    let g = problem.objective_gradient(x);

    let side = bound_sides(problem, x, act);
    // Stationarity g + aᵀλ + ν = 0 in least squares, with λ and the fixed unknowns' ν free and
    // ν_j = σ_j μ_j, μ_j ≥ 0 on the one-sided active bounds (σ = −1 lower, +1 upper).
    let signed: Vec<usize> = (0..n).filter(|&j| side[j] == -1 || side[j] == 1).collect();
    let fixed: Vec<usize> = (0..n).filter(|&j| side[j] == 2).collect();
    let nb = m + fixed.len();
    let b_free = DMatrix::from_fn(n, nb, |r, c| {
        if c < m {
            problem.a[(c, r)]
        } else if fixed[c - m] == r {
            1.0
        } else {
            0.0
        }
    });
    let c_signed = DMatrix::from_fn(n, signed.len(), |r, c| {
        if signed[c] == r {
            f64::from(side[r])
        } else {
            0.0
        }
    });
    // Project the free columns out: P⊥ = I − Q Qᵀ, Q an orthonormal basis of range(b_free).
    let proj = |v: &DMatrix<f64>| -> DMatrix<f64> {
        if nb == 0 {
            return v.clone();
        }
        let svd = b_free.clone().svd(true, false);
        let tol = 1e-12 * svd.singular_values.max();
        let mut out = v.clone();
        if let Some(u) = &svd.u {
            for (k, sv) in svd.singular_values.iter().enumerate() {
                if *sv > tol {
                    let q = u.column(k);
                    let coef = q.transpose() * &out;
                    out -= q * coef;
                }
            }
        }
        out
    };
    let gm = DMatrix::from_column_slice(n, 1, g.as_slice());
    let e = proj(&c_signed);
    let f = -proj(&gm);
    let mu = nnls(&e, &DVector::from_column_slice(f.as_slice()));
    let rhs = -(&g + &c_signed * &mu);
    let z = if nb == 0 {
        DVector::zeros(0)
    } else {
        let svd = b_free.clone().svd(true, true);
        let eps = 1e-13 * svd.singular_values.max();
        svd.solve(&rhs, eps).unwrap_or_else(|_| DVector::zeros(nb))
    };
    let lambda = z.rows(0, m).into_owned();
    let nu_fixed = z.rows(m, fixed.len()).into_owned();
    let rho = &g + &b_free * &z + &c_signed * &mu;
    let abs_atl = problem.a.abs().transpose() * lambda.abs();
    let scale = g.amax().max(abs_atl.amax());
    let stationarity = if scale > 0.0 {
        rho.amax() / scale
    } else {
        rho.amax()
    };
    let mut compl = 0.0f64;
    let mut bound_multipliers = Vec::new();
    for (c, &j) in signed.iter().enumerate() {
        let dist = if side[j] == -1 {
            x[j] - problem.lower[j]
        } else {
            problem.upper[j] - x[j]
        };
        compl += mu[c] * dist.abs();
        bound_multipliers.push((j, f64::from(side[j]) * mu[c]));
    }
    for (c, &j) in fixed.iter().enumerate() {
        bound_multipliers.push((j, nu_fixed[c]));
    }
    bound_multipliers.sort_by_key(|t| t.0);
    let compl_scale = g.amax() * scale_x;
    let complementarity = if compl_scale > 0.0 {
        compl / compl_scale
    } else {
        compl
    };

    let (bound_violation, bounds_ok) = bound_check(problem, x);
    let (_, equality_relative_residual) = problem.residual(x);
    let passed = bounds_ok
        && stationarity <= tol
        && complementarity <= tol
        && equality_relative_residual <= tol;
    Ok(KktReport {
        stationarity,
        complementarity,
        bound_violation,
        bounds_ok,
        equality_relative_residual,
        lambda,
        bound_multipliers,
        tolerance: tol,
        passed,
    })
}

/// `x` has length `n` and finite entries.
fn check_point(x: &DVector<f64>, n: usize) -> Result<(), SolveError> {
    if x.len() != n {
        return Err(SolveError::Shape {
            field: "x",
            expected: format!("length {n} (the columns of `a`)"),
            found: format!("length {}", x.len()),
        });
    }
    if let Some(j) = x.iter().position(|v| !v.is_finite()) {
        return Err(SolveError::InvalidValue {
            field: format!("x[{j}]"),
            message: format!("{} is not finite", x[j]),
        });
    }
    Ok(())
}

/// Which bound each unknown sits on (within `act`): -1 lower, +1 upper, 2 fixed, 0 none.
fn bound_sides(problem: &ForceProblem, x: &DVector<f64>, act: f64) -> Vec<i8> {
    (0..x.len())
        .map(|j| {
            let (l, u) = (problem.lower[j], problem.upper[j]);
            if l == u {
                2
            } else if x[j] - l <= act {
                -1
            } else if u - x[j] <= act {
                1
            } else {
                0
            }
        })
        .collect()
}

/// The largest bound violation [N] and whether every bound holds within [`BOUND_TOL`].
fn bound_check(problem: &ForceProblem, x: &DVector<f64>) -> (f64, bool) {
    let mut bound_violation = 0.0f64;
    let mut bounds_ok = true;
    for j in 0..x.len() {
        let (l, u) = (problem.lower[j], problem.upper[j]);
        let below = l - x[j];
        let above = x[j] - u;
        if below > BOUND_TOL * l.abs().max(1.0) || above > BOUND_TOL * u.abs().max(1.0) {
            bounds_ok = false;
        }
        bound_violation = bound_violation.max(below).max(above);
    }
    (bound_violation, bounds_ok)
}

/// Lawson–Hanson non-negative least squares: `argmin ‖e μ − f‖₂` s.t. `μ ≥ 0`.
fn nnls(e: &DMatrix<f64>, f: &DVector<f64>) -> DVector<f64> {
    let k = e.ncols();
    let mut mu = DVector::zeros(k);
    if k == 0 {
        return mu;
    }
    let mut passive = vec![false; k];
    let tol = 1e-13 * e.amax().max(f64::MIN_POSITIVE) * f.amax().max(f64::MIN_POSITIVE) * k as f64;
    let ls = |passive: &[bool]| -> DVector<f64> {
        let cols: Vec<usize> = (0..k).filter(|&j| passive[j]).collect();
        let mut s = DVector::zeros(k);
        if cols.is_empty() {
            return s;
        }
        let ep = DMatrix::from_fn(e.nrows(), cols.len(), |r, c| e[(r, cols[c])]);
        let svd = ep.svd(true, true);
        let eps = 1e-13 * svd.singular_values.max();
        if let Ok(sp) = svd.solve(f, eps) {
            for (c, &j) in cols.iter().enumerate() {
                s[j] = sp[c];
            }
        }
        s
    };
    for _outer in 0..3 * k + 3 {
        let w = e.transpose() * (f - e * &mu);
        let next = (0..k)
            .filter(|&j| !passive[j])
            .max_by(|&a, &b| w[a].total_cmp(&w[b]));
        let Some(j) = next else { break };
        if w[j] <= tol {
            break;
        }
        passive[j] = true;
        for _inner in 0..3 * k + 3 {
            let s = ls(&passive);
            let bad: Vec<usize> = (0..k).filter(|&i| passive[i] && s[i] <= 0.0).collect();
            if bad.is_empty() {
                mu = s;
                break;
            }
            let alpha = bad
                .iter()
                .map(|&i| mu[i] / (mu[i] - s[i]))
                .fold(f64::INFINITY, f64::min);
            mu += (&s - &mu) * alpha;
            for i in 0..k {
                if passive[i] && mu[i] <= 1e-15 * mu.amax().max(f64::MIN_POSITIVE) {
                    passive[i] = false;
                    mu[i] = 0.0;
                }
            }
        }
    }
    mu
}
