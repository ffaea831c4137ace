//! A primal–dual interior-point solver specialised to the force problem (MODEL.md §5.5),
//! warm-started from the previous frame.
//!
//! In: a [`ForceProblem`] (for the shoulder the 22 × 60 system of MODEL.md §5.2 with the bounds of
//! §5.3 and a separable objective of §5.5). Out: the same [`Solution`] as the Clarabel adapter
//! ([`crate::solve::solve_with`]), with [`Solution::solver`] = [`SolverKind::Fast`].
//!
//! # Structure exploited
//! The unknowns fall into three groups:
//! - **fixed** (`lower == upper`: ligaments, disabled muscles): moved to the right-hand side;
//! - **free** (no finite bound and no objective term: the 9 joint contact components of §5.1):
//!   they enter only linearly, so they are eliminated by a null-space step. With the
//!   column-pivoted Householder QR `Ã_F = Q [R; 0]` of their columns, the rows `Qᵀ (Ã x − b̃)`
//!   split into `R x_F + T x_B = c` (which gives `x_F` once `x_B` is known) and the reduced
//!   system `Ā x_B = b̄` with `m − rank(Ã_F)` rows (13 for the shoulder);
//! - **bounded** (the rest: 38 muscles, 2 scapulothoracic contacts, 8 stability coefficients).
//!
//! On the bounded unknowns the objective is separable with a diagonal Hessian `H`, so the Newton
//! system of the interior-point method reduces to the small Schur complement
//! `Ā D⁻¹ Āᵀ` (13 × 13 here), `D = H + Z_l S_l⁻¹ + Z_u S_u⁻¹`, factorised by Cholesky.
//!
//! # Interior-point method (Nocedal & Wright, *Numerical Optimization*, 2nd ed., 2006, §14.2
//! and §19.3; Mehrotra 1992)
//! The KKT conditions of `min f(x)` s.t. `Ā x = b̄`, `l ≤ x ≤ u` with multipliers `y`
//! (equalities), `z_l, z_u ≥ 0` (bounds) and slacks `s_l = x − l`, `s_u = u − x` are
//! `∇f − Āᵀy − z_l + z_u = 0`, `Ā x = b̄`, `S_l z_l = μ e`, `S_u z_u = μ e` with `μ → 0`.
//! Each iteration takes Mehrotra's predictor–corrector step on their linearisation, with the
//! centring parameter `σ = (μ_aff / μ)³`, and a common primal–dual step: 99.5 % of the step to
//! the boundary, halved until the residual norm of the perturbed KKT system falls (Boyd &
//! Vandenberghe, *Convex Optimization*, 2004, §11.7.3; the plain Newton step replaces the
//! corrector when that fails). The objective's Hessian is re-evaluated at every iterate. The
//! Newton system is solved with a small primal regularisation and iterative refinement, which
//! keeps the Schur complement well conditioned while the stability coefficients, which have no
//! curvature, sit inside their optimal face. With polishing (the default) the method stops at
//! [`POLISH_MU_TOL`]; otherwise at [`FAST_MU_TOL`] and [`FAST_DUAL_TOL`].
//!
//! # Polishing (active-set Newton)
//! The cubic stress `Σ (c_i x_i)³` has no curvature at `x_i = 0`, so an interior-point method
//! leaves a muscle whose optimum lies on its bound with a zero multiplier at
//! `x ≈ (μ / 3c³)^{1/3}`, several mN. The converged point is therefore refined as Clarabel's is
//! (`polish.rs`; OSQP's polishing, Stellato et al. 2020, §5): unknowns near a bound are pinned
//! there, the others take exact Newton steps on `∇f − Āᵀy = 0`, `Ā x = b̄` (a proximal term on
//! the unknowns without an objective term, whose optimum is not unique); a free unknown that
//! reaches a bound is pinned, a cubic one that Newton only halves on its way to 0 is snapped
//! onto it, and a pinned one whose multiplier has the wrong sign is released. The result is
//! kept only when it is a KKT point (stationarity and rows at rounding level, signs right) that
//! is no worse than the interior-point answer.
//!
//! # Warm start
//! A [`FastSolver`] keeps the last solution (`x`, `y`, `z_l`, `z_u`, in the problem's units;
//! MODEL.md §5.5: "the previous frame's solution may seed the next"). The next solve of a
//! problem with the same structure (same unknowns fixed, free and bounded) first runs the
//! polishing Newton method from it directly — the previous frame's active set is almost always
//! this frame's, so two to four Newton steps give this frame's KKT point. When that does not
//! give a KKT point within [`POLISH_WARM_STEPS`] steps, the interior-point method starts from the
//! previous solution moved into the interior (slacks at least [`WARM_SLACK`], complementarity
//! products at least [`WARM_MU`], scaled units), and from the cold start if that fails. Either
//! way the answer is the problem's optimum to the stopping tolerances; which path found it does
//! not matter beyond them.
//!
//! # Failure and infeasibility
//! When the iteration does not converge (iteration limit, stalled steps, or a diverging dual
//! that satisfies the Farkas conditions of an infeasible system), the phase-1 diagnosis of the
//! Clarabel path runs (`diagnose.rs`; the same call, so the same [`crate::solve::Infeasibility`]
//! rows): rows that cannot be met make the frame [`SolveStatus::Infeasible`]; otherwise the
//! frame falls back to the Clarabel adapter, whose answer is returned (with
//! [`Solution::solver`] = [`SolverKind::Clarabel`]). So every frame the Clarabel path finds
//! infeasible is found infeasible here too.
//!
//! # Memory
//! All buffers live in the [`FastSolver`] and are sized on the first solve of a given shape;
//! iterations allocate nothing. (The returned [`Solution`] owns its `x`.)

use nalgebra::DVector;

use super::conic::{solve_clarabel, Solution, SolveOptions, SolveStatus, SolverKind};
use super::diagnose::diagnose;
use super::problem::{ForceProblem, Objective, Scaling, SolveError};

/// Iteration limit of the interior-point method (the shoulder needs 8–20 cold, 0–5 warm).
pub const FAST_MAX_ITER: u32 = 80;

/// Stop when the mean complementarity `μ` (scaled units) falls below this.
pub const FAST_MU_TOL: f64 = 1e-13;

/// Stop when the scaled dual residual `‖∇f − Āᵀy − z_l + z_u‖∞` falls below this times
/// `1 + ‖∇f‖∞`. Tighter than the primal tolerance: small muscles have little curvature
/// (`6 c³ x`), so a dual residual δ moves them by δ / (6 c³ x).
pub const FAST_DUAL_TOL: f64 = 1e-12;

/// Warm start: smallest slack to a bound, in scaled units (the force scale).
pub const WARM_SLACK: f64 = 1e-4;

/// Warm start: smallest complementarity product `s · z`, in scaled units.
pub const WARM_MU: f64 = 1e-5;

/// Primal regularisation ρ added to `D` (scaled units): it bounds `D⁻¹` for unknowns without
/// curvature (the stability coefficients inside the optimal face), which keeps the Schur
/// complement well conditioned as μ → 0; iterative refinement removes its effect on the step.
const REGULARISATION: f64 = 1e-8;

/// Below this step the Mehrotra corrector is replaced by the plain Newton direction.
const MIN_CORRECTOR_STEP: f64 = 1e-3;

/// With polishing, the interior-point method stops when the mean complementarity is below this
/// (and the dual residual below [`POLISH_DUAL_TOL`]); the refinement finishes the job.
pub const POLISH_MU_TOL: f64 = 1e-10;

/// See [`POLISH_MU_TOL`].
pub const POLISH_DUAL_TOL: f64 = 1e-9;

