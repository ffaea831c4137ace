//! Muscle wrapping over spheres (humeral head) and cylinders (ribcage), with collision detection
//! first (dissertation eqs 3.3–3.7, docs/model.md §4.5).
//!
//! In: the two free attachment points of a path segment, the obstacle in the lab frame, and the
//! designated side. Out: either "no wrap" or the tangent points, the sampled arc and its exact
//! length.

use parry3d_f64::math::Vector as PVec;
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::{Ball, Cylinder};

use crate::math::{Rot, Vec3};

/// Segments per wrapped arc in the sampled polyline.
pub const ARC_SEGMENTS: usize = 12;

/// An obstacle in the lab frame.
#[derive(Clone, Copy, Debug)]
pub enum Obstacle {
    /// A sphere.
    Sphere {
        /// Centre [m].
        centre: Vec3,
        /// Radius [m].
        radius: f64,
    },
    /// An infinite circular cylinder.
    Cylinder {
        /// A point on the axis [m].
        point: Vec3,
        /// Unit axis.
        axis: Vec3,
        /// Radius [m].
        radius: f64,
    },
}

/// What happened to a path segment at its obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum WrapState {
    /// The element has no wrapping surface.
    None,
    /// The straight line misses the obstacle: straight path.
    Clear,
    /// The path wraps over the obstacle.
    Wrapped,
    /// An attachment point lies inside the obstacle: the straight line is kept and reported.
    AttachmentInside,
}

/// The result of wrapping one segment.
#[derive(Clone, Debug)]
pub struct Wrap {
    /// The state.
    pub state: WrapState,
    /// Points strictly between the two attachments (tangent points and arc samples), in order.
    pub points: Vec<Vec3>,
    /// Exact length from the first to the second attachment [m].
    pub length: f64,
    /// True when the path wraps on the side where the straight line passes (the short way);
    /// false when the designated side makes it go round the other way (docs/model.md §4.5).
    pub near_side: bool,
}

fn pv(v: &Vec3) -> PVec {
    PVec::new(v.x, v.y, v.z)
}

/// True if the straight segment m1–m2 passes through the obstacle (parry ray cast, solid).
pub fn segment_hits(obstacle: &Obstacle, m1: &Vec3, m2: &Vec3) -> bool {
    match *obstacle {
        Obstacle::Sphere { centre, radius } => {
            let ray = Ray::new(pv(&(m1 - centre)), pv(&(m2 - m1)));
            Ball::new(radius).cast_local_ray(&ray, 1.0, true).is_some()
        }
        Obstacle::Cylinder {
            point,
            axis,
            radius,
        } => {
            // parry's cylinder is along its local +y: rotate the axis onto y.
            let to_local = rotation_taking(&axis, &Vec3::y());
            let a = to_local * (m1 - point);
            let b = to_local * (m2 - point);
            // A finite cylinder longer than any muscle segment stands in for the infinite one.
            let half = 10.0 + a.y.abs().max(b.y.abs());
            let ray = Ray::new(pv(&a), pv(&(b - a)));
            Cylinder::new(half, radius)
                .cast_local_ray(&ray, 1.0, true)
                .is_some()
        }
    }
}

/// The rotation that takes unit vector `from` onto unit vector `to`.
fn rotation_taking(from: &Vec3, to: &Vec3) -> Rot {
    let f = from.normalize();
    let t = to.normalize();
    let c = f.dot(&t);
    let v = f.cross(&t);
    if v.norm() < 1e-12 {
        if c > 0.0 {
            return Rot::identity();
        }
        // Opposite: half turn about any perpendicular axis.
        let p = if f.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        return crate::math::rot_axis(&f.cross(&p), std::f64::consts::PI);
    }
    crate::math::rot_axis(&v, v.norm().atan2(c))
}

