//! The report of `shoulderlab fit-effort`: the dissertation's candidate models fitted to a
//! user's ratings, printable with `Display`.
//!
//! In: a [`RatingsTable`] (or a ratings file). Out: a [`FitReport`].

use std::fmt;
use std::path::Path;

use super::{
    eq8_terms, fit_terms, read_ratings_csv, stepwise, EffortError, FitError, FitOptions, LinearFit,
    RatingsTable, StepAction, Stepwise, Term,
};

/// Everything [`fit_effort`] fits.
#[derive(Clone, Debug, PartialEq)]
pub struct FitReport {
    /// The ratings' source.
    pub source: String,
    /// Rated trials.
    pub n: usize,
    /// Distinct subjects (0 without a `subject` column).
    pub n_subjects: usize,
    /// (a) univariate, `effort = b0 + b1·tau_n`.
    pub univariate: Result<LinearFit, FitError>,
    /// (a′) eq 7's form, through the origin: `effort = b·tau_n` (eq 7: b = 15.0).
    pub univariate_origin: Result<LinearFit, FitError>,
    /// (b) eq 8's term set ([`eq8_terms`]) with an intercept.
    pub eq8: Result<LinearFit, FitError>,
    /// (c) mixed stepwise selection.
    pub stepwise: Stepwise,
    /// The options used.
    pub options: FitOptions,
}

/// Fits the dissertation's candidate effort models to rated trials, with the chapter V
/// defaults ([`FitOptions::default`]): (a) univariate on τn (with an intercept, and through
/// the origin as eq 7), (b) eq 8's term set, (c) mixed stepwise selection over
/// [`RatingsTable::candidate_terms`]. Ordinary least squares, **fixed effects only** (no
/// subject random effect; see the module docs). A model whose columns are missing or that
/// has too few rows is reported as such, the others are still fitted.
pub fn fit_effort(ratings: &RatingsTable) -> FitReport {
    fit_effort_with(ratings, &FitOptions::default())
}

/// Reads a ratings file ([`read_ratings_csv`]) and fits it ([`fit_effort`]): the one-line
/// entry point of `shoulderlab fit-effort ratings.csv` (print the report with `{}`).
pub fn fit_effort_file(path: &Path) -> Result<FitReport, EffortError> {
    Ok(fit_effort(&read_ratings_csv(path)?))
}

/// [`fit_effort`] with explicit options.
pub fn fit_effort_with(ratings: &RatingsTable, options: &FitOptions) -> FitReport {
    let tau = [Term::column("tau_n")];
    let eq8: Vec<Term> = eq8_terms().into_iter().map(|(t, _)| t).collect();
    let candidates = options
        .candidates
        .clone()
        .unwrap_or_else(|| ratings.candidate_terms());
    FitReport {
        source: ratings.source.clone(),
        n: ratings.n_rows(),
        n_subjects: ratings.n_subjects(),
        univariate: fit_terms(ratings, "univariate (tau_n)", &tau, true),
        univariate_origin: fit_terms(ratings, "eq 7 form (tau_n, no intercept)", &tau, false),
        eq8: fit_terms(ratings, "eq 8 terms", &eq8, true),
        stepwise: stepwise(ratings, &candidates, options),
        options: options.clone(),
    }
}

/// A p-value for a table: 4 decimals, or scientific below 1e-4.
fn p_value(p: f64) -> String {
    if p < 1e-4 {
        format!("{p:.1e}")
    } else {
        format!("{p:.4}")
    }
}

fn write_fit(
    f: &mut fmt::Formatter<'_>,
    title: &str,
    fit: &Result<LinearFit, FitError>,
) -> fmt::Result {
    writeln!(f, "{title}")?;
    match fit {
        Err(e) => writeln!(f, "  not fitted: {e}"),
        Ok(fit) => {
            writeln!(
                f,
                "  n = {}, r² = {:.4}, adjusted r² = {:.4}, residual SE = {:.4}, df = {}",
                fit.n, fit.r2, fit.adj_r2, fit.residual_se, fit.df_resid
            )?;
            writeln!(
                f,
                "  {:<28} {:>12} {:>12} {:>9} {:>9}",
                "term", "estimate", "std error", "t", "p"
            )?;
            for c in &fit.coefficients {
                writeln!(
                    f,
                    "  {:<28} {:>12.6} {:>12.6} {:>9.3} {:>9}",
                    c.term,
                    c.estimate,
                    c.std_error,
                    c.t,
                    p_value(c.p)
                )?;
            }
            Ok(())
        }
    }
}

impl fmt::Display for FitReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let subjects = match self.n_subjects {
            0 => "no subject column".to_string(),
            k => format!("{k} subjects"),
        };
        writeln!(
            f,
            "Effort fits to {} ({} rated trials, {subjects})",
            self.source, self.n
        )?;
        writeln!(
            f,
            "Ordinary least squares, fixed effects only: the dissertation's subject random \
             effect is not modelled, so standard errors and p-values are optimistic for \
             repeated ratings per subject."
        )?;
        writeln!(f)?;
        write_fit(
            f,
            "(a) univariate: effort = b0 + b1·tau_n",
            &self.univariate,
        )?;
        write_fit(
            f,
            "(a') eq 7 form: effort = b·tau_n (dissertation b = 15.0)",
            &self.univariate_origin,
        )?;
        write_fit(f, "(b) eq 8 term set (dissertation r² = 0.70)", &self.eq8)?;
        let s = &self.stepwise;
        writeln!(
            f,
            "(c) mixed stepwise, p enter = {}, p remove = {}; candidates: {}",
            self.options.p_enter,
            self.options.p_remove,
            s.candidates.join(", ")
        )?;
        for (t, e) in &s.skipped {
            writeln!(f, "  skipped candidate {t}: {e}")?;
        }
        for (i, st) in s.steps.iter().enumerate() {
            let a = match st.action {
                StepAction::Enter => "enter ",
                StepAction::Remove => "remove",
            };
            writeln!(
                f,
                "  step {:>2}: {a} {:<28} F = {:>10.3}, p = {:>9}, r² = {:.4}",
                i + 1,
                st.term,
                st.f,
                p_value(st.p),
                st.r2
            )?;
        }
        if s.step_limit_reached {
            writeln!(
                f,
                "  stopped after {} steps (step limit) before converging",
                s.steps.len()
            )?;
        }
        writeln!(
            f,
            "  selected: {}",
            if s.selected.is_empty() {
                "(none: intercept only)".to_string()
            } else {
                s.selected.join(", ")
            }
        )?;
        write_fit(f, "  final stepwise model", &s.fit)
    }
}
