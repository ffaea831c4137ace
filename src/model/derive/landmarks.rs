//! The bones' landmark tables and frame descriptions of the asset (docs/model.md §4.1), with a note
//! on every landmark that is not a DAS4 marker as it is.
//!
//! In: the [`Skeleton`] and L5/S1 (from the reference body size). Out: the asset's [`Bones`],
//! landmarks in each bone's frame [m] (rounded to micrometres).

use std::collections::BTreeMap;

use super::frames::Skeleton;
use super::round::r3;
use crate::math::Vec3;
use crate::model::asset::{BoneDef, Bones};

/// The six bones' landmark tables; `l5s1` in the thorax frame [m].
pub(super) fn bones(body: &Skeleton, l5s1: &Vec3) -> Bones {
    Bones {
        thorax: thorax(body, l5s1),
        clavicle: clavicle(body),
        scapula: scapula(body),
        humerus: humerus(body),
        forearm: forearm(body),
        hand: hand(body),
    }
}

/// Thorax: SCJ, IJ, C7, T8, PX and L5/S1.
fn thorax(body: &Skeleton, l5s1: &Vec3) -> BoneDef {
    let mut thorax_l = BTreeMap::new();
    thorax_l.insert("SCJ".into(), [0.0; 3]);
    thorax_l.insert("IJ".into(), r3(&body.ij));
    thorax_l.insert("C7".into(), r3(&body.c7));
    thorax_l.insert("T8".into(), r3(&body.t8));
    thorax_l.insert("PX".into(), r3(&body.px));
    thorax_l.insert("L5S1".into(), r3(l5s1));
    let mut thorax_n = BTreeMap::new();
    thorax_n.insert(
        "SCJ".into(),
        "das3 SC centre (clavicle marker SC) placed with zero SC angles: DAS4 sc1 + SC".into(),
    );
    thorax_n.insert(
        "L5S1".into(),
        "estimated: straight below C7 by the de Leva (1996) CERV–MIDH trunk length scaled to the reference stature".into(),
    );
    BoneDef {
        frame:
            "sternum frame of the upright reference body: origin SCJ, +x right, +y anterior, +z up"
                .into(),
        landmarks: thorax_l,
        landmark_notes: thorax_n,
    }
}

/// Clavicle: SCJ and ACJ.
fn clavicle(body: &Skeleton) -> BoneDef {
    let mut clav_l = BTreeMap::new();
    clav_l.insert("SCJ".into(), [0.0; 3]);
    clav_l.insert(
        "ACJ".into(),
        r3(&body.frames.clavicle_point(&body.ac_in_clavicle)),
    );
    BoneDef {
        frame: "origin SCJ, +x to ACJ, +z = sternum +z in the reference posture, +y anterior"
            .into(),
        landmarks: clav_l,
        landmark_notes: BTreeMap::new(),
    }
}

/// Scapula: ACJ, the corrected markers, SA, the coracoid tip, GH and the glenoid centre.
fn scapula(body: &Skeleton) -> BoneDef {
    let s = &body.scapula;
    let mut scap_l = BTreeMap::new();
    for (k, p) in [
        ("ACJ", body.frames.ac_in_scapula),
        ("AA", s.aa),
        ("TS", s.ts),
        ("AI", s.ai),
        ("SA", s.sa),
        ("coracoid", s.coracoid),
        ("GH", s.gh),
        ("glenoid_centre", s.glenoid),
    ] {
        scap_l.insert(k.to_string(), r3(&body.frames.scapula_point(&p)));
    }
    let mut scap_n = BTreeMap::new();
    scap_n.insert("ACJ".into(), "das3 AC centre (SOURCE.md defect 1)".into());
    for k in ["TS", "AI"] {
        scap_n.insert(
            k.into(),
            "DAS4 marker moved onto the posterior bone surface: largest z of rscapula.vtp vertices within 8 mm (defect 2)".into(),
        );
    }
    scap_n.insert(
        "AA".into(),
        "DAS4 marker moved onto the posterior bone surface: largest z of rscapula.vtp vertices within 8 mm, then to the nearest point of the surface (defect 2)".into(),
    );
    scap_n.insert(
        "SA".into(),
        "read off rscapula.vtp: highest vertex of the medial half".into(),
    );
    scap_n.insert(
        "coracoid".into(),
        "read off rscapula.vtp: most anterior vertex".into(),
    );
    scap_n.insert("GH".into(), "DAS4 gh1 joint location".into());
    scap_n.insert(
        "glenoid_centre".into(),
        "read off rscapula.vtp: centroid of vertices within 30 mm of GH".into(),
    );
    BoneDef {
        frame: "origin ACJ, +x to AI, superior angle SA in the first quadrant of xy, +z anterior"
            .into(),
        landmarks: scap_l,
        landmark_notes: scap_n,
    }
}

/// Humerus: GH, the epicondyles and EJC.
fn humerus(body: &Skeleton) -> BoneDef {
    let mut hum_l = BTreeMap::new();
    hum_l.insert("GH".into(), [0.0; 3]);
    hum_l.insert("EL".into(), r3(&(body.frames.humerus_from_das * body.el)));
    hum_l.insert("EM".into(), r3(&(body.frames.humerus_from_das * body.em)));
    hum_l.insert(
        "EJC".into(),
        r3(&(body.frames.humerus_from_das * body.ejc_das)),
    );
    BoneDef {
        frame:
            "origin GH, +x to EJC, +z lateral (epicondyle axis EM→EL orthogonalised), +y anterior"
                .into(),
        landmarks: hum_l,
        landmark_notes: BTreeMap::new(),
    }
}

/// Forearm: EJC, the styloids and WJC.
fn forearm(body: &Skeleton) -> BoneDef {
    let mut fore_l = BTreeMap::new();
    fore_l.insert("EJC".into(), [0.0; 3]);
    fore_l.insert("US".into(), r3(&body.us_f));
    fore_l.insert("RS".into(), r3(&body.rs_f));
    fore_l.insert("WJC".into(), r3(&body.wjc_f));
    let mut fore_n = BTreeMap::new();
    fore_n.insert(
        "WJC".into(),
        format!(
            "midpoint of the styloids; the DAS4 carrying angle ({:.1}°) is removed so that forearm +z equals humerus +z",
            body.carry_angle.to_degrees()
        ),
    );
    BoneDef {
        frame: "origin EJC, +x to WJC, +z = humerus +z (flexion axis); elbow flexion 0 = collinear with the humerus".into(),
        landmarks: fore_l,
        landmark_notes: fore_n,
    }
}

/// Hand: WJC, the grip point and the second and fifth MCP joints.
fn hand(body: &Skeleton) -> BoneDef {
    let mut hand_l = BTreeMap::new();
    hand_l.insert("WJC".into(), r3(&body.wjc_f));
    hand_l.insert("grip".into(), r3(&body.mcp3));
    hand_l.insert("MCP2".into(), r3(&body.mcp2));
    hand_l.insert("MCP5".into(), r3(&body.mcp5));
    let mut hand_n = BTreeMap::new();
    hand_n.insert(
        "grip".into(),
        "Decision: the third metacarpophalangeal joint centre (DAS4 3MCP, radiocarpal chain at zero angles)".into(),
    );
    BoneDef {
        frame: "points given in the forearm frame at zero forearm rotation; the hand turns about forearm +x through WJC".into(),
        landmarks: hand_l,
        landmark_notes: hand_n,
    }
}
