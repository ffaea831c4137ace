//! A dense reference solver, independent of Clarabel, for small instances (tests).
//!
//! In: a [`ForceProblem`] with at most [`REFERENCE_MAX_N`] unknowns. Out: its minimiser `x`.
//! Method: the log-barrier method with infeasible-start Newton steps (Boyd & Vandenberghe,
//! *Convex Optimization*, 2004, §10.3 and §11.3): for t = 1, 8, 64, … minimise
//! `t · f(y) − Σ log(y_j − l_j) − Σ log(u_j − y_j)` subject to `a y = b` by Newton's method on
//! the full KKT system (dense LU, SVD when singular), until the barrier gap (number of finite
//! bounds) / t falls below 1e-13 of the objective. Fixed unknowns are eliminated. The same
//! scaling as the Clarabel adapter keeps numbers O(1); nothing else is shared with it.

use nalgebra::{DMatrix, DVector};

use super::problem::{ForceProblem, Scaling, SolveError};

/// The largest problem the dense reference solver accepts.
pub const REFERENCE_MAX_N: usize = 64;

/// A Newton step of the barrier subproblem: (dy, dnu, the Hessian diagonal it used).
type NewtonStep = (DVector<f64>, DVector<f64>, DVector<f64>);

/// The problem with its fixed unknowns eliminated and scaled to O(1) (module docs).
struct Reduced {
    /// Scaled equality matrix over the free unknowns.
    a: DMatrix<f64>,
    /// Scaled right-hand side (fixed unknowns moved over).
    b: DVector<f64>,
    /// Scaled lower and upper bounds of the free unknowns.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Objective weight of each free unknown, scaled.
    coef: Vec<f64>,
    /// Objective power (2 or 3).
    p: i32,
}

impl Reduced {
    /// The reduced problem and the original indices of its free unknowns.
    fn of(problem: &ForceProblem, scaling: &Scaling) -> (Self, Vec<usize>) {
        let (m, n) = problem.a.shape();
        let fs = scaling.force_scale;
        let free: Vec<usize> = (0..n)
            .filter(|&j| problem.lower[j] != problem.upper[j])
            .collect();
        let nf = free.len();
        let mut b = DVector::from_fn(m, |k, _| problem.b[k]);
        for j in 0..n {
            if problem.lower[j] == problem.upper[j] {
                for k in 0..m {
                    b[k] -= problem.a[(k, j)] * problem.lower[j];
                }
            }
        }
        let a = DMatrix::from_fn(m, nf, |k, c| problem.a[(k, free[c])] * scaling.row_scale[k]);
        for k in 0..m {
            b[k] *= scaling.row_scale[k] / fs;
        }
        let lo: Vec<f64> = free.iter().map(|&j| problem.lower[j] / fs).collect();
        let hi: Vec<f64> = free.iter().map(|&j| problem.upper[j] / fs).collect();
        let mut coef = vec![0.0; nf];
        for (i, w) in problem.objective.terms() {
            if let Some(c) = free.iter().position(|&j| j == i) {
                coef[c] = w * fs / scaling.stress_scale;
            }
        }
        let p = problem.objective.power() as i32;
        (
            Self {
                a,
                b,
                lo,
                hi,
                coef,
                p,
            },
            free,
        )
    }

    fn nf(&self) -> usize {
        self.coef.len()
    }

    fn f(&self, y: &DVector<f64>) -> f64 {
        let c = &self.coef;
        (0..self.nf())
            .map(|k| (c[k] * y[k]).abs().powi(self.p))
            .sum()
    }

    fn grad_f(&self, y: &DVector<f64>) -> DVector<f64> {
        let c = &self.coef;
        DVector::from_fn(self.nf(), |k, _| {
            let s = c[k] * y[k];
            if self.p == 3 {
                3.0 * c[k] * s * s.abs()
            } else {
                2.0 * c[k] * s
            }
        })
    }

    fn hess_f(&self, y: &DVector<f64>) -> DVector<f64> {
        let c = &self.coef;
        DVector::from_fn(self.nf(), |k, _| {
            if self.p == 3 {
                6.0 * c[k] * c[k] * (c[k] * y[k]).abs()
            } else {
                2.0 * c[k] * c[k]
            }
        })
    }

    fn inside(&self, y: &DVector<f64>) -> bool {
        (0..self.nf()).all(|c| y[c] > self.lo[c] && y[c] < self.hi[c])
    }

    /// The log barrier's gradient and Hessian diagonal.
    fn barrier(&self, y: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        let nf = self.nf();
        let mut g = DVector::zeros(nf);
        let mut h = DVector::zeros(nf);
        for c in 0..nf {
            if self.lo[c].is_finite() {
                let d = y[c] - self.lo[c];
                g[c] -= 1.0 / d;
                h[c] += 1.0 / (d * d);
            }
            if self.hi[c].is_finite() {
                let d = self.hi[c] - y[c];
                g[c] += 1.0 / d;
                h[c] += 1.0 / (d * d);
            }
        }
        (g, h)
    }

    /// A point strictly inside the bounds.
    fn start(&self) -> DVector<f64> {
        let (lo, hi) = (&self.lo, &self.hi);
        DVector::from_fn(self.nf(), |c, _| {
            match (lo[c].is_finite(), hi[c].is_finite()) {
                (true, true) => 0.5 * (lo[c] + hi[c]),
                (true, false) => lo[c] + 1.0,
                (false, true) => hi[c] - 1.0,
                (false, false) => 0.0,
            }
        })
    }

