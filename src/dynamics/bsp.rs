//! Body segment parameters of the arm (docs/model.md §3): mass, centre-of-mass location and
//! principal moments of inertia of the hand, forearm and upper arm.
//!
//! In: a [`Subject`] (sex, mass M, stature S) and the segment lengths of a trial. Out: one
//! [`SegmentInertia`] per segment.
//!
//! Two parameter sets, selected by [`BspModel`]:
//! - [`BspModel::ZatsiorskyClauser`] (default, docs/model.md §3): mass and moments of inertia from
//!   the Zatsiorsky–Seluyanov mass/stature regressions `y = b0 + b1·M[kg] + b2·S[cm]`
//!   (Zatsiorsky V. M., *Kinetics of Human Motion*, Human Kinetics 2002, Tables A2.6 (male) and
//!   A2.7 (female); transcribed from the `body-segment-param` repository, Apache-2.0,
//!   `data/regr-mass-height/zats2-{M,F}-{mass,moi-ap,moi-ml,moi-si}.csv`); centre of mass from
//!   the CoM/segment-length ratios of Clauser C. E., McConville J. T., Young J. W. (1969)
//!   *Weight, volume and center of mass of segments of the human body*, AMRL-TR-69-70
//!   (`data/scaled-mass/clauser1969.csv`: arm 51.3 %, forearm 38.96 %, hand 18.02 % of the
//!   segment length from the proximal end).
//! - [`BspModel::DeLeva`] (documented alternative): de Leva P. (1996) *Adjustments to
//!   Zatsiorsky–Seluyanov's segment inertia parameters*, J. Biomech. 29(9):1223–1230, Table 4
//!   (`derived/deleva1996_table4_upper_limb.csv`): mass as % of body mass, CoM as % of the
//!   joint-centre length, radii of gyration as % of length, applied to the trial's own lengths.
//!
//! Axes. Moments are about the segment CoM along the segment axes of docs/model.md §3 (x long
//! axis). Upper arm and forearm: y is anterior and z the flexion axis (medio-lateral) in the
//! reference posture, so `I = (I_long, I_ap, I_ml)`. Hand: y points to the ulnar side
//! (medio-lateral in the anatomical position) and z palmar (antero-posterior), so
//! `I = (I_long, I_ml, I_ap)`. Zatsiorsky's "ap", "ml", "si" columns and de Leva's
//! "sagittal", "transverse", "longitudinal" radii are moments about the antero-posterior,
//! medio-lateral and longitudinal axes.
//!
//! **Decisions** (documented here, selectable by choosing the other model):
//! - Clauser's ratios are applied to the model's joint-centre lengths (HHC→EJC, EJC→WJC),
//!   although Clauser measured the arm from the acromion and the forearm to the radial styloid.
//!   Clauser's sample was 13 male cadavers; the ratios are used for both sexes.
//! - Clauser's hand ratio (18.02 %) is of the wrist-to-fingertip (dactylion) length, but the
//!   model's hand segment ends at the grip centre, which the model places at the third
//!   metacarpal head (MET3). The ratio is converted with de Leva's mean lengths
//!   (WJC–DAC3 / WJC–MET3: male 187.9 / 86.2 mm, female 170.1 / 78.0 mm), giving the CoM at
//!   39.3 % of WJC→grip.
//! - The regressions are linear fits to their samples; for subjects far outside them a mass or
//!   moment can come out ≤ 0. That is refused ([`BspError`]) rather than clamped.

use crate::math::Vec3;
use crate::model::subject::{Sex, Subject};

/// Which body-segment-parameter set to use (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum BspModel {
    /// Zatsiorsky–Seluyanov regressions (mass, inertia) + Clauser (1969) CoM ratios (docs/model.md §3).
    #[default]
    ZatsiorskyClauser,
    /// de Leva (1996) Table 4 (mass %, CoM %, radii of gyration %).
    DeLeva,
}

/// The three segments of the arm, distal to proximal (docs/model.md §3: hand 1, forearm 2, upper
/// arm 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Segment {
    /// Hand: WJC → grip centre.
    Hand,
    /// Forearm: EJC → WJC.
    Forearm,
    /// Upper arm: HHC → EJC.
    UpperArm,
}

