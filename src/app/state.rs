//! What the app remembers between runs ([`Settings`], stored by eframe) and small UI choices.
//!
//! In: eframe's storage (or the defaults). Out: the settings the panels edit.

use std::path::PathBuf;

use crate::scenario::Scenario;
use crate::scene::{BoneStyle, ColourSource, View};

/// Settings remembered between runs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Settings {
    /// The last scenario.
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
