//! The scene's types: items, flags, labels, options, the built [`Scene`], its inputs and
//! errors, and the palette (module docs of [`crate::scene`]).

use std::sync::Arc;

use glam::{Mat4, Vec3 as V3};

use super::anatomy::{self, BoneStyle};
use super::bones;
use super::camera::{FitFrame, OrbitCamera, View};
use super::colormap::{Colormap, ColourRange, ColourSource, Rgba};
use super::mesh::Mesh;
use crate::model::asset::Bone;
use crate::model::bone_mesh::{BoneMeshAsset, BoneMeshError};
use crate::model::geometry::Model;
use crate::pipeline::Evaluation;

/// Unique id of a scene item (stable for the same model and options: bones 1–6, muscles
/// 100 + Appendix F number, the rest after).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ItemId(pub u32);

/// What an item shows, for picking and tooltips.
#[derive(Clone, Debug, PartialEq)]
pub enum ItemKind {
    /// A bone.
    Bone(Bone),
    /// A muscle element: Appendix F number (1–38).
    Muscle(usize),
    /// A wrapping surface (index into [`Model::wraps`]).
    WrapSurface(usize),
    /// A joint centre, by name (SCJ, ACJ, GH, EJC, WJC).
    JointCentre(&'static str),
    /// The GH contact force arrow.
    ContactForce,
    /// The GH stability cone.
    StabilityCone,
    /// The hand load arrow.
    HandLoad,
    /// The hand load's line of action (dashed).
    LoadLine,
    /// The reach target.
    Target,
    /// The floor grid.
    Floor,
    /// The seat (pan and post).
    Seat,
    /// The workbench, whose top is the reach's home.
    Bench,
    /// A muscle element's origin (`origin`) or insertion dot (Appendix F number).
    Attachment {
        /// Appendix F number.
        muscle: usize,
        /// The origin (true) or the insertion.
        origin: bool,
    },
    /// An arrow of a muscle element's moment arm about GH (Appendix F number).
    MomentArm(usize),
    /// A point of the reach envelope: its index in grid order ([`crate::envelope`]).
    EnvelopePoint(usize),
    /// The reach envelope's points out of reach (crosses).
    EnvelopeUnreachable,
    /// The reach envelope's iso-surface.
    EnvelopeSurface,
}

/// How an item is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Flags {
    /// Blended over what is behind it, without writing depth.
    pub translucent: bool,
    /// Drawn in front of everything (joint centres inside bones).
    pub overlay: bool,
    /// Lit (false: flat colour).
    pub lit: bool,
    /// Can be picked under the cursor.
    pub pickable: bool,
    /// Emphasised (selected or hovered).
    pub highlighted: bool,
}

/// The geometry of an item.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A triangle mesh in the item's local frame (shared between frames).
    Mesh(Arc<Mesh>),
    /// Line segments (pairs of points) in the item's local frame, one pixel wide.
    Lines(Vec<[f32; 3]>),
}

/// One thing to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct Item {
    /// Unique id.
    pub id: ItemId,
    /// What it is.
    pub kind: ItemKind,
    /// Name for labels and tooltips.
    pub name: String,
    /// Geometry, local frame.
    pub shape: Shape,
    /// world_from_local (lab frame).
    pub world_from_local: Mat4,
    /// sRGB colour and opacity.
    pub colour: Rgba,
    /// How it is drawn.
    pub flags: Flags,
    /// The value its colour shows (muscles), in the colour source's SI unit.
    pub value: Option<f64>,
}

/// How many muscles View ▸ Muscle labels names by default: the most loaded six, so that the
/// labels stay readable round the shoulder, where every element runs.
pub const DEFAULT_LABEL_COUNT: usize = 6;

/// A text label anchored at a lab point.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// Text.
    pub text: String,
    /// Anchor \[m\], lab frame.
    pub anchor: [f32; 3],
    /// The item it names.
    pub item: ItemId,
    /// What it is, which decides who gives way where labels would overlap.
    pub kind: LabelKind,
}

