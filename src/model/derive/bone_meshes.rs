//! The anatomical bone meshes (`assets/model/bones.slbm`, format in [`crate::model::bone_mesh`])
//! from the DAS4 meshes (`das4-aberdeen/Geometry/*.vtp`, Chadwick et al. 2014, MIT): each
//! mesh moved from its DAS4 body (through the mesh's offset frame in `das4_v4.osim` and, for
//! the hand bones, the DAS4 joint chain at zero angles) into the model's segment frame of the
//! reference body (the same [`Frames`] the landmarks and attachments go through), welded,
//! simplified with meshoptimizer's quadric-error simplifier (Garland & Heckbert 1997; the
//! `meshopt` crate, linked only by the `derive` feature), re-oriented outwards, given smooth
//! area-weighted normals and reordered for the vertex cache.
//!
//! In: the reference paths, the DAS4 joints and the reference body's [`Frames`]. Out: a
//! [`BoneMeshAsset`] of about 40k triangles (the budget is 60k).
//!
//! The radius and the ulna are fixed to the model's one forearm body at the DAS4 zero angles
//! (forearm in supination): the model has no pronation (docs/model.md §4.1), so the two bones
//! never cross. The hand's 27 bones are merged into one mesh fixed to the hand, fingers
//! straight (DAS4 zero angles).

use std::collections::BTreeMap;

use super::error::{err, DeriveError};
use super::frames::Frames;
use super::reference::{Joint, ReferencePaths};
use crate::math::{rot_x, rot_y, rot_z, Rot, Vec3};
use crate::model::asset::Bone;
use crate::model::bone_mesh::{BoneMeshAsset, BonePart};
use crate::model::vtp::read_vtp;
use crate::textfile::{read_text, Comments, Table, TableFormat};

/// One part of the asset: which DAS4 meshes, which bone, and its triangle budget.
struct PartSpec {
    name: &'static str,
    bone: Bone,
    /// Context (skull, jaw): drawn muted.
    context: bool,
    /// The DAS4 mesh files; `None`: every mesh of the hand's DAS4 bodies.
    files: Option<&'static [&'static str]>,
    /// At most this many triangles after simplification (a part under it is kept whole).
    max_triangles: usize,
}

/// The parts and their budgets (**Decision**, documented in assets/model/README.md): the
/// shoulder and arm bones are kept whole (DAS4 ships them with 350–1500 triangles each), the
/// spine and the hand (27 bones, 131k triangles) are simplified.
const PARTS: [PartSpec; 10] = [
    PartSpec {
        name: "ribs",
        bone: Bone::Thorax,
        context: false,
        files: Some(&["ground_ribs.vtp"]),
        max_triangles: 6000,
    },
    PartSpec {
        name: "spine",
        bone: Bone::Thorax,
        context: false,
        files: Some(&["ground_spine.vtp"]),
        max_triangles: 6000,
    },
    PartSpec {
        name: "skull",
        bone: Bone::Thorax,
        context: true,
        files: Some(&["ground_skull.vtp"]),
        max_triangles: 4000,
    },
    PartSpec {
        name: "jaw",
        bone: Bone::Thorax,
        context: true,
        files: Some(&["ground_jaw.vtp"]),
        max_triangles: 2000,
    },
    PartSpec {
        name: "clavicle",
        bone: Bone::Clavicle,
        context: false,
        files: Some(&["rclavicle.vtp"]),
        max_triangles: 4000,
    },
    PartSpec {
        name: "scapula",
        bone: Bone::Scapula,
        context: false,
        files: Some(&["rscapula.vtp"]),
        max_triangles: 4000,
    },
    PartSpec {
        name: "humerus",
        bone: Bone::Humerus,
        context: false,
        files: Some(&["rhumerus.vtp"]),
        max_triangles: 4000,
    },
    PartSpec {
        name: "ulna",
        bone: Bone::Forearm,
        context: false,
        files: Some(&["rulna.vtp"]),
        max_triangles: 4000,
    },
    PartSpec {
        name: "radius",
        bone: Bone::Forearm,
        context: false,
        files: Some(&["rradius.vtp"]),
        max_triangles: 4000,
    },
    PartSpec {
        name: "hand",
        bone: Bone::Hand,
        context: false,
        files: None,
        max_triangles: 16000,
    },
];