/// Polishing has converged when the stationarity of the free unknowns and the rows' residual
/// (scaled units, relative to 1 + the gradient's and the right-hand side's size) are below this.
const POLISH_STATIONARITY: f64 = 1e-13;

/// Newton steps an active-set warm start may take before the interior-point method takes over.
pub const POLISH_WARM_STEPS: u32 = 12;

/// Polishing: the proximal weight (scaled units) on free unknowns without an objective term,
/// whose optimum is not unique; it changes the path, not the limit.
const POLISH_PROXIMAL: f64 = 1e-4;

/// Polishing snaps a cubic unknown onto a zero lower bound when Newton shrinks it by 40 % or
/// more while it is below this (scaled units).
const POLISH_SNAP: f64 = 1e-4;

/// Polishing releases a pinned unknown whose multiplier has the wrong sign by more than this
/// fraction of the largest gradient component. Tight, because a cubic term's gradient
/// `3 c³ x²` is tiny for small forces: at 1e-9 a muscle of a few mN could stay snapped to 0.
const POLISH_RELEASE: f64 = 1e-12;

/// Iterative refinement steps per Newton direction.
const REFINE_STEPS: usize = 2;

/// Fraction of the step to the boundary taken.
const STEP_FRACTION: f64 = 0.995;

/// Cold start: distance of the first iterate from a lower bound (scaled units), or half the box
/// when that is narrower.
const COLD_OFFSET: f64 = 0.5;

/// What an unknown is to the solver (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Role {
    Fixed,
    Free,
    Bounded,
}

/// Norms at the current iterate (scaled units).
struct Residuals {
    rp_norm: f64,
    rd_norm: f64,
    g_norm: f64,
    mu: f64,
}

/// How one run of the interior-point iteration ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Outcome {
    Converged,
    /// Diverging duals that satisfy the Farkas conditions.
    Infeasible,
    /// Iteration limit, stalled steps or a singular system.
    Failed,
}

/// A reusable, warm-starting interior-point solver (module docs). One per sequence of frames;
/// `Send`, so each worker thread can own one.
#[derive(Clone, Debug, Default)]
pub struct FastSolver {
    // Structure (the warm-start key).
    n: usize,
    m: usize,
    role: Vec<Role>,
    b_idx: Vec<usize>,
    f_idx: Vec<usize>,
    // Scaling: x = fs · x̃, rows × row_scale, objective / obj_scale.
    row_scale: Vec<f64>,
    fs: f64,
    obj_scale: f64,
    power: i32,
    // Bounded unknowns, scaled: objective coefficient c (0 = no term), bounds.
    coef: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    // Row-scaled columns: ab (m × nb) and af (m × nf), column-major; after the QR, rows
    // 0..rank of ab hold T and rows rank..m the reduced Ā; bt = Qᵀ b̃.
    ab: Vec<f64>,
    af: Vec<f64>,
    hv: Vec<f64>,
    hbeta: Vec<f64>,
    perm: Vec<usize>,
    rank: usize,
    bt: Vec<f64>,
    // Iterate on the bounded unknowns and the reduced rows.
    x: Vec<f64>,
    zl: Vec<f64>,
    zu: Vec<f64>,
    y: Vec<f64>,
    // Work (bounded unknowns).
    grad: Vec<f64>,
    hess: Vec<f64>,
    d: Vec<f64>,
    rd: Vec<f64>,
    rx: Vec<f64>,
    rcl: Vec<f64>,
    rcu: Vec<f64>,
    dx: Vec<f64>,
    dzl: Vec<f64>,
    dzu: Vec<f64>,
    dx_aff: Vec<f64>,
    dzl_aff: Vec<f64>,
    dzu_aff: Vec<f64>,
    dreg: Vec<f64>,
    e1: Vec<f64>,
    ddx: Vec<f64>,
    aty: Vec<f64>,
    atdy: Vec<f64>,
    // Polishing: -1 pinned at the lower bound, +1 at the upper, 0 free; released unknowns are
    // not snapped again; the interior-point answer is kept to fall back on.
    pin: Vec<i8>,
    released: Vec<bool>,
    x_ipm: Vec<f64>,
    zl_ipm: Vec<f64>,
    zu_ipm: Vec<f64>,
    y_ipm: Vec<f64>,
    // Work (rows).
    rp: Vec<f64>,
    rhs: Vec<f64>,
    dy: Vec<f64>,
    e2: Vec<f64>,
    ddy: Vec<f64>,
    adx: Vec<f64>,
    schur: Vec<f64>,
    tmp_m: Vec<f64>,
    rhs_m: Vec<f64>,
    size_m: Vec<f64>,
    // Warm start, in the problem's units (length n, n, n, m).
    warm: bool,
    warm_x: Vec<f64>,
    warm_zl: Vec<f64>,
    warm_zu: Vec<f64>,
    warm_y: Vec<f64>,
    /// Iterations of the last solve.
    last_iterations: u32,
    /// Polishing Newton steps of the last solve.
    last_polish_steps: u32,
    /// Whether the last solve started warm.
    last_warm: bool,
}

/// Objective term `|c x|^p`: (value, first, second derivative) in x.
#[inline]
fn term(c: f64, x: f64, p: i32) -> (f64, f64, f64) {
    if c == 0.0 {
        return (0.0, 0.0, 0.0);
    }
    let s = c * x;
    if p == 3 {
        let a = s.abs();
        (a * a * a, 3.0 * c * s * a, 6.0 * c * c * a)
    } else {
        (s * s, 2.0 * c * s, 2.0 * c * c)
    }
}

/// Resize without keeping contents when the length changes (no allocation when it does not grow).
fn fit<T: Clone + Default>(v: &mut Vec<T>, len: usize) {
    v.clear();
    v.resize(len, T::default());
}

/// In-place Cholesky `S = L Lᵀ` of a column-major `k × k` matrix (lower triangle used).
/// False when a pivot is not positive.
fn cholesky(s: &mut [f64], k: usize) -> bool {
    for j in 0..k {
        let mut djj = s[j * k + j];
        for p in 0..j {
            djj -= s[p * k + j] * s[p * k + j];
        }
        if !(djj > 0.0 && djj.is_finite()) {
            return false;
        }
        let ljj = djj.sqrt();
        s[j * k + j] = ljj;
        for i in j + 1..k {
            let mut v = s[j * k + i];
            for p in 0..j {
                v -= s[p * k + i] * s[p * k + j];
            }
            s[j * k + i] = v / ljj;
        }
    }
    true
}

/// Solves `L Lᵀ v = rhs` in place with the factor from [`cholesky`].
fn cholesky_solve(l: &[f64], k: usize, v: &mut [f64]) {
    for i in 0..k {
        let mut t = v[i];
        for p in 0..i {
            t -= l[p * k + i] * v[p];
        }
        v[i] = t / l[i * k + i];
    }
    for i in (0..k).rev() {
        let mut t = v[i];
        for p in i + 1..k {
            t -= l[i * k + p] * v[p];
        }
        v[i] = t / l[i * k + i];
    }
}

/// The regularised reduced Newton system `(D + ρ) Δx − Āᵀ Δy = r₁`, `Ā Δx = r₂`, solved through
/// the factorised Schur complement `Ā (D + ρ)⁻¹ Āᵀ`.
struct Kkt<'a> {
    ab: &'a [f64],
    m: usize,
    r0: usize,
    mr: usize,
    dreg: &'a [f64],
    schur: &'a [f64],
}

