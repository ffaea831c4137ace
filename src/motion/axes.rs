//! The axis convention of a motion file (issue 31): which of the file's axes is up and which
//! is forward, the rotation into ShoulderLab's lab frame, and the check of both against the
//! thorax markers.
//!
//! In: [`MarkerData`] in the file's axes and an optional [`Axes`] the user chose
//! (`--axes`, the scenario's `motion_options.axes`). Out: the same data in ShoulderLab's lab
//! frame (+X right, +Y forward, +Z up, docs/model.md §2.3) and an [`AxesReport`] saying which
//! convention was used and how it was known; or a [`MotionError::Axes`] naming what the markers
//! showed and the option to pass.
//!
//! # Conventions
//! | `--axes` | up | forward | right | where it comes from |
//! |---|---|---|---|---|
//! | `zup` (default) | +Z | +Y | +X | ShoulderLab's own lab frame; a Z-up lab whose calibration has the subject facing +Y |
//! | `isb`, `opensim` | +Y | +X | +Z | the ISB global frame (Wu et al. 2005, J Biomech 38:981: X anterior, Y superior, Z right) and OpenSim's ground frame, as in the OrthoLoad and most OpenSim TRC files |
//! | `vicon`, `qualisys`, `c3d`, `visual3d` | +Z | from the markers | forward × up | Z-up right-handed labs (Vicon Nexus, Qualisys QTM, Visual3D and the C3D files of biomechanics software): the horizontal axes follow the calibration object, so the forward axis is read from the thorax markers |
//! | `motive`, `optitrack`, `yup` | +Y | from the markers | forward × up | OptiTrack Motive (1.7 and later) writes a right-handed Y-up frame (OptiTrack documentation, "Coordinate System"); its horizontal axes follow the calibration square |
//! | `up=±x\|y\|z,forward=±x\|y\|z` | as given | as given | forward × up | any other right-handed convention |
//!
//! Every convention is right-handed: right = forward × up. A file's point `p` becomes
//! `(p·right, p·forward, p·up)`.
//!
//! # Detection from the thorax markers
//! From the per-axis medians over the frames (robust to a few bad samples) of the markers the
//! landmark map gives for IJ, PX, C7, T8 and the shoulder (HHC, else AC):
//! - **up**: the ISB thorax axis Y_t (Wu et al. 2005: from the midpoint of PX and T8 to the
//!   midpoint of IJ and C7) when all four are there, else C7 − T8 or IJ − PX (C7 above T8, IJ
//!   above PX);
//! - **forward**: from the spine to the sternum (IJ − C7, else PX − T8), made perpendicular to up;
//! - **the shoulder lateral of the sternum**: the right shoulder lies on the +right side of IJ
//!   (ShoulderLab models the right arm).
//!
//! A direction is *unambiguous* when it is within [`DETECT_TOLERANCE_DEG`] of one signed file
//! axis. Then:
//! - with `--axes` given, a detected direction that disagrees with it is an error naming what
//!   was found and the `--axes` to pass; a convention whose forward axis comes from the markers
//!   needs the forward direction detected (else an error asking for `up=…,forward=…`);
//! - without `--axes`, an unambiguous up and forward are used and said
//!   ([`AxesReport::note`]); without thorax markers the default `zup` is used unchecked (and
//!   said); markers that show a direction but leave the other ambiguous are an error.
//! - in every case, a shoulder on the left of the sternum is an error (a left arm, or a
//!   left-handed axis set).

use std::fmt;

use super::{LandmarkMap, MarkerData, MotionError};
use crate::math::Vec3;

/// Largest angle between a detected direction and the file axis it is read as \[deg\]. The
/// thoracic spine (T8 → C7) and the sternum (PX → IJ) each lean about 20° from the vertical in
/// an upright subject (the reference trial: 19° and 20°), the ISB thorax axis much less; 35°
/// leaves room for a subject leaning 15° and refuses a direction halfway between two axes.
pub const DETECT_TOLERANCE_DEG: f64 = 35.0;