/// The DAS4 bodies of the arm and trunk; every other body carrying a mesh is a hand bone.
const ARM_BODIES: [&str; 6] = [
    "thorax",
    "clavicle_r",
    "scapula_r",
    "humerus_r",
    "ulna_r",
    "radius_r",
];

/// The simplifier's error bound, relative to each mesh's extent.
const TARGET_ERROR: f32 = 0.01;

/// A mesh's placement in its body: p_body = translation + R_xyz(orientation) · p_mesh.
#[derive(Clone, Copy)]
struct Offset {
    translation: Vec3,
    rotation: Rot,
}

/// Body-fixed x-y-z rotation, as OpenSim writes `orientation`.
fn xyz(o: &Vec3) -> Rot {
    rot_x(o.x) * rot_y(o.y) * rot_z(o.z)
}

/// Derive every part.
pub(super) fn bone_meshes(
    paths: &ReferencePaths,
    joints: &BTreeMap<String, Joint>,
    frames: &Frames,
    acj_in_clavicle: &Vec3,
) -> Result<BoneMeshAsset, DeriveError> {
    let mesh_body = read_mesh_bodies(&paths.bodies)?;
    let offsets = read_offsets(&paths.osim)?;
    let mut parts = Vec::new();
    for spec in &PARTS {
        let files: Vec<&str> = match spec.files {
            Some(f) => f.to_vec(),
            None => mesh_body
                .iter()
                .filter(|(_, b)| !ARM_BODIES.contains(&b.as_str()))
                .map(|(f, _)| f.as_str())
                .collect(),
        };
        let mut sources = Vec::new();
        for file in &files {
            let body = mesh_body
                .get(*file)
                .ok_or_else(|| err(&paths.bodies, format!("no body lists mesh {file}")))?;
            let offset = offsets.get(*file).copied().unwrap_or(Offset {
                translation: Vec3::zeros(),
                rotation: Rot::identity(),
            });
            let place = |p: &Vec3| -> Option<Vec3> {
                let in_body = offset.translation + offset.rotation * p;
                to_segment(frames, joints, body, &in_body)
            };
            let vtp = read_vtp(&paths.geometry.join(file))?;
            let positions = vtp
                .vertices
                .iter()
                .map(|p| place(p).map(|q| [q.x as f32, q.y as f32, q.z as f32]))
                .collect::<Option<Vec<_>>>()
                .ok_or_else(|| {
                    err(
                        &paths.joints,
                        format!("body {body} of {file} is not below the radius"),
                    )
                })?;
            let positions = if spec.bone == Bone::Clavicle {
                fit_clavicle(&positions, acj_in_clavicle)
            } else {
                positions
            };
            let indices: Vec<u32> = vtp.triangles.iter().flatten().copied().collect();
            sources.push((positions, indices));
        }
        let total: usize = sources.iter().map(|(_, i)| i.len() / 3).sum();
        let ratio = (spec.max_triangles as f64 / total.max(1) as f64).min(1.0);
        let mut part = BonePart {
            name: spec.name.into(),
            bone: spec.bone,
            context: spec.context,
            positions: Vec::new(),
            normals: Vec::new(),
            indices: Vec::new(),
        };
        for (positions, indices) in sources {
            let (positions, indices) = weld(&positions, &indices);
            let target = ((indices.len() / 3) as f64 * ratio).round() as usize * 3;
            let indices = if target < indices.len() {
                meshopt::simplify_decoder(
                    &indices,
                    &positions,
                    target,
                    TARGET_ERROR,
                    meshopt::SimplifyOptions::None,
                    None,
                )
            } else {
                indices
            };
            append(&mut part, finish(&positions, indices));
        }
        parts.push(part);
    }
    Ok(BoneMeshAsset { parts })
}