impl Kkt<'_> {
    /// `Δy = S⁻¹ (r₂ − Ā (D + ρ)⁻¹ r₁)`, `Δx = (D + ρ)⁻¹ (r₁ + Āᵀ Δy)`.
    fn solve(&self, r1: &[f64], r2: &[f64], dx: &mut [f64], dy: &mut [f64]) {
        let (m, r0, mr) = (self.m, self.r0, self.mr);
        dy.copy_from_slice(r2);
        for (c, &d) in self.dreg.iter().enumerate() {
            let w = r1[c] / d;
            let col = &self.ab[c * m + r0..c * m + m];
            for (h, a) in dy.iter_mut().zip(col) {
                *h -= a * w;
            }
        }
        if mr > 0 {
            cholesky_solve(self.schur, mr, dy);
        }
        for (c, &d) in self.dreg.iter().enumerate() {
            let col = &self.ab[c * m + r0..c * m + m];
            let aty: f64 = col.iter().zip(dy.iter()).map(|(a, y)| a * y).sum();
            dx[c] = (r1[c] + aty) / d;
        }
    }
}

impl FastSolver {
    /// An empty solver; buffers are sized on the first solve.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forget the warm start: the next solve starts cold.
    pub fn reset(&mut self) {
        self.warm = false;
    }

    /// Whether the next solve of a problem with the same structure would start warm.
    pub fn has_warm_start(&self) -> bool {
        self.warm
    }

    /// Interior-point iterations of the last solve (0 when the active-set warm start sufficed).
    pub fn last_iterations(&self) -> u32 {
        self.last_iterations
    }

    /// Polishing (active-set Newton) steps of the last solve, warm start included.
    pub fn last_polish_steps(&self) -> u32 {
        self.last_polish_steps
    }

    /// Whether the last solve started from the previous solution.
    pub fn last_started_warm(&self) -> bool {
        self.last_warm
    }

    /// Validates and solves one problem, warm-started from the previous solve when the structure
    /// matches (module docs). `Err` only for refused input, as for
    /// [`crate::solve::solve_with`]; `options.max_iter` caps the iterations together with
    /// [`FAST_MAX_ITER`], `options.tol` is the feasibility tolerance of the scaled problem.
    pub fn solve(
        &mut self,
        problem: &ForceProblem,
        options: &SolveOptions,
    ) -> Result<Solution, SolveError> {
        problem.validate()?;
        let same_structure = self.setup(problem);
        self.last_warm = self.warm && same_structure;
        self.last_iterations = 0;
        self.last_polish_steps = 0;
        if self.last_warm && options.polish {
            // Active-set warm start: the previous frame's active set and solution, refined by
            // the polishing Newton method; its answer is a KKT point or it is not taken.
            self.warm_point(false);
            if self.polish(options, true) {
                let mut solution = self.finish(problem);
                solution.polished = true;
                self.save_warm();
                return Ok(solution);
            }
        }
        if self.last_warm {
            self.warm_point(true);
        } else {
            self.cold_point();
        }
        // With polishing, the interior-point method stops at the looser tolerances and the
        // active-set Newton refinement finishes; without it (or when the refinement is not
        // kept) the method goes on to the tight ones.
        let first = if options.polish {
            (POLISH_MU_TOL, POLISH_DUAL_TOL)
        } else {
            (FAST_MU_TOL, FAST_DUAL_TOL)
        };
        let mut outcome = self.iterate(options, first);
        if outcome == Outcome::Failed && self.last_warm {
            // A warm start that went wrong must not decide the frame: retry cold.
            self.cold_point();
            outcome = self.iterate(options, first);
        }
        let mut polished = false;
        if outcome == Outcome::Converged && options.polish {
            polished = self.polish(options, false);
            if !polished {
                outcome = self.iterate(options, (FAST_MU_TOL, FAST_DUAL_TOL));
            }
        }
        if outcome == Outcome::Converged {
            let mut solution = self.finish(problem);
            solution.polished = polished;
            self.save_warm();
            return Ok(solution);
        }
        self.warm = false;
        self.fallback(problem, options)
    }

