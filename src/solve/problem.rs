//! The generic force problem: `A x = b`, `lower ≤ x ≤ upper`, a convex objective (docs/model.md §5).
//!
//! In: a dense `m × n` system, bounds and an [`Objective`]. Out: a validated problem whose
//! objective can be evaluated (value, gradient, Hessian diagonal) by the solver, the KKT check
//! and the reference solver alike.

use nalgebra::{DMatrix, DVector};

/// A refused problem or a solver that could not start: which field, which entry, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// An array has the wrong length or shape.
    #[error("field `{field}`: expected {expected}, found {found}")]
    Shape {
        /// The field of [`ForceProblem`] (`a`, `b`, `lower`, `upper`, `objective`).
        field: &'static str,
        /// What the other fields require.
        expected: String,
        /// What was given.
        found: String,
    },
    /// A value is NaN, infinite where it must be finite, or out of range.
    #[error("field `{field}`: {message}")]
    InvalidValue {
        /// The field, with the offending index (`lower[3]`, `a[2, 5]`, `objective.weights[0]`).
        field: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// Clarabel refused the assembled conic problem (a bug here rather than bad input).
    #[error("the conic solver refused the problem: {message}")]
    Solver {
        /// Clarabel's message.
        message: String,
    },
    /// The dense reference solver ([`crate::solve::solve_reference`]) could not solve it.
    #[error("reference solver: {message}")]
    Reference {
        /// Why (too large, no interior point, stalled).
        message: String,
    },
}

/// The objective of the muscle force prediction (docs/model.md §5.5). Unknowns not listed carry no
/// cost (joint contact forces, stability coefficients).
#[derive(Clone, Debug, PartialEq)]
pub enum Objective {
    /// Θ = Σ (w_i x_i)³ over the listed `(index, w_i)` pairs, with `w_i = 1 / PCSA_i` [cm⁻²], so
    /// that Θ is the sum of cubed muscle stresses [(N/cm²)³]. Every listed unknown must have
    /// `lower ≥ 0` (the cube is convex only there; dissertation §3.2.3).
    CubicStress {
        /// `(unknown index, 1 / PCSA [cm⁻²])`, indices distinct and `< n`, weights finite > 0.
        weights: Vec<(usize, f64)>,
    },
    /// Σ (w_i x_i)² over the listed `(index, w_i = 1 / PCSA_i)` pairs [(N/cm²)²].
    SquaredStress {
        /// `(unknown index, 1 / PCSA [cm⁻²])`, indices distinct and `< n`, weights finite > 0.
        weights: Vec<(usize, f64)>,
    },
    /// Σ x_i² over the listed unknowns \[N²\].
    SquaredForce {
        /// Unknown indices, distinct and `< n`.
        indices: Vec<usize>,
    },
}

impl Objective {
    /// The exponent p of the terms (w_i x_i)^p: 3 for the cubic, 2 for the squared objectives.
    pub fn power(&self) -> u32 {
        match self {
            Objective::CubicStress { .. } => 3,
            Objective::SquaredStress { .. } | Objective::SquaredForce { .. } => 2,
        }
    }

    /// The terms as `(index, weight)` pairs (weight 1 for [`Objective::SquaredForce`]).
    pub fn terms(&self) -> Vec<(usize, f64)> {
        match self {
            Objective::CubicStress { weights } | Objective::SquaredStress { weights } => {
                weights.clone()
            }
            Objective::SquaredForce { indices } => indices.iter().map(|&i| (i, 1.0)).collect(),
        }
    }

    /// A short name for messages and reports.
    pub fn name(&self) -> &'static str {
        match self {
            Objective::CubicStress { .. } => "cubic stress",
            Objective::SquaredStress { .. } => "squared stress",
            Objective::SquaredForce { .. } => "squared force",
        }
    }
}

/// One frame's force distribution problem (docs/model.md §5):
/// minimise the [`Objective`] subject to `a · x = b` and `lower ≤ x ≤ upper`.
///
/// For the shoulder model `a` is the 22 × 60 equilibrium matrix of docs/model.md §5.2, `x` the 60 unknowns of
/// §5.1 (forces \[N\] and stability coefficients \[N\]) and `b` the external loads [N, N·m].
#[derive(Clone, Debug, PartialEq)]
pub struct ForceProblem {
    /// Equality matrix, `m × n` (row units: N for force rows, N·m / N for torque rows per N).
    pub a: DMatrix<f64>,
    /// Right-hand side, length `m` [N or N·m].
    pub b: DVector<f64>,
    /// Lower bounds, length `n`; `-∞` for none. `lower[j] == upper[j]` fixes unknown `j`.
    pub lower: Vec<f64>,
    /// Upper bounds, length `n`; `+∞` for none.
    pub upper: Vec<f64>,
    /// What to minimise.
    pub objective: Objective,
}

impl ForceProblem {
    /// Number of unknowns `n`.
    pub fn n(&self) -> usize {
        self.a.ncols()
    }

    /// Number of equality rows `m`.
    pub fn m(&self) -> usize {
        self.a.nrows()
    }

