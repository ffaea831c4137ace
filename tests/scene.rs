//! The scene layer without a GPU: item counts, unique ids, colours from the colour map, bounds
//! that contain the skeleton, bones that scale with the subject, picking, frame selection.

#[path = "support/scenes.rs"]
mod support;

use std::collections::HashSet;

use glam::Vec3;
use shoulderlab::model::asset::Bone;
use shoulderlab::scene::{
    self, BoneMeshes, Colormap, ColourRange, ColourSource, ItemKind, SceneOptions, Shape,
};

fn v(p: shoulderlab::math::Vec3) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

#[test]
fn a_hold_frame_has_every_item_once_and_colours_follow_the_map() {
    let (p, e) = support::reach("male-mean", 0.0, 35.0, 85.0, 25.0);
    let model = p.model();
    let bones = BoneMeshes::procedural(model);
    let src = support::source(&p, &e, &bones);
    let options = SceneOptions {
        wrap_surfaces: true,
        labels: true,
        ..SceneOptions::default()
    };
    let s = scene::build_at_time(&src, support::HOLD_MID_S, &options).expect("scene");
    let count = |f: &dyn Fn(&ItemKind) -> bool| s.items.iter().filter(|i| f(&i.kind)).count();
    assert_eq!(count(&|k| matches!(k, ItemKind::Muscle(_))), 38);
    assert_eq!(count(&|k| matches!(k, ItemKind::Bone(_))), 6);
    assert_eq!(
        count(&|k| matches!(k, ItemKind::WrapSurface(_))),
        model.wraps.len()
    );
    assert_eq!(count(&|k| matches!(k, ItemKind::JointCentre(_))), 5);
    for kind in [
        ItemKind::ContactForce,
        ItemKind::StabilityCone,
        ItemKind::HandLoad,
        ItemKind::LoadLine,
        ItemKind::Target,
        ItemKind::Floor,
        ItemKind::Seat,
        ItemKind::Bench,
    ] {
        assert_eq!(count(&|k| *k == kind), 1, "{kind:?}");
    }
    // View ▸ Muscle labels names the most loaded elements only, most loaded first.
    assert_eq!(s.labels.len(), shoulderlab::scene::DEFAULT_LABEL_COUNT);
    let f = s.frame;
    let load = |l: &shoulderlab::scene::Label| e.frames[f].nmfp[l.item.0 as usize - 101];
    for pair in s.labels.windows(2) {
        assert!(pair[0].item != pair[1].item);
    }
    let least_named = s.labels.iter().map(load).fold(f64::INFINITY, f64::min);
    let named: HashSet<_> = s.labels.iter().map(|l| l.item.0 as usize - 101).collect();
    let heavier_unnamed = (0..38)
        .filter(|i| !named.contains(i) && e.frames[f].nmfp[*i] > least_named)
        .count();
    assert_eq!(
        heavier_unnamed, 0,
        "an unnamed element carries more than a named one"
    );
    let ids: HashSet<_> = s.items.iter().map(|i| i.id).collect();
    assert_eq!(ids.len(), s.items.len(), "ids are unique");
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);

    // Every muscle's colour is the map's colour of its nMFP on the default 0–50 % range.
    let f = s.frame;
    assert!((e.times_s[f] - support::HOLD_MID_S).abs() < 0.021);
    let mut coloured = 0;
    for item in &s.items {
        if let ItemKind::Muscle(n) = item.kind {
            let nmfp = e.frames[f].nmfp[n - 1];
            assert_eq!(item.value, Some(nmfp));
            let expect = Colormap::Viridis.at(ColourRange::NMFP_DEFAULT.normalise(nmfp));
            assert_eq!(item.colour, expect, "element {n}");
            if nmfp > 0.05 {
                coloured += 1;
            }
        }
    }
    assert!(coloured >= 3, "a loaded reach works several muscles");
    assert_eq!((s.legend.lo, s.legend.hi), (0.0, 50.0));

    // The scene's bounds contain every joint centre and bone landmark of the frame.
    let (lo, hi) = s.bounds().expect("bounds");
    for (bone, chains) in shoulderlab::export::pose::WIREFRAME {
        for name in chains.iter().flat_map(|c| c.iter()) {
            let p = model.landmark(bone, name).expect("landmark");
            let q = v(e.geometry[f].poses.get(bone).apply(&p));
            assert!(
                q.cmpge(lo - Vec3::splat(1e-4)).all() && q.cmple(hi + Vec3::splat(1e-4)).all(),
                "{bone:?} {name} at {q} outside {lo}..{hi}"
            );
        }
    }
}