    /// Phase-1 diagnosis, then Clarabel when the rows can all be met (module docs).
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
                        iterations: self.last_iterations,
                        residual_inf_norm,
                        relative_residual,
                        infeasibility: Some(infeasibility),
                        solver: SolverKind::Fast,
                    });
                }
            }
        }
        solve_clarabel(problem, options)
    }

    /// Classifies the unknowns, scales the problem and eliminates the free unknowns. Returns
    /// whether the structure equals that of the previous solve.
    fn setup(&mut self, problem: &ForceProblem) -> bool {
        let (m, n) = problem.a.shape();
        let (weights, indices, power): (&[(usize, f64)], &[usize], i32) = match &problem.objective {
            Objective::CubicStress { weights } => (weights, &[], 3),
            Objective::SquaredStress { weights } => (weights, &[], 2),
            Objective::SquaredForce { indices } => (&[], indices, 2),
        };
        // Objective weight per unknown (0 = none), kept in `tmp` (length n) for the moment.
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
        self.householder_qr(m, nf, nb);
        let mr = m - self.rank;
        fit(&mut self.schur, mr * mr);
        fit(&mut self.x, nb);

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
                for (o, w) in self.schur[jj * mr + jj..jj * mr + mr]
                    .iter_mut()
                    .zip(&col[jj..])
                {
                    *o += v * w;
                }
            }
        }
        let trace: f64 = (0..mr).map(|k| self.schur[k * mr + k]).sum();
        for k in 0..mr {
            self.schur[k * mr + k] += 1e-12 * trace.max(f64::MIN_POSITIVE);
        }
        fit(&mut self.tmp_m, m);
        let mut force_scale = 0.0f64;
        let mut stress_scale = 0.0f64;
        if cholesky(&mut self.schur, mr) {
            let w = &mut self.tmp_m[..mr];
            w.copy_from_slice(&self.bt[r0..m]);
            cholesky_solve(&self.schur, mr, w);
            for c in 0..nb {
                let col = &self.ab[c * m + r0..c * m + m];
                let xc: f64 = col.iter().zip(w.iter()).map(|(a, w)| a * w).sum();
                self.x[c] = xc;
                force_scale = force_scale.max(xc.abs());
                stress_scale = stress_scale.max((self.coef[self.b_idx[c]] * xc).abs());
            }
            let mut t = std::mem::take(&mut self.tmp_m);
            self.free_from_bounded(&mut t);
            force_scale = t[..r0].iter().fold(force_scale, |acc, v| acc.max(v.abs()));
            self.tmp_m = t;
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

        let mr = m - self.rank;
        for v in [
            &mut self.zl,
            &mut self.zu,
            &mut self.grad,
            &mut self.hess,
            &mut self.d,
            &mut self.rd,
            &mut self.rx,
            &mut self.rcl,
            &mut self.rcu,
            &mut self.dx,
            &mut self.dzl,
            &mut self.dzu,
            &mut self.dx_aff,
            &mut self.dzl_aff,
            &mut self.dzu_aff,
            &mut self.dreg,
            &mut self.e1,
            &mut self.ddx,
            &mut self.aty,
            &mut self.atdy,
            &mut self.x_ipm,
            &mut self.zl_ipm,
            &mut self.zu_ipm,
        ] {
            fit(v, nb);
        }
        for v in [
            &mut self.y,
            &mut self.rp,
            &mut self.rhs,
            &mut self.dy,
            &mut self.e2,
            &mut self.ddy,
            &mut self.adx,
            &mut self.y_ipm,
        ] {
            fit(v, mr);
        }
        fit(&mut self.pin, nb);
        fit(&mut self.released, nb);
        same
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
    /// unknowns in `self.x`: `R x_F = c − T x_B` by back substitution, into `t[..rank]` in the
    /// pivoted order (`t[k]` is free unknown `f_idx[perm[k]]`; those beyond the rank are 0).
    fn free_from_bounded(&self, t: &mut Vec<f64>) {
        let (m, r) = (self.m, self.rank);
        fit(t, m);
        t[..r].copy_from_slice(&self.bt[..r]);
        for c in 0..self.x.len() {
            let xc = self.x[c];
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
    fn apply_q(&self, v: &mut [f64], transpose: bool) {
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

    /// Cold start: each bounded unknown [`COLD_OFFSET`] inside its bound (half the box when
    /// narrower), `z = 1 / s`, `y = 0`.
    fn cold_point(&mut self) {
        for c in 0..self.x.len() {
            let (l, u) = (self.lo[c], self.hi[c]);
            let x = match (l.is_finite(), u.is_finite()) {
                (true, true) => l + COLD_OFFSET.min(0.5 * (u - l)),
                (true, false) => l + COLD_OFFSET,
                (false, true) => u - COLD_OFFSET,
                (false, false) => 0.0,
            };
            self.x[c] = x;
            self.zl[c] = if l.is_finite() { 1.0 / (x - l) } else { 0.0 };
            self.zu[c] = if u.is_finite() { 1.0 / (u - x) } else { 0.0 };
        }
        self.y.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Warm start from the saved solution (module docs).
    fn warm_point(&mut self, interior: bool) {
        let fs = self.fs;
        // z̃ = z · fs / obj_scale (the scaled objective's gradient is fs / obj_scale · ∇f).
        let zscale = fs / self.obj_scale;
        for (c, &j) in self.b_idx.iter().enumerate() {
            let (l, u) = (self.lo[c], self.hi[c]);
            let mut x = self.warm_x[j] / fs;
            let (mut zl, mut zu) = (self.warm_zl[j] * zscale, self.warm_zu[j] * zscale);
            if interior {
                let gap = WARM_SLACK.min(0.25 * (u - l));
                if l.is_finite() {
                    x = x.max(l + gap);
                    zl = zl.max(WARM_MU / (x - l));
                }
                if u.is_finite() {
                    x = x.min(u - gap);
                    zu = zu.max(WARM_MU / (u - x));
                }
            } else {
                x = x.clamp(l, u);
            }
            self.x[c] = x;
            self.zl[c] = if l.is_finite() { zl } else { 0.0 };
            self.zu[c] = if u.is_finite() { zu } else { 0.0 };
        }
        // y: unscaled y_k = row_scale_k · y̆_k · obj_scale / fs, then ȳ = (Qᵀ y̆)[rank..].
        let m = self.m;
        let mut t = std::mem::take(&mut self.tmp_m);
        fit(&mut t, m);
        for ((t, y), rs) in t.iter_mut().zip(&self.warm_y).zip(&self.row_scale) {
            *t = y * zscale / rs;
        }
        self.apply_q(&mut t, true);
        let r = self.rank;
        self.y.copy_from_slice(&t[r..m]);
        self.tmp_m = t;
    }

    /// The Mehrotra predictor–corrector iteration (module docs) from the current point.
    fn iterate(&mut self, options: &SolveOptions, (mu_tol, dual_tol): (f64, f64)) -> Outcome {
        let nb = self.x.len();
        let tol = options.tol;
        let max_iter = options.max_iter.min(FAST_MAX_ITER);
        let nc = (0..nb)
            .map(|c| usize::from(self.lo[c].is_finite()) + usize::from(self.hi[c].is_finite()))
            .sum::<usize>()
            .max(1) as f64;
        let b_norm = self.bt[self.rank..]
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        let mut stalled = 0;
        for iter in 0..=max_iter {
            let r = self.residuals(nc);
            if r.rp_norm <= tol * (1.0 + b_norm)
                && r.rd_norm <= dual_tol * (1.0 + r.g_norm)
                && r.mu <= mu_tol
            {
                return Outcome::Converged;
            }
            if iter == max_iter {
                break;
            }
            if self.farkas(r.g_norm) {
                return Outcome::Infeasible;
            }
            self.last_iterations += 1;

            // D = H + Z_l / S_l + Z_u / S_u and the Schur complement Ā (D + ρ)⁻¹ Āᵀ.
            for c in 0..nb {
                let mut d = self.hess[c];
                if self.lo[c].is_finite() {
                    d += self.zl[c] / (self.x[c] - self.lo[c]);
                }
                if self.hi[c].is_finite() {
                    d += self.zu[c] / (self.hi[c] - self.x[c]);
                }
                self.d[c] = d;
                self.dreg[c] = d + REGULARISATION;
            }
            if !self.factor_schur() {
                return Outcome::Failed;
            }

            // Predictor (affine scaling): complementarity targets 0.
            self.complementarity_targets(0.0, false);
            self.direction(false);
            let alpha_aff = self.step_to_boundary().min(1.0);
            let mut comp_aff = 0.0;
            for c in 0..nb {
                if self.lo[c].is_finite() {
                    comp_aff += (self.x[c] - self.lo[c] + alpha_aff * self.dx[c])
                        * (self.zl[c] + alpha_aff * self.dzl[c]);
                }
                if self.hi[c].is_finite() {
                    comp_aff += (self.hi[c] - self.x[c] - alpha_aff * self.dx[c])
                        * (self.zu[c] + alpha_aff * self.dzu[c]);
                }
            }
            let sigma = if r.mu > 0.0 {
                (comp_aff / nc / r.mu).clamp(0.0, 1.0).powi(3)
            } else {
                0.0
            };
            let target = sigma * r.mu;
            // Corrector: centring σμ and the second-order term of the predictor.
            self.dx_aff.copy_from_slice(&self.dx);
            self.dzl_aff.copy_from_slice(&self.dzl);
            self.dzu_aff.copy_from_slice(&self.dzu);
            self.complementarity_targets(target, true);
            self.direction(true);
            let mut alpha = self.line_search(target);
            if alpha < MIN_CORRECTOR_STEP {
                // The corrector does not reduce the residual: take the plain Newton step for
                // the same target (a descent direction of the residual norm).
                self.complementarity_targets(target, false);
                self.direction(true);
                alpha = self.line_search(target);
            }
            if !alpha.is_finite()
                || self.dx.iter().any(|v| !v.is_finite())
                || self.dy.iter().any(|v| !v.is_finite())
            {
                return Outcome::Failed;
            }
            for c in 0..nb {
                self.x[c] += alpha * self.dx[c];
                self.zl[c] += alpha * self.dzl[c];
                self.zu[c] += alpha * self.dzu[c];
            }
            for (y, dy) in self.y.iter_mut().zip(&self.dy) {
                *y += alpha * dy;
            }
            // Tiny steps many times over: the method has stalled.
            if alpha < 1e-8 {
                stalled += 1;
                if stalled >= 5 {
                    return Outcome::Failed;
                }
            } else {
                stalled = 0;
            }
        }
        Outcome::Failed
    }

    /// Objective derivatives, dual residual `r_d`, primal residual `r_p` and `Āᵀy` at the
    /// current point.
    fn residuals(&mut self, nc: f64) -> Residuals {
        let nb = self.x.len();
        let (m, r0) = (self.m, self.rank);
        let p = self.power;
        let mut out = Residuals {
            rp_norm: 0.0,
            rd_norm: 0.0,
            g_norm: 0.0,
            mu: 0.0,
        };
        for (r, b) in self.rp.iter_mut().zip(&self.bt[r0..]) {
            *r = -b;
        }
        let mut comp = 0.0;
        for c in 0..nb {
            let (_, g, h) = term(self.coef[c], self.x[c], p);
            self.grad[c] = g;
            self.hess[c] = h;
            out.g_norm = out.g_norm.max(g.abs());
            let col = &self.ab[c * m + r0..c * m + m];
            let aty: f64 = col.iter().zip(&self.y).map(|(a, y)| a * y).sum();
            self.aty[c] = aty;
            let rd = g - aty - self.zl[c] + self.zu[c];
            self.rd[c] = rd;
            out.rd_norm = out.rd_norm.max(rd.abs());
            let xc = self.x[c];
            for (r, a) in self.rp.iter_mut().zip(col) {
                *r += a * xc;
            }
            if self.lo[c].is_finite() {
                comp += (xc - self.lo[c]) * self.zl[c];
            }
            if self.hi[c].is_finite() {
                comp += (self.hi[c] - xc) * self.zu[c];
            }
        }
        out.rp_norm = self.rp.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        out.mu = comp / nc;
        out
    }

    /// Farkas: a large dual ray with `Āᵀy + z_l − z_u ≈ 0` and `b̄ᵀy + lᵀz_l − uᵀz_u > 0`
    /// proves that no x meets the rows within the bounds (needs [`FastSolver::residuals`]).
    fn farkas(&self, g_norm: f64) -> bool {
        let nb = self.x.len();
        let mut big = self.y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let mut ray = 0.0f64;
        for c in 0..nb {
            big = big.max(self.zl[c]).max(self.zu[c]);
            ray = ray.max((self.aty[c] + self.zl[c] - self.zu[c]).abs());
        }
        if !(big > 1e8 * (1.0 + g_norm) && ray <= 1e-6 * big) {
            return false;
        }
        let mut value: f64 = self
            .y
            .iter()
            .zip(&self.bt[self.rank..])
            .map(|(y, b)| y * b)
            .sum();
        for c in 0..nb {
            if self.lo[c].is_finite() {
                value += self.lo[c] * self.zl[c];
            }
            if self.hi[c].is_finite() {
                value -= self.hi[c] * self.zu[c];
            }
        }
        value > 1e-6 * big
    }

    /// Complementarity right-hand sides `τ − s z` (minus the predictor's `Δs Δz` when
    /// `second_order`) in `rcl`, `rcu`.
    fn complementarity_targets(&mut self, target: f64, second_order: bool) {
        for c in 0..self.x.len() {
            self.rcl[c] = if self.lo[c].is_finite() {
                let mut v = target - (self.x[c] - self.lo[c]) * self.zl[c];
                if second_order {
                    v -= self.dx_aff[c] * self.dzl_aff[c];
                }
                v
            } else {
                0.0
            };
            self.rcu[c] = if self.hi[c].is_finite() {
                let mut v = target - (self.hi[c] - self.x[c]) * self.zu[c];
                if second_order {
                    // Δs_u = −Δx.
                    v += self.dx_aff[c] * self.dzu_aff[c];
                }
                v
            } else {
                0.0
            };
        }
    }

    /// Backtracking on the residual norm of the perturbed KKT system (Boyd & Vandenberghe,
    /// *Convex Optimization*, 2004, §11.7.3): from 99.5 % of the step to the boundary, halve α
    /// until `‖F_τ(w + α Δw)‖ ≤ (1 − 0.01 α) ‖F_τ(w)‖` with the complementarity target τ.
    /// Returns the accepted α, or the last one tried when none was accepted (then below
    /// [`MIN_CORRECTOR_STEP`]).
    /// Needs `atdy`, `adx` from [`FastSolver::direction`] with `refine`.
    fn line_search(&mut self, target: f64) -> f64 {
        let phi0 = self.merit(0.0, target);
        let mut alpha = (STEP_FRACTION * self.step_to_boundary()).min(1.0);
        while alpha >= MIN_CORRECTOR_STEP * 0.5 {
            let phi = self.merit(alpha, target);
            let limit = 1.0 - 0.01 * alpha;
            if phi <= limit * limit * phi0 {
                return alpha;
            }
            alpha *= 0.5;
        }
        alpha
    }

    /// `‖F_τ‖²` at `w + α Δw`: dual residual, primal residual and complementarity `s z − τ`.
    fn merit(&self, alpha: f64, target: f64) -> f64 {
        let p = self.power;
        let mut phi = 0.0;
        for c in 0..self.x.len() {
            let x = self.x[c] + alpha * self.dx[c];
            let zl = self.zl[c] + alpha * self.dzl[c];
            let zu = self.zu[c] + alpha * self.dzu[c];
            let (_, g, _) = term(self.coef[c], x, p);
            let rd = g - self.aty[c] - alpha * self.atdy[c] - zl + zu;
            phi += rd * rd;
            if self.lo[c].is_finite() {
                let v = (x - self.lo[c]) * zl - target;
                phi += v * v;
            }
            if self.hi[c].is_finite() {
                let v = (self.hi[c] - x) * zu - target;
                phi += v * v;
            }
        }
        for (r, a) in self.rp.iter().zip(&self.adx) {
            let v = r + alpha * a;
            phi += v * v;
        }
        phi
    }

    /// Active-set Newton refinement of the converged point (as `polish.rs` does for Clarabel;
    /// OSQP's polishing, Stellato et al. 2020, §5): the unknowns with an objective term are
    /// pinned at a bound or free with their exact curvature (no barrier); those without one
    /// (stability coefficients, scapulothoracic contacts, whose optimum is not unique) keep the
    /// final barrier. Newton's method on `∇φ − Āᵀy = 0`, `Ā x = b̄` then: a free unknown that
    /// crosses a bound is pinned there; a cubic one that Newton only halves on its way to 0
    /// (x − 3x²/6x = x/2: an optimum on the bound with a zero multiplier) is snapped onto it;
    /// a pinned one whose multiplier has the wrong sign is released. The refined point is kept
    /// when it meets the rows as well and does not raise the objective; otherwise the
    /// interior-point answer stays. Returns whether the refined point was kept.
    fn polish(&mut self, options: &SolveOptions, from_warm: bool) -> bool {
        let nb = self.x.len();
        let p = self.power;
        self.x_ipm.copy_from_slice(&self.x);
        self.zl_ipm.copy_from_slice(&self.zl);
        self.zu_ipm.copy_from_slice(&self.zu);
        self.y_ipm.copy_from_slice(&self.y);
        let objective = |x: &[f64], coef: &[f64]| -> f64 {
            x.iter().zip(coef).map(|(&x, &c)| term(c, x, p).0).sum()
        };
        let obj0 = objective(&self.x, &self.coef);
        let b_norm = self.bt[self.rank..]
            .iter()
            .fold(0.0f64, |a, v| a.max(v.abs()));
        // (The mean complementarity, which needs the number of bounds, is not used here.)
        let nc = 1.0;
        let rp0 = self.residuals(nc).rp_norm;
        // Start: unknowns nearer their bound than their multiplier is to zero are pinned.
        for c in 0..nb {
            self.released[c] = false;
            self.pin[c] = 0;
            if self.lo[c].is_finite() && self.x[c] - self.lo[c] <= self.zl[c] {
                self.pin[c] = -1;
                self.x[c] = self.lo[c];
            } else if self.hi[c].is_finite() && self.hi[c] - self.x[c] <= self.zu[c] {
                self.pin[c] = 1;
                self.x[c] = self.hi[c];
            }
        }
        let mut converged = false;
        // From a warm start the active set may be far off; then the interior-point method is
        // the better tool, so the budget is small.
        let mut budget = if from_warm { POLISH_WARM_STEPS } else { 120 };
        'rounds: for _round in 0..12 {
            converged = false;
            let mut changed = true;
            for _newton in 0..30 {
                // Stationarity on the free unknowns and the rows: converged once they are at
                // rounding level with an unchanged active set.
                let r = self.residuals(nc);
                let mut stationarity = 0.0f64;
                for c in 0..nb {
                    let (d, rd) = if self.pin[c] != 0 {
                        (f64::INFINITY, 0.0)
                    } else if self.coef[c] != 0.0 {
                        (self.hess[c], self.grad[c] - self.aty[c])
                    } else {
                        // No curvature: a proximal term keeps the step defined.
                        (POLISH_PROXIMAL, -self.aty[c])
                    };
                    stationarity = stationarity.max(rd.abs());
                    self.d[c] = d;
                    self.dreg[c] = d + REGULARISATION;
                    self.rd[c] = rd;
                    self.rcl[c] = 0.0;
                    self.rcu[c] = 0.0;
                }
                if !changed
                    && stationarity <= POLISH_STATIONARITY * (1.0 + r.g_norm)
                    && r.rp_norm <= POLISH_STATIONARITY * (1.0 + b_norm)
                {
                    converged = true;
                    break;
                }
                if budget == 0 {
                    break 'rounds;
                }
                budget -= 1;
                self.last_polish_steps += 1;
                if !self.factor_schur() {
                    break 'rounds;
                }
                self.direction(true);
                // Full Newton steps; an unknown that reaches a bound is pinned there.
                let alpha = 1.0;
                let mut biggest = 0.0f64;
                changed = false;
                for c in 0..nb {
                    if self.pin[c] != 0 {
                        continue;
                    }
                    let before = self.x[c];
                    let after = before + self.dx[c];
                    biggest = biggest.max(self.dx[c].abs());
                    self.x[c] = after;
                    let (l, u) = (self.lo[c], self.hi[c]);
                    if after <= l {
                        self.x[c] = l;
                        self.pin[c] = -1;
                        changed = true;
                    } else if after >= u {
                        self.x[c] = u;
                        self.pin[c] = 1;
                        changed = true;
                    } else if p == 3
                        && self.coef[c] != 0.0
                        && l == 0.0
                        && !self.released[c]
                        && after < POLISH_SNAP
                        && after <= 0.6 * before
                    {
                        self.x[c] = 0.0;
                        self.pin[c] = -1;
                        changed = true;
                    }
                }
                for (y, dy) in self.y.iter_mut().zip(&self.dy) {
                    *y += alpha * dy;
                }
                if !biggest.is_finite() {
                    break 'rounds;
                }
            }
            if !converged {
                break;
            }
            // Multipliers of the pinned unknowns: z = g − Āᵀy must be ≥ 0 at a lower bound and
            // ≤ 0 at an upper bound; release the worst offender.
            self.residuals(nc);
            let scale = self.grad.iter().fold(1e-300f64, |a, g| a.max(g.abs()));
            let mut worst: Option<(usize, f64)> = None;
            for c in 0..nb {
                let z = self.grad[c] - self.aty[c];
                let wrong = match self.pin[c] {
                    -1 => -z,
                    1 => z,
                    _ => 0.0,
                };
                if wrong > POLISH_RELEASE * scale && worst.is_none_or(|(_, w)| wrong > w) {
                    worst = Some((c, wrong));
                }
            }
            match worst {
                Some((c, _)) => {
                    self.pin[c] = 0;
                    self.released[c] = true;
                    converged = false;
                }
                None => break,
            }
        }
        let r = self.residuals(nc);
        // The KKT conditions at the refined point: stationarity on the free unknowns (the
        // signs on the pinned ones were checked above), the rows, the bounds (by construction).
        let mut stationarity = 0.0f64;
        for c in 0..nb {
            if self.pin[c] == 0 {
                stationarity = stationarity.max((self.grad[c] - self.aty[c]).abs());
            }
        }
        let kkt = converged
            && stationarity <= POLISH_DUAL_TOL * (1.0 + r.g_norm)
            && r.rp_norm <= options.tol * (1.0 + b_norm);
        let keep = if from_warm {
            kkt
        } else {
            let obj = objective(&self.x, &self.coef);
            kkt && r.rp_norm <= rp0.max(options.tol * (1.0 + b_norm))
                && obj <= obj0 + 1e-9 * obj0.abs().max(f64::MIN_POSITIVE)
        };
        if keep {
            // Multipliers for the next warm start.
            for c in 0..nb {
                let z = self.grad[c] - self.aty[c];
                let (zl, zu) = match self.pin[c] {
                    -1 => (z.max(0.0), 0.0),
                    1 => (0.0, (-z).max(0.0)),
                    _ => (0.0, 0.0),
                };
                self.zl[c] = zl;
                self.zu[c] = zu;
            }
        } else {
            self.x.copy_from_slice(&self.x_ipm);
            self.zl.copy_from_slice(&self.zl_ipm);
            self.zu.copy_from_slice(&self.zu_ipm);
            self.y.copy_from_slice(&self.y_ipm);
        }
        keep
    }

    /// Forms and factorises `Ā D⁻¹ Āᵀ` in `schur`, with a small diagonal regularisation when a
    /// pivot fails (rows that are nearly dependent on the inactive unknowns).
    fn factor_schur(&mut self) -> bool {
        let mr = self.y.len();
        if mr == 0 {
            return true;
        }
        let m = self.m;
        let r0 = self.rank;
        let mut reg = 0.0;
        for _attempt in 0..6 {
            self.schur.iter_mut().for_each(|v| *v = 0.0);
            for (col, &d) in self.ab.chunks_exact(m).zip(&self.dreg) {
                let w = 1.0 / d;
                if w == 0.0 {
                    continue; // pinned (polishing)
                }
                let col = &col[r0..];
                // Lower triangle, column j: S[j.., j] += w · a[j..] · a[j].
                for (j, out) in self.schur.chunks_exact_mut(mr).enumerate() {
                    let aj = col[j] * w;
                    if aj == 0.0 {
                        continue;
                    }
                    for (o, a) in out[j..].iter_mut().zip(&col[j..]) {
                        *o += a * aj;
                    }
                }
            }
            let big = (0..mr).fold(0.0f64, |a, k| a.max(self.schur[k * mr + k]));
            for k in 0..mr {
                self.schur[k * mr + k] += reg * big;
            }
            if cholesky(&mut self.schur, mr) {
                return true;
            }
            reg = if reg == 0.0 { 1e-14 } else { reg * 100.0 };
        }
        false
    }

    /// The Newton direction for the complementarity targets in `rcl`, `rcu` (module docs):
    /// `r_x = −r_d + r_cl / s_l − r_cu / s_u`, then `(Δx, Δy)` from
    /// `D Δx − Āᵀ Δy = r_x`, `Ā Δx = −r_p` (regularised solve), then
    /// `Δz_l = (r_cl − z_l Δx) / s_l`, `Δz_u = (r_cu + z_u Δx) / s_u`.
    ///
    /// With `refine`, up to [`REFINE_STEPS`] steps of iterative refinement against the
    /// unregularised system follow while its residual is above rounding level, and `atdy`,
    /// `adx` are left holding `Āᵀ Δy` and `Ā Δx` for the line search.
    fn direction(&mut self, refine: bool) {
        let nb = self.x.len();
        let mr = self.y.len();
        let m = self.m;
        let r0 = self.rank;
        let mut scale = 0.0f64;
        for c in 0..nb {
            // (Zero targets, as in polishing, add nothing, also at a bound.)
            let mut r = -self.rd[c];
            if self.rcl[c] != 0.0 {
                r += self.rcl[c] / (self.x[c] - self.lo[c]);
            }
            if self.rcu[c] != 0.0 {
                r -= self.rcu[c] / (self.hi[c] - self.x[c]);
            }
            self.rx[c] = r;
            scale = scale.max(r.abs());
        }
        for (h, r) in self.rhs.iter_mut().zip(&self.rp) {
            *h = -r;
            scale = scale.max(r.abs());
        }
        let kkt = Kkt {
            ab: &self.ab,
            m,
            r0,
            mr,
            dreg: &self.dreg,
            schur: &self.schur,
        };
        kkt.solve(&self.rx, &self.rhs, &mut self.dx, &mut self.dy);
        if refine {
            for step in 0..=REFINE_STEPS {
                // Āᵀ Δy, Ā Δx and the residuals of the unregularised system.
                self.adx.iter_mut().for_each(|v| *v = 0.0);
                let mut err = 0.0f64;
                for c in 0..nb {
                    let col = &self.ab[c * m + r0..c * m + m];
                    let aty: f64 = col.iter().zip(&self.dy).map(|(a, y)| a * y).sum();
                    self.atdy[c] = aty;
                    // Pinned unknowns (D = ∞, polishing) do not move: no residual.
                    let e = if self.d[c].is_finite() {
                        self.rx[c] - (self.d[c] * self.dx[c] - aty)
                    } else {
                        0.0
                    };
                    self.e1[c] = e;
                    err = err.max(e.abs());
                    let xc = self.dx[c];
                    for (r, a) in self.adx.iter_mut().zip(col) {
                        *r += a * xc;
                    }
                }
                for k in 0..mr {
                    let e = self.rhs[k] - self.adx[k];
                    self.e2[k] = e;
                    err = err.max(e.abs());
                }
                if step == REFINE_STEPS || err <= 1e-14 * scale {
                    break;
                }
                kkt.solve(&self.e1, &self.e2, &mut self.ddx, &mut self.ddy);
                for c in 0..nb {
                    self.dx[c] += self.ddx[c];
                }
                for k in 0..mr {
                    self.dy[k] += self.ddy[k];
                }
            }
        }
        for c in 0..nb {
            let dx = self.dx[c];
            self.dzl[c] = if self.lo[c].is_finite() {
                (self.rcl[c] - self.zl[c] * dx) / (self.x[c] - self.lo[c])
            } else {
                0.0
            };
            self.dzu[c] = if self.hi[c].is_finite() {
                (self.rcu[c] + self.zu[c] * dx) / (self.hi[c] - self.x[c])
            } else {
                0.0
            };
        }
    }

    /// The largest α ≤ 1/STEP_FRACTION… the largest α with every slack and multiplier ≥ 0 along
    /// the current direction (∞ when nothing blocks).
    fn step_to_boundary(&self) -> f64 {
        let mut alpha = f64::INFINITY;
        for c in 0..self.x.len() {
            let dx = self.dx[c];
            if self.lo[c].is_finite() {
                if dx < 0.0 {
                    alpha = alpha.min(-(self.x[c] - self.lo[c]) / dx);
                }
                if self.dzl[c] < 0.0 {
                    alpha = alpha.min(-self.zl[c] / self.dzl[c]);
                }
            }
            if self.hi[c].is_finite() {
                if dx > 0.0 {
                    alpha = alpha.min((self.hi[c] - self.x[c]) / dx);
                }
                if self.dzu[c] < 0.0 {
                    alpha = alpha.min(-self.zu[c] / self.dzu[c]);
                }
            }
        }
        alpha.min(1.0 / STEP_FRACTION)
    }

    /// The full `x` in the problem's units from the converged point: bounded unknowns unscaled
    /// and clamped, fixed ones at their value, free ones from `R x_F = c − T x_B`.
    fn finish(&mut self, problem: &ForceProblem) -> Solution {
        let n = self.n;
        let fs = self.fs;
        let mut x = DVector::zeros(n);
        for j in 0..n {
            if self.role[j] == Role::Fixed {
                x[j] = problem.lower[j];
            }
        }
        for (c, &j) in self.b_idx.iter().enumerate() {
            x[j] = (self.x[c] * fs).clamp(problem.lower[j], problem.upper[j]);
        }
        // x_F from R x_F = c − T x_B with the clamped x_B.
        for (c, &j) in self.b_idx.iter().enumerate() {
            self.x[c] = x[j] / fs;
        }
        let mut t = std::mem::take(&mut self.tmp_m);
        self.free_from_bounded(&mut t);
        for k in 0..self.rank {
            x[self.f_idx[self.perm[k]]] = t[k] * fs;
        }
        self.tmp_m = t;
        // `ForceProblem::residual`, column by column into the work buffers (the matrix is
        // column-major; this runs on every frame).
        let m = self.m;
        let (r, size) = (&mut self.rhs_m, &mut self.size_m);
        fit(r, m);
        fit(size, m);
        for (r, b) in r.iter_mut().zip(problem.b.iter()) {
            *r = -b;
        }
        for (col, &xj) in problem.a.as_slice().chunks_exact(m.max(1)).zip(x.iter()) {
            if m == 0 || xj == 0.0 {
                continue;
            }
            for ((r, s), a) in r.iter_mut().zip(size.iter_mut()).zip(col) {
                let t = a * xj;
                *r += t;
                *s += t.abs();
            }
        }
        let residual_inf_norm = r.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
        let scale = size.iter().fold(problem.b.amax(), |acc, v| acc.max(*v));
        let relative_residual = if scale > 0.0 {
            residual_inf_norm / scale
        } else {
            residual_inf_norm
        };
        let objective = match &problem.objective {
            Objective::CubicStress { weights } => {
                weights.iter().map(|&(i, w)| (w * x[i]).abs().powi(3)).sum()
            }
            Objective::SquaredStress { weights } => {
                weights.iter().map(|&(i, w)| (w * x[i]).powi(2)).sum()
            }
            Objective::SquaredForce { indices } => indices.iter().map(|&i| x[i] * x[i]).sum(),
        };
        Solution {
            x,
            objective,
            status: SolveStatus::Solved,
            polished: false,
            iterations: self.last_iterations,
            residual_inf_norm,
            relative_residual,
            infeasibility: None,
            solver: SolverKind::Fast,
        }
    }

    /// Keeps the converged point, in the problem's units, for the next warm start.
    fn save_warm(&mut self) {
        let (m, n) = (self.m, self.n);
        let fs = self.fs;
        let zscale = self.obj_scale / fs;
        fit(&mut self.warm_x, n);
        fit(&mut self.warm_zl, n);
        fit(&mut self.warm_zu, n);
        for (c, &j) in self.b_idx.iter().enumerate() {
            self.warm_x[j] = self.x[c] * fs;
            self.warm_zl[j] = self.zl[c] * zscale;
            self.warm_zu[j] = self.zu[c] * zscale;
        }
        // y̆ = Q [0; ȳ], y_k = row_scale_k · y̆_k · obj_scale / fs.
        let r = self.rank;
        let mut t = std::mem::take(&mut self.tmp_m);
        fit(&mut t, m);
        t[r..m].copy_from_slice(&self.y);
        self.apply_q(&mut t, false);
        fit(&mut self.warm_y, m);
        for ((y, t), rs) in self.warm_y.iter_mut().zip(&t).zip(&self.row_scale) {
            *y = t * rs * zscale;
        }
        self.tmp_m = t;
        self.warm = true;
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector};

    use super::*;
    use crate::solve::check_kkt;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / a.abs().max(b.abs()).max(1e-300)
    }

    /// min Σ (f_i / a_i)² s.t. Σ r_i f_i = τ: f_i = τ a_i² r_i / Σ a_j² r_j² (Lagrange), plus a
    /// free unpenalised unknown that only one other row constrains (eliminated by the QR).
    #[test]
    fn squared_stress_with_a_free_unknown_matches_closed_form() {
        let (a1, a2, r1, r2, tau) = (4.0, 9.0, 0.02, 0.05, 10.0);
        // Row 0: r1 f1 + r2 f2 = τ; row 1: f1 + g = 100 (g free).
        let p = ForceProblem {
            a: DMatrix::from_row_slice(2, 3, &[r1, r2, 0.0, 1.0, 0.0, 1.0]),
            b: DVector::from_vec(vec![tau, 100.0]),
            lower: vec![0.0, 0.0, f64::NEG_INFINITY],
            upper: vec![f64::INFINITY, f64::INFINITY, f64::INFINITY],
            objective: Objective::SquaredStress {
                weights: vec![(0, 1.0 / a1), (1, 1.0 / a2)],
            },
        };
        let den = a1 * a1 * r1 * r1 + a2 * a2 * r2 * r2;
        let f1 = tau * a1 * a1 * r1 / den;
        let f2 = tau * a2 * a2 * r2 / den;
        let s = FastSolver::new()
            .solve(&p, &SolveOptions::fast())
            .expect("valid");
        assert_eq!(s.status, SolveStatus::Solved);
        assert!(
            rel(s.x[0], f1) < 1e-9 && rel(s.x[1], f2) < 1e-9,
            "{:?}",
            s.x
        );
        assert!(rel(s.x[2], 100.0 - f1) < 1e-9, "{:?}", s.x);
        assert!(s.relative_residual < 1e-12);
    }

    /// An upper bound that binds: f1 ≤ 10 N leaves the rest to f2 (f2 = (τ − r1·10) / r2), and
    /// a fixed unknown (lower = upper = 5) enters only through the right-hand side.
    #[test]
    fn binding_bound_and_fixed_unknown() {
        let p = ForceProblem {
            a: DMatrix::from_row_slice(1, 3, &[0.05, 0.02, 0.01]),
            b: DVector::from_vec(vec![2.0]),
            lower: vec![0.0, 0.0, 5.0],
            upper: vec![10.0, 1000.0, 5.0],
            objective: Objective::SquaredForce {
                indices: vec![0, 1],
            },
        };
        // Unconstrained in f1: f_i ∝ r_i gives f1 = 0.05 · 1.95 / 0.0029 ≈ 33.6 > 10.
        let s = FastSolver::new()
            .solve(&p, &SolveOptions::fast())
            .expect("valid");
        assert_eq!(s.status, SolveStatus::Solved);
        assert!((s.x[0] - 10.0).abs() < 1e-8, "{:?}", s.x);
        assert!(rel(s.x[1], (2.0 - 0.05 - 0.5) / 0.02) < 1e-9, "{:?}", s.x);
        assert_eq!(s.x[2], 5.0);
        assert!(check_kkt(&p, &s, 1e-8).expect("valid").passed);
    }

    /// f1 + f2 = 1000 N with both capped at 100 N cannot be met: infeasible, row 0 named, with
    /// the Clarabel path's diagnosis.
    #[test]
    fn infeasible_problem_is_detected_and_its_row_named() {
        let p = ForceProblem {
            a: DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.01, -0.02]),
            b: DVector::from_vec(vec![1000.0, 0.0]),
            lower: vec![0.0, 0.0],
            upper: vec![100.0, 100.0],
            objective: Objective::CubicStress {
                weights: vec![(0, 0.2), (1, 0.1)],
            },
        };
        let s = FastSolver::new()
            .solve(&p, &SolveOptions::fast())
            .expect("valid");
        assert_eq!(s.status, SolveStatus::Infeasible);
        let inf = s.infeasibility.expect("rows named");
        assert!(inf.rows.iter().any(|(r, _)| *r == 0), "{inf:?}");
        let c = crate::solve::solve(&p).expect("valid");
        assert_eq!(c.status, SolveStatus::Infeasible);
        assert_eq!(c.infeasibility.map(|i| i.rows), Some(inf.rows));
    }

    /// A sequence of slowly changing problems: warm-started solves give the cold answers, and
    /// the warm start saves iterations.
    #[test]
    fn warm_start_gives_the_cold_answer() {
        let problem = |t: f64| ForceProblem {
            a: DMatrix::from_row_slice(
                2,
                4,
                &[
                    0.02 + 0.01 * t,
                    0.04,
                    -0.01,
                    0.03,
                    1.0,
                    -0.5 + 0.2 * t,
                    0.3,
                    0.8,
                ],
            ),
            b: DVector::from_vec(vec![5.0 + t, 40.0 - 10.0 * t]),
            lower: vec![0.0; 4],
            upper: vec![500.0, 800.0, f64::INFINITY, 300.0],
            objective: Objective::CubicStress {
                weights: vec![(0, 0.25), (1, 0.1), (2, 0.5), (3, 1.0 / 6.0)],
            },
        };
        let opts = SolveOptions::fast();
        let mut warm = FastSolver::new();
        let (mut warm_its, mut cold_its) = (0, 0);
        for k in 0..20 {
            let p = problem(0.05 * k as f64);
            let w = warm.solve(&p, &opts).expect("valid");
            assert_eq!(warm.last_started_warm(), k > 0);
            let mut cold_solver = FastSolver::new();
            let c = cold_solver.solve(&p, &opts).expect("valid");
            assert!(!cold_solver.last_started_warm());
            assert_eq!(
                (w.status, c.status),
                (SolveStatus::Solved, SolveStatus::Solved)
            );
            assert!(rel(w.objective, c.objective) < 1e-10, "step {k}");
            for j in 0..4 {
                assert!((w.x[j] - c.x[j]).abs() < 1e-7, "step {k} unknown {j}");
            }
            if k > 0 {
                warm_its += w.iterations;
                cold_its += c.iterations;
            }
        }
        assert!(warm_its < cold_its, "warm {warm_its} vs cold {cold_its}");
    }

    /// A new structure (an unknown becomes fixed) is not warm-started from the old one.
    #[test]
    fn a_changed_structure_starts_cold() {
        let mut p = ForceProblem {
            a: DMatrix::from_row_slice(1, 2, &[0.02, 0.03]),
            b: DVector::from_vec(vec![1.0]),
            lower: vec![0.0, 0.0],
            upper: vec![100.0, 100.0],
            objective: Objective::CubicStress {
                weights: vec![(0, 0.5), (1, 0.5)],
            },
        };
        let mut solver = FastSolver::new();
        solver.solve(&p, &SolveOptions::fast()).expect("valid");
        p.upper[1] = 0.0;
        let s = solver.solve(&p, &SolveOptions::fast()).expect("valid");
        assert!(!solver.last_started_warm());
        assert_eq!(s.status, SolveStatus::Solved);
        assert!((s.x[0] - 50.0).abs() < 1e-9 && s.x[1] == 0.0, "{:?}", s.x);
    }

    /// No rows: each unknown sits at its cheapest feasible value.
    #[test]
    fn no_rows() {
        let p = ForceProblem {
            a: DMatrix::zeros(0, 2),
            b: DVector::zeros(0),
            lower: vec![0.0, 3.0],
            upper: vec![10.0, 10.0],
            objective: Objective::CubicStress {
                weights: vec![(0, 1.0), (1, 1.0)],
            },
        };
        let s = FastSolver::new()
            .solve(&p, &SolveOptions::fast())
            .expect("valid");
        assert_eq!(s.status, SolveStatus::Solved);
        assert!(
            s.x[0].abs() < 1e-6 && (s.x[1] - 3.0).abs() < 1e-9,
            "{:?}",
            s.x
        );
    }
}
