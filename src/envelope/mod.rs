//! The reach envelope (docs/model.md §8.1): the static hold at every point of a grid of reach
//! targets over the reachable space, for one subject, hand load, hand force and ϑ, with the
//! measures a designer compares placements by.
//!
//! In: a template [`Trial`] (its subject, load, hand force, muscle parameters and rhythm form;
//! its motion source is ignored), a model asset and an [`EnvelopeGrid`]. Out: an
//! [`Envelope`]: one [`EnvelopePoint`] per target, in grid order (azimuth slowest, distance
//! fastest), each solved, not solved, or out of reach.
//!
//! Each point is the hold of a synthesized reach to that target: the posture is
//! [`hold_posture_on_line`](crate::motion::reach::hold_posture_on_line) (the same inverse kinematics, torso lean and d_max a trial's hold
//! gets, docs/model.md §2.3), solved as a static posture (one frame, static loads,
//! [`MotionSource::Posture`](crate::pipeline::MotionSource::Posture), docs/model.md §3.4) through the same pipeline as
//! `shoulderlab pose … --json`. So a point's values are those of solving that hold on its own.
//!
//! The measures ([`Measure`], Decision D55): predicted effort by eq 7 and by eq 8 with τn the
//! hold's static resultant shoulder torque over τS, the largest nMFP, the GH contact force
//! |G| and the margin to the stability limit ([`stability_margin`](crate::equilibrium::stability_margin)). Effort needs only the
//! torque and so is given for every reachable point; the other three only where the muscle
//! forces were solved. Nothing that was not computed is a number: a missing value is `None`.
//!
//! Work: one direction (azimuth, elevation) at a time, its d_max computed once for all its
//! distances; on native targets [`compute_envelope`] runs the directions in parallel (rayon),
//! in the browser the caller steps through them between frames. The result does not depend on
//! the number of threads. An [`EnvelopeCache`] keeps, per point, what depends on the subject
//! and the target alone (the hold posture, its motion, geometry and no-load dynamics:
//! [`crate::pipeline::HoldStages`]) and the last solution; recomputing the envelope for another
//! load, hand force or model setting then runs only each hold's dynamics and a solve warm-started
//! from its previous solution (docs/model.md §8.1, Decision D64).

pub mod iso;
mod solve;

pub use solve::{compute_envelope, compute_lines, EnvelopeCache};

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use crate::math::Vec3;
use crate::model::geometry::Posture;
use crate::motion::reach::Target;
use crate::pipeline::{PercentCapable, PipelineError, Trial};

/// One axis of the grid: `start`, `start + step`, … up to `stop` (inclusive).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GridAxis {
    /// First value.
    pub start: f64,
    /// Last value (included when on a step).
    pub stop: f64,
    /// Step (> 0).
    pub step: f64,
}

impl GridAxis {
    /// An axis from `start` to `stop` by `step`.
    pub const fn new(start: f64, stop: f64, step: f64) -> Self {
        Self { start, stop, step }
    }

    /// The values (empty for an invalid axis; [`EnvelopeGrid::validate`] says why).
    pub fn values(&self) -> Vec<f64> {
        if !(self.start.is_finite() && self.stop.is_finite() && self.step.is_finite())
            || self.step <= 0.0
            || self.stop < self.start
        {
            return Vec::new();
        }
        let n = ((self.stop - self.start) / self.step + 1e-9).floor() as usize + 1;
        (0..n).map(|i| self.start + self.step * i as f64).collect()
    }

    /// Parse `START:STOP:STEP` (numbers in the axis' unit); `field` names the axis in the error.
    pub fn parse(field: &'static str, text: &str) -> Result<Self, EnvelopeError> {
        let bad = |message: &str| EnvelopeError::BadAxis {
            field,
            text: text.to_string(),
            message: message.to_string(),
        };
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        let [a, b, c] = parts[..] else {
            return Err(bad("give START:STOP:STEP, e.g. -45:135:15"));
        };
        let num = |s: &str| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| bad(&format!("{s:?} is not a finite number")))
        };
        Ok(Self::new(num(a)?, num(b)?, num(c)?))
    }
}

impl std::fmt::Display for GridAxis {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}:{}", self.start, self.stop, self.step)
    }
}

/// The target grid of an envelope (docs/model.md §8.1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnvelopeGrid {
    /// Azimuth \[deg\] from the sagittal plane, positive to the right.
    pub azimuth: GridAxis,
    /// Elevation \[deg\] of the target line above the horizontal.
    pub elevation: GridAxis,
    /// Distance [% of maximum reach along the line].
    pub distance: GridAxis,
}

