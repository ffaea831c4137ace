//! An iso-surface over the envelope's grid (docs/model.md §8.1): the boundary of the region
//! where a measure is better than a chosen level, as triangles in the lab.
//!
//! In: the grid's dimensions, each point's position \[m\] and value (None where it has none),
//! the level and which side is inside. Out: triangles, each wound so that its normal points
//! out of the region.
//!
//! Method: marching cubes over the grid's cells in index space, each cell (a curvilinear box
//! of 8 grid points; its corners need not form a cube in the lab) cut into the six
//! tetrahedra of the Kuhn triangulation, which all share the cell's main diagonal. Cutting into
//! tetrahedra ("marching tetrahedra") has no ambiguous cases and needs no case table: a
//! tetrahedron with one corner apart from the other three gives one triangle, two against two
//! a quadrilateral (two triangles). The Kuhn cuts of neighbouring cells meet on their shared
//! faces, so the surface has no cracks. A vertex lies on a cell edge where the values' linear
//! interpolation crosses the level; a point without a value counts as outside, and an edge
//! from a point with a value to one without carries its vertex at its midpoint.

use crate::math::Vec3;

/// Which values are inside the region.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inside {
    /// Values at or below the level (effort, nMFP, contact force: the region where it is
    /// lower).
    AtOrBelow,
    /// Values at or above the level (the stability margin).
    AtOrAbove,
}

/// The six tetrahedra of the Kuhn triangulation of a cell, corners as bit masks (x = 1,
/// y = 2, z = 4): each is a monotone path 0 → 7 along the cell's edges.
const KUHN: [[usize; 4]; 6] = [
    [0, 1, 3, 7],
    [0, 1, 5, 7],
    [0, 2, 3, 7],
    [0, 2, 6, 7],
    [0, 4, 5, 7],
    [0, 4, 6, 7],
];

/// The iso-surface (module docs) over a grid of `dims` = [n0, n1, n2] points, point
/// (i, j, k) at index (i·n1 + j)·n2 + k of `positions` and `values`.
pub fn iso_surface(
    dims: [usize; 3],
    positions: &[Vec3],
    values: &[Option<f64>],
    level: f64,
    inside: Inside,
) -> Vec<[Vec3; 3]> {
    let [n0, n1, n2] = dims;
    let n = n0 * n1 * n2;
    if n == 0 || positions.len() != n || values.len() != n || !level.is_finite() {
        return Vec::new();
    }
    // Signed distance to the level, positive inside; None: no value (outside).
    let score: Vec<Option<f64>> = values
        .iter()
        .map(|v| {
            v.filter(|v| v.is_finite()).map(|v| match inside {
                Inside::AtOrBelow => level - v,
                Inside::AtOrAbove => v - level,
            })
        })
        .collect();
    let is_in = |s: Option<f64>| s.is_some_and(|s| s >= 0.0);
    let index = |i: usize, j: usize, k: usize| (i * n1 + j) * n2 + k;
    let mut tris = Vec::new();
    for i in 0..n0.saturating_sub(1) {
        for j in 0..n1.saturating_sub(1) {
            for k in 0..n2.saturating_sub(1) {
                let corner = |c: usize| index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                let ids: [usize; 8] = std::array::from_fn(corner);
                let inside_count = ids.iter().filter(|&&p| is_in(score[p])).count();
                if inside_count == 0 || inside_count == 8 {
                    continue;
                }
                for tet in KUHN {
                    let p = tet.map(|c| ids[c]);
                    tetrahedron(&p, positions, &score, &is_in, &mut tris);
                }
            }
        }
    }
    tris
}