impl Segment {
    /// All segments, distal to proximal.
    pub const ALL: [Segment; 3] = [Segment::Hand, Segment::Forearm, Segment::UpperArm];

    /// Lower-case name for messages (`hand`, `forearm`, `upper arm`).
    pub fn name(self) -> &'static str {
        match self {
            Segment::Hand => "hand",
            Segment::Forearm => "forearm",
            Segment::UpperArm => "upper arm",
        }
    }
}

/// Segment lengths between the joint centres \[m\].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SegmentLengths {
    /// Upper arm, HHC → EJC \[m\].
    pub upper_arm_m: f64,
    /// Forearm, EJC → WJC \[m\].
    pub forearm_m: f64,
    /// Hand, WJC → grip centre \[m\].
    pub hand_m: f64,
}

impl SegmentLengths {
    /// Length of one segment \[m\].
    pub fn get(&self, s: Segment) -> f64 {
        match s {
            Segment::Hand => self.hand_m,
            Segment::Forearm => self.forearm_m,
            Segment::UpperArm => self.upper_arm_m,
        }
    }

    /// Refuses lengths that are not finite or outside 1 cm … 1 m.
    pub fn validate(&self) -> Result<(), BspError> {
        for s in Segment::ALL {
            let v = self.get(s);
            if !(v.is_finite() && (0.01..=1.0).contains(&v)) {
                return Err(BspError::Length {
                    segment: s.name(),
                    value_m: v,
                });
            }
        }
        Ok(())
    }
}

/// Inertial parameters of one segment.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SegmentInertia {
    /// Mass \[kg\].
    pub mass_kg: f64,
    /// Centre of mass on the segment's long axis, as a fraction of the proximal → distal
    /// joint-centre distance, from the proximal end \[1\].
    pub com_fraction: f64,
    /// Principal moments of inertia about the CoM along the segment axes x, y, z \[kg·m²\]
    /// (module docs for the axes).
    pub inertia_kgm2: Vec3,
}

/// Inertial parameters of the hand, forearm and upper arm of one subject.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BodySegmentParameters {
    /// The parameter set they come from.
    pub model: BspModel,
    /// Hand.
    pub hand: SegmentInertia,
    /// Forearm.
    pub forearm: SegmentInertia,
    /// Upper arm.
    pub upper_arm: SegmentInertia,
}

/// Body segment parameters that cannot be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BspError {
    /// A segment length is not usable.
    #[error(
        "{segment} length {value_m} m is outside 0.01…1 m; check the joint-centre landmarks \
         and their units (metres)"
    )]
    Length {
        /// Segment name.
        segment: &'static str,
        /// Length \[m\].
        value_m: f64,
    },
    /// A regression gave a non-positive value for this subject.
    #[error(
        "the {model:?} regression gives {segment} {quantity} = {value} for this subject (mass \
         {mass_kg} kg, stature {stature_m} m), which is not positive; the subject is outside the \
         regression's sample — use the de Leva model (`BspModel::DeLeva`)"
    )]
    OutOfRange {
        /// Parameter set.
        model: BspModel,
        /// Segment name.
        segment: &'static str,
        /// Which quantity (`mass [kg]`, `I_ap [kg·m²]`, …).
        quantity: &'static str,
        /// The value.
        value: f64,
        /// Subject mass \[kg\].
        mass_kg: f64,
        /// Subject stature \[m\].
        stature_m: f64,
    },
}

/// Regression coefficients `(b0, b1 per kg, b2 per cm)`.
type Regr = (f64, f64, f64);

/// Zatsiorsky–Seluyanov regressions of one segment: mass \[kg\] and moments \[kg·cm²\] about
/// the antero-posterior, medio-lateral and longitudinal axes.
struct ZatsRow {
    mass: Regr,
    moi_ap: Regr,
    moi_ml: Regr,
    moi_si: Regr,
}