#[test]
fn colours_follow_the_map_for_given_values_and_sources() {
    let (p, e) = support::reach("female-mean", 45.0, 35.0, 85.0, 25.0);
    let model = p.model();
    let bones = BoneMeshes::procedural(model);
    let src = support::source(&p, &e, &bones);
    let range = ColourRange { lo: 0.0, hi: 200.0 };
    let s = scene::build(
        &src,
        80,
        &SceneOptions {
            colour_by: ColourSource::Force,
            colormap: Colormap::BlueRed,
            range: Some(range),
            ..SceneOptions::default()
        },
    )
    .expect("scene");
    for item in &s.items {
        if let ItemKind::Muscle(n) = item.kind {
            let force = e.frames[80].nmfp[n - 1] * e.fmax_n[n - 1];
            assert!((item.value.expect("solved") - force).abs() < 1e-9);
            assert_eq!(item.colour, Colormap::BlueRed.at(force / 200.0));
        }
    }
    // An override wins over the map (what the snapshot test changes).
    let s2 = scene::build(
        &src,
        80,
        &SceneOptions {
            colour_overrides: vec![(5, [1.0, 0.0, 0.0, 1.0])],
            ..SceneOptions::default()
        },
    )
    .expect("scene");
    let deltoid = s2
        .items
        .iter()
        .find(|i| i.kind == ItemKind::Muscle(5))
        .expect("element 5");
    assert_eq!(deltoid.colour, [1.0, 0.0, 0.0, 1.0]);
}

fn mesh_extent(bones: &BoneMeshes, bone: Bone) -> Vec3 {
    let m = bones.get(bone).expect("mesh");
    let (lo, hi) = m.bounds().expect("bounds");
    hi - lo
}

#[test]
fn bones_scale_with_the_subject() {
    let (small, _) = support::reach("female-5th", 0.0, 0.0, 50.0, 0.0);
    let (large, _) = support::reach("male-95th", 0.0, 0.0, 50.0, 0.0);
    let (ms, ml) = (small.model(), large.model());
    let ratio = (ml.scale / ms.scale) as f32;
    assert!(ratio > 1.1, "the presets differ in size ({ratio})");
    let (bs, bl) = (BoneMeshes::procedural(ms), BoneMeshes::procedural(ml));
    for bone in Bone::ALL {
        let (a, b) = (mesh_extent(&bs, bone), mesh_extent(&bl, bone));
        let r = b.length() / a.length();
        assert!((r - ratio).abs() < 1e-3 * ratio, "{bone:?}: {r} vs {ratio}");
    }
}

#[test]
fn bone_meshes_are_well_formed_and_recognisably_sized() {
    let (p, _) = support::reach("male-mean", 0.0, 0.0, 50.0, 0.0);
    let bones = BoneMeshes::procedural(p.model());
    for bone in Bone::ALL {
        let m = bones.get(bone).expect("mesh");
        assert!(m.triangle_count() > 50, "{bone:?}");
        assert!(m.indices.iter().all(|i| (*i as usize) < m.positions.len()));
        assert!(m.positions.iter().flatten().all(|c| c.is_finite()));
    }
    // Humerus about as long as GH–EJC plus the head; thorax taller than wide.
    let h = mesh_extent(&bones, Bone::Humerus);
    assert!(h.max_element() > 0.28 && h.max_element() < 0.36, "{h}");
}

