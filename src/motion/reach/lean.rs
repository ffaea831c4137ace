//! How torso and arm share a reach (docs/model.md §2.3): the hold posture of a target, the maximum
//! reach d_max along a target line and the home position on the bench.
//!
//! In: a [`Model`] and a target point \[m\] (lab). Out: the hold's [`ArmSolution`], d_max \[m\],
//! the home point \[m\].
//!
//! **Torso lean (Decision, docs/model.md §2.3).** The torso leans about L5/S1 towards the target's
//! azimuth (forward flexion, or a lateral bend for targets to the side) only as far as it must
//! to keep the hold's elbow flexion at or above [`COMFORT_ELBOW_MIN_DEG`], up to
//! [`MAX_TORSO_LEAN_DEG`]; where even the full lean does not give that (the last few per cent of
//! the maximum reach) the torso leans fully and the elbow opens, to 0° at d_max. The lean is
//! the least one found by bisection, a continuous function of the target. Targets too close to
//! the shoulder for the elbow to fold to (150°) are reached by leaning away from them (up to
//! [`MAX_TORSO_LEAN_AWAY_DEG`]).
//!
//! **Torso twist (Decisions D58, D59, docs/model.md §2.3).** A seated person reaching behind
//! the frontal plane turns the torso towards the target: the twist is the target's azimuth
//! beyond ±90° (from the seat-pan centre), up to [`MAX_TORSO_TWIST_DEG`], so that a far target
//! lies no further behind the shoulder than the torso can turn; in full up to
//! [`TWIST_FULL_ELEVATION_DEG`] of elevation, and above it fading with the horizontal share of
//! the target's direction, cos E / cos [`TWIST_FULL_ELEVATION_DEG`], to none straight overhead
//! (azimuth undefined); targets in front or to the side get none. It is a function of the
//! target alone, continuous except straight behind (180°). The fade is ours (D59): with the
//! cos²E of D58 a target up and behind the shoulder (azimuth 120°, elevation 70°) got 3.5° of
//! twist and its reach 115–120° of external rotation.
//!
//! **Maximum reach** d_max(A, E) is the distance along the target line at which the grip just
//! reaches with the elbow fully extended and the torso leaning [`MAX_TORSO_LEAN_DEG`] (and
//! twisted by [`torso_twist`]).
//!
//! **Home position.** The hand rests on the bench top in front of the subject
//! ([`home_point`]), where it is supported; the dissertation gives no dimensions.

use std::cell::Cell;

use crate::math::{deg, Vec3};
use crate::model::asset::Bone;
use crate::model::geometry::{Model, Posture, Torso};

use super::arm::{solve_arm_from, ArmChain};
use super::limits::{
    COMFORT_ELBOW_MIN_DEG, ELBOW_RANGE_DEG, MAX_TORSO_LEAN_AWAY_DEG, MAX_TORSO_LEAN_DEG,
    MAX_TORSO_TWIST_DEG, TWIST_FULL_ELEVATION_DEG,
};
use super::types::ArmSolution;

/// Lateral offset of the home point from the hanging arm's GH [m, mean-male size].
pub const HOME_LATERAL_M: f64 = 0.05;

/// Home position of the grip \[m\] (lab): on the bench top, 35 cm in front of, 30 cm below and
/// [`HOME_LATERAL_M`] lateral to the glenohumeral centre of the hanging arm, scaled with the
/// subject (for the mean male the bench top lies about 0.3 m above the seat, the hand about
/// 0.46 m from the shoulder, the elbow flexed about 90°). Away from the hanging arm on purpose:
/// there the plane of elevation is undefined and the rhythm, which depends on it, would make
/// the posture jump; the lateral offset keeps the elbow lateral of the shoulder at home, so
/// that no reach takes the plane of elevation across ±180°, where the rhythm regression
/// (eqs 3.1–3.2, not periodic in α) jumps.
pub fn home_point(model: &Model) -> Vec3 {
    let (poses, _, _) = model.pose(&Posture::hanging());
    poses.get(Bone::Humerus).origin + Vec3::new(HOME_LATERAL_M, 0.35, -0.30) * model.scale
}

/// Direction of the torso lean for a target point \[rad\]: the target's azimuth from straight
/// ahead, limited to a lateral bend (a seated person does not lean backwards to the side).
/// A target on the seat's vertical axis (within [`ON_AXIS_M`]) has no azimuth: forward, so
/// that a target straight overhead is the same whatever azimuth it was given (its direction's
/// cos 90° is 6e-17, not 0).
pub fn lean_azimuth(target: &Vec3) -> f64 {
    if target.x.hypot(target.y) < ON_AXIS_M {
        return 0.0;
    }
    target.x.atan2(target.y).clamp(deg(-90.0), deg(90.0))
}