/// One of a file's axes with a sign: `+x`, `-z`, …
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SignedAxis {
    /// 0 = x, 1 = y, 2 = z.
    pub axis: u8,
    /// True for the negative direction.
    pub negative: bool,
}

impl SignedAxis {
    /// `+x`, `+y`, `+z`.
    pub const PX: SignedAxis = SignedAxis {
        axis: 0,
        negative: false,
    };
    /// `+y`.
    pub const PY: SignedAxis = SignedAxis {
        axis: 1,
        negative: false,
    };
    /// `+z`.
    pub const PZ: SignedAxis = SignedAxis {
        axis: 2,
        negative: false,
    };

    /// The unit vector in file coordinates.
    pub fn vector(self) -> Vec3 {
        let mut v = Vec3::zeros();
        v[self.axis as usize] = if self.negative { -1.0 } else { 1.0 };
        v
    }

    /// The signed axis nearest to `v` and the angle between them \[deg\]; `None` for a zero or
    /// non-finite `v`.
    pub fn nearest(v: &Vec3) -> Option<(SignedAxis, f64)> {
        let u = v.try_normalize(1e-12)?;
        if !u.iter().all(|c| c.is_finite()) {
            return None;
        }
        let (k, c) = (0..3)
            .map(|k| (k, u[k]))
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))?;
        let angle = c.abs().clamp(-1.0, 1.0).acos().to_degrees();
        Some((
            SignedAxis {
                axis: k as u8,
                negative: c < 0.0,
            },
            angle,
        ))
    }

    fn parse(text: &str) -> Option<SignedAxis> {
        let t = text.trim().to_ascii_lowercase();
        let (negative, name) = match t.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, t.strip_prefix('+').unwrap_or(&t)),
        };
        let axis = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return None,
        };
        Some(SignedAxis { axis, negative })
    }
}

impl fmt::Display for SignedAxis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = if self.negative { '-' } else { '+' };
        write!(f, "{s}{}", ['x', 'y', 'z'][self.axis as usize])
    }
}

/// A motion file's axis convention (module docs): its up axis and, where the convention fixes
/// it, its forward axis. The command line's `--axes`, the scenario's `motion_options.axes` and
/// the app's file dialog carry it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Axes {
    /// The file's up axis.
    pub up: SignedAxis,
    /// The file's forward axis (the subject's anterior); `None`: read from the thorax markers.
    pub forward: Option<SignedAxis>,
    /// The name it was given by (`zup`, `isb`, … or `custom`), for messages.
    pub name: AxesName,
}

/// The names of the conventions (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AxesName {
    /// ShoulderLab's own: +Z up, +Y forward, +X right.
    Zup,
    /// ISB / OpenSim: +Y up, +X forward, +Z right.
    Isb,
    /// A Z-up lab (Vicon, Qualisys, Visual3D, C3D): forward from the markers.
    ZupLab,
    /// A Y-up lab (OptiTrack Motive): forward from the markers.
    YupLab,
    /// Given as `up=…,forward=…`.
    Custom,
}

impl Axes {
    /// ShoulderLab's lab frame (the default).
    pub const ZUP: Axes = Axes {
        up: SignedAxis::PZ,
        forward: Some(SignedAxis::PY),
        name: AxesName::Zup,
    };
    /// ISB / OpenSim.
    pub const ISB: Axes = Axes {
        up: SignedAxis::PY,
        forward: Some(SignedAxis::PX),
        name: AxesName::Isb,
    };

    /// The names `--axes` takes, for messages.
    pub const CHOICES: &'static str = "zup, isb (or opensim), vicon, qualisys, c3d, visual3d, \
        motive (or optitrack), yup, or up=±x|y|z,forward=±x|y|z";

