//! Least-squares fits of effort ratings (ordinary least squares, fixed effects only) and the
//! mixed stepwise selection of chapter V (partial F-tests, inclusion/exclusion p = 0.25/0.25).
//!
//! In: a [`RatingsTable`] and terms. Out: a [`LinearFit`] or a [`Stepwise`] selection.

use nalgebra::{DMatrix, DVector};

use super::error::FitError;
use super::ratings::{RatingsTable, Term};
use super::stats::{f_sf, t_two_sided_p};

/// One estimated coefficient.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficient {
    /// The term (`"intercept"` for the intercept).
    pub term: String,
    /// Estimate \[Borg per unit of the term\].
    pub estimate: f64,
    /// Standard error (OLS, fixed effects) \[same unit\].
    pub std_error: f64,
    /// t statistic, estimate / standard error.
    pub t: f64,
    /// Two-sided p-value of t with the residual degrees of freedom.
    pub p: f64,
}

/// A least-squares fit of effort ratings on a set of terms.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearFit {
    /// Model name (for reports).
    pub name: String,
    /// Whether the model has an intercept.
    pub intercept: bool,
    /// Coefficients, the intercept first when present, then the terms in order.
    pub coefficients: Vec<Coefficient>,
    /// Rated trials used.
    pub n: usize,
    /// Residual sum of squares \[Borg²\].
    pub rss: f64,
    /// Total sum of squares about the mean rating \[Borg²\].
    pub tss: f64,
    /// r² = 1 − rss/tss (about the mean also for a model without intercept, so that all
    /// models compare on one scale; it can then be negative).
    pub r2: f64,
    /// Adjusted r² = 1 − (1 − r²)(n − 1)/(n − p), p = number of coefficients.
    pub adj_r2: f64,
    /// Residual standard error √(rss / (n − p)) \[Borg\].
    pub residual_se: f64,
    /// Residual degrees of freedom n − p.
    pub df_resid: usize,
}

impl LinearFit {
    /// A coefficient by term name (`"intercept"` for the intercept).
    pub fn coefficient(&self, term: &str) -> Option<&Coefficient> {
        self.coefficients.iter().find(|c| c.term == term)
    }
}

/// Core OLS: coefficients, unscaled covariance (XᵀX)⁻¹ and rss. Columns are scaled to unit
/// norm before a Householder QR, so the rank test does not depend on the terms' units.
struct Ols {
    beta: Vec<f64>,
    cov_unscaled: DMatrix<f64>,
    rss: f64,
}

/// Relative size of an R diagonal below which a (unit-norm) column counts as dependent.
const RANK_TOLERANCE: f64 = 1e-8;

fn ols(cols: &[Vec<f64>], y: &[f64]) -> Result<Ols, usize> {
    let n = y.len();
    let p = cols.len();
    let scale: Vec<f64> = cols
        .iter()
        .map(|c| c.iter().map(|v| v * v).sum::<f64>().sqrt())
        .collect();
    if let Some(j) = scale.iter().position(|s| *s <= 0.0 || !s.is_finite()) {
        return Err(j);
    }
    let x = DMatrix::from_fn(n, p, |i, j| cols[j][i] / scale[j]);
    let qr = x.qr();
    let r = qr.r();
    for j in 0..p {
        // Each column has unit norm, so |R_jj| is the part of column j not explained by the
        // earlier ones.
        if r[(j, j)].abs() <= RANK_TOLERANCE || !r[(j, j)].is_finite() {
            return Err(j);
        }
    }
    let q = qr.q();
    let qty = q.transpose() * DVector::from_column_slice(y);
    let b_scaled = r.solve_upper_triangular(&qty).ok_or(0usize)?;
    let r_inv = r
        .solve_upper_triangular(&DMatrix::identity(p, p))
        .ok_or(0usize)?;
    let cov_scaled = &r_inv * r_inv.transpose();
    let beta: Vec<f64> = (0..p).map(|j| b_scaled[j] / scale[j]).collect();
    let cov_unscaled = DMatrix::from_fn(p, p, |i, j| cov_scaled[(i, j)] / (scale[i] * scale[j]));
    let rss = (0..n)
        .map(|i| {
            let fit: f64 = (0..p).map(|j| beta[j] * cols[j][i]).sum();
            (y[i] - fit).powi(2)
        })
        .sum();
    Ok(Ols {
        beta,
        cov_unscaled,
        rss,
    })
}

