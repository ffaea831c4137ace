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
/// bodies with one end on the surface's bone wrapped over the element's surface on its
/// designated side (docs/model.md §4.5).
pub fn element_path(e: &Element, wraps: &[WrapSurface], poses: &BonePoses) -> MusclePath {
    let mut points = posed_attachments(&e.path, poses);
    let mut state = WrapState::None;
    let mut split: Option<SplitPath> = None;
    let mut length: f64 = points.windows(2).map(|s| (s[1].p - s[0].p).norm()).sum();
    if let Some(ew) = &e.wrap {
        let w = &wraps[ew.surface];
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
                half_length: w.half_length,
            },
        };
        let side = wp.rot * ew.side;
        // The wrapped segment: the first one that spans two bodies, one of them the bone that
        // carries the surface (the biceps' long head crosses the shoulder before the elbow).
        if let Some(k) = wrapped_segment(&points, w.bone) {
            let (m1, m2) = (points[k].p, points[k + 1].p);
            let wr = wrap_segment(&obstacle, &m1, &m2, &side, ew.winding);
            state = wr.state;
            let on_surface = |ps: &[Vec3]| -> Vec<PathPoint> {
                ps.iter()
                    .map(|p| PathPoint {
                        bone: w.bone,
                        p: *p,
                        on_wrap: true,
                    })
                    .collect()
            };
            let others = length - (m2 - m1).norm();
            if let Some(sp) = &wr.split {
                let mut alt = points.clone();
                alt.splice(k + 1..k + 1, on_surface(&sp.points));
                split = Some(SplitPath {
                    fraction: sp.fraction,
                    points: alt,
                    length: others + sp.length,
                });
            }
            length = others + wr.length;
            if wr.state == WrapState::Wrapped {
                points.splice(k + 1..k + 1, on_surface(&wr.points));
            }
        }
    }
    if let Some(sp) = &split {
        length = (1.0 - sp.fraction) * length + sp.fraction * sp.length;
    }
    MusclePath {
        number: e.number,
        points,
        length,
        wrap_state: state,
        split,
    }
}

/// An element's attachments (bone, point in bone frame) carried into the lab by the poses.
pub fn posed_attachments(path: &[(Bone, Vec3)], poses: &BonePoses) -> Vec<PathPoint> {
    path.iter()
        .map(|(b, p)| PathPoint {
            bone: *b,
            p: poses.get(*b).apply(p),
            on_wrap: false,
        })
        .collect()
}

/// Index of the segment an element wraps: the first whose ends lie on two bodies, one of them
/// `bone` (docs/model.md §4.5).
pub fn wrapped_segment(points: &[PathPoint], bone: Bone) -> Option<usize> {
    points
        .windows(2)
        .position(|s| s[0].bone != s[1].bone && (s[0].bone == bone || s[1].bone == bone))
}

/// A point of a muscle path in the lab frame and the body it is fixed to.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct PathPoint {
    /// Body.
    pub bone: Bone,
    /// Position \[m\], lab frame.
    pub p: Vec3,
    /// True for tangent points and arc samples on a wrapping surface.
    pub on_wrap: bool,
}

/// One element's path in one frame.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct MusclePath {
    /// Appendix F number.
    pub number: usize,
    /// Polyline, origin first; wrap points belong to the body carrying the surface.
    pub points: Vec<PathPoint>,
    /// Path length \[m\] (exact arcs, not the polyline); for a split path the tension-weighted
    /// mean of its two ways.
    pub length: f64,
    /// Wrap state (of `points`).
    pub wrap_state: WrapState,
    /// The share of the tension that goes the other way round a sphere, where the designated
    /// side is ambiguous (docs/model.md §4.5.4); `points` carries the rest.
    pub split: Option<SplitPath>,
}

/// The other way of a split path.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct SplitPath {
    /// Share of the tension, 0 < fraction ≤ 0.5.
    pub fraction: f64,
    /// Polyline, origin first.
    pub points: Vec<PathPoint>,
    /// Its length \[m\].
    pub length: f64,
}

/// The pulls of one polyline, each scaled by `share`.
fn spanning(
    points: &[PathPoint],
    share: f64,
) -> impl Iterator<Item = (PathPoint, PathPoint, Vec3)> + '_ {
    points.windows(2).filter_map(move |s| {
        if s[0].bone == s[1].bone {
            return None;
        }
        let u = (s[1].p - s[0].p).try_normalize(1e-15)?;
        Some((s[0], s[1], u * share))
    })
}

/// Force and its line on one body: a sum of point forces.
#[derive(Clone, Debug, Default)]
pub struct BodyLoad {
    /// Point forces: (application point \[m\], force [N per N of tension]), lab frame.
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

    /// The segments that span two bodies, as (point on body A, point on body B, u): unit
    /// tension pulls A along +u and B along −u (the force-on-bodies rule). u is the unit
    /// direction A → B times the share of the tension on that way (1 unless the path is split).
    pub fn pulls(&self) -> impl Iterator<Item = (PathPoint, PathPoint, Vec3)> + '_ {
        let share = self.split.as_ref().map_or(1.0, |s| 1.0 - s.fraction);
        let main = spanning(&self.points, share);
        let other = self
            .split
            .iter()
            .flat_map(|s| spanning(&s.points, s.fraction));
        main.chain(other)
    }

    /// Lines of action where the path leaves each bone: (bone, point, direction of pull on that
    /// bone), lab frame; unit, or scaled by its share for a split path.
    pub fn lines_of_action(&self) -> Vec<(Bone, Vec3, Vec3)> {
        self.pulls()
            .flat_map(|(a, b, u)| [(a.bone, a.p, u), (b.bone, b.p, -u)])
            .collect()
    }
}

/// Everything the geometry model computes for one frame.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct GeometryFrame {
    /// Bone poses.
    pub poses: BonePoses,
    /// Girdle angles after the ribcage constraint (None when poses were given directly).
    pub girdle: Option<Girdle>,
    /// The ribcage adjustment that was applied.
    pub ribcage_adjustment: RibcageAdjustment,
    /// The 38 paths, by number − 1.
    pub paths: Vec<MusclePath>,
    /// Moment arm vectors about GH \[m\] in the sternum frame (moment on the arm per unit
    /// tension), for elements that cross GH.
    pub gh_moment_arms: Vec<Option<Vec3>>,
    /// Elbow flexion moment arms \[m\] (positive = flexor), for elements that cross the elbow.
    pub elbow_moment_arms: Vec<Option<f64>>,
}
