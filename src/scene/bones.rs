//! Procedural bone meshes built from the model's own (scaled) landmarks, so that they scale with
//! the subject and sit exactly where the model's joints and attachments are. Each mesh is in
//! its bone's frame; the scene places it with the bone's pose.
//!
//! The shapes are drawn for recognition, not measurement: the thorax as rib loops on the
//! ribcage wrapping cylinder (the upper ones smaller, shrunk towards the spine) with a sternum and a spine, the clavicle as an S-curved tube SC→AC,
//! the scapula as the blade SA–TS–AI with its spine, acromion, coracoid and glenoid cup, the
//! humerus with its head (the rotator-cuff wrapping sphere) and condyles, radius and ulna, and a
//! hand closed round the grip.

use glam::Vec3 as V3;

use super::mesh::{self, Mesh};
use crate::model::asset::{Bone, WrapKind};
use crate::model::geometry::{Model, Posture};

const SIDES: usize = 12;

fn v(p: crate::math::Vec3) -> V3 {
    V3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// Landmark lookup in the bone's frame (f32); a missing landmark falls back to the origin
/// (the asset's validation requires every landmark used here).
struct Marks<'a> {
    model: &'a Model,
    bone: Bone,
}

impl Marks<'_> {
    fn get(&self, name: &str) -> V3 {
        self.model
            .landmark(self.bone, name)
            .map(v)
            .unwrap_or(V3::ZERO)
    }
}

/// A direction given in the lab, expressed in `bone`'s frame with the arm hanging (used only to
/// orient cosmetic curvature).
fn lab_dir_in_bone(model: &Model, bone: Bone, lab: crate::math::Vec3) -> V3 {
    let (poses, _, _) = model.pose(&Posture::hanging());
    v(poses.get(bone).rot.transpose() * lab).normalize_or(V3::Y)
}

/// The six bone meshes, in `Bone::ALL` order, each in its bone's frame \[m\].
pub fn bone_meshes(model: &Model) -> Vec<(Bone, Mesh)> {
    vec![
        (Bone::Thorax, thorax(model)),
        (Bone::Clavicle, clavicle(model)),
        (Bone::Scapula, scapula(model)),
        (Bone::Humerus, humerus(model)),
        (Bone::Forearm, forearm(model)),
        (Bone::Hand, hand(model)),
    ]
}

