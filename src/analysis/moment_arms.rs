//! Moment arms and muscle lengths against a joint angle (issue 33: `shoulderlab moment-arms`,
//! and the app's plot of the same): one of the arm's angles — the plane of elevation, the
//! elevation, the humeral axial rotation or the elbow flexion — swept over a range with the
//! others held, and per element at each angle its path length and its moment arms.
//!
//! In: a [`Model`] (scaled to the subject, with its rhythm), the held [`Posture`], an
//! [`AngleSweep`] and the elements ([`parse_elements`]: numbers, ranges, names and the
//! [`MUSCLE_GROUPS`]). Out: a [`MomentArmSweep`], one [`ArmSample`] per angle and element
//! (the table is `export::moment_arms`).
//!
//! The moment arms are those of the geometry model (docs/model.md §4.5.7: the moment per unit
//! tension on the whole arm about GH, and on the forearm about the elbow's flexion axis), the
//! same numbers `shoulderlab pose` reports, given also about the anatomical axes
//! ([`AnatomicalArms`], docs/model.md §11 D79):
//!
//! | axis | direction | positive |
//! |---|---|---|
//! | flexion / extension | thorax +x (to the right) | flexion (the arm forward and up) |
//! | abduction / adduction | thorax −y (backward) | abduction (the arm out to the side and up) |
//! | internal / external rotation | the humerus' long axis, from the elbow to GH (−x of the humerus) | internal rotation |
//!
//! and, as a check that needs no axis at all, the **excursion moment arm** −dL/dq (the change
//! of the path length with the swept angle, by central differences of ±0.5°; An et al. 1984's
//! tendon-excursion method, the definition OpenSim reports). About the elbow it equals the
//! elbow moment arm; about GH it differs from the flexion or abduction arm where the girdle
//! moves with the humerus (the rhythm) and where the sweep's rotation is not about that axis.

use crate::math::{deg, Vec3};
use crate::model::asset::{snake_case, Bone, ELEMENT_NAMES, N_ELEMENTS};
use crate::model::geometry::{GeometryFrame, Model, Posture};

use super::correlation::{MuscleGroup, ALL_DELTOID, ALL_PECTORALIS_MAJOR, ALL_TRAPEZIUS};
use super::muscle_names::muscle_from_name;

/// The angle a sweep walks; the others are held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SweptAngle {
    /// Plane of elevation α_h [deg] (0 = abduction in the frontal plane, 90 = forward flexion).
    Plane,
    /// Arm elevation β_h + 90 [deg] (0 = hanging).
    Elevation,
    /// Humeral axial rotation γ_h [deg] (positive = external).
    Rotation,
    /// Elbow flexion [deg] (0 = extended).
    Elbow,
}

impl SweptAngle {
    /// Every angle a sweep can walk.
    pub const ALL: [SweptAngle; 4] = [
        SweptAngle::Plane,
        SweptAngle::Elevation,
        SweptAngle::Rotation,
        SweptAngle::Elbow,
    ];

