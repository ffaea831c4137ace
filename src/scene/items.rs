//! The items of one frame's scene, one function per kind, in drawing order: bones, muscles,
//! wrapping surfaces, joint centres, the GH contact force in its stability cone, the hand
//! load; and the legend (the room and the target: [`super::room`]).
//!
//! In: a [`SceneSource`], the frame's [`GeometryFrame`] and [`FrameResult`], the
//! [`SceneOptions`]. Out: [`Item`]s (and muscle [`Label`]s) appended to an [`ItemList`].
//! Ids: bones 1–6, muscles 100 + Appendix F number, everything after the muscles from 200 in
//! the order pushed.

use std::sync::Arc;

use glam::{Mat4, Vec3 as V3};

use super::colormap::{ColourRange, ColourSource, Rgba};
use super::mesh::{self, Mesh};
use super::muscle_tube::{muscle_radius, muscle_tube};
use super::trial::muscle_value;
use super::types::{
    mat4, v, Flags, Item, ItemId, ItemKind, Label, LabelKind, Legend, SceneOptions, SceneSource,
    Shape, ATTACH_INSERTION, ATTACH_ORIGIN, BONE, CONE, CONTACT, CONTEXT_BONE, HAND_FORCE,
    HIGHLIGHT, JOINT, LOAD, MOMENT_ARM_COLOURS, TARGET, UNSOLVED, WRAP,
};
use crate::equilibrium::glenoid_frame;
use crate::model::asset::{Bone, WrapKind};
use crate::model::geometry::{GeometryFrame, Model};
use crate::pipeline::FrameResult;

/// The items built so far, and the id of the next item after the muscles.
pub(super) struct ItemList {
    /// Items in drawing order.
    pub items: Vec<Item>,
    /// Muscle labels (when asked for, and the highlighted muscle's).
    pub labels: Vec<Label>,
    /// The highlighted muscle's outline, pushed after the other items ([`ItemList::finish`]).
    halos: Vec<Item>,
    pub next_id: u32,
}

impl ItemList {
    pub fn new() -> Self {
        Self {
            items: Vec::new(),
            labels: Vec::new(),
            halos: Vec::new(),
            next_id: 200,
        }
    }

    /// Append the outlines with the next ids; the items are complete then.
    pub fn finish(&mut self) {
        for mut h in std::mem::take(&mut self.halos) {
            h.id = ItemId(self.next_id);
            self.next_id += 1;
            self.items.push(h);
        }
    }

    /// Push a lit mesh in lab coordinates with the next id; translucent (and not pickable)
    /// when `colour`'s alpha is below 1.
    pub fn push_mesh(&mut self, kind: ItemKind, name: &str, mesh: Mesh, colour: Rgba) -> &mut Item {
        let translucent = colour[3] < 1.0;
        self.items.push(Item {
            id: ItemId(self.next_id),
            kind,
            name: name.to_string(),
            shape: Shape::Mesh(Arc::new(mesh)),
            world_from_local: Mat4::IDENTITY,
            colour,
            flags: Flags {
                translucent,
                lit: true,
                pickable: !translucent,
                ..Flags::default()
            },
            value: None,
        });
        self.next_id += 1;
        let last = self.items.len() - 1;
        &mut self.items[last]
    }
}

/// The bones' meshes in their poses.
pub(super) fn bones(src: &SceneSource, geo: &GeometryFrame, out: &mut ItemList) {
    for (k, bone) in Bone::ALL.iter().enumerate() {
        if let Some(mesh) = src.bones.get(*bone) {
            out.items.push(Item {
                id: ItemId(1 + k as u32),
                kind: ItemKind::Bone(*bone),
                name: format!("{bone:?}").to_lowercase(),
                shape: Shape::Mesh(mesh.clone()),
                world_from_local: mat4(geo.poses.get(*bone)),
                colour: BONE,
                flags: Flags {
                    lit: true,
                    pickable: true,
                    ..Flags::default()
                },
                value: None,
            });
        }
    }
    for (bone, mesh) in src.bones.context() {
        out.items.push(Item {
            id: ItemId(out.next_id),
            kind: ItemKind::Bone(*bone),
            name: "context".into(),
            shape: Shape::Mesh(mesh.clone()),
            world_from_local: mat4(geo.poses.get(*bone)),
            colour: CONTEXT_BONE,
            flags: Flags {
                lit: true,
                translucent: true,
                ..Flags::default()
            },
            value: None,
        });
        out.next_id += 1;
    }
}

