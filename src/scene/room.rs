//! The study's room, drawn simply for context (docs/model.md §2.3.4, Decision D57): the seat
//! the subject sits on, the workbench whose top is the reach's home, the floor, and the target
//! button.
//!
//! In: the scaled [`Model`] (its scale and the home point of the reach synthesis) and the
//! trial's target point. Out: the room's [`Item`]s, and [`Room`], its dimensions in the lab
//! frame, which the tests check against the reach targets.
//!
//! The dissertation gives no dimensions (§2.3.7 names a seat, a workbench and target buttons).
//! Ours, for the mean male (scale 1), scaled with the subject as the manikin is: the seat pan's
//! top is the lab origin (docs/model.md §1), 40 × 40 cm, 45 cm above the floor on a post; the
//! bench top lies 3 cm below the home grip (the palm's thickness under the grip), about 75 cm
//! above the floor, and spans from 25 cm medial to 10 cm lateral of the home point and from 5 cm
//! behind to 20 cm in front of it (a leaning trunk comes close to its edge); the target is a
//! button 2 cm in radius, 3 cm beyond the target point along the reach line, facing the subject.
//! The bench is drawn for synthesized reaches only (their home is on it). The room is context
//! only: nothing in the model touches it (the hand is supported at home
//! by rule, D39), and the camera is fitted without it.

use std::sync::Arc;

use glam::{Mat4, Vec3 as V3};

use super::items::ItemList;
use super::mesh::{self, Mesh};
use super::types::{v, Flags, Item, ItemId, ItemKind, Shape, BENCH, FLOOR, SEAT, TARGET};
use crate::model::geometry::Model;
use crate::motion::reach::home_point;

/// Seat height above the floor [m, mean-male size].
pub const SEAT_HEIGHT_M: f64 = 0.45;
/// Seat pan side [m, mean-male size].
pub const SEAT_PAN_M: f64 = 0.40;
/// The bench top below the home grip [m, mean-male size].
pub const BENCH_BELOW_GRIP_M: f64 = 0.03;
/// Bench top extent about the home point [m, mean-male size]: (medial, lateral, behind, in
/// front).
pub const BENCH_EXTENT_M: [f64; 4] = [0.25, 0.10, 0.05, 0.20];
/// Radius of the target button [m, mean-male size].
pub const BUTTON_RADIUS_M: f64 = 0.02;
/// The button's face beyond the target point along the reach line [m, mean-male size].
pub const BUTTON_BEYOND_M: f64 = 0.03;

/// An axis-aligned box in the lab frame \[m\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// Lowest corner.
    pub lo: [f64; 3],
    /// Highest corner.
    pub hi: [f64; 3],
}

impl Block {
    /// Whether `p` \[m\] lies inside, grown by `margin` \[m\] on every side.
    pub fn contains(&self, p: [f64; 3], margin: f64) -> bool {
        (0..3).all(|k| p[k] >= self.lo[k] - margin && p[k] <= self.hi[k] + margin)
    }

    fn mesh(&self) -> Mesh {
        let (lo, hi) = (self.lo.map(|x| x as f32), self.hi.map(|x| x as f32));
        let z = 0.5 * (lo[2] + hi[2]);
        let outline = [
            V3::new(lo[0], lo[1], z),
            V3::new(hi[0], lo[1], z),
            V3::new(hi[0], hi[1], z),
            V3::new(lo[0], hi[1], z),
        ];
        mesh::plate(&outline, V3::Z, hi[2] - lo[2])
    }
}

/// The room of a subject: its parts in the lab frame \[m\].
#[derive(Clone, Debug, PartialEq)]
pub struct Room {
    /// Height of the floor (below the seat pan, z < 0).
    pub floor_z: f64,
    /// The seat pan.
    pub seat: Block,
    /// The bench top.
    pub bench: Block,
    /// The bench's legs (and the seat's post): their feet on the floor.
    pub legs: Vec<(V3, V3, f32)>,
}

