//! The structure the fast solver exploits (module docs of `fast/`, "Structure exploited"):
//! the unknowns classified as fixed, free or bounded, the problem scaled, and the free
//! unknowns eliminated by a column-pivoted Householder QR of their columns, which leaves the
//! reduced rows `Ā x_B = b̄` (13 × 48 for the shoulder) whose Schur complement the Newton
//! steps factorise.
//!
//! In: a validated [`ForceProblem`]. Out: a [`Structure`], rebuilt in place for each problem
//! (no allocation once its buffers have the problem's shape), and the maps between the reduced
//! and the full unknowns and rows ([`Structure::free_from_bounded`], [`Structure::apply_q`]).

use super::kernels::{cholesky, cholesky_solve, fit};
use crate::solve::problem::{ForceProblem, Objective, Scaling};

/// What an unknown is to the solver (module docs of `fast/`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Role {
    /// `lower == upper`: moved to the right-hand side.
    Fixed,
    /// No finite bound and no objective term: eliminated.
    Free,
    /// The rest: the interior-point method's unknowns.
    Bounded,
}

/// One problem as the fast solver sees it: classification, scaling and the eliminated system.
/// Scaled units: `x = fs · x̃`, row `k` multiplied by `row_scale[k]`, objective divided by
/// `obj_scale`.
#[derive(Clone, Debug, Default)]
pub(super) struct Structure {
    // Classification (the warm-start key).
    /// Unknowns.
    pub n: usize,
    /// Rows.
    pub m: usize,
    /// Role of each unknown (length n).
    pub role: Vec<Role>,
    /// The bounded unknowns' indices, increasing (length nb).
    pub b_idx: Vec<usize>,
    /// The free unknowns' indices, increasing (length nf).
    pub f_idx: Vec<usize>,
    // Scaling.
    /// 1 / each row's largest coefficient (length m).
    pub row_scale: Vec<f64>,
    /// The force scale [units of x].
    pub fs: f64,
    /// The objective scale (stress scale^p).
    pub obj_scale: f64,
    /// The objective's exponent p (2 or 3).
    pub power: i32,
    // Bounded unknowns, scaled.
    /// Objective coefficient c (0 = no term), length nb.
    pub coef: Vec<f64>,
    /// Lower bounds (length nb).
    pub lo: Vec<f64>,
    /// Upper bounds (length nb).
    pub hi: Vec<f64>,
    // The eliminated system.
    /// Row-scaled bounded columns (m × nb, column-major); after the QR, rows 0..rank hold T
    /// and rows rank..m the reduced Ā.
    pub ab: Vec<f64>,
    /// Row-scaled free columns (m × nf); after the QR, R in its upper triangle.
    pub af: Vec<f64>,
    /// Householder vectors (m × nf).
    pub hv: Vec<f64>,
    /// Householder β per reflection.
    pub hbeta: Vec<f64>,
    /// The QR's column permutation of the free unknowns.
    pub perm: Vec<usize>,
    /// rank(Ã_F).
    pub rank: usize,
    /// Qᵀ b̃, scaled (length m).
    pub bt: Vec<f64>,
}

impl Structure {
    /// Classifies the unknowns, scales the problem and eliminates the free unknowns. Returns
    /// whether the structure equals that of the previous solve. `x` (the bounded unknowns'
    /// iterate), `schur` (the Schur complement's buffer) and `tmp` (row scratch) are sized here
    /// and used as work for the minimum-norm solution that sets the force scale.
    pub(super) fn setup(
        &mut self,
        problem: &ForceProblem,
        x: &mut Vec<f64>,
        schur: &mut Vec<f64>,
        tmp: &mut Vec<f64>,
    ) -> bool {
        let same = self.classify(problem);
        self.scale_rows(problem);
        let (m, nb, nf) = (self.m, self.b_idx.len(), self.f_idx.len());
        self.householder_qr(m, nf, nb);
        self.scale_unknowns(problem, x, schur, tmp);
        same
    }

    /// Objective coefficients per unknown (in `coef`, length n for the moment) and the role of
    /// each unknown. Returns whether the structure (shape, exponent, roles) is unchanged.
    fn classify(&mut self, problem: &ForceProblem) -> bool {
        let (m, n) = problem.a.shape();
        let (weights, indices, power): (&[(usize, f64)], &[usize], i32) = match &problem.objective {
            Objective::CubicStress { weights } => (weights, &[], 3),
            Objective::SquaredStress { weights } => (weights, &[], 2),
            Objective::SquaredForce { indices } => (&[], indices, 2),
        };
        // Objective weight per unknown (0 = none), kept in `coef` (length n) for the moment.
        let mut same = n == self.n && m == self.m && power == self.power;
        self.power = power;
        fit(&mut self.coef, n);
        for &(i, w) in weights {
            self.coef[i] = w;
        }
        for &i in indices {
            self.coef[i] = 1.0;
        }
        if self.role.len() != n {
            same = false;
            self.role.clear();
            self.role.resize(n, Role::Fixed);
        }
        self.b_idx.clear();
        self.f_idx.clear();
        for j in 0..n {
            let (l, u) = (problem.lower[j], problem.upper[j]);
            let role = if l == u {
                Role::Fixed
            } else if !l.is_finite() && !u.is_finite() && self.coef[j] == 0.0 {
                Role::Free
            } else {
                Role::Bounded
            };
            if role != self.role[j] {
                same = false;
                self.role[j] = role;
            }
            match role {
                Role::Bounded => self.b_idx.push(j),
                Role::Free => self.f_idx.push(j),
                Role::Fixed => {}
            }
        }
        self.n = n;
        self.m = m;
        same
    }

