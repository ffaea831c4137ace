//! Triangle meshes and the procedural shapes the scene is built from (tubes, spheres, cylinders,
//! cones, plates). CPU only: positions and normals in f32, indices in u32.
//!
//! In: points \[m\] in whatever frame the caller works in. Out: a [`Mesh`] in the same frame.

use glam::{Mat4, Vec3 as V3};

/// An indexed triangle mesh with per-vertex normals.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions \[m\].
    pub positions: Vec<[f32; 3]>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Triangles, three indices each, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Append another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// The mesh moved by `m` (normals by its rotation part; `m` is rigid, optionally scaled
    /// uniformly).
    pub fn transformed(&self, m: &Mat4) -> Mesh {
        let n = glam::Mat3::from_mat4(*m);
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|p| m.transform_point3(V3::from(*p)).to_array())
                .collect(),
            normals: self
                .normals
                .iter()
                .map(|v| (n * V3::from(*v)).normalize_or_zero().to_array())
                .collect(),
            indices: self.indices.clone(),
        }
    }

    /// Axis-aligned bounds (min, max) \[m\]; None for an empty mesh.
    pub fn bounds(&self) -> Option<(V3, V3)> {
        let mut it = self.positions.iter().map(|p| V3::from(*p));
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), p| (lo.min(p), hi.max(p))))
    }

    /// Recompute normals as area-weighted face normals (for meshes read from files without
    /// them).
    pub fn compute_normals(&mut self) {
        let mut acc = vec![V3::ZERO; self.positions.len()];
        for t in self.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| V3::from(self.positions[i as usize]));
            let n = (b - a).cross(c - a);
            for i in t {
                acc[*i as usize] += n;
            }
        }
        self.normals = acc
            .into_iter()
            .map(|n| n.normalize_or(V3::Z).to_array())
            .collect();
    }

    /// Append the triangle `a, b, c` (counter-clockwise seen from outside) with its own face
    /// normal at each corner (flat shading); a degenerate one gets +Z.
    pub fn push_flat_triangle(&mut self, [a, b, c]: [V3; 3]) {
        let normal = (b - a).cross(c - a).normalize_or(V3::Z);
        let base = self.positions.len() as u32;
        for p in [a, b, c] {
            self.positions.push(p.to_array());
            self.normals.push(normal.to_array());
        }
        self.indices.extend_from_slice(&[base, base + 1, base + 2]);
    }

    fn push(&mut self, p: V3, n: V3) -> u32 {
        self.positions.push(p.to_array());
        self.normals.push(n.normalize_or(V3::Z).to_array());
        (self.positions.len() - 1) as u32
    }
}

/// Two unit vectors perpendicular to `axis` and to each other (right-handed with it).
pub fn perpendiculars(axis: V3) -> (V3, V3) {
    let a = axis.normalize_or(V3::Z);
    let helper = if a.x.abs() < 0.9 { V3::X } else { V3::Y };
    let u = a.cross(helper).normalize();
    let v = a.cross(u);
    (u, v)
}

/// A tube of radius `radius` \[m\] along a polyline, `sides` vertices round, with frames carried
/// along the line by parallel transport (no twisting at bends) and flat caps at both ends.
/// Repeated points are skipped; fewer than two distinct points give an empty mesh.
pub fn tube(points: &[V3], radius: f32, sides: usize) -> Mesh {
    tube_varying(points, &vec![radius; points.len()], sides)
}