    /// The name a user types and the table writes (`plane`, `elevation`, `rotation`, `elbow`).
    pub fn name(self) -> &'static str {
        match self {
            SweptAngle::Plane => "plane",
            SweptAngle::Elevation => "elevation",
            SweptAngle::Rotation => "rotation",
            SweptAngle::Elbow => "elbow",
        }
    }

    /// The angle of a name: [`SweptAngle::name`] or a longer form (`plane-of-elevation`,
    /// `arm-elevation`, `axial-rotation`, `elbow-flexion`; `_` for `-` too).
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim().to_ascii_lowercase().replace('_', "-").as_str() {
            "plane" | "plane-of-elevation" => Some(SweptAngle::Plane),
            "elevation" | "arm-elevation" => Some(SweptAngle::Elevation),
            "rotation" | "axial-rotation" => Some(SweptAngle::Rotation),
            "elbow" | "elbow-flexion" => Some(SweptAngle::Elbow),
            _ => None,
        }
    }

    /// Its index in the posture angles' order (plane, elevation, rotation, elbow, …: the order
    /// of `scenario::posture::ANGLE_FIELDS`), for the caller's range check.
    pub fn field_index(self) -> usize {
        match self {
            SweptAngle::Plane => 0,
            SweptAngle::Elevation => 1,
            SweptAngle::Rotation => 2,
            SweptAngle::Elbow => 3,
        }
    }

    /// The angle of `p` [deg] (elevation as β_h + 90), to 1e-9° (the degrees a user gave, not
    /// 29.999999999999996 for 30 back from radians).
    pub fn get(self, p: &Posture) -> f64 {
        round_deg(match self {
            SweptAngle::Plane => p.humerus.alpha.to_degrees(),
            SweptAngle::Elevation => p.humerus.beta.to_degrees() + 90.0,
            SweptAngle::Rotation => p.humerus.gamma.to_degrees(),
            SweptAngle::Elbow => p.elbow_flexion.to_degrees(),
        })
    }

    /// `p` with this angle set to `value_deg`.
    pub fn set(self, p: &Posture, value_deg: f64) -> Posture {
        let mut q = *p;
        match self {
            SweptAngle::Plane => q.humerus.alpha = deg(value_deg),
            SweptAngle::Elevation => q.humerus.beta = deg(value_deg - 90.0),
            SweptAngle::Rotation => q.humerus.gamma = deg(value_deg),
            SweptAngle::Elbow => q.elbow_flexion = deg(value_deg),
        }
        q
    }
}

/// `v` [deg] to 1e-9° (below any angle a user gives or a model resolves).
fn round_deg(v: f64) -> f64 {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 {
        0.0 // never -0
    } else {
        r
    }
}

/// The most angles one sweep walks.
pub const MAX_SWEEP_ANGLES: usize = 10_000;

/// A sweep or an element list that cannot be used: what was given and what to give instead.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// An angle that is none of [`SweptAngle::ALL`].
    #[error("`{0}` is not an angle to sweep: give plane, elevation, rotation or elbow")]
    UnknownAngle(String),
    /// A range that is not `FROM:TO:STEP`.
    #[error("`{0}` is not a range: give FROM:TO:STEP in degrees, e.g. 0:150:5 (the step above 0)")]
    BadRange(String),
    /// More than [`MAX_SWEEP_ANGLES`] angles.
    #[error("`{range}` gives {count} angles, more than {MAX_SWEEP_ANGLES}: take a larger step")]
    TooMany {
        /// The range given.
        range: String,
        /// How many angles it gives.
        count: usize,
    },
    /// An element list item that names no element or group.
    #[error("`{item}` names no element: {hint}")]
    UnknownElement {
        /// The item.
        item: String,
        /// What to write instead.
        hint: String,
    },
    /// An empty element list.
    #[error("no elements given: name elements by number (20), range (20-22), name (middle_deltoid) or group (deltoid, rotator_cuff, all)")]
    NoElements,
}

/// A range of one angle: from, to (included when the steps land on it) and the step [deg].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AngleSweep {
    /// The angle walked.
    pub angle: SweptAngle,
    /// First value [deg].
    pub from_deg: f64,
    /// Last value [deg] (walked downwards when below `from_deg`).
    pub to_deg: f64,
    /// Step [deg], above 0.
    pub step_deg: f64,
}

impl AngleSweep {
    /// The sweep of `angle` (a name, [`SweptAngle::parse`]) over `range` (`FROM:TO:STEP`, or
    /// `FROM:TO` for 1° steps).
    pub fn parse(angle: &str, range: &str) -> Result<Self, SweepError> {
        let angle =
            SweptAngle::parse(angle).ok_or_else(|| SweepError::UnknownAngle(angle.to_string()))?;
        let bad = || SweepError::BadRange(range.to_string());
        let parts: Vec<f64> = range
            .split(':')
            .map(|p| p.trim().parse::<f64>().map_err(|_| bad()))
            .collect::<Result<_, _>>()?;
        let (from_deg, to_deg, step_deg) = match parts[..] {
            [a, b] => (a, b, 1.0),
            [a, b, s] => (a, b, s),
            _ => return Err(bad()),
        };
        if !(from_deg.is_finite() && to_deg.is_finite() && step_deg.is_finite() && step_deg > 0.0) {
            return Err(bad());
        }
        let sweep = Self {
            angle,
            from_deg,
            to_deg,
            step_deg,
        };
        let count = sweep.count();
        if count > MAX_SWEEP_ANGLES {
            return Err(SweepError::TooMany {
                range: range.to_string(),
                count,
            });
        }
        Ok(sweep)
    }

