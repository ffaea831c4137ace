//! The model asset: reference bones with landmarks, the 38 muscle elements, wrapping surfaces,
//! scapulothoracic contact points and ligaments, for one reference body in metres.
//!
//! In: a TOML file (`assets/model/shoulder.toml`, derived by `model::derive`, behind the cargo
//! feature `derive`).
//! Out: a validated [`ModelAsset`]. Every coordinate is given in the segment frame of the bone
//! it belongs to (docs/model.md §4.1); see `assets/model/README.md` for the frames and provenance.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::math::Vec3;

/// The committed default asset, compiled in so the application needs no files.
pub const DEFAULT_ASSET_TOML: &str = include_str!("../../assets/model/shoulder.toml");
/// The path of the committed default asset, for messages.
pub const DEFAULT_ASSET_PATH: &str = "assets/model/shoulder.toml";
/// The same asset in postcard, serde's compact binary form: what the browser build reads, so
/// that its module carries no TOML parser (about 90 kB of the gzipped module, issue 18). It is
/// derived from [`DEFAULT_ASSET_TOML`], which stays the source: `derive-asset` writes both, a
/// test checks that it decodes to the same asset, and `UPDATE_ASSETS=1 cargo test --test asset
/// binary` rewrites it after a hand edit of the TOML.
pub const DEFAULT_ASSET_POSTCARD: &[u8] = include_bytes!("../../assets/model/shoulder.postcard");
/// The path of the binary default asset, for messages.
pub const DEFAULT_ASSET_POSTCARD_PATH: &str = "assets/model/shoulder.postcard";

/// Number of muscle elements in the model (dissertation Appendix F).
pub const N_ELEMENTS: usize = 38;

/// Specific tension σ [N/cm²] of skeletal muscle (Wood 1989), the one value of the model:
/// a muscle element's force bound is σ·PCSA·k_S (docs/model.md §5.3) and the asset's PCSA are the
/// source maximum forces divided by it. **Source: dissertation.**
pub const SPECIFIC_TENSION_N_PER_CM2: f64 = 88.0;

/// The rigid bodies of the geometry model (docs/model.md §4.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Bone {
    /// Thorax: ribcage, sternum, spine (fixed to the sternum frame).
    Thorax,
    /// Right clavicle.
    Clavicle,
    /// Right scapula.
    Scapula,
    /// Right humerus.
    Humerus,
    /// Right forearm (radius and ulna as one link).
    Forearm,
    /// Right hand.
    Hand,
}

impl Bone {
    /// All bones, proximal to distal.
    pub const ALL: [Bone; 6] = [
        Bone::Thorax,
        Bone::Clavicle,
        Bone::Scapula,
        Bone::Humerus,
        Bone::Forearm,
        Bone::Hand,
    ];

    /// Lower-case name as used in the asset.
    pub fn name(self) -> &'static str {
        match self {
            Bone::Thorax => "thorax",
            Bone::Clavicle => "clavicle",
            Bone::Scapula => "scapula",
            Bone::Humerus => "humerus",
            Bone::Forearm => "forearm",
            Bone::Hand => "hand",
        }
    }

    /// Index in [`Bone::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// Landmarks every asset must give for this bone.
    pub fn required_landmarks(self) -> &'static [&'static str] {
        match self {
            Bone::Thorax => &["SCJ", "IJ", "PX", "C7", "T8", "L5S1"],
            Bone::Clavicle => &["SCJ", "ACJ"],
            Bone::Scapula => &[
                "ACJ",
                "AA",
                "TS",
                "AI",
                "SA",
                "coracoid",
                "GH",
                "glenoid_centre",
            ],
            Bone::Humerus => &["GH", "EL", "EM", "EJC"],
            Bone::Forearm => &["EJC", "RS", "US", "WJC"],
            Bone::Hand => &["WJC", "grip", "MCP2", "MCP5"],
        }
    }
}

/// A point fixed to a bone \[m\], in that bone's segment frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Attachment {
    /// The bone the point is fixed to.
    pub bone: Bone,
    /// Coordinates in the bone's segment frame \[m\].
    pub point: [f64; 3],
}

impl Attachment {
    /// The point as a vector \[m\].
    pub fn p(&self) -> Vec3 {
        Vec3::from(self.point)
    }
}