/// A tube whose radius varies along the polyline (one radius per point).
pub fn tube_varying(points: &[V3], radii: &[f32], sides: usize) -> Mesh {
    let mut pts: Vec<(V3, f32)> = Vec::with_capacity(points.len());
    for (p, r) in points.iter().zip(radii) {
        if pts.last().is_none_or(|(q, _)| q.distance(*p) > 1e-6) {
            pts.push((*p, *r));
        }
    }
    let mut mesh = Mesh::default();
    if pts.len() < 2 || sides < 3 {
        return mesh;
    }
    let tangent = |i: usize| -> V3 {
        let prev = pts[i.saturating_sub(1)].0;
        let next = pts[(i + 1).min(pts.len() - 1)].0;
        (next - prev).normalize_or(V3::Z)
    };
    let (mut u, _) = perpendiculars(tangent(0));
    let mut rings: Vec<u32> = Vec::with_capacity(pts.len());
    for (i, (p, r)) in pts.iter().enumerate() {
        let t = tangent(i);
        // Parallel transport: remove the component of u along the new tangent.
        u = (u - t * u.dot(t)).normalize_or(perpendiculars(t).0);
        let v = t.cross(u);
        rings.push(mesh.positions.len() as u32);
        for k in 0..sides {
            let a = std::f32::consts::TAU * k as f32 / sides as f32;
            let n = u * a.cos() + v * a.sin();
            mesh.push(*p + n * *r, n);
        }
    }
    let s = sides as u32;
    for w in rings.windows(2) {
        for k in 0..s {
            let (a0, a1) = (w[0] + k, w[0] + (k + 1) % s);
            let (b0, b1) = (w[1] + k, w[1] + (k + 1) % s);
            mesh.indices.extend_from_slice(&[a0, a1, b1, a0, b1, b0]);
        }
    }
    // Caps.
    for (end, sign) in [(0usize, -1.0f32), (pts.len() - 1, 1.0)] {
        let n = tangent(end) * sign;
        let centre = mesh.push(pts[end].0, n);
        let ring: Vec<u32> = (0..s)
            .map(|k| {
                let p = V3::from(mesh.positions[(rings[end] + k) as usize]);
                mesh.push(p, n)
            })
            .collect();
        for k in 0..s as usize {
            let (a, b) = (ring[k], ring[(k + 1) % s as usize]);
            if sign > 0.0 {
                mesh.indices.extend_from_slice(&[centre, a, b]);
            } else {
                mesh.indices.extend_from_slice(&[centre, b, a]);
            }
        }
    }
    mesh
}

/// A closed loop tube (a ring through `points`, last joined to first).
pub fn ring_tube(points: &[V3], radius: f32, sides: usize) -> Mesh {
    let mut closed = points.to_vec();
    if let (Some(first), Some(second)) = (points.first(), points.get(1)) {
        closed.push(*first);
        closed.push(*second);
    }
    tube(&closed, radius, sides)
}

/// A UV sphere of `radius` \[m\] about `centre`.
pub fn sphere(centre: V3, radius: f32, rings: usize, segments: usize) -> Mesh {
    ellipsoid(
        centre,
        [V3::X * radius, V3::Y * radius, V3::Z * radius],
        rings,
        segments,
    )
}

/// An ellipsoid with semi-axis vectors `axes` (orthogonal) about `centre`.
pub fn ellipsoid(centre: V3, axes: [V3; 3], rings: usize, segments: usize) -> Mesh {
    let mut mesh = Mesh::default();
    let (rings, segments) = (rings.max(2), segments.max(3));
    let inv = [
        axes[0] / axes[0].length_squared().max(1e-12),
        axes[1] / axes[1].length_squared().max(1e-12),
        axes[2] / axes[2].length_squared().max(1e-12),
    ];
    for i in 0..=rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            let (x, y, z) = (
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let p = axes[0] * x + axes[1] * y + axes[2] * z;
            // Normal of an ellipsoid: gradient of Σ (p·a_k / |a_k|²)².
            let n = inv[0] * x + inv[1] * y + inv[2] * z;
            mesh.push(centre + p, n);
        }
    }
    let w = segments as u32 + 1;
    for i in 0..rings as u32 {
        for j in 0..segments as u32 {
            let (a, b) = (i * w + j, i * w + j + 1);
            let (c, d) = ((i + 1) * w + j, (i + 1) * w + j + 1);
            mesh.indices.extend_from_slice(&[a, c, d, a, d, b]);
        }
    }
    mesh
}

/// A closed cylinder of `radius` between points `a` and `b`.
pub fn cylinder(a: V3, b: V3, radius: f32, sides: usize) -> Mesh {
    tube(&[a, b], radius, sides)
}

