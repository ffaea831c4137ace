//! What defines one evaluation ([`Trial`]: subject, motion source, load, muscle parameters)
//! and what its motion stage reports besides the result.
//!
//! In: values a [`crate::scenario::Scenario`] resolves to. Out: the pipeline's input.

use std::path::PathBuf;

use crate::analysis::exertion::TimeWindow;
use crate::dynamics::{HandForce, Load};
use crate::equilibrium::SystemParameters;
use crate::math::Vec3;
use crate::model::geometry::Posture;
use crate::model::rhythm::AlphaCForm;
use crate::model::subject::Subject;
use crate::motion::gaps::GapReport;
use crate::motion::joint_centres::HhcSource;
use crate::motion::reach::{ReachTiming, Target};
use crate::motion::Motion;

/// Where a trial's motion comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionSource {
    /// A synthesized reach (docs/model.md §2.3).
    Reach {
        /// Target.
        target: Target,
        /// Timing.
        timing: ReachTiming,
    },
    /// A motion file (TRC, C3D, CSV), with optional marker-name overrides.
    File {
        /// The file.
        path: PathBuf,
        /// Landmark config (TOML), if any.
        landmarks: Option<PathBuf>,
        /// Longest gap filled by linear interpolation \[frames\]
        /// ([`crate::motion::DEFAULT_MAX_GAP_FRAMES`] by default).
        max_gap_frames: usize,
        /// The file's axis convention (`--axes`); `None`: read from the thorax markers, else
        /// `zup` ([`crate::motion::axes`]).
        axes: Option<crate::motion::Axes>,
    },
    /// Landmark trajectories already in memory.
    Motion(Motion),
    /// One posture held still (docs/model.md §3.4: "a static posture … is a trial of its own"; the
    /// posture of `shoulderlab pose`): the posed model's landmarks
    /// ([`crate::motion::reach::landmark_motion`]) repeated over [`STATIC_POSTURE_FRAMES`]
    /// frames at [`STATIC_POSTURE_RATE_HZ`], because the inverse dynamics differentiates
    /// (docs/model.md §2.4.3). Every frame is the same posture; solve it against the static
    /// loads (`Trial::dynamic = false`: no inertial terms) and read any one frame.
    Posture(Posture),
}

/// Frames of a [`MotionSource::Posture`] trial: the fewest the inverse dynamics takes.
pub const STATIC_POSTURE_FRAMES: usize = crate::motion::MIN_FRAMES;
/// Sample rate of a [`MotionSource::Posture`] trial \[Hz\] (that of the synthesized reach; the
/// posture does not move, so the rate changes nothing but the times).
pub const STATIC_POSTURE_RATE_HZ: f64 = 25.0;

/// A trial: everything that defines one evaluation.
#[derive(Clone, Debug, PartialEq)]
pub struct Trial {
    /// Subject.
    pub subject: Subject,
    /// Motion source.
    pub source: MotionSource,
    /// Hand load.
    pub load: Load,
    /// External force on the hand at the grip \[N\], lab frame (docs/model.md §3.4; zero: none).
    pub hand_force: HandForce,
    /// Muscle model parameters (ϑ, bounds, disabled elements, objective).
    pub params: SystemParameters,
    /// Clavicle α_c form of the rhythm.
    pub alpha_c: AlphaCForm,
    /// Solve against the dynamic (true) or static loads.
    pub dynamic: bool,
    /// The exertion window the per-trial summaries run over ([`crate::analysis::exertion`]);
    /// `None`: lift-off to return for a synthesized reach, the whole file otherwise.
    pub window: Option<TimeWindow>,
    /// Low-pass cut-off \[Hz\] for the landmarks before differentiation (docs/model.md §2.4;
    /// `None`: the landmarks are used as given, already filtered).
    pub cutoff_hz: Option<f64>,
}