// Zatsiorsky (2002) Table A2.6 (male), rows hand, forearm, arm of
// zats2-M-{mass,moi-ap,moi-ml,moi-si}.csv (columns b0, b1, b2).
const ZATS_MALE_HAND: ZatsRow = ZatsRow {
    mass: (-0.1165, 0.0036, 0.00175),
    moi_ap: (-19.5, 0.17, 0.116),
    moi_ml: (-13.68, 0.088, 0.092),
    moi_si: (-6.26, 0.0762, 0.0347),
};
const ZATS_MALE_FOREARM: ZatsRow = ZatsRow {
    mass: (0.3185, 0.01445, -0.00114),
    moi_ap: (-64.0, 0.95, 0.34),
    moi_ml: (-67.9, 0.855, 0.376),
    moi_si: (5.66, 0.306, -0.088),
};
const ZATS_MALE_UPPER_ARM: ZatsRow = ZatsRow {
    mass: (0.250, 0.03012, -0.0027),
    moi_ap: (-250.7, 1.56, 1.512),
    moi_ml: (-232.0, 1.525, 1.343),
    moi_si: (-16.9, 0.662, 0.0435),
};
// Zatsiorsky (2002) Table A2.7 (female), rows hand, forearm, arm of
// zats2-F-{mass,moi-ap,moi-ml,moi-si}.csv.
const ZATS_FEMALE_HAND: ZatsRow = ZatsRow {
    mass: (-0.116, 0.0017, 0.002),
    moi_ap: (-5.71, 0.122, 0.035),
    moi_ml: (-5.79, 0.087, 0.034),
    moi_si: (-2.138, 0.053, 0.0073),
};
const ZATS_FEMALE_FOREARM: ZatsRow = ZatsRow {
    mass: (0.295, 0.009, 0.0003),
    moi_ap: (-132.1, 0.620, 0.825),
    moi_ml: (-138.5, 0.533, 0.887),
    moi_si: (7.4, 0.21, -0.08),
};
const ZATS_FEMALE_UPPER_ARM: ZatsRow = ZatsRow {
    mass: (0.206, 0.0053, 0.0066),
    moi_ap: (-151.4, 0.107, 1.554),
    moi_ml: (-330.4, -0.461, 2.67),
    moi_si: (-118.6, 1.19, 0.44),
};

/// Clauser et al. (1969) CoM location, % of segment length from the proximal end
/// (clauser1969.csv, column COM): arm.
pub const CLAUSER_UPPER_ARM_COM_PCT: f64 = 51.3;
/// Clauser et al. (1969) CoM location, % of segment length from the proximal end: forearm.
pub const CLAUSER_FOREARM_COM_PCT: f64 = 38.96;
/// Clauser et al. (1969) CoM location, % of the wrist-to-fingertip hand length from the wrist.
pub const CLAUSER_HAND_COM_PCT: f64 = 18.02;

/// de Leva (1996) Table 4 row: mass % of body mass, CoM % of length from the proximal joint
/// centre, radii of gyration % of length (sagittal = about the antero-posterior axis,
/// transverse = medio-lateral, longitudinal).
struct DeLevaRow {
    mass_pct: f64,
    com_pct: f64,
    r_sag_pct: f64,
    r_trans_pct: f64,
    r_long_pct: f64,
}

// de Leva (1996) Table 4 (deleva1996_table4_upper_limb.csv): upper arm SJC–EJC, forearm
// EJC–WJC, hand WJC–MET3.
const DELEVA_MALE: [DeLevaRow; 3] = [
    DeLevaRow {
        mass_pct: 0.61,
        com_pct: 79.00,
        r_sag_pct: 62.8,
        r_trans_pct: 51.3,
        r_long_pct: 40.1,
    },
    DeLevaRow {
        mass_pct: 1.62,
        com_pct: 45.74,
        r_sag_pct: 27.6,
        r_trans_pct: 26.5,
        r_long_pct: 12.1,
    },
    DeLevaRow {
        mass_pct: 2.71,
        com_pct: 57.72,
        r_sag_pct: 28.5,
        r_trans_pct: 26.9,
        r_long_pct: 15.8,
    },
];
const DELEVA_FEMALE: [DeLevaRow; 3] = [
    DeLevaRow {
        mass_pct: 0.56,
        com_pct: 74.74,
        r_sag_pct: 53.1,
        r_trans_pct: 45.4,
        r_long_pct: 33.5,
    },
    DeLevaRow {
        mass_pct: 1.38,
        com_pct: 45.59,
        r_sag_pct: 26.1,
        r_trans_pct: 25.7,
        r_long_pct: 9.4,
    },
    DeLevaRow {
        mass_pct: 2.55,
        com_pct: 57.54,
        r_sag_pct: 27.8,
        r_trans_pct: 26.0,
        r_long_pct: 14.8,
    },
];

