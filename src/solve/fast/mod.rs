//! A primal–dual interior-point solver specialised to the force problem (docs/model.md §5.5),
//! warm-started from the previous frame.
//!
//! In: a validated [`ForceProblem`] (for the shoulder the 22 × 60 system of docs/model.md §5.2 with
//! the bounds of §5.3 and a separable objective of §5.5). Out: the same [`Solution`] as the
//! Clarabel adapter, with [`Solution::solver`] = [`SolverKind::Fast`], or `None` when the method
//! does not converge.
//!
//! Files, by stage: `structure.rs` (classification, scaling, the null-space elimination by QR),
//! `newton.rs` (the point, the KKT residuals, the Newton step through the Schur complement),
//! `start.rs` (cold and warm starts), `iterate.rs` (Mehrotra predictor–corrector),
//! `polish.rs` (active-set Newton polishing), `kernels.rs` (Cholesky, the objective term).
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
//! (`solve/polish.rs`; OSQP's polishing, Stellato et al. 2020, §5): unknowns near a bound are
//! pinned there, the others take exact Newton steps on `∇f − Āᵀy = 0`, `Ā x = b̄` (a proximal
//! term on the unknowns without an objective term, whose optimum is not unique); a free unknown
//! that reaches a bound is pinned, a cubic one that Newton only halves on its way to 0 is snapped
//! onto it, and a pinned one whose multiplier has the wrong sign is released. The result is
//! kept only when it is a KKT point (stationarity and rows at rounding level, signs right) that
//! is no worse than the interior-point answer.
//!
//! # Warm start
//! An [`Engine`] keeps the last solution (`x`, `y`, `z_l`, `z_u`, in the problem's units;
//! docs/model.md §5.5: "the previous frame's solution may seed the next"). The next solve of a
//! problem with the same structure (same unknowns fixed, free and bounded) first runs the
//! polishing Newton method from it directly — the previous frame's active set is almost always
//! this frame's, so two to four Newton steps give this frame's KKT point. When that does not
//! give a KKT point within [`POLISH_WARM_STEPS`] steps, the interior-point method starts from the
//! previous solution moved into the interior (slacks at least [`WARM_SLACK`], complementarity
//! products at least [`WARM_MU`], scaled units), and from the cold start if that fails. Either
//! way the answer is the problem's optimum to the stopping tolerances; which path found it does
//! not matter beyond them.
//!
//! # Failure
//! When the iteration does not converge (iteration limit, stalled steps, or a diverging dual
//! that satisfies the Farkas conditions of an infeasible system), [`Engine::solve`] says so
//! (`None`) and forgets its warm start. The engine knows nothing of Clarabel or of the
//! phase-1 diagnosis: the caller ([`crate::solve::FastSolver`]) falls back to them.
//!
//! # Memory
//! All buffers live in the [`Engine`] and are sized on the first solve of a given shape;
//! iterations allocate nothing. (The returned [`Solution`] owns its `x`.)

use nalgebra::DVector;

use self::iterate::Outcome;
use self::kernels::fit;
use self::newton::Ipm;
use self::polish::PolishState;
use self::start::WarmStart;
use self::structure::{Role, Structure};
use crate::solve::problem::{ForceProblem, Objective};
use crate::solve::solution::{Solution, SolveOptions, SolveStatus, SolverKind};

mod iterate;
mod kernels;
mod newton;
mod polish;
pub(crate) mod start;
mod structure;

pub use self::iterate::{FAST_DUAL_TOL, FAST_MAX_ITER, FAST_MU_TOL};
pub use self::polish::{POLISH_DUAL_TOL, POLISH_MU_TOL, POLISH_WARM_STEPS};
pub use self::start::{WARM_MU, WARM_SLACK};

/// What the last solve did.
#[derive(Clone, Copy, Debug, Default)]
struct Stats {
    /// Interior-point iterations.
    iterations: u32,
    /// Polishing (active-set Newton) steps, warm start included.
    polish_steps: u32,
    /// Whether it started from the previous solution.
    started_warm: bool,
}

/// Row scratch (length m).
#[derive(Clone, Debug, Default)]
struct Scratch {
    /// For the maps between reduced and full rows.
    tmp: Vec<f64>,
    /// The residual `a x − b` of the answer.
    residual: Vec<f64>,
    /// The size `Σ_j |a_kj x_j|` of each row's terms.
    size: Vec<f64>,
}

/// The warm-starting interior-point engine (module docs): the problem's [`Structure`], the
/// interior-point state, the polishing state, the saved solution for the next warm start.
#[derive(Clone, Debug, Default)]
pub(crate) struct Engine {
    s: Structure,
    ipm: Ipm,
    polish: PolishState,
    warm: WarmStart,
    stats: Stats,
    scratch: Scratch,
}

impl Engine {
    /// Forget the warm start: the next solve starts cold.
    pub(crate) fn reset(&mut self) {
        self.warm.valid = false;
    }

    /// The saved solution (the next warm start), if any.
    pub(crate) fn saved_start(&self) -> Option<&start::WarmStart> {
        self.warm.valid.then_some(&self.warm)
    }

    /// Seed the next solve with a solution saved from this or another engine (it is used when
    /// the next problem has the structure it was solved with).
    pub(crate) fn set_start(&mut self, w: &start::WarmStart) {
        self.warm.clone_from(w);
    }

    /// Whether the next solve of a problem with the same structure would start warm.
    pub(crate) fn has_warm_start(&self) -> bool {
        self.warm.valid
    }

    /// Interior-point iterations of the last solve (0 when the active-set warm start sufficed).
    pub(crate) fn last_iterations(&self) -> u32 {
        self.stats.iterations
    }

