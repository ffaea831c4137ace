//! Moment arms against published measurements (docs/model.md §4.5.8; issue 14 item 2).
//!
//! Each row: elements, the action (elbow flexion, or GH abduction in the coronal plane or
//! flexion in the sagittal plane), the angle range walked in 10° steps, and the published range
//! widened into a test window [cm] (sign: + = elbow flexor, GH abductor, GH flexor). The
//! published values, read by the project from these sources (the figures' numbers as digitised
//! by third parties where the papers were not readable, see the sources column):
//!
//! - Murray, Delp & Buchanan (1995), J Biomech 28(5):513–525, Fig. 4 and Table 2: elbow flexion
//!   moment arms of biceps, brachialis, brachioradialis and triceps over 0–130°;
//!   Pigeon et al. (1996), J Biomech 29(10):1365–1370 (0–140°); Murray et al. (2000) peaks;
//!   Sugisaki et al. (2010) in-vivo triceps (2.4 cm at 30° to 1.7 cm at 110°).
//! - Ackland et al. (2008), J Anat 213:383–390: shoulder moment arms in coronal-plane abduction and
//!   sagittal-plane flexion, 0–120°.
//!
//! Run with `--nocapture` to print the whole table (element, posture, published, ours).

use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::geometry::{Model, Posture};

#[derive(Clone, Copy, Debug)]
enum Action {
    /// Elbow flexion walked 0–150° with the arm at plane 90°, elevation 20°.
    ElbowFlexion,
    /// Humerothoracic elevation in the coronal plane (plane 0°), elbow 90°.
    Abduction,
    /// Humerothoracic elevation in the sagittal plane (plane 90°), elbow 90°.
    Flexion,
}

struct Row {
    elements: &'static [usize],
    action: Action,
    /// Angle range [°] walked in 10° steps.
    angles: (f64, f64),
    /// Published range [cm].
    published: (f64, f64),
    /// Test window [cm]: the published range widened by about 0.5 cm or 20 %.
    window: (f64, f64),
    source: &'static str,
    /// Rows known to fall outside, with the Decision that says why (docs/model.md §11.1): the
    /// test requires them to be outside still, so that a fix updates the table and the Decision.
    outside: Option<&'static str>,
}

const MURRAY: &str = "Murray 1995 Fig 4; Pigeon 1996";
const ACKLAND: &str = "Ackland 2008";

