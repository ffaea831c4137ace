//! What to draw: an [`Evaluation`](crate::pipeline::Evaluation) at one instant → a [`Scene`], a flat list of items (a mesh or
//! a polyline, a pose, a colour, an id, flags) with a camera, labels and a legend — MuJoCo's
//! `mjvScene`, OpenSim Creator's decorations. CPU only: no GPU or UI types here; the renderer
//! knows nothing of muscles, only of items.
//!
//! In: the scaled [`Model`](crate::model::geometry::Model), the trial's [`Evaluation`](crate::pipeline::Evaluation), the stability multiplier ϑ used, a
//! frame (or a time) and [`SceneOptions`]. Out: [`Scene`].
//!
//! - Bones: the anatomical meshes derived from the DAS4 meshes ([`anatomy`]; skull and jaw
//!   muted), the procedural meshes from the model's own landmarks ([`bones`]), or user meshes.
//! - Muscles: each element's wrapped path (docs/model.md §4.4–4.5) as a fusiform tube whose
//!   radius follows its PCSA ([`muscle_tube`]; the highlighted one outlined and labelled), coloured by
//!   [`ColourSource`] through a [`Colormap`] (nMFP, dissertation eq 4.2, by default).
//! - Wrapping surfaces (translucent), joint centres (drawn through bone), the GH contact force as
//!   an arrow inside the stability cone (the octagonal pyramid spanned by the eight directions
//!   S_j = n_g + ϑ r_j d_j of docs/model.md §5.4), the hand load, the target button, and the
//!   study's room: seat, workbench and floor ([`room`]).
//!
//! Files: [`build`] here; the scene's types and palette in `types.rs`; one function per kind of item in `items.rs`;
//! what the trial gives (frame at a time, muscle values, colour ranges, bounds) in `trial.rs`;
//! bounds and picking of a built scene in `pick.rs`.

pub mod aids;
pub mod anatomy;
pub mod bones;
pub mod camera;
pub mod colormap;
pub mod contact_plot;
pub mod envelope;
pub mod image;
mod items;
pub mod mesh;
pub mod meshio;
pub mod muscle_tube;
pub mod overlay;
mod pick;
pub mod room;
mod trial;
mod types;

pub use anatomy::BoneStyle;
pub use camera::{FitFrame, OrbitCamera, View};
pub use colormap::{Colormap, ColourRange, ColourSource, Rgba};
pub use mesh::Mesh;
pub use trial::{
    default_range, frame_at_time, framing_points, muscle_value, trial_bounds, trial_points,
    trial_points_of_poses,
};

pub use types::{
    BoneMeshes, Flags, Item, ItemId, ItemKind, Label, LabelKind, Legend, Scene, SceneError,
    SceneOptions, SceneSource, Shape, BONE, DEFAULT_LABEL_COUNT, HIGHLIGHT, UNSOLVED,
};

use items::ItemList;
use types::BACKGROUND;

/// Build the scene at the sample nearest `time_s`.
pub fn build_at_time(
    src: &SceneSource,
    time_s: f64,
    options: &SceneOptions,
) -> Result<Scene, SceneError> {
    let f = frame_at_time(&src.evaluation.times_s, time_s)?;
    build(src, f, options)
}

/// Build the scene of the evaluation's frame `f` (0-based; past the end: the last frame).
pub fn build(src: &SceneSource, f: usize, options: &SceneOptions) -> Result<Scene, SceneError> {
    let e = src.evaluation;
    let m = src.model;
    let n_frames = e.times_s.len().min(e.geometry.len()).min(e.frames.len());
    if n_frames == 0 {
        return Err(SceneError::Empty);
    }
    let f = f.min(n_frames - 1);
    let geo = &e.geometry[f];
    let result = &e.frames[f];
    let solved = result.status.is_solved();
    let mut warnings = Vec::new();
    if !solved {
        warnings.push(format!(
            "frame {} ({:.2} s) was not solved ({:?}): muscles are shown grey",
            src.first_frame + f + 1,
            e.times_s[f],
            result.status
        ));
    }

    let range = options
        .range
        .unwrap_or_else(|| default_range(src, options.colour_by));
    let mut out = ItemList::new();
    items::bones(src, geo, &mut out);
    items::muscles(src, f, solved, range, options, &mut out);
    if options.wrap_surfaces {
        items::wrap_surfaces(m, geo, &mut out);
    }
    if options.joint_centres {
        items::joint_centres(m, geo, &mut out);
    }
    if options.attachments {
        aids::attachments(m, geo, &mut out);
    }
    if options.moment_arms {
        aids::moment_arm(m, geo, options, &mut out);
    }
    if options.contact_force {
        items::contact_force(src, geo, result, solved, &mut out);
    }
    if options.load_and_target {
        items::hand_load(src, geo, &mut out);
        room::target(m, e.target_point, &mut out);
    }
    if options.room {
        room::room(m, e.target_point.is_some(), &mut out);
    }
    out.finish();

    let camera = options.camera.unwrap_or_else(|| {
        OrbitCamera::fit_points_within(
            options.view,
            &trial_points(src),
            options.aspect,
            options.fit_frame,
        )
    });
    Ok(Scene {
        items: out.items,
        camera,
        labels: out.labels,
        legend: items::legend(options, range, !src.evaluation.hand_force.is_zero()),
        background: BACKGROUND,
        frame: src.first_frame + f,
        time_s: e.times_s[f],
        warnings,
    })
}