fn thorax(model: &Model) -> Mesh {
    let m = Marks {
        model,
        bone: Bone::Thorax,
    };
    let s = model.scale as f32;
    let mut out = Mesh::default();
    let (c7, t8, l5, ij, px) = (
        m.get("C7"),
        m.get("T8"),
        m.get("L5S1"),
        m.get("IJ"),
        m.get("PX"),
    );
    // Spine: a rod with vertebral bodies every ~3 cm from C7 to L5/S1.
    let spine = [c7, t8, l5];
    out.append(&mesh::tube(&spine, 0.006 * s, 8));
    let mut along = Vec::new();
    for w in spine.windows(2) {
        let n = (w[0].distance(w[1]) / (0.03 * s)).ceil().max(1.0) as usize;
        for k in 0..n {
            along.push((
                w[0].lerp(w[1], k as f32 / n as f32),
                (w[1] - w[0]).normalize_or(V3::Z),
            ));
        }
    }
    for (i, (p, dir)) in along.iter().enumerate() {
        // Lumbar bodies are larger than thoracic ones.
        let r = (0.012 + 0.008 * i as f32 / along.len().max(1) as f32) * s;
        out.append(&mesh::disc(*p, *dir, r, 0.018 * s, SIDES));
    }
    // Sternum: manubrium wider than the body.
    let lateral = V3::X * s;
    let sternum = [
        ij + lateral * 0.022,
        px + lateral * 0.010 + V3::Z * 0.01 * s,
        px,
        px - lateral * 0.010 + V3::Z * 0.01 * s,
        ij - lateral * 0.022,
        ij - V3::Z * 0.005 * s,
    ];
    out.append(&mesh::plate(&sternum, V3::Y, 0.008 * s));
    // Ribs: loops on the ribcage cylinder where it meets planes that slope down towards the
    // front (ribs run down from the spine to the sternum).
    if let Some(rib) = model
        .wraps
        .iter()
        .find(|w| w.kind == WrapKind::Cylinder && w.bone == Bone::Thorax)
    {
        let c = v(rib.centre);
        let a = v(rib.axis).normalize_or(V3::Z);
        let (u, w) = mesh::perpendiculars(a);
        let r = rib.radius as f32;
        let plane_n = V3::new(0.0, 0.45, 1.0).normalize();
        let top = ij.z + 0.01 * s;
        // Posterior direction across the axis: the upper ribs are smaller loops that still
        // meet the spine, so they shrink towards it.
        let back = (-V3::Y - a * (-V3::Y).dot(a)).normalize_or(-V3::Y);
        for k in 0..9 {
            let level = top - 0.026 * s * k as f32;
            let d = plane_n.dot(V3::new(0.0, 0.0, level));
            let f = [0.5, 0.68, 0.8, 0.89, 0.95, 0.99, 1.0, 1.0, 0.98][k];
            let centre = c + back * r * (1.0 - f);
            let ring: Vec<V3> = (0..36)
                .map(|j| {
                    let phi = std::f32::consts::TAU * j as f32 / 36.0;
                    let radial = (u * phi.cos() + w * phi.sin()) * r * f;
                    let t = (d - plane_n.dot(centre + radial)) / plane_n.dot(a);
                    centre + a * t + radial
                })
                .collect();
            // Upper ribs are thinner.
            out.append(&mesh::ring_tube(&ring, (0.0035 + 0.0003 * k as f32) * s, 6));
        }
    }
    out
}

fn clavicle(model: &Model) -> Mesh {
    let m = Marks {
        model,
        bone: Bone::Clavicle,
    };
    let s = model.scale as f32;
    let (sc, ac) = (m.get("SCJ"), m.get("ACJ"));
    let ant = lab_dir_in_bone(model, Bone::Clavicle, crate::math::Vec3::y());
    let axis = (ac - sc).normalize_or(V3::X);
    let ant = (ant - axis * ant.dot(axis)).normalize_or(V3::Y);
    // S-curve: the medial two thirds bow forwards, the lateral third backwards.
    let n = 12;
    let pts: Vec<V3> = (0..=n)
        .map(|i| {
            let t = i as f32 / n as f32;
            let bow = if t < 0.66 {
                (std::f32::consts::PI * t / 0.66).sin() * 0.010
            } else {
                -(std::f32::consts::PI * (t - 0.66) / 0.34).sin() * 0.008
            };
            sc.lerp(ac, t) + ant * bow * s
        })
        .collect();
    let radii: Vec<f32> = (0..=n)
        .map(|i| {
            let t = i as f32 / n as f32;
            (0.0085 - 0.004 * (std::f32::consts::PI * t).sin() + 0.0005 * t) * s
        })
        .collect();
    mesh::tube_varying(&pts, &radii, SIDES)
}