/// A target point closer than this to the seat's vertical axis \[m\] is on it ([`lean_azimuth`]).
pub const ON_AXIS_M: f64 = 1e-9;

/// Torso twist for a target point \[rad\] (module docs, D58, D59): its azimuth from straight
/// ahead beyond ±90°, up to [`MAX_TORSO_TWIST_DEG`], in full for a target up to
/// [`TWIST_FULL_ELEVATION_DEG`] above the seat-pan centre, above that times
/// cos E / cos [`TWIST_FULL_ELEVATION_DEG`] (none for a target straight overhead, where the
/// azimuth is undefined); positive (turning right) for targets behind on the right.
pub fn torso_twist(target: &Vec3) -> f64 {
    let azimuth = target.x.atan2(target.y);
    let behind = azimuth.abs() - std::f64::consts::FRAC_PI_2;
    // Behind implies a horizontal offset (atan2(0, 0) = 0), so the norm is not 0 here.
    if behind > 0.0 {
        let cos_e = target.x.hypot(target.y) / target.norm();
        let weight = (cos_e / deg(TWIST_FULL_ELEVATION_DEG).cos()).min(1.0);
        azimuth.signum() * behind.min(deg(MAX_TORSO_TWIST_DEG)) * weight
    } else {
        0.0
    }
}

/// The torso of a reach to `target` leaning `lean` \[rad\]: towards [`lean_azimuth`], twisted by
/// [`torso_twist`].
pub fn torso_for(target: &Vec3, lean: f64) -> Torso {
    Torso {
        lean,
        azimuth: lean_azimuth(target),
        twist: torso_twist(target),
    }
}

/// IK at a given torso lean towards (or away from) the target's azimuth, its GH iteration
/// started from `start`, the last posture found (the searches below try neighbouring leans one
/// after another; each search starts from the hanging arm, so its answer depends on the target
/// alone).
fn arm_at_lean(
    model: &Model,
    target: &Vec3,
    lean: f64,
    start: &Cell<Posture>,
) -> Option<ArmSolution> {
    let s = solve_arm_from(model, target, torso_for(target, lean), &start.get())?;
    start.set(s.posture);
    Some(s)
}

/// The least lean in (0, `limit`] (or [`limit`, 0) for a negative limit) at which `ok` holds,
/// by a scan of 9 steps and bisection; `None` if it holds nowhere.
fn least_lean(limit: f64, ok: &dyn Fn(f64) -> bool) -> Option<f64> {
    let mut lo = 0.0;
    let mut hi = None;
    for k in 1..=9 {
        let t = limit * k as f64 / 9.0;
        if ok(t) {
            hi = Some(t);
            break;
        }
        lo = t;
    }
    let mut hi = hi?;
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
        if (hi - lo).abs() < 1e-10 {
            break;
        }
    }
    Some(hi)
}

/// Whether `target` is closer to the shoulder than the grip comes with the elbow fully flexed
/// (upright torso twisted as for this target, the hanging arm's GH: the twist moves the
/// shoulder, D59).
fn too_close(model: &Model, target: &Vec3) -> bool {
    let upright = Posture::hanging().with_torso(torso_for(target, 0.0));
    let (poses, _, _) = model.pose(&upright);
    let gh = poses.get(Bone::Humerus).origin;
    (target - gh).norm() < ArmChain::of(model).reach(deg(ELBOW_RANGE_DEG.1))
}