    /// Row scales, the row-scaled bounded and free columns, and the right-hand side with the
    /// fixed unknowns moved over.
    fn scale_rows(&mut self, problem: &ForceProblem) {
        let (m, n) = (self.m, self.n);
        let (nb, nf) = (self.b_idx.len(), self.f_idx.len());
        // Row scales: 1 / the row's largest coefficient (as `Scaling::of`).
        let a = problem.a.as_slice(); // column-major, m × n
        fit(&mut self.row_scale, m);
        for j in 0..n {
            for (big, v) in self.row_scale.iter_mut().zip(&a[j * m..j * m + m]) {
                *big = big.max(v.abs());
            }
        }
        for rs in self.row_scale.iter_mut() {
            *rs = if *rs > 0.0 { 1.0 / *rs } else { 1.0 };
        }
        // Row-scaled columns and right-hand side, the fixed unknowns moved over.
        fit(&mut self.ab, m * nb);
        fit(&mut self.af, m * nf);
        fit(&mut self.bt, m);
        self.bt.copy_from_slice(problem.b.as_slice());
        for j in 0..n {
            if self.role[j] == Role::Fixed && problem.lower[j] != 0.0 {
                let l = problem.lower[j];
                for (b, v) in self.bt.iter_mut().zip(&a[j * m..j * m + m]) {
                    *b -= v * l;
                }
            }
        }
        for (b, rs) in self.bt.iter_mut().zip(&self.row_scale) {
            *b *= rs;
        }
        for (c, &j) in self.b_idx.iter().enumerate() {
            let col = &a[j * m..j * m + m];
            for ((o, v), rs) in self.ab[c * m..c * m + m]
                .iter_mut()
                .zip(col)
                .zip(&self.row_scale)
            {
                *o = v * rs;
            }
        }
        for (c, &j) in self.f_idx.iter().enumerate() {
            let col = &a[j * m..j * m + m];
            for ((o, v), rs) in self.af[c * m..c * m + m]
                .iter_mut()
                .zip(col)
                .zip(&self.row_scale)
            {
                *o = v * rs;
            }
        }
    }

    /// Force and stress scales from the minimum-norm solution of the reduced rows (computed in
    /// `x`, `schur` and `tmp`, which are sized here), then the scaled right-hand side, bounds
    /// and objective coefficients of the bounded unknowns.
    fn scale_unknowns(
        &mut self,
        problem: &ForceProblem,
        x: &mut Vec<f64>,
        schur: &mut Vec<f64>,
        tmp: &mut Vec<f64>,
    ) {
        let (m, nb, power) = (self.m, self.b_idx.len(), self.power);
        let mr = m - self.rank;
        fit(schur, mr * mr);
        fit(x, nb);

        // Force and stress scales from the minimum-norm solution of the reduced rows
        // (`Scaling::of` takes the minimum-norm solution of all rows by SVD; either is a scale).
        let r0 = self.rank;
        for c in 0..nb {
            let col = &self.ab[c * m + r0..c * m + m];
            for jj in 0..mr {
                let v = col[jj];
                if v == 0.0 {
                    continue;
                }
                for (o, w) in schur[jj * mr + jj..jj * mr + mr].iter_mut().zip(&col[jj..]) {
                    *o += v * w;
                }
            }
        }
        let trace: f64 = (0..mr).map(|k| schur[k * mr + k]).sum();
        for k in 0..mr {
            schur[k * mr + k] += 1e-12 * trace.max(f64::MIN_POSITIVE);
        }
        fit(tmp, m);
        let mut force_scale = 0.0f64;
        let mut stress_scale = 0.0f64;
        if cholesky(schur, mr) {
            let w = &mut tmp[..mr];
            w.copy_from_slice(&self.bt[r0..m]);
            cholesky_solve(schur, mr, w);
            for (c, xo) in x.iter_mut().enumerate() {
                let col = &self.ab[c * m + r0..c * m + m];
                let xc: f64 = col.iter().zip(w.iter()).map(|(a, w)| a * w).sum();
                *xo = xc;
                force_scale = force_scale.max(xc.abs());
                stress_scale = stress_scale.max((self.coef[self.b_idx[c]] * xc).abs());
            }
            self.free_from_bounded(x, tmp);
            force_scale = tmp[..r0]
                .iter()
                .fold(force_scale, |acc, v| acc.max(v.abs()));
        }
        let coef = &self.coef;
        let (force_scale, stress_scale) =
            Scaling::sane_scales(problem, force_scale, stress_scale, || {
                coef.iter().fold(0.0f64, |acc, &w| acc.max(w))
            });
        self.fs = force_scale;
        let fs = force_scale;
        self.obj_scale = stress_scale.powi(power);
        for b in self.bt.iter_mut() {
            *b /= fs;
        }
        // Scaled objective coefficients and bounds of the bounded unknowns (the coefficients
        // are gathered in place: b_idx is increasing, so c ≤ j never overwrites unread ones).
        fit(&mut self.lo, nb);
        fit(&mut self.hi, nb);
        for (c, &j) in self.b_idx.iter().enumerate() {
            self.lo[c] = problem.lower[j] / fs;
            self.hi[c] = problem.upper[j] / fs;
            self.coef[c] = self.coef[j] * fs / stress_scale;
        }
        self.coef.truncate(nb);
    }

