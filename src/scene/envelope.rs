//! The reach envelope drawn around the subject (docs/model.md §8.1): one small sphere per
//! solved grid point coloured by the chosen measure, the points not solved in grey and those
//! out of reach as small dark crosses, and, at a chosen level, the iso-surface of the measure
//! (the boundary of the region where it is better than the level) as a translucent shell.
//!
//! In: a built [`Scene`] (the subject in some posture), an [`Envelope`] and an
//! [`EnvelopeView`]. Out: the scene with the envelope's items appended (ids after the scene's
//! own; points pickable as [`ItemKind::EnvelopePoint`] with their grid index), its legend
//! turned to the measure, and, when asked, the camera refitted to hold the envelope.

use std::sync::Arc;

use glam::{Mat4, Vec3 as V3};

use super::camera::{FitFrame, OrbitCamera, View};
use super::colormap::{Colormap, ColourRange, Rgba};
use super::mesh;
use super::types::{v, Flags, Item, ItemId, ItemKind, Scene, Shape, UNSOLVED};
use crate::envelope::iso::{iso_surface, Inside};
use crate::envelope::{Envelope, Measure, PointStatus};

/// How to draw an envelope.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvelopeView {
    /// What the points' colours show.
    pub measure: Measure,
    /// Colour map.
    pub colormap: Colormap,
    /// Value range in the measure's own unit (nMFP as a fraction); None: the envelope's range.
    pub range: Option<ColourRange>,
    /// Draw the iso-surface at this level (the measure's own unit); None: no surface.
    pub level: Option<f64>,
    /// The grid point to emphasise (index in grid order), e.g. the one under the cursor.
    pub highlight: Option<usize>,
}

impl EnvelopeView {
    /// Points coloured by `measure` over the envelope's range, viridis, no surface.
    pub fn new(measure: Measure) -> Self {
        Self {
            measure,
            colormap: Colormap::Viridis,
            range: None,
            level: None,
            highlight: None,
        }
    }
}

/// Colour of the points out of reach (sRGB).
pub const OUT_OF_REACH: Rgba = [0.20, 0.20, 0.24, 1.0];
/// Radius of a point's sphere [m].
const POINT_RADIUS: f32 = 0.009;
/// Half-size of an out-of-reach cross [m].
const CROSS_HALF: f32 = 0.006;
/// Opacity of the iso-surface.
const SURFACE_ALPHA: f32 = 0.22;

/// The colour range of `view` for `env`: the one given, else the envelope's own range (a
/// constant measure gets a unit-wide range so that the map still reads).
pub fn envelope_range(env: &Envelope, view: &EnvelopeView) -> ColourRange {
    view.range.unwrap_or_else(|| match env.range(view.measure) {
        Some((lo, hi)) if hi > lo => ColourRange { lo, hi },
        Some((lo, _)) => ColourRange { lo, hi: lo + 1.0 },
        None => ColourRange { lo: 0.0, hi: 1.0 },
    })
}

