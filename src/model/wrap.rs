//! Muscle wrapping over spheres (humeral head) and cylinders (ribcage, elbow), by the quadrant
//! rule (dissertation eqs 3.3–3.7, docs/model.md §4.5): a segment wraps on its designated side
//! whenever its straight line meets the obstacle or passes it on the wrong side — about a
//! cylinder, unless its arc would pass the side opposite the designated one (Decision D68).
//!
//! In: the two free attachment points of a path segment, the obstacle in the lab frame, and the
//! designated side (spheres) or winding sense (cylinders). Out: either "no wrap" or the tangent
//! points, the sampled arc and its exact length.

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
        /// Centre \[m\].
        centre: Vec3,
        /// Radius \[m\].
        radius: f64,
    },
    /// A circular cylinder, finite or infinite.
    Cylinder {
        /// A point on the axis, the middle of its length \[m\].
        point: Vec3,
        /// Unit axis.
        axis: Vec3,
        /// Radius \[m\].
        radius: f64,
        /// Half its length along the axis \[m\], `f64::INFINITY` for an infinite one.
        half_length: f64,
    },
}

/// What happened to a path segment at its obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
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
    /// Exact length from the first to the second attachment \[m\].
    pub length: f64,
    /// The share of the tension that goes the other way round a sphere where the two ways score
    /// alike ([`split_fraction`], docs/model.md §4.5.4); `None` for all of it along `points`.
    pub split: Option<Split>,
}

/// The other way round a sphere, taken by a share of the tension.
#[derive(Clone, Debug)]
pub struct Split {
    /// Share of the tension, 0 < fraction ≤ 0.5.
    pub fraction: f64,
    /// Points strictly between the two attachments (empty: the straight line).
    pub points: Vec<Vec3>,
    /// Exact length of that way \[m\].
    pub length: f64,
}

/// Width of the band of score differences over which a sphere's two ways share the tension
/// (docs/model.md §4.5.4, Decision D52).
pub const SPLIT_BAND: f64 = 0.25;

/// The share of the tension that goes the less designated way round a sphere, from the
/// difference `delta` ≥ 0 between the two ways' scores (dot products of their arc midpoints
/// with the designated side): ½ at a tie, falling smoothly (C¹) to 0 at [`SPLIT_BAND`]. A broad
/// muscle over a ball drapes both ways where neither side is the clear one; the share keeps
/// the path's length and its pulls continuous where the choice of side flips.
pub fn split_fraction(delta: f64) -> f64 {
    let x = (delta / SPLIT_BAND).clamp(0.0, 1.0);
    0.5 * (1.0 - x * x * (3.0 - 2.0 * x))
}

/// The sense in which a path goes round a cylinder's axis, from its first attachment to its
/// second: counter-clockwise or clockwise looking down the axis (docs/model.md §4.5.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Winding {
    /// Counter-clockwise about the axis (right-hand rule).
    CounterClockwise,
    /// Clockwise about the axis.
    Clockwise,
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
            half_length,
        } => cylinder_hits(&point, &axis, radius, half_length, m1, m2),
    }
}

