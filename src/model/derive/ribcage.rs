//! The ribcage wrap cylinder (docs/model.md §4.5): a vertical circle fitted to the DAS4 thorax
//! ellipsoid over its posterolateral wall, kept clear of the serratus rib attachments.
//!
//! In: the ellipsoid `serr_ant` (DAS thorax coordinates), the elements (their thorax points on
//! the ribcage wrap), the [`Skeleton`]. Out: a [`Ribcage`] in the thorax frame [m].

use super::frames::{lab_axes, Skeleton};
use super::reference::WrapData;
use crate::math::Vec3;
use crate::model::asset::{Bone, ElementDef};

/// The fitted cylinder in the thorax frame.
pub(super) struct Ribcage {
    /// A point of the axis [m].
    pub axis_point: Vec3,
    /// The axis direction (unit).
    pub axis_dir: Vec3,
    /// Radius [m].
    pub radius: f64,
    /// Root-mean-square misfit to the ellipsoid band [m].
    pub rms: f64,
    /// Tilt of the axis, medial at the top [deg].
    pub tilt_deg: f64,
}

/// Fit the ribcage cylinder. Cross-section at the mid-height of the hanging scapula (DAS
/// y = −0.07 m), arc from the posterior midline over the lateral wall to 30° anterior of
/// lateral (where the scapula and serratus lie); the serratus rib attachments of `elements`
/// stay 5 mm outside.
pub(super) fn fit_ribcage(wraps: &WrapData, elements: &[ElementDef], body: &Skeleton) -> Ribcage {
    let (ell_c, ell_r) = (wraps.ellipsoid_centre, wraps.ellipsoid_radii);
    let y_fit = -0.07;
    let mut band = Vec::new();
    for y in [-0.14, -0.07, 0.0] {
        let k = (1.0 - ((y - ell_c.y) / ell_r.y).powi(2)).max(0.0).sqrt();
        let (a, c) = (ell_r.x * k, ell_r.z * k);
        for i in 0..=30 {
            let t = (-30.0 + 130.0 * i as f64 / 30.0f64).to_radians();
            // x lateral, y up, z posterior (DAS thorax coordinates).
            band.push(Vec3::new(ell_c.x + a * t.cos(), y, ell_c.z + c * t.sin()));
        }
    }
    // Rib attachments of the serratus (thorax points of the wrapped elements), DAS coordinates.
    let ribs: Vec<Vec3> = elements
        .iter()
        .filter(|e| e.wrap.as_deref() == Some("ribcage"))
        .flat_map(|e| e.path.iter().filter(|a| a.bone == Bone::Thorax))
        .map(|a| Vec3::new(a.point[0], a.point[2], -a.point[1]) + body.sc_thorax_das)
        .collect();
    let fit = fit_ribcage_cylinder(&band, &ribs, y_fit, 0.005);
    Ribcage {
        axis_point: lab_axes(&fit.point) - body.frames.sc_in_thorax_lab,
        axis_dir: lab_axes(&fit.axis),
        radius: fit.radius,
        rms: fit.rms,
        tilt_deg: fit.tilt_deg,
    }
}

/// A fitted ribcage cylinder in DAS thorax coordinates.
struct CylinderFit {
    point: Vec3,
    axis: Vec3,
    radius: f64,
    rms: f64,
    tilt_deg: f64,
}

/// Least-squares cylinder through the `band` points whose radius keeps every `keep_out` point at
/// least `clearance` outside. The axis passes through (cx, y_fit, cz) and tilts by φ in the
/// frontal plane (top medial, following the taper of the upper thorax); grid search over
/// φ (0–30°, 3°) and the centre (4 mm), then refined twice (to 0.125° and 0.25 mm); radius = mean radial distance,
/// clamped to the clearance limit.
fn fit_ribcage_cylinder(
    band: &[Vec3],
    keep_out: &[Vec3],
    y_fit: f64,
    clearance: f64,
) -> CylinderFit {
    let eval = |cx: f64, cz: f64, phi: f64| -> Option<(f64, f64)> {
        let p0 = Vec3::new(cx, y_fit, cz);
        let ax = Vec3::new(-phi.sin(), phi.cos(), 0.0);
        let dist = |p: &Vec3| {
            let d = p - p0;
            (d - ax * d.dot(&ax)).norm()
        };
        let limit = keep_out.iter().map(dist).fold(f64::INFINITY, f64::min) - clearance;
        let mean = band.iter().map(dist).sum::<f64>() / band.len() as f64;
        let r = mean.min(limit);
        if r <= 0.02 {
            return None;
        }
        let rms =
            (band.iter().map(|p| (dist(p) - r).powi(2)).sum::<f64>() / band.len() as f64).sqrt();
        Some((r, rms))
    };
    let mut best = (0.0, 0.0, 0.0, 0.0, f64::INFINITY);
    for t in 0..=10 {
        let phi = (3.0 * t as f64).to_radians();
        for i in 0..=50 {
            for j in 0..=50 {
                let (cx, cz) = (-0.10 + 0.004 * i as f64, -0.05 + 0.004 * j as f64);
                if let Some((r, rms)) = eval(cx, cz, phi) {
                    if rms < best.4 {
                        best = (cx, cz, phi, r, rms);
                    }
                }
            }
        }
    }
    // Refine around the best grid point, twice.
    for (dphi, dc) in [(0.5, 0.001), (0.125, 0.00025)] {
        let (bx, bz, bphi) = (best.0, best.1, best.2);
        for t in -4..=4 {
            let phi = bphi + (dphi * t as f64).to_radians();
            for i in -4..=4 {
                for j in -4..=4 {
                    let (cx, cz) = (bx + dc * i as f64, bz + dc * j as f64);
                    if let Some((r, rms)) = eval(cx, cz, phi) {
                        if rms < best.4 {
                            best = (cx, cz, phi, r, rms);
                        }
                    }
                }
            }
        }
    }
    let (cx, cz, phi, radius, rms) = best;
    CylinderFit {
        point: Vec3::new(cx, y_fit, cz),
        axis: Vec3::new(-phi.sin(), phi.cos(), 0.0),
        radius,
        rms,
        tilt_deg: phi.to_degrees(),
    }
}