/// Append the envelope's items to `scene` (module docs); with `refit` = (view, aspect), the
/// camera is fitted to the scene's items and the envelope together.
pub fn add_envelope(
    scene: &mut Scene,
    env: &Envelope,
    view: &EnvelopeView,
    refit: Option<(View, f32)>,
) {
    let range = envelope_range(env, view);
    let mut next = scene.items.iter().map(|i| i.id.0).max().unwrap_or(0) + 1;
    let mut push = |items: &mut Vec<Item>, item: Item| {
        items.push(Item {
            id: ItemId(next),
            ..item
        });
        next += 1;
    };
    let positions = env.positions();
    let ball = Arc::new(mesh::sphere(V3::ZERO, POINT_RADIUS, 5, 8));
    let big_ball = Arc::new(mesh::sphere(V3::ZERO, POINT_RADIUS * 1.8, 6, 10));
    let mut crosses = Vec::new();
    for (k, (p, at)) in env.points.iter().zip(&positions).enumerate() {
        let at = v(*at);
        let value = p.value(view.measure);
        let colour = match (p.status, value) {
            (PointStatus::Unreachable, _) => {
                for axis in [V3::X, V3::Y, V3::Z] {
                    crosses.push((at - axis * CROSS_HALF).to_array());
                    crosses.push((at + axis * CROSS_HALF).to_array());
                }
                continue;
            }
            (PointStatus::Solved, Some(x)) => view.colormap.at(range.normalise(x)),
            _ => UNSOLVED,
        };
        let highlighted = view.highlight == Some(k);
        push(
            &mut scene.items,
            Item {
                id: ItemId(0),
                kind: ItemKind::EnvelopePoint(k),
                name: point_name(env, k),
                shape: Shape::Mesh(if highlighted {
                    big_ball.clone()
                } else {
                    ball.clone()
                }),
                world_from_local: Mat4::from_translation(at),
                colour,
                flags: Flags {
                    lit: true,
                    pickable: true,
                    highlighted,
                    ..Flags::default()
                },
                value: value.map(|x| x * view.measure.display_factor()),
            },
        );
    }
    if !crosses.is_empty() {
        push(
            &mut scene.items,
            Item {
                id: ItemId(0),
                kind: ItemKind::EnvelopeUnreachable,
                name: "out of reach".into(),
                shape: Shape::Lines(crosses),
                world_from_local: Mat4::IDENTITY,
                colour: OUT_OF_REACH,
                flags: Flags::default(),
                value: None,
            },
        );
    }
    let mut keys = vec![
        ("not solved".to_string(), UNSOLVED),
        ("out of reach (+)".to_string(), OUT_OF_REACH),
    ];
    if let Some(level) = view.level.filter(|l| l.is_finite()) {
        let inside = if view.measure.larger_is_worse() {
            Inside::AtOrBelow
        } else {
            Inside::AtOrAbove
        };
        let values: Vec<Option<f64>> = env.points.iter().map(|p| p.value(view.measure)).collect();
        let tris = iso_surface(env.grid.dims(), &positions, &values, level, inside);
        if !tris.is_empty() {
            let mut m = mesh::Mesh::default();
            for t in &tris {
                m.push_flat_triangle(t.map(v));
            }
            let c = view.colormap.at(range.normalise(level));
            push(
                &mut scene.items,
                Item {
                    id: ItemId(0),
                    kind: ItemKind::EnvelopeSurface,
                    name: format!("iso-surface at {}", level_text(view.measure, level)),
                    shape: Shape::Mesh(Arc::new(m)),
                    world_from_local: Mat4::IDENTITY,
                    colour: [c[0], c[1], c[2], SURFACE_ALPHA],
                    flags: Flags {
                        translucent: true,
                        lit: true,
                        ..Flags::default()
                    },
                    value: Some(level * view.measure.display_factor()),
                },
            );
            keys.push((
                format!(
                    "surface: {} {}",
                    if view.measure.larger_is_worse() {
                        "at most"
                    } else {
                        "at least"
                    },
                    level_text(view.measure, level)
                ),
                [c[0], c[1], c[2], 1.0],
            ));
        }
    }
    let f = view.measure.display_factor();
    scene.legend.title = format!("envelope: {}", view.measure.label());
    scene.legend.colormap = view.colormap;
    scene.legend.lo = range.lo * f;
    scene.legend.hi = range.hi * f;
    keys.extend(std::mem::take(&mut scene.legend.keys));
    scene.legend.keys = keys;
    let (solved, unsolved, unreachable) = env.counts();
    if unsolved > 0 || unreachable > 0 {
        scene.warnings.push(format!(
            "envelope: {solved} of {} points solved, {unsolved} not solved (grey), {unreachable} out of reach (+)",
            env.points.len()
        ));
    }
    if let Some((named, aspect)) = refit {
        let mut pts: Vec<V3> = positions.iter().map(|p| v(*p)).collect();
        for item in &scene.items {
            if let (Shape::Mesh(m), false) = (&item.shape, item.flags.translucent) {
                if let Some((lo, hi)) = m.bounds() {
                    pts.push(item.world_from_local.transform_point3(lo));
                    pts.push(item.world_from_local.transform_point3(hi));
                }
            }
        }
        scene.camera = OrbitCamera::fit_points_within(named, &pts, aspect, FitFrame::BESIDE_LEGEND);
    }
}

/// The level with its unit, as the legend shows it.
fn level_text(measure: Measure, level: f64) -> String {
    let x = level * measure.display_factor();
    match measure {
        Measure::MaxNmfp | Measure::Capable => format!("{x:.0} %"),
        Measure::GhContact => format!("{x:.0} N"),
        _ => format!("{x:.2}"),
    }
}

/// A point's name for tooltips: its target and status.
fn point_name(env: &Envelope, k: usize) -> String {
    let p = &env.points[k];
    format!(
        "target azimuth {}°, elevation {}°, {} % ({})",
        p.target.azimuth_deg,
        p.target.elevation_deg,
        p.target.distance_pct,
        p.status.name().replace('_', " ")
    )
}