fn scapula(model: &Model) -> Mesh {
    let m = Marks {
        model,
        bone: Bone::Scapula,
    };
    let s = model.scale as f32;
    let (sa, ts, ai, aa, ac) = (
        m.get("SA"),
        m.get("TS"),
        m.get("AI"),
        m.get("AA"),
        m.get("ACJ"),
    );
    let (gc, cor, gh) = (m.get("glenoid_centre"), m.get("coracoid"), m.get("GH"));
    let mut out = Mesh::default();
    // Blade: medial border SA–TS–AI, lateral border AI → neck of the glenoid, superior border
    // back to SA. Its normal from the three angles.
    let normal = (ts - ai).cross(sa - ai).normalize_or(V3::Z);
    let flat = |p: V3| p - normal * (p - ai).dot(normal);
    let neck = flat(gc.lerp(ai, 0.12));
    let lateral = flat(ai.lerp(gc, 0.55) + (gc - sa).normalize_or(V3::X) * 0.006 * s);
    let superior = flat(sa.lerp(gc, 0.55));
    let blade = [flat(sa), flat(ts), flat(ai), lateral, neck, superior];
    out.append(&mesh::plate(&blade, normal, 0.004 * s));
    // Lateral border is thick.
    out.append(&mesh::tube(&[flat(ai), lateral, neck], 0.004 * s, 8));
    // Spine from TS to the acromial angle, rising off the blade's posterior face.
    let back = if (aa - ai).dot(normal) >= 0.0 {
        normal
    } else {
        -normal
    };
    let spine_mid = ts.lerp(aa, 0.55) + back * 0.008 * s;
    out.append(&mesh::tube_varying(
        &[ts, spine_mid, aa],
        &[0.003 * s, 0.005 * s, 0.006 * s],
        8,
    ));
    out.append(&mesh::plate(
        &[
            ts,
            spine_mid,
            aa,
            flat(aa.lerp(gc, 0.5)),
            flat(ts.lerp(gc, 0.4)),
        ],
        (aa - ts).cross(back).normalize_or(V3::Z),
        0.003 * s,
    ));
    // Acromion: a flat paddle from the acromial angle to the AC joint.
    out.append(&mesh::tube_varying(
        &[aa, aa.lerp(ac, 0.5) + back * 0.004 * s, ac],
        &[0.006 * s, 0.008 * s, 0.005 * s],
        SIDES,
    ));
    // Coracoid: from the superior border near the glenoid, hooking forwards.
    let base = superior.lerp(gc, 0.5);
    let bend = base.lerp(cor, 0.5) + (cor - gc).normalize_or(V3::Z) * 0.006 * s;
    out.append(&mesh::tube_varying(
        &[base, bend, cor],
        &[0.005 * s, 0.0045 * s, 0.004 * s],
        8,
    ));
    // Glenoid cup facing the humeral head.
    let face = (gh - gc).normalize_or(V3::X);
    out.append(&mesh::cup(gc, face, 0.014 * s, 0.003 * s, 16));
    out.append(&mesh::tube(
        &[neck, gc - face * 0.004 * s],
        0.007 * s,
        SIDES,
    ));
    out
}

fn humerus(model: &Model) -> Mesh {
    let m = Marks {
        model,
        bone: Bone::Humerus,
    };
    let s = model.scale as f32;
    let (gh, ejc, el, em) = (m.get("GH"), m.get("EJC"), m.get("EL"), m.get("EM"));
    let head_r = model
        .wraps
        .iter()
        .find(|w| w.kind == WrapKind::Sphere && w.bone == Bone::Humerus)
        .map(|w| w.radius as f32 * 0.92)
        .unwrap_or(0.022 * s);
    let mut out = mesh::sphere(gh, head_r, 16, 24);
    let axis = (ejc - gh).normalize_or(V3::X);
    // Greater tubercle, lateral to the head: lateral is towards EL.
    let lat = ((el - em) - axis * (el - em).dot(axis)).normalize_or(V3::Z);
    out.append(&mesh::sphere(
        gh + axis * head_r * 0.5 + lat * head_r * 0.65,
        head_r * 0.45,
        8,
        12,
    ));
    // Shaft: neck, diaphysis, flaring to the condyles.
    let shaft = [
        gh + axis * head_r * 0.6,
        gh.lerp(ejc, 0.3),
        gh.lerp(ejc, 0.75),
        ejc - axis * 0.012 * s,
    ];
    out.append(&mesh::tube_varying(
        &shaft,
        &[0.014 * s, 0.0105 * s, 0.0095 * s, 0.012 * s],
        SIDES,
    ));
    out.append(&mesh::cylinder(el, em, 0.0105 * s, SIDES));
    out.append(&mesh::sphere(el, 0.009 * s, 8, 12));
    out.append(&mesh::sphere(em, 0.0105 * s, 8, 12));
    out
}

