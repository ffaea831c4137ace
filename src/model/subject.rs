//! Subjects and uniform scaling of the reference body (docs/model.md §2.1, §4.2).
//!
//! In: sex, stature, mass, strength. Out: the scale factor applied to every bone, attachment,
//! wrapping surface and contact point of the reference asset.

use serde::{Deserialize, Serialize};

use crate::model::asset::ModelAsset;

/// Sex of a subject (selects regression tables in later stages).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sex {
    /// Male.
    Male,
    /// Female.
    Female,
}

/// A subject (docs/model.md §2.1).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subject {
    /// Preset or user name.
    pub name: String,
    /// Sex.
    pub sex: Sex,
    /// Stature S \[m\].
    pub stature_m: f64,
    /// Body mass M \[kg\].
    pub mass_kg: f64,
    /// Shoulder torque strength τS \[N·m\].
    pub strength_nm: f64,
}

/// A subject value outside what a person can have.
#[derive(Debug, Clone, thiserror::Error, PartialEq)]
#[error("subject field `{field}` = {value} {unit} is outside {min}…{max} {unit}: {hint}")]
pub struct SubjectError {
    /// Field.
    pub field: &'static str,
    /// Value.
    pub value: f64,
    /// Unit.
    pub unit: &'static str,
    /// Lower limit.
    pub min: f64,
    /// Upper limit.
    pub max: f64,
    /// What to do.
    pub hint: &'static str,
}

/// Default shoulder torque strength τS of a male subject \[N·m\] (dissertation Table 2.1 mean).
pub const MALE_DEFAULT_STRENGTH_NM: f64 = 52.3;
/// Default shoulder torque strength τS of a female subject \[N·m\] (dissertation Table 2.1 mean).
pub const FEMALE_DEFAULT_STRENGTH_NM: f64 = 30.0;

/// A population percentile of a percentile preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Percentile {
    /// 5th percentile.
    P5,
    /// 50th percentile (median).
    P50,
    /// 95th percentile.
    P95,
}

/// How τS is set for a percentile preset (docs/model.md §2.1 gives only the sex defaults).
///
/// **Decision**: [`StrengthRule::SexDefault`] is the default. τS is a measured strength; the
/// dissertation publishes only the means of its 10 + 10 subjects (Table 2.1), and no survey in
/// the project gives strength by stature or mass percentile. Scaling by body mass would make the
/// 95th-percentile man (131.8 kg, much of it fat mass) 88 N·m, an extrapolation without data.
/// [`StrengthRule::MassRatio`] is offered for sensitivity studies: τS = τS,sex · M / M_sex with
/// M_sex the Table 2.1 mean mass of that sex (78.2 kg male, 57.9 kg female).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StrengthRule {
    /// τS = the sex default (52.3 N·m male, 30.0 N·m female).
    SexDefault,
    /// τS = the sex default scaled by body mass over the Table 2.1 mean mass of that sex.
    MassRatio,
}

/// Stature \[m\] and body mass \[kg\] percentiles of U.S. adults aged 20 and older, from ONE
/// survey: NHANES August 2021–August 2023, Fryar CD, Gu Q, Afful J, Carroll MD, Ogden CL.
/// *Anthropometric reference data for children and adults: United States, August 2021–August
/// 2023.* Vital Health Stat 3(50), 2025, DOI 10.15620/cdc/174595 (public domain).
///
/// - Table 7 (height, cm, "20 and older"): male 5th 162.2, 50th 175.2, 95th 187.2;
///   female 5th 149.6, 50th 161.2, 95th 172.5.
/// - Table 3 (weight, kg, "20 and older"; pregnant females excluded): male 5th 60.9,
///   50th 86.6, 95th 131.8; female 5th 50.7, 50th 73.5, 95th 119.2.
///
/// Cross-checked against the same report's Tables 8 (inches) and 4 (pounds): e.g. male 95th
/// 73.7 in = 187.2 cm, 290.6 lb = 131.8 kg; female 5th 58.9 in = 149.6 cm, 111.8 lb = 50.7 kg.
///
/// The percentiles are **marginal**: a person at the 5th percentile of stature is not at the
/// 5th percentile of mass. Pairing the same percentile of both is the usual design convention
/// for "5th-percentile female" manikins, not a joint percentile of the population.
/// Rows: (sex, percentile, stature \[m\], mass \[kg\]).
pub const NHANES_2021_2023_PERCENTILES: [(Sex, Percentile, f64, f64); 6] = [
    (Sex::Female, Percentile::P5, 1.496, 50.7),
    (Sex::Female, Percentile::P50, 1.612, 73.5),
    (Sex::Female, Percentile::P95, 1.725, 119.2),
    (Sex::Male, Percentile::P5, 1.622, 60.9),
    (Sex::Male, Percentile::P50, 1.752, 86.6),
    (Sex::Male, Percentile::P95, 1.872, 131.8),
];

impl Subject {
    /// Dissertation Table 2.1 mean male: 182.0 cm, 78.2 kg, τS 52.3 N·m.
    pub fn male_mean() -> Self {
        Self {
            name: "male-mean".into(),
            sex: Sex::Male,
            stature_m: 1.820,
            mass_kg: 78.2,
            strength_nm: MALE_DEFAULT_STRENGTH_NM,
        }
    }

    /// Dissertation Table 2.1 mean female: 163.5 cm, 57.9 kg, τS 30.0 N·m.
    pub fn female_mean() -> Self {
        Self {
            name: "female-mean".into(),
            sex: Sex::Female,
            stature_m: 1.635,
            mass_kg: 57.9,
            strength_nm: FEMALE_DEFAULT_STRENGTH_NM,
        }
    }

