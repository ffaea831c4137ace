//! The geometry model (docs/model.md §1, §2.1, §4): the model asset, subject scaling, shoulder
//! rhythm, posture, muscle paths with wrapping, moment arms and the force-on-bodies rule.

pub mod asset;
pub mod bone_mesh;
#[cfg(feature = "derive")]
pub mod derive;
pub mod geometry;
pub mod population;
pub mod rhythm;
pub mod subject;
pub mod vtp;
pub mod wrap;

pub use asset::{Bone, ModelAsset};
pub use geometry::{GeometryFrame, Model, Posture};