/// One reference bone: its frame definition and landmarks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoneDef {
    /// How the segment frame is defined (prose, docs/model.md §4.1).
    pub frame: String,
    /// Landmarks \[m\] in the segment frame.
    pub landmarks: BTreeMap<String, [f64; 3]>,
    /// Where each landmark comes from, when it is not a plain source value.
    #[serde(default)]
    pub landmark_notes: BTreeMap<String, String>,
}

/// The six reference bones.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bones {
    /// Thorax (origin SCJ, sternum-frame axes of the upright reference body).
    pub thorax: BoneDef,
    /// Clavicle.
    pub clavicle: BoneDef,
    /// Scapula.
    pub scapula: BoneDef,
    /// Humerus.
    pub humerus: BoneDef,
    /// Forearm.
    pub forearm: BoneDef,
    /// Hand (given in the forearm frame at zero forearm rotation).
    pub hand: BoneDef,
}

impl Bones {
    /// The definition of one bone.
    pub fn get(&self, b: Bone) -> &BoneDef {
        match b {
            Bone::Thorax => &self.thorax,
            Bone::Clavicle => &self.clavicle,
            Bone::Scapula => &self.scapula,
            Bone::Humerus => &self.humerus,
            Bone::Forearm => &self.forearm,
            Bone::Hand => &self.hand,
        }
    }
}

/// Kind of a wrapping surface.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WrapKind {
    /// A sphere (humeral head; dissertation eqs 3.3–3.5).
    Sphere,
    /// An infinite circular cylinder (ribcage; dissertation eqs 3.6–3.7).
    Cylinder,
}

/// A wrapping surface fixed to a bone.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WrapDef {
    /// Sphere or cylinder.
    pub kind: WrapKind,
    /// The bone that carries the surface.
    pub bone: Bone,
    /// Centre (sphere) or a point on the axis (cylinder) \[m\], bone frame.
    pub centre: [f64; 3],
    /// Unit axis (cylinder only), bone frame.
    #[serde(default)]
    pub axis: Option<[f64; 3]>,
    /// Radius \[m\].
    pub radius: f64,
    /// Length along the axis \[m\] (cylinder only, centred on `centre`); absent: infinite.
    #[serde(default)]
    pub length: Option<f64>,
    /// Where the surface comes from.
    pub source: String,
}

/// One of the 38 muscle elements (dissertation Appendix F).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ElementDef {
    /// Appendix F number, 1–38.
    pub number: usize,
    /// Appendix F name.
    pub name: String,
    /// Physiological cross-sectional area \[cm²\].
    pub pcsa_cm2: f64,
    /// Attachment path, origin first, insertion last, via points between (proximal → distal).
    pub path: Vec<Attachment>,
    /// Name of the wrapping surface (a key of `wraps`), if any.
    #[serde(default)]
    pub wrap: Option<String>,
    /// Designated side of the wrap: a direction in the wrap bone's frame that the wrapped path
    /// passes over (the physiological side, docs/model.md §4.5).
    #[serde(default)]
    pub wrap_side: Option<[f64; 3]>,
    /// Which source elements formed it, or "estimated by anatomy".
    pub provenance: String,
    /// True when attachments and PCSA are estimates (no open data).
    #[serde(default)]
    pub estimated: bool,
}

/// A scapulothoracic contact point (docs/model.md §4.6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactDef {
    /// Name.
    pub name: String,
    /// Point on the scapula, scapula frame \[m\].
    pub point: [f64; 3],
}

/// A ligament: placed and drawn, inactive in the force model (docs/model.md §4.6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LigamentDef {
    /// Name.
    pub name: String,
    /// Origin and insertion.
    pub path: Vec<Attachment>,
    /// Where it comes from.
    pub provenance: String,
}

/// Reference-body facts used by scaling and placement.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reference {
    /// Stature of the reference body \[m\].
    pub stature_m: f64,
    /// Thorax length of the reference body \[m\] (70 % of T1–L5; docs/model.md §4.2).
    pub thorax_length_m: f64,
    /// L5/S1 of the upright reference body in the lab (seat) frame \[m\].
    pub l5s1_in_lab: [f64; 3],
    /// Specific tension used to turn source maximum forces into PCSA [N/cm²].
    pub sigma_ref_n_per_cm2: f64,
    /// How these were obtained.
    pub notes: String,
}

