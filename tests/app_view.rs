//! The app's 3D view through egui_kittest with the wgpu renderer (a CPU adapter without a GPU),
//! issue 33 items 4, 6 and 7: a camera that holds still as the posture changes (the head in
//! the picture with the arm hanging) and frames again on "reset view", the envelope's surface
//! that does not zoom the view out, the hand and its hint clear of the legend overhead, the
//! most loaded muscles' labels placed without overlap, and the hand drag that continues the
//! posture. Snapshots in tests/snapshots/app_view_*.png.
#![cfg(feature = "gui")]

use std::time::Duration;

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use glam::Vec3;
use shoulderlab::app::ShoulderApp;
use shoulderlab::scenario::{Mode, PostureAngles, Scenario, DEFAULT_POSTURE};
use shoulderlab::scene::overlay::{place_labels, Area, PixelFont, TextPainter};
use shoulderlab::scene::{ItemKind, LabelKind, Scene, Shape};

const SOLVE: Duration = Duration::from_secs(120);

fn harness() -> Harness<'static, ShoulderApp> {
    let mut h = Harness::builder()
        .with_size([1400.0, 860.0])
        .wgpu()
        .build_eframe(|cc| {
            let mut app = ShoulderApp::new(cc);
            cc.egui_ctx
                .set_missing_glyph_policy(egui::MissingGlyphPolicy::Panic);
            app.show_timings = false;
            app
        });
    assert!(h.state_mut().wait_for_solve(SOLVE), "the first solve");
    h.run_steps(3);
    h
}

/// Pose posture mode at `angles` and wait for its solve.
fn pose(h: &mut Harness<'static, ShoulderApp>, angles: PostureAngles) {
    let s = Scenario {
        mode: Mode::Posture,
        posture: angles,
        ..h.state().settings.scenario.clone()
    };
    h.state_mut().set_scenario(s);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
}

/// The image rectangle (x0, y0, x1, y1) [points, view] of the items of `scene` matching
/// `which`, as `scene`'s camera shows them in a view of `size`.
fn image_box(scene: &Scene, size: egui::Vec2, which: &dyn Fn(&ItemKind, &str) -> bool) -> Area {
    let mut a = Area {
        x0: f32::MAX,
        y0: f32::MAX,
        x1: f32::MIN,
        y1: f32::MIN,
    };
    for item in scene.items.iter().filter(|i| which(&i.kind, &i.name)) {
        if let Shape::Mesh(m) = &item.shape {
            for p in &m.positions {
                let w = item.world_from_local.transform_point3(Vec3::from(*p));
                let (x, y, _) = scene.camera.project(w, size.x, size.y);
                a.x0 = a.x0.min(x);
                a.y0 = a.y0.min(y);
                a.x1 = a.x1.max(x);
                a.y1 = a.y1.max(y);
            }
        }
    }
    a
}

/// Item 6: the camera holds still as the posture changes, the skull stays in the picture with
/// the arm hanging at 10° of elevation, and "reset view" frames the model again after an orbit.
#[test]
fn the_camera_holds_still_as_the_posture_changes() {
    let mut h = harness();
    pose(&mut h, DEFAULT_POSTURE);
    let framed = h.state().last_camera().expect("camera");
    pose(
        &mut h,
        PostureAngles {
            elevation_deg: 10.0,
            ..DEFAULT_POSTURE
        },
    );
    let app = h.state();
    assert_eq!(app.last_camera(), Some(framed), "the view did not re-frame");
    let rect = app.viewport_rect.expect("view");
    let scene = app.last_scene().expect("drawn");
    let skull = image_box(scene, rect.size(), &|_, name| name == "context");
    assert!(
        skull.inside(rect.width(), rect.height(), 0.0),
        "the skull and jaw are in the picture: {skull:?} in {:?}",
        rect.size()
    );
    h.snapshot("app_view_posture_elevation_10");

    // Orbit away, then reset: the framing again, from the named view.
    let mut turned = framed;
    turned.yaw += 0.8;
    turned.distance *= 2.0;
    h.state_mut().camera = Some(turned);
    h.run_steps(2);
    assert_eq!(h.state().last_camera(), Some(turned));
    h.get_by_label("reset view").click();
    h.run_steps(3);
    let app = h.state();
    assert!(app.camera.is_none(), "reset drops the user's camera");
    let again = app.last_camera().expect("camera");
    assert_ne!(again, turned);
    assert_eq!((again.yaw, again.pitch), (framed.yaw, framed.pitch));
    assert_eq!(app.framing.map(|f| f.camera), Some(again), "a new framing");
}