impl Trial {
    /// The exertion window of this trial for sample times `times_s` \[s\]: the one given, else
    /// for a synthesized reach lift-off to return (rest before … rest before + reach + hold +
    /// return), else the whole motion. `None` for an empty motion.
    pub fn exertion_window(&self, times_s: &[f64]) -> Option<TimeWindow> {
        if let Some(w) = self.window {
            return Some(w);
        }
        match &self.source {
            MotionSource::Reach { timing: t, .. } => TimeWindow::new(
                t.rest_before_s,
                t.rest_before_s + t.reach_s + t.hold_s + t.return_s,
            )
            .ok(),
            _ => {
                let (a, b) = (*times_s.first()?, *times_s.last()?);
                TimeWindow::new(a.max(0.0), b.max(a.max(0.0) + f64::EPSILON)).ok()
            }
        }
    }

    /// One posture held still ([`MotionSource::Posture`]) with the subject's default
    /// parameters, solved against the static loads (docs/model.md §3.4: no inertial terms).
    pub fn static_posture(subject: Subject, posture: Posture, load: Load) -> Self {
        let params = SystemParameters::for_strength(subject.strength_nm);
        Self {
            subject,
            source: MotionSource::Posture(posture),
            load,
            hand_force: HandForce::ZERO,
            params,
            alpha_c: AlphaCForm::Decision,
            dynamic: false,
            window: None,
            cutoff_hz: Some(crate::motion::filter::DEFAULT_CUTOFF_HZ),
        }
    }

    /// A synthesized reach with the subject's default parameters.
    pub fn reach(subject: Subject, target: Target, load: Load) -> Self {
        let params = SystemParameters::for_strength(subject.strength_nm);
        Self {
            subject,
            source: MotionSource::Reach {
                target,
                timing: ReachTiming::default(),
            },
            load,
            hand_force: HandForce::ZERO,
            params,
            alpha_c: AlphaCForm::Decision,
            dynamic: true,
            window: None,
            cutoff_hz: Some(crate::motion::filter::DEFAULT_CUTOFF_HZ),
        }
    }
}

/// How a trial's motion was read: what a user is told besides the result.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionReport {
    /// Gaps that were filled in a motion file (empty for synthesized reaches).
    pub gaps: GapReport,
    /// Where the length unit of a CSV file came from.
    pub unit_note: Option<String>,
    /// Markers of a motion file implausibly far from the others (one sentence each).
    pub implausible: Vec<String>,
    /// Whether HHC was given or estimated (and from which landmarks).
    pub hhc: HhcSource,
    /// For a synthesized reach: its maximum reach and torso lean.
    pub reach: Option<ReachReport>,
    /// For a motion file: the axis convention it was read in and how that was known.
    pub axes: Option<crate::motion::AxesReport>,
    /// Where the file had no hand markers: how the hand was placed from the forearm
    /// ([`crate::motion::hand`]); every command warns with its note.
    pub hand: Option<crate::motion::hand::HandPlacement>,
}

impl MotionReport {
    /// The warnings every command prints about how the motion was read (the hand placed
    /// from the forearm), one sentence each.
    pub fn warnings(&self) -> Vec<String> {
        self.hand.iter().map(|h| h.note.clone()).collect()
    }

    /// The notes every command prints, one sentence each: the axis convention where it was
    /// read from the markers and is not ShoulderLab's own `zup` (a file the markers confirm is
    /// in ShoulderLab's axes needs no word), or where `zup` was assumed unchecked. The summary
    /// JSON records the convention in every case.
    pub fn notes(&self) -> Vec<String> {
        use crate::motion::axes::{Axes, AxesSource};
        self.axes
            .iter()
            .filter(|a| match a.source {
                AxesSource::Given => false,
                AxesSource::Detected => {
                    Some(a.forward) != Axes::ZUP.forward || a.up != Axes::ZUP.up
                }
                AxesSource::Default => true,
            })
            .map(|a| a.note.clone())
            .collect()
    }
}

/// What a synthesized reach reports besides its motion (`shoulderlab reach`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachReport {
    /// Target point \[m\], lab frame.
    pub target_point: Vec3,
    /// Maximum reach along the target line \[m\].
    pub d_max_m: f64,
    /// Torso lean at the target \[rad\].
    pub torso_lean: f64,
    /// Torso twist at the target \[rad\], positive = turned right (D58).
    pub torso_twist: f64,
}
