//! What the geometry model is made of, scaled to a subject: muscle elements, wrapping
//! surfaces, bone poses, and the ribcage adjustment of a frame.
//!
//! In: the asset's figures scaled by [`super::Model::new`]. Out: the types the chain and the
//! paths share.

use crate::math::{Pose, Vec3};
use crate::model::asset::{Bone, WrapKind};
use crate::model::wrap::Winding;

/// One muscle element, scaled to the subject.
#[derive(Clone, Debug)]
pub struct Element {
    /// Appendix F number.
    pub number: usize,
    /// Appendix F name.
    pub name: String,
    /// PCSA \[cm²\] (not scaled: strength scaling lives in the bounds).
    pub pcsa_cm2: f64,
    /// Attachments (bone, point in bone frame \[m\]), proximal → distal.
    pub path: Vec<(Bone, Vec3)>,
    /// Its wrapping surface, if any.
    pub wrap: Option<ElementWrap>,
}

/// How an element wraps (docs/model.md §4.5.4).
#[derive(Clone, Copy, Debug)]
pub struct ElementWrap {
    /// Index into [`super::Model::wraps`].
    pub surface: usize,
    /// Designated side, unit, in the wrap bone's frame.
    pub side: Vec3,
    /// For a cylinder: the sense round the axis, fixed once at the reference posture as the
    /// one whose arc faces `side` there; `None` for a sphere.
    pub winding: Option<Winding>,
}

/// A wrapping surface, scaled.
#[derive(Clone, Debug)]
pub struct WrapSurface {
    /// Name from the asset.
    pub name: String,
    /// Sphere or cylinder.
    pub kind: WrapKind,
    /// Carrying bone.
    pub bone: Bone,
    /// Centre or axis point \[m\], bone frame.
    pub centre: Vec3,
    /// Unit axis (cylinders), bone frame.
    pub axis: Vec3,
    /// Radius \[m\].
    pub radius: f64,
    /// Half its length along the axis \[m\], centred on `centre` (cylinders; infinite if the
    /// asset gives no length).
    pub half_length: f64,
}

/// How the scapula was moved to satisfy the ribcage constraint.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RibcageAdjustment {
    /// Change of the scapular Euler angles [α, β, γ] \[rad\].
    pub delta: [f64; 3],
    /// True if the constraint could not be met within ±30° per angle.
    pub unresolved: bool,
}

/// lab_from_bone for every bone, indexed by [`Bone::index`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BonePoses {
    /// Poses in [`Bone::ALL`] order.
    pub lab_from: [Pose; 6],
}

impl BonePoses {
    /// The pose of one bone.
    pub fn get(&self, b: Bone) -> &Pose {
        &self.lab_from[b.index()]
    }
}