/// Item 4: at 105–115° of elevation the hand and its "drag the hand" hint stay clear of the
/// legend and its colour bar at the view's right edge.
#[test]
fn the_hand_overhead_stays_clear_of_the_legend() {
    let mut h = harness();
    for elevation in [105.0, 115.0] {
        pose(
            &mut h,
            PostureAngles {
                elevation_deg: elevation,
                ..DEFAULT_POSTURE
            },
        );
        let app = h.state();
        let rect = app.viewport_rect.expect("view");
        let handle = app.hand_handle_pos().expect("handle");
        // The legend's strip: the colour bar 40 points from the right edge, its ticks left of it.
        let strip = rect.right() - 0.15 * rect.width();
        assert!(
            handle.x + 8.0 < strip,
            "elevation {elevation}: handle at {handle:?}, legend from x = {strip}"
        );
        let scene = app.last_scene().expect("drawn");
        let hand = image_box(scene, rect.size(), &|k, _| {
            *k == ItemKind::Bone(shoulderlab::model::asset::Bone::Hand)
        });
        assert!(hand.x1 < strip - rect.left(), "{elevation}: hand {hand:?}");
    }
    h.snapshot("app_view_hand_overhead");
}

/// Item 6: ticking "surface" in the envelope's panel does not move the camera (it zoomed far
/// out); the envelope's warning and legend do not overlap (snapshot).
#[test]
fn the_envelope_surface_does_not_zoom_the_view_out() {
    use shoulderlab::envelope::{EnvelopeGrid, GridAxis};
    let mut h = harness();
    {
        let app = h.state_mut();
        app.envelope.grid = EnvelopeGrid {
            azimuth: GridAxis::new(-45.0, 135.0, 45.0),
            elevation: GridAxis::new(-30.0, 90.0, 30.0),
            distance: GridAxis::new(40.0, 100.0, 20.0),
        };
        app.envelope.level = 3.0;
    }
    // The left panel scrolls (the envelope's section is below the fold): bring it into view.
    h.get_by_label("Compute").scroll_to_me();
    h.run_steps(3);
    h.get_by_label("Compute").click();
    h.run_steps(2);
    assert!(h.state_mut().wait_for_envelope(SOLVE), "finished");
    assert!(h.state().envelope.result.is_some(), "computed");
    h.run_steps(3);
    let without = h.state().last_camera().expect("camera");
    h.state_mut().envelope.surface = true;
    h.run_steps(3);
    let app = h.state();
    let scene = app.last_scene().expect("drawn");
    assert!(scene
        .items
        .iter()
        .any(|i| i.kind == ItemKind::EnvelopeSurface));
    assert_eq!(
        app.last_camera(),
        Some(without),
        "the surface kept the camera"
    );
    // Every envelope point is in the picture, left of the legend's strip.
    let rect = app.viewport_rect.expect("view");
    let points = image_box(scene, rect.size(), &|k, _| {
        matches!(k, ItemKind::EnvelopePoint(_))
    });
    assert!(
        points.inside(rect.width(), rect.height(), 0.0),
        "{points:?}"
    );
    assert!(points.x1 < 0.86 * rect.width(), "{points:?}");
    h.snapshot("app_view_envelope_surface");
}