    /// Polishing (active-set Newton) steps of the last solve, warm start included.
    pub(crate) fn last_polish_steps(&self) -> u32 {
        self.stats.polish_steps
    }

    /// Whether the last solve started from the previous solution.
    pub(crate) fn last_started_warm(&self) -> bool {
        self.stats.started_warm
    }

    /// Solves a validated problem ([`ForceProblem::validate`]), warm-started from the previous
    /// solve when the structure matches (module docs). `None` when the method does not
    /// converge; the warm start is then forgotten. `options.max_iter` caps the iterations
    /// together with [`FAST_MAX_ITER`], `options.tol` is the feasibility tolerance of the
    /// scaled problem.
    pub(crate) fn solve(
        &mut self,
        problem: &ForceProblem,
        options: &SolveOptions,
    ) -> Option<Solution> {
        self.setup(problem);
        // The saved solution seeds a problem of the structure it was solved with, whichever
        // problem this engine solved last (a start set with `set_start` included).
        let warm = self.warm.fits(&self.s);
        self.stats = Stats {
            iterations: 0,
            polish_steps: 0,
            started_warm: warm,
        };
        if warm && options.polish {
            // Active-set warm start: the previous frame's active set and solution, refined by
            // the polishing Newton method; its answer is a KKT point or it is not taken.
            self.warm
                .restore(&self.s, &mut self.ipm.pt, &mut self.scratch.tmp, false);
            if self.polish_point(options, true) {
                let mut solution = self.finish(problem);
                solution.polished = true;
                self.save_warm();
                return Some(solution);
            }
        }
        if warm {
            self.warm
                .restore(&self.s, &mut self.ipm.pt, &mut self.scratch.tmp, true);
        } else {
            self.ipm.cold_point(&self.s);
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
        if outcome == Outcome::Failed && warm {
            // A warm start that went wrong must not decide the frame: retry cold.
            self.ipm.cold_point(&self.s);
            outcome = self.iterate(options, first);
        }
        let mut polished = false;
        if outcome == Outcome::Converged && options.polish {
            polished = self.polish_point(options, false);
            if !polished {
                outcome = self.iterate(options, (FAST_MU_TOL, FAST_DUAL_TOL));
            }
        }
        if outcome == Outcome::Converged {
            let mut solution = self.finish(problem);
            solution.polished = polished;
            self.save_warm();
            return Some(solution);
        }
        self.warm.valid = false;
        None
    }

    /// Classifies, scales and eliminates (`structure.rs`) and sizes every buffer. Returns
    /// whether the structure equals that of the previous solve.
    fn setup(&mut self, problem: &ForceProblem) -> bool {
        let same = self.s.setup(
            problem,
            &mut self.ipm.pt.x,
            &mut self.ipm.work.schur,
            &mut self.scratch.tmp,
        );
        let (nb, mr) = (self.s.b_idx.len(), self.s.m - self.s.rank);
        self.ipm.resize(nb, mr);
        self.polish.resize(nb, mr);
        same
    }

    /// One run of the interior-point iteration (`iterate.rs`) to the tolerances `tols`.
    fn iterate(&mut self, options: &SolveOptions, tols: (f64, f64)) -> Outcome {
        self.ipm
            .iterate(&self.s, options, tols, &mut self.stats.iterations)
    }

    /// Active-set polishing (`polish.rs`) of the current point; whether it was kept.
    fn polish_point(&mut self, options: &SolveOptions, from_warm: bool) -> bool {
        self.ipm.polish(
            &self.s,
            &mut self.polish,
            options,
            from_warm,
            &mut self.stats.polish_steps,
        )
    }

    /// Keeps the converged point for the next warm start (`start.rs`).
    fn save_warm(&mut self) {
        self.warm.save(&self.s, &self.ipm.pt, &mut self.scratch.tmp);
    }

    /// The full `x` in the problem's units from the converged point: bounded unknowns unscaled
    /// and clamped, fixed ones at their value, free ones from `R x_F = c − T x_B`; with its
    /// residual and objective.
    fn finish(&mut self, problem: &ForceProblem) -> Solution {
        let s = &self.s;
        let pt = &mut self.ipm.pt;
        let n = s.n;
        let fs = s.fs;
        let mut x = DVector::zeros(n);
        for j in 0..n {
            if s.role[j] == Role::Fixed {
                x[j] = problem.lower[j];
            }
        }
        for (c, &j) in s.b_idx.iter().enumerate() {
            x[j] = (pt.x[c] * fs).clamp(problem.lower[j], problem.upper[j]);
        }
        // x_F from R x_F = c − T x_B with the clamped x_B.
        for (c, &j) in s.b_idx.iter().enumerate() {
            pt.x[c] = x[j] / fs;
        }
        let t = &mut self.scratch.tmp;
        s.free_from_bounded(&pt.x, t);
        for k in 0..s.rank {
            x[s.f_idx[s.perm[k]]] = t[k] * fs;
        }
        let (residual_inf_norm, relative_residual) = self.scratch.residual(problem, &x);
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
            iterations: self.stats.iterations,
            residual_inf_norm,
            relative_residual,
            infeasibility: None,
            solver: SolverKind::Fast,
        }
    }
}

impl Scratch {
    /// [`ForceProblem::residual`] of `x`, column by column into the work buffers (the matrix
    /// is column-major; this runs on every frame, so it allocates nothing).
    fn residual(&mut self, problem: &ForceProblem, x: &DVector<f64>) -> (f64, f64) {
        let m = problem.m();
        let (r, size) = (&mut self.residual, &mut self.size);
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
        (residual_inf_norm, relative_residual)
    }
}
