//! Derivation of the project's model asset from the open reference data in `../shared/reference/`
//! (docs/model.md §10). Every step is listed in `assets/model/README.md`; the numbers that carry over
//! keep their citation (DAS4: Chadwick et al. 2014, MIT; de Leva 1996; Mortensen et al. 2018).
//! A build tool, not part of the shipped library: compiled only with the cargo feature
//! `derive` (`cargo run --features derive -- derive-asset`).
//!
//! In: the reference directory. Out: a [`ModelAsset`] (`shoulderlab derive-asset` writes it).
//!
//! ```text
//! reference::read_*  ── markers, joints, muscles, wraps, mapping, meshes (DAS4 coordinates)
//! frames::Skeleton   ── segment frames and landmarks of the reference body
//! elements           ── 38 elements: merge (force-weighted centroids) or estimated; PCSA = F/σ
//! ribcage, wraps     ── the wrap objects; landmarks, ligaments ── the bones' tables
//! bone_meshes        ── the anatomical bone meshes (assets/model/bones.slbm), simplified
//! ```

mod bone_meshes;
mod elements;
mod error;
mod estimated;
mod frames;
mod landmarks;
mod ligaments;
mod merge;
mod reference;
mod ribcage;
mod round;
mod wraps;

pub use error::DeriveError;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::math::Vec3;
use crate::model::asset::{snake_case, ModelAsset, Reference, ELEMENT_NAMES};
use crate::model::bone_mesh::BoneMeshAsset;

use reference::ReferencePaths;
use round::{r3, round_sig};

/// Specific tension used to turn the DAS4 maximum isometric forces into PCSA [N/cm²].
/// **Decision**: the dissertation's own σ = 88 N/cm² (Wood 1989), so that its bounds
/// σ·PCSA·k_S reproduce the source forces at k_S = 1. The cubic-stress optimum does not depend
/// on this choice (docs/model.md §10); only the bounds do.
pub const SIGMA_REF_N_PER_CM2: f64 = crate::model::asset::SPECIFIC_TENSION_N_PER_CM2;

/// de Leva (1996) Table 4, male: upper arm (SJC–EJC) 281.7 mm, stature 1741 mm.
const DE_LEVA_UPPER_ARM_OVER_STATURE: f64 = 281.7 / 1741.0;
/// de Leva (1996) Table 4, male: trunk (CERV–MIDH) 603.3 mm over stature 1741 mm, used as a
/// proxy for the C7/T1 – L5/S1 distance (MIDH lies a few cm below L5/S1; documented).
const DE_LEVA_TRUNK_OVER_STATURE: f64 = 603.3 / 1741.0;

/// The reference body both derivations start from: the DAS4 files, their joints and meshes,
/// and the segment frames built from them.
struct ReferenceBody {
    paths: ReferencePaths,
    joints: std::collections::BTreeMap<String, reference::Joint>,
    meshes: reference::Meshes,
    body: frames::Skeleton,
}

impl ReferenceBody {
    /// Read the reference directory and build the body's frames.
    fn read(reference: &Path) -> Result<Self, DeriveError> {
        let paths = ReferencePaths::new(reference);
        let markers = reference::read_markers(&paths.markers)?;
        let joints = reference::read_joints(&paths.joints)?;
        let meshes = reference::read_meshes(&paths)?;
        let look = frames::Lookup {
            paths: &paths,
            markers: &markers,
            joints: &joints,
        };
        let body = frames::Skeleton::build(&look, &meshes)?;
        Ok(Self {
            paths,
            joints,
            meshes,
            body,
        })
    }
}

/// Derive the asset from the reference directory (`../shared/reference`).
pub fn derive_asset(reference: &Path) -> Result<ModelAsset, DeriveError> {
    let ReferenceBody {
        paths,
        meshes,
        body,
        ..
    } = ReferenceBody::read(reference)?;

    let mapping = reference::read_mapping(&paths.mapping)?;
    let wanted: BTreeSet<&str> = mapping
        .iter()
        .flat_map(|r| r.das4_elements.iter().map(String::as_str))
        .collect();
    let das_elements = reference::read_muscles(&paths.muscles, &wanted)?;
    let wrap_data = reference::read_wraps(&paths.wraps)?;
    let mut elements = elements::elements(
        &paths,
        &mapping,
        &das_elements,
        &body,
        &meshes,
        SIGMA_REF_N_PER_CM2,
    )?;
    // Sides that come from a DAS4 cylinder's quadrant (infraspinatus, teres minor: D56).
    let quadrant_sides = wraps::quadrant_sides(&wrap_data, &body.frames);
    for e in &mut elements {
        if e.wrap_side.is_none() {
            e.wrap_side = e.wrap.as_ref().and_then(|w| quadrant_sides.get(w)).copied();
        }
    }
    let ribcage = ribcage::fit_ribcage(&wrap_data, &elements, &body);
    let size = BodySize::of(&body);

    Ok(ModelAsset {
        format: 1,
        sources: SOURCES.iter().map(|s| s.to_string()).collect(),
        reference: size.reference_facts(),
        bones: landmarks::bones(&body, &size.l5s1),
        glenoid_normal: r3(&body.glenoid_normal),
        wraps: wraps::wraps(&wrap_data, &ribcage, &body.olecranon, &body.frames),
        scapulothoracic: ligaments::scapulothoracic(&body),
        ligaments: ligaments::ligaments(&body, &elements),
        elements,
    })
}