/// Item 4: View ▸ Muscle labels names the six most loaded muscles; with a muscle selected and
/// its moment arm shown, the labels are placed without overlap (the selected one first).
#[test]
fn muscle_labels_name_the_most_loaded_without_overlap() {
    let mut h = harness();
    {
        let app = h.state_mut();
        app.settings.labels = true;
        app.settings.moment_arms = true;
        app.selected = Some(20);
        app.set_time(3.5);
    }
    h.run_steps(3);
    let app = h.state();
    let scene = app.last_scene().expect("drawn");
    let muscles = scene
        .labels
        .iter()
        .filter(|l| l.kind == LabelKind::Muscle)
        .count();
    assert!(
        muscles <= shoulderlab::scene::DEFAULT_LABEL_COUNT,
        "{muscles}"
    );
    assert!(scene.labels.iter().any(|l| l.kind == LabelKind::Highlight));
    assert!(scene.labels.iter().any(|l| l.kind == LabelKind::Aid));
    let rect = app.viewport_rect.expect("view");
    let placed = place_labels(
        &scene.labels,
        &scene.camera,
        rect.width(),
        rect.height(),
        &mut |t| PixelFont.measure(t, 13.0),
        &[],
    );
    assert_eq!(scene.labels[placed[0].index].kind, LabelKind::Highlight);
    for (i, a) in placed.iter().enumerate() {
        for b in &placed[i + 1..] {
            assert!(a.area.overlap(&b.area) <= 0.0, "{a:?} overlaps {b:?}");
        }
    }
    h.snapshot("app_view_muscle_labels");
}

/// Item 7, the case: from plane 90°, elevation 60°, rotation 0°, elbow 30°, a straight
/// upward drag of the hand raises the arm with the smallest change of posture — the elevation
/// rises, the plane and the axial rotation change little (they jumped to 122° and 106.5° while
/// the elevation fell to 36°) and the elbow stays (the grip moves on the sphere about the
/// shoulder that the forearm allows: it went to 74°).
#[test]
fn an_upward_hand_drag_raises_the_arm_smoothly() {
    let mut h = harness();
    pose(&mut h, DEFAULT_POSTURE);
    let handle = h.state().hand_handle_pos().expect("handle");
    h.hover_at(handle);
    h.run_steps(2);
    h.drag_at(handle);
    h.run_steps(2);
    let mut last = h.state().settings.scenario.posture;
    for k in 1..=6 {
        let at = handle + egui::vec2(0.0, -8.0 * k as f32);
        h.hover_at(at);
        h.run_steps(2);
        let now = h.state().settings.scenario.posture;
        // The elbow follows the shoulder–grip distance, which the drag's plane changes.
        for (name, a, b, most) in [
            ("plane", last.plane_deg, now.plane_deg, 8.0),
            ("rotation", last.rotation_deg, now.rotation_deg, 8.0),
            ("elbow", last.elbow_deg, now.elbow_deg, 15.0),
        ] {
            assert!((a - b).abs() < most, "step {k}: {name} {a} → {b}");
        }
        last = now;
    }
    let to = handle + egui::vec2(0.0, -48.0);
    // The last move's solve in before the drop, so that the status line the snapshot shows
    // does not depend on which of the two came last.
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    h.drop_at(to);
    h.run_steps(2);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    let after = h.state().settings.scenario.posture;
    let before = DEFAULT_POSTURE;
    assert!(
        after.elevation_deg > before.elevation_deg + 3.0,
        "the arm rose: {after:?} ({})",
        h.state().status
    );
    assert!(
        (after.plane_deg - before.plane_deg).abs() < 15.0,
        "{after:?}"
    );
    assert!(
        (after.rotation_deg - before.rotation_deg).abs() < 15.0,
        "{after:?}"
    );
    assert!(
        (after.elbow_deg - before.elbow_deg).abs() < 10.0,
        "the elbow kept: {after:?}"
    );
    let now = h.state().hand_handle_pos().expect("handle");
    assert!(
        now.distance(to) < 3.0,
        "the hand is under the pointer: {now:?} {to:?}"
    );
    h.snapshot("app_view_hand_dragged_up");
}