#[test]
fn picking_finds_the_muscle_under_a_ray() {
    let (p, e) = support::reach("male-mean", 0.0, 35.0, 85.0, 25.0);
    let model = p.model();
    let bones = BoneMeshes::procedural(model);
    let src = support::source(&p, &e, &bones);
    let s = scene::build(&src, 90, &SceneOptions::default()).expect("scene");
    // From the camera towards the centre of each muscle's tube.
    let eye = s.camera.eye();
    let mut found = 0;
    for item in &s.items {
        let (ItemKind::Muscle(_), Shape::Mesh(m)) = (&item.kind, &item.shape) else {
            continue;
        };
        let (lo, hi) = m.bounds().expect("bounds");
        let centre = (lo + hi) * 0.5;
        if let Some((id, _)) = s.pick_ray(eye, (centre - eye).normalize()) {
            assert!(s.item(id).is_some());
            if id == item.id {
                found += 1;
            }
        }
    }
    // Some muscles are hidden behind bones or others from this view; many are not.
    assert!(found >= 8, "{found} muscles picked under their own centre");
    // A ray into empty space picks nothing.
    assert!(s
        .pick_ray(eye, (eye - Vec3::from(s.camera.target)).normalize())
        .is_none());
}

#[test]
fn frames_are_chosen_exactly_and_bad_times_are_refused() {
    let times = [0.0, 0.04, 0.08, 0.12];
    assert_eq!(scene::frame_at_time(&times, 0.05).expect("in"), 1);
    assert_eq!(scene::frame_at_time(&times, 0.12).expect("in"), 3);
    let e = scene::frame_at_time(&times, 9.0).expect_err("outside");
    assert!(e.to_string().contains("outside the trial"), "{e}");
    assert!(scene::frame_at_time(&times, f64::NAN).is_err());
    assert!(scene::frame_at_time(&[], 0.0).is_err());
}

/// Issue 17: the external hand force is drawn as an arrow along the force on the hand with its
/// tip at the grip (10 N ↦ 4 cm, like the load), with a legend key; none without a force.
#[test]
fn the_hand_force_is_an_arrow_along_the_force_ending_at_the_grip() {
    let (mut p, e0) = support::reach("male-mean", 0.0, 35.0, 85.0, 0.0);
    let bones = BoneMeshes::procedural(p.model());
    let options = SceneOptions::default();
    let named = |s: &scene::Scene| {
        s.items
            .iter()
            .find(|i| i.name.starts_with("hand force"))
            .map(|i| (i.name.clone(), i.shape.clone()))
    };
    let s0 = scene::build_at_time(
        &support::source(&p, &e0, &bones),
        support::HOLD_MID_S,
        &options,
    )
    .expect("scene");
    assert!(named(&s0).is_none());
    assert!(!s0.legend.keys.iter().any(|k| k.0 == "hand force"));
    p.set_hand_force(shoulderlab::scenario::HandForce::new(0.0, -20.0, 0.0));
    let e = p.evaluate().expect("evaluation");
    let s = scene::build_at_time(
        &support::source(&p, &e, &bones),
        support::HOLD_MID_S,
        &options,
    )
    .expect("scene");
    let (name, shape) = named(&s).expect("a hand force arrow");
    assert_eq!(name, "hand force 20 N");
    assert!(s.legend.keys.iter().any(|k| k.0 == "hand force"));
    let Shape::Mesh(mesh) = shape else {
        panic!("the arrow is a mesh")
    };
    // A 20 N push forward on a handle is a force of 20 N backwards (−y) on the hand: the arrow
    // comes from 8 cm in front of the grip and ends there.
    let model = p.model();
    let f = e.geometry.len() / 2;
    let grip = v(e.geometry[f]
        .poses
        .get(Bone::Hand)
        .apply(&model.landmark(Bone::Hand, "grip").expect("grip")));
    let ys: Vec<f32> = mesh.positions.iter().map(|q| q[1] - grip.y).collect();
    let lo = ys.iter().cloned().fold(f32::INFINITY, f32::min);
    let hi = ys.iter().cloned().fold(f32::NEG_INFINITY, f32::max);
    assert!(hi < 0.0801 && hi > 0.07, "tail {hi} m in front of the grip");
    assert!(lo > -0.01, "ends at the grip ({lo})");
}