/// Each muscle element's wrapped path (docs/model.md §4.4–4.5) as a tube coloured by
/// `options.colour_by` over `range` (grey in an unsolved frame `f`), and its label.
pub(super) fn muscles(
    src: &SceneSource,
    f: usize,
    solved: bool,
    range: ColourRange,
    options: &SceneOptions,
    out: &mut ItemList,
) {
    let m = src.model;
    let geo = &src.evaluation.geometry[f];
    let named = most_loaded(src, f, solved, options);
    for (i, el) in m.elements.iter().enumerate() {
        let Some(path) = geo.paths.get(i) else {
            continue;
        };
        let radius = muscle_radius(el.pcsa_cm2, m.scale, options.muscle_width);
        let value = muscle_value(src, options.colour_by, f, i);
        let needs_solution = options.colour_by != ColourSource::Length;
        let mut colour = if needs_solution && !solved {
            UNSOLVED
        } else {
            options.colormap.at(range.normalise(value))
        };
        if let Some((_, c)) = options
            .colour_overrides
            .iter()
            .find(|(n, _)| *n == el.number)
        {
            colour = *c;
        }
        let highlighted = options.highlight == Some(el.number);
        let mesh = muscle_tube(m, geo, path, radius);
        let id = ItemId(100 + el.number as u32);
        let mid = path.points.get(path.points.len() / 2).map(|p| v(p.p));
        let rank = named.iter().position(|&k| k == i);
        if let (Some(mid), true) = (mid, rank.is_some() || highlighted) {
            // The highlighted muscle's label gives its force too.
            let text = if highlighted && (!needs_solution || solved) {
                let nmfp = muscle_value(src, ColourSource::NormalisedForce, f, i);
                let force = muscle_value(src, ColourSource::Force, f, i);
                format!(
                    "{} {}: {force:.0} N, {:.1} %",
                    el.number,
                    el.name,
                    nmfp * 100.0
                )
            } else {
                el.name.clone()
            };
            out.labels.push(Label {
                text,
                anchor: mid.to_array(),
                item: id,
                kind: if highlighted {
                    LabelKind::Highlight
                } else {
                    LabelKind::Muscle
                },
            });
        }
        if highlighted {
            // Outline: a translucent shell round the tube, whose grazing edges the translucent
            // shader makes opaque; the tube keeps its value colour.
            out.halos.push(Item {
                id: ItemId(0),
                kind: ItemKind::Muscle(el.number),
                name: format!("{} outline", el.name),
                shape: Shape::Mesh(Arc::new(muscle_tube(m, geo, path, radius * 1.7))),
                world_from_local: Mat4::IDENTITY,
                colour: [HIGHLIGHT[0], HIGHLIGHT[1], HIGHLIGHT[2], 0.35],
                flags: Flags {
                    translucent: true,
                    lit: true,
                    highlighted: true,
                    ..Flags::default()
                },
                value: None,
            });
        }
        out.items.push(Item {
            id,
            kind: ItemKind::Muscle(el.number),
            name: el.name.clone(),
            shape: Shape::Mesh(Arc::new(mesh)),
            world_from_local: Mat4::IDENTITY,
            colour,
            flags: Flags {
                lit: true,
                pickable: true,
                highlighted,
                ..Flags::default()
            },
            value: (!needs_solution || solved).then_some(value),
        });
    }
}

/// The wrapping surfaces, translucent, in their bones' poses.
pub(super) fn wrap_surfaces(m: &Model, geo: &GeometryFrame, out: &mut ItemList) {
    for (k, w) in m.wraps.iter().enumerate() {
        let pose = geo.poses.get(w.bone);
        let c = v(pose.apply(&w.centre));
        let r = w.radius as f32;
        let mesh = match w.kind {
            WrapKind::Sphere => mesh::sphere(c, r, 16, 24),
            WrapKind::Cylinder => {
                let a = v(pose.rot * w.axis).normalize_or(V3::Z);
                // Long enough to show the contact region: the ribcage spans the thorax,
                // the elbow cylinder the condyles.
                let half = if w.bone == Bone::Thorax { 0.13 } else { 0.03 } * m.scale as f32;
                mesh::cylinder(c - a * half, c + a * half, r, 32)
            }
        };
        out.push_mesh(ItemKind::WrapSurface(k), &w.name, mesh, WRAP);
    }
}