    fn count(&self) -> usize {
        // A step that lands within 1e-9 of `to` includes it (0:150:5 ends at 150).
        let n = ((self.to_deg - self.from_deg).abs() / self.step_deg + 1e-9).floor();
        if n.is_finite() && n < 1e9 {
            n as usize + 1
        } else {
            usize::MAX
        }
    }

    /// The angles walked [deg], `from` first.
    pub fn values(&self) -> Vec<f64> {
        let dir = if self.to_deg < self.from_deg {
            -1.0
        } else {
            1.0
        };
        (0..self.count())
            .map(|k| round_deg(self.from_deg + dir * self.step_deg * k as f64))
            .collect()
    }

    /// The range as the user writes it (`elevation 0:150:5`).
    pub fn describe(&self) -> String {
        format!(
            "{} {}:{}:{}",
            self.angle.name(),
            self.from_deg,
            self.to_deg,
            self.step_deg
        )
    }
}

/// Groups of elements a user may name as one (`--elements deltoid`): the parts of one
/// muscle, the rotator cuff, and `all`.
pub const MUSCLE_GROUPS: [MuscleGroup; 12] = [
    MuscleGroup {
        name: "latissimus_dorsi",
        elements: &[1, 2],
    },
    MuscleGroup {
        name: "pectoralis_major",
        elements: ALL_PECTORALIS_MAJOR.elements,
    },
    MuscleGroup {
        name: "rhomboids",
        elements: &[8, 9],
    },
    MuscleGroup {
        name: "serratus_anterior",
        elements: &[10, 11, 12],
    },
    MuscleGroup {
        name: "trapezius",
        elements: ALL_TRAPEZIUS.elements,
    },
    MuscleGroup {
        name: "deltoid",
        elements: ALL_DELTOID.elements,
    },
    MuscleGroup {
        name: "infraspinatus",
        elements: &[24, 25],
    },
    MuscleGroup {
        name: "subscapularis",
        elements: &[26, 27, 28],
    },
    MuscleGroup {
        name: "biceps",
        elements: &[32, 33],
    },
    MuscleGroup {
        name: "triceps",
        elements: &[34, 35, 36],
    },
    // Supraspinatus, infraspinatus, subscapularis and teres minor.
    MuscleGroup {
        name: "rotator_cuff",
        elements: &[24, 25, 26, 27, 28, 29, 31],
    },
    MuscleGroup {
        name: "all",
        elements: &[
            1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24,
            25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38,
        ],
    },
];

/// The elements of a list: comma-separated numbers (`20`), ranges (`20-22`), names as EMG
/// columns take them (`middle_deltoid`, `20_middle_deltoid`, an alias) and groups
/// ([`MUSCLE_GROUPS`]); in the order given, each once.
pub fn parse_elements(list: &str) -> Result<Vec<usize>, SweepError> {
    let mut out: Vec<usize> = Vec::new();
    let mut push = |k: usize| {
        if !out.contains(&k) {
            out.push(k);
        }
    };
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let key = item.to_ascii_lowercase().replace([' ', '-'], "_");
        let out_of_range = |k: usize| SweepError::UnknownElement {
            item: item.to_string(),
            hint: format!("element {k} is outside 1–{N_ELEMENTS} (Appendix F)"),
        };
        if let Ok(k) = item.parse::<usize>() {
            if !(1..=N_ELEMENTS).contains(&k) {
                return Err(out_of_range(k));
            }
            push(k);
        } else if let Some((a, b)) = item
            .split_once('-')
            .and_then(|(a, b)| Some((a.trim().parse::<usize>().ok()?, b.trim().parse().ok()?)))
        {
            for k in [a, b] {
                if !(1..=N_ELEMENTS).contains(&k) {
                    return Err(out_of_range(k));
                }
            }
            let (lo, hi) = if a <= b { (a, b) } else { (b, a) };
            (lo..=hi).for_each(&mut push);
        } else if let Some(g) = MUSCLE_GROUPS.iter().find(|g| g.name == key) {
            g.elements.iter().copied().for_each(&mut push);
        } else {
            match muscle_from_name(&key) {
                Ok(k) => push(k),
                Err(e) => {
                    let groups: Vec<&str> = MUSCLE_GROUPS.iter().map(|g| g.name).collect();
                    return Err(SweepError::UnknownElement {
                        item: item.to_string(),
                        hint: format!("{}; or a group: {}", &*e, groups.join(", ")),
                    });
                }
            }
        }
    }
    if out.is_empty() {
        return Err(SweepError::NoElements);
    }
    Ok(out)
}

