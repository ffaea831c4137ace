//! A scenario as a shareable link: the URL fragment of the browser build
//! (`#subject=male-mean&az=0&el=35&dist=85&load=25&theta=1`), so that a teacher can send the
//! exact trial. Read when the page loads or its fragment changes, written as the user edits.
//!
//! In: a [`Scenario`] or a fragment (with or without the leading `#`). Out: the other, or an
//! error naming the field, the text and the accepted range. Keys:
//! - `subject`: a preset name ([`Subject::PRESETS`]); `sex` (`male`/`female`), `stature` \[m\],
//!   `mass` \[kg\], `strength` [N·m] edit it and are written only where they differ from it;
//! - `az`, `el` \[deg\], `dist` [% of maximum reach]: the reach target;
//! - `load` [% of strength] or `loadkg` \[kg\]: the hand load;
//! - `hf`: the external hand force `FX,FY,FZ` \[N\], lab frame, on the hand (docs/model.md §3.4;
//!   written only when not zero; |F| within [`HAND_FORCE_RANGE`]);
//! - `theta`: the stability multiplier ϑ;
//! - `window`: the exertion window `START:END` \[s\] (written only when set);
//! - `mode`: `posture` for posture mode ([`super::Mode`]; written only then), with the angles
//!   \[deg\] `plane`, `elev`, `rot`, `elbow`, `forearm`, `torso`, `leanaz` (the lean's
//!   direction) and `twist` (the torso's, D58; these two written only when not 0) in the ranges of [`super::posture::ANGLE_FIELDS`].
//!   A link without `mode` is a trial (every link written before posture mode), so an angle
//!   key needs `mode=posture`. The reach target is written in both modes: it is kept, and
//!   switching back returns to it.
//!
//! The ranges are the app's sliders ([`super::FieldRange`]), so that a link gives only what the
//! panel can show. A motion file cannot travel in a link: the fragment describes the
//! synthesized reach. The link is read by the browser build (`src/web.rs`) and tested here,
//! without a GPU.

use crate::analysis::exertion::WindowError;
use crate::model::subject::{Sex, Subject};

use super::posture::ANGLE_FIELDS;
use super::{
    FieldRange, HandForce, Load, Mode, Scenario, AZIMUTH_RANGE, DISTANCE_RANGE, ELEVATION_RANGE,
    HAND_FORCE_RANGE, LOAD_KG_RANGE, LOAD_PCT_RANGE, MASS_RANGE, STATURE_RANGE, STRENGTH_RANGE,
    THETA_RANGE,
};

/// Accepted range of each numeric key (the app's sliders).
const RANGES: [(&str, FieldRange); 9] = [
    ("az", AZIMUTH_RANGE),
    ("el", ELEVATION_RANGE),
    ("dist", DISTANCE_RANGE),
    ("load", LOAD_PCT_RANGE),
    ("loadkg", LOAD_KG_RANGE),
    ("theta", THETA_RANGE),
    ("stature", STATURE_RANGE),
    ("mass", MASS_RANGE),
    ("strength", STRENGTH_RANGE),
];