/// The whole model asset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelAsset {
    /// Format version.
    pub format: u32,
    /// Sources and licences, one line each.
    pub sources: Vec<String>,
    /// Reference-body facts.
    pub reference: Reference,
    /// Bones.
    pub bones: Bones,
    /// Glenoid compression direction n_g (unit, scapula frame): from the humeral head into the fossa.
    pub glenoid_normal: [f64; 3],
    /// Wrapping surfaces by name.
    pub wraps: BTreeMap<String, WrapDef>,
    /// Scapulothoracic contact points (two).
    pub scapulothoracic: Vec<ContactDef>,
    /// Ligaments (three, inactive).
    pub ligaments: Vec<LigamentDef>,
    /// The 38 elements, ordered by number.
    pub elements: Vec<ElementDef>,
}

/// A refused asset: which file, which field, and why.
#[derive(Debug, thiserror::Error)]
pub enum AssetError {
    /// The file could not be read.
    #[error("{file}: cannot read the model asset: {source}")]
    Io {
        /// File path.
        file: String,
        /// Cause.
        source: std::io::Error,
    },
    /// The TOML is malformed or a field has the wrong type or an unknown name.
    #[error("{file}: {message}")]
    Parse {
        /// File path.
        file: String,
        /// Parser message (names the field and line).
        message: String,
    },
    /// A value is out of range or missing.
    #[error("{file}: field `{field}`: {message}")]
    Invalid {
        /// File path.
        file: String,
        /// Dotted field path.
        field: String,
        /// What is wrong and what to do.
        message: String,
    },
}

/// The Appendix F names, by number − 1 (docs/model.md §4.4).
pub const ELEMENT_NAMES: [&str; N_ELEMENTS] = [
    "Latissimus Dorsi I (Upper)",
    "Latissimus Dorsi II (Lower)",
    "Levator Scapulae",
    "Omohyoid",
    "Pectoralis Major I (Sternal)",
    "Pectoralis Major II (Clavicular)",
    "Pectoralis Minor",
    "Rhomboid Minor",
    "Rhomboid Major",
    "Serratus Anterior I (Upper)",
    "Serratus Anterior II (Middle)",
    "Serratus Anterior III (Lower)",
    "Sternocleidomastoid",
    "Sternohyoid",
    "Subclavius",
    "Trapezius I (Intermediate)",
    "Trapezius II (Lower)",
    "Trapezius III (Upper)",
    "Trapezius IV (Clavicular)",
    "Middle Deltoid",
    "Posterior Deltoid",
    "Anterior Deltoid",
    "Coracobrachialis",
    "Infraspinatus I (Upper)",
    "Infraspinatus II (Lower)",
    "Subscapularis I (Upper)",
    "Subscapularis II (Middle)",
    "Subscapularis III (Lower)",
    "Supraspinatus",
    "Teres Major",
    "Teres Minor",
    "Biceps I (Long)",
    "Biceps II (Short)",
    "Triceps I (Long)",
    "Triceps II (Medial)",
    "Triceps III (Lateral)",
    "Brachialis",
    "Brachioradialis",
];

/// The rank of an element among its siblings by height, from its name: "(Upper)" 0,
/// "(Middle)" or "(Intermediate)" 1, "(Lower)" 2, with the sibling group's base name (the name
/// before its Roman numeral): "Infraspinatus I (Upper)" → ("Infraspinatus", 0). `None` for an
/// element without such a qualifier.
pub fn sibling_rank(name: &str) -> Option<(&str, usize)> {
    let (head, qualifier) = name.split_once(" (")?;
    let rank = match qualifier.trim_end_matches(')') {
        "Upper" | "Superior" => 0,
        "Middle" | "Intermediate" => 1,
        "Lower" | "Inferior" => 2,
        _ => return None,
    };
    let base = head
        .rsplit_once(' ')
        .filter(|(_, numeral)| numeral.chars().all(|c| matches!(c, 'I' | 'V' | 'X')))
        .map_or(head, |(b, _)| b);
    Some((base, rank))
}