/// Most points an envelope may have (a 1° × 1° × 1 % grid of the default ranges is about
/// 1.3 million; this keeps a mistyped step from running for hours).
pub const MAX_ENVELOPE_POINTS: usize = 200_000;

impl Default for EnvelopeGrid {
    /// The documented default: azimuth −45…135° by 15° (the app's target range), elevation
    /// −30…90° by 15°, distance 40…100 % by 10 %: 13 × 9 × 7 = 819 points.
    fn default() -> Self {
        Self {
            azimuth: GridAxis::new(-45.0, 135.0, 15.0),
            elevation: GridAxis::new(-30.0, 90.0, 15.0),
            distance: GridAxis::new(40.0, 100.0, 10.0),
        }
    }
}

impl EnvelopeGrid {
    /// Check every axis: a positive step, stop ≥ start, inside the targets reach synthesis
    /// takes (azimuth −90…180°, elevation −30…90°, distance above 0 and at most 100 %), and at
    /// most [`MAX_ENVELOPE_POINTS`] points.
    pub fn validate(&self) -> Result<(), EnvelopeError> {
        let axes = [
            ("azimuth", self.azimuth, -90.0, 180.0, "degrees in −90…180"),
            (
                "elevation",
                self.elevation,
                -30.0,
                90.0,
                "degrees in −30…90",
            ),
            (
                "distance",
                self.distance,
                0.0,
                100.0,
                "per cent in (0, 100]",
            ),
        ];
        for (field, a, lo, hi, range) in axes {
            let bad = |message: String| EnvelopeError::BadAxis {
                field,
                text: a.to_string(),
                message,
            };
            if !(a.step.is_finite() && a.step > 0.0) {
                return Err(bad("the step must be a positive number".into()));
            }
            if !(a.start.is_finite() && a.stop.is_finite()) || a.stop < a.start {
                return Err(bad("STOP must not be below START".into()));
            }
            let low_ok = if field == "distance" {
                a.start > lo
            } else {
                a.start >= lo
            };
            if !low_ok || a.stop > hi {
                return Err(bad(format!("give {range}")));
            }
        }
        let n = self.len();
        if n > MAX_ENVELOPE_POINTS {
            return Err(EnvelopeError::TooManyPoints {
                points: n,
                max: MAX_ENVELOPE_POINTS,
            });
        }
        Ok(())
    }

    /// Points along (azimuth, elevation, distance).
    pub fn dims(&self) -> [usize; 3] {
        [
            self.azimuth.values().len(),
            self.elevation.values().len(),
            self.distance.values().len(),
        ]
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.dims().iter().product()
    }

    /// Whether the grid has no point.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Index of point (azimuth i, elevation j, distance k) in grid order.
    pub fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        let [_, ne, nd] = self.dims();
        (i * ne + j) * nd + k
    }

    /// The targets in grid order (azimuth slowest, distance fastest).
    pub fn targets(&self) -> Vec<Target> {
        crate::motion::reach::grid_targets(
            &self.azimuth.values(),
            &self.elevation.values(),
            &self.distance.values(),
        )
    }
}

/// What became of one point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PointStatus {
    /// The hold's muscle forces were solved.
    Solved,
    /// The hold was posed, but no muscle forces balance it (docs/model.md §5.5.5).
    NotSolved,
    /// No posture reaches the target.
    Unreachable,
}

impl PointStatus {
    /// The name in the table (`solved`, `not_solved`, `unreachable`).
    pub fn name(self) -> &'static str {
        match self {
            PointStatus::Solved => "solved",
            PointStatus::NotSolved => "not_solved",
            PointStatus::Unreachable => "unreachable",
        }
    }
}

