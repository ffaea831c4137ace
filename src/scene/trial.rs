//! What the trial gives a scene besides poses: the frame nearest a time, the value a muscle's
//! colour shows, the default colour range, and the bounds a camera is fitted to.
//!
//! In: a [`SceneSource`] (model and evaluation), a colour source, a frame or a time. Out:
//! frame indices, values in the source's SI unit, [`ColourRange`]s, bounds [m].

use glam::Vec3 as V3;

use super::colormap::{ColourRange, ColourSource};
use super::types::{v, BoneMeshes, SceneError, SceneSource};
use crate::model::asset::Bone;
use crate::model::geometry::{BonePoses, Model};

/// The frame whose sample time is nearest `time_s` (frame-exact: no interpolation).
pub fn frame_at_time(times_s: &[f64], time_s: f64) -> Result<usize, SceneError> {
    let (Some(first), Some(last)) = (times_s.first(), times_s.last()) else {
        return Err(SceneError::Empty);
    };
    let half_step = if times_s.len() > 1 {
        0.5 * (last - first) / (times_s.len() - 1) as f64
    } else {
        0.0
    };
    if !time_s.is_finite() || time_s < first - half_step - 1e-9 || time_s > last + half_step + 1e-9
    {
        return Err(SceneError::TimeOutside {
            time_s,
            start_s: *first,
            end_s: *last,
        });
    }
    let mut best = 0;
    for (i, t) in times_s.iter().enumerate() {
        if (t - time_s).abs() < (times_s[best] - time_s).abs() {
            best = i;
        }
    }
    Ok(best)
}

/// The value a muscle's colour shows, SI unit of the source, in frame `f`.
pub fn muscle_value(src: &SceneSource, source: ColourSource, f: usize, element: usize) -> f64 {
    let e = src.evaluation;
    let nmfp = e.frames[f].nmfp.get(element).copied().unwrap_or(0.0);
    let fmax = e.fmax_n.get(element).copied().unwrap_or(0.0);
    match source {
        ColourSource::NormalisedForce => nmfp,
        ColourSource::Force => nmfp * fmax,
        ColourSource::Stress => {
            let pcsa = src.model.elements[element].pcsa_cm2;
            if pcsa > 0.0 {
                nmfp * fmax / pcsa
            } else {
                0.0
            }
        }
        ColourSource::Length => e.geometry[f].paths[element].length,
    }
}

