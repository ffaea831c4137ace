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
        }
    }
}

/// Sort order of the muscle list.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MuscleSort {
    /// Appendix F number.
    Number,
    /// Peak nMFP over the trial, highest first.
    PeakForce,
}
