//! Reach synthesis (docs/model.md §2.2–§2.3): a seated subject reaches from a home position to a
//! target, holds, and returns; arm posture by inverse kinematics of the model's own chain.
//!
//! In: a [`Model`] (scaled to the subject), a [`Target`], [`ReachTiming`]. Out: a
//! [`SynthesizedTrial`]: the same [`Motion`] a file gives (landmark trajectories at 25 Hz) plus the
//! posture angles of every frame.
//!
//! Decisions (documented here once):
//! - **Seat and manikin.** The lab origin is the seat-pan centre; the thorax stands on L5/S1 as
//!   the model asset places it (`reference.l5s1_in_lab`, scaled with the subject), so the shoulder
//!   sits about 0.6 m above the seat for the mean male.
//! - **Home position.** The hand rests on the front of the thigh ([`home_point`]), posed by the
//!   same inverse kinematics as every other frame.
//! - **Elbow swivel.** The one redundant degree of freedom of the arm is fixed by keeping the
//!   elbow in the vertical plane through the shoulder–wrist axis, below it ("elbow down", the
//!   lowest-potential-energy choice for the upper arm).
//! - **Torso lean.** Targets the upright arm cannot reach (low or far ones) are reached by leaning
//!   the torso about L5/S1 towards the target's azimuth (forward flexion, or a lateral bend for
//!   targets to the side), by the least angle that makes the target reachable, up to
//!   [`MAX_TORSO_LEAN_DEG`]; targets too close to the shoulder for the elbow to fold to are
//!   reached by leaning away from them (up to [`MAX_TORSO_LEAN_AWAY_DEG`]). The lean follows the
//!   same minimum-jerk profile as the hand.
//! - **Maximum reach** d_max(A, E) is the distance along the target line at which the grip just
//!   reaches with the elbow fully extended and the torso leaning at most [`MAX_TORSO_LEAN_DEG`].
//! - **Phases**: rest 0.5 s, reach 1.5 s (minimum jerk, Flash & Hogan 1985), hold 3 s, return
//!   1.5 s, rest to 7 s: 175 frames at 25 Hz.

use std::collections::BTreeMap;

use crate::math::{deg, Vec3};
use crate::model::asset::Bone;
use crate::model::geometry::{BonePoses, Model, Posture};
use crate::motion::Motion;

/// Largest torso lean towards a target [deg].
pub const MAX_TORSO_LEAN_DEG: f64 = 45.0;
/// Largest torso lean away from a target that is too close to fold the arm to [deg].
pub const MAX_TORSO_LEAN_AWAY_DEG: f64 = 30.0;
/// Inverse-kinematics tolerance on the grip position [m].
pub const IK_TOLERANCE_M: f64 = 1e-6;

/// A reach target (docs/model.md §2.2, dissertation §2.3.7).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Target {
    /// Azimuth A [deg] from the sagittal plane, positive to the subject's right.
    pub azimuth_deg: f64,
    /// Elevation E [deg] of the line from the seat-pan centre above the horizontal.
    pub elevation_deg: f64,
    /// Distance D [% of maximum reach] along that line.
    pub distance_pct: f64,
}

impl Target {
    /// Unit direction of the target line from the seat-pan centre: (cosE sinA, cosE cosA, sinE).
    pub fn direction(&self) -> Vec3 {
        let (a, e) = (deg(self.azimuth_deg), deg(self.elevation_deg));
        Vec3::new(e.cos() * a.sin(), e.cos() * a.cos(), e.sin())
    }
}

/// Timing of a synthesized trial [s] and its sample rate [Hz].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ReachTiming {
    /// Rest before the reach.
    pub rest_before_s: f64,
    /// Reach duration.
    pub reach_s: f64,
    /// Hold at the target.
    pub hold_s: f64,
    /// Return duration.
    pub return_s: f64,
    /// Total trial length (rest after the return fills it).
    pub total_s: f64,
    /// Sample rate.
    pub sample_rate_hz: f64,
}

impl Default for ReachTiming {
    fn default() -> Self {
        Self {
            rest_before_s: 0.5,
            reach_s: 1.5,
            hold_s: 3.0,
            return_s: 1.5,
            total_s: 7.0,
            sample_rate_hz: 25.0,
        }
    }
}

