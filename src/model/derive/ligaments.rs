//! The scapulothoracic contact points and the ligaments (docs/model.md §4.6), placed by anatomy on
//! the reference bones (estimated) and inactive in the optimisation.
//!
//! In: the [`Skeleton`] and the elements (the supraspinatus insertion). Out: the asset's
//! contacts and ligaments, points in their bones' frames [m].

use super::frames::Skeleton;
use super::round::r3;
use crate::math::Vec3;
use crate::model::asset::{Attachment, Bone, ContactDef, ElementDef, LigamentDef};

/// The superior and inferior scapulothoracic contacts: the superior angle and AI.
pub(super) fn scapulothoracic(body: &Skeleton) -> Vec<ContactDef> {
    vec![
        ContactDef {
            name: "superior".into(),
            point: r3(&body.frames.scapula_point(&body.scapula.sa)),
        },
        ContactDef {
            name: "inferior".into(),
            point: r3(&body.frames.scapula_point(&body.scapula.ai)),
        },
    ]
}

/// The conoid, trapezoid and coracohumeral ligaments.
pub(super) fn ligaments(body: &Skeleton, elements: &[ElementDef]) -> Vec<LigamentDef> {
    let lc = body.frames.clavicle_point(&body.ac_in_clavicle).x;
    let coracoid_s = body.frames.scapula_point(&body.scapula.coracoid);
    let acj_s = Vec3::zeros();
    // The supraspinatus (element 29) insertion.
    let supra_insertion = elements
        .get(28)
        .and_then(|e| e.path.last())
        .map(|a| a.point)
        .unwrap_or([0.0; 3]);
    vec![
        LigamentDef {
            name: "conoid".into(),
            path: vec![
                Attachment {
                    bone: Bone::Clavicle,
                    point: r3(&Vec3::new(0.80 * lc, -0.010, -0.008)),
                },
                Attachment {
                    bone: Bone::Scapula,
                    point: r3(&(coracoid_s * 0.7 + acj_s * 0.3)),
                },
            ],
            provenance: "estimated by anatomy: conoid tubercle (80 % of the clavicle, posterior-inferior) to the coracoid base".into(),
        },
        LigamentDef {
            name: "trapezoid".into(),
            path: vec![
                Attachment {
                    bone: Bone::Clavicle,
                    point: r3(&Vec3::new(0.88 * lc, 0.0, -0.008)),
                },
                Attachment {
                    bone: Bone::Scapula,
                    point: r3(&(coracoid_s * 0.5 + acj_s * 0.5)),
                },
            ],
            provenance: "estimated by anatomy: trapezoid line (88 % of the clavicle, inferior) to the upper coracoid".into(),
        },
        LigamentDef {
            name: "coracohumeral".into(),
            path: vec![
                Attachment {
                    bone: Bone::Scapula,
                    point: r3(&(coracoid_s * 0.7 + acj_s * 0.3)),
                },
                Attachment {
                    bone: Bone::Humerus,
                    point: supra_insertion,
                },
            ],
            provenance: "estimated by anatomy: coracoid base to the greater tuberosity (supraspinatus insertion)".into(),
        },
    ]
}