/// The triangles of one tetrahedron with corner point indices `p`.
fn tetrahedron(
    p: &[usize; 4],
    pos: &[Vec3],
    score: &[Option<f64>],
    is_in: &dyn Fn(Option<f64>) -> bool,
    out: &mut Vec<[Vec3; 3]>,
) {
    let (ins, outs): (Vec<usize>, Vec<usize>) = p.iter().partition(|&&q| is_in(score[q]));
    // The vertex on the edge from inside point a to outside point b.
    let cut = |a: usize, b: usize| -> Vec3 {
        let t = match (score[a], score[b]) {
            (Some(sa), Some(sb)) if sa - sb > 0.0 => (sa / (sa - sb)).clamp(0.0, 1.0),
            _ => 0.5,
        };
        pos[a] + (pos[b] - pos[a]) * t
    };
    let centroid = |q: &[usize]| q.iter().map(|&i| pos[i]).sum::<Vec3>() / q.len() as f64;
    let outward = centroid(&outs) - centroid(&ins);
    let mut push = |t: [Vec3; 3]| {
        let normal = (t[1] - t[0]).cross(&(t[2] - t[0]));
        if normal.norm_squared() < 1e-30 {
            return;
        }
        out.push(if normal.dot(&outward) >= 0.0 {
            t
        } else {
            [t[0], t[2], t[1]]
        });
    };
    match (ins.len(), outs.len()) {
        (1, 3) => push([
            cut(ins[0], outs[0]),
            cut(ins[0], outs[1]),
            cut(ins[0], outs[2]),
        ]),
        (3, 1) => push([
            cut(ins[0], outs[0]),
            cut(ins[1], outs[0]),
            cut(ins[2], outs[0]),
        ]),
        (2, 2) => {
            // The quadrilateral a0b0, a0b1, a1b1, a1b0 (in that order round it).
            let q = [
                cut(ins[0], outs[0]),
                cut(ins[0], outs[1]),
                cut(ins[1], outs[1]),
                cut(ins[1], outs[0]),
            ];
            push([q[0], q[1], q[2]]);
            push([q[0], q[2], q[3]]);
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A regular grid of `n`³ points over [−1, 1]³ with values `f`.
    fn grid(n: usize, f: impl Fn(Vec3) -> Option<f64>) -> (Vec<Vec3>, Vec<Option<f64>>) {
        let mut pos = Vec::new();
        let mut val = Vec::new();
        let c = |i: usize| -1.0 + 2.0 * i as f64 / (n - 1) as f64;
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let p = Vec3::new(c(i), c(j), c(k));
                    pos.push(p);
                    val.push(f(p));
                }
            }
        }
        (pos, val)
    }

    /// Volume enclosed by triangles wound outwards (divergence theorem) and their area.
    fn volume_area(tris: &[[Vec3; 3]]) -> (f64, f64) {
        tris.iter().fold((0.0, 0.0), |(v, a), t| {
            (
                v + t[0].dot(&t[1].cross(&t[2])) / 6.0,
                a + (t[1] - t[0]).cross(&(t[2] - t[0])).norm() / 2.0,
            )
        })
    }

    #[test]
    fn a_sphere_is_closed_wound_outwards_and_near_its_true_volume() {
        let (pos, val) = grid(21, |p| Some(p.norm()));
        let r = 0.71;
        let tris = iso_surface([21; 3], &pos, &val, r, Inside::AtOrBelow);
        let (v, a) = volume_area(&tris);
        let (v0, a0) = (
            4.0 / 3.0 * std::f64::consts::PI * r.powi(3),
            4.0 * std::f64::consts::PI * r * r,
        );
        assert!((v - v0).abs() / v0 < 0.03, "volume {v} vs {v0}");
        assert!((a - a0).abs() / a0 < 0.05, "area {a} vs {a0}");
        // Every vertex on the sphere to within the linear interpolation's error.
        for t in &tris {
            for p in t {
                assert!((p.norm() - r).abs() < 0.01, "{}", p.norm());
            }
        }
        // Closed: each edge is shared by exactly two triangles, once in each direction.
        let key = |p: &Vec3| [p.x, p.y, p.z].map(|c| (c * 1e9).round() as i64);
        let mut edges = std::collections::HashMap::new();
        for t in &tris {
            for e in 0..3 {
                let (a, b) = (key(&t[e]), key(&t[(e + 1) % 3]));
                *edges.entry((a, b)).or_insert(0i32) += 1;
            }
        }
        for ((a, b), n) in &edges {
            assert_eq!(*n, 1, "edge used twice in one direction");
            assert_eq!(edges.get(&(*b, *a)), Some(&1), "open edge");
        }
    }

    #[test]
    fn at_or_above_keeps_the_other_side_and_missing_points_are_outside() {
        let (pos, val) = grid(11, |p| Some(p.norm()));
        let below = iso_surface([11; 3], &pos, &val, 0.6, Inside::AtOrBelow);
        let above = iso_surface([11; 3], &pos, &val, 0.6, Inside::AtOrAbove);
        let (vb, _) = volume_area(&below);
        let (va, _) = volume_area(&above);
        // The two regions share the sphere (and the outer one is closed off by nothing: the
        // grid's faces are not part of the surface), so their signed volumes are opposite.
        assert!(vb > 0.0 && va < 0.0 && (vb + va).abs() < 1e-9, "{vb} {va}");
        // Points without a value are outside: a ball whose right half has none is cut at the
        // edges' midpoints there.
        let (pos, val) = grid(11, |p| (p.x <= 0.0).then(|| p.norm()));
        let half = iso_surface([11; 3], &pos, &val, 0.6, Inside::AtOrBelow);
        assert!(half.iter().flatten().all(|p| p.x <= 0.1 + 1e-12));
        let (vh, _) = volume_area(&half);
        assert!(vh > 0.0 && vh < vb * 0.7, "{vh} vs {vb}");
    }

    #[test]
    fn nothing_for_a_uniform_field_or_bad_input() {
        let (pos, val) = grid(5, |_| Some(1.0));
        assert!(iso_surface([5; 3], &pos, &val, 2.0, Inside::AtOrBelow).is_empty());
        assert!(iso_surface([5; 3], &pos, &val, 0.5, Inside::AtOrBelow).is_empty());
        assert!(iso_surface([5; 3], &pos, &val, f64::NAN, Inside::AtOrBelow).is_empty());
        assert!(iso_surface([4; 3], &pos, &val, 2.0, Inside::AtOrBelow).is_empty());
    }
}