/// de Leva (1996) Table 4 mean hand lengths WJC–DAC3 and WJC–MET3 \[mm\] (male, female), used
/// to convert Clauser's hand ratio to the model's wrist → grip length (module docs).
const DELEVA_HAND_DAC3_MET3_MM: [(f64, f64); 2] = [(187.9, 86.2), (170.1, 78.0)];

impl BodySegmentParameters {
    /// Parameters of `subject` with the chosen `model`; `lengths` are the trial's joint-centre
    /// lengths (used by de Leva's radii of gyration; the regressions do not need them).
    pub fn new(
        subject: &Subject,
        model: BspModel,
        lengths: &SegmentLengths,
    ) -> Result<Self, BspError> {
        lengths.validate()?;
        let sex_row = match subject.sex {
            Sex::Male => 0,
            Sex::Female => 1,
        };
        let out_of_range = |segment: Segment, quantity, value| BspError::OutOfRange {
            model,
            segment: segment.name(),
            quantity,
            value,
            mass_kg: subject.mass_kg,
            stature_m: subject.stature_m,
        };
        let mut segs = [SegmentInertia {
            mass_kg: 0.0,
            com_fraction: 0.0,
            inertia_kgm2: Vec3::zeros(),
        }; 3];
        for (k, seg) in Segment::ALL.into_iter().enumerate() {
            let si = match model {
                BspModel::ZatsiorskyClauser => {
                    let row = match (subject.sex, seg) {
                        (Sex::Male, Segment::Hand) => &ZATS_MALE_HAND,
                        (Sex::Male, Segment::Forearm) => &ZATS_MALE_FOREARM,
                        (Sex::Male, Segment::UpperArm) => &ZATS_MALE_UPPER_ARM,
                        (Sex::Female, Segment::Hand) => &ZATS_FEMALE_HAND,
                        (Sex::Female, Segment::Forearm) => &ZATS_FEMALE_FOREARM,
                        (Sex::Female, Segment::UpperArm) => &ZATS_FEMALE_UPPER_ARM,
                    };
                    // Zatsiorsky's regressions take stature in cm; moments come in kg·cm².
                    let eval = |(b0, b1, b2): Regr| {
                        b0 + b1 * subject.mass_kg + b2 * subject.stature_m * 100.0
                    };
                    let mass = eval(row.mass);
                    let (ap, ml, si) = (
                        eval(row.moi_ap) * 1e-4,
                        eval(row.moi_ml) * 1e-4,
                        eval(row.moi_si) * 1e-4,
                    );
                    for (q, v) in [
                        ("mass [kg]", mass),
                        ("I_ap [kg·m²]", ap),
                        ("I_ml [kg·m²]", ml),
                        ("I_long [kg·m²]", si),
                    ] {
                        if !(v.is_finite() && v > 0.0) {
                            return Err(out_of_range(seg, q, v));
                        }
                    }
                    let com_fraction = match seg {
                        Segment::UpperArm => CLAUSER_UPPER_ARM_COM_PCT / 100.0,
                        Segment::Forearm => CLAUSER_FOREARM_COM_PCT / 100.0,
                        Segment::Hand => {
                            let (dac3, met3) = DELEVA_HAND_DAC3_MET3_MM[sex_row];
                            CLAUSER_HAND_COM_PCT / 100.0 * dac3 / met3
                        }
                    };
                    SegmentInertia {
                        mass_kg: mass,
                        com_fraction,
                        inertia_kgm2: axes(seg, si, ap, ml),
                    }
                }
                BspModel::DeLeva => {
                    let row = match subject.sex {
                        Sex::Male => &DELEVA_MALE[k],
                        Sex::Female => &DELEVA_FEMALE[k],
                    };
                    let l = lengths.get(seg);
                    let mass = row.mass_pct / 100.0 * subject.mass_kg;
                    let i = |r_pct: f64| mass * (r_pct / 100.0 * l).powi(2);
                    SegmentInertia {
                        mass_kg: mass,
                        com_fraction: row.com_pct / 100.0,
                        inertia_kgm2: axes(
                            seg,
                            i(row.r_long_pct),
                            i(row.r_sag_pct),
                            i(row.r_trans_pct),
                        ),
                    }
                }
            };
            segs[k] = si;
        }
        Ok(Self {
            model,
            hand: segs[0],
            forearm: segs[1],
            upper_arm: segs[2],
        })
    }