    /// A population-percentile subject: stature and mass from
    /// [`NHANES_2021_2023_PERCENTILES`], τS by `rule` (see [`StrengthRule`]). Named
    /// `female-5th`, `male-95th`, ….
    pub fn percentile(sex: Sex, percentile: Percentile, rule: StrengthRule) -> Self {
        // Rows are ordered female 5/50/95, male 5/50/95 (checked in a test).
        let row = match sex {
            Sex::Female => 0,
            Sex::Male => 3,
        } + match percentile {
            Percentile::P5 => 0,
            Percentile::P50 => 1,
            Percentile::P95 => 2,
        };
        let (_, _, stature_m, mass_kg) = NHANES_2021_2023_PERCENTILES[row];
        let (default_nm, mean_mass) = match sex {
            Sex::Male => (MALE_DEFAULT_STRENGTH_NM, Self::male_mean().mass_kg),
            Sex::Female => (FEMALE_DEFAULT_STRENGTH_NM, Self::female_mean().mass_kg),
        };
        let strength_nm = match rule {
            StrengthRule::SexDefault => default_nm,
            StrengthRule::MassRatio => default_nm * mass_kg / mean_mass,
        };
        let sex_name = match sex {
            Sex::Male => "male",
            Sex::Female => "female",
        };
        let pct_name = match percentile {
            Percentile::P5 => "5th",
            Percentile::P50 => "50th",
            Percentile::P95 => "95th",
        };
        Self {
            name: format!("{sex_name}-{pct_name}"),
            sex,
            stature_m,
            mass_kg,
            strength_nm,
        }
    }

    /// A preset by name: `male-mean`, `female-mean` (dissertation Table 2.1) and
    /// `female-5th`, `female-50th`, `female-95th`, `male-5th`, `male-50th`, `male-95th`
    /// (NHANES 2021–2023, [`NHANES_2021_2023_PERCENTILES`], τS = the sex default).
    pub fn preset(name: &str) -> Option<Self> {
        let pct = |sex, p| Some(Self::percentile(sex, p, StrengthRule::SexDefault));
        match name {
            "male-mean" => Some(Self::male_mean()),
            "female-mean" => Some(Self::female_mean()),
            "female-5th" => pct(Sex::Female, Percentile::P5),
            "female-50th" => pct(Sex::Female, Percentile::P50),
            "female-95th" => pct(Sex::Female, Percentile::P95),
            "male-5th" => pct(Sex::Male, Percentile::P5),
            "male-50th" => pct(Sex::Male, Percentile::P50),
            "male-95th" => pct(Sex::Male, Percentile::P95),
            _ => None,
        }
    }

    /// Names accepted by [`Subject::preset`].
    pub const PRESETS: [&'static str; 8] = [
        "male-mean",
        "female-mean",
        "female-5th",
        "female-50th",
        "female-95th",
        "male-5th",
        "male-50th",
        "male-95th",
    ];

    /// Refuse impossible values (stature 0.5 m, negative mass, …).
    pub fn validate(&self) -> Result<(), SubjectError> {
        let checks = [
            ("stature_m", self.stature_m, "m", 1.0, 2.5),
            ("mass_kg", self.mass_kg, "kg", 20.0, 300.0),
            ("strength_nm", self.strength_nm, "N·m", 1.0, 300.0),
        ];
        for (field, value, unit, min, max) in checks {
            if !(value.is_finite() && value >= min && value <= max) {
                return Err(SubjectError {
                    field,
                    value,
                    unit,
                    min,
                    max,
                    hint: "check the units (metres, kilograms, newton-metres)",
                });
            }
        }
        Ok(())
    }

    /// Uniform scale factor from stature (docs/model.md §4.2: used when no motion gives T1 and L5).
    pub fn scale_factor(&self, asset: &ModelAsset) -> f64 {
        self.stature_m / asset.reference.stature_m
    }
}

/// Scale factor from a measured T1–L5 distance \[m\]: thorax length (70 % of it) over the
/// reference thorax length (docs/model.md §4.2).
pub fn scale_from_t1_l5(asset: &ModelAsset, t1_l5_m: f64) -> f64 {
    0.7 * t1_l5_m / asset.reference.thorax_length_m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_preset_is_valid_and_named_as_asked() {
        for name in Subject::PRESETS {
            let s = Subject::preset(name).expect("listed preset exists");
            assert_eq!(s.name, name);
            assert_eq!(s.validate(), Ok(()));
        }
        assert!(Subject::preset("male-99th").is_none());
    }

    #[test]
    fn percentile_rows_are_indexed_consistently() {
        for (sex, p, h, m) in NHANES_2021_2023_PERCENTILES {
            let s = Subject::percentile(sex, p, StrengthRule::SexDefault);
            assert_eq!((s.sex, s.stature_m, s.mass_kg), (sex, h, m));
        }
    }

    #[test]
    fn percentile_presets_follow_the_table_and_order() {
        let f5 = Subject::preset("female-5th").expect("preset");
        let f95 = Subject::preset("female-95th").expect("preset");
        let m50 = Subject::preset("male-50th").expect("preset");
        assert_eq!((f5.stature_m, f5.mass_kg), (1.496, 50.7));
        assert_eq!((m50.stature_m, m50.mass_kg), (1.752, 86.6));
        assert!(f5.stature_m < f95.stature_m && f5.mass_kg < f95.mass_kg);
        assert_eq!(f95.strength_nm, FEMALE_DEFAULT_STRENGTH_NM);
        let scaled = Subject::percentile(Sex::Male, Percentile::P95, StrengthRule::MassRatio);
        assert!((scaled.strength_nm - 52.3 * 131.8 / 78.2).abs() < 1e-12);
    }
}