impl Room {
    /// The room of `model`'s subject.
    pub fn of(model: &Model) -> Self {
        let s = model.scale;
        let floor_z = -SEAT_HEIGHT_M * s;
        let half = 0.5 * SEAT_PAN_M * s;
        let seat = Block {
            lo: [-half, -half, -0.05 * s],
            hi: [half, half, 0.0],
        };
        let home = home_point(model);
        let top = home.z - BENCH_BELOW_GRIP_M * s;
        let [medial, lateral, behind, front] = BENCH_EXTENT_M.map(|x| x * s);
        let bench = Block {
            lo: [home.x - medial, home.y - behind, top - 0.025 * s],
            hi: [home.x + lateral, home.y + front, top],
        };
        let leg = |x: f64, y: f64, from_z: f64, r: f64| {
            (
                V3::new(x as f32, y as f32, from_z as f32),
                V3::new(x as f32, y as f32, floor_z as f32),
                (r * s) as f32,
            )
        };
        let inset = 0.03 * s;
        let (b0, b1) = (bench.lo, bench.hi);
        let legs = vec![
            leg(0.0, 0.0, seat.lo[2], 0.025),
            leg(b0[0] + inset, b0[1] + inset, b0[2], 0.015),
            leg(b1[0] - inset, b0[1] + inset, b0[2], 0.015),
            leg(b0[0] + inset, b1[1] - inset, b0[2], 0.015),
            leg(b1[0] - inset, b1[1] - inset, b0[2], 0.015),
        ];
        Self {
            floor_z,
            seat,
            bench,
            legs,
        }
    }
}

fn push(out: &mut ItemList, kind: ItemKind, name: &str, shape: Shape, colour: [f32; 4]) {
    let lit = matches!(shape, Shape::Mesh(_));
    out.items.push(Item {
        id: ItemId(out.next_id),
        kind,
        name: name.into(),
        shape,
        world_from_local: Mat4::IDENTITY,
        colour,
        flags: Flags {
            lit,
            ..Flags::default()
        },
        value: None,
    });
    out.next_id += 1;
}

/// The seat on its post, the bench on its legs (with `bench`: a synthesized reach, whose home
/// is on it; a posture or a motion file has no home there, and the hand would pass through
/// it), and the floor grid (10 cm squares round the seat and the bench), unlit lines.
pub(super) fn room(model: &Model, bench: bool, out: &mut ItemList) {
    let room = Room::of(model);
    let mut seat = room.seat.mesh();
    let (post, rest) = room
        .legs
        .split_first()
        .map_or((None, &[][..]), |(p, r)| (Some(p), r));
    if let Some((a, b, r)) = post {
        seat.append(&mesh::cylinder(*a, *b, *r, 12));
        seat.append(&mesh::disc(*b, V3::Z, 6.0 * r, 0.01, 24));
    }
    push(
        out,
        ItemKind::Seat,
        "seat",
        Shape::Mesh(Arc::new(seat)),
        SEAT,
    );
    if bench {
        let mut mesh = room.bench.mesh();
        for (a, b, r) in rest {
            mesh.append(&mesh::cylinder(*a, *b, *r, 8));
        }
        push(
            out,
            ItemKind::Bench,
            "workbench",
            Shape::Mesh(Arc::new(mesh)),
            BENCH,
        );
    }

    let z = room.floor_z as f32;
    let (x0, x1) = (-0.6f32, 0.9f32);
    let (y0, y1) = (-0.5f32, 1.0f32);
    let mut lines = Vec::new();
    for k in 0..=15 {
        let x = x0 + 0.1 * k as f32;
        lines.push([x, y0, z]);
        lines.push([x, y1, z]);
        let y = y0 + 0.1 * k as f32;
        lines.push([x0, y, z]);
        lines.push([x1, y, z]);
    }
    push(out, ItemKind::Floor, "floor", Shape::Lines(lines), FLOOR);
}

/// The target button (when the trial has a target): a red disc just beyond the
/// target point along the line from the seat-pan centre, facing the subject.
pub(super) fn target(model: &Model, target: Option<crate::math::Vec3>, out: &mut ItemList) {
    let Some(t) = target else {
        return;
    };
    let s = model.scale as f32;
    let t = v(t);
    let dir = t.normalize_or(V3::Y);
    let face = t + dir * (BUTTON_BEYOND_M as f32 * s);
    let r = BUTTON_RADIUS_M as f32 * s;
    let mut button = mesh::disc(face + dir * 0.006 * s, dir, r, 0.012 * s, 24);
    // The target point itself: a small mark where the grip goes.
    button.append(&mesh::sphere(t, 0.004 * s, 6, 10));
    out.push_mesh(ItemKind::Target, "target", button, TARGET);
}