    /// Column-pivoted Householder QR of `af` (m × nf); applies `Qᵀ` to `ab` and `bt`.
    fn householder_qr(&mut self, m: usize, nf: usize, nb: usize) {
        fit(&mut self.hv, m * nf);
        fit(&mut self.hbeta, nf);
        self.perm.clear();
        self.perm.extend(0..nf);
        let col_norm = |af: &[f64], c: usize, from: usize| -> f64 {
            af[c * m + from..c * m + m]
                .iter()
                .map(|v| v * v)
                .sum::<f64>()
                .sqrt()
        };
        let first_max = (0..nf).fold(0.0f64, |acc, c| acc.max(col_norm(&self.af, c, 0)));
        let mut rank = 0;
        for k in 0..nf.min(m) {
            // Pivot: the remaining column of largest norm below row k.
            let (mut p, mut best) = (k, -1.0);
            for c in k..nf {
                let v = col_norm(&self.af, c, k);
                if v > best {
                    best = v;
                    p = c;
                }
            }
            if best <= 1e-12 * first_max.max(f64::MIN_POSITIVE) {
                break;
            }
            if p != k {
                for r in 0..m {
                    self.af.swap(k * m + r, p * m + r);
                }
                self.perm.swap(k, p);
            }
            // v = x + sign(x_k) ‖x‖ e_k, H = I − β v vᵀ, β = 2 / vᵀv.
            let alpha = if self.af[k * m + k] >= 0.0 {
                -best
            } else {
                best
            };
            let base = k * m;
            for r in 0..m {
                self.hv[base + r] = if r < k { 0.0 } else { self.af[base + r] };
            }
            self.hv[base + k] -= alpha;
            let vtv: f64 = self.hv[base + k..base + m].iter().map(|v| v * v).sum();
            let beta = if vtv > 0.0 { 2.0 / vtv } else { 0.0 };
            self.hbeta[k] = beta;
            let v = &self.hv[base + k..base + m];
            let reflect = |col: &mut [f64]| {
                let col = &mut col[k..m];
                let dot: f64 = v.iter().zip(col.iter()).map(|(a, b)| a * b).sum();
                let s = beta * dot;
                for (x, h) in col.iter_mut().zip(v) {
                    *x -= s * h;
                }
            };
            for col in self.af[k * m..nf * m].chunks_exact_mut(m) {
                reflect(col);
            }
            for col in self.ab[..nb * m].chunks_exact_mut(m) {
                reflect(col);
            }
            reflect(&mut self.bt);
            rank = k + 1;
        }
        self.rank = rank;
    }

    /// The free unknowns that meet the first `rank` rows of `Qᵀ (Ã x − b̃)` for the bounded
    /// unknowns in `x`: `R x_F = c − T x_B` by back substitution, into `t[..rank]` in the
    /// pivoted order (`t[k]` is free unknown `f_idx[perm[k]]`; those beyond the rank are 0).
    pub(super) fn free_from_bounded(&self, x: &[f64], t: &mut Vec<f64>) {
        let (m, r) = (self.m, self.rank);
        fit(t, m);
        t[..r].copy_from_slice(&self.bt[..r]);
        for (c, &xc) in x.iter().enumerate() {
            for (tk, a) in t[..r].iter_mut().zip(&self.ab[c * m..c * m + r]) {
                *tk -= a * xc;
            }
        }
        // Back substitution with R, the upper triangle of the reflected `af`.
        for k in (0..r).rev() {
            let mut v = t[k];
            for (q, tq) in t.iter().enumerate().take(r).skip(k + 1) {
                v -= self.af[q * m + k] * tq;
            }
            t[k] = v / self.af[k * m + k];
        }
    }

    /// Applies `Q` (`transpose` false) or `Qᵀ` to a vector of length m.
    pub(super) fn apply_q(&self, v: &mut [f64], transpose: bool) {
        let m = self.m;
        let mut one = |k: usize| {
            let h = &self.hv[k * m + k..k * m + m];
            let tail = &mut v[k..m];
            let dot: f64 = h.iter().zip(tail.iter()).map(|(a, b)| a * b).sum();
            let s = self.hbeta[k] * dot;
            for (x, a) in tail.iter_mut().zip(h) {
                *x -= s * a;
            }
        };
        if transpose {
            (0..self.rank).for_each(&mut one);
        } else {
            (0..self.rank).rev().for_each(&mut one);
        }
    }
}