    /// Parse `--axes` (module docs' table); the error says what it takes.
    pub fn parse(text: &str) -> Result<Axes, String> {
        let t = text.trim().to_ascii_lowercase();
        let preset = match t.as_str() {
            "zup" => Some(Axes::ZUP),
            "isb" | "opensim" => Some(Axes::ISB),
            "vicon" | "qualisys" | "c3d" | "visual3d" => Some(Axes {
                up: SignedAxis::PZ,
                forward: None,
                name: AxesName::ZupLab,
            }),
            "motive" | "optitrack" | "yup" => Some(Axes {
                up: SignedAxis::PY,
                forward: None,
                name: AxesName::YupLab,
            }),
            _ => None,
        };
        if let Some(a) = preset {
            return Ok(a);
        }
        let bad = || format!("`{text}` is not an axis convention: use {}", Axes::CHOICES);
        let mut up = None;
        let mut forward = None;
        for part in t.split(',') {
            let (k, v) = part.split_once('=').ok_or_else(bad)?;
            let v = SignedAxis::parse(v).ok_or_else(bad)?;
            match k.trim() {
                "up" => up = Some(v),
                "forward" => forward = Some(v),
                _ => return Err(bad()),
            }
        }
        let up = up.ok_or_else(bad)?;
        if forward.is_some_and(|f| f.axis == up.axis) {
            return Err(format!(
                "`{text}`: up and forward must be different axes (e.g. up=+y,forward=+x)"
            ));
        }
        Ok(Axes {
            up,
            forward,
            name: AxesName::Custom,
        })
    }

    /// The rotation `lab_from_file` for a forward axis (this convention's, or `forward` where
    /// it has none): rows right, forward, up in file coordinates.
    fn lab_from_file(up: SignedAxis, forward: SignedAxis) -> crate::math::Rot {
        let (u, f) = (up.vector(), forward.vector());
        let r = f.cross(&u);
        crate::math::Rot::from_rows(&[r.transpose(), f.transpose(), u.transpose()])
    }
}

impl fmt::Display for Axes {
    /// `isb` for a preset with both axes; otherwise `up=+y,forward=+x` (forward left out
    /// where it comes from the markers).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (self.name, self.forward) {
            (AxesName::Zup, _) => f.write_str("zup"),
            (AxesName::Isb, _) => f.write_str("isb"),
            (_, Some(fw)) => write!(f, "up={},forward={fw}", self.up),
            (_, None) => write!(f, "up={}", self.up),
        }
    }
}

impl std::str::FromStr for Axes {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Axes::parse(s)
    }
}

/// How the convention used was known.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AxesSource {
    /// Given (`--axes`), and the thorax markers agree or say nothing.
    Given,
    /// Read from the thorax markers (no `--axes`, or a convention without a forward axis).
    Detected,
    /// No `--axes` and no thorax markers to read: the default `zup`, unchecked.
    Default,
}

/// What [`orient`] did.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxesReport {
    /// The file's up axis.
    pub up: SignedAxis,
    /// The file's forward axis.
    pub forward: SignedAxis,
    /// How they were known.
    pub source: AxesSource,
    /// One sentence for the user (printed as a note; in the summary JSON).
    pub note: String,
}

impl AxesReport {
    /// The rotation from the file's axes into the lab frame: `p_lab = lab_from_file * p_file`.
    pub fn lab_from_file(&self) -> crate::math::Rot {
        Axes::lab_from_file(self.up, self.forward)
    }

    /// The convention as `--axes` would take it (`zup`, `isb`, or `up=…,forward=…`).
    pub fn as_option(&self) -> String {
        Axes {
            up: self.up,
            forward: Some(self.forward),
            name: AxesName::Custom,
        }
        .named()
        .to_string()
    }
}

impl Axes {
    /// This convention under its preset name where one matches (zup, isb).
    fn named(self) -> Axes {
        if self.forward == Axes::ZUP.forward && self.up == Axes::ZUP.up {
            Axes::ZUP
        } else if self.forward == Axes::ISB.forward && self.up == Axes::ISB.up {
            Axes::ISB
        } else {
            self
        }
    }
}

