//! What the app remembers between runs ([`Settings`], stored by eframe) and small UI choices.
//!
//! In: eframe's storage (or the defaults). Out: the settings the panels edit.

use std::path::PathBuf;

use crate::scenario::Scenario;
use crate::scene::{BoneStyle, ColourSource, OrbitCamera, View};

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
    /// The x axis of the muscle and contact-force plots: time or a joint angle.
    #[serde(default)]
    pub plot_x: PlotAxis,
}

/// The x axis of the trial's muscle and contact-force plots: time, or one of the trial's joint
/// angles, so that a force can be read against arm elevation as in-vivo studies report it
/// (Bergmann et al. 2011 plot the GH force against elevation; issue 31 item 5). The angles are
/// the frames CSV's ([`crate::export::trial::joint_angles_deg`]): the humerothoracic plane of
/// elevation, elevation and axial rotation of the model's Euler sequence, and elbow flexion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum PlotAxis {
    /// Time [s] (the cursor's axis, shared with the torque plot).
    #[default]
    Time,
    /// Humerothoracic elevation [deg].
    Elevation,
    /// Plane of elevation [deg].
    Plane,
    /// Humeral axial rotation [deg].
    AxialRotation,
    /// Elbow flexion [deg].
    ElbowFlexion,
}

impl PlotAxis {
    /// Every choice, in the order the menu lists them.
    pub const ALL: [PlotAxis; 5] = [
        PlotAxis::Time,
        PlotAxis::Elevation,
        PlotAxis::Plane,
        PlotAxis::AxialRotation,
        PlotAxis::ElbowFlexion,
    ];

    /// The axis' title with its unit.
    pub fn title(self) -> &'static str {
        match self {
            PlotAxis::Time => "time [s]",
            PlotAxis::Elevation => "humerus elevation [°]",
            PlotAxis::Plane => "plane of elevation [°]",
            PlotAxis::AxialRotation => "humerus axial rotation [°]",
            PlotAxis::ElbowFlexion => "elbow flexion [°]",
        }
    }

    /// Its index in [`crate::export::trial::joint_angles_deg`]; `None` for time.
    pub fn angle_index(self) -> Option<usize> {
        match self {
            PlotAxis::Time => None,
            PlotAxis::Plane => Some(0),
            PlotAxis::Elevation => Some(1),
            PlotAxis::AxialRotation => Some(2),
            PlotAxis::ElbowFlexion => Some(3),
        }
    }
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
            plot_x: PlotAxis::Time,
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

/// The timeline's state: the cursor, whether it plays, and the clock it plays on.
///
/// Playback follows the app's clock (egui's frame time: the wall clock in a window, the
/// simulated clock in a test): the cursor is where the trial would be had it run at the chosen
/// speed since play was pressed (or the speed changed, or the cursor was moved), so a slow
/// frame skips samples instead of slowing the trial down.
#[derive(Clone, Debug, PartialEq)]
pub struct Playback {
    /// Time cursor [s].
    pub time_s: f64,
    /// Playing.
    pub playing: bool,
    /// Where the clock was anchored; `None` while paused.
    anchor: Option<Anchor>,
}

/// Playback's anchor: at app clock `clock_s` the cursor was at `trial_s`, playing at `speed`;
/// `shown_s` is the cursor it set last (a cursor moved since is a scrub: re-anchor).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Anchor {
    clock_s: f64,
    trial_s: f64,
    speed: f64,
    shown_s: f64,
}

impl Playback {
    /// Paused at `time_s`.
    pub fn at(time_s: f64) -> Self {
        Self {
            time_s,
            playing: false,
            anchor: None,
        }
    }

    /// Play or pause.
    pub fn toggle(&mut self) {
        self.playing = !self.playing;
    }

