//! Effort prediction (docs/model.md §6; dissertation §2.4.5, eqs 7–8; chapter V).
//!
//! In: trial summaries (the normalised mean resultant shoulder torque τn of
//! [`TorqueSummary::mean_fraction`](crate::dynamics::TorqueSummary::mean_fraction)), the subject (τS, stature) and the target (elevation
//! above the seat pan, azimuth, distance). Out: a perceived effort on the **0–10 modified
//! Borg CR-10 scale** (each point ≈ 10 % of MVC).
//!
//! - [`effort_eq7`]: the univariate regression, Effort = 15.0 · τn.
//! - [`effort_eq8`]: the expanded regression (r² = 0.70).
//! - [`fit_effort`]: least-squares fits of the dissertation's candidate model forms to a
//!   user's own rated trials ([`RatingsTable`], read by [`read_ratings_csv`]), including mixed
//!   stepwise selection with partial F-tests (inclusion/exclusion p = 0.25/0.25, chapter V).
//!
//! # Scale and clamping
//! The regressions are linear and can leave the 0–10 range (a light task gives a negative
//! value, eq 8 gives 7.2 − 8.6·S + … even at τn = 0). [`effort_eq7`] and [`effort_eq8`]
//! return the **raw** regression value and never clamp. [`BorgEffort::from_raw`] clamps to
//! 0–10 and says so ([`BorgEffort::clamped`]), for displays that want the scale's range.
//!
//! # Limitation: fixed effects only
//! The dissertation's chapter V models treat the **subject as a random effect**. The fits here
//! are ordinary least squares with **fixed effects only**: the `subject` column of a ratings
//! file is read and counted, but not modelled. With repeated ratings per subject the standard
//! errors and p-values are therefore optimistic (rows of one subject are not independent), and
//! stepwise selection may keep terms that a mixed model would drop. Add per-subject columns
//! (e.g. the subject's τS or stature) as predictors to capture between-subject differences.
//!
//! # Files
//! - `equations.rs`: eqs 7–8 and the Borg clamp; `ratings.rs`: the ratings table and the
//!   regression terms built from its columns (eq 8's term set among them); `reader.rs`: the
//!   ratings CSV reader; `fit.rs`: least squares and mixed stepwise selection; `report.rs`: the
//!   fitted models and their printed report; `stats.rs`: ln Γ, the incomplete beta function, F
//!   and t tail probabilities; `error.rs`: the reading and fitting errors.

pub mod equations;
pub mod error;
pub mod fit;
pub mod ratings;
pub mod reader;
pub mod report;
pub mod stats;

pub use equations::{
    effort_eq7, effort_eq8, elevation_cm_above_seat, within_scale, BorgEffort, EffortInputs,
    BORG_MAX, BORG_MIN, EQ7_SLOPE, EQ8_AZIMUTH_CENTRE_DEG, EQ8_ELEVATION_CENTRE_CM, EQ8_INTERCEPT,
    EQ8_R2,
};
pub use error::{EffortError, FitError};
pub use fit::{
    fit_terms, stepwise, Coefficient, FitOptions, LinearFit, Step, StepAction, Stepwise,
};
pub use ratings::{
    eq8_terms, PredictorColumn, RatingsTable, Term, MIN_RATED_TRIALS, RATINGS_LABEL_COLUMNS,
};
pub use reader::{parse_ratings_csv, read_ratings_csv, RATINGS_FORMAT};
pub use report::{fit_effort, fit_effort_file, fit_effort_with, FitReport};
pub use stats::{f_sf, incomplete_beta, ln_gamma, t_two_sided_p};