/// What the thorax markers show, in file coordinates.
#[derive(Clone, Debug, Default)]
struct Evidence {
    /// The up direction, its nearest axis and the angle [deg], and which markers gave it.
    up: Option<(Vec3, SignedAxis, f64, String)>,
    /// The forward direction (perpendicular to up).
    forward: Option<(Vec3, SignedAxis, f64, String)>,
    /// The shoulder's offset from IJ, and which markers.
    shoulder: Option<(Vec3, String)>,
}

/// The median of a marker's present samples, per axis.
fn median_point(data: &MarkerData, marker: &str) -> Option<Vec3> {
    let samples: Vec<Vec3> = data
        .markers
        .get(marker)?
        .iter()
        .flatten()
        .copied()
        .collect();
    if samples.is_empty() {
        return None;
    }
    let mut out = Vec3::zeros();
    for k in 0..3 {
        let mut v: Vec<f64> = samples.iter().map(|p| p[k]).collect();
        v.sort_by(f64::total_cmp);
        out[k] = v[v.len() / 2];
    }
    Some(out)
}

fn evidence(data: &MarkerData, map: &LandmarkMap) -> Evidence {
    let at = |l: &str| {
        map.find_marker(l, data)
            .and_then(|m| median_point(data, m).map(|p| (m.to_string(), p)))
    };
    let (ij, px, c7, t8) = (at("IJ"), at("PX"), at("C7"), at("T8"));
    let shoulder = at("HHC").or_else(|| at("AC"));
    let mut ev = Evidence::default();
    let up = match (&ij, &px, &c7, &t8) {
        (Some(i), Some(p), Some(c), Some(t)) => Some((
            (i.1 + c.1) * 0.5 - (p.1 + t.1) * 0.5,
            format!(
                "the ISB thorax axis from the middle of {} and {} to the middle of {} and {}",
                p.0, t.0, i.0, c.0
            ),
        )),
        (_, _, Some(c), Some(t)) => Some((c.1 - t.1, format!("{} above {}", c.0, t.0))),
        (Some(i), Some(p), _, _) => Some((i.1 - p.1, format!("{} above {}", i.0, p.0))),
        _ => None,
    };
    if let Some((v, how)) = up {
        if let Some((axis, angle)) = SignedAxis::nearest(&v) {
            ev.up = Some((v.normalize(), axis, angle, how));
        }
    }
    let back_front = match (&ij, &c7, &px, &t8) {
        (Some(i), Some(c), _, _) => Some((i.1 - c.1, format!("{} in front of {}", i.0, c.0))),
        (_, _, Some(p), Some(t)) => Some((p.1 - t.1, format!("{} in front of {}", p.0, t.0))),
        _ => None,
    };
    if let (Some((v, how)), Some((u, ..))) = (back_front, &ev.up) {
        let h = v - u * v.dot(u);
        if let Some((axis, angle)) = SignedAxis::nearest(&h) {
            ev.forward = Some((h.normalize(), axis, angle, how));
        }
    }
    if let (Some(s), Some(i)) = (shoulder, ij) {
        ev.shoulder = Some((s.1 - i.1, format!("{} lateral of {}", s.0, i.0)));
    }
    ev
}