/// True if the straight segment m1–m2 passes through the solid cylinder (parry ray cast).
fn cylinder_hits(
    point: &Vec3,
    axis: &Vec3,
    radius: f64,
    half_length: f64,
    m1: &Vec3,
    m2: &Vec3,
) -> bool {
    // parry's cylinder is along its local +y: rotate the axis onto y.
    let to_local = rotation_taking(axis, &Vec3::y());
    let a = to_local * (m1 - point);
    let b = to_local * (m2 - point);
    // An infinite cylinder: a finite one longer than the segment stands in for it.
    let half = if half_length.is_finite() {
        half_length
    } else {
        10.0 + a.y.abs().max(b.y.abs())
    };
    let ray = Ray::new(pv(&a), pv(&(b - a)));
    Cylinder::new(half, radius)
        .cast_local_ray(&ray, 1.0, true)
        .is_some()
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

/// Wrap the segment m1–m2 over the obstacle on the designated `side` (a lab direction), by the
/// quadrant rule (docs/model.md §4.5.4): the path is straight only while the straight line passes
/// clear of the obstacle on the designated side; when it meets the obstacle or passes on the
/// other side, it goes round the designated side. For a cylinder, `winding` fixes the sense round
/// the axis (the element's sense, chosen once at the reference posture); without it the sense is
/// the one whose arc faces `side` in this posture ([`winding_toward`]). A cylinder path whose
/// arc between the tangent points would pass the azimuth opposite `side` stays straight
/// (Decision D68): where the attachments' azimuths cross near the designated side, the fixed
/// sense would otherwise send the path almost a full turn round.
pub fn wrap_segment(
    obstacle: &Obstacle,
    m1: &Vec3,
    m2: &Vec3,
    side: &Vec3,
    winding: Option<Winding>,
) -> Wrap {
    let straight = Wrap {
        state: WrapState::Clear,
        points: Vec::new(),
        length: (m2 - m1).norm(),
        split: None,
    };
    let inside = |p: &Vec3| match *obstacle {
        Obstacle::Sphere { centre, radius } => (p - centre).norm() <= radius,
        Obstacle::Cylinder {
            point,
            axis,
            radius,
            half_length,
        } => {
            let d = p - point;
            (d - axis * d.dot(&axis)).norm() <= radius && d.dot(&axis).abs() <= half_length
        }
    };
    if inside(m1) || inside(m2) {
        return Wrap {
            state: WrapState::AttachmentInside,
            ..straight
        };
    }
    match *obstacle {
        Obstacle::Sphere { centre, radius } => {
            wrap_sphere(&centre, radius, m1, m2, side).unwrap_or(straight)
        }
        Obstacle::Cylinder {
            point,
            axis,
            radius,
            half_length,
        } => wrap_cylinder(&point, &axis, (radius, half_length), m1, m2, winding, side)
            .unwrap_or(straight),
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
    // One way's path: None for candidate (a) when the segment does not pass through the
    // sphere (φ ≤ g1 + g2: M2 seen from M1), i.e. the straight line. Candidate (b), round the
    // other side from the line, always wraps (sweep < 0): the quadrant rule.
    let way = |k: &Candidate, is_a: bool| -> Option<(Vec<Vec3>, f64)> {
        let sweep = k.t2 - k.t1;
        if is_a && sweep <= 0.0 {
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
        Some((
            points,
            (w1 - m1).norm() + r * sweep.abs() + (m2 - w2).norm(),
        ))
    };
    let (sa, sb) = (score(&cand_a), score(&cand_b));
    let use_a = sa >= sb;
    let fraction = split_fraction((sa - sb).abs());
    let (main, other) = if use_a {
        (way(&cand_a, true), way(&cand_b, false))
    } else {
        (way(&cand_b, false), way(&cand_a, true))
    };
    let straight_length = (m2 - m1).norm();
    let split = (fraction > 0.0).then(|| {
        let (points, length) = other.unwrap_or((Vec::new(), straight_length));
        Split {
            fraction,
            points,
            length,
        }
    });
    match main {
        Some((points, length)) => Some(Wrap {
            state: WrapState::Wrapped,
            points,
            length,
            split,
        }),
        // The designated way is the straight line; a share may still go round the far side.
        None => split.map(|split| Wrap {
            state: WrapState::Clear,
            points: Vec::new(),
            length: straight_length,
            split: Some(split),
        }),
    }
}

/// Cross-section coordinates of a cylinder: an orthonormal pair (u, v = a × u) across the unit
/// axis `a`, so that angles about the axis grow counter-clockwise.
fn cross_section(axis: &Vec3) -> (Vec3, Vec3, Vec3) {
    let ax = axis.normalize();
    let t = if ax.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let u = (t - ax * t.dot(&ax)).normalize();
    let v = ax.cross(&u);
    (ax, u, v)
}

/// The two ways round a cylinder's axis from m1 to m2, as (start angle, signed sweep) of the
/// arc between the tangent points: counter-clockwise (sweep ≥ 0 when it touches) and clockwise
/// (sweep ≤ 0 when it touches). Also the projected distances and heights.
struct CylinderWays {
    ccw: (f64, f64),
    cw: (f64, f64),
    d: [f64; 2],
    h: [f64; 2],
}

fn cylinder_ways(
    p0: &Vec3,
    frame: &(Vec3, Vec3, Vec3),
    r: f64,
    m1: &Vec3,
    m2: &Vec3,
) -> CylinderWays {
    use std::f64::consts::TAU;
    let (ax, u, v) = frame;
    let proj = |p: &Vec3| {
        let d = p - p0;
        (d.dot(u), d.dot(v), d.dot(ax))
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
    CylinderWays {
        // Counter-clockwise about the axis: from ψ1 + g1 up to ψ2 − g2.
        ccw: (psi1 + g1, ccw_gap - g1 - g2),
        // Clockwise: from ψ1 − g1 down by Δ.
        cw: (psi1 - g1, -(cw_gap - g1 - g2)),
        d: [d1, d2],
        h: [h1, h2],
    }
}

/// The winding whose arc midpoint faces `side` (a lab direction) for the segment m1–m2 about
/// the cylinder (point `p0`, unit `axis`, radius `r`): the designated side turned into a sense
/// (docs/model.md §4.5.4). Ties go counter-clockwise.
pub fn winding_toward(
    p0: &Vec3,
    axis: &Vec3,
    r: f64,
    m1: &Vec3,
    m2: &Vec3,
    side: &Vec3,
) -> Winding {
    let frame = cross_section(axis);
    facing(&cylinder_ways(p0, &frame, r, m1, m2), &frame, side)
}

/// The way of `ways` whose arc midpoint faces `side`; ties go counter-clockwise.
fn facing(ways: &CylinderWays, frame: &(Vec3, Vec3, Vec3), side: &Vec3) -> Winding {
    let (_, u, v) = frame;
    let dir2 = |t: f64| u * t.cos() + v * t.sin();
    let score = |(start, sweep): (f64, f64)| dir2(start + 0.5 * sweep).dot(side);
    if score(ways.ccw) >= score(ways.cw) {
        Winding::CounterClockwise
    } else {
        Winding::Clockwise
    }
}

/// True if the arc from angle `start` through the signed `sweep` about the axis of `frame`
/// passes the azimuth opposite `side` (the far side from the designated one); false where
/// `side` is along the axis.
fn crosses_far_side(frame: &(Vec3, Vec3, Vec3), side: &Vec3, start: f64, sweep: f64) -> bool {
    use std::f64::consts::{PI, TAU};
    let (_, u, v) = frame;
    let (su, sv) = (side.dot(u), side.dot(v));
    if su.hypot(sv) <= 1e-9 * side.norm() {
        return false;
    }
    let far = sv.atan2(su) + PI;
    (sweep.signum() * (far - start)).rem_euclid(TAU) < sweep.abs()
}

fn wrap_cylinder(
    p0: &Vec3,
    axis: &Vec3,
    (r, half): (f64, f64),
    m1: &Vec3,
    m2: &Vec3,
    winding: Option<Winding>,
    side: &Vec3,
) -> Option<Wrap> {
    // Dissertation eqs 3.6–3.7 (Charlton & Johnson 2001): tangents in the plane normal to the
    // axis, a helical geodesic on the surface; unrolled, the whole path is a straight line, so
    // the axial coordinate grows linearly with the projected path length.
    let frame = cross_section(axis);
    let ways = cylinder_ways(p0, &frame, r, m1, m2);
    let winding = winding.unwrap_or_else(|| facing(&ways, &frame, side));
    let (ax, u, v) = frame;
    let dir2 = |t: f64| u * t.cos() + v * t.sin();
    let [d1, d2] = ways.d;
    let [h1, h2] = ways.h;
    let sense = match winding {
        Winding::CounterClockwise => 1.0,
        Winding::Clockwise => -1.0,
    };
    // A finite cylinder (docs/model.md §4.5.4, Decision D66): an attachment beyond one end may
    // lie over the axis (no tangent from it), or its tangent point may fall beyond the end;
    // the path then comes over that end's rim ([`rim_path`]), or, where the straight line
    // passes clear of the solid beyond the end, is straight.
    let beyond = |d: f64, h: f64| h.abs() > half && d <= r;
    let (start, sweep) = match winding {
        Winding::CounterClockwise => ways.ccw,
        Winding::Clockwise => ways.cw,
    };
    let (rim1, rim2, hc1, hc2) = if beyond(d1, h1) || beyond(d2, h2) {
        (
            beyond(d1, h1),
            beyond(d2, h2),
            half.copysign(h1),
            half.copysign(h2),
        )
    } else {
        // The way in the given sense touches the cylinder unless the projected chord passes
        // clear of it on that side (then its sweep has the wrong sign: the straight line is
        // kept). When the chord passes on the other side or through the circle, the path goes
        // round in the given sense (the quadrant rule).
        let touches = match winding {
            Winding::CounterClockwise => sweep > 0.0,
            Winding::Clockwise => sweep < 0.0,
        };
        if !touches {
            return None;
        }
        // Never the long way round (Decision D68): a way whose arc would pass the azimuth
        // opposite the designated side is not taken, and the straight line is kept (as
        // OpenSim's WrapCylinder drops a way through the inactive half of its quadrant).
        if crosses_far_side(&frame, side, start, sweep) {
            return None;
        }
        let l1 = (d1 * d1 - r * r).max(0.0).sqrt();
        let l2 = (d2 * d2 - r * r).max(0.0).sqrt();
        let arc = r * sweep.abs();
        let l2d = l1 + arc + l2;
        let dh = h2 - h1;
        let ht1 = h1 + dh * l1 / l2d;
        let ht2 = h1 + dh * (l1 + arc) / l2d;
        if ht1.abs() <= half && ht2.abs() <= half {
            let length = (l2d * l2d + dh * dh).sqrt();
            // An attachment beyond an end: the path over that end's rim may be shorter.
            if h1.abs() > half || h2.abs() > half {
                let rim = if h1.abs() > half {
                    rim_path(p0, &frame, r, half.copysign(h1), m1, m2, sense)
                } else {
                    rim_path(p0, &frame, r, half.copysign(h2), m2, m1, -sense).map(|(mut p, l)| {
                        p.reverse();
                        (p, l)
                    })
                };
                if let Some((points, rl)) = rim.filter(|(_, rl)| *rl < length) {
                    return Some(Wrap {
                        state: WrapState::Wrapped,
                        points,
                        length: rl,
                        split: None,
                    });
                }
            }
            let mut points = Vec::with_capacity(ARC_SEGMENTS + 1);
            for i in 0..=ARC_SEGMENTS {
                let f = i as f64 / ARC_SEGMENTS as f64;
                let t = start + sweep * f;
                let h = h1 + dh * (l1 + arc * f) / l2d;
                points.push(p0 + dir2(t) * r + ax * h);
            }
            return Some(Wrap {
                state: WrapState::Wrapped,
                points,
                length,
                split: None,
            });
        }
        // A tangent point beyond an end: the path comes over the rim of the end that the
        // attachment lies beyond (the other attachment's tangent point may be beyond it too).
        (
            h1.abs() > half && ht1.abs() > half,
            h2.abs() > half && ht2.abs() > half,
            half.copysign(h1),
            half.copysign(h2),
        )
    };
    // Both ends beyond the cylinder's length: no wrap (as OpenSim's WrapCylinder).
    if rim1 == rim2 || !cylinder_hits(p0, &ax, r, half, m1, m2) {
        return None;
    }
    let (points, length) = if rim1 {
        rim_path(p0, &frame, r, hc1, m1, m2, sense)?
    } else {
        let (mut points, length) = rim_path(p0, &frame, r, hc2, m2, m1, -sense)?;
        points.reverse();
        (points, length)
    };
    Some(Wrap {
        state: WrapState::Wrapped,
        points,
        length,
        split: None,
    })
}

/// The shortest path from `m1`, beyond the end of a finite cylinder at axial height `hc`, to
/// `m2` round the cylinder in `sense` (+1 counter-clockwise about the axis, −1 clockwise):
/// straight from `m1` to a point on the end's rim, then a helix on the side surface to the
/// tangent point towards `m2` (or straight on from the rim where `m2` is in view of it). The
/// rim point minimises the length (the minimum that continues the tangent path); where the rim point
/// is the helix's own tangent point the path is the tangent path, so the length is continuous
/// as the tangent point passes the end. Returns the points from the rim point to the last
/// point on the surface, and the length.
fn rim_path(
    p0: &Vec3,
    frame: &(Vec3, Vec3, Vec3),
    r: f64,
    hc: f64,
    m1: &Vec3,
    m2: &Vec3,
    sense: f64,
) -> Option<(Vec<Vec3>, f64)> {
    use std::f64::consts::TAU;
    let (ax, u, v) = frame;
    let dir2 = |t: f64| u * t.cos() + v * t.sin();
    let q = m2 - p0;
    let (x2, y2, h2) = (q.dot(u), q.dot(v), q.dot(ax));
    let d2 = x2.hypot(y2);
    if d2 <= r {
        return None;
    }
    let g2 = (r / d2).acos();
    let t2 = y2.atan2(x2) - sense * g2;
    let l2 = (d2 * d2 - r * r).sqrt();
    let rim = |a: f64| p0 + dir2(a) * r + ax * hc;
    // The sweep from the rim point at angle a to the tangent point, in `sense`; negative where
    // m2 is in view of the rim point (the arc of width 2·g2 past the tangent point).
    let delta = |a: f64| {
        let d = (sense * (t2 - a)).rem_euclid(TAU);
        if d > TAU - 2.0 * g2 {
            d - TAU
        } else {
            d
        }
    };
    let f = |a: f64| {
        let p = rim(a);
        let dl = delta(a);
        let rest = if dl >= 0.0 {
            (r * dl + l2).hypot(h2 - hc)
        } else {
            (m2 - p).norm()
        };
        (m1 - p).norm() + rest
    };
    // The length's derivative with respect to the rim angle.
    let df = |a: f64| {
        let p = rim(a);
        let t = (v * a.cos() - u * a.sin()) * r;
        let dl = delta(a);
        let rest = if dl >= 0.0 {
            let s = r * dl + l2;
            -sense * r * s / s.hypot(h2 - hc)
        } else {
            -(m2 - p).dot(&t) / (m2 - p).norm()
        };
        -(m1 - p).dot(&t) / (m1 - p).norm() + rest
    };
    // The rim point continues the tangent path: start from the angle at which the path from
    // m1 would meet the side (its tangent point, or, over the axis, m1's own angle) and
    // descend to the nearest minimum of the length, in the sweep Δ from the rim point to the
    // tangent point towards m2 (continuous over −2·g2 < Δ < 2π − 2·g2). The other minima
    // (sliding off the end the other way round) would make the length jump.
    let q1 = m1 - p0;
    let (x1, y1) = (q1.dot(u), q1.dot(v));
    let d1 = x1.hypot(y1);
    let g1 = if d1 > r { (r / d1).acos() } else { 0.0 };
    let a1 = y1.atan2(x1) + sense * g1;
    let at = |dl: f64| t2 - sense * dl;
    let (lo_end, hi_end) = (-2.0 * g2 + 1e-12, TAU - 2.0 * g2 - 1e-12);
    let dg = |dl: f64| -sense * df(at(dl));
    let descend = |start: f64| -> f64 {
        let mut x = start.clamp(lo_end, hi_end);
        let step = 0.01;
        let (mut lo, mut hi) = if dg(x) > 0.0 {
            // Downhill towards smaller Δ.
            let mut y = x;
            while y > lo_end && dg(y) > 0.0 {
                x = y;
                y = (y - step).max(lo_end);
                if y == lo_end {
                    break;
                }
            }
            (y, x)
        } else {
            let mut y = x;
            while y < hi_end && dg(y) <= 0.0 {
                x = y;
                y = (y + step).min(hi_end);
                if y == hi_end {
                    break;
                }
            }
            (x, y)
        };
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if dg(mid) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        at(0.5 * (lo + hi))
    };
    // The shortest of the minima: the one continuing the tangent path, and the one nearest the
    // shortest of a sampled round of the rim (the string slides off over the end where that is
    // shorter: the length stays continuous).
    const SAMPLES: usize = 96;
    let sampled = (0..SAMPLES)
        .map(|k| lo_end + (hi_end - lo_end) * (k as f64 + 0.5) / SAMPLES as f64)
        .min_by(|x, y| f(at(*x)).total_cmp(&f(at(*y))))
        .unwrap_or(0.0);
    let (c1, c2) = (descend(delta(a1)), descend(sampled));
    let a = if f(c1) <= f(c2) { c1 } else { c2 };
    let length = f(a);
    let dl = delta(a);
    let mut points = vec![rim(a)];
    if dl > 0.0 {
        let total = r * dl + l2;
        for i in 1..=ARC_SEGMENTS {
            let fr = i as f64 / ARC_SEGMENTS as f64;
            let t = a + sense * dl * fr;
            let h = hc + (h2 - hc) * (r * dl * fr) / total;
            points.push(p0 + dir2(t) * r + ax * h);
        }
    }
    Some((points, length))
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
        let w = wrap_segment(&obs, &m1, &m2, &Vec3::y(), None);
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
            half_length: f64::INFINITY,
        };
        let m1 = Vec3::new(-0.2, 0.05, -0.1);
        let m2 = Vec3::new(0.2, 0.05, 0.1);
        let w = wrap_segment(&obs, &m1, &m2, &Vec3::y(), None);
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

    #[test]
    fn cylinder_quadrant_rule_wraps_a_line_on_the_wrong_side() {
        let (p0, axis, r) = (Vec3::zeros(), Vec3::z(), 0.02);
        let obs = Obstacle::Cylinder {
            point: p0,
            axis,
            radius: r,
            half_length: f64::INFINITY,
        };
        // The designated side is +y; fix the sense there with the line passing over +y.
        let (m1, m2) = (Vec3::new(-0.1, 0.03, 0.0), Vec3::new(0.1, 0.03, 0.0));
        let sense = winding_toward(&p0, &axis, r, &m1, &m2, &Vec3::y());
        let clear = wrap_segment(&obs, &m1, &m2, &Vec3::y(), Some(sense));
        assert_eq!(
            clear.state,
            WrapState::Clear,
            "clear on the designated side"
        );
        // The same line moved to −y (clear of the cylinder, on the wrong side) goes round +y.
        let (n1, n2) = (Vec3::new(-0.1, -0.03, 0.0), Vec3::new(0.1, -0.03, 0.0));
        let w = wrap_segment(&obs, &n1, &n2, &Vec3::y(), Some(sense));
        assert_eq!(w.state, WrapState::Wrapped);
        assert!(
            w.points.iter().all(|p| p.y > -1e-12),
            "the arc passes over +y"
        );
        assert!(w.length > (n2 - n1).norm() + 0.01);
    }

    #[test]
    fn cylinder_fixed_sense_never_goes_round_the_far_side() {
        // Decision D68: an attachment far from the axis circles past the other's azimuth on the
        // designated side (+y); with the fixed sense the path went from straight to almost a
        // full turn (2π·r) as the azimuths crossed. Now the length is continuous and the far
        // side (−y) is never wrapped.
        let (p0, axis, r) = (Vec3::zeros(), Vec3::z(), 0.014);
        let obs = Obstacle::Cylinder {
            point: p0,
            axis,
            radius: r,
            half_length: 0.06,
        };
        let m2 = Vec3::new(0.0, 0.017, 0.02);
        let at = |deg: f64| {
            let t = deg.to_radians();
            Vec3::new(0.1 * t.cos(), 0.1 * t.sin(), -0.04)
        };
        let sense = winding_toward(&p0, &axis, r, &at(250.0), &m2, &Vec3::y());
        let mut prev: Option<f64> = None;
        let mut wrapped = 0;
        for k in 0..=1200 {
            let deg = 250.0 - 220.0 * k as f64 / 1200.0;
            let m1 = at(deg);
            let w = wrap_segment(&obs, &m1, &m2, &Vec3::y(), Some(sense));
            assert!(
                w.points.iter().all(|p| p.y > -0.5 * r),
                "far side wrapped at {deg}°"
            );
            wrapped += usize::from(w.state == WrapState::Wrapped);
            if let Some(p) = prev {
                assert!(
                    (w.length - p).abs() < 1e-3,
                    "length jumps {} m at {deg}°",
                    (w.length - p).abs()
                );
            }
            prev = Some(w.length);
        }
        assert!(wrapped > 100 && wrapped < 1100, "{wrapped} of 1201 wrapped");
    }

    #[test]
    fn cylinder_length_continuous_as_the_line_crosses_the_axis() {
        let (p0, axis, r) = (Vec3::zeros(), Vec3::z(), 0.02);
        let obs = Obstacle::Cylinder {
            point: p0,
            axis,
            radius: r,
            half_length: f64::INFINITY,
        };
        let at = |y: f64| (Vec3::new(-0.1, y, -0.02), Vec3::new(0.1, y, 0.03));
        let (a, b) = at(0.05);
        let sense = winding_toward(&p0, &axis, r, &a, &b, &Vec3::y());
        let mut prev: Option<f64> = None;
        for k in 0..=2000 {
            let y = 0.05 - 0.1 * k as f64 / 2000.0;
            let (m1, m2) = at(y);
            let l = wrap_segment(&obs, &m1, &m2, &Vec3::y(), Some(sense)).length;
            if let Some(p) = prev {
                assert!(
                    (l - p).abs() < 2e-4,
                    "length jumps {} m at y = {y}",
                    (l - p).abs()
                );
            }
            prev = Some(l);
        }
    }

    #[test]
    fn sphere_hit_test_agrees_with_the_tangent_construction() {
        // segment_hits (eq 3.3, parry's ray cast) and the sweep sign of the line's own way
        // (M2 hidden from M1) agree: the line's way wraps exactly when the segment hits.
        let c = Vec3::new(0.01, -0.02, 0.005);
        let r = 0.025;
        let obs = Obstacle::Sphere {
            centre: c,
            radius: r,
        };
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 0.2 - 0.1
        };
        let mut hits = 0;
        for _ in 0..2000 {
            let m1 = Vec3::new(rnd(), rnd(), rnd()) + c;
            let m2 = Vec3::new(rnd(), rnd(), rnd()) + c;
            if (m1 - c).norm() <= r || (m2 - c).norm() <= r {
                continue;
            }
            // With the side along the line's own offset, the designated way is the line's way.
            let d = m2 - m1;
            let t = ((c - m1).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            let offset = m1 + d * t - c;
            if offset.norm() < 1e-6 {
                continue;
            }
            let w = wrap_segment(&obs, &m1, &m2, &offset.normalize(), None);
            let hit = segment_hits(&obs, &m1, &m2);
            if w.split.is_none() {
                assert_eq!(w.state == WrapState::Wrapped, hit, "m1 {m1:?} m2 {m2:?}");
            }
            hits += usize::from(hit);
        }
        assert!(hits > 100);
    }

    #[test]
    fn split_fraction_is_half_at_a_tie_and_zero_past_the_band() {
        assert_eq!(split_fraction(0.0), 0.5);
        assert_eq!(split_fraction(SPLIT_BAND), 0.0);
        assert_eq!(split_fraction(1.0), 0.0);
        let mut prev = 0.5;
        for k in 1..=100 {
            let f = split_fraction(SPLIT_BAND * k as f64 / 100.0);
            assert!(f <= prev && f >= 0.0);
            prev = f;
        }
    }

    #[test]
    fn sphere_shares_the_tension_where_the_two_ways_tie() {
        // The side perpendicular to the plane of the path: both ways score alike, each takes
        // half; the length is their mean.
        let obs = Obstacle::Sphere {
            centre: Vec3::zeros(),
            radius: 0.025,
        };
        let (m1, m2) = (Vec3::new(-0.06, 0.01, 0.0), Vec3::new(0.06, 0.01, 0.0));
        let w = wrap_segment(&obs, &m1, &m2, &Vec3::z(), None);
        let s = w.split.expect("split");
        assert!((s.fraction - 0.5).abs() < 1e-9);
        assert!(s.length > w.length, "the other way round is the long one");
    }
}