/// Wrap the segment m1–m2 over the obstacle on the designated `side` (a lab direction).
pub fn wrap_segment(obstacle: &Obstacle, m1: &Vec3, m2: &Vec3, side: &Vec3) -> Wrap {
    let straight = Wrap {
        state: WrapState::Clear,
        points: Vec::new(),
        length: (m2 - m1).norm(),
        near_side: true,
    };
    let inside = |p: &Vec3| match *obstacle {
        Obstacle::Sphere { centre, radius } => (p - centre).norm() <= radius,
        Obstacle::Cylinder {
            point,
            axis,
            radius,
        } => {
            let d = p - point;
            (d - axis * d.dot(&axis)).norm() <= radius
        }
    };
    if inside(m1) || inside(m2) {
        return Wrap {
            state: WrapState::AttachmentInside,
            ..straight
        };
    }
    if !segment_hits(obstacle, m1, m2) {
        return straight;
    }
    match *obstacle {
        Obstacle::Sphere { centre, radius } => {
            wrap_sphere(&centre, radius, m1, m2, side).unwrap_or(straight)
        }
        Obstacle::Cylinder {
            point,
            axis,
            radius,
        } => wrap_cylinder(&point, &axis, radius, m1, m2, side).unwrap_or(straight),
    }
}

/// A candidate wrap in the path plane: angles of the two tangent points from e1 about n.
struct Candidate {
    t1: f64,
    t2: f64,
}

fn wrap_sphere(c: &Vec3, r: f64, m1: &Vec3, m2: &Vec3, side: &Vec3) -> Option<Wrap> {
    // Dissertation eqs 3.4–3.5: the path lies in the plane (M1, M2, C); tangent points at
    // α = arccos(r/|M − C|) from each attachment direction; great-circle arc between them.
    let a = m1 - c;
    let b = m2 - c;
    let d1 = a.norm();
    let d2 = b.norm();
    let e1 = a / d1;
    let mut n = a.cross(&b);
    if n.norm() < 1e-12 * d1 * d2 {
        // Collinear with the centre: the plane is chosen to contain the side direction.
        n = e1.cross(side);
        if n.norm() < 1e-12 {
            n = e1.cross(&if e1.x.abs() < 0.9 {
                Vec3::x()
            } else {
                Vec3::y()
            });
        }
    }
    let n = n.normalize();
    let e2 = n.cross(&e1);
    let phi = b.dot(&e2).atan2(b.dot(&e1)); // in [0, π] by construction of n
    let g1 = (r / d1).acos();
    let g2 = (r / d2).acos();
    // (a) over the side between the attachments (angles increasing from e1),
    // (b) the other way round (angles decreasing through −π).
    let cand_a = Candidate {
        t1: g1,
        t2: phi - g2,
    };
    let cand_b = Candidate {
        t1: -g1,
        t2: phi + g2 - 2.0 * std::f64::consts::PI,
    };
    let dir = |t: f64| e1 * t.cos() + e2 * t.sin();
    let score = |k: &Candidate| dir(0.5 * (k.t1 + k.t2)).dot(side);
    let use_a = score(&cand_a) >= score(&cand_b);
    let k = if use_a { cand_a } else { cand_b };
    let sweep = k.t2 - k.t1;
    // Candidate (a) only touches the sphere when the line passes through it (φ > g1 + g2);
    // after the hit test this holds up to rounding.
    if use_a && sweep <= 0.0 {
        return None;
    }
    let w1 = c + dir(k.t1) * r;
    let w2 = c + dir(k.t2) * r;
    let mut points = Vec::with_capacity(ARC_SEGMENTS + 1);
    for i in 0..=ARC_SEGMENTS {
        let t = k.t1 + sweep * i as f64 / ARC_SEGMENTS as f64;
        points.push(c + dir(t) * r);
    }
    // Exact endpoints.
    points[0] = w1;
    points[ARC_SEGMENTS] = w2;
    let length = (w1 - m1).norm() + r * sweep.abs() + (m2 - w2).norm();
    Some(Wrap {
        state: WrapState::Wrapped,
        points,
        length,
        near_side: use_a,
    })
}

