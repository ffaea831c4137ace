//! The accepted ranges of the scenario's numeric fields (the app's sliders, the share link)
//! and the plausibility limits of what a command reads.
//!
//! In: the model's posture ranges and the reach synthesis' joint limits. Out: [`FieldRange`]
//! constants.

use crate::model::geometry::POSTURE_RANGES;
use crate::motion::reach::limits::{ELBOW_RANGE_DEG, MAX_TORSO_LEAN_AWAY_DEG, MAX_TORSO_LEAN_DEG};

/// The accepted range of a numeric field of the app's panel and of the share link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldRange {
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Unit as shown ("" when none).
    pub unit: &'static str,
}

impl FieldRange {
    /// The range for a slider.
    pub fn inclusive(&self) -> std::ops::RangeInclusive<f64> {
        self.min..=self.max
    }

    /// Whether `x` is a finite number in the range.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite() && (self.min..=self.max).contains(&x)
    }
}

/// Target azimuth \[deg\].
pub const AZIMUTH_RANGE: FieldRange = FieldRange {
    min: -45.0,
    max: 135.0,
    unit: "°",
};
/// Target elevation \[deg\].
pub const ELEVATION_RANGE: FieldRange = FieldRange {
    min: -30.0,
    max: 90.0,
    unit: "°",
};
/// Target distance [% of maximum reach].
pub const DISTANCE_RANGE: FieldRange = FieldRange {
    min: 30.0,
    max: 100.0,
    unit: "% of reach",
};
/// Hand load [% of strength].
pub const LOAD_PCT_RANGE: FieldRange = FieldRange {
    min: 0.0,
    max: 60.0,
    unit: "% of strength",
};
/// Hand load \[kg\].
pub const LOAD_KG_RANGE: FieldRange = FieldRange {
    min: 0.0,
    max: 15.0,
    unit: "kg",
};
/// Stability multiplier ϑ (the study's range).
pub const THETA_RANGE: FieldRange = FieldRange {
    min: 0.4,
    max: 1.0,
    unit: "",
};
/// Stature \[m\].
pub const STATURE_RANGE: FieldRange = FieldRange {
    min: 1.4,
    max: 2.1,
    unit: "m",
};
/// Body mass \[kg\].
pub const MASS_RANGE: FieldRange = FieldRange {
    min: 40.0,
    max: 150.0,
    unit: "kg",
};
/// Shoulder strength τS [N·m].
pub const STRENGTH_RANGE: FieldRange = FieldRange {
    min: 20.0,
    max: 150.0,
    unit: "N·m",
};

/// The range of angle `k` of [`POSTURE_RANGES`] (what `shoulderlab pose` takes) [deg].
const fn pose_range(k: usize) -> FieldRange {
    FieldRange {
        min: POSTURE_RANGES[k].1,
        max: POSTURE_RANGES[k].2,
        unit: "°",
    }
}

/// Posture mode: plane of elevation α_h \[deg\] (0 = abduction in the frontal plane, 90 = forward
/// flexion), as `shoulderlab pose` takes it.
pub const PLANE_RANGE: FieldRange = pose_range(0);
/// Posture mode: elevation β_h + 90 \[deg\] (0 = arm hanging), as `shoulderlab pose` takes it.
pub const ARM_ELEVATION_RANGE: FieldRange = pose_range(1);
/// Posture mode: humeral axial rotation γ_h \[deg\] (positive = external), the Euler angle over
/// the whole turn (docs/model.md D56): wider than the ±90° of `shoulderlab pose`, because the
/// reach IK's swivel rule (which poses a dragged hand) gives γ_h beyond 90° for ordinary
/// forward reaches (about 110° with the grip of the default posture), and γ_h is not the
/// clinical axial rotation the reach synthesis keeps within its range
/// ([`crate::motion::reach::limits::axial_rotation`]).
pub const ROTATION_RANGE: FieldRange = FieldRange {
    min: -180.0,
    max: 180.0,
    unit: "°",
};
/// Posture mode: elbow flexion \[deg\], the reach synthesis' joint range.
pub const ELBOW_RANGE: FieldRange = FieldRange {
    min: ELBOW_RANGE_DEG.0,
    max: ELBOW_RANGE_DEG.1,
    unit: "°",
};
/// Posture mode: forearm rotation \[deg\], as `shoulderlab pose` takes it.
pub const FOREARM_RANGE: FieldRange = pose_range(4);
/// Posture mode: torso lean \[deg\] (positive = towards the lean direction), the reach synthesis'
/// limits: up to 45° towards, 30° away.
pub const TORSO_RANGE: FieldRange = FieldRange {
    min: -MAX_TORSO_LEAN_AWAY_DEG,
    max: MAX_TORSO_LEAN_DEG,
    unit: "°",
};
/// Posture mode: direction of the torso lean \[deg\] from straight ahead, positive to the right;
/// the reach synthesis leans at most sideways ([`crate::motion::reach::lean::lean_azimuth`]).
pub const LEAN_AZIMUTH_RANGE: FieldRange = FieldRange {
    min: -90.0,
    max: 90.0,
    unit: "°",
};
/// Posture mode: torso twist about its long axis \[deg\], positive = turned right, within the
/// reach synthesis' limit ([`crate::motion::reach::limits::MAX_TORSO_TWIST_DEG`]).
pub const TWIST_RANGE: FieldRange = FieldRange {
    min: -40.0,
    max: 40.0,
    unit: "°",
};

