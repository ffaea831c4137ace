//! The adapter to the Clarabel interior-point solver (docs/model.md §5.5): the reference solver.
//!
//! In: a validated [`ForceProblem`] and its [`Scaling`]. Out: a [`Solution`] with the optimum
//! (polished when asked), Clarabel's status mapped to [`SolveStatus`] and the equality
//! residuals. The phase-1 diagnosis of an unsolved frame is not run here (it is built on this
//! adapter's [`ConicBuilder`], `diagnose.rs`); the dispatch in [`crate::solve`] runs it.
//!
//! Clarabel solves `min ½ zᵀPz + qᵀz` s.t. `Ãz + s = b̃`, `s ∈ K`. The rows of `Ã` are, in order:
//! 1. the equalities `a x = b`, row-scaled, in a `ZeroConeT`, with one extra zero-cone row
//!    `x_j = l_j` per fixed unknown (`lower == upper`);
//! 2. one `NonnegativeConeT` row per finite lower bound (`s = x_j − l_j ≥ 0`) and per finite
//!    upper bound (`s = u_j − x_j ≥ 0`); infinite bounds give no row;
//! 3. for the cubic objective, one `PowerConeT(1/3)` per term `i`, see below.
//!
//! **Cubic terms.** The 3D power cone is `{(u, v, w) : u^α v^(1−α) ≥ |w|, u, v ≥ 0}`. With
//! α = 1/3, `u = t_i`, `v = 1` and `w = s_i` (the scaled stress `c_i y_i`) it reads
//! `t_i^(1/3) ≥ |s_i|`, i.e. `t_i ≥ |s_i|³`, and minimising Σ t_i gives Σ |s_i|³ at the
//! optimum. **Decision:** the constant `v = 1` is an affine row (a zero row of `Ã` with
//! `b̃ = 1`), so it adds no variable and no equality. The epigraph variables `t_i` follow the
//! `n` unknowns in `z`.
//!
//! **Quadratic terms** go into `P = diag(2 c_i²)`.
//!
//! **Scaling** ([`Scaling`]): unknowns in units of the minimum-norm solution's largest
//! component, stresses in units of its largest weighted term, equality rows divided by their
//! largest coefficient. Forces of 0–2000 N and PCSAs of 1–25 cm² then give O(1) numbers, and
//! Clarabel's absolute gap tolerance becomes a relative one.
//!
//! **Polishing** (`polish.rs`): a solved `x` is refined by active-set Newton steps on the dense
//! KKT system and the refined point kept when it is feasible and no worse.
//!
//! After the solve, `x` is clamped into its bounds (an interior-point iterate may sit outside
//! by about `tol · force_scale`); the residuals are those of the clamped `x`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, PowerConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};
use nalgebra::DVector;

use super::polish::polish;
use super::problem::{ForceProblem, Scaling, SolveError};
use super::solution::{Solution, SolveOptions, SolveStatus, SolverKind, MAX_SOLVED_RESIDUAL};

/// Clarabel's status as a [`SolveStatus`].
fn status_from_clarabel(s: SolverStatus) -> SolveStatus {
    match s {
        SolverStatus::Solved => SolveStatus::Solved,
        SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            SolveStatus::Infeasible
        }
        SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => SolveStatus::Unbounded,
        SolverStatus::MaxIterations => SolveStatus::MaxIterations,
        SolverStatus::MaxTime => SolveStatus::MaxTime,
        SolverStatus::Unsolved
        | SolverStatus::NumericalError
        | SolverStatus::InsufficientProgress
        | SolverStatus::CallbackTerminated => SolveStatus::NumericalError,
    }
}

/// Solves a validated problem with Clarabel (module docs), polishing a solved `x` when
/// `options.polish`. A frame Clarabel reports solved whose clamped `x` misses the rows by more
/// than [`MAX_SOLVED_RESIDUAL`] gets [`SolveStatus::NumericalError`]. No diagnosis: an unsolved
/// frame keeps Clarabel's last iterate, clamped.
pub(crate) fn solve_clarabel(
    problem: &ForceProblem,
    scaling: &Scaling,
    options: &SolveOptions,
) -> Result<Solution, SolveError> {
    let raw = solve_scaled(problem, scaling, options)?;
    let mut status = status_from_clarabel(raw.status);
    let mut x = problem.clamp_to_bounds(&raw.x);
    let mut polished = false;
    if status.is_solved() && options.polish {
        if let Some(p) = polish(problem, scaling, &x) {
            x = p;
            polished = true;
        }
    }
    if status.is_solved() && problem.residual(&x).1 > MAX_SOLVED_RESIDUAL {
        // Clarabel can report a nearly infeasible problem solved with an iterate well outside
        // the bounds; clamped into them it no longer meets the rows, so it is no solution.
        status = SolveStatus::NumericalError;
    }
    let (residual_inf_norm, relative_residual) = problem.residual(&x);
    Ok(Solution {
        objective: problem.objective_value(&x),
        x,
        status,
        polished,
        iterations: raw.iterations,
        residual_inf_norm,
        relative_residual,
        infeasibility: None,
        solver: SolverKind::Clarabel,
    })
}

/// Clarabel's answer in the original units of `x` (not yet clamped).
pub(crate) struct RawSolution {
    pub x: DVector<f64>,
    pub status: SolverStatus,
    pub iterations: u32,
}

/// Rows of `Ã` being assembled, as triplets, with their cones.
pub(crate) struct ConicBuilder {
    pub rows: Vec<usize>,
    pub cols: Vec<usize>,
    pub vals: Vec<f64>,
    pub rhs: Vec<f64>,
    pub cones: Vec<SupportedConeT<f64>>,
}