/// One point of the envelope (module docs for which values are given when).
#[derive(Clone, Debug, PartialEq)]
pub struct EnvelopePoint {
    /// The target.
    pub target: Target,
    /// Solved, not solved or out of reach.
    pub status: PointStatus,
    /// Why it is not solved (the rows that cannot be met) or out of reach.
    pub reason: Option<String>,
    /// The target point \[m\], lab frame (the grip at the hold); for a point out of reach, where
    /// it would be (None where the line has no maximum reach).
    pub target_point: Option<Vec3>,
    /// The hold posture (None out of reach).
    pub posture: Option<Posture>,
    /// Hand load \[kg\] (None out of reach).
    pub load_kg: Option<f64>,
    /// Static resultant shoulder torque at the hold [N·m].
    pub shoulder_torque_nm: Option<f64>,
    /// Effort by eq 7 [Borg CR-10, raw regression value].
    pub effort_eq7: Option<f64>,
    /// Effort by eq 8 [Borg CR-10, raw regression value].
    pub effort_eq8: Option<f64>,
    /// Largest nMFP over the elements \[1\].
    pub max_nmfp: Option<f64>,
    /// Appendix F number (1-based) of the element with the largest nMFP.
    pub max_nmfp_element: Option<usize>,
    /// |G|, the GH contact force \[N\].
    pub gh_contact_n: Option<f64>,
    /// Margin to the stability limit \[1\] ([`stability_margin`](crate::equilibrium::stability_margin)).
    pub stability_margin: Option<f64>,
    /// Percent capable of the hold posture (docs/model.md §8.2: the share of a sampled
    /// population of each sex that can hold it with this load and hand force); None out of
    /// reach, or when the envelope was computed without it ([`EnvelopeCache::set_capable`]).
    pub capable: Option<PercentCapable>,
}

impl EnvelopePoint {
    fn unreachable(target: Target, target_point: Option<Vec3>, reason: String) -> Self {
        Self {
            target,
            status: PointStatus::Unreachable,
            reason: Some(reason),
            target_point,
            posture: None,
            load_kg: None,
            shoulder_torque_nm: None,
            effort_eq7: None,
            effort_eq8: None,
            max_nmfp: None,
            max_nmfp_element: None,
            gh_contact_n: None,
            stability_margin: None,
            capable: None,
        }
    }

    /// The value of `measure` here (None where it was not computed).
    pub fn value(&self, measure: Measure) -> Option<f64> {
        match measure {
            Measure::EffortEq7 => self.effort_eq7,
            Measure::EffortEq8 => self.effort_eq8,
            Measure::MaxNmfp => self.max_nmfp,
            Measure::GhContact => self.gh_contact_n,
            Measure::StabilityMargin => self.stability_margin,
            Measure::Capable => self.capable.and_then(|c| c.lower_percent()),
        }
    }
}

/// What an envelope point is coloured by (module docs, D55).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Measure {
    /// Predicted effort, dissertation eq 7 (Borg CR-10).
    #[default]
    EffortEq7,
    /// Predicted effort, dissertation eq 8 (Borg CR-10).
    EffortEq8,
    /// The largest nMFP (%).
    MaxNmfp,
    /// The GH contact force (N).
    GhContact,
    /// The margin to the stability limit (1 = pure compression, 0 = on the limit).
    StabilityMargin,
    /// Percent capable (docs/model.md §8.2), of the sex with the lower share (%).
    Capable,
}

impl Measure {
    /// Every measure, in menu order.
    pub const ALL: [Measure; 6] = [
        Measure::EffortEq7,
        Measure::EffortEq8,
        Measure::MaxNmfp,
        Measure::GhContact,
        Measure::StabilityMargin,
        Measure::Capable,
    ];

    /// The name on the command line and in links.
    pub fn name(self) -> &'static str {
        match self {
            Measure::EffortEq7 => "effort-eq7",
            Measure::EffortEq8 => "effort-eq8",
            Measure::MaxNmfp => "max-nmfp",
            Measure::GhContact => "gh-contact",
            Measure::StabilityMargin => "stability-margin",
            Measure::Capable => "capable",
        }
    }

    /// A label for people, with the unit.
    pub fn label(self) -> &'static str {
        match self {
            Measure::EffortEq7 => "effort, eq 7 [Borg CR-10]",
            Measure::EffortEq8 => "effort, eq 8 [Borg CR-10]",
            Measure::MaxNmfp => "largest muscle force, % of capacity",
            Measure::GhContact => "GH contact force [N]",
            Measure::StabilityMargin => "margin to the stability limit [1]",
            Measure::Capable => "percent capable, the lower of women and men [%]",
        }
    }

    /// Factor from the measure's value to the unit its label shows (nMFP in %).
    pub fn display_factor(self) -> f64 {
        if self == Measure::MaxNmfp {
            100.0
        } else {
            1.0
        }
    }

    /// Whether a larger value is worse (all but the stability margin and percent capable).
    pub fn larger_is_worse(self) -> bool {
        !matches!(self, Measure::StabilityMargin | Measure::Capable)
    }

    /// Whether the envelope computes this measure only when asked (percent capable: a
    /// population's holds at every point, [`EnvelopeCache::set_capable`]).
    pub fn needs_population(self) -> bool {
        self == Measure::Capable
    }

    /// From [`Measure::name`].
    pub fn parse(text: &str) -> Result<Self, EnvelopeError> {
        Self::ALL
            .into_iter()
            .find(|m| m.name() == text.trim())
            .ok_or_else(|| EnvelopeError::UnknownMeasure {
                text: text.to_string(),
                names: Self::ALL.map(Measure::name).join(", "),
            })
    }
}