/// Phase of a frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// At home before the reach.
    RestBefore,
    /// Moving to the target.
    Reach,
    /// At the target.
    Hold,
    /// Moving home.
    Return,
    /// At home after the return.
    RestAfter,
}

/// A synthesized reach trial.
#[derive(Clone, Debug)]
pub struct SynthesizedTrial {
    /// The target.
    pub target: Target,
    /// Target point [m], lab frame.
    pub target_point: Vec3,
    /// Maximum reach along the target line [m].
    pub d_max_m: f64,
    /// Home grip position [m].
    pub home_point: Vec3,
    /// Torso lean at the target [rad] (negative: away from the target).
    pub torso_lean: f64,
    /// Direction of the torso lean [rad] (0 = forward, positive to the right).
    pub torso_lean_azimuth: f64,
    /// Landmark trajectories (same type as a motion file gives).
    pub motion: Motion,
    /// Posture of every frame.
    pub postures: Vec<Posture>,
    /// Phase of every frame.
    pub phases: Vec<Phase>,
}

/// Why a reach could not be synthesized.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ReachError {
    /// Distance over 100 % (or not positive), or angles out of range.
    #[error("target field `{field}` = {value}: {message}")]
    BadTarget {
        /// Field name.
        field: &'static str,
        /// Value.
        value: f64,
        /// What to do.
        message: String,
    },
    /// The arm cannot reach the point.
    #[error("target at azimuth {azimuth}°, elevation {elevation}°, {distance_m:.3} m from the seat centre is out of reach ({reason}); lower the distance")]
    Unreachable {
        /// Azimuth [deg].
        azimuth: f64,
        /// Elevation [deg].
        elevation: f64,
        /// Distance [m].
        distance_m: f64,
        /// Why.
        reason: String,
    },
    /// Timing values that make no trial.
    #[error("timing field `{field}` = {value}: {message}")]
    BadTiming {
        /// Field.
        field: &'static str,
        /// Value.
        value: f64,
        /// What to do.
        message: &'static str,
    },
}

/// An arm posture found by inverse kinematics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmSolution {
    /// The posture (humerus angles, elbow flexion, torso lean; forearm rotation 0).
    pub posture: Posture,
    /// Remaining distance between the grip and the target [m].
    pub error_m: f64,
}

fn grip_of(model: &Model, poses: &BonePoses) -> Vec3 {
    poses
        .get(Bone::Hand)
        .apply(&model.landmark(Bone::Hand, "grip").unwrap_or_default())
}