/// How high a point of a bone lies in the bone's own frame with the body upright and the arm
/// hanging (docs/model.md §4.1 axes): thorax and clavicle +z, scapula along `scapula_up` (the
/// medial border from the inferior to the superior angle, AI → SA), humerus and forearm −x
/// (proximal). Compares the attachments of sibling elements (Upper above Lower).
pub fn height_in_bone(bone: Bone, p: &Vec3, scapula_up: &Vec3) -> f64 {
    match bone {
        Bone::Thorax | Bone::Clavicle => p.z,
        Bone::Scapula => p.dot(scapula_up),
        Bone::Humerus | Bone::Forearm | Bone::Hand => -p.x,
    }
}

/// Snake-case key of an element name: "Pectoralis Major I (Sternal)" → "pectoralis_major_i_sternal".
pub fn snake_case(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.ends_with('_') && !out.is_empty() {
            out.push('_');
        }
    }
    out.trim_end_matches('_').to_string()
}

impl ModelAsset {
    /// The compiled-in default asset: parsed from its TOML on the desktop, decoded from its
    /// binary form in the browser ([`DEFAULT_ASSET_POSTCARD`]); the same asset either way.
    pub fn default_asset() -> Result<Self, AssetError> {
        #[cfg(not(target_arch = "wasm32"))]
        return Self::from_toml_str(DEFAULT_ASSET_TOML, DEFAULT_ASSET_PATH);
        #[cfg(target_arch = "wasm32")]
        return Self::from_postcard(DEFAULT_ASSET_POSTCARD, DEFAULT_ASSET_POSTCARD_PATH);
    }