/// A cone with its base (radius `radius`) at `base` and its apex at `apex`.
pub fn cone(base: V3, apex: V3, radius: f32, sides: usize) -> Mesh {
    let mut mesh = Mesh::default();
    let axis = (apex - base).normalize_or(V3::Z);
    let (u, v) = perpendiculars(axis);
    let h = base.distance(apex).max(1e-6);
    let slope = radius / h;
    let s = sides.max(3) as u32;
    let mut side = Vec::new();
    for k in 0..s {
        let a = std::f32::consts::TAU * k as f32 / s as f32;
        let d = u * a.cos() + v * a.sin();
        let n = d + axis * slope;
        side.push((mesh.push(base + d * radius, n), mesh.push(apex, n)));
    }
    for k in 0..s as usize {
        let (b0, t0) = side[k];
        let (b1, _) = side[(k + 1) % s as usize];
        mesh.indices.extend_from_slice(&[b0, b1, t0]);
    }
    let centre = mesh.push(base, -axis);
    let ring: Vec<u32> = (0..s)
        .map(|k| {
            let p = V3::from(mesh.positions[side[k as usize].0 as usize]);
            mesh.push(p, -axis)
        })
        .collect();
    for k in 0..s as usize {
        mesh.indices
            .extend_from_slice(&[centre, ring[(k + 1) % s as usize], ring[k]]);
    }
    mesh
}

/// An arrow from `tail` to `tip`: a shaft of radius `radius` and a head a quarter of the length
/// (at most 4 cm, at least the shaft's radius × 3 wide).
pub fn arrow(tail: V3, tip: V3, radius: f32, sides: usize) -> Mesh {
    let len = tail.distance(tip);
    let dir = (tip - tail).normalize_or(V3::Z);
    let head = (0.25 * len).min(0.04).max(radius * 2.0).min(len);
    let neck = tip - dir * head;
    let mut m = cylinder(tail, neck, radius, sides);
    m.append(&cone(neck, tip, radius * 2.5, sides));
    m
}

/// A flat plate with the outline `outline` (a simple polygon, nearly planar) and thickness
/// `thickness` \[m\] along `normal`, triangulated as a fan from the outline's centroid (outlines
/// here are star-shaped about it).
pub fn plate(outline: &[V3], normal: V3, thickness: f32) -> Mesh {
    let mut mesh = Mesh::default();
    let n = outline.len();
    if n < 3 {
        return mesh;
    }
    let normal = normal.normalize_or(V3::Z);
    let centroid = outline.iter().copied().sum::<V3>() / n as f32;
    // Orientation: make the outline counter-clockwise about `normal`.
    let mut area = V3::ZERO;
    for i in 0..n {
        area += (outline[i] - centroid).cross(outline[(i + 1) % n] - centroid);
    }
    let ccw = area.dot(normal) >= 0.0;
    let ordered: Vec<V3> = if ccw {
        outline.to_vec()
    } else {
        outline.iter().rev().copied().collect()
    };
    let half = normal * (thickness * 0.5);
    for (face, sign) in [(half, 1.0f32), (-half, -1.0)] {
        let nn = normal * sign;
        let c = mesh.push(centroid + face, nn);
        let ring: Vec<u32> = ordered.iter().map(|p| mesh.push(*p + face, nn)).collect();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            if sign > 0.0 {
                mesh.indices.extend_from_slice(&[c, a, b]);
            } else {
                mesh.indices.extend_from_slice(&[c, b, a]);
            }
        }
    }
    // Rim.
    for i in 0..n {
        let (p, q) = (ordered[i], ordered[(i + 1) % n]);
        let out = (q - p).cross(normal).normalize_or(V3::X);
        let a = mesh.push(p + half, out);
        let b = mesh.push(q + half, out);
        let c = mesh.push(q - half, out);
        let d = mesh.push(p - half, out);
        mesh.indices.extend_from_slice(&[a, d, c, a, c, b]);
    }
    mesh
}

