//! One frame's muscle paths (docs/model.md §4.5, dissertation eqs 3.3–3.7): each element's
//! polyline from origin to insertion, wrapped over its surface, with its length; the
//! force-on-bodies rule that turns a path into loads on the bones; and everything the geometry
//! model computes for one frame ([`GeometryFrame`]).
//!
//! In: an [`Element`], the wrapping surfaces and the frame's [`BonePoses`]. Out: a
//! [`MusclePath`].

use super::elements::{BonePoses, Element, RibcageAdjustment, WrapSurface};
use crate::math::Vec3;
use crate::model::asset::{Bone, WrapKind};
use crate::model::rhythm::Girdle;
use crate::model::wrap::{wrap_segment, Obstacle, WrapState};

/// One element's path in one frame: the attachments posed, the first segment that spans two
/// bodies wrapped over the element's surface on its designated side.
pub fn element_path(e: &Element, wraps: &[WrapSurface], poses: &BonePoses) -> MusclePath {
    let mut points: Vec<PathPoint> = e
        .path
        .iter()
        .map(|(b, p)| PathPoint {
            bone: *b,
            p: poses.get(*b).apply(p),
            on_wrap: false,
        })
        .collect();
    let mut state = WrapState::None;
    let mut near_side = true;
    let mut length: f64 = points.windows(2).map(|s| (s[1].p - s[0].p).norm()).sum();
    if let Some((wi, side_in_bone)) = &e.wrap {
        let w = &wraps[*wi];
        let wp = poses.get(w.bone);
        let obstacle = match w.kind {
            WrapKind::Sphere => Obstacle::Sphere {
                centre: wp.apply(&w.centre),
                radius: w.radius,
            },
            WrapKind::Cylinder => Obstacle::Cylinder {
                point: wp.apply(&w.centre),
                axis: wp.rot * w.axis,
                radius: w.radius,
            },
        };
        let side = wp.rot * side_in_bone;
        // The wrapped segment: the first one that spans two bodies.
        if let Some(k) = points.windows(2).position(|s| s[0].bone != s[1].bone) {
            let (m1, m2) = (points[k].p, points[k + 1].p);
            let wr = wrap_segment(&obstacle, &m1, &m2, &side);
            state = wr.state;
            near_side = wr.near_side;
            if wr.state == WrapState::Wrapped {
                length += wr.length - (m2 - m1).norm();
                let inserted: Vec<PathPoint> = wr
                    .points
                    .iter()
                    .map(|p| PathPoint {
                        bone: w.bone,
                        p: *p,
                        on_wrap: true,
                    })
                    .collect();
                points.splice(k + 1..k + 1, inserted);
            }
        }
    }
    MusclePath {
        number: e.number,
        points,
        length,
        wrap_state: state,
        wrap_on_near_side: near_side,
    }
}

/// A point of a muscle path in the lab frame and the body it is fixed to.
#[derive(Clone, Copy, Debug)]
pub struct PathPoint {
    /// Body.
    pub bone: Bone,
    /// Position [m], lab frame.
    pub p: Vec3,
    /// True for tangent points and arc samples on a wrapping surface.
    pub on_wrap: bool,
}

/// One element's path in one frame.
#[derive(Clone, Debug)]
pub struct MusclePath {
    /// Appendix F number.
    pub number: usize,
    /// Polyline, origin first; wrap points belong to the body carrying the surface.
    pub points: Vec<PathPoint>,
    /// Path length [m] (exact arcs, not the polyline).
    pub length: f64,
    /// Wrap state.
    pub wrap_state: WrapState,
    /// False when the designated side makes the path go round the far side of the obstacle
    /// from where the straight line passes (its length then jumps when contact begins).
    pub wrap_on_near_side: bool,
}

/// Force and its line on one body: a sum of point forces.
#[derive(Clone, Debug, Default)]
pub struct BodyLoad {
    /// Point forces: (application point [m], force [N per N of tension]), lab frame.
    pub forces: Vec<(Vec3, Vec3)>,
}

impl BodyLoad {
    /// Net force [N per N tension], lab frame.
    pub fn force(&self) -> Vec3 {
        self.forces.iter().map(|(_, f)| *f).sum()
    }
    /// Net moment about point `o` [N·m per N tension], lab frame.
    pub fn moment_about(&self, o: &Vec3) -> Vec3 {
        self.forces.iter().map(|(p, f)| (p - o).cross(f)).sum()
    }
}

impl MusclePath {
    /// The force-on-bodies rule (docs/model.md §4.5): for consecutive points p_k on body A and
    /// p_k+1 on body B ≠ A, unit tension pulls A at p_k towards p_k+1 and B at p_k+1 towards
    /// p_k. Consecutive points on one body are internal. Indexed by [`Bone::index`].
    pub fn body_loads(&self) -> [BodyLoad; 6] {
        let mut out: [BodyLoad; 6] = Default::default();
        for (a, b, u) in self.pulls() {
            out[a.bone.index()].forces.push((a.p, u));
            out[b.bone.index()].forces.push((b.p, -u));
        }
        out
    }

    /// The segments that span two bodies, as (point on body A, point on body B, unit direction
    /// A → B): unit tension pulls A along +u and B along −u (the force-on-bodies rule).
    pub fn pulls(&self) -> impl Iterator<Item = (PathPoint, PathPoint, Vec3)> + '_ {
        self.points.windows(2).filter_map(|s| {
            if s[0].bone == s[1].bone {
                return None;
            }
            let u = (s[1].p - s[0].p).try_normalize(1e-15)?;
            Some((s[0], s[1], u))
        })
    }

    /// Unit lines of action where the path leaves each bone: (bone, point, unit direction of
    /// pull on that bone), lab frame.
    pub fn lines_of_action(&self) -> Vec<(Bone, Vec3, Vec3)> {
        self.pulls()
            .flat_map(|(a, b, u)| [(a.bone, a.p, u), (b.bone, b.p, -u)])
            .collect()
    }
}

/// Everything the geometry model computes for one frame.
#[derive(Clone, Debug)]
pub struct GeometryFrame {
    /// Bone poses.
    pub poses: BonePoses,
    /// Girdle angles after the ribcage constraint (None when poses were given directly).
    pub girdle: Option<Girdle>,
    /// The ribcage adjustment that was applied.
    pub ribcage_adjustment: RibcageAdjustment,
    /// The 38 paths, by number − 1.
    pub paths: Vec<MusclePath>,
    /// Moment arm vectors about GH [m] in the sternum frame (moment on the arm per unit
    /// tension), for elements that cross GH.
    pub gh_moment_arms: Vec<Option<Vec3>>,
    /// Elbow flexion moment arms [m] (positive = flexor), for elements that cross the elbow.
    pub elbow_moment_arms: Vec<Option<f64>>,
}
