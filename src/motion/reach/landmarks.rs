//! Landmark trajectories of a synthesized trial: the model posed frame by frame, written under
//! the names a motion file uses (docs/model.md §2.3), so that a synthesized trial and a re-read one
//! go through the same pipeline.
//!
//! In: a [`Model`] and the postures. Out: a [`Motion`].

use std::collections::BTreeMap;

use crate::math::Vec3;
use crate::model::asset::Bone;
use crate::model::geometry::{Model, Posture};
use crate::motion::Motion;

/// Landmarks written for each posture (model name → motion name).
pub const MOTION_LANDMARKS: [(Bone, &str, &str); 17] = [
    (Bone::Thorax, "IJ", "IJ"),
    (Bone::Thorax, "PX", "PX"),
    (Bone::Thorax, "C7", "C7"),
    (Bone::Thorax, "T8", "T8"),
    (Bone::Thorax, "L5S1", "L5S1"),
    (Bone::Thorax, "SCJ", "SCJ"),
    (Bone::Scapula, "ACJ", "AC"),
    (Bone::Scapula, "GH", "HHC"),
    (Bone::Humerus, "EL", "EL"),
    (Bone::Humerus, "EM", "EM"),
    (Bone::Humerus, "EJC", "EJC"),
    (Bone::Forearm, "RS", "RS"),
    (Bone::Forearm, "US", "US"),
    (Bone::Forearm, "WJC", "WJC"),
    (Bone::Hand, "grip", "grip"),
    (Bone::Hand, "MCP2", "MCP2"),
    (Bone::Hand, "MCP5", "MCP5"),
];

/// Landmark trajectories of the model posed frame by frame.
pub fn landmark_motion(
    model: &Model,
    postures: &[Posture],
    sample_rate_hz: f64,
    source: &str,
) -> Motion {
    let mut landmarks: BTreeMap<String, Vec<Vec3>> = BTreeMap::new();
    // Rest and hold frames repeat one posture: pose it once.
    let mut last: Option<(Posture, crate::model::geometry::BonePoses)> = None;
    for p in postures {
        let poses = match &last {
            Some((q, poses)) if q == p => poses.clone(),
            _ => model.pose(p).0,
        };
        for (bone, name, out) in MOTION_LANDMARKS {
            let local = model.landmark(bone, name).unwrap_or_default();
            landmarks
                .entry(out.to_string())
                .or_default()
                .push(poses.get(bone).apply(&local));
        }
        last = Some((*p, poses));
    }
    Motion {
        source: source.to_string(),
        sample_rate_hz,
        times_s: (0..postures.len())
            .map(|i| i as f64 / sample_rate_hz)
            .collect(),
        landmarks,
    }
}
