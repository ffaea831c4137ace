//! Finding things in a built [`Scene`]: its bounds, an item by id, and picking — the item
//! under a ray or a pixel (Möller–Trumbore ray–triangle tests).
//!
//! In: a scene, a ray in the lab frame or a pixel of a view. Out: bounds [m], an [`ItemId`]
//! and the hit distance [m].

use glam::Vec3 as V3;

use super::types::{Item, ItemId, Scene, Shape};

impl Scene {
    /// Bounds of every mesh item in the lab \[m\] (None for an empty scene).
    pub fn bounds(&self) -> Option<(V3, V3)> {
        let mut out: Option<(V3, V3)> = None;
        for item in &self.items {
            if let Shape::Mesh(mesh) = &item.shape {
                for p in &mesh.positions {
                    let q = item.world_from_local.transform_point3(V3::from(*p));
                    out = Some(match out {
                        None => (q, q),
                        Some((lo, hi)) => (lo.min(q), hi.max(q)),
                    });
                }
            }
        }
        out
    }

    /// Whether `other` draws the same pixels as this scene in the 3D view: the same camera,
    /// background and items (ids, kinds, poses, colours, flags, geometry; shared meshes compared
    /// by pointer first). Labels, the legend and warnings are painted over the view, not in it,
    /// so they do not count. Lets a view skip drawing a frame it has already drawn.
    pub fn same_picture(&self, other: &Scene) -> bool {
        let same_shape = |a: &Shape, b: &Shape| match (a, b) {
            (Shape::Mesh(x), Shape::Mesh(y)) => std::sync::Arc::ptr_eq(x, y) || x == y,
            (a, b) => a == b,
        };
        self.camera == other.camera
            && self.background == other.background
            && self.items.len() == other.items.len()
            && self.items.iter().zip(&other.items).all(|(a, b)| {
                a.id == b.id
                    && a.kind == b.kind
                    && a.world_from_local == b.world_from_local
                    && a.colour == b.colour
                    && a.flags == b.flags
                    && same_shape(&a.shape, &b.shape)
            })
    }

    /// The item with id `id`.
    pub fn item(&self, id: ItemId) -> Option<&Item> {
        self.items.iter().find(|i| i.id == id)
    }

    /// The nearest pickable item hit by a ray (origin, direction) in the lab frame, and the hit
    /// distance \[m\] (Möller–Trumbore ray–triangle tests).
    pub fn pick_ray(&self, origin: V3, dir: V3) -> Option<(ItemId, f32)> {
        let mut best: Option<(ItemId, f32)> = None;
        for item in self.items.iter().filter(|i| i.flags.pickable) {
            let Shape::Mesh(mesh) = &item.shape else {
                continue;
            };
            let inv = item.world_from_local.inverse();
            let o = inv.transform_point3(origin);
            let d = inv.transform_vector3(dir);
            for t in mesh.indices.chunks_exact(3) {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| V3::from(mesh.positions[i as usize]));
                if let Some(s) = ray_triangle(o, d, a, b, c) {
                    if best.is_none_or(|(_, bs)| s < bs) {
                        best = Some((item.id, s));
                    }
                }
            }
        }
        best
    }

    /// The pickable item under pixel (x, y) of a `width` × `height` view of this scene.
    pub fn pick(&self, x: f32, y: f32, width: f32, height: f32) -> Option<ItemId> {
        let (o, d) = self.camera.ray(x, y, width, height);
        self.pick_ray(o, d).map(|(id, _)| id)
    }
}

fn ray_triangle(o: V3, d: V3, a: V3, b: V3, c: V3) -> Option<f32> {
    let (e1, e2) = (b - a, c - a);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let w = d.dot(q) * inv;
    if w < 0.0 || u + w > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0).then_some(t)
}