/// What a label names, in the order labels are placed: where two would overlap, the later one
/// moves, and a muscle's label that finds no free place is left out ([`super::overlay::place_labels`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum LabelKind {
    /// The highlighted (hovered or selected) muscle, with its force.
    Highlight,
    /// A drawing aid's value (the moment arm).
    Aid,
    /// One of the most loaded muscles (View ▸ Muscle labels), most loaded first.
    Muscle,
}

/// The colour legend.
#[derive(Clone, Debug, PartialEq)]
pub struct Legend {
    /// Title with unit.
    pub title: String,
    /// Colour map.
    pub colormap: Colormap,
    /// Range in the legend's display unit (e.g. % for nMFP).
    pub lo: f64,
    /// High end (display unit).
    pub hi: f64,
    /// What each glyph shown means: (text, its sRGB colour), e.g. the GH contact force.
    pub keys: Vec<(String, Rgba)>,
}

/// What to show and how.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneOptions {
    /// What muscle colours show.
    pub colour_by: ColourSource,
    /// Colour map.
    pub colormap: Colormap,
    /// Value range (SI unit of the source); None: nMFP 0–50 %, the trial's range otherwise.
    pub range: Option<ColourRange>,
    /// Draw the wrapping surfaces.
    pub wrap_surfaces: bool,
    /// Draw the joint centres.
    pub joint_centres: bool,
    /// Draw the GH contact force and the stability cone.
    pub contact_force: bool,
    /// Draw the hand load and the target.
    pub load_and_target: bool,
    /// Draw the study's room: the seat, the workbench and the floor ([`super::room`]).
    pub room: bool,
    /// Label the muscles.
    pub labels: bool,
    /// Named view for the default camera.
    pub view: View,
    /// Camera; None: fitted to the trial from `view`.
    pub camera: Option<OrbitCamera>,
    /// Image aspect (width / height) the default camera is fitted for.
    pub aspect: f32,
    /// The part of the picture the default camera frames the model in (by default beside the
    /// legend's strip, so that the legend never covers the model).
    pub fit_frame: FitFrame,
    /// With [`SceneOptions::labels`]: how many muscles are labelled, the most loaded first
    /// (the highlighted one always is).
    pub label_count: usize,
    /// The muscle to emphasise (Appendix F number).
    pub highlight: Option<usize>,
    /// Per-element colour overrides (Appendix F number, sRGB) — for tests and teaching.
    pub colour_overrides: Vec<(usize, Rgba)>,
    /// Muscle tube radius factor (1 = radius from PCSA).
    pub muscle_width: f32,
    /// Draw each element's origin and insertion as dots ([`super::aids`]).
    pub attachments: bool,
    /// Draw the highlighted element's moment arm about GH as arrows ([`super::aids`]).
    pub moment_arms: bool,
}

impl Default for SceneOptions {
    fn default() -> Self {
        Self {
            colour_by: ColourSource::NormalisedForce,
            colormap: Colormap::Viridis,
            range: None,
            wrap_surfaces: false,
            joint_centres: true,
            contact_force: true,
            load_and_target: true,
            room: true,
            labels: false,
            view: View::Oblique,
            camera: None,
            aspect: 16.0 / 9.0,
            fit_frame: FitFrame::BESIDE_LEGEND,
            label_count: DEFAULT_LABEL_COUNT,
            highlight: None,
            colour_overrides: Vec::new(),
            muscle_width: 1.0,
            attachments: false,
            moment_arms: false,
        }
    }
}

/// Everything to draw at one instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// Items, in drawing order for opaque ones (translucent ones are sorted by the renderer).
    pub items: Vec<Item>,
    /// Camera.
    pub camera: OrbitCamera,
    /// Labels (empty unless asked for).
    pub labels: Vec<Label>,
    /// Muscle colour legend.
    pub legend: Legend,
    /// Background colour (sRGB).
    pub background: Rgba,
    /// The frame shown (0-based, counted in the trial: see [`SceneSource::first_frame`]).
    pub frame: usize,
    /// Time \[s\].
    pub time_s: f64,
    /// Warnings to show with the picture (e.g. the frame was not solved).
    pub warnings: Vec<String>,
}