    /// Parameters of one segment.
    pub fn get(&self, s: Segment) -> &SegmentInertia {
        match s {
            Segment::Hand => &self.hand,
            Segment::Forearm => &self.forearm,
            Segment::UpperArm => &self.upper_arm,
        }
    }

    /// Mass of the whole arm (hand + forearm + upper arm) \[kg\].
    pub fn arm_mass_kg(&self) -> f64 {
        self.hand.mass_kg + self.forearm.mass_kg + self.upper_arm.mass_kg
    }
}

/// Principal moments in segment axes (x, y, z) from (longitudinal, antero-posterior,
/// medio-lateral) moments (module docs).
fn axes(seg: Segment, long: f64, ap: f64, ml: f64) -> Vec3 {
    match seg {
        Segment::Hand => Vec3::new(long, ml, ap),
        Segment::Forearm | Segment::UpperArm => Vec3::new(long, ap, ml),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lengths() -> SegmentLengths {
        SegmentLengths {
            upper_arm_m: 0.30,
            forearm_m: 0.27,
            hand_m: 0.086,
        }
    }

    #[test]
    fn zatsiorsky_male_mean_close_to_de_leva_fractions() {
        let s = Subject::male_mean();
        let z =
            BodySegmentParameters::new(&s, BspModel::ZatsiorskyClauser, &lengths()).expect("ok");
        let d = BodySegmentParameters::new(&s, BspModel::DeLeva, &lengths()).expect("ok");
        // Hand by hand: −0.1165 + 0.0036·78.2 + 0.00175·182 = 0.4835 kg.
        assert!((z.hand.mass_kg - 0.4835).abs() < 1e-4);
        for seg in Segment::ALL {
            let (zm, dm) = (z.get(seg).mass_kg, d.get(seg).mass_kg);
            assert!((zm - dm).abs() / dm < 0.1, "{seg:?}: {zm} vs {dm}");
        }
        // Upper arm I_ap: (−250.7 + 1.56·78.2 + 1.512·182)·1e-4.
        let i_ap = (-250.7 + 1.56 * 78.2 + 1.512 * 182.0) * 1e-4;
        assert!((z.upper_arm.inertia_kgm2.y - i_ap).abs() < 1e-12);
    }

    #[test]
    fn female_presets_all_positive() {
        for name in Subject::PRESETS {
            let s = Subject::preset(name).expect("preset");
            for m in [BspModel::ZatsiorskyClauser, BspModel::DeLeva] {
                let p = BodySegmentParameters::new(&s, m, &lengths()).expect("in range");
                assert!(
                    p.arm_mass_kg() > 1.0 && p.arm_mass_kg() < 12.0,
                    "{name}: {p:?}"
                );
            }
        }
    }

    #[test]
    fn tiny_subject_refused_by_regression() {
        let s = Subject {
            name: "tiny".into(),
            sex: Sex::Male,
            stature_m: 1.0,
            mass_kg: 20.0,
            strength_nm: 10.0,
        };
        let e = BodySegmentParameters::new(&s, BspModel::ZatsiorskyClauser, &lengths())
            .expect_err("regression out of range");
        assert!(matches!(e, BspError::OutOfRange { .. }), "{e}");
    }
}
