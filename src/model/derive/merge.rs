//! Merging DAS4 muscle elements into one Dickerson element (docs/model.md §10): the members' paths
//! moved into the segment frames, oriented proximal → distal, and averaged point by point with
//! their maximum isometric forces as weights.
//!
//! In: the members' names, the DAS4 elements, the [`Frames`]. Out: the merged path, the summed
//! force [N] and a provenance line.

use std::collections::BTreeMap;
use std::path::Path;

use super::error::{err, DeriveError};
use super::frames::Frames;
use super::reference::DasElement;
use super::round::r3;
use crate::math::Vec3;
use crate::model::asset::{Attachment, Bone};

/// A member element's path: (bone, point in bone frame) from origin to insertion.
type MemberPath = Vec<(Bone, Vec3)>;

/// A merged element: its path, ΣFmax [N] and where it came from.
pub(super) struct Merged {
    pub path: Vec<Attachment>,
    pub fmax_sum: f64,
    pub provenance: String,
}

/// Merge the DAS4 elements `members` into the element `name`; `muscles_path` names
/// `muscles.csv` in messages.
pub(super) fn merge_members(
    name: &str,
    members: &[String],
    das_elements: &BTreeMap<String, DasElement>,
    frames: &Frames,
    muscles_path: &Path,
) -> Result<Merged, DeriveError> {
    let mut group = Vec::new();
    for mname in members {
        let e = das_elements.get(mname).ok_or_else(|| {
            err(
                muscles_path,
                format!("element {mname} (for {name}) missing"),
            )
        })?;
        let mut pts = Vec::new();
        for (body, p) in &e.path {
            let (bone, q) = frames
                .to_bone(body, p)
                .ok_or_else(|| err(muscles_path, format!("{mname}: unknown body {body}")))?;
            pts.push((bone, q));
        }
        // Orient proximal → distal.
        if pts.first().map(|x| x.0) > pts.last().map(|x| x.0) {
            pts.reverse();
        }
        group.push((e.fmax, pts));
    }
    let fsum: f64 = group.iter().map(|g| g.0).sum();
    let path = centroid_path(&group).ok_or_else(|| {
        err(
            muscles_path,
            format!("{name}: members start or end on different bones"),
        )
    })?;
    Ok(Merged {
        path,
        fmax_sum: fsum,
        provenance: format!(
            "DAS4 {} (force-weighted centroids; ΣFmax = {fsum} N)",
            members.join(" ")
        ),
    })
}

/// Force-weighted centroid of each path point over a group's members. Via points are kept
/// only when every member has the same number of points on the same bones.
fn centroid_path(group: &[(f64, MemberPath)]) -> Option<Vec<Attachment>> {
    let first_bone = group.first()?.1.first()?.0;
    let last_bone = group.first()?.1.last()?.0;
    if group.iter().any(|(_, p)| {
        p.first().map(|x| x.0) != Some(first_bone) || p.last().map(|x| x.0) != Some(last_bone)
    }) {
        return None;
    }
    let same_shape = group.iter().all(|(_, p)| {
        p.len() == group[0].1.len() && p.iter().zip(&group[0].1).all(|(a, b)| a.0 == b.0)
    });
    let wsum: f64 = group.iter().map(|g| g.0).sum();
    let avg = |idx: &dyn Fn(&MemberPath) -> Vec3| -> Vec3 {
        group.iter().map(|(f, p)| idx(p) * *f).sum::<Vec3>() / wsum
    };
    let mut out = vec![Attachment {
        bone: first_bone,
        point: r3(&avg(&|p| p[0].1)),
    }];
    if same_shape {
        for k in 1..group[0].1.len() - 1 {
            out.push(Attachment {
                bone: group[0].1[k].0,
                point: r3(&avg(&|p| p[k].1)),
            });
        }
    }
    out.push(Attachment {
        bone: last_bone,
        point: r3(&avg(&|p| p[p.len() - 1].1)),
    });
    Some(out)
}