/// The DAS4 clavicle mesh (clavicle frame: SCJ at the origin, ACJ on +x) ends 24 mm short of
/// the das3 AC centre and 11 mm from the das3 SC centre (the mesh runs from the DAS4 clavicle
/// origin, 0.159 m long: the das3 SC–AC distance is 0.1575 m). **Decision**: move it rigidly so
/// that its medial and lateral ends (the centroids of the vertices within 8 mm of either
/// extreme along +x) are centred on SCJ–ACJ with their axis along it; the joint centres then
/// lie inside its articular ends, and the clavicular attachments stay where the data put them.
fn fit_clavicle(positions: &[[f32; 3]], acj: &Vec3) -> Vec<[f32; 3]> {
    let pts: Vec<Vec3> = positions
        .iter()
        .map(|p| Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect();
    let (lo, hi) = pts
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.x), hi.max(p.x))
        });
    let centroid = |keep: &dyn Fn(&Vec3) -> bool| -> Vec3 {
        let sel: Vec<&Vec3> = pts.iter().filter(|p| keep(p)).collect();
        sel.iter().copied().sum::<Vec3>() / sel.len().max(1) as f64
    };
    let medial = centroid(&|p| p.x < lo + 0.008);
    let lateral = centroid(&|p| p.x > hi - 0.008);
    let rot = nalgebra::Rotation3::rotation_between(&(lateral - medial), acj)
        .unwrap_or_else(nalgebra::Rotation3::identity);
    let (from, to) = (0.5 * (medial + lateral), 0.5 * acj);
    pts.iter()
        .map(|p| {
            let q = to + rot * (p - from);
            [q.x as f32, q.y as f32, q.z as f32]
        })
        .collect()
}

/// A point of a DAS4 body → the model's segment frame (hand bones: up their joint chain to the
/// radius, then as a radius point, into the hand's frame, which is the forearm's at zero hand
/// rotation).
fn to_segment(
    frames: &Frames,
    joints: &BTreeMap<String, Joint>,
    body: &str,
    p: &Vec3,
) -> Option<Vec3> {
    if let Some((_, q)) = frames.to_bone(body, p) {
        return Some(q);
    }
    let (mut body, mut p) = (body.to_string(), *p);
    for _ in 0..8 {
        let j = joints.values().find(|j| j.child_body == body)?;
        p = j.parent_translation + xyz(&j.parent_orientation_xyz) * p;
        body = j.parent_body.clone();
        if body == "radius_r" {
            return frames.to_bone("radius_r", &p).map(|(_, q)| q);
        }
    }
    None
}

/// Merge exactly coincident vertices (the simplifier and the smooth normals need a connected
/// mesh) and drop unused ones.
fn weld(positions: &[[f32; 3]], indices: &[u32]) -> (Vec<[f32; 3]>, Vec<u32>) {
    let (count, remap) = meshopt::generate_vertex_remap(positions, Some(indices));
    (
        meshopt::remap_vertex_buffer(positions, count, &remap),
        meshopt::remap_index_buffer(Some(indices), count, &remap),
    )
}