#[test]
fn the_envelope_is_a_pickable_point_per_posed_target_crosses_and_a_surface() {
    use shoulderlab::envelope::{Measure, PointStatus};
    use shoulderlab::scene::envelope::{add_envelope, envelope_range, EnvelopeView};
    let (p, e) = support::reach("male-mean", 0.0, 35.0, 85.0, 0.0);
    let bones = BoneMeshes::procedural(p.model());
    let src = support::source(&p, &e, &bones);
    let mut s =
        scene::build_at_time(&src, support::HOLD_MID_S, &SceneOptions::default()).expect("scene");
    let before = s.items.len();
    let camera = s.camera;
    let env = support::coarse_envelope();
    let (solved, unsolved, unreachable) = env.counts();
    assert!(solved > 50, "{:?}", env.counts());
    let view = EnvelopeView {
        level: Some(2.0),
        ..EnvelopeView::new(Measure::EffortEq7)
    };
    add_envelope(
        &mut s,
        &env,
        &view,
        Some((scene::View::Oblique, 16.0 / 9.0)),
    );
    let points: Vec<_> = s
        .items
        .iter()
        .filter_map(|i| match i.kind {
            ItemKind::EnvelopePoint(k) => Some((k, i)),
            _ => None,
        })
        .collect();
    assert_eq!(points.len(), solved + unsolved);
    let range = envelope_range(&env, &view);
    for (k, item) in &points {
        let pt = &env.points[*k];
        assert!(item.flags.pickable);
        let at = item.world_from_local.transform_point3(Vec3::ZERO);
        assert!((at - v(pt.target_point.expect("posed"))).length() < 1e-5);
        if pt.status == PointStatus::Solved {
            let x = pt.effort_eq7.expect("effort");
            assert_eq!(item.colour, Colormap::Viridis.at(range.normalise(x)));
        } else {
            assert_eq!(item.colour, shoulderlab::scene::UNSOLVED);
        }
    }
    let crosses = s
        .items
        .iter()
        .filter(|i| i.kind == ItemKind::EnvelopeUnreachable)
        .count();
    assert_eq!(crosses, usize::from(unreachable > 0));
    let surface = s
        .items
        .iter()
        .find(|i| i.kind == ItemKind::EnvelopeSurface)
        .expect("an iso-surface at effort 2");
    assert!(surface.flags.translucent && !surface.flags.pickable);
    // Ids stay unique; the scene's own items are kept; the legend shows the measure.
    let ids: HashSet<_> = s.items.iter().map(|i| i.id).collect();
    assert_eq!(ids.len(), s.items.len());
    assert!(s.items.len() > before + points.len());
    assert!(s.legend.title.contains("eq 7"), "{}", s.legend.title);
    assert!(s
        .legend
        .keys
        .iter()
        .any(|(k, _)| k.contains("out of reach")));
    // The refitted camera stands farther back to hold the envelope as well.
    assert!(s.camera.distance > camera.distance);
    // A ray from outside the envelope, radially in, picks the outermost point of its line.
    let (k, item) = points
        .iter()
        .copied()
        .max_by(|a, b| {
            let r = |i: &shoulderlab::scene::Item| {
                i.world_from_local.transform_point3(Vec3::ZERO).length()
            };
            r(a.1).total_cmp(&r(b.1))
        })
        .expect("points");
    let at = item.world_from_local.transform_point3(Vec3::ZERO);
    let eye = at + at.normalize();
    let hit = s.pick_ray(eye, (at - eye).normalize());
    let picked = hit.and_then(|(id, _)| s.items.iter().find(|i| i.id == id));
    assert_eq!(
        picked.map(|i| &i.kind),
        Some(&ItemKind::EnvelopePoint(k)),
        "the point {k} under the ray"
    );
}

/// The scaled model of a preset subject (and its scale).
fn model_of(name: &str) -> (shoulderlab::model::geometry::Model, f64) {
    use shoulderlab::model::asset::ModelAsset;
    let asset = ModelAsset::default_asset().expect("asset");
    let scale = shoulderlab::model::subject::Subject::preset(name)
        .expect("preset")
        .scale_factor(&asset);
    (
        shoulderlab::model::geometry::Model::new(asset, scale),
        scale,
    )
}

