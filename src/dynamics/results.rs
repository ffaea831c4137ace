//! What [`inverse_dynamics`](super::inverse_dynamics) returns: joint loads per frame, segment
//! motions, the torque summaries ([`summarise_torque`]) and the trial's [`InverseDynamics`].
//!
//! In: the loads and motions computed by the other files of the layer. Out: plain data with
//! units (sign convention of the joint loads in the module docs of [`crate::dynamics`]).

use super::bsp::{BodySegmentParameters, Segment, SegmentLengths};
use super::kinematics::EulerSequence;
use super::DynamicsOptions;
use crate::math::{Rot, Vec3};

/// The load at one joint (sign convention in the module docs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct JointLoad {
    /// Force on the distal segment, lab frame \[N\].
    pub force_lab: Vec3,
    /// Moment about the joint centre on the distal segment, lab frame \[N·m\].
    pub moment_lab: Vec3,
    /// The force in the frame of the segment it acts on \[N\].
    pub force_segment: Vec3,
    /// The moment in the frame of the segment it acts on \[N·m\].
    pub moment_segment: Vec3,
}

/// Joint loads of one frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameLoads {
    /// Wrist (on the hand; segment frame = hand).
    pub wrist: JointLoad,
    /// Elbow (on the forearm; segment frame = forearm).
    pub elbow: JointLoad,
    /// Shoulder (glenohumeral centre, on the upper arm; segment frame = upper arm).
    pub shoulder: JointLoad,
    /// Resultant shoulder torque |M_shoulder| \[N·m\].
    pub shoulder_torque_nm: f64,
    /// External elbow flexion torque: elbow moment about the forearm z (flexion) axis
    /// \[N·m\], positive = flexion must be supplied.
    pub elbow_flexion_torque_nm: f64,
}

/// Orientation and motion of one segment over a trial (one entry per frame).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SegmentMotion {
    /// `lab_from_segment` rotations (columns x, y, z of the segment frame in the lab).
    pub lab_from_segment: Vec<Rot>,
    /// The Euler-angle sequence of [`SegmentMotion::angles_rad`].
    pub sequence: EulerSequence,
    /// Orientation angles `[ψ, θ, φ]` \[rad\], unwrapped in time.
    pub angles_rad: Vec<[f64; 3]>,
    /// Angular velocity, lab frame \[rad/s\].
    pub omega: Vec<Vec3>,
    /// Angular acceleration, lab frame \[rad/s²\].
    pub alpha: Vec<Vec3>,
    /// Centre of mass, lab \[m\].
    pub com: Vec<Vec3>,
    /// Centre-of-mass acceleration, lab \[m/s²\].
    pub com_acceleration: Vec<Vec3>,
}

/// Per-trial summary of the resultant shoulder torque (docs/model.md §3 outputs).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorqueSummary {
    /// Maximum over the frames \[N·m\].
    pub max_nm: f64,
    /// Mean over the frames (uniform sampling) \[N·m\].
    pub mean_nm: f64,
    /// Time integral, trapezoid rule over the sample times \[N·m·s\].
    pub integrated_nms: f64,
    /// `max_nm / τS` \[1\].
    pub max_fraction: f64,
    /// `mean_nm / τS` \[1\].
    pub mean_fraction: f64,
    /// `integrated_nms / τS` \[s\].
    pub integrated_fraction_s: f64,
}

/// Summary of a torque series `torque_nm` at `times_s` (same length, ≥ 1 sample), normalised
/// by the strength `strength_nm` (τS). The integral is the trapezoid rule; a single sample
/// integrates to 0; an empty series gives NaN mean and −∞ maximum.
pub fn summarise_torque(torque_nm: &[f64], times_s: &[f64], strength_nm: f64) -> TorqueSummary {
    let n = torque_nm.len().min(times_s.len());
    let max_nm = torque_nm[..n]
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let mean_nm = torque_nm[..n].iter().sum::<f64>() / n as f64;
    let integrated_nms = (1..n)
        .map(|i| 0.5 * (torque_nm[i] + torque_nm[i - 1]) * (times_s[i] - times_s[i - 1]))
        .sum::<f64>();
    TorqueSummary {
        max_nm,
        mean_nm,
        integrated_nms,
        max_fraction: max_nm / strength_nm,
        mean_fraction: mean_nm / strength_nm,
        integrated_fraction_s: integrated_nms / strength_nm,
    }
}

