//! The wrap objects (docs/model.md §4.5, dissertation eq 3.3): the deltoid and rotator-cuff spheres
//! about the GH centre, the ribcage cylinder, the two elbow cylinders; and which element wraps
//! over which, on which side.
//!
//! In: the DAS4 wrap objects, the fitted [`Ribcage`], the olecranon, the [`Frames`] that carry
//! DAS4 ulna and radius coordinates into the forearm frame. Out: the asset's wraps by name.

use std::collections::BTreeMap;

use super::frames::Frames;
use super::reference::{CylinderData, WrapData};
use super::ribcage::Ribcage;
use super::round::{r3, round_sig};
use crate::math::Vec3;
use crate::model::asset::{Bone, WrapDef, WrapKind};

/// The five wrap objects.
pub(super) fn wraps(
    data: &WrapData,
    ribcage: &Ribcage,
    olecranon: &Vec3,
    frames: &Frames,
) -> BTreeMap<String, WrapDef> {
    let mut wraps = BTreeMap::new();
    wraps.insert(
        "deltoid_head".to_string(),
        WrapDef {
            kind: WrapKind::Sphere,
            bone: Bone::Humerus,
            centre: [0.0; 3],
            axis: None,
            radius: data.deltoid_radius,
            length: None,
            source:
                "DAS4 wrap sphere `deltoid` radius, centred at the GH centre (dissertation eq 3.3)"
                    .into(),
        },
    );
    wraps.insert(
        "cuff_head".to_string(),
        WrapDef {
            kind: WrapKind::Sphere,
            bone: Bone::Humerus,
            centre: [0.0; 3],
            axis: None,
            radius: data.cuff_radius,
            length: None,
            source: "DAS4 wrap sphere `inf_sup_sub` radius, centred at the GH centre (dissertation eq 3.3)".into(),
        },
    );
    let (fit_tilt, fit_rms) = (ribcage.tilt_deg, ribcage.rms);
    wraps.insert(
        "ribcage".to_string(),
        WrapDef {
            kind: WrapKind::Cylinder,
            bone: Bone::Thorax,
            centre: r3(&ribcage.axis_point),
            axis: Some(r3(&ribcage.axis_dir)),
            radius: round_sig(ribcage.radius),
            length: None,
            source: format!(
                "cylinder fitted to the DAS4 `serr_ant` ellipsoid surface over its posterolateral wall at three heights \
                 (axis tilted {fit_tilt:.0}° medially at the top, rms misfit {fit_rms:.4} m), constrained to keep the \
                 serratus rib attachments 5 mm outside"
            ),
        },
    );
    // Decision: the triceps wraps over the back of the elbow, about the flexion axis. Without it
    // the triceps line would pass in front of the elbow in flexion and act as a flexor.
    let elbow_r = data.elbow_radius;
    let olecranon_radial = olecranon.x.hypot(olecranon.y);
    wraps.insert(
        "elbow".to_string(),
        WrapDef {
            kind: WrapKind::Cylinder,
            bone: Bone::Forearm,
            centre: [0.0; 3],
            axis: Some([0.0, 0.0, 1.0]),
            radius: round_sig(elbow_r.min(olecranon_radial - 0.002)),
            length: None,
            source: format!(
                "about the flexion axis through EJC; DAS4 `elbow` cylinder radius {elbow_r} m, reduced to keep the \
                 olecranon insertion 2 mm outside (Decision)"
            ),
        },
    );
    // DAS4's two elbow cylinders of the forearm bones, carried into the forearm frame (ulna and
    // radius ride on the one forearm body, docs/model.md §4.1).
    let forearm_cylinder = |body: &str, c: &CylinderData, what: &str| -> Option<WrapDef> {
        let (_, centre) = frames.to_bone(body, &c.translation)?;
        let (_, tip) = frames.to_bone(body, &(c.translation + c.axis))?;
        let axis = (tip - centre).normalize();
        Some(WrapDef {
            kind: WrapKind::Cylinder,
            bone: Bone::Forearm,
            centre: r3(&centre),
            axis: Some(r3(&axis)),
            radius: round_sig(c.radius),
            length: None,
            source: format!(
                "DAS4 wrap cylinder {what} ({body}), centre and axis carried into the forearm frame; axis \
                 {:.0}° from the flexion axis",
                axis.dot(&Vec3::z()).abs().clamp(0.0, 1.0).acos().to_degrees()
            ),
        })
    };
    if let Some(w) = forearm_cylinder("ulna_r", &data.elbow_circ, "`elbow_circ`") {
        wraps.insert("elbow_flexors".to_string(), w);
    }
    // DAS4's own wraps of infraspinatus and teres minor (Decision D66): cylinders along the
    // humeral shaft, below the head, round whose posterior side the tendons run to the greater
    // tuberosity whatever the axial rotation.
    // And the subscapularis round the front of the same shaft cylinder as the infraspinatus
    // (DAS4's `infra_cyl` centre, axis and radius; DAS4 wraps subscapularis on the head sphere
    // `inf_sup_sub` with no side, D66): its tendon crosses the front of the head to the lesser
    // tuberosity, and the fixed winding about the long axis keeps it an internal rotator.
    for (name, c, what) in [
        ("infra_cyl", &data.infra_cyl, "DAS4's infraspinatus wrap"),
        ("ter_min_cyl", &data.ter_min_cyl, "DAS4's teres minor wrap"),
        (
            "subscap_cyl",
            &data.infra_cyl,
            "the infraspinatus cylinder `infra_cyl` taken for the subscapularis, which wraps its front",
        ),
    ] {
        if let Some((centre, axis)) = humerus_cylinder(frames, c) {
            wraps.insert(
                name.to_string(),
                WrapDef {
                    kind: WrapKind::Cylinder,
                    bone: Bone::Humerus,
                    centre: r3(&centre),
                    axis: Some(r3(&axis)),
                    radius: round_sig(c.radius),
                    // DAS4's own length: the cylinder spans 6 cm either side of its centre
                    // (23 mm below GH), so the scapular origins, when the elevated arm brings
                    // them over the shaft's axis, lie beyond its end (Decision D66).
                    length: c.length.map(round_sig),
                    source: format!(
                        "DAS4 wrap cylinder (humerus_r), {what}, centre and axis carried into the humerus \
                         frame, DAS4's length; axis {:.1}° from the GH–EJC axis (Decision D66)",
                        axis.dot(&Vec3::x()).abs().clamp(0.0, 1.0).acos().to_degrees()
                    ),
                },
            );
        }
    }
    wraps
}