/// The room (docs/model.md §2.3.4, D57): the home grip rests just above the bench top, the
/// bench top is at table height, the seat pan's top is the lab origin, no target of the
/// dissertation's grid lies in the bench or the seat for any preset, and the room scales.
#[test]
fn the_room_holds_the_home_on_the_bench_and_keeps_clear_of_every_grid_target() {
    use shoulderlab::model::subject::Subject;
    use shoulderlab::motion::reach::{dissertation_targets, home_point, max_reach};
    use shoulderlab::scene::room::{Room, BUTTON_RADIUS_M};
    for name in Subject::PRESETS {
        let (p, _) = model_of(name);
        let m = &p;
        let room = Room::of(m);
        let s = m.scale;
        let home = home_point(m);
        let h = [home.x, home.y, home.z];
        let top = room.bench.hi[2];
        assert!(
            (h[2] - top - 0.03 * s).abs() < 1e-9,
            "{name}: the grip 3 cm above the bench top"
        );
        assert!(
            room.bench.contains([h[0], h[1], top], 0.0),
            "{name}: home over the bench"
        );
        let above_floor = (top - room.floor_z) / s;
        assert!(
            (0.70..0.80).contains(&above_floor),
            "{name}: bench top {above_floor:.3} m (mean-male size) above the floor"
        );
        assert_eq!(
            room.seat.hi[2], 0.0,
            "{name}: the seat pan's top is the lab origin"
        );
        for t in dissertation_targets() {
            let u = t.direction();
            let point = u * (t.distance_pct / 100.0) * max_reach(m, &u);
            let q = [point.x, point.y, point.z];
            let margin = BUTTON_RADIUS_M * s;
            assert!(
                !room.bench.contains(q, margin) && !room.seat.contains(q, margin),
                "{name}: target {t:?} at {q:?} inside the bench or the seat"
            );
        }
    }
    let (small, _) = model_of("female-5th");
    let (large, _) = model_of("male-95th");
    let (a, b) = (Room::of(&small), Room::of(&large));
    let ratio = b.floor_z / a.floor_z;
    assert!(
        (ratio - large.scale / small.scale).abs() < 1e-9,
        "the seat height scales"
    );
}

/// The left half of the anatomical thorax is context (muted), the right half a bone; the
/// halves together are the whole mesh.
#[test]
fn the_left_thorax_is_context_and_the_right_shoulder_stands_out() {
    use shoulderlab::model::bone_mesh::BoneMeshAsset;
    let (p, _) = support::reach("male-mean", 0.0, 35.0, 85.0, 25.0);
    let Ok(asset) = BoneMeshAsset::shipped() else {
        panic!("the shipped bone meshes read");
    };
    let bones = BoneMeshes::anatomical(p.model(), &asset);
    let right = bones.get(Bone::Thorax).expect("thorax");
    // Skull, jaw (parts of the thorax body) and the left thorax, in that order.
    let left: Vec<_> = bones.context().iter().skip(2).collect();
    assert_eq!(left.len(), 1, "one muted left thorax");
    assert_eq!(left[0].0, Bone::Thorax);
    let centre_x = |m: &scene::Mesh| -> Vec<f32> {
        m.indices
            .chunks_exact(3)
            .map(|t| t.iter().map(|&i| m.positions[i as usize][0]).sum::<f32>())
            .collect()
    };
    // The midline passes through IJ (the thorax frame's origin is the right SC joint).
    let mid = 3.0 * p.model().landmark(Bone::Thorax, "IJ").expect("IJ").x as f32;
    assert!(centre_x(right).iter().all(|x| *x >= mid));
    assert!(centre_x(&left[0].1).iter().all(|x| *x < mid));
    let whole: usize = asset
        .parts_of(Bone::Thorax)
        .filter(|p| !p.context)
        .map(|p| p.indices.len())
        .sum();
    assert_eq!(right.indices.len() + left[0].1.indices.len(), whole);
    assert!(right.indices.len() > whole / 3 && left[0].1.indices.len() > whole / 3);
}