fn wrap_cylinder(
    p0: &Vec3,
    axis: &Vec3,
    r: f64,
    m1: &Vec3,
    m2: &Vec3,
    side: &Vec3,
) -> Option<Wrap> {
    // Dissertation eqs 3.6–3.7 (Charlton & Johnson 2001): tangents in the plane normal to the
    // axis, a helical geodesic on the surface; unrolled, the whole path is a straight line, so
    // the axial coordinate grows linearly with the projected path length.
    use std::f64::consts::TAU;
    let ax = axis.normalize();
    let u = {
        let t = if ax.x.abs() < 0.9 {
            Vec3::x()
        } else {
            Vec3::y()
        };
        (t - ax * t.dot(&ax)).normalize()
    };
    let v = ax.cross(&u);
    let proj = |p: &Vec3| {
        let d = p - p0;
        (d.dot(&u), d.dot(&v), d.dot(&ax))
    };
    let (x1, y1, h1) = proj(m1);
    let (x2, y2, h2) = proj(m2);
    let d1 = x1.hypot(y1);
    let d2 = x2.hypot(y2);
    let psi1 = y1.atan2(x1);
    let psi2 = y2.atan2(x2);
    let g1 = (r / d1).acos();
    let g2 = (r / d2).acos();
    let ccw_gap = (psi2 - psi1).rem_euclid(TAU);
    let cw_gap = (psi1 - psi2).rem_euclid(TAU);
    // Counter-clockwise about the axis: from ψ1 + g1 up to ψ2 − g2.
    let ccw = (psi1 + g1, ccw_gap - g1 - g2);
    // Clockwise: from ψ1 − g1 down by Δ.
    let cw = (psi1 - g1, -(cw_gap - g1 - g2));
    let dir2 = |t: f64| u * t.cos() + v * t.sin();
    let score = |(start, sweep): (f64, f64)| dir2(start + 0.5 * sweep).dot(side);
    let use_ccw = score(ccw) >= score(cw);
    let (start, sweep) = if use_ccw { ccw } else { cw };
    // Both gaps exceed g1 + g2 when the projected chord crosses the circle (hit test above);
    // a non-positive arc can only come from rounding at the boundary: keep the straight line.
    let touches = if use_ccw { sweep > 0.0 } else { sweep < 0.0 };
    if !touches {
        return None;
    }
    let l1 = (d1 * d1 - r * r).max(0.0).sqrt();
    let l2 = (d2 * d2 - r * r).max(0.0).sqrt();
    let arc = r * sweep.abs();
    let l2d = l1 + arc + l2;
    let dh = h2 - h1;
    let mut points = Vec::with_capacity(ARC_SEGMENTS + 1);
    for i in 0..=ARC_SEGMENTS {
        let f = i as f64 / ARC_SEGMENTS as f64;
        let t = start + sweep * f;
        let h = h1 + dh * (l1 + arc * f) / l2d;
        points.push(p0 + dir2(t) * r + ax * h);
    }
    let length = (l2d * l2d + dh * dh).sqrt();
    // The near side is the one with the shorter arc.
    let near_side = sweep.abs() <= (if use_ccw { cw.1 } else { ccw.1 }).abs();
    Some(Wrap {
        state: WrapState::Wrapped,
        points,
        length,
        near_side,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_wrap_is_tangent_and_outside() {
        let obs = Obstacle::Sphere {
            centre: Vec3::zeros(),
            radius: 0.025,
        };
        let m1 = Vec3::new(-0.06, 0.01, 0.0);
        let m2 = Vec3::new(0.06, 0.01, 0.0);
        let w = wrap_segment(&obs, &m1, &m2, &Vec3::y());
        assert_eq!(w.state, WrapState::Wrapped);
        let t1 = w.points[0];
        let t2 = *w.points.last().unwrap_or(&t1);
        assert!(t1.y > 0.0 && t2.y > 0.0, "wraps over +y");
        assert!((t1.dot(&(t1 - m1))).abs() < 1e-12);
        for p in &w.points {
            assert!(p.norm() >= 0.025 - 1e-12);
        }
    }

    #[test]
    fn cylinder_wrap_length_matches_unrolled_line() {
        let obs = Obstacle::Cylinder {
            point: Vec3::zeros(),
            axis: Vec3::z(),
            radius: 0.1,
        };
        let m1 = Vec3::new(-0.2, 0.05, -0.1);
        let m2 = Vec3::new(0.2, 0.05, 0.1);
        let w = wrap_segment(&obs, &m1, &m2, &Vec3::y());
        assert_eq!(w.state, WrapState::Wrapped);
        let poly: f64 = std::iter::once(m1)
            .chain(w.points.iter().copied())
            .chain(std::iter::once(m2))
            .collect::<Vec<_>>()
            .windows(2)
            .map(|s| (s[1] - s[0]).norm())
            .sum();
        assert!(poly <= w.length + 1e-12 && poly > w.length - 1e-3);
    }
}