    /// Checks shapes and values; every message names the field and the entry.
    pub fn validate(&self) -> Result<(), SolveError> {
        let (m, n) = self.a.shape();
        if n == 0 {
            return Err(SolveError::Shape {
                field: "a",
                expected: "at least one column (unknown)".into(),
                found: format!("{m} × 0"),
            });
        }
        if self.b.len() != m {
            return Err(SolveError::Shape {
                field: "b",
                expected: format!("length {m} (the rows of `a`, {m} × {n})"),
                found: format!("length {}", self.b.len()),
            });
        }
        for (field, v) in [("lower", &self.lower), ("upper", &self.upper)] {
            if v.len() != n {
                return Err(SolveError::Shape {
                    field,
                    expected: format!("length {n} (the columns of `a`, {m} × {n})"),
                    found: format!("length {}", v.len()),
                });
            }
        }
        for c in 0..n {
            for r in 0..m {
                let v = self.a[(r, c)];
                if !v.is_finite() {
                    return Err(SolveError::InvalidValue {
                        field: format!("a[{r}, {c}]"),
                        message: format!("{v} is not finite; every coefficient must be"),
                    });
                }
            }
        }
        for (r, v) in self.b.iter().enumerate() {
            if !v.is_finite() {
                return Err(SolveError::InvalidValue {
                    field: format!("b[{r}]"),
                    message: format!("{v} is not finite; every load must be"),
                });
            }
        }
        for j in 0..n {
            let (l, u) = (self.lower[j], self.upper[j]);
            if l.is_nan() || l == f64::INFINITY {
                return Err(SolveError::InvalidValue {
                    field: format!("lower[{j}]"),
                    message: format!("{l} is not a lower bound (use a finite value or -inf)"),
                });
            }
            if u.is_nan() || u == f64::NEG_INFINITY {
                return Err(SolveError::InvalidValue {
                    field: format!("upper[{j}]"),
                    message: format!("{u} is not an upper bound (use a finite value or +inf)"),
                });
            }
            if l > u {
                return Err(SolveError::InvalidValue {
                    field: format!("lower[{j}]"),
                    message: format!("lower bound {l} exceeds upper bound {u}"),
                });
            }
        }
        let field = match self.objective {
            Objective::SquaredForce { .. } => "objective.indices",
            _ => "objective.weights",
        };
        // Duplicate indices: a bit set on the stack for the shoulder's 60 unknowns (validation
        // runs every frame; no allocation there).
        let mut seen_small = [0u64; 2];
        let mut seen_large = if n > 128 { vec![false; n] } else { Vec::new() };
        let mut seen = |i: usize| -> bool {
            if n > 128 {
                std::mem::replace(&mut seen_large[i], true)
            } else {
                let (word, bit) = (i / 64, 1u64 << (i % 64));
                let was = seen_small[word] & bit != 0;
                seen_small[word] |= bit;
                was
            }
        };
        let terms: &mut dyn Iterator<Item = (usize, f64)> = match &self.objective {
            Objective::CubicStress { weights } | Objective::SquaredStress { weights } => {
                &mut weights.iter().copied()
            }
            Objective::SquaredForce { indices } => &mut indices.iter().map(|&i| (i, 1.0)),
        };
        for (k, (i, w)) in terms.enumerate() {
            if i >= n {
                return Err(SolveError::InvalidValue {
                    field: format!("{field}[{k}]"),
                    message: format!("unknown index {i} is out of range (n = {n})"),
                });
            }
            if seen(i) {
                return Err(SolveError::InvalidValue {
                    field: format!("{field}[{k}]"),
                    message: format!("unknown {i} is listed twice"),
                });
            }
            if !(w.is_finite() && w > 0.0) {
                return Err(SolveError::InvalidValue {
                    field: format!("{field}[{k}]"),
                    message: format!(
                        "weight {w} of unknown {i} must be finite and > 0 (1 / PCSA [1/cm²])"
                    ),
                });
            }
            if self.objective.power() == 3 && self.lower[i] < 0.0 {
                return Err(SolveError::InvalidValue {
                    field: format!("lower[{i}]"),
                    message: format!(
                        "unknown {i} has a cubic stress term, which needs lower ≥ 0 (found {})",
                        self.lower[i]
                    ),
                });
            }
        }
        Ok(())
    }

    /// The objective at `x` (length `n`), in the objective's units. Cubic terms use |w x|³, which
    /// equals (w x)³ on the feasible set (x ≥ 0).
    pub fn objective_value(&self, x: &DVector<f64>) -> f64 {
        let p = self.objective.power() as i32;
        self.objective
            .terms()
            .iter()
            .map(|&(i, w)| (w * x[i]).abs().powi(p))
            .sum()
    }

    /// The gradient of [`ForceProblem::objective_value`] at `x`, length `n`.
    pub fn objective_gradient(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut g = DVector::zeros(self.n());
        let cubic = self.objective.power() == 3;
        for (i, w) in self.objective.terms() {
            let s = w * x[i];
            g[i] = if cubic {
                3.0 * w * s * s.abs()
            } else {
                2.0 * w * s
            };
        }
        g
    }

