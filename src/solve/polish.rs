//! Solution polishing: an active-set Newton refinement of Clarabel's answer.
//!
//! An interior-point method stops at a gap of ~1e-10, which for the cubic objective leaves `x`
//! accurate to only ~1e-5 (the objective is flat to second order at its minimum). Polishing
//! guesses the active bounds from Clarabel's `x`, fixes them, and solves the remaining
//! equality-constrained problem `min f(x)` s.t. `a x = b` by Newton's method on the dense KKT
//! system `[H aᵀ; a 0]` (`H` the diagonal objective Hessian). A bound the Newton point crosses
//! joins the active set; an active bound whose multiplier has the wrong sign leaves it; a few
//! rounds settle it. The polished point is kept only when its multipliers have the right signs,
//! it is within its bounds, meets the equalities at least as well and does not raise the
//! objective by more than 1e-6 relative; otherwise Clarabel's `x` stays.
//! (The same idea as OSQP's solution polishing, Stellato et al. 2020, §5.)

use nalgebra::{DMatrix, DVector};

use super::problem::{ForceProblem, Scaling};

/// Unknowns within this fraction of the force scale of a bound start in the active set.
const POLISH_ACTIVE_REL: f64 = 1e-5;

/// The polished `x` [units of x], or `None` when polishing did not give a better point.
pub(crate) fn polish(
    problem: &ForceProblem,
    scaling: &Scaling,
    x0: &DVector<f64>,
) -> Option<DVector<f64>> {
    let (m, n) = problem.a.shape();
    let fs = scaling.force_scale;
    let act = POLISH_ACTIVE_REL * fs;
    // -1 at lower, +1 at upper, 2 fixed, 0 free.
    let mut side: Vec<i8> = (0..n)
        .map(|j| {
            let (l, u) = (problem.lower[j], problem.upper[j]);
            if l == u {
                2
            } else if x0[j] - l <= act {
                -1
            } else if u - x0[j] <= act {
                1
            } else {
                0
            }
        })
        .collect();
    let (res0, _) = problem.residual(x0);
    let obj0 = problem.objective_value(x0);
    let size = problem.b.amax().max(problem.a.amax() * fs);

    let mut released = vec![false; n];
    for _round in 0..12 {
        let x = match newton(problem, scaling, x0, &side, &released)? {
            Newton::Point(x) => x,
            Newton::Snap(js) => {
                for j in js {
                    side[j] = -1;
                }
                continue;
            }
        };
        // Bounds crossed by the Newton point join the active set.
        let mut changed = false;
        for j in 0..n {
            if side[j] == 0 {
                let tol = 1e-12 * fs;
                if x[j] < problem.lower[j] - tol {
                    side[j] = -1;
                    changed = true;
                } else if x[j] > problem.upper[j] + tol {
                    side[j] = 1;
                    changed = true;
                }
            }
        }
        if changed {
            continue;
        }
        // Multipliers: λ from stationarity on the free unknowns, then the signs on the active.
        let g = problem.objective_gradient(&x);
        let free: Vec<usize> = (0..n).filter(|&j| side[j] == 0).collect();
        let lambda = if m == 0 || free.is_empty() {
            DVector::zeros(m)
        } else {
            let at = DMatrix::from_fn(free.len(), m, |r, k| problem.a[(k, free[r])]);
            let rhs = DVector::from_fn(free.len(), |r, _| -g[free[r]]);
            let svd = at.svd(true, true);
            let eps = 1e-13 * svd.singular_values.max();
            svd.solve(&rhs, eps).ok()?
        };
        let reduced = &g + problem.a.transpose() * &lambda;
        let scale = g.amax().max(f64::MIN_POSITIVE);
        let mut worst: Option<(usize, f64)> = None;
        for j in 0..n {
            // At a lower bound the reduced gradient must be ≥ 0, at an upper bound ≤ 0.
            let wrong = match side[j] {
                -1 => -reduced[j],
                1 => reduced[j],
                _ => 0.0,
            };
            // 1e-12, not 1e-9: a cubic term's gradient 3 w³ x² is tiny for a force of a few mN,
            // and a looser test left such muscles on their bound (found by the comparison with
            // the fast solver over the study grid, tests/fast_solver.rs).
            if wrong > 1e-12 * scale && worst.is_none_or(|(_, w)| wrong > w) {
                worst = Some((j, wrong));
            }
        }
        if let Some((j, _)) = worst {
            side[j] = 0;
            released[j] = true;
            continue;
        }
        let x = problem.clamp_to_bounds(&x);
        let (res, _) = problem.residual(&x);
        let obj = problem.objective_value(&x);
        let residual_ok = res <= res0.max(1e-13 * size);
        // Clarabel's x may undercut the optimum by a hair while it misses the equalities by
        // ~1e-10; this guard only catches a polish that went somewhere else entirely (the sign
        // test above already makes the polished point a KKT point, hence optimal).
        let objective_ok = obj <= obj0 + 1e-6 * obj0.abs().max(f64::MIN_POSITIVE);
        return (residual_ok && objective_ok).then_some(x);
    }
    None
}