/// The range a source's colours span by default: nMFP 0–50 %; force, stress and length from
/// the trial's own extremes over solved frames.
pub fn default_range(src: &SceneSource, source: ColourSource) -> ColourRange {
    if source == ColourSource::NormalisedForce {
        return ColourRange::NMFP_DEFAULT;
    }
    let e = src.evaluation;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for f in 0..e.frames.len() {
        if source != ColourSource::Length && !e.frames[f].status.is_solved() {
            continue;
        }
        for i in 0..src.model.elements.len() {
            let x = muscle_value(src, source, f, i);
            if x.is_finite() {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
    }
    if !(lo.is_finite() && hi > lo) {
        return ColourRange { lo: 0.0, hi: 1.0 };
    }
    match source {
        ColourSource::Length => ColourRange { lo, hi },
        _ => ColourRange { lo: 0.0, hi },
    }
}

/// Bounds of [`trial_points`] \[m\].
pub fn trial_bounds(src: &SceneSource) -> (V3, V3) {
    let pts = trial_points(src);
    let (lo, hi) = pts.iter().fold(
        (V3::splat(f32::INFINITY), V3::splat(f32::NEG_INFINITY)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    if !lo.is_finite() {
        return (V3::ZERO, V3::ONE);
    }
    (lo, hi)
}

/// The points the default camera frames, over the whole trial, so that it stays still through
/// an image sequence \[m\]: the shoulder girdle, the arm and the hand path — the corners of the
/// clavicle, scapula, humerus, forearm and hand meshes' boxes in their poses (at most 24 frames
/// of the trial), the thorax landmarks and the target; not the whole thorax, the skull or the
/// floor.
pub fn trial_points(src: &SceneSource) -> Vec<V3> {
    let geo = &src.evaluation.geometry;
    points_of(
        src.model,
        src.bones,
        geo.len(),
        |k| &geo[k].poses,
        src.evaluation.target_point,
    )
}

/// [`trial_points`] from the bone poses of every frame of a trial (for a camera fitted to the
/// whole trial when only some frames are evaluated: [`crate::pipeline::Pipeline::bone_poses`]).
pub fn trial_points_of_poses(
    model: &Model,
    bones: &BoneMeshes,
    poses: &[BonePoses],
    target: Option<crate::math::Vec3>,
) -> Vec<V3> {
    points_of(model, bones, poses.len(), |k| &poses[k], target)
}

fn points_of<'a>(
    m: &Model,
    bones: &BoneMeshes,
    n: usize,
    pose_of: impl Fn(usize) -> &'a BonePoses,
    target: Option<crate::math::Vec3>,
) -> Vec<V3> {
    let step = n.div_ceil(24).max(1);
    let mut out = Vec::new();
    let moving = [
        Bone::Clavicle,
        Bone::Scapula,
        Bone::Humerus,
        Bone::Forearm,
        Bone::Hand,
    ];
    // Each mesh's box once (a scan of its vertices), then posed in every sampled frame.
    let boxes: Vec<_> = moving
        .iter()
        .filter_map(|&bone| {
            let b = bones.get(bone).and_then(|mesh| mesh.bounds())?;
            Some((bone, b))
        })
        .collect();
    for k in 0..n {
        if k % step != 0 && k + 1 != n {
            continue;
        }
        let poses = pose_of(k);
        for &(bone, (lo, hi)) in &boxes {
            let pose = super::types::mat4(poses.get(bone));
            for c in 0..8 {
                let p = V3::new(
                    if c & 1 == 0 { lo.x } else { hi.x },
                    if c & 2 == 0 { lo.y } else { hi.y },
                    if c & 4 == 0 { lo.z } else { hi.z },
                );
                out.push(pose.transform_point3(p));
            }
        }
    }
    // The joint centres, grip and thorax landmarks in every frame, and the target.
    let marks = [
        (Bone::Thorax, "C7"),
        (Bone::Thorax, "IJ"),
        (Bone::Thorax, "PX"),
        (Bone::Thorax, "T8"),
        (Bone::Scapula, "AI"),
        (Bone::Scapula, "ACJ"),
        (Bone::Humerus, "GH"),
        (Bone::Humerus, "EJC"),
        (Bone::Hand, "WJC"),
        (Bone::Hand, "grip"),
    ];
    let marks: Vec<_> = marks
        .iter()
        .filter_map(|&(bone, name)| Some((bone, m.landmark(bone, name)?)))
        .collect();
    for k in 0..n {
        let poses = pose_of(k);
        for (bone, p) in &marks {
            out.push(v(poses.get(*bone).apply(p)));
        }
    }
    if let Some(t) = target {
        out.push(v(t));
    }
    out
}

/// The points a camera that must hold still is framed on (the app's view): the trial's points
/// ([`trial_points`]), the context meshes (the skull and jaw, so that the head is never cut
/// off), and the grip and elbow of the arm in the postures of its usual range with the trial's
/// first torso — hanging, raised 90° in the frontal plane and forward, and overhead, the elbow
/// straight — so that posing the arm anywhere in that range keeps the hand in the picture and
/// the camera never has to re-frame as the posture changes (issue 33 item 6).
pub fn framing_points(src: &SceneSource) -> Vec<V3> {
    let mut out = trial_points(src);
    let m = src.model;
    let e = src.evaluation;
    if let Some(first) = e.geometry.first() {
        for (bone, mesh) in src.bones.context() {
            if let Some((lo, hi)) = mesh.bounds() {
                let pose = super::types::mat4(first.poses.get(*bone));
                for c in 0..8 {
                    let p = V3::new(
                        if c & 1 == 0 { lo.x } else { hi.x },
                        if c & 2 == 0 { lo.y } else { hi.y },
                        if c & 4 == 0 { lo.z } else { hi.z },
                    );
                    out.push(pose.transform_point3(p));
                }
            }
        }
    }
    let torso = e
        .postures
        .first()
        .map(|p| p.torso())
        .unwrap_or_else(|| crate::model::geometry::Posture::hanging().torso());
    let grip = m.landmark(Bone::Hand, "grip").unwrap_or_default();
    let ejc = m.landmark(Bone::Humerus, "EJC").unwrap_or_default();
    // (plane, elevation) [deg]: hanging, abducted, flexed, overhead.
    for (plane, elevation) in [(0.0, 0.0), (0.0, 90.0), (90.0, 90.0), (90.0, 170.0)] {
        let posture = crate::model::geometry::Posture {
            humerus: crate::math::Euler321::from_degrees(plane, elevation - 90.0, 0.0),
            elbow_flexion: 0.0,
            ..crate::model::geometry::Posture::hanging()
        }
        .with_torso(torso);
        let (poses, _, _) = m.pose(&posture);
        out.push(v(poses.get(Bone::Hand).apply(&grip)));
        out.push(v(poses.get(Bone::Humerus).apply(&ejc)));
    }
    out
}