/// A link the app cannot use: the key, the text and what it takes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinkError {
    /// A part without `=`.
    #[error("link: `{part}` is not key=value")]
    NotKeyValue {
        /// The part.
        part: String,
    },
    /// A subject that is not a preset.
    #[error("link: subject `{name}` is not a preset; use one of {}", Subject::PRESETS.join(", "))]
    Subject {
        /// The name given.
        name: String,
    },
    /// A sex other than male or female.
    #[error("link: sex `{text}` is not `male` or `female`")]
    Sex {
        /// The text given.
        text: String,
    },
    /// A hand force that is not three finite numbers, or too large.
    #[error("link: hf = `{text}`: {reason}")]
    HandForce {
        /// The text.
        text: String,
        /// Why.
        reason: String,
    },
    /// A window that is not START:END.
    #[error("link: window = `{text}`: {reason}")]
    Window {
        /// The text.
        text: String,
        /// Why.
        reason: String,
    },
    /// A mode other than trial or posture.
    #[error("link: mode `{text}` is not `trial` or `posture`")]
    Mode {
        /// The text given.
        text: String,
    },
    /// A posture angle in a link that is not in posture mode.
    #[error("link: `{key}` is an angle of posture mode; add mode=posture")]
    AngleInTrialMode {
        /// The key.
        key: String,
    },
    /// A key the link does not have.
    #[error("link: unknown key `{key}`; the keys are {known}")]
    UnknownKey {
        /// The key.
        key: String,
        /// The keys it has.
        known: String,
    },
    /// A value that is not a number.
    #[error("link: {key} = `{text}` is not a number")]
    NotANumber {
        /// The key.
        key: String,
        /// The text.
        text: String,
    },
    /// A number outside the key's range.
    #[error("link: {key} = {text} is outside {} to {}{}", range.min, range.max,
        if range.unit.is_empty() { String::new() } else { format!(" {}", range.unit) })]
    OutOfRange {
        /// The key.
        key: String,
        /// The text.
        text: String,
        /// Its range.
        range: FieldRange,
    },
}

/// The fragment for `s` (no leading `#`).
pub fn scenario_to_fragment(s: &Scenario) -> String {
    let mut parts: Vec<(&str, String)> = vec![("subject", escape(&s.subject.name))];
    let preset = Subject::preset(&s.subject.name);
    let differs = |f: fn(&Subject) -> f64| preset.as_ref().is_none_or(|p| f(p) != f(&s.subject));
    if preset.as_ref().is_none_or(|p| p.sex != s.subject.sex) {
        let sex = match s.subject.sex {
            Sex::Male => "male",
            Sex::Female => "female",
        };
        parts.push(("sex", sex.into()));
    }
    if differs(|p| p.stature_m) {
        parts.push(("stature", number(s.subject.stature_m)));
    }
    if differs(|p| p.mass_kg) {
        parts.push(("mass", number(s.subject.mass_kg)));
    }
    if differs(|p| p.strength_nm) {
        parts.push(("strength", number(s.subject.strength_nm)));
    }
    parts.push(("az", number(s.target.azimuth_deg)));
    parts.push(("el", number(s.target.elevation_deg)));
    parts.push(("dist", number(s.target.distance_pct)));
    match s.load {
        Load::PercentOfStrength(p) => parts.push(("load", number(p))),
        Load::Kg(kg) => parts.push(("loadkg", number(kg))),
    }
    if !s.hand_force.is_zero() {
        // Numbers and commas only: nothing to escape.
        parts.push(("hf", s.hand_force.to_string()));
    }
    parts.push(("theta", number(s.theta)));
    if let Some(w) = s.window {
        parts.push(("window", escape(&w.to_string())));
    }
    if s.mode == Mode::Posture {
        parts.push(("mode", Mode::Posture.name().into()));
        for (f, v) in ANGLE_FIELDS.iter().zip(s.posture.values()) {
            if !matches!(f.key, "leanaz" | "twist") || v != 0.0 {
                parts.push((f.key, number(v)));
            }
        }
    }
    parts
        .iter()
        .map(|(k, v)| format!("{k}={v}"))
        .collect::<Vec<_>>()
        .join("&")
}