/// The table (the research behind it: docs/model.md §4.5.8).
const TABLE: &[Row] = &[
    Row {
        elements: &[32, 33],
        action: Action::ElbowFlexion,
        angles: (0.0, 140.0),
        published: (1.4, 4.9),
        window: (0.5, 6.0),
        source: MURRAY,
        outside: None,
    },
    Row {
        elements: &[37],
        action: Action::ElbowFlexion,
        angles: (0.0, 130.0),
        published: (0.6, 3.3),
        window: (0.3, 4.0),
        source: MURRAY,
        outside: None,
    },
    Row {
        elements: &[38],
        action: Action::ElbowFlexion,
        angles: (0.0, 140.0),
        published: (1.4, 7.7),
        window: (1.0, 9.0),
        source: MURRAY,
        outside: None,
    },
    Row {
        elements: &[34, 35, 36],
        action: Action::ElbowFlexion,
        angles: (0.0, 140.0),
        published: (-2.97, -1.66),
        window: (-3.5, -1.2),
        source: "Murray 1995; Pigeon 1996; Sugisaki 2010",
        outside: None,
    },
    Row {
        elements: &[22],
        action: Action::Abduction,
        angles: (30.0, 120.0),
        published: (0.2, 3.0),
        window: (0.0, 4.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[20],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (0.9, 2.9),
        window: (0.5, 4.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[21],
        action: Action::Abduction,
        angles: (0.0, 60.0),
        published: (-1.7, 0.2),
        window: (-2.5, 0.5),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[29],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (0.5, 2.6),
        window: (0.2, 3.5),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[24],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (0.15, 1.3),
        window: (-0.3, 2.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[25],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (0.15, 1.3),
        window: (-0.3, 2.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[31],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (-0.33, 0.53),
        window: (-1.0, 1.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[27, 28],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (-1.7, 0.7),
        window: (-2.2, 1.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[26],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (-1.7, 0.7),
        window: (-2.2, 1.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[30],
        action: Action::Abduction,
        angles: (10.0, 120.0),
        published: (-4.6, -1.4),
        window: (-5.5, -0.8),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[1, 2],
        action: Action::Abduction,
        angles: (10.0, 120.0),
        published: (-3.9, -0.46),
        window: (-4.5, -0.2),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[6],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (-0.2, 1.1),
        window: (-0.7, 1.5),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[5],
        action: Action::Abduction,
        angles: (0.0, 120.0),
        published: (-3.3, -1.8),
        window: (-4.0, -1.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[22],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (1.2, 4.0),
        window: (0.5, 5.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[20],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (0.0, 1.2),
        window: (-0.5, 2.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[21],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (-3.3, -1.6),
        window: (-4.0, -1.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[29],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (0.04, 4.3),
        window: (-0.5, 5.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[26, 27, 28],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (-0.6, 3.5),
        window: (-1.0, 4.5),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[24, 25],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (-0.69, 0.71),
        window: (-1.2, 1.2),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[31],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (-1.86, 0.1),
        window: (-2.5, 0.5),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[30],
        action: Action::Flexion,
        angles: (10.0, 120.0),
        published: (-5.4, -2.0),
        window: (-6.5, -1.0),
        source: ACKLAND,
        outside: None,
    },
    Row {
        elements: &[1, 2],
        action: Action::Flexion,
        angles: (10.0, 120.0),
        published: (-2.2, -0.03),
        window: (-3.0, 0.0),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[6],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (1.0, 5.3),
        window: (0.5, 6.5),
        source: ACKLAND,
        outside: Some("D53"),
    },
    Row {
        elements: &[5],
        action: Action::Flexion,
        angles: (0.0, 120.0),
        published: (0.46, 1.6),
        window: (0.0, 2.5),
        source: ACKLAND,
        outside: Some("D53"),
    },
];

fn posture(action: Action, angle: f64) -> Posture {
    let p = match action {
        Action::ElbowFlexion => Posture::from_degrees(90.0, 20.0, 0.0, angle, 0.0, 0.0),
        Action::Abduction => Posture::from_degrees(0.0, angle, 0.0, 90.0, 0.0, 0.0),
        Action::Flexion => Posture::from_degrees(90.0, angle, 0.0, 90.0, 0.0, 0.0),
    };
    p.expect("angles in range")
}

/// The element's moment arm for the action [cm]: the elbow's (+ flexor), or the GH moment arm
/// (sternum frame, moment on the arm per newton) about the abduction axis (−y for the right arm:
/// posterior) or the flexion axis (+x).
fn moment_arm_cm(m: &Model, action: Action, angle: f64, element: usize) -> Option<f64> {
    let f = m.frame(&posture(action, angle));
    let i = element - 1;
    let cm = match action {
        Action::ElbowFlexion => f.elbow_moment_arms[i]?,
        Action::Abduction => -f.gh_moment_arms[i]?.y,
        Action::Flexion => f.gh_moment_arms[i]?.x,
    };
    Some(100.0 * cm)
}

fn angles(range: (f64, f64)) -> Vec<f64> {
    let n = ((range.1 - range.0) / 10.0).round() as usize;
    (0..=n).map(|k| range.0 + 10.0 * k as f64).collect()
}

#[test]
fn moment_arms_within_published_ranges() {
    let m = Model::new(ModelAsset::default_asset().expect("asset"), 1.0);
    let mut out = Vec::new();
    let mut report = vec![format!(
        "{:<32} {:<14} {:>9} {:>14} {:>14}  {}",
        "element", "action", "angles", "published cm", "ours cm", "source"
    )];
    for row in TABLE {
        for &e in row.elements {
            let values: Vec<(f64, f64)> = angles(row.angles)
                .into_iter()
                .map(|a| {
                    let v = moment_arm_cm(&m, row.action, a, e)
                        .unwrap_or_else(|| panic!("element {e} does not cross the joint"));
                    (a, v)
                })
                .collect();
            let lo = values.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
            let hi = values.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max);
            report.push(format!(
                "{:<32} {:<14} {:>4}–{:<4} {:>6.2} – {:<6.2} {:>6.2} – {:<6.2} {} {}",
                format!("{e} {}", m.elements[e - 1].name),
                format!("{:?}", row.action),
                row.angles.0,
                row.angles.1,
                row.published.0,
                row.published.1,
                lo,
                hi,
                row.source,
                row.outside
                    .map_or(String::new(), |d| format!("(outside: {d})"))
            ));
            let outside: Vec<String> = values
                .iter()
                .filter(|(_, v)| *v < row.window.0 || *v > row.window.1)
                .map(|(a, v)| format!("{a}°: {v:.2} cm"))
                .collect();
            match (row.outside, outside.is_empty()) {
                (None, false) => out.push(format!(
                    "element {e} {:?} outside {:.2}…{:.2} cm ({}) at {}",
                    row.action,
                    row.window.0,
                    row.window.1,
                    row.source,
                    outside.join(", ")
                )),
                (Some(d), true) => out.push(format!(
                    "element {e} {:?} is now inside {:.2}…{:.2} cm: drop it from {d} \
                     (docs/model.md §11.1) and mark the row inside",
                    row.action, row.window.0, row.window.1
                )),
                _ => {}
            }
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(out.is_empty(), "{} outside:\n{}", out.len(), out.join("\n"));
}

/// Every element crossing the elbow keeps its anatomical sign over the whole range 0–150° (in
/// 1° steps and in three arm postures): biceps, brachialis, brachioradialis flexors, triceps
/// extensors; each flexor's moment arm larger at 90° than at full extension; the triceps' larger
/// at 30° than at 110° (Sugisaki 2010).
#[test]
fn elbow_muscles_keep_their_sign_over_the_whole_flexion_range() {
    let m = Model::new(ModelAsset::default_asset().expect("asset"), 1.0);
    for (plane, elevation) in [(90.0, 20.0), (0.0, 90.0), (110.0, 120.0)] {
        let arm = |elbow: f64, e: usize| -> f64 {
            let p = Posture::from_degrees(plane, elevation, 0.0, elbow, 0.0, 0.0).expect("range");
            m.frame(&p).elbow_moment_arms[e - 1].expect("crosses the elbow")
        };
        for k in 0..=150 {
            let elbow = k as f64;
            for e in [32, 33, 37, 38] {
                assert!(
                    arm(elbow, e) > 0.0,
                    "element {e} not a flexor at {elbow}° (arm {plane}°/{elevation}°)"
                );
            }
            for e in [34, 35, 36] {
                assert!(
                    arm(elbow, e) < 0.0,
                    "element {e} not an extensor at {elbow}° (arm {plane}°/{elevation}°)"
                );
            }
        }
        for e in [32, 33, 37, 38] {
            assert!(
                arm(90.0, e) > arm(0.0, e),
                "element {e}: flexor moment arm not larger at 90°"
            );
        }
        for e in [34, 35, 36] {
            assert!(
                arm(30.0, e) < arm(110.0, e),
                "element {e}: triceps not larger at 30° than at 110°"
            );
        }
    }
}

/// The sense of an axial-rotation row.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Rotator {
    /// Internal rotator: moment arm > 0 (positive = internal) at every rotation and abduction.
    Internal,
    /// External rotator: moment arm < 0 everywhere.
    External,
    /// Published as either, by posture: only the magnitude is tested.
    Either,
}

/// One row of the axial-rotation table: elements, their sense, and the window [cm] at each
/// abduction of `abductions` (coronal plane), rotation −60…+60° in 10° steps, elbow 90°.
struct RotationRow {
    elements: &'static [usize],
    sense: Rotator,
    /// Abductions [°] at which the sense holds (the magnitude is tested at 0, 45 and 90°).
    sense_at: &'static [f64],
    /// Window of the moment arm [cm] (signed: positive = internal).
    window: (f64, f64),
    /// How far across zero [cm] a value may lie and still count as of the right sense: 0 for
    /// the cuff's rotators, which keep their function over the whole range (Hik & Ackland
    /// 2019); 0.3 cm for the supraspinatus, published as changing its sense with the plane, and
    /// for latissimus, pectoralis major and teres major, which the model, unlike DAS4 (its
    /// `ter_lat_pec` cylinder), does not wrap (docs/model.md §4.5.8, D66).
    tolerance: f64,
    source: &'static str,
}

/// Ackland & Pandy (2011), J Orthop Res 29:658–667 (abstract): tendon-excursion axial-rotation
/// moment arms in coronal-plane abduction and sagittal flexion, 8 specimens: inferior
/// subscapularis the largest internal rotator (peaks 24.4 mm in abduction, 27.0 mm in flexion),
/// inferior infraspinatus and teres minor the largest external rotators (peaks 28.3 and
/// 26.5 mm in abduction), supraspinatus an external rotator in abduction and an internal one in
/// flexion, latissimus dorsi and pectoralis major internal rotators throughout, the deltoid
/// either, by abduction and rotation. Hik & Ackland (2019), J Anat 234:1–15 (systematic
/// review, with Kuechle et al. 2000): the rotator cuff keeps the largest rotation moment arms
/// whatever the axial position of the humerus, and keeps its function over the range.
const ACKLAND_PANDY: &str = "Ackland & Pandy 2011; Hik & Ackland 2019";

/// The largest published rotation moment arm (inferior infraspinatus, 2.83 cm) widened by
/// about 20 %: no element exceeds it (Hik & Ackland 2019: the cuff's are the largest).
const ROTATION_MAX_CM: f64 = 3.5;

/// Elements known to fall outside their axial-rotation row, with the Decision that says why:
/// the test requires them to stay outside somewhere, so that a fix updates the table and the
/// Decision. Subscapularis I (26) keeps the head sphere (its DAS4 insertion lies 1.7 cm medial
/// of the shaft axis, reached from in front: round the shaft cylinder it went the long way
/// round), where it still turns external rotator (docs/model.md §4.5.8, D66).
const ROTATION_OUTSIDE: &[(usize, &str)] = &[(26, "D66")];

/// The axial-rotation table (docs/model.md §4.5.8, Decision D66).
const ROTATION_TABLE: &[RotationRow] = &[
    RotationRow {
        elements: &[26],
        sense: Rotator::Internal,
        sense_at: &[0.0, 45.0, 90.0],
        window: (0.0, ROTATION_MAX_CM),
        tolerance: 0.0,
        source: ACKLAND_PANDY,
    },
    RotationRow {
        elements: &[24, 25, 31],
        sense: Rotator::External,
        sense_at: &[0.0, 45.0, 90.0],
        window: (-ROTATION_MAX_CM, 0.0),
        tolerance: 0.0,
        source: ACKLAND_PANDY,
    },
    RotationRow {
        elements: &[27, 28],
        sense: Rotator::Internal,
        sense_at: &[0.0, 45.0, 90.0],
        window: (0.0, ROTATION_MAX_CM),
        tolerance: 0.0,
        source: ACKLAND_PANDY,
    },
    RotationRow {
        elements: &[29],
        sense: Rotator::External,
        sense_at: &[45.0, 90.0],
        window: (-ROTATION_MAX_CM, ROTATION_MAX_CM),
        tolerance: 0.3,
        source: ACKLAND_PANDY,
    },
    RotationRow {
        elements: &[1, 2, 5, 6],
        sense: Rotator::Internal,
        sense_at: &[0.0, 45.0, 90.0],
        window: (0.0, ROTATION_MAX_CM),
        tolerance: 0.3,
        source: ACKLAND_PANDY,
    },
    RotationRow {
        elements: &[30],
        sense: Rotator::Internal,
        sense_at: &[0.0, 45.0, 90.0],
        window: (0.0, ROTATION_MAX_CM),
        tolerance: 0.3,
        source: "Wheeless' Textbook of Orthopaedics (internal rotators of the shoulder: teres major, latissimus, pectoralis major); magnitude: Hik & Ackland 2019",
    },
    RotationRow {
        elements: &[20, 21, 22],
        sense: Rotator::Either,
        sense_at: &[],
        window: (-ROTATION_MAX_CM, ROTATION_MAX_CM),
        tolerance: 0.0,
        source: ACKLAND_PANDY,
    },
];

/// The element's axial-rotation moment arm [cm], positive = internal: the GH moment arm about
/// the humerus' proximal long axis (−x of the humerus frame; internal rotation of the right arm
/// turns it about the upward axis when hanging).
fn rotation_moment_arm_cm(m: &Model, abduction: f64, rotation: f64, element: usize) -> f64 {
    let p = Posture::from_degrees(0.0, abduction, rotation, 90.0, 0.0, 0.0).expect("range");
    let f = m.frame(&p);
    let hum = f.poses.get(shoulderlab::model::asset::Bone::Humerus).rot;
    let sternum = f.poses.get(shoulderlab::model::asset::Bone::Thorax).rot;
    let proximal = -(sternum.transpose() * hum.column(0).into_owned());
    let r = f.gh_moment_arms[element - 1].expect("crosses GH");
    100.0 * r.dot(&proximal)
}

/// Axial-rotation moment arms over rotation −60…+60° at 0°, 45° and 90° of coronal abduction
/// against published measurements (issue 36 item 1): the sense everywhere it is published as
/// one, the magnitude within the window (uniform scaling to another subject scales every
/// moment arm alike and keeps its sense).
#[test]
fn axial_rotation_moment_arms_keep_their_published_sense() {
    let asset = ModelAsset::default_asset().expect("asset");
    let mut out = Vec::new();
    let mut known_outside: Vec<(usize, bool)> = Vec::new();
    let mut report = vec![format!(
        "{:<32} {:>5} {:>8} {:>8}  {}",
        "element", "abd", "min cm", "max cm", "source"
    )];
    {
        let m = Model::new(asset, 1.0);
        for row in ROTATION_TABLE {
            for &e in row.elements {
                for abduction in [0.0, 45.0, 90.0] {
                    let values: Vec<(f64, f64)> = (-6..=6)
                        .map(|k| {
                            let rot = 10.0 * k as f64;
                            (rot, rotation_moment_arm_cm(&m, abduction, rot, e))
                        })
                        .collect();
                    let lo = values.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
                    let hi = values.iter().map(|v| v.1).fold(f64::NEG_INFINITY, f64::max);
                    report.push(format!(
                        "{:<32} {:>5} {:>8.2} {:>8.2}  {}",
                        format!("{e} {}", m.elements[e - 1].name),
                        abduction,
                        lo,
                        hi,
                        row.source
                    ));
                    let sense_here = row.sense_at.contains(&abduction);
                    if ROTATION_OUTSIDE.iter().any(|(k, _)| *k == e) && abduction == 0.0 {
                        known_outside.push((e, false));
                    }
                    for (rot, v) in &values {
                        let wrong_sense = sense_here
                            && match row.sense {
                                Rotator::Internal => *v <= -row.tolerance,
                                Rotator::External => *v >= row.tolerance,
                                Rotator::Either => false,
                            };
                        let (lo, hi) = (row.window.0 - row.tolerance, row.window.1 + row.tolerance);
                        if wrong_sense || *v < lo || *v > hi {
                            if let Some(k) = known_outside.iter_mut().find(|(k, _)| *k == e) {
                                k.1 = true;
                                continue;
                            }
                            out.push(format!(
                                "element {e} at abduction {abduction}°, rotation \
                                 {rot}°: {v:.2} cm (expected {:?}, window {:.1}…{:.1} cm; {})",
                                row.sense, row.window.0, row.window.1, row.source
                            ));
                        }
                    }
                }
            }
        }
    }
    for (e, outside) in &known_outside {
        if !outside {
            out.push(format!(
                "element {e} is now inside its axial-rotation row: drop it from ROTATION_OUTSIDE \
                 and D66 (docs/model.md §11.1)"
            ));
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(out.is_empty(), "{} outside:\n{}", out.len(), out.join("\n"));
}