/// Fits `effort = b0 + Σ b_k term_k` (or without `b0` when `intercept` is false).
pub fn fit_terms(
    ratings: &RatingsTable,
    name: &str,
    terms: &[Term],
    intercept: bool,
) -> Result<LinearFit, FitError> {
    let n = ratings.n_rows();
    let mut cols = Vec::new();
    let mut names = Vec::new();
    if intercept {
        cols.push(vec![1.0; n]);
        names.push("intercept".to_string());
    }
    for t in terms {
        cols.push(t.checked_values(ratings)?);
        names.push(t.to_string());
    }
    let p = cols.len();
    if n <= p {
        return Err(FitError::TooFewRows { rows: n, params: p });
    }
    let core = ols(&cols, &ratings.effort).map_err(|j| FitError::Singular {
        term: names[j].clone(),
    })?;
    let mean = ratings.effort.iter().sum::<f64>() / n as f64;
    let tss: f64 = ratings.effort.iter().map(|y| (y - mean).powi(2)).sum();
    let df = n - p;
    let sigma2 = core.rss / df as f64;
    let coefficients = names
        .into_iter()
        .enumerate()
        .map(|(j, term)| {
            let estimate = core.beta[j];
            let std_error = (sigma2 * core.cov_unscaled[(j, j)]).max(0.0).sqrt();
            let t = estimate / std_error;
            let p = if std_error == 0.0 {
                if estimate == 0.0 {
                    1.0
                } else {
                    0.0
                }
            } else {
                t_two_sided_p(t, df as f64)
            };
            Coefficient {
                term,
                estimate,
                std_error,
                t,
                p,
            }
        })
        .collect();
    let r2 = if tss > 0.0 {
        1.0 - core.rss / tss
    } else {
        f64::NAN
    };
    Ok(LinearFit {
        name: name.to_string(),
        intercept,
        coefficients,
        n,
        rss: core.rss,
        tss,
        r2,
        adj_r2: 1.0 - (1.0 - r2) * (n as f64 - 1.0) / df as f64,
        residual_se: sigma2.sqrt(),
        df_resid: df,
    })
}

/// Options of [`fit_effort_with`](crate::effort::fit_effort_with).
#[derive(Clone, Debug, PartialEq)]
pub struct FitOptions {
    /// A candidate enters when its partial-F p-value is below this (chapter V: 0.25).
    pub p_enter: f64,
    /// A term leaves when its partial-F p-value is above this (chapter V: 0.25).
    pub p_remove: f64,
    /// Stepwise candidates; `None` = [`RatingsTable::candidate_terms`].
    pub candidates: Option<Vec<Term>>,
    /// Safety cap on the number of stepwise steps (entries + removals).
    pub max_steps: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            p_enter: 0.25,
            p_remove: 0.25,
            candidates: None,
            max_steps: 200,
        }
    }
}

/// Whether a stepwise step added or removed a term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepAction {
    /// Forward: the term entered.
    Enter,
    /// Backward: the term left.
    Remove,
}

/// One step of the mixed stepwise selection.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Entered or removed.
    pub action: StepAction,
    /// The term.
    pub term: String,
    /// Partial F statistic (1 numerator df) of the term, in the larger of the two models.
    pub f: f64,
    /// Its p-value.
    pub p: f64,
    /// r² after the step.
    pub r2: f64,
}

/// The result of mixed stepwise selection.
#[derive(Clone, Debug, PartialEq)]
pub struct Stepwise {
    /// Candidate terms, in the order they were offered.
    pub candidates: Vec<String>,
    /// Candidates that could not be used (column missing or of the wrong length), with the
    /// reason.
    pub skipped: Vec<(String, FitError)>,
    /// The steps in order.
    pub steps: Vec<Step>,
    /// The selected terms, in the order they entered.
    pub selected: Vec<String>,
    /// The final fit (intercept + selected terms; intercept only when nothing entered).
    pub fit: Result<LinearFit, FitError>,
    /// True when [`FitOptions::max_steps`] stopped the selection before it converged.
    pub step_limit_reached: bool,
}

/// Partial-F p-value of adding/removing one term: the larger model has `rss_big` with
/// `df_big` residual degrees of freedom.
fn partial_f(rss_small: f64, rss_big: f64, df_big: usize) -> (f64, f64) {
    let num = (rss_small - rss_big).max(0.0);
    // Noise-free data: the larger model explains everything left.
    if rss_big <= 1e-12 * rss_small.max(f64::MIN_POSITIVE) {
        return if num > 0.0 {
            (f64::INFINITY, 0.0)
        } else {
            (0.0, 1.0)
        };
    }
    let f = num / (rss_big / df_big as f64);
    (f, f_sf(f, 1.0, df_big as f64))
}