/// Inverse kinematics of the model's own chain (docs/model.md §2.3): the posture that puts the grip
/// at `target` [m] with the torso leaning `torso.0` [rad] towards azimuth `torso.1` [rad], or
/// `None` if the grip cannot get there.
///
/// 1. Elbow flexion from the shoulder–grip distance: in the humerus frame the grip lies at
///    v(θ) = (L_h, 0, 0) + Rz(θ)·g_f (g_f = grip in the forearm frame), and |v(θ)| decreases
///    monotonically with θ; solved by bisection.
/// 2. Humerus orientation: the rotation that takes v(θ) onto the lab vector GH → target and puts
///    the elbow in the vertical plane through that vector, below it (elbow-swivel heuristic; for a
///    straight arm the grip offset takes the elbow's place).
/// 3. GH moves with the humerus through the rhythm: steps 1–2 repeat to a fixed point of GH.
pub fn solve_arm(
    model: &Model,
    target: &Vec3,
    torso: (f64, f64),
    alpha_hint: f64,
) -> Option<ArmSolution> {
    let l_h = model.landmark(Bone::Humerus, "EJC").unwrap_or_default().x;
    let g = model.landmark(Bone::Hand, "grip").unwrap_or_default();
    let v_of = |theta: f64| {
        let (sn, c) = theta.sin_cos();
        Vec3::new(l_h + c * g.x - sn * g.y, sn * g.x + c * g.y, g.z)
    };
    let theta_max = deg(150.0);
    let mut posture = Posture {
        humerus: crate::math::Euler321 {
            alpha: alpha_hint,
            beta: deg(-60.0),
            gamma: 0.0,
        },
        elbow_flexion: deg(30.0),
        forearm_rotation: 0.0,
        torso_flexion: torso.0,
        torso_azimuth: torso.1,
    };
    let mut gh_prev = Vec3::repeat(f64::INFINITY);
    for _ in 0..60 {
        let (poses, _, _) = model.pose(&posture);
        let gh = poses.get(Bone::Humerus).origin;
        if (gh - gh_prev).norm() < 1e-12 {
            break;
        }
        gh_prev = gh;
        let w = target - gh;
        let dist = w.norm();
        // 1. Elbow flexion.
        let (d_max, d_min) = (v_of(0.0).norm(), v_of(theta_max).norm());
        if dist > d_max + 1e-12 || dist < d_min {
            return None;
        }
        // |v(θ)|² = l_h² + |g|² + 2 l_h (g_x cos θ − g_y sin θ)
        //        = l_h² + |g|² + 2 l_h ρ cos(θ + φ), ρ = |(g_x, g_y)|, φ = atan2(g_y, g_x),
        // so |v(θ)| = dist in closed form (the root a bisection on [0, θ_max] converges to).
        let rho = g.x.hypot(g.y);
        let k = (dist * dist - l_h * l_h - g.norm_squared()) / (2.0 * l_h * rho);
        let theta = (k.clamp(-1.0, 1.0).acos() - g.y.atan2(g.x)).clamp(0.0, theta_max);
        // 2. Humerus orientation in the lab.
        let v = v_of(theta);
        let a = v.normalize();
        let ex = Vec3::x();
        let b = (ex - a * ex.dot(&a))
            .try_normalize(1e-12)
            .unwrap_or_else(|| {
                // Grip exactly on the humerus axis: any perpendicular will do.
                (Vec3::y() - a * a.y).normalize()
            });
        let big_a = w / dist;
        let down = Vec3::new(0.0, 0.0, -1.0);
        let big_b = (down - big_a * down.dot(&big_a))
            .try_normalize(1e-9)
            .unwrap_or_else(|| (Vec3::y() - big_a * big_a.y).normalize());
        let from = crate::math::Rot::from_columns(&[a, b, a.cross(&b)]);
        let to = crate::math::Rot::from_columns(&[big_a, big_b, big_a.cross(&big_b)]);
        let lab_from_humerus = to * from.transpose();
        let sternum = poses.get(Bone::Thorax).rot;
        let hum = crate::math::Euler321::from_rot_near(
            &(sternum.transpose() * lab_from_humerus),
            posture.humerus.alpha,
        );
        posture.humerus = hum;
        posture.elbow_flexion = theta;
    }
    // 4. Near the hanging arm the rhythm depends on the plane of elevation and axial rotation,
    //    which are ill-defined there, so the fixed point can stall between branches: finish
    //    with minimum-norm Gauss–Newton steps on (α, β, γ, θ) for the grip position.
    let grip_at = |p: &Posture| {
        let (poses, _, _) = model.pose(p);
        grip_of(model, &poses)
    };
    let mut err = grip_at(&posture) - target;
    for _ in 0..30 {
        if err.norm() < 0.01 * IK_TOLERANCE_M {
            break;
        }
        let h = 1e-7;
        let mut j = nalgebra::Matrix3x4::<f64>::zeros();
        for k in 0..4 {
            let mut p = posture;
            match k {
                0 => p.humerus.alpha += h,
                1 => p.humerus.beta += h,
                2 => p.humerus.gamma += h,
                _ => p.elbow_flexion += h,
            }
            let d = (grip_at(&p) - target - err) / h;
            j.set_column(k, &d);
        }
        let jjt = j * j.transpose();
        let Some(y) = jjt.lu().solve(&err) else { break };
        let step = j.transpose() * y;
        let mut p = posture;
        p.humerus.alpha -= step[0];
        p.humerus.beta -= step[1];
        p.humerus.gamma -= step[2];
        p.elbow_flexion = (p.elbow_flexion - step[3]).clamp(0.0, theta_max);
        let e = grip_at(&p) - target;
        if e.norm() >= err.norm() {
            break;
        }
        posture = p;
        err = e;
    }
    Some(ArmSolution {
        posture,
        error_m: err.norm(),
    })
}