/// Plausibility limits of what a person can hold or a lab records (issue 16): a value outside
/// them is refused unless the command's `--allow-implausible` lets it through. **Decision**
/// (DECISIONS-hostile.md): a hand load ≤ 50 kg and ≤ 300 % of strength; a reach target at
/// ≥ 30 % of maximum reach (closer, a forward target is at or inside the trunk); a motion
/// file's sample rate 10–2000 Hz; an external hand force |F| ≤ 500 N (docs/model.md D54).
pub const PLAUSIBLE_LOAD_KG: f64 = 50.0;
/// Largest plausible hand load [% of strength] ([`PLAUSIBLE_LOAD_KG`]).
pub const PLAUSIBLE_LOAD_PCT: f64 = 300.0;
/// Smallest plausible target distance [% of maximum reach] ([`PLAUSIBLE_LOAD_KG`]).
pub const PLAUSIBLE_MIN_DISTANCE_PCT: f64 = 30.0;
/// Largest plausible external hand force |F| \[N\] ([`PLAUSIBLE_LOAD_KG`]; docs/model.md D54):
/// above the strongest one-handed push, pull or press a seated person exerts (a few hundred
/// newtons), and about the weight of the plausible 50 kg load.
pub const PLAUSIBLE_HAND_FORCE_N: f64 = 500.0;
/// Hand force magnitude |F| \[N\] that a share link takes (the plausible range).
pub const HAND_FORCE_RANGE: FieldRange = FieldRange {
    min: 0.0,
    max: PLAUSIBLE_HAND_FORCE_N,
    unit: "N",
};
/// Plausible sample rates of a motion file \[Hz\] ([`PLAUSIBLE_LOAD_KG`]).
pub const PLAUSIBLE_RATE_HZ: FieldRange = FieldRange {
    min: 10.0,
    max: 2000.0,
    unit: "Hz",
};

/// What is implausible about a hand load, an external hand force and (for a synthesized
/// reach) a target distance, one sentence each; empty when all are plausible.
pub fn implausible_settings(
    load: crate::dynamics::Load,
    hand_force: crate::dynamics::HandForce,
    distance_pct: Option<f64>,
) -> Vec<String> {
    use crate::dynamics::Load;
    let mut out = Vec::new();
    match load {
        Load::Kg(kg) if kg > PLAUSIBLE_LOAD_KG => out.push(format!(
            "--load {} kg: more than {PLAUSIBLE_LOAD_KG} kg in one hand",
            crate::math::eng(kg)
        )),
        Load::PercentOfStrength(p) if p > PLAUSIBLE_LOAD_PCT => out.push(format!(
            "--load {} %: more than {PLAUSIBLE_LOAD_PCT} % of strength",
            crate::math::eng(p)
        )),
        _ => {}
    }
    let f = hand_force.magnitude_n();
    if f > PLAUSIBLE_HAND_FORCE_N {
        out.push(format!(
            "--hand-force {hand_force}: |F| = {} N is more than {PLAUSIBLE_HAND_FORCE_N} N at one hand",
            crate::math::eng(f)
        ));
    }
    if let Some(d) = distance_pct.filter(|d| *d < PLAUSIBLE_MIN_DISTANCE_PCT) {
        out.push(format!(
            "--distance {d}: a target closer than {PLAUSIBLE_MIN_DISTANCE_PCT} % of maximum reach is at or inside the body"
        ));
    }
    out
}