/// Bone colour (sRGB): ivory.
pub const BONE: Rgba = [0.89, 0.86, 0.78, 1.0];
/// Colour of muscles in a frame that was not solved (sRGB): mid grey.
pub const UNSOLVED: Rgba = [0.55, 0.55, 0.55, 1.0];
/// Highlight colour (sRGB): magenta, apart from every colour of both maps.
pub const HIGHLIGHT: Rgba = [0.93, 0.16, 0.62, 1.0];
pub(super) const WRAP: Rgba = [0.45, 0.62, 0.85, 0.28];
pub(super) const JOINT: Rgba = [0.15, 0.15, 0.18, 1.0];
pub(super) const CONTACT: Rgba = [0.85, 0.22, 0.12, 1.0];
pub(super) const CONE: Rgba = [0.95, 0.55, 0.20, 0.22];
pub(super) const LOAD: Rgba = [0.80, 0.45, 0.10, 1.0];
/// The external hand force's arrow.
pub(super) const HAND_FORCE: Rgba = [0.75, 0.20, 0.65, 1.0];
/// The target button: translucent, so that it hides neither the hand at it nor the arm behind.
pub(super) const TARGET: Rgba = [0.85, 0.13, 0.13, 0.6];
pub(super) const FLOOR: Rgba = [0.78, 0.79, 0.82, 1.0];
/// The seat: a dark neutral grey, apart from the bones' ivory.
pub(super) const SEAT: Rgba = [0.42, 0.44, 0.48, 1.0];
/// The colours of a moment arm's x, y and z components (as the plots' x, y, z) and of the
/// vector itself ([`super::aids`]).
pub(super) const MOMENT_ARM_COLOURS: [[f32; 4]; 4] = [
    [0.84, 0.19, 0.16, 1.0],
    [0.20, 0.63, 0.17, 1.0],
    [0.16, 0.36, 0.80, 1.0],
    [0.10, 0.10, 0.12, 1.0],
];
/// A muscle's origin dot: dark red.
pub(super) const ATTACH_ORIGIN: Rgba = [0.62, 0.10, 0.12, 1.0];
/// A muscle's insertion dot: dark blue.
pub(super) const ATTACH_INSERTION: Rgba = [0.10, 0.22, 0.62, 1.0];
/// The workbench: a light warm grey.
pub(super) const BENCH: Rgba = [0.80, 0.78, 0.74, 1.0];
/// Colour of the context bones (skull, jaw, the left half of the thorax; sRGB): a translucent grey, so the shoulder and the
/// neck muscles behind stand out.
pub(super) const CONTEXT_BONE: Rgba = [0.70, 0.71, 0.74, 0.30];
pub(super) const BACKGROUND: Rgba = [0.96, 0.96, 0.97, 1.0];

/// Bone meshes for a model, built once and shared by every frame's scene.
#[derive(Clone, Debug)]
pub struct BoneMeshes {
    meshes: Vec<(Bone, Arc<Mesh>)>,
    /// Context meshes (skull, jaw, the left half of the thorax), drawn muted and not pickable.
    context: Vec<(Bone, Arc<Mesh>)>,
    /// Which kind these are.
    pub style: BoneStyle,
}

impl BoneMeshes {
    /// The procedural meshes of [`bones::bone_meshes`].
    pub fn procedural(model: &Model) -> Self {
        Self {
            meshes: bones::bone_meshes(model)
                .into_iter()
                .map(|(b, m)| (b, Arc::new(m)))
                .collect(),
            context: Vec::new(),
            style: BoneStyle::Procedural,
        }
    }

    /// The anatomical meshes of `asset` (e.g. [`BoneMeshAsset::shipped`]) scaled to `model`'s
    /// subject; a bone the asset lacks keeps its procedural mesh.
    pub fn anatomical(model: &Model, asset: &BoneMeshAsset) -> Self {
        let mut out = Self::procedural(model);
        let (bones, context) = anatomy::anatomical_meshes(model, asset);
        for (bone, mesh) in bones {
            out.set(bone, mesh);
        }
        out.context = context.into_iter().map(|(b, m)| (b, Arc::new(m))).collect();
        out.style = BoneStyle::Anatomical;
        out
    }