/// Mixed stepwise selection (forward entry, then backward removal after each entry, until
/// nothing changes), by partial F-tests, always with an intercept. A candidate that would
/// make the design rank deficient or leave no residual degree of freedom is not offered at
/// that step.
pub fn stepwise(ratings: &RatingsTable, candidates: &[Term], options: &FitOptions) -> Stepwise {
    let n = ratings.n_rows();
    let mut usable: Vec<(Term, Vec<f64>)> = Vec::new();
    let mut skipped = Vec::new();
    for t in candidates {
        match t.checked_values(ratings) {
            Ok(v) => usable.push((t.clone(), v)),
            Err(e) => skipped.push((t.to_string(), e)),
        }
    }
    let ones = vec![1.0; n];
    let rss_of = |set: &[usize]| -> Option<f64> {
        let mut cols = vec![ones.clone()];
        cols.extend(set.iter().map(|&k| usable[k].1.clone()));
        if n <= cols.len() {
            return None;
        }
        ols(&cols, &ratings.effort).ok().map(|o| o.rss)
    };
    let mean = ratings.effort.iter().sum::<f64>() / n as f64;
    let tss: f64 = ratings.effort.iter().map(|y| (y - mean).powi(2)).sum();
    let r2 = |rss: f64| if tss > 0.0 { 1.0 - rss / tss } else { f64::NAN };

    let mut selected: Vec<usize> = Vec::new();
    let mut rss_cur = tss;
    let mut steps = Vec::new();
    let mut step_limit_reached = false;
    'outer: loop {
        // Forward: the candidate with the smallest partial-F p-value.
        let mut best: Option<(usize, f64, f64, f64)> = None; // (k, f, p, rss)
        for k in 0..usable.len() {
            if selected.contains(&k) {
                continue;
            }
            let mut set = selected.clone();
            set.push(k);
            let Some(rss_new) = rss_of(&set) else {
                continue;
            };
            let df = n - set.len() - 1;
            let (f, p) = partial_f(rss_cur, rss_new, df);
            if best.is_none_or(|b| p < b.2 || (p == b.2 && f > b.1)) {
                best = Some((k, f, p, rss_new));
            }
        }
        let Some((k, f, p, rss_new)) = best else {
            break;
        };
        if p >= options.p_enter {
            break;
        }
        if steps.len() >= options.max_steps {
            step_limit_reached = true;
            break;
        }
        selected.push(k);
        rss_cur = rss_new;
        steps.push(Step {
            action: StepAction::Enter,
            term: usable[k].0.to_string(),
            f,
            p,
            r2: r2(rss_cur),
        });
        // Backward: drop the weakest term while its p-value exceeds p_remove.
        loop {
            let df = n - selected.len() - 1;
            let mut worst: Option<(usize, f64, f64, f64)> = None; // (index in selected, f, p, rss)
            for i in 0..selected.len() {
                let mut set = selected.clone();
                set.remove(i);
                let Some(rss_small) = rss_of(&set) else {
                    continue;
                };
                let (f, p) = partial_f(rss_small, rss_cur, df);
                if worst.is_none_or(|w| p > w.2) {
                    worst = Some((i, f, p, rss_small));
                }
            }
            match worst {
                Some((i, f, p, rss_small)) if p > options.p_remove => {
                    if steps.len() >= options.max_steps {
                        step_limit_reached = true;
                        break 'outer;
                    }
                    let k = selected.remove(i);
                    rss_cur = rss_small;
                    steps.push(Step {
                        action: StepAction::Remove,
                        term: usable[k].0.to_string(),
                        f,
                        p,
                        r2: r2(rss_cur),
                    });
                }
                _ => break,
            }
        }
    }
    let terms: Vec<Term> = selected.iter().map(|&k| usable[k].0.clone()).collect();
    Stepwise {
        candidates: usable.iter().map(|(t, _)| t.to_string()).collect(),
        skipped,
        steps,
        selected: terms.iter().map(Term::to_string).collect(),
        fit: fit_terms(ratings, "stepwise", &terms, true),
        step_limit_reached,
    }
}