/// The least lean in (0, `max`] at which the elbow flexion reaches the comfortable minimum:
/// a scan of 9 steps, then the Illinois (modified regula falsi) method on θ(lean) − θ_min,
/// which is smooth where the arm reaches; bisection where it does not.
fn comfortable_lean(
    model: &Model,
    target: &Vec3,
    start: &Cell<Posture>,
    max: f64,
    comfortable: &dyn Fn(f64) -> bool,
) -> Option<ArmSolution> {
    let comfort = deg(COMFORT_ELBOW_MIN_DEG);
    let f = |t: f64| {
        arm_at_lean(model, target, t, start).map(|s| (s.posture.elbow_flexion - comfort, s))
    };
    let mut lo = (0.0, f(0.0).map(|x| x.0));
    let mut hi = None;
    for k in 1..=9 {
        let t = max * k as f64 / 9.0;
        match f(t) {
            Some((v, s)) if v >= 0.0 => {
                hi = Some((t, v, s));
                break;
            }
            other => lo = (t, other.map(|x| x.0)),
        }
    }
    let (mut b, mut fb, mut best) = hi?;
    let Some(mut fa) = lo.1 else {
        // Not reached at the lower end: bisect on "comfortable".
        return least_lean(max, comfortable).and_then(|t| arm_at_lean(model, target, t, start));
    };
    let mut a = lo.0;
    let mut side = 0;
    for _ in 0..60 {
        let t = (a * fb - b * fa) / (fb - fa);
        let Some((ft, s)) = f(t) else { break };
        if ft >= 0.0 {
            b = t;
            fb = ft;
            best = s;
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            a = t;
            fa = ft;
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
        if fb.abs() < 1e-10 || (b - a).abs() < 1e-12 {
            break;
        }
    }
    Some(best)
}

/// The hold posture for `target` \[m\] (module docs: the torso leans only as far as the
/// comfortable elbow minimum needs), or `None` if no lean reaches it.
pub fn reach_posture(model: &Model, target: &Vec3) -> Option<ArmSolution> {
    let start = &Cell::new(Posture::hanging());
    let comfort = deg(COMFORT_ELBOW_MIN_DEG);
    let max = deg(MAX_TORSO_LEAN_DEG);
    let upright = arm_at_lean(model, target, 0.0, start);
    if let Some(s) = upright.filter(|s| s.posture.elbow_flexion >= comfort) {
        return Some(s);
    }
    let reaches = |t: f64| arm_at_lean(model, target, t, start).is_some();
    if upright.is_none() && too_close(model, target) {
        // Too close for the elbow to fold to: lean away.
        let t = least_lean(-deg(MAX_TORSO_LEAN_AWAY_DEG), &reaches)?;
        return arm_at_lean(model, target, t, start);
    }
    let comfortable = |t: f64| {
        arm_at_lean(model, target, t, start).is_some_and(|s| s.posture.elbow_flexion >= comfort)
    };
    if let Some(s) = comfortable_lean(model, target, start, max, &comfortable) {
        return Some(s);
    }
    // Beyond the comfortable reach: full lean, the elbow opens (to 0° at d_max).
    if let Some(s) = arm_at_lean(model, target, max, start) {
        return Some(s);
    }
    if upright.is_some() {
        return upright;
    }
    let t = least_lean(max, &reaches)?;
    arm_at_lean(model, target, t, start)
}

/// Farthest point [m from the seat centre] of the line along `u` that the grip reaches with a
/// straight elbow at torso lean `lean` [rad], or `None`: the line meets the sphere about GH of
/// the straight arm's radius; GH follows the arm through the rhythm to a fixed point. The torso
/// twists towards `u` as a hold there would ([`torso_twist`]).
fn straight_reach_at(model: &Model, u: &Vec3, lean: f64) -> Option<f64> {
    let chain = ArmChain::of(model);
    let radius = chain.reach(0.0);
    let torso = torso_for(u, lean);
    let mut posture = Posture::hanging().with_torso(torso);
    let to_thorax = model.thorax_pose(&torso).rot.transpose();
    let mut d = 0.0;
    for _ in 0..50 {
        let (poses, _, _) = model.pose(&posture);
        let gh = poses.get(Bone::Humerus).origin;
        // |u d − gh| = R, the far root.
        let b = u.dot(&gh);
        let disc = b * b - gh.norm_squared() + radius * radius;
        if disc < 0.0 {
            return None;
        }
        let d_new = b + disc.sqrt();
        let converged = (d_new - d).abs() < 1e-11;
        d = d_new;
        if converged {
            break;
        }
        // The straight arm pointing there; its GH for the next round.
        let w = (to_thorax * (u * d - gh)).normalize();
        let r = chain.humerus_rot(0.0, &w);
        posture.humerus = crate::math::Euler321::from_rot_near(&r, w.y.atan2(w.x));
        posture.elbow_flexion = 0.0;
    }
    Some(d)
}

/// Maximum reach d_max \[m\] along the unit direction `u` from the seat-pan centre (MODEL.md
/// §2.2): the farthest point of the line the grip reaches with a straight elbow and the torso
/// leaning towards it by one of 0, 5°, … [`MAX_TORSO_LEAN_DEG`] (for most lines the full lean).
pub fn max_reach(model: &Model, u: &Vec3) -> f64 {
    let at = |k: usize| straight_reach_at(model, u, deg(MAX_TORSO_LEAN_DEG) * k as f64 / 9.0);
    // Most lines reach farthest at full lean, the reach still growing towards it and beyond
    // the upright reach: then the other leans need not be tried.
    let (full, next, upright) = (at(9), at(8), at(0));
    let d = match (full, next, upright) {
        (Some(f), Some(n), u) if f > n && u.is_none_or(|u| f >= u) => f,
        _ => (0..=9).filter_map(at).fold(0.0, f64::max),
    };
    // 0.1 mm inside, so that the inverse kinematics, iterating GH on its own, reaches it.
    (d - 1e-4).max(0.0)
}
