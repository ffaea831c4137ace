//! The hand placed from the forearm, for captures without hand markers (issue 31; docs/model.md
//! §2.3, D-number in §11).
//!
//! In: a [`Motion`] with EJC and WJC but neither `grip` nor the metacarpal markers MCP2/MCP5,
//! and the subject's sex. Out: the same motion with `grip` added, and a [`HandPlacement`]
//! saying how (printed as a warning by every command, written into the summary JSON).
//!
//! Many shoulder captures put no marker on the hand (the OrthoLoad trials of the reference
//! folder have MCP2 and MCP5 empty). The model's hand segment runs from the wrist joint centre
//! WJC to the grip centre, which the model places at the third metacarpal head (MET3; the
//! asset's `grip` landmark). Without a hand marker the wrist's flexion and deviation are
//! unknown, so the hand is taken **in line with the forearm** (wrist neutral):
//!
//! `grip = WJC + L_hand · (WJC − EJC) / |WJC − EJC|`, with
//! `L_hand = (WJC–MET3 / EJC–WJC)_deLeva · median_frames |WJC − EJC|`.
//!
//! de Leva (1996), *Adjustments to Zatsiorsky–Seluyanov's segment inertia parameters*,
//! J Biomech 29(9):1223–1230, Table 4 (the mean segment lengths; `../shared/reference/bsp-tables`,
//! `data/zats-tables/zats-mean-{male,female}-comgyr.csv`): hand WJC–MET3 86.2 mm (male) and
//! 78.0 mm (female), forearm EJC–WJC 268.9 mm and 264.3 mm. The ratio scales the hand to the
//! subject's own forearm as the capture measures it.
//!
//! **Grip offset**: none across the forearm axis. The model's own grip lies 23 mm off the
//! WJC–forearm line at zero wrist angles (the asset's hand landmarks), on the palmar-ulnar
//! side of the closed fist; where that offset points depends on the forearm's pronation,
//! which a capture without hand markers does not give either, so it is not guessed. The hand's
//! orientation about its long axis comes from the styloids' line (US → RS), as the inverse
//! dynamics takes it where MCP5/MCP2 are missing. The grip's distance from the shoulder, which
//! sets the load's moment, is off by at most that 23 mm in about 600 mm.

use crate::math::Vec3;
use crate::model::subject::Sex;
use crate::motion::{Motion, MotionError};

/// de Leva (1996) Table 4, mean hand length WJC–MET3, male \[m\].
pub const DE_LEVA_HAND_WJC_MET3_MALE_M: f64 = 0.0862;
/// de Leva (1996) Table 4, mean hand length WJC–MET3, female \[m\].
pub const DE_LEVA_HAND_WJC_MET3_FEMALE_M: f64 = 0.0780;
/// de Leva (1996) Table 4, mean forearm length EJC–WJC, male \[m\].
pub const DE_LEVA_FOREARM_MALE_M: f64 = 0.2689;
/// de Leva (1996) Table 4, mean forearm length EJC–WJC, female \[m\].
pub const DE_LEVA_FOREARM_FEMALE_M: f64 = 0.2643;

/// The hand length as a fraction of the forearm length (module docs).
pub fn hand_to_forearm_ratio(sex: Sex) -> f64 {
    match sex {
        Sex::Male => DE_LEVA_HAND_WJC_MET3_MALE_M / DE_LEVA_FOREARM_MALE_M,
        Sex::Female => DE_LEVA_HAND_WJC_MET3_FEMALE_M / DE_LEVA_FOREARM_FEMALE_M,
    }
}

/// How the hand was placed (module docs).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HandPlacement {
    /// The hand length used, WJC → grip \[m\].
    pub hand_length_m: f64,
    /// The capture's forearm length, median over frames of |WJC − EJC| \[m\].
    pub forearm_length_m: f64,
    /// The ratio applied (de Leva 1996 Table 4).
    pub ratio: f64,
    /// The warning every command prints (and the summary JSON's note).
    pub note: String,
}

/// Whether `motion` needs the hand placed: no `grip` and not both MCP2 and MCP5.
pub fn needs_hand(motion: &Motion) -> bool {
    let has = |n: &str| motion.landmarks.contains_key(n);
    let measured_hand = has("grip") || (has("MCP2") && has("MCP5"));
    !measured_hand
}