/// `base` with the fields the fragment gives (the rest kept; a motion file dropped, as the link
/// describes the synthesized reach or a posture; trial mode unless the link says
/// `mode=posture`). An empty fragment gives `base` unchanged.
pub fn apply_fragment(base: &Scenario, fragment: &str) -> Result<Scenario, LinkError> {
    let fragment = fragment.strip_prefix('#').unwrap_or(fragment).trim();
    if fragment.is_empty() {
        return Ok(base.clone());
    }
    let mut pairs = Vec::new();
    for part in fragment.split('&').filter(|p| !p.is_empty()) {
        let (k, v) = part.split_once('=').ok_or_else(|| LinkError::NotKeyValue {
            part: unescape(part),
        })?;
        pairs.push((unescape(k), unescape(v)));
    }
    let mut s = base.clone();
    s.file = None;
    s.mode = Mode::Trial;
    let mut angle_key = None;
    // The subject first: the other keys edit it.
    if let Some((_, name)) = pairs.iter().find(|(k, _)| k == "subject") {
        s.subject =
            Subject::preset(name).ok_or_else(|| LinkError::Subject { name: name.clone() })?;
    }
    for (k, v) in &pairs {
        match k.as_str() {
            "subject" => {}
            "mode" => {
                s.mode = match v.as_str() {
                    "trial" => Mode::Trial,
                    "posture" => Mode::Posture,
                    _ => return Err(LinkError::Mode { text: v.clone() }),
                }
            }
            key if ANGLE_FIELDS.iter().any(|f| f.key == key) => {
                let Some(k) = ANGLE_FIELDS.iter().position(|f| f.key == key) else {
                    unreachable!("matched above")
                };
                let x = parse_in(key, v, ANGLE_FIELDS[k].range)?;
                *s.posture.values_mut()[k] = x;
                angle_key.get_or_insert_with(|| key.to_string());
            }
            "hf" => s.hand_force = parse_hand_force(v)?,
            "window" => {
                s.window = Some(v.parse().map_err(|e: WindowError| LinkError::Window {
                    text: v.clone(),
                    reason: e.to_string(),
                })?)
            }
            "sex" => {
                s.subject.sex = match v.as_str() {
                    "male" => Sex::Male,
                    "female" => Sex::Female,
                    _ => return Err(LinkError::Sex { text: v.clone() }),
                }
            }
            key => {
                let x = parse(key, v)?;
                match key {
                    "az" => s.target.azimuth_deg = x,
                    "el" => s.target.elevation_deg = x,
                    "dist" => s.target.distance_pct = x,
                    "load" => s.load = Load::PercentOfStrength(x),
                    "loadkg" => s.load = Load::Kg(x),
                    "theta" => s.theta = x,
                    "stature" => s.subject.stature_m = x,
                    "mass" => s.subject.mass_kg = x,
                    _ => s.subject.strength_nm = x,
                }
            }
        }
    }
    if let (Mode::Trial, Some(key)) = (s.mode, angle_key) {
        return Err(LinkError::AngleInTrialMode { key });
    }
    Ok(s)
}

/// A numeric key's value, checked against its range.
fn parse(key: &str, text: &str) -> Result<f64, LinkError> {
    let Some((_, range)) = RANGES.iter().find(|r| r.0 == key) else {
        let known: Vec<&str> = ["subject", "sex", "window", "hf", "mode"]
            .into_iter()
            .chain(RANGES.iter().map(|r| r.0))
            .chain(ANGLE_FIELDS.iter().map(|f| f.key))
            .collect();
        return Err(LinkError::UnknownKey {
            key: key.to_string(),
            known: known.join(", "),
        });
    };
    parse_in(key, text, *range)
}

/// A number in `range`.
fn parse_in(key: &str, text: &str, range: FieldRange) -> Result<f64, LinkError> {
    let x: f64 = text.trim().parse().map_err(|_| LinkError::NotANumber {
        key: key.to_string(),
        text: text.to_string(),
    })?;
    if !range.contains(x) {
        return Err(LinkError::OutOfRange {
            key: key.to_string(),
            text: text.to_string(),
            range,
        });
    }
    Ok(x)
}

/// The `hf` key's value: `FX,FY,FZ` [N] with |F| in [`HAND_FORCE_RANGE`].
fn parse_hand_force(text: &str) -> Result<HandForce, LinkError> {
    let bad = |reason: String| LinkError::HandForce {
        text: text.to_string(),
        reason,
    };
    let f: HandForce = text
        .parse()
        .map_err(|e: super::HandForceError| bad(e.to_string()))?;
    if !HAND_FORCE_RANGE.contains(f.magnitude_n()) {
        return Err(bad(format!(
            "|F| = {} N is outside {} to {} {}",
            f.magnitude_n(),
            HAND_FORCE_RANGE.min,
            HAND_FORCE_RANGE.max,
            HAND_FORCE_RANGE.unit
        )));
    }
    Ok(f)
}