/// Rotate `data` from the file's axes into the lab frame (module docs), checking the
/// convention against the thorax markers; `chosen` is `--axes` (`None`: detect, else `zup`).
pub fn orient(
    data: &mut MarkerData,
    map: &LandmarkMap,
    chosen: Option<Axes>,
) -> Result<AxesReport, MotionError> {
    let file = data.source.clone();
    let err = |message: String| MotionError::Axes {
        file: file.clone(),
        message,
    };
    let ev = evidence(data, map);
    let clear = |d: &Option<(Vec3, SignedAxis, f64, String)>| {
        d.as_ref()
            .filter(|(_, _, angle, _)| *angle <= DETECT_TOLERANCE_DEG)
            .map(|(_, a, angle, how)| (*a, *angle, how.clone()))
    };
    let (up_seen, fw_seen) = (clear(&ev.up), clear(&ev.forward));
    let describe = |what: &str, d: &Option<(Vec3, SignedAxis, f64, String)>| match d {
        Some((v, a, angle, how)) => format!(
            "{what} is along {a} ({angle:.0}° off it; {how}: direction ({:.2}, {:.2}, {:.2}))",
            v.x, v.y, v.z
        ),
        None => format!("{what} is not shown by the markers"),
    };
    let (up, forward, source) = match chosen {
        Some(a) => {
            if let Some((u, _, how)) = &up_seen {
                if *u != a.up {
                    return Err(err(format!(
                        "--axes {a} has {} up, but the thorax markers show up along {u} ({how}); \
                         {}",
                        a.up,
                        suggestion(Some(*u), fw_seen.as_ref().map(|f| f.0))
                    )));
                }
            }
            match a.forward {
                Some(f) => {
                    if let Some((fs, _, how)) = &fw_seen {
                        if *fs != f {
                            return Err(err(format!(
                                "--axes {a} has {f} forward, but the thorax markers show forward \
                                 along {fs} ({how}); {}",
                                suggestion(Some(a.up), Some(*fs))
                            )));
                        }
                    }
                    (a.up, f, AxesSource::Given)
                }
                None => match &fw_seen {
                    Some((fs, _, _)) if fs.axis != a.up.axis => (a.up, *fs, AxesSource::Detected),
                    _ => {
                        return Err(err(format!(
                            "--axes {a} leaves the forward axis to the thorax markers, but {}; \
                             pass it as --axes up={},forward=±x|y|z",
                            describe("forward", &ev.forward),
                            a.up
                        )))
                    }
                },
            }
        }
        None => match (&up_seen, &fw_seen) {
            (Some((u, ..)), Some((f, ..))) if u.axis != f.axis => (*u, *f, AxesSource::Detected),
            (None, _) if ev.up.is_none() => (
                Axes::ZUP.up,
                Axes::ZUP.forward.unwrap_or(SignedAxis::PY),
                AxesSource::Default,
            ),
            // Up read as +z, nothing to say which way is forward: the default, its up checked.
            (Some((u, ..)), None) if *u == Axes::ZUP.up && ev.forward.is_none() => (
                Axes::ZUP.up,
                Axes::ZUP.forward.unwrap_or(SignedAxis::PY),
                AxesSource::Default,
            ),
            _ => {
                return Err(err(format!(
                    "the axis convention cannot be read from the thorax markers: {}; {}; pass \
                     --axes ({})",
                    describe("up", &ev.up),
                    describe("forward", &ev.forward),
                    Axes::CHOICES
                )))
            }
        },
    };
    let rot = Axes::lab_from_file(up, forward);
    if let Some((offset, how)) = &ev.shoulder {
        let lateral = (rot * offset).x;
        let span = offset.norm();
        if lateral < -0.25 * span {
            return Err(err(format!(
                "with {up} up and {forward} forward the shoulder is on the subject's left ({how}: \
                 {:.0} mm to the left); ShoulderLab models the right arm: a left arm's capture \
                 must be mirrored first, or the axes are left-handed (check --axes)",
                -lateral * 1000.0
            )));
        }
    }
    for samples in data.markers.values_mut() {
        for p in samples.iter_mut().flatten() {
            *p = rot * *p;
        }
    }
    let convention = Axes {
        up,
        forward: Some(forward),
        name: AxesName::Custom,
    }
    .named();
    let note = match source {
        AxesSource::Given => format!("axes: {convention} ({up} up, {forward} forward), as given"),
        AxesSource::Detected => format!(
            "axes: {up} up, {forward} forward, read from the thorax markers ({}; {}); pass \
             --axes {convention} to state it",
            up_seen.map(|u| u.2).unwrap_or_default(),
            fw_seen.map(|f| f.2).unwrap_or_default()
        ),
        AxesSource::Default => "axes: zup (+z up, +y forward), the default: the file has no \
             thorax markers (IJ, PX, C7, T8) to check it; pass --axes if the file is not Z-up"
            .to_string(),
    };
    Ok(AxesReport {
        up,
        forward,
        source,
        note,
    })
}