/// Add `grip` from the forearm when [`needs_hand`] (module docs); `None` when the motion has
/// its hand. An error when EJC or WJC is missing or they coincide in some frame.
pub fn place_hand_from_forearm(
    motion: &mut Motion,
    sex: Sex,
) -> Result<Option<HandPlacement>, MotionError> {
    if !needs_hand(motion) {
        return Ok(None);
    }
    let missing = |l: &str| MotionError::MissingLandmark {
        file: motion.source.clone(),
        landmark: l.to_string(),
        looked_for: format!(
            "\"{l}\" (the hand is placed from the forearm when the file has no grip or hand \
             markers, which needs EJC and WJC)"
        ),
    };
    let ejc = motion.landmarks.get("EJC").ok_or_else(|| missing("EJC"))?;
    let wjc = motion.landmarks.get("WJC").ok_or_else(|| missing("WJC"))?;
    let mut lengths: Vec<f64> = ejc.iter().zip(wjc).map(|(e, w)| (w - e).norm()).collect();
    if let Some(i) = lengths.iter().position(|l| l.is_nan() || *l <= 1e-4) {
        return Err(MotionError::Invalid {
            file: motion.source.clone(),
            message: format!(
                "frame {}: EJC and WJC coincide, so the forearm axis that places the hand is \
                 undefined; map a grip marker, or fix the elbow and wrist markers",
                i + 1
            ),
        });
    }
    lengths.sort_by(f64::total_cmp);
    let forearm = lengths[lengths.len() / 2];
    let ratio = hand_to_forearm_ratio(sex);
    let hand = ratio * forearm;
    let grip: Vec<Vec3> = ejc
        .iter()
        .zip(wjc)
        .map(|(e, w)| w + (w - e).normalize() * hand)
        .collect();
    motion.landmarks.insert("grip".into(), grip);
    let note = format!(
        "{}: no hand markers (grip, MCP2/MCP5): the hand is placed in line with the forearm, \
         wrist neutral, its grip centre {:.0} mm beyond WJC ({:.3} × the forearm's {:.0} mm; \
         de Leva 1996 Table 4 WJC–MET3/EJC–WJC, {}); map a grip marker to use the measured hand",
        motion.source,
        hand * 1000.0,
        ratio,
        forearm * 1000.0,
        match sex {
            Sex::Male => "male",
            Sex::Female => "female",
        }
    );
    Ok(Some(HandPlacement {
        hand_length_m: hand,
        forearm_length_m: forearm,
        ratio,
        note,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn arm(with: &[&str]) -> Motion {
        let mut landmarks = BTreeMap::new();
        landmarks.insert("EJC".to_string(), vec![Vec3::new(0.2, 0.0, 1.0); 3]);
        landmarks.insert("WJC".to_string(), vec![Vec3::new(0.2, 0.27, 1.0); 3]);
        for n in with {
            landmarks.insert(n.to_string(), vec![Vec3::new(0.2, 0.35, 1.0); 3]);
        }
        Motion {
            source: "m.trc".into(),
            sample_rate_hz: 25.0,
            times_s: vec![0.0, 0.04, 0.08],
            landmarks,
        }
    }

    #[test]
    fn hand_in_line_with_forearm_de_leva_length() {
        let mut m = arm(&[]);
        let p = place_hand_from_forearm(&mut m, Sex::Male)
            .expect("placed")
            .expect("needed");
        let g = m.landmarks["grip"][0];
        let expect = 0.27 * 86.2 / 268.9;
        assert!((g.y - 0.27 - expect).abs() < 1e-12, "{g:?}");
        assert!((g.x - 0.2).abs() < 1e-12 && (g.z - 1.0).abs() < 1e-12);
        assert!(p.note.contains("de Leva"), "{}", p.note);
    }

    #[test]
    fn measured_hand_is_kept() {
        let mut m = arm(&["grip"]);
        assert!(matches!(
            place_hand_from_forearm(&mut m, Sex::Female),
            Ok(None)
        ));
        let mut m = arm(&["MCP2", "MCP5"]);
        assert!(matches!(
            place_hand_from_forearm(&mut m, Sex::Female),
            Ok(None)
        ));
        assert!(!m.landmarks.contains_key("grip"));
    }
}
