//! A synthesized reach trial (docs/model.md §2.3): home → target → home on a minimum-jerk path,
//! each frame posed by the arm's inverse kinematics.
//!
//! In: a [`Model`] (scaled to the subject), a [`Target`], [`ReachTiming`]. Out: a
//! [`SynthesizedTrial`].
//!
//! Phases: rest 0.5 s, reach 1.5 s (minimum jerk, Flash & Hogan 1985), hold 3 s, return 1.5 s,
//! rest to 7 s: 175 frames at 25 Hz. The path parameter s(t) follows the minimum-jerk profile;
//! the torso lean and twist follow it too (lean(s) = s · hold lean, likewise the twist). The hold posture is
//! [`reach_posture`] of the target, the same posture a hold solved on its own gets; every other
//! frame depends only on s and the target.
//!
//! **Hand path (Decision, docs/model.md §2.3).** The hand moves about the shoulder, not on a straight
//! line: its distance from the shoulder centre c (the hanging arm's GH, carried with the torso's
//! lean and twist) and the azimuth and elevation of its direction from c change linearly with s
//! ([`HandPath`]). A straight line from the bench to a target above and behind the shoulder
//! passes closer to the shoulder than the elbow can fold, and a great circle from the bench to
//! a low target behind passes under the shoulder, where the plane of elevation is undefined;
//! the path about the shoulder does neither.

use crate::math::Vec3;
use crate::model::asset::Bone;
use crate::model::geometry::{Model, Posture, Torso};

use super::arm::{solve_arm, solve_arm_from};
use super::landmarks::landmark_motion;
use super::lean::{home_point, max_reach, reach_posture};
use super::types::{Phase, ReachError, ReachTiming, SynthesizedTrial, Target};

fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

/// Refuse targets outside −90…180° azimuth, −30…90° elevation, 0 < D ≤ 100 %.
fn validate_target(target: &Target) -> Result<(), ReachError> {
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
    Ok(())
}

/// Refuse timings that make no trial.
fn validate_timing(t: &ReachTiming) -> Result<(), ReachError> {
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
    Ok(())
}

/// Phase and path parameter s ∈ [0, 1] (0 home, 1 target) at `time` \[s\].
pub fn phase_at(t: &ReachTiming, time: f64) -> (Phase, f64) {
    let hold_start = t.rest_before_s + t.reach_s;
    let return_start = hold_start + t.hold_s;
    if time < t.rest_before_s {
        (Phase::RestBefore, 0.0)
    } else if time < hold_start {
        (Phase::Reach, min_jerk((time - t.rest_before_s) / t.reach_s))
    } else if time < return_start {
        (Phase::Hold, 1.0)
    } else if time < return_start + t.return_s && t.return_s > 0.0 {
        (
            Phase::Return,
            1.0 - min_jerk((time - return_start) / t.return_s),
        )
    } else {
        (Phase::RestAfter, 0.0)
    }
}

/// The hand's path from home (s = 0) to the target (s = 1) about the shoulder (module docs).
#[derive(Clone, Copy, Debug)]
pub struct HandPath {
    centre: (Vec3, Vec3),
    dir: (Vec3, Vec3),
    radius: (f64, f64),
}

impl HandPath {
    /// The path from `home` \[m\] to `target` \[m\] (lab) for the hold's torso `torso` (its lean
    /// and twist reached along the path in proportion to s).
    pub fn new(model: &Model, home: &Vec3, target: &Vec3, torso: Torso) -> Self {
        let centre = |s: f64| {
            let p = Posture::hanging().with_torso(torso.scaled(s));
            model.pose(&p).0.get(Bone::Humerus).origin
        };
        let (c0, c1) = (centre(0.0), centre(1.0));
        Self {
            centre: (c0, c1),
            dir: ((home - c0).normalize(), (target - c1).normalize()),
            radius: ((home - c0).norm(), (target - c1).norm()),
        }
    }

    /// The grip's point \[m\] at path parameter s ∈ [0, 1]: azimuth (the shorter way round) and
    /// elevation of the direction from the shoulder centre change linearly with s, so that the
    /// path passes neither under nor over the shoulder (where the plane of elevation, and with
    /// it the rhythm, turns fast).
    pub fn at(&self, s: f64) -> Vec3 {
        let c = self.centre.0 + (self.centre.1 - self.centre.0) * s;
        let r = self.radius.0 + (self.radius.1 - self.radius.0) * s;
        let sph = |d: &Vec3| (d.x.atan2(d.y), d.z.clamp(-1.0, 1.0).asin());
        let ((az0, el0), (az1, el1)) = (sph(&self.dir.0), sph(&self.dir.1));
        let mut daz = az1 - az0;
        if daz > std::f64::consts::PI {
            daz -= std::f64::consts::TAU;
        } else if daz < -std::f64::consts::PI {
            daz += std::f64::consts::TAU;
        }
        let (az, el) = (az0 + daz * s, el0 + (el1 - el0) * s);
        c + Vec3::new(el.cos() * az.sin(), el.cos() * az.cos(), el.sin()) * r
    }
}

