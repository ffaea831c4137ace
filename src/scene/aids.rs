//! Teaching aids: each element's origin and insertion as dots, and the highlighted element's
//! moment arm about GH as arrows (the vector and its three components), drawn through the bones.
//!
//! In: the scaled [`Model`], the frame's [`GeometryFrame`] and the [`SceneOptions`]. Out: items
//! appended to the scene's item list, and a label for the moment arm.
//!
//! The moment arm is the geometry's (docs/model.md §4.5.7): the moment about GH on the arm per
//! newton of tension, `r = Σ (p − GH) × u` over the path's pulls, a vector \[m\] whose direction
//! is the axis the element turns the arm about (right-hand rule) and whose length is the moment
//! arm. Drawn from GH, 1 cm of moment arm ↦ 4 cm of arrow; the components along the thorax's
//! x (right), y (anterior) and z (up) axes in red, green and blue, as the torque plots draw x, y
//! and z.

use glam::Vec3 as V3;

use super::items::ItemList;
use super::mesh;
use super::types::{
    mat4, v, ItemKind, Label, LabelKind, SceneOptions, ATTACH_INSERTION, ATTACH_ORIGIN,
    MOMENT_ARM_COLOURS,
};
use crate::model::asset::Bone;
use crate::model::geometry::{GeometryFrame, Model};

/// Arrow length per metre of moment arm (1 cm ↦ 4 cm).
pub const MOMENT_ARM_ARROW_SCALE: f32 = 4.0;

/// Origin and insertion of every element: the first and the last point of its path.
pub(super) fn attachments(m: &Model, geo: &GeometryFrame, out: &mut ItemList) {
    let r = 0.0035 * m.scale as f32;
    for (el, path) in m.elements.iter().zip(&geo.paths) {
        let (Some(first), Some(last)) = (path.points.first(), path.points.last()) else {
            continue;
        };
        for (p, origin, colour) in [
            (first.p, true, ATTACH_ORIGIN),
            (last.p, false, ATTACH_INSERTION),
        ] {
            let end = if origin { "origin" } else { "insertion" };
            let name = format!("{} {} {end}", el.number, el.name);
            let kind = ItemKind::Attachment {
                muscle: el.number,
                origin,
            };
            out.push_mesh(kind, &name, mesh::sphere(v(p), r, 6, 10), colour)
                .flags
                .overlay = true;
        }
    }
}

/// The highlighted element's moment arm about GH (when it crosses GH): the vector from GH and
/// its components along the thorax axes, with a label giving them in cm.
pub(super) fn moment_arm(
    m: &Model,
    geo: &GeometryFrame,
    options: &SceneOptions,
    out: &mut ItemList,
) {
    let Some(number) = options.highlight else {
        return;
    };
    let Some(Some(arm)) = geo.gh_moment_arms.get(number.wrapping_sub(1)) else {
        return;
    };
    let Some(el) = m.elements.iter().find(|e| e.number == number) else {
        return;
    };
    let thorax = mat4(geo.poses.get(Bone::Thorax));
    let gh = v(geo.poses.get(Bone::Humerus).origin);
    let local = v(*arm);
    let radius = 0.002 * m.scale as f32;
    let axes = [V3::X, V3::Y, V3::Z];
    for (k, axis) in axes.iter().enumerate() {
        let c = local.dot(*axis) * MOMENT_ARM_ARROW_SCALE;
        if c.abs() < 1e-4 {
            continue;
        }
        let tip = gh + thorax.transform_vector3(*axis * c);
        let name = format!("{} moment arm {}", el.name, ["x", "y", "z"][k]);
        out.push_mesh(
            ItemKind::MomentArm(number),
            &name,
            mesh::arrow(gh, tip, radius, 8),
            MOMENT_ARM_COLOURS[k],
        )
        .flags
        .overlay = true;
    }
    let tip = gh + thorax.transform_vector3(local * MOMENT_ARM_ARROW_SCALE);
    if local.length() > 1e-5 {
        out.push_mesh(
            ItemKind::MomentArm(number),
            &format!("{} moment arm about GH", el.name),
            mesh::arrow(gh, tip, radius * 1.6, 10),
            MOMENT_ARM_COLOURS[3],
        )
        .flags
        .overlay = true;
    }
    let cm = local * 100.0;
    let id = out.items.last().map_or(super::types::ItemId(0), |i| i.id);
    out.labels.push(Label {
        text: format!(
            "moment arm about GH {:.1} cm (x {:+.1}, y {:+.1}, z {:+.1})",
            cm.length(),
            cm.x,
            cm.y,
            cm.z
        ),
        anchor: tip.to_array(),
        item: id,
        kind: LabelKind::Aid,
    });
}