    /// Read and validate an asset file.
    pub fn from_file(path: &Path) -> Result<Self, AssetError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| AssetError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_toml_str(&text, &file)
    }

    /// Parse and validate asset text; `file` names it in messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, AssetError> {
        let asset: ModelAsset = toml::from_str(text).map_err(|e| AssetError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        asset.validate(file)?;
        Ok(asset)
    }

    /// Decode and validate the binary form ([`Self::to_postcard`]); `file` names it in messages.
    pub fn from_postcard(bytes: &[u8], file: &str) -> Result<Self, AssetError> {
        let asset: ModelAsset = postcard::from_bytes(bytes).map_err(|e| AssetError::Parse {
            file: file.to_string(),
            message: format!(
                "{e}: not the binary form of this version's model asset; rewrite it from the \
                 TOML (UPDATE_ASSETS=1 cargo test --test asset binary)"
            ),
        })?;
        asset.validate(file)?;
        Ok(asset)
    }

    /// The binary form (postcard), which [`Self::from_postcard`] reads.
    pub fn to_postcard(&self) -> Vec<u8> {
        // Plain data structs (no maps with non-string keys, no skipped fields) always encode.
        postcard::to_allocvec(self).unwrap_or_default()
    }

    /// Serialise as TOML.
    pub fn to_toml_string(&self) -> String {
        // Serialising plain data structs cannot fail.
        toml::to_string(self).unwrap_or_default()
    }

    /// Check ranges, completeness and names; `file` names the asset in messages.
    pub fn validate(&self, file: &str) -> Result<(), AssetError> {
        let bad = |field: String, message: String| AssetError::Invalid {
            file: file.to_string(),
            field,
            message,
        };
        let finite3 = |field: &str, p: &[f64; 3]| -> Result<(), AssetError> {
            if p.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(bad(
                    field.to_string(),
                    format!("{p:?} is not finite; give three finite numbers in metres"),
                ))
            }
        };
        let r = &self.reference;
        for (f, v) in [
            ("reference.stature_m", r.stature_m),
            ("reference.thorax_length_m", r.thorax_length_m),
            ("reference.sigma_ref_n_per_cm2", r.sigma_ref_n_per_cm2),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    f.into(),
                    format!("{v} must be a positive finite number"),
                ));
            }
        }
        finite3("reference.l5s1_in_lab", &r.l5s1_in_lab)?;
        for b in Bone::ALL {
            let def = self.bones.get(b);
            for (k, p) in &def.landmarks {
                finite3(&format!("bones.{}.landmarks.{k}", b.name()), p)?;
            }
            for req in b.required_landmarks() {
                if !def.landmarks.contains_key(*req) {
                    return Err(bad(
                        format!("bones.{}.landmarks.{req}", b.name()),
                        "required landmark is missing".into(),
                    ));
                }
            }
        }
        finite3("glenoid_normal", &self.glenoid_normal)?;
        if (Vec3::from(self.glenoid_normal).norm() - 1.0).abs() > 1e-6 {
            return Err(bad("glenoid_normal".into(), "must be a unit vector".into()));
        }
        for (name, w) in &self.wraps {
            finite3(&format!("wraps.{name}.centre"), &w.centre)?;
            if !(w.radius.is_finite() && w.radius > 0.0) {
                return Err(bad(
                    format!("wraps.{name}.radius"),
                    format!("{} must be a positive radius in metres", w.radius),
                ));
            }
            match (w.kind, &w.axis) {
                (WrapKind::Cylinder, None) => {
                    return Err(bad(
                        format!("wraps.{name}.axis"),
                        "a cylinder needs an axis".into(),
                    ))
                }
                (WrapKind::Cylinder, Some(a)) => {
                    finite3(&format!("wraps.{name}.axis"), a)?;
                    if Vec3::from(*a).norm() < 1e-9 {
                        return Err(bad(
                            format!("wraps.{name}.axis"),
                            "axis must be non-zero".into(),
                        ));
                    }
                }
                _ => {}
            }
        }
        if self.elements.len() != N_ELEMENTS {
            let have: Vec<usize> = self.elements.iter().map(|e| e.number).collect();
            let missing: Vec<usize> = (1..=N_ELEMENTS).filter(|n| !have.contains(n)).collect();
            return Err(bad(
                "elements".into(),
                format!(
                    "expected {N_ELEMENTS} muscle elements, found {}; missing numbers {missing:?}",
                    self.elements.len()
                ),
            ));
        }
        for (i, e) in self.elements.iter().enumerate() {
            let f = format!("elements[{i}]");
            if e.number != i + 1 {
                return Err(bad(
                    format!("{f}.number"),
                    format!(
                        "is {}, expected {} (elements are ordered by Appendix F number)",
                        e.number,
                        i + 1
                    ),
                ));
            }
            if e.name != ELEMENT_NAMES[i] {
                return Err(bad(
                    format!("{f}.name"),
                    format!(
                        "is {:?}, expected {:?} (Appendix F)",
                        e.name, ELEMENT_NAMES[i]
                    ),
                ));
            }
            if !(e.pcsa_cm2.is_finite() && e.pcsa_cm2 > 0.0) {
                return Err(bad(
                    format!("{f}.pcsa_cm2"),
                    format!(
                        "{} must be a positive area in cm² (element {} {})",
                        e.pcsa_cm2, e.number, e.name
                    ),
                ));
            }
            if e.path.len() < 2 {
                return Err(bad(
                    format!("{f}.path"),
                    "needs an origin and an insertion".into(),
                ));
            }
            for (k, a) in e.path.iter().enumerate() {
                finite3(&format!("{f}.path[{k}].point"), &a.point)?;
            }
            if e.path.first().map(|a| a.bone) == e.path.last().map(|a| a.bone) {
                return Err(bad(
                    format!("{f}.path"),
                    "origin and insertion are on the same bone".into(),
                ));
            }
            if let Some(w) = &e.wrap {
                if !self.wraps.contains_key(w) {
                    return Err(bad(
                        format!("{f}.wrap"),
                        format!("unknown wrapping surface {w:?}"),
                    ));
                }
                match &e.wrap_side {
                    None => {
                        return Err(bad(
                            format!("{f}.wrap_side"),
                            "a wrapped element needs a side".into(),
                        ))
                    }
                    Some(s) => finite3(&format!("{f}.wrap_side"), s)?,
                }
            }
        }
        if self.scapulothoracic.len() != 2 {
            return Err(bad(
                "scapulothoracic".into(),
                "expected two contact points".into(),
            ));
        }
        for (i, c) in self.scapulothoracic.iter().enumerate() {
            finite3(&format!("scapulothoracic[{i}].point"), &c.point)?;
        }
        for (i, l) in self.ligaments.iter().enumerate() {
            for (k, a) in l.path.iter().enumerate() {
                finite3(&format!("ligaments[{i}].path[{k}].point"), &a.point)?;
            }
        }
        Ok(())
    }

    /// A landmark of a bone \[m\], bone frame, or `None`.
    pub fn landmark(&self, bone: Bone, name: &str) -> Option<Vec3> {
        self.bones
            .get(bone)
            .landmarks
            .get(name)
            .map(|p| Vec3::from(*p))
    }
}