/// Home position of the grip [m]: resting on the front of the thigh, 35 cm in front of and 30 cm
/// below the glenohumeral centre of the hanging arm (scaled with the subject). Away from the
/// hanging arm on purpose: there the plane of elevation is undefined and the rhythm, which
/// depends on it, would make the posture jump.
pub fn home_point(model: &Model) -> Vec3 {
    let (poses, _, _) = model.pose(&Posture::hanging());
    poses.get(Bone::Humerus).origin + Vec3::new(0.0, 0.35, -0.30) * model.scale
}

/// The first stage of [`reach_posture`]: the upright posture, else a bracket of the least lean.
enum LeanScan {
    /// Reached without leaning.
    Upright(ArmSolution),
    /// Not reached at lean `lo`, reached at `hi` (rad).
    Bracket { lo: f64, hi: f64 },
    /// Not reached at any lean tried.
    Unreachable,
}

/// IK at a given torso lean towards (or away from) the target's azimuth.
fn arm_at_lean(model: &Model, target: &Vec3, lean: f64) -> Option<ArmSolution> {
    let hint = target.y.atan2(target.x);
    // Lean direction: the target's azimuth from straight ahead, limited to a lateral bend
    // (a seated person does not lean backwards to the side).
    let az = target.x.atan2(target.y).clamp(deg(-90.0), deg(90.0));
    solve_arm(model, target, (lean, az), hint).filter(|s| s.error_m < IK_TOLERANCE_M)
}

fn lean_scan(model: &Model, target: &Vec3) -> LeanScan {
    if let Some(s) = arm_at_lean(model, target, 0.0) {
        return LeanScan::Upright(s);
    }
    // Too far or too close at the upright posture?
    let (poses, _, _) = model.pose(&Posture::hanging());
    let gh = poses.get(Bone::Humerus).origin;
    let l_h = model.landmark(Bone::Humerus, "EJC").unwrap_or_default().x;
    let too_close = (target - gh).norm() < 0.5 * l_h;
    let limit = if too_close {
        -deg(MAX_TORSO_LEAN_AWAY_DEG)
    } else {
        deg(MAX_TORSO_LEAN_DEG)
    };
    let mut lo = 0.0;
    for k in 1..=9 {
        let t = limit * k as f64 / 9.0;
        if arm_at_lean(model, target, t).is_some() {
            return LeanScan::Bracket { lo, hi: t };
        }
        lo = t;
    }
    LeanScan::Unreachable
}