    /// Advance the cursor to the app clock `now_s` [s] at `speed` over the trial's times
    /// `[t0, t1]` [s]: wrapped to the start when `looping`, else stopped at the end. Returns
    /// whether it plays on (the caller asks for the next frame).
    pub fn advance(&mut self, now_s: f64, speed: f64, (t0, t1): (f64, f64), looping: bool) -> bool {
        let span = t1 - t0;
        if !self.playing || span.is_nan() || span <= 0.0 || speed.is_nan() || speed <= 0.0 {
            self.playing &= span > 0.0 && speed > 0.0;
            self.anchor = None;
            return false;
        }
        // Re-anchor where play just started, the speed changed or the cursor was moved by
        // hand (a scrub, a step, a new result clamping it): the cursor stays put this frame.
        let a = match self.anchor {
            Some(a) if a.speed == speed && a.shown_s == self.time_s => a,
            _ => Anchor {
                clock_s: now_s,
                trial_s: self.time_s.clamp(t0, t1),
                speed,
                shown_s: self.time_s,
            },
        };
        let mut t = a.trial_s + (now_s - a.clock_s).max(0.0) * speed;
        if t > t1 {
            if looping {
                t = t0 + (t - t0).rem_euclid(span);
            } else {
                self.time_s = t1;
                self.playing = false;
                self.anchor = None;
                return false;
            }
        }
        self.time_s = t;
        self.anchor = Some(Anchor { shown_s: t, ..a });
        true
    }
}

/// The muscle list's state: its filter, its order, the row under the pointer, and the order
/// it shows while the pointer is over it (so that a row does not move away from the pointer
/// when a change re-sorts it).
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleList {
    /// Filter (part of a name).
    pub search: String,
    /// Order.
    pub sort: MuscleSort,
    /// The rows (element indices) as last shown, kept while the pointer is over the list.
    pub(super) shown_order: Option<Vec<usize>>,
    /// Whether the pointer was over the rows in the last frame.
    pub(super) pointer_over: bool,
}

impl Default for MuscleList {
    fn default() -> Self {
        Self {
            search: String::new(),
            sort: MuscleSort::PeakForce,
            shown_order: None,
            pointer_over: false,
        }
    }
}

/// The File menu's state: the desktop's own file dialog and the export image size.
#[derive(Clone, Debug, PartialEq)]
pub struct FileMenu {
    /// The motion-file dialog, when open.
    pub dialog: Option<FileDialog>,
    /// Export image size [px].
    pub export_size: [u32; 2],
    /// Where the PNG being rendered goes: (folder, name, replace an existing file).
    pub(super) png_target: Option<(PathBuf, String, bool)>,
    /// The browser's file picker was opened for a measured joint force (not a motion or
    /// scenario file): the next file it gives is read as one. Opening the picker for a motion
    /// file clears it, so a cancelled pick does not turn the next motion file into a force.
    pub(super) picking_measured: bool,
}

impl Default for FileMenu {
    fn default() -> Self {
        Self {
            dialog: None,
            export_size: [1920, 1080],
            png_target: None,
            picking_measured: false,
        }
    }
}

/// The desktop's file dialog: what it is for, the folder shown, the name typed, and the axis
/// convention chosen for a motion file (the text `--axes` takes, [`crate::motion::axes`];
/// empty: read from the thorax markers, else `zup`).
#[derive(Clone, Debug, PartialEq)]
pub struct FileDialog {
    /// What the dialog does.
    pub purpose: DialogPurpose,
    /// The folder listed.
    pub dir: PathBuf,
    /// The file name typed.
    pub typed: String,
    /// The motion file's axis convention (`--axes` text; empty: detect).
    pub axes: String,
    /// Replace an existing file of that name (saving only; off: the writer refuses).
    pub replace: bool,
}

/// What the desktop's file dialog does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DialogPurpose {
    /// Open a motion file or a scenario file.
    Open,
    /// Open a measured joint contact force (OrthoLoad text, or a CSV in the glenoid frame)
    /// to draw beside the predicted one.
    MeasuredForce,
    /// Save the view's PNG under the typed name.
    SavePng,
}