/// What is implausible about a motion file's sample rate \[Hz\]; `None` when plausible.
pub fn implausible_rate(rate_hz: f64) -> Option<String> {
    (!PLAUSIBLE_RATE_HZ.contains(rate_hz)).then(|| {
        format!(
            "a sample rate of {} Hz is outside what motion capture records ({}–{} Hz): check the DataRate and the time column",
            crate::math::eng(rate_hz),
            PLAUSIBLE_RATE_HZ.min,
            PLAUSIBLE_RATE_HZ.max
        )
    })
}

/// The accepted range of one numeric key of a scenario file ([`super::file`]) and of the
/// matching command-line flag: what the model takes (not the app's sliders, which are
/// narrower: a file may hold any trial the command line can run).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KeyRange {
    /// The key in the file (`target.azimuth_deg`).
    pub key: &'static str,
    /// Smallest value.
    pub min: f64,
    /// Whether `min` itself is refused (a strictly positive quantity).
    pub min_open: bool,
    /// Largest value (infinite: no upper limit).
    pub max: f64,
    /// Unit as shown ("" when none).
    pub unit: &'static str,
}

impl KeyRange {
    /// Whether `x` is a finite number in the range.
    pub fn contains(&self, x: f64) -> bool {
        x.is_finite()
            && (if self.min_open {
                x > self.min
            } else {
                x >= self.min
            })
            && x <= self.max
    }

    /// The range as a user reads it: `-90 to 180 °`, `above 0`, `above 0 to 1`.
    pub fn describe(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        match (self.min_open, self.max.is_finite()) {
            (false, true) => format!("{} to {}{unit}", self.min, self.max),
            (true, true) => format!("above {} to {}{unit}", self.min, self.max),
            (false, false) => format!("{} or more{unit}", self.min),
            (true, false) => format!("above {}{unit}", self.min),
        }
    }
}

/// Target azimuth \[deg\]: the reach synthesis' limits (`motion::reach::trial`, −90…180°).
pub const TARGET_AZIMUTH_KEY: KeyRange = KeyRange {
    key: "target.azimuth_deg",
    min: -90.0,
    min_open: false,
    max: 180.0,
    unit: "°",
};
/// Target elevation \[deg\]: the reach synthesis' limits (−30…90°).
pub const TARGET_ELEVATION_KEY: KeyRange = KeyRange {
    key: "target.elevation_deg",
    min: -30.0,
    min_open: false,
    max: 90.0,
    unit: "°",
};
/// Target distance [% of maximum reach]: above 0, at most the maximum reach.
pub const TARGET_DISTANCE_KEY: KeyRange = KeyRange {
    key: "target.distance_pct",
    min: 0.0,
    min_open: true,
    max: 100.0,
    unit: "% of maximum reach",
};
/// Stability multiplier ϑ (docs/model.md §5.4): (0, 1].
pub const THETA_KEY: KeyRange = KeyRange {
    key: "theta",
    min: 0.0,
    min_open: true,
    max: 1.0,
    unit: "",
};
/// Muscle bound scale (docs/model.md §5.3): a positive factor.
pub const BOUND_SCALE_KEY: KeyRange = KeyRange {
    key: "bound_scale",
    min: 0.0,
    min_open: true,
    max: f64::INFINITY,
    unit: "",
};
/// Low-pass cut-off \[Hz\] of the landmarks (docs/model.md §2.4): a positive frequency (the
/// motion file's sample rate sets the upper limit when it is read).
pub const CUTOFF_KEY: KeyRange = KeyRange {
    key: "motion.cutoff_hz",
    min: 0.0,
    min_open: true,
    max: f64::INFINITY,
    unit: "Hz",
};
/// Subject stature \[m\]: the limits of `Subject::validate`.
pub const SUBJECT_STATURE_KEY: KeyRange = KeyRange {
    key: "subject.stature_m",
    min: 1.0,
    min_open: false,
    max: 2.5,
    unit: "m",
};
/// Subject body mass \[kg\]: the limits of `Subject::validate`.
pub const SUBJECT_MASS_KEY: KeyRange = KeyRange {
    key: "subject.mass_kg",
    min: 20.0,
    min_open: false,
    max: 300.0,
    unit: "kg",
};
/// Subject shoulder strength τS [N·m]: the limits of `Subject::validate`.
pub const SUBJECT_STRENGTH_KEY: KeyRange = KeyRange {
    key: "subject.strength_nm",
    min: 1.0,
    min_open: false,
    max: 300.0,
    unit: "N·m",
};
/// Hand load (kg or % of strength): finite and not negative (the plausibility limits are the
/// commands' `--allow-implausible`).
pub const LOAD_KEY: KeyRange = KeyRange {
    key: "load",
    min: 0.0,
    min_open: false,
    max: f64::INFINITY,
    unit: "",
};