/// Solves the KKT system `[H aᵀ; a 0] s = rhs` when it is singular, which it is by
/// construction whenever a free unknown has no curvature (joint contact components, stability
/// coefficients inside the optimal face): their values along the null space are not
/// determined. The quasi-definite regularisation `K + diag(δ I, −δ I)` (δ = 1e-10, scaled
/// units) is nonsingular for `H ≥ 0`; iterative refinement against `K` then removes its effect
/// on every determined component (Saunders 1996, "Cholesky-based methods for sparse least
/// squares: the benefits of regularization"; the approach of OSQP and Clarabel). An LU of the
/// regularised matrix costs a small fraction of the SVD that solved this before, with the same
/// step in the determined components; an SVD least-squares solve remains the last resort.
fn singular_kkt_solve(kkt: &DMatrix<f64>, rhs: &DVector<f64>, nf: usize) -> Option<DVector<f64>> {
    const DELTA: f64 = 1e-10;
    let mut reg = kkt.clone();
    for i in 0..reg.nrows() {
        reg[(i, i)] += if i < nf { DELTA } else { -DELTA };
    }
    let lu = reg.lu();
    let scale = rhs.amax().max(f64::MIN_POSITIVE);
    if let Some(mut s) = lu.solve(rhs) {
        for _ in 0..4 {
            let r = rhs - kkt * &s;
            if !r.iter().all(|v| v.is_finite()) {
                break;
            }
            if r.amax() <= 1e-13 * scale {
                return Some(s);
            }
            s += lu.solve(&r)?;
        }
        let r = rhs - kkt * &s;
        if s.iter().all(|v| v.is_finite()) && r.amax() <= 1e-11 * scale {
            return Some(s);
        }
    }
    kkt.clone().svd(true, true).solve(rhs, 1e-14).ok()
}

/// What [`newton`] found.
enum Newton {
    /// The equality-constrained minimiser for this active set.
    Point(DVector<f64>),
    /// These unknowns head for their lower bound where a cubic term's curvature vanishes:
    /// Newton would only halve their distance each step, so they should join the active set.
    Snap(Vec<usize>),
}

/// Newton's method for `min f` s.t. `a x = b`, the unknowns with `side != 0` held at their
/// bounds, started from `x0`; in scaled units. `None` if the KKT system is singular beyond
/// repair or the iterate is not finite. Unknowns marked `released` are never snapped.
fn newton(
    problem: &ForceProblem,
    scaling: &Scaling,
    x0: &DVector<f64>,
    side: &[i8],
    released: &[bool],
) -> Option<Newton> {
    let (m, n) = problem.a.shape();
    let fs = scaling.force_scale;
    let free: Vec<usize> = (0..n).filter(|&j| side[j] == 0).collect();
    let nf = free.len();
    let mut x = x0.clone();
    for j in 0..n {
        match side[j] {
            -1 | 2 => x[j] = problem.lower[j],
            1 => x[j] = problem.upper[j],
            _ => {}
        }
    }
    if nf == 0 {
        return Some(Newton::Point(x));
    }
    let cubic = problem.objective.power() == 3;
    // Row-scaled a on the free unknowns, in units of y = x / fs.
    let a_f = DMatrix::from_fn(m, nf, |k, c| problem.a[(k, free[c])] * scaling.row_scale[k]);
    // The objective scaled by 1 / stress_scale^p keeps H and g O(1).
    let obj_scale = scaling.stress_scale.powi(problem.objective.power() as i32);
    let mut kkt = DMatrix::zeros(nf + m, nf + m);
    kkt.view_mut((0, nf), (nf, m)).copy_from(&a_f.transpose());
    kkt.view_mut((nf, 0), (m, nf)).copy_from(&a_f);
    let mut last_step = f64::INFINITY;
    for _iter in 0..30 {
        let g = problem.objective_gradient(&x) * (fs / obj_scale);
        let h = problem.objective_hessian_diagonal(&x) * (fs * fs / obj_scale);
        let r = &problem.a * &x - &problem.b;
        let mut rhs = DVector::zeros(nf + m);
        for (c, &j) in free.iter().enumerate() {
            kkt[(c, c)] = h[j];
            rhs[c] = -g[j];
        }
        for k in 0..m {
            rhs[nf + k] = -r[k] * scaling.row_scale[k] / fs;
        }
        let step = match kkt.clone().lu().solve(&rhs) {
            Some(s) if s.iter().all(|v| v.is_finite()) => s,
            _ => singular_kkt_solve(&kkt, &rhs, nf)?,
        };
        let mut biggest = 0.0f64;
        let mut snap = Vec::new();
        for (c, &j) in free.iter().enumerate() {
            let before = x[j] - problem.lower[j];
            x[j] += step[c] * fs;
            biggest = biggest.max(step[c].abs());
            // x³ near 0: Newton halves the distance (x − 3x²/6x = x/2), a sign of an optimum
            // on the bound with a zero multiplier.
            let after = x[j] - problem.lower[j];
            if cubic && !released[j] && after > 0.0 && after < 1e-4 * fs && after <= 0.6 * before {
                snap.push(j);
            }
        }
        if !snap.is_empty() && biggest > 1e-13 {
            return Some(Newton::Snap(snap));
        }
        if !x.iter().all(|v| v.is_finite()) {
            return None;
        }
        // Steps are in scaled units (O(1) unknowns): quadratic convergence reaches rounding
        // level within a step or two of 1e-8.
        if biggest < 1e-13 || (biggest < 1e-9 && biggest >= last_step) {
            return Some(Newton::Point(x));
        }
        last_step = biggest;
    }
    // Not converged in 30 Newton steps; the caller's checks decide.
    Some(Newton::Point(x))
}