/// Shortest text that reads back as the same number.
fn number(x: f64) -> String {
    format!("{x}")
}

/// Percent-encode what is not safe in a fragment value.
fn escape(text: &str) -> String {
    let mut out = String::new();
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-_.~".contains(&b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// Undo percent-encoding (invalid escapes are kept as they are).
fn unescape(text: &str) -> String {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = |c: u8| (c as char).to_digit(16);
        if bytes[i] == b'%' && i + 2 < bytes.len() {
            if let (Some(h), Some(l)) = (hex(bytes[i + 1]), hex(bytes[i + 2])) {
                out.push((h * 16 + l) as u8);
                i += 3;
                continue;
            }
        }
        out.push(if bytes[i] == b'+' { b' ' } else { bytes[i] });
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scenario_reads_back_from_its_fragment() {
        let s = Scenario::default();
        let f = scenario_to_fragment(&s);
        assert_eq!(f, "subject=male-mean&az=0&el=35&dist=85&load=25&theta=1");
        assert_eq!(apply_fragment(&Scenario::default(), &f), Ok(s));
    }

    #[test]
    fn an_edited_subject_and_a_load_in_kg_round_trip() {
        let mut s = Scenario {
            subject: Subject::preset("female-5th").expect("preset"),
            ..Scenario::default()
        };
        s.subject.mass_kg = 51.5;
        s.subject.sex = Sex::Male;
        s.load = Load::Kg(2.25);
        s.theta = 0.45;
        s.target.azimuth_deg = -12.5;
        let f = scenario_to_fragment(&s);
        assert!(f.contains("sex=male") && f.contains("mass=51.5") && f.contains("loadkg=2.25"));
        assert!(
            !f.contains("stature"),
            "unchanged preset fields stay out: {f}"
        );
        let back = apply_fragment(&Scenario::default(), &format!("#{f}")).expect("parses");
        assert_eq!(back, s);
    }

    #[test]
    fn a_partial_link_changes_only_its_keys_and_drops_a_motion_file() {
        let base = Scenario {
            file: Some("trial.trc".into()),
            ..Scenario::default()
        };
        let s = apply_fragment(&base, "#theta=0.4").expect("parses");
        assert_eq!(s.theta, 0.4);
        assert_eq!(s.file, None);
        assert_eq!(s.subject, base.subject);
        assert_eq!(s.load, base.load);
        assert_eq!(apply_fragment(&base, "#"), Ok(base.clone()));
    }

    #[test]
    fn bad_links_name_the_key_and_the_value() {
        let base = Scenario::default();
        let err = |f: &str| apply_fragment(&base, f).expect_err(f).to_string();
        assert!(err("theta=abc").contains("theta = `abc` is not a number"));
        assert!(err("theta=2").contains("theta = 2 is outside 0.4 to 1"));
        assert!(err("load=NaN").contains("load"));
        assert!(err("el=95").contains("-30 to 90 °"));
        assert!(err("subject=giant").contains("`giant` is not a preset"));
        assert!(err("speed=3").contains("unknown key `speed`"));
        assert!(err("theta").contains("`theta` is not key=value"));
        assert!(err("sex=x").contains("sex `x`"));
    }

    #[test]
    fn a_hand_force_round_trips_and_is_left_out_when_zero() {
        let s = Scenario {
            hand_force: HandForce::new(0.0, -20.0, 12.5),
            ..Scenario::default()
        };
        let f = scenario_to_fragment(&s);
        assert_eq!(
            f,
            "subject=male-mean&az=0&el=35&dist=85&load=25&hf=0,-20,12.5&theta=1"
        );
        assert_eq!(apply_fragment(&Scenario::default(), &f), Ok(s.clone()));
        // An encoded comma reads the same; a link without `hf` keeps the base's force.
        let encoded = f.replace(',', "%2C");
        assert_eq!(
            apply_fragment(&Scenario::default(), &encoded),
            Ok(s.clone())
        );
        assert_eq!(
            apply_fragment(&s, "theta=0.5").map(|t| t.hand_force),
            Ok(s.hand_force)
        );
        assert!(!scenario_to_fragment(&Scenario::default()).contains("hf"));
    }

    #[test]
    fn bad_hand_forces_in_a_link_are_named() {
        let base = Scenario::default();
        let err = |f: &str| apply_fragment(&base, f).expect_err(f).to_string();
        assert!(err("hf=1,2").contains("hf = `1,2`"), "{}", err("hf=1,2"));
        assert!(err("hf=a,b,c").contains("FX,FY,FZ"));
        assert!(err("hf=nan,0,0").contains("finite"));
        assert!(err("hf=0,0,-600").contains("outside 0 to 500 N"));
        assert!(err("speed=3").contains("hf"));
    }

    #[test]
    fn a_posture_round_trips_with_its_mode_and_a_trial_link_has_neither() {
        let mut s = Scenario {
            mode: Mode::Posture,
            theta: 0.7,
            ..Scenario::default()
        };
        s.posture.plane_deg = 45.5;
        s.posture.elbow_deg = 100.0;
        s.posture.torso_deg = -12.25;
        let f = scenario_to_fragment(&s);
        assert_eq!(
            f,
            "subject=male-mean&az=0&el=35&dist=85&load=25&theta=0.7\
             &mode=posture&plane=45.5&elev=60&rot=0&elbow=100&forearm=0&torso=-12.25"
        );
        assert_eq!(apply_fragment(&Scenario::default(), &f), Ok(s.clone()));
        s.posture.lean_azimuth_deg = 30.0;
        let f = scenario_to_fragment(&s);
        assert!(f.ends_with("&leanaz=30"), "{f}");
        assert_eq!(apply_fragment(&Scenario::default(), &f), Ok(s.clone()));
        s.posture.twist_deg = 20.5;
        let f = scenario_to_fragment(&s);
        assert!(f.ends_with("&leanaz=30&twist=20.5"), "{f}");
        assert_eq!(apply_fragment(&Scenario::default(), &f), Ok(s.clone()));
        assert!(
            apply_fragment(&Scenario::default(), "mode=posture&twist=41")
                .expect_err("beyond the twist range")
                .to_string()
                .contains("41")
        );
        // The same scenario back in trial mode: the link of the trial, as before posture mode.
        let trial = Scenario {
            mode: Mode::Trial,
            ..s.clone()
        };
        let t = scenario_to_fragment(&trial);
        assert!(!t.contains("mode") && !t.contains("plane"), "{t}");
        // A link without a mode is a trial, whatever the base; the base's angles are kept.
        let back = apply_fragment(&s, &t).expect("parses");
        assert_eq!(back.mode, Mode::Trial);
        assert_eq!(back.posture, s.posture);
        assert_eq!(
            apply_fragment(&s, "mode=posture&theta=0.5").map(|b| (b.mode, b.posture)),
            Ok((Mode::Posture, s.posture)),
            "angles the link leaves out are the base's"
        );
    }

    #[test]
    fn bad_posture_links_name_the_key() {
        let base = Scenario::default();
        let err = |f: &str| apply_fragment(&base, f).expect_err(f).to_string();
        assert!(err("mode=pose").contains("mode `pose`"));
        assert!(err("elbow=90").contains("`elbow` is an angle of posture mode"));
        assert!(err("mode=posture&elbow=200").contains("elbow = 200 is outside 0 to 150 °"));
        assert!(err("mode=posture&torso=x").contains("torso = `x` is not a number"));
        assert!(err("speed=3").contains("leanaz"));
    }

    #[test]
    fn escaping_round_trips() {
        assert_eq!(unescape(&escape("a b&c=d%é")), "a b&c=d%é");
        assert_eq!(unescape("100%"), "100%");
        assert_eq!(unescape("%4"), "%4");
    }
}