/// A disc (a flat cylinder) of `radius` centred at `centre` facing `normal`, `depth` thick.
pub fn disc(centre: V3, normal: V3, radius: f32, depth: f32, sides: usize) -> Mesh {
    let n = normal.normalize_or(V3::Z);
    cylinder(
        centre - n * depth * 0.5,
        centre + n * depth * 0.5,
        radius,
        sides,
    )
}

/// A shallow cup (a spherical cap, open side along `normal`): `radius` across, `depth` deep,
/// with a rim `thickness` thick, as a glenoid fossa.
pub fn cup(centre: V3, normal: V3, radius: f32, depth: f32, sides: usize) -> Mesh {
    let n = normal.normalize_or(V3::Z);
    let (u, v) = perpendiculars(n);
    let mut mesh = Mesh::default();
    let rings = 4usize;
    // Bowl: points r(t) u + z(t) n with z = depth (t² − 1)·(−1)… bottom at −depth.
    let mut rows: Vec<u32> = Vec::new();
    for i in 0..=rings {
        let t = i as f32 / rings as f32;
        let r = radius * t;
        let z = -depth * (1.0 - t * t);
        rows.push(mesh.positions.len() as u32);
        for k in 0..sides {
            let a = std::f32::consts::TAU * k as f32 / sides as f32;
            let d = u * a.cos() + v * a.sin();
            // Inside surface faces the opening: normal ≈ n − slope·d.
            let slope = 2.0 * depth * t / radius.max(1e-6);
            mesh.push(centre + d * r + n * z, n - d * slope);
        }
    }
    let s = sides as u32;
    for w in rows.windows(2) {
        for k in 0..s {
            let (a0, a1) = (w[0] + k, w[0] + (k + 1) % s);
            let (b0, b1) = (w[1] + k, w[1] + (k + 1) % s);
            mesh.indices.extend_from_slice(&[a0, b0, b1, a0, b1, a1]);
        }
    }
    // Back of the cup.
    let back = disc(
        centre - n * depth * 1.2,
        n,
        radius * 0.9,
        depth * 0.8,
        sides,
    );
    mesh.append(&back);
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closed_ok(m: &Mesh) {
        assert_eq!(m.positions.len(), m.normals.len());
        assert!(m.indices.iter().all(|i| (*i as usize) < m.positions.len()));
        for n in &m.normals {
            assert!((V3::from(*n).length() - 1.0).abs() < 1e-4);
        }
    }

    #[test]
    fn tube_has_rings_and_caps() {
        let m = tube(&[V3::ZERO, V3::X, V3::new(1.0, 1.0, 0.0)], 0.1, 8);
        closed_ok(&m);
        // 3 rings of 8 quads between → 2 × 8 × 2 triangles, plus 2 caps of 8.
        assert_eq!(m.triangle_count(), 2 * 8 * 2 + 16);
        let (lo, hi) = m.bounds().expect("bounds");
        assert!(lo.x < -0.0 + 1e-6 && hi.y > 1.0 - 1e-6);
    }

    #[test]
    fn degenerate_tube_is_empty() {
        assert_eq!(tube(&[V3::ONE, V3::ONE], 0.1, 8).triangle_count(), 0);
    }

    #[test]
    fn sphere_normals_point_out() {
        let c = V3::new(1.0, 2.0, 3.0);
        let m = sphere(c, 0.5, 8, 12);
        closed_ok(&m);
        for (p, n) in m.positions.iter().zip(&m.normals) {
            let d = V3::from(*p) - c;
            assert!((d.length() - 0.5).abs() < 1e-5);
            assert!(d.normalize().dot(V3::from(*n)) > 0.999);
        }
    }

    #[test]
    fn plate_and_cone_and_cup_are_valid() {
        let outline = [V3::ZERO, V3::X, V3::new(1.0, 1.0, 0.0), V3::Y];
        closed_ok(&plate(&outline, V3::Z, 0.01));
        closed_ok(&cone(V3::ZERO, V3::Z, 0.2, 8));
        closed_ok(&arrow(V3::ZERO, V3::Z, 0.01, 8));
        closed_ok(&cup(V3::ZERO, V3::Z, 0.02, 0.005, 12));
    }
}