/// The envelope of one setting (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Envelope {
    /// The grid.
    pub grid: EnvelopeGrid,
    /// One point per target, in grid order.
    pub points: Vec<EnvelopePoint>,
    /// Subject name.
    pub subject: String,
    /// Stability multiplier ϑ.
    pub theta: f64,
    /// External hand force \[N\], lab frame.
    pub hand_force: [f64; 3],
}

impl Envelope {
    /// (solved, not solved, out of reach) points.
    pub fn counts(&self) -> (usize, usize, usize) {
        let n = |s| self.points.iter().filter(|p| p.status == s).count();
        (
            n(PointStatus::Solved),
            n(PointStatus::NotSolved),
            n(PointStatus::Unreachable),
        )
    }

    /// The smallest and largest value of `measure` over the points that have one.
    pub fn range(&self, measure: Measure) -> Option<(f64, f64)> {
        let mut it = self.points.iter().filter_map(|p| p.value(measure));
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
    }

    /// Each point's position \[m\], lab frame, for drawing and the iso-surface: the target point,
    /// or for a line without a maximum reach the direction at the grid's median d_max.
    pub fn positions(&self) -> Vec<Vec3> {
        let mut reach: Vec<f64> = self
            .points
            .iter()
            .filter_map(|p| Some(p.target_point?.norm() / (p.target.distance_pct / 100.0)))
            .filter(|d| d.is_finite())
            .collect();
        reach.sort_by(f64::total_cmp);
        let median = reach.get(reach.len() / 2).copied().unwrap_or(0.7);
        self.points
            .iter()
            .map(|p| {
                p.target_point.unwrap_or_else(|| {
                    p.target.direction() * (p.target.distance_pct / 100.0 * median)
                })
            })
            .collect()
    }
}

/// Why an envelope cannot be computed.
#[derive(Debug, thiserror::Error)]
pub enum EnvelopeError {
    /// A grid axis.
    #[error("envelope grid {field} `{text}`: {message}")]
    BadAxis {
        /// Axis (azimuth, elevation, distance).
        field: &'static str,
        /// As given.
        text: String,
        /// What to do.
        message: String,
    },
    /// Too fine a grid.
    #[error("the envelope grid has {points} points, more than {max}; use larger steps or narrower ranges")]
    TooManyPoints {
        /// Points asked for.
        points: usize,
        /// The limit.
        max: usize,
    },
    /// An unknown measure name.
    #[error("unknown envelope measure `{text}`; use one of {names}")]
    UnknownMeasure {
        /// As given.
        text: String,
        /// The known names.
        names: String,
    },
    /// The pipeline (subject, parameters, dynamics, solver).
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// The static hold of a target gave no frame (a bug, not bad input).
    #[error("the static hold at {0:?} gave no frame (a bug; please report it)")]
    NoFrame(Target),
    /// [`EnvelopeProgress::cancel`] was called.
    #[error("the envelope was cancelled before every point was solved")]
    Cancelled,
}

/// How far an envelope has got, and its cancel switch; clones share the state.
#[derive(Clone, Debug, Default)]
pub struct EnvelopeProgress {
    cancel: Arc<AtomicBool>,
    done: Arc<AtomicUsize>,
}

impl EnvelopeProgress {
    /// Nothing done, not cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stop at the next point: the computation returns [`EnvelopeError::Cancelled`].
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether [`EnvelopeProgress::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// Points finished so far.
    pub fn done(&self) -> usize {
        self.done.load(Ordering::Relaxed)
    }

    fn add(&self, n: usize) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }
}

/// An [`Envelope`] from points computed in grid order (by [`compute_envelope`], or by a caller
/// joining the parts [`compute_lines`] gave).
pub fn envelope_of(template: &Trial, grid: EnvelopeGrid, points: Vec<EnvelopePoint>) -> Envelope {
    Envelope {
        grid,
        points,
        subject: template.subject.name.clone(),
        theta: template.params.stability_multiplier,
        hand_force: template.hand_force.lab_n,
    }
}