/// Derive the anatomical bone meshes (`assets/model/bones.slbm`) from the DAS4 meshes in the
/// reference directory, in the segment frames of the same reference body as [`derive_asset`].
pub fn derive_bone_meshes(reference: &Path) -> Result<BoneMeshAsset, DeriveError> {
    let ReferenceBody {
        paths,
        joints,
        body,
        ..
    } = ReferenceBody::read(reference)?;
    let acj = body.frames.clavicle_point(&body.ac_in_clavicle);
    bone_meshes::bone_meshes(&paths, &joints, &body.frames, &acj)
}

/// The sources the asset cites.
const SOURCES: [&str; 5] = [
    "DAS4 arm model, AbdnBiomechEng/arm-model commit 9fa46153 (MIT, Copyright (c) 2020 Aberdeen Biomechanics & Biomedical Engineering); Chadwick EK, Blana D, Kirsch RF, van den Bogert AJ (2014) IEEE Trans Biomed Eng 61(7):1947-1956",
    "Muscle properties in DAS4: Klein Breteler MD, Spoor CW, van der Helm FCT (1999) J Biomech 32:1191-1197",
    "Segment lengths: de Leva P (1996) J Biomech 29:1223-1230, Table 4 (via wspr/body-segment-param, Apache-2.0)",
    "Neck and hyoid muscle forces and positions: Mortensen JD, Vasavada AN, Merryweather AS (2018) PLOS ONE 13(6):e0199912",
    "Element set, numbering, wrapping scheme, rhythm: Dickerson CR (2005) PhD dissertation, University of Michigan",
];

/// The reference body's size: stature from the DAS4 humerus length (de Leva 1996), the trunk
/// from the stature, and where L5/S1 and the seat lie.
struct BodySize {
    humerus_length: f64,
    stature: f64,
    thorax_length: f64,
    /// L5/S1 in the thorax frame [m].
    l5s1: Vec3,
    /// L5/S1 in the lab (seat) frame [m].
    l5s1_in_lab: Vec3,
}

impl BodySize {
    fn of(body: &frames::Skeleton) -> Self {
        let humerus_length = body.ejc_das.norm();
        let stature = humerus_length / DE_LEVA_UPPER_ARM_OVER_STATURE;
        let t1_l5 = DE_LEVA_TRUNK_OVER_STATURE * stature;
        let thorax_length = 0.7 * t1_l5;
        // L5/S1 straight below C7/T1 by the T1–L5 distance in the upright reference body.
        let l5s1 = body.c7 - Vec3::new(0.0, 0.0, t1_l5);
        // Place the seat so that L5/S1 sits 10 cm above and 10 cm behind the seat-pan centre
        // (Decision).
        let l5s1_in_lab = Vec3::new(0.0, -0.10, 0.10);
        Self {
            humerus_length,
            stature,
            thorax_length,
            l5s1,
            l5s1_in_lab,
        }
    }

    /// The asset's `[reference]` table.
    fn reference_facts(&self) -> Reference {
        let humerus_length = self.humerus_length;
        Reference {
            stature_m: round_sig(self.stature),
            thorax_length_m: round_sig(self.thorax_length),
            l5s1_in_lab: r3(&self.l5s1_in_lab),
            sigma_ref_n_per_cm2: SIGMA_REF_N_PER_CM2,
            notes: format!(
                "stature = DAS4 humerus length {humerus_length:.4} m / de Leva (1996) male upper-arm-to-stature ratio (281.7/1741); \
                 thorax length = 0.7 × T1–L5 with T1–L5 = de Leva CERV–MIDH/stature (603.3/1741) × stature; \
                 L5/S1 placed 10 cm behind and 10 cm above the seat-pan centre (Decision)"
            ),
        }
    }
}

/// The element keys (`NN_snake_name`) used in tables.
pub fn element_key(number: usize) -> String {
    format!("{number:02}_{}", snake_case(ELEMENT_NAMES[number - 1]))
}

/// The reference directory beside the repository (`../shared/reference`), if it exists.
pub fn default_reference_dir() -> Option<PathBuf> {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let p = here.join("..").join("shared").join("reference");
    p.is_dir().then_some(p)
}