impl ConicBuilder {
    pub fn new() -> Self {
        Self {
            rows: Vec::new(),
            cols: Vec::new(),
            vals: Vec::new(),
            rhs: Vec::new(),
            cones: Vec::new(),
        }
    }

    /// Appends one row `Σ coef · z_col + s = rhs` (zero coefficients dropped).
    pub fn row(&mut self, entries: &[(usize, f64)], rhs: f64) {
        let r = self.rhs.len();
        for &(c, v) in entries {
            if v != 0.0 {
                self.rows.push(r);
                self.cols.push(c);
                self.vals.push(v);
            }
        }
        self.rhs.push(rhs);
    }

    /// Appends the scaled equalities (zero cone), the fixed unknowns (zero cone) and the finite
    /// bounds (nonnegative cone) of `problem` on the unknowns `z[0..n] = y = x / force_scale`.
    /// `extra_eq` adds terms to each equality row (the phase-1 slacks).
    pub fn equalities_and_bounds(
        &mut self,
        problem: &ForceProblem,
        scaling: &Scaling,
        extra_eq: &dyn Fn(usize) -> Vec<(usize, f64)>,
    ) {
        let (m, n) = problem.a.shape();
        let fs = scaling.force_scale;
        let start = self.rhs.len();
        for k in 0..m {
            let rs = scaling.row_scale[k];
            let mut entries: Vec<(usize, f64)> =
                (0..n).map(|j| (j, problem.a[(k, j)] * rs)).collect();
            entries.extend(extra_eq(k));
            self.row(&entries, problem.b[k] * rs / fs);
        }
        for j in 0..n {
            if problem.lower[j] == problem.upper[j] {
                self.row(&[(j, 1.0)], problem.lower[j] / fs);
            }
        }
        let zero_rows = self.rhs.len() - start;
        if zero_rows > 0 {
            self.cones.push(ZeroConeT(zero_rows));
        }
        let start = self.rhs.len();
        for j in 0..n {
            let (l, u) = (problem.lower[j], problem.upper[j]);
            if l == u {
                continue;
            }
            if l.is_finite() {
                self.row(&[(j, -1.0)], -l / fs);
            }
            if u.is_finite() {
                self.row(&[(j, 1.0)], u / fs);
            }
        }
        let bound_rows = self.rhs.len() - start;
        if bound_rows > 0 {
            self.cones.push(NonnegativeConeT(bound_rows));
        }
    }

    /// Runs Clarabel on `min ½ zᵀPz + qᵀz` with these rows; `p_diag` is the diagonal of `P`.
    pub fn solve(
        self,
        p_diag: &[f64],
        q: &[f64],
        options: &SolveOptions,
    ) -> Result<(Vec<f64>, SolverStatus, u32), SolveError> {
        let nz = q.len();
        let a = CscMatrix::new_from_triplets(self.rhs.len(), nz, self.rows, self.cols, self.vals);
        let (pi, pv): (Vec<usize>, Vec<f64>) = p_diag
            .iter()
            .enumerate()
            .filter(|(_, v)| **v != 0.0)
            .map(|(i, v)| (i, *v))
            .unzip();
        let p = CscMatrix::new_from_triplets(nz, nz, pi.clone(), pi, pv);
        let settings = DefaultSettings {
            verbose: false,
            max_iter: options.max_iter,
            tol_gap_abs: options.tol,
            tol_gap_rel: options.tol,
            tol_feas: options.tol,
            tol_ktratio: options.tol.sqrt().min(1e-6),
            ..DefaultSettings::default()
        };
        let mut solver =
            DefaultSolver::new(&p, q, &a, &self.rhs, &self.cones, settings).map_err(|e| {
                SolveError::Solver {
                    message: format!("{e:?}"),
                }
            })?;
        solver.solve();
        let sol = &solver.solution;
        Ok((sol.x.clone(), sol.status, sol.iterations))
    }
}

/// Assembles and solves the scaled conic problem of the module docs.
pub(crate) fn solve_scaled(
    problem: &ForceProblem,
    scaling: &Scaling,
    options: &SolveOptions,
) -> Result<RawSolution, SolveError> {
    let n = problem.n();
    let terms = problem.objective.terms();
    let fs = scaling.force_scale;
    let coef = |w: f64| w * fs / scaling.stress_scale;
    let cubic = problem.objective.power() == 3;
    let nz = if cubic { n + terms.len() } else { n };
    let mut q = vec![0.0; nz];
    let mut p_diag = vec![0.0; nz];
    let mut builder = ConicBuilder::new();
    builder.equalities_and_bounds(problem, scaling, &|_| Vec::new());
    if cubic {
        for (k, &(i, w)) in terms.iter().enumerate() {
            let t = n + k;
            q[t] = 1.0;
            // s = b̃ − Ãz = (t, 1, c·y_i) ∈ K_pow(1/3).
            builder.row(&[(t, -1.0)], 0.0);
            builder.row(&[], 1.0);
            builder.row(&[(i, -coef(w))], 0.0);
            builder.cones.push(PowerConeT(1.0 / 3.0));
        }
    } else {
        for &(i, w) in &terms {
            p_diag[i] = 2.0 * coef(w).powi(2);
        }
    }
    let (z, status, iterations) = builder.solve(&p_diag, &q, options)?;
    let x = DVector::from_iterator(n, z.iter().take(n).map(|v| v * fs));
    Ok(RawSolution {
        x,
        status,
        iterations,
    })
}