/// A DAS4 humerus cylinder's centre and unit axis in the humerus frame.
fn humerus_cylinder(frames: &Frames, c: &CylinderData) -> Option<(Vec3, Vec3)> {
    let (_, centre) = frames.to_bone("humerus_r", &c.translation)?;
    let (_, tip) = frames.to_bone("humerus_r", &(c.translation + c.axis))?;
    Some((centre, (tip - centre).normalize()))
}

/// The designated sides that come from DAS4 wrap cylinders' quadrants, by wrap name, in the
/// humerus frame (rounded to 2 decimals like the others): the side on which DAS4 lets the
/// path touch the cylinder (`quadrant = -x` of `infra_cyl` and `ter_min_cyl`: posterolateral
/// and lateral). The element's winding is fixed from it at the reference posture (D51).
pub(super) fn quadrant_sides(data: &WrapData, frames: &Frames) -> BTreeMap<String, [f64; 3]> {
    let mut sides = BTreeMap::new();
    for (name, c) in [
        ("infra_cyl", &data.infra_cyl),
        ("ter_min_cyl", &data.ter_min_cyl),
    ] {
        let Some(q) = c.quadrant else { continue };
        let Some((_, o)) = frames.to_bone("humerus_r", &Vec3::zeros()) else {
            continue;
        };
        let Some((_, t)) = frames.to_bone("humerus_r", &q) else {
            continue;
        };
        let d = (t - o).normalize();
        let r2 = |x: f64| (x * 100.0).round() / 100.0;
        sides.insert(name.to_string(), [r2(d.x), r2(d.y), r2(d.z)]);
    }
    sides
}

/// The subscapularis' designated side round its shaft cylinder (humerus frame): anterior.
const SUBSCAPULARIS_SIDE: [f64; 3] = [0.0, 1.0, 0.0];

/// Which elements wrap, and over which side (docs/model.md §4.5). Sides are directions in the wrap
/// bone's frame: humerus (+x distal, +y anterior, +z lateral) or thorax (+x right, +y anterior).
pub(super) fn designated_wrap(number: usize) -> (Option<&'static str>, Option<[f64; 3]>) {
    match number {
        20 => (Some("deltoid_head"), Some([-0.3, 0.0, 1.0])), // middle deltoid: over the top-lateral head
        21 => (Some("deltoid_head"), Some([0.0, -1.0, 0.6])), // posterior deltoid: behind the head
        22 => (Some("deltoid_head"), Some([0.0, 1.0, 0.6])), // anterior deltoid: in front of the head
        // Rotator cuff (Decision D66). Infraspinatus and teres minor wrap DAS4's own cylinders
        // along the shaft, on the side DAS4's quadrant names (filled in from the cylinder by
        // `quadrant_sides`): behind. The subscapularis wraps the same shaft cylinder in front,
        // on its way to the lesser tuberosity; the supraspinatus keeps the head sphere, over the
        // top to the greater tuberosity's superior facet.
        24 | 25 => (Some("infra_cyl"), None), // infraspinatus: behind the head and shaft
        31 => (Some("ter_min_cyl"), None),    // teres minor: behind the shaft, laterally
        // Subscapularis I keeps the head sphere and its side from the sweep: its merged DAS4
        // insertion lies 1.7 cm medial of the shaft axis, reached from in front, and round the
        // shaft cylinder its fixed winding took it the long way round (path length jumps).
        26 => (Some("cuff_head"), Some([-0.87, 0.18, -0.33])), // subscapularis I: anterosuperior
        27 | 28 => (Some("subscap_cyl"), Some(SUBSCAPULARIS_SIDE)), // subscapularis: in front
        29 => (Some("cuff_head"), Some([-0.91, 0.08, 0.34])),  // supraspinatus: superior
        10..=12 => (Some("ribcage"), Some([1.0, 0.0, 0.0])), // serratus: around the lateral chest wall
        34..=36 => (Some("elbow"), Some([-0.5, -1.0, 0.0])), // triceps: behind the elbow (forearm frame)
        // Elbow flexors: in front of the elbow (forearm frame, +y anterior with the elbow
        // extended), over DAS4's ulnar `elbow_circ`, which no DAS4 muscle uses (DAS4's biceps
        // wrap its radius cylinder `bic_radius_cyl` instead, about the forearm's long axis for
        // pronation, which this model does not have; brachialis and brachioradialis have none):
        // Decision D51.
        32 | 33 | 37 | 38 => (Some("elbow_flexors"), Some([0.0, 1.0, 0.0])),
        _ => (None, None),
    }
}