/// Everything [`inverse_dynamics`](super::inverse_dynamics) computes for one trial.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct InverseDynamics {
    /// The motion's source, for messages.
    pub source: String,
    /// Sample times \[s\].
    pub times_s: Vec<f64>,
    /// The options used.
    pub options: DynamicsOptions,
    /// Hand load at the grip \[kg\].
    pub load_kg: f64,
    /// External force on the hand at the grip \[N\], lab frame (docs/model.md §3.4).
    pub hand_force: super::HandForce,
    /// The subject's τS \[N·m\].
    pub strength_nm: f64,
    /// Mean joint-centre lengths over the trial \[m\].
    pub lengths: SegmentLengths,
    /// Body segment parameters used.
    pub bsp: BodySegmentParameters,
    /// Which landmark pair gave the hand's ulnar direction: (ulnar, radial), e.g. ("MCP5", "MCP2").
    #[serde(deserialize_with = "crate::math::static_str::pair")]
    pub hand_axis_landmarks: (&'static str, &'static str),
    /// Hand motion (2-3-1 angles).
    pub hand: SegmentMotion,
    /// Forearm motion (3-2-1 angles).
    pub forearm: SegmentMotion,
    /// Upper-arm motion (3-2-1 angles).
    pub upper_arm: SegmentMotion,
    /// Frames (0-based) where the elbow was nearly straight and the flexion axis was blended or
    /// held (module docs).
    pub straight_elbow_frames: Vec<usize>,
    /// Dynamic joint loads, one per frame.
    pub dynamic_loads: Vec<FrameLoads>,
    /// Static joint loads (weights only), one per frame.
    pub static_loads: Vec<FrameLoads>,
    /// Summary of the dynamic resultant shoulder torque.
    pub dynamic_summary: TorqueSummary,
    /// Summary of the static resultant shoulder torque.
    pub static_summary: TorqueSummary,
}

impl SegmentMotion {
    /// The motion of frames `r` only.
    fn window(&self, r: &std::ops::Range<usize>) -> Self {
        Self {
            lab_from_segment: self.lab_from_segment[r.clone()].to_vec(),
            sequence: self.sequence,
            angles_rad: self.angles_rad[r.clone()].to_vec(),
            omega: self.omega[r.clone()].to_vec(),
            alpha: self.alpha[r.clone()].to_vec(),
            com: self.com[r.clone()].to_vec(),
            com_acceleration: self.com_acceleration[r.clone()].to_vec(),
        }
    }
}

impl InverseDynamics {
    /// The results of frames `frames` only (0-based; clamped to the trial): every per-frame
    /// series cut to them (so index 0 is the window's first frame) and the near-straight-elbow
    /// frames renumbered from it. The series are those of the whole trial — the filter and the
    /// derivatives ran over all of it — and the mean lengths, the body segment parameters and
    /// the two torque summaries stay the whole trial's.
    pub fn window(&self, frames: std::ops::Range<usize>) -> Self {
        let n = self.len();
        let r = frames.start.min(n)..frames.end.clamp(frames.start.min(n), n);
        Self {
            source: self.source.clone(),
            times_s: self.times_s[r.clone()].to_vec(),
            options: self.options,
            load_kg: self.load_kg,
            hand_force: self.hand_force,
            strength_nm: self.strength_nm,
            lengths: self.lengths,
            bsp: self.bsp,
            hand_axis_landmarks: self.hand_axis_landmarks,
            hand: self.hand.window(&r),
            forearm: self.forearm.window(&r),
            upper_arm: self.upper_arm.window(&r),
            straight_elbow_frames: self
                .straight_elbow_frames
                .iter()
                .filter(|&&f| r.contains(&f))
                .map(|f| f - r.start)
                .collect(),
            dynamic_loads: self.dynamic_loads[r.clone()].to_vec(),
            static_loads: self.static_loads[r.clone()].to_vec(),
            dynamic_summary: self.dynamic_summary,
            static_summary: self.static_summary,
        }
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.times_s.len()
    }

    /// True if there are no frames (never, for a successful result).
    pub fn is_empty(&self) -> bool {
        self.times_s.is_empty()
    }

    /// The joint loads of the variant chosen by [`DynamicsOptions::dynamic`].
    pub fn loads(&self) -> &[FrameLoads] {
        if self.options.dynamic {
            &self.dynamic_loads
        } else {
            &self.static_loads
        }
    }

    /// The summary of the variant chosen by [`DynamicsOptions::dynamic`].
    pub fn summary(&self) -> &TorqueSummary {
        if self.options.dynamic {
            &self.dynamic_summary
        } else {
            &self.static_summary
        }
    }

    /// Motion of one segment.
    pub fn segment(&self, s: Segment) -> &SegmentMotion {
        match s {
            Segment::Hand => &self.hand,
            Segment::Forearm => &self.forearm,
            Segment::UpperArm => &self.upper_arm,
        }
    }
}