/// The hold of a reach: its posture, the target point and the line's maximum reach.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HoldPosture {
    /// The hold posture ([`reach_posture`] of the target point).
    pub posture: Posture,
    /// The target point \[m\], lab frame: distance % of `d_max_m` along the target line.
    pub target_point: Vec3,
    /// Maximum reach d_max along the target line \[m\] ([`max_reach`]).
    pub d_max_m: f64,
}

/// The hold posture of a reach to `target` (docs/model.md §2.3): the posture a synthesized
/// trial holds and that the reach envelope (`crate::envelope`) solves at each target. Errors
/// name the bad target field, or say why the target is out of reach.
pub fn hold_posture(model: &Model, target: &Target) -> Result<HoldPosture, ReachError> {
    validate_target(target)?;
    hold_posture_on_line(model, target, max_reach(model, &target.direction()))
}

/// [`hold_posture`] with the line's maximum reach `d_max_m` \[m\] already known (the envelope
/// computes it once per direction for all its distances; [`max_reach`] gives it). The target
/// must be valid (`hold_posture` checks it).
pub fn hold_posture_on_line(
    model: &Model,
    target: &Target,
    d_max_m: f64,
) -> Result<HoldPosture, ReachError> {
    let distance = target.distance_pct / 100.0 * d_max_m;
    let target_point = target.direction() * distance;
    if d_max_m <= 0.0 || !d_max_m.is_finite() {
        return Err(ReachError::LineOutOfReach {
            azimuth: target.azimuth_deg,
            elevation: target.elevation_deg,
        });
    }
    let posture = reach_posture(model, &target_point)
        .ok_or_else(|| ReachError::Unreachable {
            azimuth: target.azimuth_deg,
            elevation: target.elevation_deg,
            distance_m: distance,
            reason: "inverse kinematics found no posture".to_string(),
            advice: "lower the distance",
        })?
        .posture;
    Ok(HoldPosture {
        posture,
        target_point,
        d_max_m,
    })
}

/// Synthesize a reach trial (docs/model.md §2.3; module docs).
pub fn synthesize_reach(
    model: &Model,
    target: &Target,
    timing: &ReachTiming,
) -> Result<SynthesizedTrial, ReachError> {
    validate_timing(timing)?;
    let t = timing;
    let HoldPosture {
        posture: hold,
        target_point,
        d_max_m: d_max,
    } = hold_posture(model, target)?;
    let unreachable = |reason: &str, advice: &'static str| ReachError::Unreachable {
        azimuth: target.azimuth_deg,
        elevation: target.elevation_deg,
        distance_m: target_point.norm(),
        reason: reason.to_string(),
        advice,
    };
    let torso = hold.torso();
    let home_point = home_point(model);
    let home = solve_arm(model, &home_point, torso.scaled(0.0))
        .ok_or_else(|| {
            unreachable(
                "the home position is out of reach for this subject",
                "check the subject's stature and segment lengths",
            )
        })?
        .posture;

    let path = HandPath::new(model, &home_point, &target_point, torso);
    let n = (t.total_s * t.sample_rate_hz).round() as usize;
    let mut postures: Vec<Posture> = Vec::with_capacity(n);
    let mut phases = Vec::with_capacity(n);
    // The reach and the return pass the same s values: pose each once.
    let mut cache: Vec<(f64, Posture)> = Vec::new();
    for i in 0..n {
        let time = i as f64 / t.sample_rate_hz;
        let (phase, s) = phase_at(t, time);
        let posture = if s == 0.0 {
            home
        } else if s == 1.0 {
            hold
        } else if let Some((_, p)) = cache.iter().find(|(c, _)| (c - s).abs() < 1e-12) {
            *p
        } else {
            let p = path.at(s);
            let start = postures.last().copied().unwrap_or(home);
            // Where the interpolated lean does not suffice, this frame takes its own lean.
            let x = solve_arm_from(model, &p, torso.scaled(s), &start)
                .or_else(|| reach_posture(model, &p))
                .ok_or_else(|| {
                    unreachable(
                        &format!("the hand path is out of reach at t = {time:.2} s"),
                        "lower the distance",
                    )
                })?;
            cache.push((s, x.posture));
            x.posture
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
        torso_lean: torso.lean,
        torso_lean_azimuth: torso.azimuth,
        torso_twist: torso.twist,
        motion,
        postures,
        phases,
    })
}
