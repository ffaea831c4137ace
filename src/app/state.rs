//! What the app remembers between runs ([`Settings`], stored by eframe) and small UI choices.
//!
//! In: eframe's storage (or the defaults). Out: the settings the panels edit.

use std::path::PathBuf;

use crate::scenario::Scenario;
use crate::scene::{BoneStyle, ColourSource, View};

/// Settings remembered between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    /// The last scenario, as the scenario file's document (`scenario::file`).
    #[serde(with = "crate::scenario::file::as_document")]
    pub scenario: Scenario,
    /// Muscle colours.
    pub colour_by: ColourSource,
    /// Named view.
    pub view: View,
    /// Show the wrapping surfaces.
    pub wraps: bool,
    /// Anatomical (DAS4-derived) or procedural bones.
    #[serde(default)]
    pub bones: BoneStyle,
    /// Playback speed factor.
    pub speed: f64,
    /// Loop playback.
    pub looping: bool,
    /// Muscle forces in % of capacity (true) or newtons.
    pub percent: bool,
    /// Folder for exports.
    pub export_dir: PathBuf,
    /// How the hand force is entered (x, y, z or magnitude and direction).
    #[serde(default)]
    pub hand_force_entry: HandForceEntry,
    /// Show the study's room (seat, workbench, floor).
    #[serde(default = "shown")]
    pub room: bool,
    /// Label every muscle in the view.
    #[serde(default)]
    pub labels: bool,
    /// Show each muscle's origin and insertion as dots.
    #[serde(default)]
    pub attachments: bool,
    /// Show the highlighted muscle's moment arm about GH as arrows.
    #[serde(default)]
    pub moment_arms: bool,
}

/// The default of view items that are on unless turned off.
fn shown() -> bool {
    true
}

/// How the hand force is entered in the scenario panel: its x, y, z components, or its
/// magnitude and direction (lab frame: azimuth from straight ahead, positive to the right;
/// elevation above the horizontal), the direction remembered while the magnitude is zero.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct HandForceEntry {
    /// Magnitude and direction (true) or x, y, z (false).
    pub by_direction: bool,
    /// Azimuth of the force [deg]: 0 = +y (forward), 90 = +x (right).
    pub azimuth_deg: f64,
    /// Elevation of the force [deg] above the horizontal (+z up).
    pub elevation_deg: f64,
}

impl Default for HandForceEntry {
    /// x, y, z; the direction straight down (a weight) until a force is set.
    fn default() -> Self {
        Self {
            by_direction: false,
            azimuth_deg: 0.0,
            elevation_deg: -90.0,
        }
    }
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            scenario: Scenario::default(),
            colour_by: ColourSource::NormalisedForce,
            view: View::Oblique,
            wraps: false,
            bones: BoneStyle::Anatomical,
            speed: 1.0,
            looping: true,
            percent: true,
            export_dir: PathBuf::from("."),
            hand_force_entry: HandForceEntry::default(),
            room: true,
            labels: false,
            attachments: false,
            moment_arms: false,
        }
    }
}