/// Reach `target` with the least torso lean: towards the target's azimuth when it is too far
/// (up to [`MAX_TORSO_LEAN_DEG`]), away from it when it is too close for the elbow to fold (up to
/// [`MAX_TORSO_LEAN_AWAY_DEG`]).
pub fn reach_posture(model: &Model, target: &Vec3) -> Option<ArmSolution> {
    let (mut lo, mut hi) = match lean_scan(model, target) {
        LeanScan::Upright(s) => return Some(s),
        LeanScan::Unreachable => return None,
        LeanScan::Bracket { lo, hi } => (lo, hi),
    };
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if arm_at_lean(model, target, mid).is_some() {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    arm_at_lean(model, target, hi)
}

/// Whether [`reach_posture`] finds a posture for `target` (without searching for the least
/// lean, which the answer does not depend on).
fn reachable(model: &Model, target: &Vec3) -> bool {
    !matches!(lean_scan(model, target), LeanScan::Unreachable)
}

/// Maximum reach d_max [m] along the direction of `target` (docs/model.md §2.2).
pub fn max_reach(model: &Model, target: &Target) -> f64 {
    let u = target.direction();
    let (mut lo, mut hi) = (0.05, 1.70);
    // Reachability along the line is an interval [d_min, d_max]; near the seat the arm may
    // not bend enough, so start from a distance that is reachable.
    let mut found = false;
    for k in 0..33 {
        let d = 0.05 + 0.05 * k as f64;
        if reachable(model, &(u * d)) {
            lo = d;
            found = true;
        } else if found {
            hi = d;
            break;
        }
    }
    if !found {
        return 0.0;
    }
    for _ in 0..25 {
        let mid = 0.5 * (lo + hi);
        if reachable(model, &(u * mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// Synthesize a reach trial (docs/model.md §2.3).
pub fn synthesize_reach(
    model: &Model,
    target: &Target,
    timing: &ReachTiming,
) -> Result<SynthesizedTrial, ReachError> {
    let bad = |field: &'static str, value: f64, message: &str| ReachError::BadTarget {
        field,
        value,
        message: message.to_string(),
    };
    if !(target.azimuth_deg.is_finite() && (-90.0..=180.0).contains(&target.azimuth_deg)) {
        return Err(bad(
            "azimuth",
            target.azimuth_deg,
            "give degrees in −90…180 (positive to the right)",
        ));
    }
    if !(target.elevation_deg.is_finite() && (-30.0..=90.0).contains(&target.elevation_deg)) {
        return Err(bad(
            "elevation",
            target.elevation_deg,
            "give degrees in −30…90 above the horizontal",
        ));
    }
    if !(target.distance_pct.is_finite() && target.distance_pct > 0.0) {
        return Err(bad(
            "distance",
            target.distance_pct,
            "give a positive percentage of the maximum reach",
        ));
    }
    if target.distance_pct > 100.0 {
        return Err(bad(
            "distance",
            target.distance_pct,
            "is beyond the maximum reach (100 %); the arm cannot get there",
        ));
    }
    let t = timing;
    for (field, v) in [
        ("rest_before_s", t.rest_before_s),
        ("reach_s", t.reach_s),
        ("hold_s", t.hold_s),
        ("return_s", t.return_s),
        ("sample_rate_hz", t.sample_rate_hz),
    ] {
        if !(v.is_finite() && v >= 0.0)
            || (field == "sample_rate_hz" && v <= 0.0)
            || (field == "reach_s" && v <= 0.0)
        {
            return Err(ReachError::BadTiming {
                field,
                value: v,
                message: "must be a finite, non-negative number (reach and sample rate positive)",
            });
        }
    }
    let end_return = t.rest_before_s + t.reach_s + t.hold_s + t.return_s;
    if !(t.total_s.is_finite() && t.total_s >= end_return) {
        return Err(ReachError::BadTiming {
            field: "total_s",
            value: t.total_s,
            message: "must be at least rest + reach + hold + return",
        });
    }

    let d_max = max_reach(model, target);
    let distance = target.distance_pct / 100.0 * d_max;
    let target_point = target.direction() * distance;
    let unreachable = |reason: &str| ReachError::Unreachable {
        azimuth: target.azimuth_deg,
        elevation: target.elevation_deg,
        distance_m: distance,
        reason: reason.to_string(),
    };
    if d_max <= 0.0 {
        return Err(unreachable("no point of this line is within reach"));
    }
    let at_target = reach_posture(model, &target_point)
        .ok_or_else(|| unreachable("inverse kinematics found no posture"))?;
    let torso_target = at_target.posture.torso_flexion;
    let torso_azimuth = at_target.posture.torso_azimuth;
    let home_point = home_point(model);
    let home = solve_arm(model, &home_point, (0.0, 0.0), deg(90.0))
        .filter(|x| x.error_m < IK_TOLERANCE_M)
        .ok_or_else(|| unreachable("the home position is out of reach for this subject"))?
        .posture;

    let n = (t.total_s * t.sample_rate_hz).round() as usize;
    let mut postures = Vec::with_capacity(n);
    let mut phases = Vec::with_capacity(n);
    for i in 0..n {
        let time = i as f64 / t.sample_rate_hz;
        let (phase, s) = if time < t.rest_before_s {
            (Phase::RestBefore, 0.0)
        } else if time < t.rest_before_s + t.reach_s {
            (Phase::Reach, min_jerk((time - t.rest_before_s) / t.reach_s))
        } else if time < t.rest_before_s + t.reach_s + t.hold_s {
            (Phase::Hold, 1.0)
        } else if time < end_return && t.return_s > 0.0 {
            (
                Phase::Return,
                1.0 - min_jerk((time - t.rest_before_s - t.reach_s - t.hold_s) / t.return_s),
            )
        } else {
            (Phase::RestAfter, 0.0)
        };
        let posture = if s == 0.0 {
            home
        } else if s == 1.0 {
            at_target.posture
        } else {
            // The hand moves on a straight minimum-jerk path; the torso lean follows the same
            // profile. Near home the path may pass closer than the arm can fold (it cannot):
            // blend from the home posture there.
            let p = home_point + (target_point - home_point) * s;
            let hint = postures
                .last()
                .map_or(at_target.posture.humerus.alpha, |q: &Posture| {
                    q.humerus.alpha
                });
            // Where the interpolated lean does not suffice (a path passing close to the
            // shoulder), this frame takes the least lean that reaches its point.
            match solve_arm(model, &p, (torso_target * s, torso_azimuth), hint)
                .filter(|x| x.error_m < IK_TOLERANCE_M)
                .or_else(|| reach_posture(model, &p))
            {
                Some(x) => x.posture,
                None => {
                    return Err(unreachable(&format!(
                        "the hand path is out of reach at t = {time:.2} s"
                    )))
                }
            }
        };
        postures.push(posture);
        phases.push(phase);
    }
    let motion = landmark_motion(
        model,
        &postures,
        t.sample_rate_hz,
        &format!(
            "synthesized reach: azimuth {}°, elevation {}°, distance {} %",
            target.azimuth_deg, target.elevation_deg, target.distance_pct
        ),
    );
    Ok(SynthesizedTrial {
        target: *target,
        target_point,
        d_max_m: d_max,
        home_point,
        torso_lean: torso_target,
        torso_lean_azimuth: torso_azimuth,
        motion,
        postures,
        phases,
    })
}

/// Landmarks written for each posture (model name → motion name).
pub const MOTION_LANDMARKS: [(Bone, &str, &str); 17] = [
    (Bone::Thorax, "IJ", "IJ"),
    (Bone::Thorax, "PX", "PX"),
    (Bone::Thorax, "C7", "C7"),
    (Bone::Thorax, "T8", "T8"),
    (Bone::Thorax, "L5S1", "L5S1"),
    (Bone::Thorax, "SCJ", "SCJ"),
    (Bone::Scapula, "ACJ", "AC"),
    (Bone::Scapula, "GH", "HHC"),
    (Bone::Humerus, "EL", "EL"),
    (Bone::Humerus, "EM", "EM"),
    (Bone::Humerus, "EJC", "EJC"),
    (Bone::Forearm, "RS", "RS"),
    (Bone::Forearm, "US", "US"),
    (Bone::Forearm, "WJC", "WJC"),
    (Bone::Hand, "grip", "grip"),
    (Bone::Hand, "MCP2", "MCP2"),
    (Bone::Hand, "MCP5", "MCP5"),
];

/// Landmark trajectories of the model posed frame by frame.
pub fn landmark_motion(
    model: &Model,
    postures: &[Posture],
    sample_rate_hz: f64,
    source: &str,
) -> Motion {
    let mut landmarks: BTreeMap<String, Vec<Vec3>> = BTreeMap::new();
    for p in postures {
        let (poses, _, _) = model.pose(p);
        for (bone, name, out) in MOTION_LANDMARKS {
            let local = model.landmark(bone, name).unwrap_or_default();
            landmarks
                .entry(out.to_string())
                .or_default()
                .push(poses.get(bone).apply(&local));
        }
    }
    Motion {
        source: source.to_string(),
        sample_rate_hz,
        times_s: (0..postures.len())
            .map(|i| i as f64 / sample_rate_hz)
            .collect(),
        landmarks,
    }
}

/// The dissertation's study grid (docs/model.md §2.2): 5 azimuths × 3 elevations × 2 distances,
/// minus elevation 0 at azimuths −30° and 0° (occluded by the bench): 26 targets; with the three
/// loads (0, 25, 50 %) these are the 78 unique reaches.
pub fn dissertation_targets() -> Vec<Target> {
    grid_targets(
        &[-30.0, 0.0, 45.0, 90.0, 120.0],
        &[0.0, 35.0, 70.0],
        &[60.0, 85.0],
    )
    .into_iter()
    .filter(|t| !(t.elevation_deg == 0.0 && (t.azimuth_deg == -30.0 || t.azimuth_deg == 0.0)))
    .collect()
}

/// The three hand loads of the study [% of strength].
pub const DISSERTATION_LOADS_PCT: [f64; 3] = [0.0, 25.0, 50.0];

/// A custom full grid of targets.
pub fn grid_targets(azimuths: &[f64], elevations: &[f64], distances: &[f64]) -> Vec<Target> {
    let mut v = Vec::new();
    for &a in azimuths {
        for &e in elevations {
            for &d in distances {
                v.push(Target {
                    azimuth_deg: a,
                    elevation_deg: e,
                    distance_pct: d,
                });
            }
        }
    }
    v
}