/// An element's GH moment arm about the anatomical axes \[m\] (module docs, D79): positive =
/// flexion, abduction, internal rotation.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct AnatomicalArms {
    /// About thorax +x: positive flexes the arm, negative extends it.
    pub flexion_m: f64,
    /// About thorax −y: positive abducts the arm, negative adducts it.
    pub abduction_m: f64,
    /// About the humerus' long axis from the elbow to GH: positive rotates the arm
    /// internally, negative externally.
    pub internal_rotation_m: f64,
}

impl AnatomicalArms {
    /// The components of `gh` (a GH moment arm in the sternum frame, docs/model.md §4.5.7) for
    /// the arm posed as in `frame`.
    pub fn of(frame: &GeometryFrame, gh: &Vec3) -> Self {
        let sternum = frame.poses.get(Bone::Thorax).rot;
        let humerus = frame.poses.get(Bone::Humerus).rot;
        // The humerus' +x points from GH to the elbow; internal rotation is about −x.
        let long_axis = -(sternum.transpose() * humerus.column(0));
        Self {
            flexion_m: gh.x,
            abduction_m: -gh.y,
            internal_rotation_m: gh.dot(&long_axis),
        }
    }

    /// Element `number`'s (1–38) in `frame`; `None` when it does not cross GH.
    pub fn of_element(frame: &GeometryFrame, number: usize) -> Option<Self> {
        let gh = frame.gh_moment_arms.get(number.checked_sub(1)?)?.as_ref()?;
        Some(Self::of(frame, gh))
    }
}

/// One element at one angle of a sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ArmSample {
    /// The swept angle [deg].
    pub angle_deg: f64,
    /// Appendix F number.
    pub element: usize,
    /// Path length \[m\].
    pub length_m: f64,
    /// GH moment arm \[m\], sternum frame x, y, z (as `pose` reports it); `None` when the element
    /// does not cross GH.
    pub gh_m: Option<[f64; 3]>,
    /// The same about the anatomical axes.
    pub anatomical: Option<AnatomicalArms>,
    /// Elbow flexion moment arm \[m\] (positive = flexor); `None` when it does not cross the
    /// elbow.
    pub elbow_m: Option<f64>,
    /// −dL/dq [m per rad] for the swept angle q (module docs); `None` when the path lengths
    /// beside the angle are not finite.
    pub excursion_m: Option<f64>,
}

/// A sweep's samples, angle by angle (each angle's elements in the order asked).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MomentArmSweep {
    /// The angle walked.
    pub angle: SweptAngle,
    /// The held posture's plane, elevation, rotation and elbow [deg] (the swept one is each
    /// sample's).
    pub held_deg: [f64; 4],
    /// The elements (Appendix F numbers), in the order asked.
    pub elements: Vec<usize>,
    /// One per angle and element.
    pub samples: Vec<ArmSample>,
}

