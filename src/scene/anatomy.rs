//! The anatomical bone meshes (derived from the DAS4 meshes, `assets/model/bones.slbm`) as scene
//! meshes for a subject: each part scaled by the model's uniform factor, exactly as its
//! landmarks are (docs/model.md §4.2), and merged per bone; the context parts (skull, jaw, and
//! the left half of the thorax) kept apart so that the scene can mute them.
//!
//! In: the scaled [`Model`] and a [`BoneMeshAsset`]. Out: per bone, one [`Mesh`] in the bone's
//! frame \[m\], and the context meshes.

use glam::{Mat4, Vec3 as V3};

use super::mesh::Mesh;
use crate::model::asset::Bone;
use crate::model::bone_mesh::{BoneMeshAsset, BonePart};
use crate::model::geometry::Model;

/// Which bone meshes a view draws.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BoneStyle {
    /// The meshes derived from the DAS4 bone meshes (the default).
    #[default]
    Anatomical,
    /// The procedural shapes built from the model's landmarks (the fallback).
    Procedural,
}

impl BoneStyle {
    /// Both, default first.
    pub const ALL: [BoneStyle; 2] = [BoneStyle::Anatomical, BoneStyle::Procedural];

    /// The name used on the command line and in menus.
    pub fn name(self) -> &'static str {
        match self {
            BoneStyle::Anatomical => "anatomical",
            BoneStyle::Procedural => "procedural",
        }
    }
}

/// Meshes by bone, each in its bone's frame \[m\].
pub type BoneMeshList = Vec<(Bone, Mesh)>;

/// The anatomical meshes of `model`'s subject: (per bone, context parts), each in its bone's
/// frame \[m\].
pub fn anatomical_meshes(model: &Model, asset: &BoneMeshAsset) -> (BoneMeshList, BoneMeshList) {
    let scale = Mat4::from_scale(V3::splat(model.scale as f32));
    let mut bones = Vec::new();
    let mut context_of_bones = Vec::new();
    for bone in Bone::ALL {
        let mut mesh = Mesh::default();
        for part in asset.parts_of(bone).filter(|p| !p.context) {
            mesh.append(&to_mesh(part));
        }
        if mesh.indices.is_empty() {
            continue;
        }
        let mesh = mesh.transformed(&scale);
        if bone == Bone::Thorax {
            // The left half of the ribcage and spine is context too, so that the right
            // shoulder stands out in front of it.
            // The thorax frame's origin is the right SC joint; the midline passes through IJ.
            let midline = model
                .landmark(Bone::Thorax, "IJ")
                .map_or(0.0, |p| p.x as f32);
            let (right, left) = split_at_midline(&mesh, midline);
            bones.push((bone, right));
            context_of_bones.push((bone, left));
        } else {
            bones.push((bone, mesh));
        }
    }
    let context = asset
        .parts
        .iter()
        .filter(|p| p.context)
        .map(|p| (p.bone, to_mesh(p).transformed(&scale)))
        .chain(context_of_bones)
        .collect();
    (bones, context)
}

/// A mesh cut at the midsagittal plane x = `midline` of its frame (+x is the subject's right,
/// docs/model.md §1): (the triangles whose centre lies right of it, those left of it).
pub fn split_at_midline(mesh: &Mesh, midline: f32) -> (Mesh, Mesh) {
    let mut halves = [Mesh::default(), Mesh::default()];
    let mut maps = [
        vec![u32::MAX; mesh.positions.len()],
        vec![u32::MAX; mesh.positions.len()],
    ];
    for tri in mesh.indices.chunks_exact(3) {
        let x: f32 = tri
            .iter()
            .filter_map(|&i| mesh.positions.get(i as usize))
            .map(|p| p[0])
            .sum();
        let side = usize::from(x < 3.0 * midline);
        let (half, map) = (&mut halves[side], &mut maps[side]);
        for &i in tri {
            let i = i as usize;
            let (Some(p), Some(n)) = (mesh.positions.get(i), mesh.normals.get(i)) else {
                continue;
            };
            if map[i] == u32::MAX {
                map[i] = half.positions.len() as u32;
                half.positions.push(*p);
                half.normals.push(*n);
            }
            half.indices.push(map[i]);
        }
    }
    let [right, left] = halves;
    (right, left)
}

fn to_mesh(part: &BonePart) -> Mesh {
    Mesh {
        positions: part.positions.clone(),
        normals: part.normals.clone(),
        indices: part.indices.clone(),
    }
}
