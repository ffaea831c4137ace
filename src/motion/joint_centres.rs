//! Joint centres a marker set does not give directly (docs/model.md §2.3).
//!
//! In: a [`Motion`] with the acromion (`AC`) and the thorax landmarks, and the [`Model`] scaled
//! to the subject. Out: the same motion with `HHC` added.
//!
//! **Decision** (the dissertation's regression is not published openly): the glenohumeral
//! centre keeps the offset from the acromioclavicular joint that the model itself has with the
//! arm hanging, expressed in the sternum frame. The sternum frame comes from SCJ (or IJ), C7 and
//! L5/S1 as docs/model.md §4.1 says; without L5/S1 the lab vertical stands in for the trunk axis
//! (an upright seated subject), and this is reported.

use crate::math::{Rot, Vec3};
use crate::model::asset::Bone;
use crate::model::geometry::{Model, Posture};
use crate::motion::{Motion, MotionError};

/// What [`add_hhc`] did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum HhcSource {
    /// The motion had HHC already.
    Given,
    /// Estimated from AC and the sternum frame built from these landmarks.
    Estimated {
        /// Landmarks used for the sternum frame.
        frame_from: Vec<String>,
        /// True when the lab vertical replaced the missing L5/S1.
        lab_vertical: bool,
    },
}

/// The sternum frame (docs/model.md §4.1) from its origin (SCJ or IJ), C7 and L5/S1 (lab vertical
/// without it): z cranial along L5/S1 → C7, y anterior from the spine to the sternum made
/// perpendicular to z, x = y × z (right). `None` when the points are degenerate.
pub fn sternum_frame(origin: &Vec3, c7: &Vec3, l5: Option<&Vec3>) -> Option<Rot> {
    let z = match l5 {
        Some(l5) => (c7 - l5).try_normalize(1e-9)?,
        None => Vec3::z(),
    };
    let v = origin - c7;
    let y = (v - z * v.dot(&z)).try_normalize(1e-9)?;
    let x = y.cross(&z);
    Some(Rot::from_columns(&[x, y, z]))
}

/// Add `HHC` to `motion` when it is missing (module docs).
pub fn add_hhc(motion: &mut Motion, model: &Model) -> Result<HhcSource, MotionError> {
    if motion.landmarks.contains_key("HHC") {
        return Ok(HhcSource::Given);
    }
    let missing = |what: &str| MotionError::MissingLandmark {
        file: motion.source.clone(),
        landmark: "HHC".into(),
        looked_for: format!("\"HHC\", \"GH\" (a marker), or {what} to estimate it from"),
    };
    let ac = motion
        .landmarks
        .get("AC")
        .ok_or_else(|| missing("the acromion (AC)"))?;
    // IJ first: the frame's directions need a midline point (SCJ is the right joint).
    let (origin_name, origin) = match (motion.landmarks.get("IJ"), motion.landmarks.get("SCJ")) {
        (Some(i), _) => ("IJ", i),
        (None, Some(s)) => ("SCJ", s),
        _ => return Err(missing("SCJ or IJ with C7")),
    };
    let c7 = motion
        .landmarks
        .get("C7")
        .ok_or_else(|| missing("C7 with SCJ or IJ"))?;
    let l5 = motion.landmarks.get("L5S1");
    // The model's own offset, hanging arm, in its sternum frame.
    let (poses, _, _) = model.pose(&Posture::hanging());
    let th = poses.get(Bone::Thorax);
    let lm = |b: Bone, n: &str| {
        poses
            .get(b)
            .apply(&model.landmark(b, n).unwrap_or_default())
    };
    let m_origin = if origin_name == "SCJ" {
        lm(Bone::Thorax, "SCJ")
    } else {
        lm(Bone::Thorax, "IJ")
    };
    let m_frame = sternum_frame(
        &m_origin,
        &lm(Bone::Thorax, "C7"),
        Some(&lm(Bone::Thorax, "L5S1")),
    )
    .unwrap_or(th.rot);
    let offset = m_frame.transpose() * (poses.get(Bone::Humerus).origin - lm(Bone::Scapula, "ACJ"));
    let mut hhc = Vec::with_capacity(motion.len());
    for i in 0..motion.len() {
        let r = sternum_frame(&origin[i], &c7[i], l5.map(|l| &l[i])).ok_or_else(|| MotionError::Invalid {
            file: motion.source.clone(),
            message: format!(
                "frame {}: {origin_name}, C7 (and L5S1) are collinear or coincide; the sternum frame is undefined",
                i + 1
            ),
        })?;
        hhc.push(ac[i] + r * offset);
    }
    let lab_vertical = l5.is_none();
    motion.landmarks.insert("HHC".into(), hhc);
    let mut frame_from = vec![origin_name.to_string(), "C7".to_string()];
    if !lab_vertical {
        frame_from.push("L5S1".into());
    }
    Ok(HhcSource::Estimated {
        frame_from,
        lab_vertical,
    })
}
