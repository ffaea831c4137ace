//! Muscle elements drawn as muscles: a fusiform tube along the element's wrapped path
//! (docs/model.md §4.4–4.5), whose radius follows the element's PCSA, lifted off the wrapping
//! surfaces by its own radius so that the wrap over the humeral head or the ribcage shows, and
//! smoothed through the bends.
//!
//! In: the scaled [`Model`], one frame's [`GeometryFrame`] and an element's [`MusclePath`]. Out:
//! a [`Mesh`] in the lab frame \[m\].
//!
//! **Radius mapping (drawing only, Decision):** a muscle of physiological cross-section PCSA
//! would be a cylinder of radius √(PCSA/π); 38 such cylinders hide each other and the bones,
//! so the belly radius is 55 % of it, r = 0.55·√(PCSA/π), clamped to 2.5–12 mm, times the
//! subject's scale and the view's width factor: PCSA 1 cm² → 3.1 mm, 5 cm² → 6.9 mm, 21 cm² → 12 mm. The
//! tube tapers to 45 % of that at the attachments (tendons).

use glam::Vec3 as V3;

use super::mesh::{self, Mesh};
use super::types::v;
use crate::model::asset::WrapKind;
use crate::model::geometry::frame::MusclePath;
use crate::model::geometry::{GeometryFrame, Model};

/// Sides of a muscle tube.
const SIDES: usize = 12;
/// Share of the physiological radius √(PCSA/π) drawn.
const RADIUS_SHARE: f64 = 0.55;
/// Radius at the attachments over the belly radius.
const TENDON_SHARE: f32 = 0.45;

/// Belly radius \[m\] of an element of PCSA `pcsa_cm2` (module docs), for a subject of `scale`
/// and a view width factor `width`.
pub fn muscle_radius(pcsa_cm2: f64, scale: f64, width: f32) -> f32 {
    let r_cm = RADIUS_SHARE * (pcsa_cm2.max(0.0) / std::f64::consts::PI).sqrt();
    ((r_cm * 0.01).clamp(0.0025, 0.012) * scale) as f32 * width
}

/// The tube of one element's path with belly radius `radius` \[m\].
pub fn muscle_tube(model: &Model, geo: &GeometryFrame, path: &MusclePath, radius: f32) -> Mesh {
    let lifted: Vec<V3> = path
        .points
        .iter()
        .map(|p| {
            let q = v(p.p);
            if p.on_wrap {
                q + outward(model, geo, p.bone, q) * radius
            } else {
                q
            }
        })
        .collect();
    let pts = smooth(&lifted, 2);
    let radii = fusiform(&pts, radius);
    mesh::tube_varying(&pts, &radii, SIDES)
}

/// The unit normal, at `q` (lab), of the wrapping surface of `bone` that `q` lies nearest to;
/// zero when the bone carries none.
fn outward(model: &Model, geo: &GeometryFrame, bone: crate::model::asset::Bone, q: V3) -> V3 {
    let pose = geo.poses.get(bone);
    let mut best = (f32::INFINITY, V3::ZERO);
    for w in model.wraps.iter().filter(|w| w.bone == bone) {
        let c = v(pose.apply(&w.centre));
        let d = q - c;
        let radial = match w.kind {
            WrapKind::Sphere => d,
            WrapKind::Cylinder => {
                let a = v(pose.rot * w.axis).normalize_or(V3::Z);
                d - a * d.dot(a)
            }
        };
        let off = (radial.length() - w.radius as f32).abs();
        if off < best.0 {
            best = (off, radial.normalize_or_zero());
        }
    }
    best.1
}

/// Chaikin corner cutting, `rounds` times, the end points kept: rounds the bends between
/// straight segments and wrap arcs.
fn smooth(points: &[V3], rounds: usize) -> Vec<V3> {
    let mut pts = points.to_vec();
    for _ in 0..rounds {
        if pts.len() < 3 {
            break;
        }
        let mut out = Vec::with_capacity(pts.len() * 2);
        out.push(pts[0]);
        for w in pts.windows(2) {
            out.push(w[0].lerp(w[1], 0.25));
            out.push(w[0].lerp(w[1], 0.75));
        }
        out.push(pts[pts.len() - 1]);
        pts = out;
    }
    pts
}

/// The radius at each point: a belly between tapered ends, by arc length.
fn fusiform(points: &[V3], radius: f32) -> Vec<f32> {
    let mut s = vec![0.0f32; points.len()];
    for i in 1..points.len() {
        s[i] = s[i - 1] + points[i].distance(points[i - 1]);
    }
    let total = s.last().copied().unwrap_or(0.0).max(1e-6);
    s.iter()
        .map(|si| {
            let t = (si / total).clamp(0.0, 1.0);
            let belly = (std::f32::consts::PI * t).sin().max(0.0).powf(0.6);
            radius * (TENDON_SHARE + (1.0 - TENDON_SHARE) * belly)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radius_follows_pcsa_within_its_clamps() {
        let r = |a: f64| muscle_radius(a, 1.0, 1.0);
        assert!((r(5.0) - 0.00694).abs() < 1e-4, "{}", r(5.0));
        assert_eq!(r(0.1), 0.0025);
        assert_eq!(r(40.0), 0.012);
        assert!(r(2.0) < r(8.0));
        assert!((muscle_radius(5.0, 1.1, 1.0) - 1.1 * r(5.0)).abs() < 1e-6);
    }

    #[test]
    fn smoothing_keeps_the_ends_and_the_belly_is_thickest() {
        let pts = [V3::ZERO, V3::X, V3::new(1.0, 1.0, 0.0)];
        let s = smooth(&pts, 2);
        assert_eq!((s[0], s[s.len() - 1]), (pts[0], pts[2]));
        assert!(s.len() > pts.len());
        let r = fusiform(&s, 1.0);
        assert!((r[0] - TENDON_SHARE).abs() < 1e-6);
        assert!(r.iter().cloned().fold(0.0, f32::max) > 0.99);
    }
}
