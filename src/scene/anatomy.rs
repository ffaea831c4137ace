//! The anatomical bone meshes (derived from the DAS4 meshes, `assets/model/bones.slbm`) as scene
//! meshes for a subject: each part scaled by the model's uniform factor, exactly as its
//! landmarks are (docs/model.md §4.2), and merged per bone; the context parts (skull, jaw)
//! kept apart so that the scene can mute them.
//!
//! In: the scaled [`Model`] and a [`BoneMeshAsset`]. Out: per bone, one [`Mesh`] in the bone's
//! frame [m], and the context meshes.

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

/// Meshes by bone, each in its bone's frame [m].
pub type BoneMeshList = Vec<(Bone, Mesh)>;

/// The anatomical meshes of `model`'s subject: (per bone, context parts), each in its bone's
/// frame [m].
pub fn anatomical_meshes(model: &Model, asset: &BoneMeshAsset) -> (BoneMeshList, BoneMeshList) {
    let scale = Mat4::from_scale(V3::splat(model.scale as f32));
    let mut bones = Vec::new();
    for bone in Bone::ALL {
        let mut mesh = Mesh::default();
        for part in asset.parts_of(bone).filter(|p| !p.context) {
            mesh.append(&to_mesh(part));
        }
        if !mesh.indices.is_empty() {
            bones.push((bone, mesh.transformed(&scale)));
        }
    }
    let context = asset
        .parts
        .iter()
        .filter(|p| p.context)
        .map(|p| (p.bone, to_mesh(p).transformed(&scale)))
        .collect();
    (bones, context)
}

fn to_mesh(part: &BonePart) -> Mesh {
    Mesh {
        positions: part.positions.clone(),
        normals: part.normals.clone(),
        indices: part.indices.clone(),
    }
}