/// Orient outwards (positive enclosed volume), compute smooth normals, reorder for the vertex
/// cache and drop unused vertices.
fn finish(positions: &[[f32; 3]], mut indices: Vec<u32>) -> BonePart {
    let p = |i: u32| {
        Vec3::new(
            positions[i as usize][0] as f64,
            positions[i as usize][1] as f64,
            positions[i as usize][2] as f64,
        )
    };
    let volume: f64 = indices
        .chunks_exact(3)
        .map(|t| p(t[0]).dot(&p(t[1]).cross(&p(t[2]))))
        .sum();
    if volume < 0.0 {
        for t in indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
    }
    let mut indices = meshopt::optimize_vertex_cache(&indices, positions.len());
    let positions = meshopt::optimize_vertex_fetch(&mut indices, positions);
    let mut normals = vec![Vec3::zeros(); positions.len()];
    let q = |i: u32| {
        let a = positions[i as usize];
        Vec3::new(a[0] as f64, a[1] as f64, a[2] as f64)
    };
    for t in indices.chunks_exact(3) {
        let n = (q(t[1]) - q(t[0])).cross(&(q(t[2]) - q(t[0])));
        for &i in t {
            normals[i as usize] += n;
        }
    }
    let normals = normals
        .iter()
        .map(|n| {
            let u = n.try_normalize(1e-30).unwrap_or(Vec3::z());
            [u.x as f32, u.y as f32, u.z as f32]
        })
        .collect();
    BonePart {
        name: String::new(),
        bone: Bone::Thorax,
        context: false,
        positions,
        normals,
        indices,
    }
}

/// Append `b`'s mesh to `a`'s.
fn append(a: &mut BonePart, b: BonePart) {
    let base = a.positions.len() as u32;
    a.positions.extend(b.positions);
    a.normals.extend(b.normals);
    a.indices.extend(b.indices.iter().map(|i| i + base));
}

/// DAS4 `bodies.csv`: mesh file → the body it is attached to.
fn read_mesh_bodies(path: &std::path::Path) -> Result<BTreeMap<String, String>, DeriveError> {
    const FORMAT: TableFormat = TableFormat {
        what: "DAS4 bodies table",
        delimiter: ',',
        comments: Comments::None,
        quotes: true,
        header_rule: "the first line must name the columns",
    };
    let text = read_text(path, FORMAT.what)?;
    let table = Table::parse(&text, &path.display().to_string(), FORMAT)?;
    let mut out = BTreeMap::new();
    for row in table.rows() {
        let row = row?;
        let body = row.text("body")?.to_string();
        for mesh in row.text("meshes")?.split_whitespace() {
            out.insert(mesh.to_string(), body.clone());
        }
    }
    Ok(out)
}

/// The meshes' offset frames in `das4_v4.osim` (`PhysicalOffsetFrame`s holding a `Mesh`):
/// mesh file → offset. Meshes attached to the body directly have none.
fn read_offsets(path: &std::path::Path) -> Result<BTreeMap<String, Offset>, DeriveError> {
    let text = read_text(path, "DAS4 model file")?;
    let between = |s: &str, open: &str, close: &str| -> Option<String> {
        let a = s.find(open)? + open.len();
        let b = s[a..].find(close)? + a;
        Some(s[a..b].trim().to_string())
    };
    let three = |s: Option<String>, what: &str| -> Result<Vec3, DeriveError> {
        let v: Vec<f64> = s
            .as_deref()
            .unwrap_or("")
            .split_whitespace()
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| err(path, format!("offset frame {what} is not three numbers")))?;
        match v[..] {
            [x, y, z] => Ok(Vec3::new(x, y, z)),
            _ => Err(err(
                path,
                format!("offset frame {what} is not three numbers"),
            )),
        }
    };
    let mut out = BTreeMap::new();
    for block in text.split("<PhysicalOffsetFrame").skip(1) {
        let block = &block[..block.find("</PhysicalOffsetFrame>").unwrap_or(block.len())];
        let Some(mesh) = between(block, "<mesh_file>", "</mesh_file>") else {
            continue;
        };
        let translation = three(
            between(block, "<translation>", "</translation>"),
            "translation",
        )?;
        let orientation = three(
            between(block, "<orientation>", "</orientation>"),
            "orientation",
        )?;
        out.insert(
            mesh,
            Offset {
                translation,
                rotation: xyz(&orientation),
            },
        );
    }
    Ok(out)
}