    /// The KKT residual of the barrier subproblem at barrier parameter `t`.
    fn residual(&self, t: f64, y: &DVector<f64>, nu: &DVector<f64>) -> DVector<f64> {
        let (nf, m) = (self.nf(), self.b.len());
        let (gb, _) = self.barrier(y);
        let rd = self.grad_f(y) * t + gb + self.a.transpose() * nu;
        let rp = &self.a * y - &self.b;
        let mut r = DVector::zeros(nf + m);
        r.rows_mut(0, nf).copy_from(&rd);
        r.rows_mut(nf, m).copy_from(&rp);
        r
    }

    /// The largest equality residual relative to the right-hand side's scale.
    fn primal_error(&self, y: &DVector<f64>) -> f64 {
        (&self.a * y - &self.b).amax() / (1.0 + self.b.amax())
    }

    /// The Newton step (dy, dnu) of the barrier subproblem at `(y, nu)` and the Hessian
    /// diagonal it used: dense LU, an SVD when that is singular.
    fn newton_step(
        &self,
        t: f64,
        y: &DVector<f64>,
        r: &DVector<f64>,
    ) -> Result<NewtonStep, SolveError> {
        let (nf, m) = (self.nf(), self.b.len());
        let (_, hb) = self.barrier(y);
        let h = self.hess_f(y) * t + hb;
        let mut kkt = DMatrix::zeros(nf + m, nf + m);
        for c in 0..nf {
            kkt[(c, c)] = h[c];
        }
        kkt.view_mut((0, nf), (nf, m))
            .copy_from(&self.a.transpose());
        kkt.view_mut((nf, 0), (m, nf)).copy_from(&self.a);
        let rhs = -r;
        let step = match kkt.clone().lu().solve(&rhs) {
            Some(s) if s.iter().all(|v| v.is_finite()) => s,
            _ => kkt
                .svd(true, true)
                .solve(&rhs, 1e-14)
                .map_err(|e| SolveError::Reference {
                    message: format!("singular Newton system: {e}"),
                })?,
        };
        Ok((
            step.rows(0, nf).into_owned(),
            step.rows(nf, m).into_owned(),
            h,
        ))
    }

    /// Newton's method on the barrier subproblem at `t`, from `(y, nu)` in place.
    fn centre(
        &self,
        t: f64,
        y: &mut DVector<f64>,
        nu: &mut DVector<f64>,
    ) -> Result<(), SolveError> {
        for _inner in 0..200 {
            let r = self.residual(t, y, nu);
            let (dy, dnu, h) = self.newton_step(t, y, &r)?;
            let decrement = (0..self.nf()).map(|c| dy[c] * dy[c] * h[c]).sum::<f64>();
            let rnorm = r.norm();
            let mut s = 1.0;
            while !self.inside(&(&*y + &dy * s)) {
                s *= 0.5;
                if s < 1e-30 {
                    return Err(SolveError::Reference {
                        message: "line search cannot stay inside the bounds".into(),
                    });
                }
            }
            let mut accepted = false;
            for _ in 0..80 {
                let yn = &*y + &dy * s;
                let nn = &*nu + &dnu * s;
                if self.residual(t, &yn, &nn).norm() <= (1.0 - 0.01 * s) * rnorm {
                    *y = yn;
                    *nu = nn;
                    accepted = true;
                    break;
                }
                s *= 0.5;
            }
            let primal_ok = (&self.a * &*y - &self.b).amax() <= 1e-13 * (1.0 + self.b.amax());
            if !accepted || (primal_ok && decrement < 1e-16) {
                // No further decrease: the barrier subproblem is solved to rounding.
                break;
            }
        }
        Ok(())
    }
}

/// Minimises `problem` by the dense barrier method of the module docs; `x` has length `n`.
/// `Err(SolveError::Reference)` when the problem is too large, has no strictly feasible
/// point, or Newton's method stalls.
pub fn solve_reference(problem: &ForceProblem) -> Result<DVector<f64>, SolveError> {
    problem.validate()?;
    let (m, n) = problem.a.shape();
    if n > REFERENCE_MAX_N {
        return Err(SolveError::Reference {
            message: format!("n = {n} exceeds the reference limit {REFERENCE_MAX_N}"),
        });
    }
    let scaling = Scaling::of(problem);
    let fs = scaling.force_scale;
    let (reduced, free) = Reduced::of(problem, &scaling);
    let n_ineq = (reduced.lo.iter().chain(reduced.hi.iter()))
        .filter(|v| v.is_finite())
        .count();
    let mut y = reduced.start();
    let mut nu = DVector::zeros(m);
    let mut t = 1.0;
    for _outer in 0..60 {
        reduced.centre(t, &mut y, &mut nu)?;
        if n_ineq == 0 || (n_ineq as f64) / t < 1e-13 * reduced.f(&y).max(1e-12) {
            break;
        }
        t *= 8.0;
    }
    if reduced.primal_error(&y) > 1e-8 {
        return Err(SolveError::Reference {
            message: "no strictly feasible point found (the problem may be infeasible)".into(),
        });
    }
    let mut x = DVector::from_fn(n, |j, _| problem.lower[j]);
    for (c, &j) in free.iter().enumerate() {
        x[j] = y[c] * fs;
    }
    Ok(x)
}
