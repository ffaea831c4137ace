//! What the trial gives a scene besides poses: the frame nearest a time, the value a muscle's
//! colour shows, the default colour range, and the bounds a camera is fitted to.
//!
//! In: a [`SceneSource`] (model and evaluation), a colour source, a frame or a time. Out:
//! frame indices, values in the source's SI unit, [`ColourRange`]s, bounds [m].

use glam::Vec3 as V3;

use super::colormap::{ColourRange, ColourSource};
use super::types::{v, SceneError, SceneSource};
use crate::model::asset::Bone;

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

/// Bounds of the skeleton over the whole trial [m] (joint centres, grip, thorax landmarks,
/// target), so that a camera fitted to them stays still through an image sequence.
pub fn trial_bounds(src: &SceneSource) -> (V3, V3) {
    let m = src.model;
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
    let mut lo = V3::splat(f32::INFINITY);
    let mut hi = V3::splat(f32::NEG_INFINITY);
    for g in &src.evaluation.geometry {
        for (bone, name) in marks {
            if let Some(p) = m.landmark(bone, name) {
                let q = v(g.poses.get(bone).apply(&p));
                lo = lo.min(q);
                hi = hi.max(q);
            }
        }
    }
    if let Some(t) = src.evaluation.target_point {
        lo = lo.min(v(t));
        hi = hi.max(v(t));
    }
    if !lo.is_finite() {
        return (V3::ZERO, V3::ONE);
    }
    // Room for the other shoulder's half of the thorax, and the bone surfaces.
    let pad = 0.06 * m.scale as f32;
    (lo - V3::splat(pad), hi + V3::splat(pad))
}