impl serde::Serialize for SweptAngle {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// Half the central difference of the excursion moment arm [deg].
const EXCURSION_STEP_DEG: f64 = 0.5;

/// Walk `sweep` from `held` (its other angles kept) for `elements` (Appendix F numbers 1–38,
/// [`parse_elements`]).
pub fn sweep(
    model: &Model,
    held: &Posture,
    sweep: &AngleSweep,
    elements: &[usize],
) -> MomentArmSweep {
    let angle = sweep.angle;
    let held_deg = SweptAngle::ALL.map(|a| a.get(held));
    let mut samples = Vec::new();
    for q in sweep.values() {
        let frame = model.frame(&angle.set(held, q));
        let below = model.frame(&angle.set(held, q - EXCURSION_STEP_DEG));
        let above = model.frame(&angle.set(held, q + EXCURSION_STEP_DEG));
        for &k in elements {
            let i = k - 1;
            let gh = frame.gh_moment_arms[i];
            let dl = above.paths[i].length - below.paths[i].length;
            let excursion = -dl / deg(2.0 * EXCURSION_STEP_DEG);
            samples.push(ArmSample {
                angle_deg: q,
                element: k,
                length_m: frame.paths[i].length,
                gh_m: gh.map(|m| [m.x, m.y, m.z]),
                anatomical: gh.map(|m| AnatomicalArms::of(&frame, &m)),
                elbow_m: frame.elbow_moment_arms[i],
                excursion_m: excursion.is_finite().then_some(excursion),
            });
        }
    }
    MomentArmSweep {
        angle,
        held_deg,
        elements: elements.to_vec(),
        samples,
    }
}

impl MomentArmSweep {
    /// The samples of element `number`, in angle order (a plot's line).
    pub fn line(&self, number: usize) -> impl Iterator<Item = &ArmSample> + '_ {
        self.samples.iter().filter(move |s| s.element == number)
    }
}

/// The snake-case name of element `number` (1–38) without its number (`middle_deltoid`).
pub fn element_snake_name(number: usize) -> String {
    snake_case(ELEMENT_NAMES[number - 1])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_walks_both_ways_and_ends_where_the_steps_land() {
        let s = AngleSweep::parse("elevation", "0:150:5").expect("range");
        let v = s.values();
        assert_eq!(v.len(), 31);
        assert_eq!((v[0], v[30]), (0.0, 150.0));
        let d = AngleSweep::parse("elbow-flexion", "90:0:40").expect("range");
        assert_eq!(d.angle, SweptAngle::Elbow);
        assert_eq!(d.values(), vec![90.0, 50.0, 10.0]);
        let fine = AngleSweep::parse("plane", "0:1:0.1")
            .expect("range")
            .values();
        assert_eq!((fine.len(), fine[3]), (11, 0.3));
        assert_eq!(
            AngleSweep::parse("plane", "10:20")
                .expect("1° steps")
                .values()
                .len(),
            11
        );
        for bad in ["0:150:0", "0:150:-5", "0", "a:b:c", "0:1:2:3", "0:nan:1"] {
            assert!(
                matches!(
                    AngleSweep::parse("plane", bad),
                    Err(SweepError::BadRange(_))
                ),
                "{bad}"
            );
        }
        assert!(matches!(
            AngleSweep::parse("wrist", "0:1:1"),
            Err(SweepError::UnknownAngle(_))
        ));
        assert!(matches!(
            AngleSweep::parse("plane", "0:180:0.001"),
            Err(SweepError::TooMany { .. })
        ));
    }

    #[test]
    fn elements_by_number_range_name_and_group() {
        assert_eq!(parse_elements("20,21,22").expect("list"), vec![20, 21, 22]);
        assert_eq!(parse_elements("deltoid").expect("list"), vec![20, 21, 22]);
        assert_eq!(
            parse_elements("29, 24-25, middle_deltoid, 20").expect("list"),
            vec![29, 24, 25, 20]
        );
        assert_eq!(parse_elements("Rotator-Cuff").expect("list").len(), 7);
        assert_eq!(parse_elements("all").expect("list").len(), N_ELEMENTS);
        let e = parse_elements("20,39").expect_err("39").to_string();
        assert!(e.contains("`39`") && e.contains("1–38"), "{e}");
        let e = parse_elements("deltiod").expect_err("typo").to_string();
        assert!(e.contains("`deltiod`") && e.contains("rotator_cuff"), "{e}");
        assert_eq!(parse_elements(" , "), Err(SweepError::NoElements));
    }
}