    /// The meshes of `style`: anatomical from the shipped asset (native builds; the browser
    /// fetches the asset and calls [`BoneMeshes::anatomical`]), or procedural. An unreadable
    /// asset gives the procedural meshes and its error.
    pub fn of_style(model: &Model, style: BoneStyle) -> (Self, Option<BoneMeshError>) {
        match style {
            BoneStyle::Procedural => (Self::procedural(model), None),
            #[cfg(not(target_arch = "wasm32"))]
            BoneStyle::Anatomical => match BoneMeshAsset::shipped() {
                Ok(asset) => (Self::anatomical(model, &asset), None),
                Err(e) => (Self::procedural(model), Some(e)),
            },
            #[cfg(target_arch = "wasm32")]
            BoneStyle::Anatomical => (Self::procedural(model), None),
        }
    }

    /// The context meshes (skull, jaw, the left thorax) with their bones.
    pub fn context(&self) -> &[(Bone, Arc<Mesh>)] {
        &self.context
    }

    /// Replace one bone's mesh (e.g. a user mesh read by [`meshio`](crate::scene::meshio), in the bone's frame \[m\]).
    pub fn set(&mut self, bone: Bone, mesh: Mesh) {
        if let Some(slot) = self.meshes.iter_mut().find(|(b, _)| *b == bone) {
            slot.1 = Arc::new(mesh);
        } else {
            self.meshes.push((bone, Arc::new(mesh)));
        }
    }

    /// The mesh of a bone.
    pub fn get(&self, bone: Bone) -> Option<&Arc<Mesh>> {
        self.meshes.iter().find(|(b, _)| *b == bone).map(|(_, m)| m)
    }
}

/// Errors building a scene.
#[derive(Debug, thiserror::Error)]
pub enum SceneError {
    /// The evaluation has no frames.
    #[error("the trial has no frames to draw")]
    Empty,
    /// The requested time is outside the trial.
    #[error(
        "time {time_s} s is outside the trial ({start_s:.3}–{end_s:.3} s); pick a time inside it"
    )]
    TimeOutside {
        /// Asked for \[s\].
        time_s: f64,
        /// First sample \[s\].
        start_s: f64,
        /// Last sample \[s\].
        end_s: f64,
    },
}

/// The inputs a scene is built from.
#[derive(Clone, Copy)]
pub struct SceneSource<'a> {
    /// The scaled model the trial was evaluated with.
    pub model: &'a Model,
    /// The evaluated trial.
    pub evaluation: &'a Evaluation,
    /// Bone meshes for the model.
    pub bones: &'a BoneMeshes,
    /// The stability multiplier ϑ the trial was solved with.
    pub stability_multiplier: f64,
    /// The trial's frame (0-based) that is the evaluation's first: 0, unless only a window of
    /// the trial was evaluated ([`crate::pipeline::Pipeline::evaluate_frames`]). The scene's
    /// [`Scene::frame`] and its messages count the trial's frames.
    pub first_frame: usize,
}

pub(super) fn v(p: crate::math::Vec3) -> V3 {
    V3::new(p.x as f32, p.y as f32, p.z as f32)
}

pub(super) fn mat4(pose: &crate::math::Pose) -> Mat4 {
    let r = &pose.rot;
    Mat4::from_cols_array(&[
        r[(0, 0)] as f32,
        r[(1, 0)] as f32,
        r[(2, 0)] as f32,
        0.0,
        r[(0, 1)] as f32,
        r[(1, 1)] as f32,
        r[(2, 1)] as f32,
        0.0,
        r[(0, 2)] as f32,
        r[(1, 2)] as f32,
        r[(2, 2)] as f32,
        0.0,
        pose.origin.x as f32,
        pose.origin.y as f32,
        pose.origin.z as f32,
        1.0,
    ])
}