/// Teaching aids: a dot at every element's origin and insertion; the highlighted element's
/// moment arm about GH as an arrow from GH, 1 cm ↦ 4 cm, along the geometry's vector, with its
/// components and a label in cm; nothing for an element that does not cross GH.
#[test]
fn attachments_and_the_moment_arm_arrows_follow_the_geometry() {
    use shoulderlab::scene::aids::MOMENT_ARM_ARROW_SCALE;
    let (p, e) = support::reach("male-mean", 0.0, 35.0, 85.0, 25.0);
    let model = p.model();
    let bones = BoneMeshes::procedural(model);
    let src = support::source(&p, &e, &bones);
    let options = SceneOptions {
        attachments: true,
        moment_arms: true,
        highlight: Some(20),
        ..SceneOptions::default()
    };
    let s = scene::build_at_time(&src, support::HOLD_MID_S, &options).expect("scene");
    let geo = &e.geometry[s.frame];
    let dots: Vec<_> = s
        .items
        .iter()
        .filter(|i| matches!(i.kind, ItemKind::Attachment { .. }))
        .collect();
    assert_eq!(dots.len(), 76);
    for d in &dots {
        let ItemKind::Attachment { muscle, origin } = d.kind else {
            unreachable!()
        };
        let path = &geo.paths[muscle - 1].points;
        let at = if origin {
            path[0].p
        } else {
            path[path.len() - 1].p
        };
        let Shape::Mesh(m) = &d.shape else {
            panic!("a dot is a mesh")
        };
        let (lo, hi) = m.bounds().expect("bounds");
        assert!(
            ((lo + hi) * 0.5).distance(v(at)) < 1e-4,
            "{} at its point",
            d.name
        );
        assert!(d.flags.overlay, "drawn through the bones");
    }
    let arrows: Vec<_> = s
        .items
        .iter()
        .filter(|i| i.kind == ItemKind::MomentArm(20))
        .collect();
    assert_eq!(arrows.len(), 4, "the vector and its three components");
    let arm = geo.gh_moment_arms[19].expect("the middle deltoid crosses GH");
    let thorax = geo.poses.get(Bone::Thorax).rot;
    let lab = thorax * arm;
    let gh = v(geo.poses.get(Bone::Humerus).origin);
    let vector = arrows.last().expect("vector");
    let Shape::Mesh(m) = &vector.shape else {
        panic!("an arrow is a mesh")
    };
    // The farthest vertex from GH is the arrow's tip.
    let tip = m
        .positions
        .iter()
        .map(|p| Vec3::from(*p))
        .max_by(|a, b| a.distance(gh).total_cmp(&b.distance(gh)))
        .expect("vertices");
    let expect = gh + v(lab) * MOMENT_ARM_ARROW_SCALE;
    assert!(tip.distance(expect) < 1e-4, "tip {tip} expected {expect}");
    let label = s
        .labels
        .iter()
        .find(|l| l.text.starts_with("moment arm about GH"))
        .expect("label");
    assert!(
        label
            .text
            .contains(&format!("{:.1} cm", arm.norm() * 100.0)),
        "{}",
        label.text
    );
    assert!(
        arm.norm() > 0.01 && arm.norm() < 0.05,
        "a deltoid's moment arm of 1–5 cm"
    );

    // Trapezius I (element 16, thorax to scapula) does not cross GH: no arrow, no label.
    let options = SceneOptions {
        highlight: Some(16),
        ..options
    };
    let s = scene::build_at_time(&src, support::HOLD_MID_S, &options).expect("scene");
    assert!(!s
        .items
        .iter()
        .any(|i| matches!(i.kind, ItemKind::MomentArm(_))));
    assert!(!s.labels.iter().any(|l| l.text.starts_with("moment arm")));
    // Without the options, neither dots nor arrows.
    let s =
        scene::build_at_time(&src, support::HOLD_MID_S, &SceneOptions::default()).expect("scene");
    assert!(!s
        .items
        .iter()
        .any(|i| matches!(i.kind, ItemKind::Attachment { .. } | ItemKind::MomentArm(_))));
}