fn forearm(model: &Model) -> Mesh {
    let m = Marks {
        model,
        bone: Bone::Forearm,
    };
    let s = model.scale as f32;
    let (ejc, rs, us, wjc) = (m.get("EJC"), m.get("RS"), m.get("US"), m.get("WJC"));
    let axis = (wjc - ejc).normalize_or(V3::X);
    let radial = ((rs - us) - axis * (rs - us).dot(axis)).normalize_or(V3::Z);
    let mut out = Mesh::default();
    // Ulna: from the olecranon behind the elbow to the ulnar styloid, thinning distally.
    let olecranon = ejc - axis * 0.018 * s - radial * 0.012 * s;
    out.append(&mesh::tube_varying(
        &[olecranon, ejc - radial * 0.012 * s, ejc.lerp(us, 0.5), us],
        &[0.009 * s, 0.008 * s, 0.0055 * s, 0.0045 * s],
        SIDES,
    ));
    // Radius: from its head beside the capitulum to the radial styloid, widening distally.
    let head = ejc + radial * 0.016 * s + axis * 0.008 * s;
    out.append(&mesh::tube_varying(
        &[head, ejc.lerp(rs, 0.5) + radial * 0.004 * s, rs],
        &[0.0065 * s, 0.0055 * s, 0.009 * s],
        SIDES,
    ));
    out.append(&mesh::disc(head, axis, 0.0095 * s, 0.008 * s, SIDES));
    out
}

fn hand(model: &Model) -> Mesh {
    let m = Marks {
        model,
        bone: Bone::Hand,
    };
    let s = model.scale as f32;
    let (wjc, mcp2, mcp5, grip) = (m.get("WJC"), m.get("MCP2"), m.get("MCP5"), m.get("grip"));
    let across = mcp2 - mcp5;
    let forward = (mcp2.lerp(mcp5, 0.5) - wjc).normalize_or(V3::X);
    let palm_n = forward.cross(across).normalize_or(V3::Z);
    // Palm faces the grip.
    let palm_n = if (grip - wjc).dot(palm_n) >= 0.0 {
        palm_n
    } else {
        -palm_n
    };
    let mut out = Mesh::default();
    let palm = [
        wjc + across * 0.3,
        mcp2,
        mcp2.lerp(mcp5, 0.5) + forward * 0.004 * s,
        mcp5,
        wjc - across * 0.3,
    ];
    out.append(&mesh::plate(&palm, palm_n, 0.016 * s));
    // Fingers close round the grip: arcs about the grip point from each knuckle.
    for i in 0..4 {
        let base = mcp2.lerp(mcp5, i as f32 / 3.0);
        let r0 = base - grip;
        let n = r0.cross(forward).normalize_or(V3::Z);
        let length = 0.085 * s * [1.0, 1.05, 0.95, 0.75][i];
        let radius = r0.length().max(0.01 * s);
        let sweep = (length / radius).min(4.4);
        let pts: Vec<V3> = (0..=8)
            .map(|k| {
                let a = sweep * k as f32 / 8.0;
                let rot = glam::Quat::from_axis_angle(n, -a);
                grip + rot * r0
            })
            .collect();
        // Orient the sweep so the fingers first go forwards.
        let pts = if (pts[1] - pts[0]).dot(forward) >= 0.0 {
            pts
        } else {
            (0..=8)
                .map(|k| {
                    let a = sweep * k as f32 / 8.0;
                    grip + glam::Quat::from_axis_angle(n, a) * r0
                })
                .collect()
        };
        out.append(&mesh::tube(&pts, 0.0075 * s, 8));
    }
    // Thumb: from the radial side of the wrist across the front of the grip.
    let thumb_base = wjc + across * 0.45 + forward * 0.01 * s;
    let thumb = [
        thumb_base,
        thumb_base.lerp(grip, 0.5) + across * 0.2,
        grip + across * 0.35 + palm_n * 0.018 * s,
    ];
    out.append(&mesh::tube(&thumb, 0.008 * s, 8));
    out
}