    /// The (diagonal) Hessian of [`ForceProblem::objective_value`] at `x`, length `n`.
    pub fn objective_hessian_diagonal(&self, x: &DVector<f64>) -> DVector<f64> {
        let mut h = DVector::zeros(self.n());
        let cubic = self.objective.power() == 3;
        for (i, w) in self.objective.terms() {
            h[i] = if cubic {
                6.0 * w * w * (w * x[i]).abs()
            } else {
                2.0 * w * w
            };
        }
        h
    }

    /// `(‖a x − b‖∞, relative residual)` where the relative residual divides by the size of the
    /// terms, `max(‖b‖∞, max_k Σ_j |a_kj x_j|)` (0 when both are 0).
    pub fn residual(&self, x: &DVector<f64>) -> (f64, f64) {
        // Row by row, without allocating (this runs on every solved frame).
        let mut abs = 0.0f64;
        let mut scale = self.b.amax();
        for k in 0..self.m() {
            let (mut r, mut row) = (-self.b[k], 0.0);
            for (a, x) in self.a.row(k).iter().zip(x.iter()) {
                r += a * x;
                row += (a * x).abs();
            }
            abs = abs.max(r.abs());
            scale = scale.max(row);
        }
        let rel = if scale > 0.0 { abs / scale } else { abs };
        (abs, rel)
    }

    /// `x` moved into the box `[lower, upper]` component by component.
    pub fn clamp_to_bounds(&self, x: &DVector<f64>) -> DVector<f64> {
        DVector::from_iterator(
            x.len(),
            x.iter()
                .enumerate()
                .map(|(j, &v)| v.clamp(self.lower[j], self.upper[j])),
        )
    }
}

/// Scales that bring a problem to O(1) numbers before it reaches a solver.
///
/// Unknowns are `x = force_scale · y`; equality row `k` is multiplied by `row_scale[k]`
/// (1 / its largest coefficient); objective terms become `(c_i y_i)^p` with
/// `c_i = w_i · force_scale / stress_scale`, so the scaled objective is
/// `Θ / stress_scale^p`.
#[derive(Clone, Debug)]
pub(crate) struct Scaling {
    /// [units of x], > 0.
    pub force_scale: f64,
    /// [units of w·x], > 0.
    pub stress_scale: f64,
    /// One per equality row, > 0.
    pub row_scale: Vec<f64>,
}

impl Scaling {
    /// The force and stress scales from an estimate of the solution, made safe: a scale that
    /// is not finite or not within 1e-12..1e12 (b = 0 or a degenerate system) falls back —
    /// the force scale to the largest finite bound, then 1; the stress scale to the force
    /// scale times the largest objective weight (`max_weight`), then 1. Shared by
    /// [`Scaling::of`] and the fast solver's own scaling.
    pub fn sane_scales(
        problem: &ForceProblem,
        force_scale: f64,
        stress_scale: f64,
        max_weight: impl FnOnce() -> f64,
    ) -> (f64, f64) {
        let sane = |v: f64| v.is_finite() && v > 1e-12 && v < 1e12;
        let mut force_scale = force_scale;
        if !sane(force_scale) {
            force_scale = problem
                .lower
                .iter()
                .chain(problem.upper.iter())
                .filter(|v| v.is_finite())
                .fold(0.0f64, |acc, v| acc.max(v.abs()));
            if !sane(force_scale) {
                force_scale = 1.0;
            }
        }
        let mut stress_scale = stress_scale;
        if !sane(stress_scale) {
            stress_scale = force_scale * max_weight();
            if !sane(stress_scale) {
                stress_scale = 1.0;
            }
        }
        (force_scale, stress_scale)
    }

    /// Scales from the minimum-norm solution of `a x = b` (bounds ignored): its largest
    /// component sets the force scale and its largest weighted term the stress scale.
    pub fn of(problem: &ForceProblem) -> Self {
        let (m, n) = problem.a.shape();
        let row_scale: Vec<f64> = (0..m)
            .map(|k| {
                let big = problem.a.row(k).amax();
                if big > 0.0 {
                    1.0 / big
                } else {
                    1.0
                }
            })
            .collect();
        let mut x_ln = DVector::zeros(n);
        if m > 0 {
            let scaled_a = DMatrix::from_fn(m, n, |r, c| problem.a[(r, c)] * row_scale[r]);
            let scaled_b = DVector::from_fn(m, |r, _| problem.b[r] * row_scale[r]);
            if let Ok(x) = scaled_a.svd(true, true).solve(&scaled_b, 1e-12) {
                x_ln = x;
            }
        }
        let terms = problem.objective.terms();
        let (force_scale, stress_scale) = Self::sane_scales(
            problem,
            x_ln.amax(),
            terms
                .iter()
                .fold(0.0f64, |acc, &(i, w)| acc.max((w * x_ln[i]).abs())),
            || terms.iter().fold(0.0f64, |acc, &(_, w)| acc.max(w)),
        );
        Self {
            force_scale,
            stress_scale,
            row_scale,
        }
    }
}