impl FileDialog {
    /// A dialog for `purpose` in `dir`, with `typed` as the name.
    pub fn new(purpose: DialogPurpose, dir: PathBuf, typed: String) -> Self {
        Self {
            purpose,
            dir,
            typed,
            axes: String::new(),
            replace: false,
        }
    }
}

/// A measured GH contact force shown on the contact plot beside the predicted one
/// ([`crate::analysis::contact`], as `evaluate --contact` reads it), on the motion's clock:
/// the magnitude, which is the same in every frame of axes.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredForce {
    /// The file's name.
    pub source: String,
    /// Times on the motion's clock [s] (the file's time less its default offset).
    pub times_s: Vec<f64>,
    /// |F| [N]; `None`: a missing sample.
    pub magnitude_n: Vec<Option<f64>>,
}

impl MeasuredForce {
    /// The measured force on the motion's clock (its default offset: `evaluate`'s without
    /// `--offset`).
    pub fn of(m: &crate::analysis::contact::MeasuredContact) -> Self {
        let source = std::path::Path::new(&m.source)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| m.source.clone());
        Self {
            source,
            times_s: m.times_s.iter().map(|t| t - m.default_offset_s).collect(),
            magnitude_n: m.force_n.iter().map(|f| f.map(|v| v.norm())).collect(),
        }
    }

    /// The runs of samples between missing ones, as (time [s], |F| [N]) points.
    pub fn runs(&self) -> Vec<Vec<[f64; 2]>> {
        let mut out: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
        for (t, f) in self.times_s.iter().zip(&self.magnitude_n) {
            match f {
                Some(f) => out.last_mut().expect("one run").push([*t, *f]),
                None if out.last().is_some_and(|r| !r.is_empty()) => out.push(Vec::new()),
                None => {}
            }
        }
        out.retain(|r| !r.is_empty());
        out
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_plot_axis_is_the_frames_csv_column_of_its_name() {
        use crate::export::trial::JOINT_ANGLE_COLUMNS;
        let named = [
            (PlotAxis::Plane, "humerus_plane_of_elevation_deg"),
            (PlotAxis::Elevation, "humerus_elevation_deg"),
            (PlotAxis::AxialRotation, "humerus_axial_rotation_deg"),
            (PlotAxis::ElbowFlexion, "elbow_flexion_deg"),
        ];
        for (axis, column) in named {
            let k = axis.angle_index().expect("an angle");
            assert_eq!(JOINT_ANGLE_COLUMNS[k], column, "{axis:?}");
        }
        assert_eq!(PlotAxis::Time.angle_index(), None);
        assert_eq!(PlotAxis::ALL.len(), named.len() + 1);
        // Settings saved before the choice existed read as time.
        let mut v = serde_json::to_value(Settings::default()).expect("json");
        v.as_object_mut().expect("an object").remove("plot_x");
        let s: Settings = serde_json::from_value(v).expect("read back");
        assert_eq!(s.plot_x, PlotAxis::Time);
    }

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

/// The camera the view was framed with and what it was framed for: a framing is kept until
/// one of these changes (`app::view`'s module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// The framed camera.
    pub camera: OrbitCamera,
    /// The named view it looks from.
    pub(super) view: View,
    /// The subject's scale factor.
    pub(super) scale: f64,
    /// Whether the envelope was shown.
    pub(super) envelope: bool,
    /// The view's aspect (width / height) it was fitted for.
    pub(super) aspect: f32,
}

impl Framing {
    /// Whether this framing still serves a view of `aspect` for `other`'s settings: the same
    /// named view, subject and envelope, and an aspect within 20 % (a panel that appears
    /// does not re-frame the view).
    pub(super) fn serves(&self, other: &Framing) -> bool {
        self.view == other.view
            && self.scale == other.scale
            && self.envelope == other.envelope
            && (self.aspect / other.aspect - 1.0).abs() < 0.2
    }
}