/// `pass --axes isb` for what the markers showed (a preset's name where one fits).
fn suggestion(up: Option<SignedAxis>, forward: Option<SignedAxis>) -> String {
    match (up, forward) {
        (Some(u), Some(f)) if u.axis != f.axis => {
            let a = Axes {
                up: u,
                forward: Some(f),
                name: AxesName::Custom,
            }
            .named();
            format!("pass --axes {a}")
        }
        (Some(u), _) => format!("pass --axes up={u},forward=±x|y|z"),
        _ => format!("pass --axes ({})", Axes::CHOICES),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// A thorax in ISB axes (X forward, Y up, Z right) [m], from the reference trial's first
    /// frame (rounded).
    fn isb_thorax() -> MarkerData {
        let pts = [
            ("IJ", Vec3::new(0.0, 0.0, 0.0)),
            ("PX", Vec3::new(0.052, -0.140, 0.001)),
            ("C7", Vec3::new(-0.129, 0.087, -0.005)),
            ("T8", Vec3::new(-0.197, -0.113, -0.015)),
            ("GH", Vec3::new(-0.054, -0.006, 0.138)),
        ];
        let markers: BTreeMap<String, Vec<Option<Vec3>>> = pts
            .iter()
            .map(|(n, p)| (n.to_string(), vec![Some(*p); 3]))
            .collect();
        MarkerData {
            source: "t.trc".into(),
            sample_rate_hz: 50.0,
            times_s: vec![0.0, 0.02, 0.04],
            markers,
        }
    }

    #[test]
    fn isb_is_detected_and_rotated() {
        let mut d = isb_thorax();
        let r = orient(&mut d, &LandmarkMap::default(), None).expect("detected");
        assert_eq!((r.up, r.forward), (SignedAxis::PY, SignedAxis::PX));
        assert_eq!(r.source, AxesSource::Detected);
        assert!(r.note.contains("--axes isb"), "{}", r.note);
        // GH is lateral (+x), IJ above PX (+z), the sternum in front of C7 (+y).
        let gh = d.markers["GH"][0].expect("present");
        assert!(gh.x > 0.1, "{gh:?}");
        let c7 = d.markers["C7"][0].expect("present");
        assert!(c7.y < -0.1 && c7.z > 0.05, "{c7:?}");
    }

    #[test]
    fn contradiction_names_what_was_found() {
        let mut d = isb_thorax();
        let before = d.clone();
        let e = orient(&mut d, &LandmarkMap::default(), Some(Axes::ZUP))
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains("+z up") && e.contains("+y") && e.contains("--axes isb"),
            "{e}"
        );
        assert_eq!(d, before);
    }

    #[test]
    fn parse_names_and_custom() {
        assert_eq!(Axes::parse("OpenSim"), Ok(Axes::ISB));
        let a = Axes::parse("up=-z,forward=+x").expect("custom");
        assert_eq!(a.up.to_string(), "-z");
        assert!(Axes::parse("up=+y,forward=-y").is_err());
        assert!(Axes::parse("sideways").expect_err("bad").contains("isb"));
        assert_eq!(Axes::parse("motive").expect("preset").forward, None);
    }

    #[test]
    fn left_shoulder_refused() {
        let mut d = isb_thorax();
        for p in d.markers.values_mut().flatten().flatten() {
            p.z = -p.z; // mirrored: the shoulder on the left
        }
        let e = orient(&mut d, &LandmarkMap::default(), Some(Axes::ISB))
            .expect_err("refused")
            .to_string();
        assert!(e.contains("left") && e.contains("right arm"), "{e}");
    }
}