/// The joint centres, drawn through the bones that hide them.
pub(super) fn joint_centres(m: &Model, geo: &GeometryFrame, out: &mut ItemList) {
    let joints: [(&'static str, Bone, &str); 5] = [
        ("SCJ", Bone::Clavicle, "SCJ"),
        ("ACJ", Bone::Clavicle, "ACJ"),
        ("GH", Bone::Humerus, "GH"),
        ("EJC", Bone::Humerus, "EJC"),
        ("WJC", Bone::Forearm, "WJC"),
    ];
    for (name, bone, lm) in joints {
        if let Some(p) = m.landmark(bone, lm) {
            let c = v(geo.poses.get(bone).apply(&p));
            let mesh = mesh::sphere(c, 0.005 * m.scale as f32, 6, 10);
            out.push_mesh(ItemKind::JointCentre(name), name, mesh, JOINT)
                .flags
                .overlay = true;
        }
    }
}

/// The GH stability cone — the octagonal pyramid spanned by the eight directions
/// S_j = n_g + ϑ r_j d_j (docs/model.md §5.4) — and, in a solved frame, the contact force as an
/// arrow from its apex.
pub(super) fn contact_force(
    src: &SceneSource,
    geo: &GeometryFrame,
    result: &FrameResult,
    solved: bool,
    out: &mut ItemList,
) {
    let m = src.model;
    let g = glenoid_frame(m, geo, src.stability_multiplier);
    let Some(gc) = m.landmark(Bone::Scapula, "glenoid_centre") else {
        return;
    };
    let apex = v(geo.poses.get(Bone::Scapula).apply(&gc));
    let len = 0.07 * m.scale as f32;
    let base: Vec<V3> = g
        .directions
        .iter()
        .map(|d| apex + v(*d).normalize_or(V3::X) * len)
        .collect();
    out.push_mesh(
        ItemKind::StabilityCone,
        "GH stability cone",
        pyramid(apex, &base),
        CONE,
    );
    let [c, s, a] = result.gh_force_glenoid;
    let force = g.compression * c + g.superior * s + g.anterior * a;
    let magnitude = force.norm() as f32;
    if solved && magnitude > 1e-6 {
        // 1 kN ↦ 6 cm, at most the cone's depth × 1.4.
        let l = (magnitude * 6e-5).min(len * 1.4).max(0.03);
        let tip = apex + v(force / force.norm()) * l;
        // Drawn through the bone (it starts inside the joint), so it stays legible with the
        // anatomical meshes.
        out.push_mesh(
            ItemKind::ContactForce,
            &format!("GH contact force {magnitude:.0} N"),
            mesh::arrow(apex, tip, 0.0035 * m.scale as f32, 10),
            CONTACT,
        )
        .flags
        .overlay = true;
    }
}

/// The hand load as an arrow down from the grip (when there is a load), and the external hand
/// force as an arrow along the force the environment applies to the hand, its tip at the grip
/// (when there is one; docs/model.md §3.4), on the same scale (10 N ↦ 4 cm).
pub(super) fn hand_load(src: &SceneSource, geo: &GeometryFrame, out: &mut ItemList) {
    let m = src.model;
    let load_kg = src.evaluation.summary.load_kg;
    let Some(grip) = m.landmark(Bone::Hand, "grip") else {
        return;
    };
    let g = v(geo.poses.get(Bone::Hand).apply(&grip));
    if load_kg > 0.0 {
        // 10 N ↦ 4 cm.
        let l = (load_kg as f32 * 9.81 * 0.004).clamp(0.015, 0.3);
        out.push_mesh(
            ItemKind::HandLoad,
            &format!("hand load {load_kg:.2} kg"),
            mesh::arrow(g, g - V3::Z * l, 0.003 * m.scale as f32, 10),
            LOAD,
        );
        // Its line of action: dashed, 25 cm above and below the grip.
        let reach = 0.25 * m.scale as f32;
        let dash = 0.012 * m.scale as f32;
        let mut lines = Vec::new();
        let mut z = -reach;
        while z < reach {
            lines.push((g + V3::Z * z).to_array());
            lines.push((g + V3::Z * (z + dash).min(reach)).to_array());
            z += 2.0 * dash;
        }
        out.items.push(Item {
            id: ItemId(out.next_id),
            kind: ItemKind::LoadLine,
            name: "hand load line of action".into(),
            shape: Shape::Lines(lines),
            world_from_local: Mat4::IDENTITY,
            colour: LOAD,
            flags: Flags::default(),
            value: None,
        });
        out.next_id += 1;
    }
    let f = src.evaluation.hand_force;
    if !f.is_zero() {
        let n = f.magnitude_n() as f32;
        let l = (n * 0.004).clamp(0.015, 0.3);
        let dir = v(f.vector()) / n;
        // Drawn as a push arriving at the grip (its tip there), over the bones, so a force
        // along the forearm stays visible.
        out.push_mesh(
            ItemKind::HandLoad,
            &format!("hand force {n:.0} N"),
            mesh::arrow(g - dir * l, g, 0.003 * m.scale as f32, 10),
            HAND_FORCE,
        )
        .flags
        .overlay = true;
    }
}

/// The elements (0-based) View ▸ Muscle labels names in frame `f`: with `options.labels`, the
/// [`SceneOptions::label_count`] carrying the largest share of their capacity (nMFP, eq 4.2)
/// in a solved frame, most loaded first, leaving out those carrying nothing; in an unsolved
/// frame none (no element is loaded). Without `options.labels`, none.
fn most_loaded(src: &SceneSource, f: usize, solved: bool, options: &SceneOptions) -> Vec<usize> {
    if !options.labels || !solved {
        return Vec::new();
    }
    let n = src.model.elements.len();
    let load = |i: usize| muscle_value(src, ColourSource::NormalisedForce, f, i);
    let mut order: Vec<usize> = (0..n).filter(|&i| load(i) > 1e-4).collect();
    order.sort_by(|&a, &b| load(b).total_cmp(&load(a)).then(a.cmp(&b)));
    order.truncate(options.label_count);
    order
}

/// The muscle colour legend for `range` (SI unit of the source), in the display unit.
pub(super) fn legend(options: &SceneOptions, range: ColourRange, hand_force: bool) -> Legend {
    let factor = options.colour_by.display_factor();
    let mut keys = Vec::new();
    let opaque = |c: Rgba| [c[0], c[1], c[2], 1.0];
    if options.contact_force {
        keys.push(("GH contact force".to_string(), CONTACT));
        keys.push(("stability cone".to_string(), opaque(CONE)));
    }
    if options.load_and_target {
        keys.push(("hand load, line of action".to_string(), LOAD));
        if hand_force {
            keys.push(("hand force".to_string(), HAND_FORCE));
        }
        keys.push(("target".to_string(), opaque(TARGET)));
    }
    if options.joint_centres {
        keys.push(("joint centres".to_string(), JOINT));
    }
    if options.attachments {
        keys.push(("muscle origin".to_string(), ATTACH_ORIGIN));
        keys.push(("muscle insertion".to_string(), ATTACH_INSERTION));
    }
    if options.moment_arms && options.highlight.is_some() {
        keys.push((
            "moment arm about GH, 1 cm : 4 cm".to_string(),
            MOMENT_ARM_COLOURS[3],
        ));
        keys.push((
            "its x, y, z in the thorax".to_string(),
            MOMENT_ARM_COLOURS[0],
        ));
    }
    if options.wrap_surfaces {
        keys.push(("wrapping surfaces".to_string(), opaque(WRAP)));
    }
    Legend {
        title: options.colour_by.title().to_string(),
        colormap: options.colormap,
        lo: range.lo * factor,
        hi: range.hi * factor,
        keys,
    }
}

/// An open pyramid (apex and a closed base loop), both faces.
fn pyramid(apex: V3, base: &[V3]) -> Mesh {
    let mut m = Mesh::default();
    let n = base.len();
    for i in 0..n {
        m.push_flat_triangle([apex, base[i], base[(i + 1) % n]]);
    }
    m
}