impl Settings {
    /// The settings with every value the scenario panel's sliders take brought into its range
    /// (a settings file edited by hand, or saved by another version): the subject's stature,
    /// mass and strength, the target, the load and ϑ ([`crate::scenario::ranges`]). A value
    /// outside is set to the nearest end, one that is not a number to the default's; each
    /// change is said in a sentence (the app's status line shows them).
    pub fn checked(mut self) -> (Self, Vec<String>) {
        use crate::scenario::{
            FieldRange, AZIMUTH_RANGE, DISTANCE_RANGE, ELEVATION_RANGE, LOAD_KG_RANGE,
            LOAD_PCT_RANGE, MASS_RANGE, STATURE_RANGE, STRENGTH_RANGE, THETA_RANGE,
        };
        let d = Scenario::default();
        let mut notes = Vec::new();
        let mut fit = |name: &str, x: &mut f64, range: FieldRange, default: f64| {
            let to = if !x.is_finite() {
                default.clamp(range.min, range.max)
            } else {
                x.clamp(range.min, range.max)
            };
            if to != *x {
                let unit = match range.unit {
                    "" => String::new(),
                    u => format!(" {u}"),
                };
                notes.push(if x.is_nan() {
                    format!(
                        "the saved {name} is not a number: set to {}{unit}",
                        crate::math::eng(to)
                    )
                } else {
                    format!(
                        "the saved {name} {}{unit} is outside {}–{}{unit}: set to {}{unit}",
                        crate::math::eng(*x),
                        range.min,
                        range.max,
                        crate::math::eng(to)
                    )
                });
                *x = to;
            }
        };
        let sc = &mut self.scenario;
        fit(
            "stature",
            &mut sc.subject.stature_m,
            STATURE_RANGE,
            d.subject.stature_m,
        );
        fit(
            "mass",
            &mut sc.subject.mass_kg,
            MASS_RANGE,
            d.subject.mass_kg,
        );
        fit(
            "strength",
            &mut sc.subject.strength_nm,
            STRENGTH_RANGE,
            d.subject.strength_nm,
        );
        fit("θ", &mut sc.theta, THETA_RANGE, d.theta);
        let t = &mut sc.target;
        fit(
            "target azimuth",
            &mut t.azimuth_deg,
            AZIMUTH_RANGE,
            d.target.azimuth_deg,
        );
        fit(
            "target elevation",
            &mut t.elevation_deg,
            ELEVATION_RANGE,
            d.target.elevation_deg,
        );
        fit(
            "target distance",
            &mut t.distance_pct,
            DISTANCE_RANGE,
            d.target.distance_pct,
        );
        match &mut sc.load {
            crate::dynamics::Load::Kg(kg) => fit("load", kg, LOAD_KG_RANGE, 0.0),
            crate::dynamics::Load::PercentOfStrength(p) => {
                fit("load", p, LOAD_PCT_RANGE, 0.0);
            }
        }
        (self, notes)
    }
}

/// A drag of the hand's handle in progress (posture mode, [`super::posture`]): the plane it
/// moves in (through the grip when the drag started, facing the camera), lab frame [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandDrag {
    /// A point of the plane (the grip at the start).
    pub origin: glam::Vec3,
    /// The plane's normal (the camera's line of sight).
    pub normal: glam::Vec3,
}

/// Sort order of the muscle list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuscleSort {
    /// Appendix F number.
    Number,
    /// Peak nMFP over the trial, highest first.
    PeakForce,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_edited_settings_are_brought_into_the_sliders_ranges() {
        let (same, notes) = Settings::default().checked();
        assert_eq!(same, Settings::default());
        assert!(notes.is_empty(), "{notes:?}");
        let mut s = Settings::default();
        s.scenario.subject.stature_m = 2.4;
        s.scenario.subject.mass_kg = f64::NAN;
        s.scenario.theta = 7.0;
        s.scenario.target.distance_pct = -5.0;
        s.scenario.load = crate::dynamics::Load::Kg(1e308);
        let (c, notes) = s.checked();
        assert_eq!(c.scenario.subject.stature_m, 2.1);
        assert_eq!(
            c.scenario.subject.mass_kg,
            Scenario::default().subject.mass_kg
        );
        assert_eq!(c.scenario.theta, 1.0);
        assert_eq!(c.scenario.load, crate::dynamics::Load::Kg(15.0));
        assert_eq!(notes.len(), 5, "{notes:?}");
        assert!(
            notes[0].contains("stature 2.400 m is outside 1.4–2.1 m: set to 2.100 m"),
            "{notes:?}"
        );
        assert!(
            notes
                .iter()
                .all(|n| !n.contains("e308") && !n.contains("00000")),
            "{notes:?}"
        );
        assert!(c.scenario.validate().is_ok());
    }

    #[test]
    fn settings_saved_before_the_hand_force_entry_and_posture_mode_still_read() {
        let mut json = serde_json::to_value(Settings::default()).expect("serialises");
        let obj = json.as_object_mut().expect("an object");
        obj.remove("hand_force_entry");
        let scenario = obj
            .get_mut("scenario")
            .and_then(|s| s.as_object_mut())
            .expect("a scenario");
        scenario.remove("mode");
        scenario.remove("posture");
        let back: Settings = serde_json::from_value(json).expect("reads");
        assert_eq!(back, Settings::default());
    }
}
