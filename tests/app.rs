//! The interactive app through egui_kittest with the wgpu renderer (a CPU adapter without a
//! GPU): snapshots of the default screen, after ϑ = 0.4, scrubbed to the hold, a muscle
//! selected; state checks for the slider, the cursor, infeasible settings and a malformed
//! motion file; posture mode (its screen, the switch to it and back, the trial's hold, the hand
//! dragged, an unsolved posture) and the hand force by magnitude and direction; bone meshes
//! that arrive after the first solve (the browser's fetch); the fonts draw every character the app
//! shows (the browser's subset too), and a character none can draw fails the test.
#![cfg(feature = "gui")]

use std::time::Duration;

use egui::accesskit::Role;
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use shoulderlab::app::platform::BrowserError;
use shoulderlab::app::state::PlotAxis;
use shoulderlab::app::ShoulderApp;
use shoulderlab::model::bone_mesh::DEFAULT_BONE_MESHES;
use shoulderlab::motion::reach::{grip_position, max_reach};
use shoulderlab::scenario::{Load as LoadInput, Mode, Scenario, DEFAULT_POSTURE, DEFAULT_TARGET};
use shoulderlab::scene::BoneStyle;

const SOLVE: Duration = Duration::from_secs(120);

fn harness() -> Harness<'static, ShoulderApp> {
    harness_with([1400.0, 860.0], 0.25)
}

/// The app at a window size [points], each step `step_dt` [s] of the app's (simulated) clock.
fn harness_with(size: [f32; 2], step_dt: f32) -> Harness<'static, ShoulderApp> {
    let mut h = Harness::builder()
        .with_size(size)
        .with_step_dt(step_dt)
        .wgpu()
        .build_eframe(|cc| {
            let mut app = ShoulderApp::new(cc);
            // A character no font of the app can draw would show as a box: fail on it instead.
            cc.egui_ctx
                .set_missing_glyph_policy(egui::MissingGlyphPolicy::Panic);
            // Solve times vary from run to run; snapshots must not.
            app.show_timings = false;
            app
        });
    assert!(
        h.state_mut().wait_for_solve(SOLVE),
        "the first solve finished"
    );
    h.run_steps(3);
    h
}

fn forces(app: &ShoulderApp) -> Vec<f64> {
    let e = &app.current.as_ref().expect("solved").evaluation;
    e.frames.iter().flat_map(|f| f.nmfp.clone()).collect()
}

#[test]
fn default_screen_and_theta_change() {
    let mut h = harness();
    {
        let app = h.state();
        assert!(app.error.is_none(), "{:?}", app.error);
        let e = &app.current.as_ref().expect("solved").evaluation;
        assert_eq!(e.frames.len(), 175);
        assert_eq!(app.settings.scenario, Scenario::default());
    }
    // The controls a user looks for are there.
    assert!(
        h.query_all_by_label_contains("stability multiplier")
            .count()
            > 0
    );
    assert!(h.query_all_by_label_contains("Play").count() > 0);
    h.snapshot("app_default");

    // Drag the ϑ slider with the mouse from its handle (ϑ = 1.0, the right end) past its left
    // end (0.4) in one move, so that exactly one re-solve is asked for and the ghost is the
    // ϑ = 1.0 result (each intermediate position would re-solve, and which of those finished
    // would depend on the machine's speed). The forces change.
    let before = forces(h.state());
    let rail = h
        .get_by_role_and_label(Role::Slider, "stability multiplier θ")
        .rect();
    let handle = egui::pos2(rail.right() - 1.0, rail.center().y);
    h.hover_at(handle);
    h.run_steps(2);
    h.drag_at(handle);
    h.run_steps(2);
    assert_eq!(
        h.state().settings.scenario.theta,
        1.0,
        "pressed on the handle"
    );
    let past_left = egui::pos2(rail.left() - 20.0, rail.center().y);
    h.hover_at(past_left);
    h.run_steps(2);
    h.drop_at(past_left);
    h.run_steps(2);
    assert_eq!(h.state().settings.scenario.theta, 0.4, "the slider moved");
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    let after = forces(h.state());
    assert_eq!(
        h.state().current.as_ref().expect("solved").scenario.theta,
        0.4
    );
    let changed = before
        .iter()
        .zip(&after)
        .filter(|(a, b)| (*a - *b).abs() > 1e-4)
        .count();
    assert!(changed > 100, "only {changed} forces changed");
    // The previous result stays as the ghost.
    assert_eq!(
        h.state().previous.as_ref().expect("ghost").scenario.theta,
        1.0
    );
    h.snapshot("app_theta_0_4");
}

#[test]
fn scrubbing_moves_the_cursor_and_selecting_highlights() {
    let mut h = harness();
    // Scrub to the middle of the hold.
    h.state_mut().set_time(3.5);
    h.run_steps(2);
    let app = h.state();
    let f = app.frame().expect("frame");
    let e = &app.current.as_ref().expect("solved").evaluation;
    assert!((e.times_s[f] - 3.5).abs() < 0.021);
    assert_eq!(
        e.phases.as_ref().expect("phases")[f],
        shoulderlab::motion::reach::Phase::Hold
    );
    h.snapshot("app_hold");
    // Stepping moves one sample; the scene follows the cursor.
    h.state_mut().step(1);
    let app = h.state();
    assert_eq!(app.frame(), Some(f + 1));
    let scene = app.scene(1.6).expect("scene");
    assert_eq!(scene.frame, f + 1);

    // Selecting a muscle highlights it in the 3D scene.
    h.state_mut().selected = Some(22);
    h.run_steps(2);
    let scene = h.state().scene(1.6).expect("scene");
    let item = scene
        .items
        .iter()
        .find(|i| i.kind == shoulderlab::scene::ItemKind::Muscle(22))
        .expect("anterior deltoid");
    assert!(item.flags.highlighted);
    // Outlined in the highlight colour, and labelled with its force.
    let outline = scene
        .items
        .iter()
        .find(|i| i.kind == item.kind && i.flags.translucent)
        .expect("outline");
    assert_eq!(outline.colour[..3], shoulderlab::scene::HIGHLIGHT[..3]);
    assert!(scene
        .labels
        .iter()
        .any(|l| l.item == item.id && l.text.contains(" N, ")));
    h.snapshot("app_muscle_selected");
}

#[test]
fn keyboard_steps_and_plays() {
    let mut h = harness();
    h.state_mut().set_time(1.0);
    h.run_steps(1);
    let f = h.state().frame().expect("frame");
    h.key_press(egui::Key::ArrowRight);
    h.run_steps(1);
    assert_eq!(h.state().frame(), Some(f + 1));
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().playback.playing);
    h.key_press(egui::Key::F1);
    h.run_steps(1);
    assert!(h.state().help);
}

#[test]
fn an_infeasible_setting_shows_its_warning() {
    let mut h = harness();
    let s = Scenario {
        load: LoadInput::Kg(60.0),
        ..Scenario::default()
    };
    h.state_mut().set_scenario(s);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    let app = h.state();
    let e = &app.current.as_ref().expect("solved").evaluation;
    assert!(e.summary.infeasible_frames > 0);
    let msg = app.error.as_deref().expect("warning");
    // Which frames, the rows that cannot be met, and what to change in the app's words (the
    // load of 60 kg named, no command-line option).
    assert!(msg.contains("frames not solved (frames"), "{msg}");
    assert!(msg.contains("rows that cannot be met"), "{msg}");
    assert!(msg.contains("hand load of 60 kg"), "{msg}");
    assert!(msg.contains("lower the load"), "{msg}");
    assert!(!msg.contains("--"), "{msg}");
    assert!(h.query_all_by_label_contains("frames not solved").count() > 0);
}

#[test]
fn a_malformed_motion_file_shows_an_error_and_keeps_the_trial() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-app-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let bad = dir.join("broken.trc");
    std::fs::write(&bad, "PathFileType\t4\t(X/Y/Z)\tbroken.trc\nnot a header\n").expect("write");
    let mut h = harness();
    let before = h.state().settings.scenario.clone();
    h.state_mut().open_motion_file(&bad);
    h.run_steps(2);
    let app = h.state();
    let msg = app.error.as_deref().expect("error shown");
    assert!(msg.contains("broken.trc"), "{msg}");
    assert_eq!(app.settings.scenario, before, "the trial is unchanged");
    assert!(
        h.query_all_by_label_contains("cannot open the motion file")
            .count()
            > 0
    );
    assert!(bad.exists(), "the input is not touched");
    let _ = std::fs::remove_dir_all(&dir);
}

/// File ▸ Open reads a scenario file (the scenario replaces the current one; a bad file is
/// shown with its key and leaves the scenario as it was), and File ▸ Export the scenario writes
/// the current one as a file that reads back to it.
#[test]
fn scenario_files_open_and_save_from_the_file_menu() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-app-scenario-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let mut h = harness();
    let before = h.state().settings.scenario.clone();
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[target]\nazimuth_deg = 200\n").expect("write");
    h.state_mut().open_scenario_file(&bad);
    h.run_steps(2);
    {
        let app = h.state();
        let msg = app.error.as_deref().expect("error shown");
        assert!(
            msg.contains("bad.toml") && msg.contains("target.azimuth_deg"),
            "{msg}"
        );
        assert_eq!(app.settings.scenario, before);
    }
    let good = dir.join("task.toml");
    std::fs::write(
        &good,
        "theta = 0.6\nload = \"1kg\"\n[subject]\nmass_kg = 84.6\n",
    )
    .expect("write");
    h.state_mut().open_scenario_file(&good);
    assert!(h.state_mut().wait_for_solve(SOLVE), "solved");
    h.run_steps(2);
    let opened = h.state().settings.scenario.clone();
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    assert_eq!(opened.theta, 0.6);
    assert_eq!(opened.load, LoadInput::Kg(1.0));
    assert_eq!(opened.subject.mass_kg, 84.6);
    h.state_mut().settings.export_dir = dir.clone();
    let saved = h.state_mut().export_scenario().expect("saved");
    assert_eq!(saved.len(), 1, "{saved:?}");
    let back = shoulderlab::scenario::file::from_file(&dir.join("shoulderlab_scenario.toml"))
        .expect("reads back");
    assert_eq!(back, opened);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The reach envelope in the app: computed off the UI thread for the current setting (a coarse
/// grid here, to keep the test short), drawn around the subject with its legend, its points'
/// values under the cursor, a click opening a point, marked stale after a change of setting,
/// and cancellable.
#[test]
fn the_reach_envelope_is_computed_drawn_and_opened() {
    use shoulderlab::envelope::{EnvelopeGrid, GridAxis, PointStatus};
    use shoulderlab::scene::ItemKind;
    let mut h = harness();
    let scenario = h.state().settings.scenario.clone();
    {
        let app = h.state_mut();
        app.envelope.grid = EnvelopeGrid {
            azimuth: GridAxis::new(-45.0, 135.0, 45.0),
            elevation: GridAxis::new(-30.0, 90.0, 30.0),
            distance: GridAxis::new(40.0, 100.0, 20.0),
        };
        app.envelope.surface = true;
        app.envelope.level = 3.0;
    }
    assert!(h.query_all_by_label_contains("Reach envelope").count() > 0);
    // The section is below the fold of the left panel at this size: scroll to it.
    h.get_by_label("Compute").scroll_to_me();
    h.run_steps(3);
    h.get_by_label("Compute").click();
    h.run_steps(2);
    assert!(
        h.state().envelope.running() || h.state().envelope.result.is_some(),
        "the button started it"
    );
    assert!(h.state_mut().wait_for_envelope(SOLVE), "finished");
    h.run_steps(3);
    let env = h.state().envelope.result.clone().expect("an envelope").0;
    assert_eq!(env.points.len(), 100);
    assert!(!h.state().envelope.stale(&scenario));
    let scene = h.state().scene(16.0 / 9.0).expect("scene");
    let drawn = scene
        .items
        .iter()
        .filter(|i| matches!(i.kind, ItemKind::EnvelopePoint(_)))
        .count();
    let (solved, unsolved, _) = env.counts();
    assert_eq!(drawn, solved + unsolved);
    assert!(scene
        .items
        .iter()
        .any(|i| i.kind == ItemKind::EnvelopeSurface));
    assert!(
        scene.legend.title.starts_with("envelope"),
        "{}",
        scene.legend.title
    );
    h.snapshot("app_envelope");

    // A point's values for its tooltip, and a click opening its hold.
    let k = env
        .points
        .iter()
        .position(|p| {
            p.status == PointStatus::Solved
                && p.target.distance_pct == 80.0
                && p.posture.is_some_and(|q| {
                    shoulderlab::scenario::PostureAngles::of_posture(&q).within_ranges()
                })
        })
        .expect("a solved point the posture sliders can show");
    let text = h.state().envelope.describe(k).expect("described");
    assert!(
        text.contains("effort (eq 7)") && text.contains("GH contact"),
        "{text}"
    );
    h.state_mut().open_envelope_point(k);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    {
        let app = h.state();
        let s = &app.settings.scenario;
        assert_eq!(s.mode, shoulderlab::scenario::Mode::Posture);
        assert_eq!(s.target, env.points[k].target);
        let held = env.points[k].posture.expect("posed");
        let shown = app.current.as_ref().expect("solved");
        let f = &shown.evaluation.frames[0];
        let angles = shoulderlab::scenario::PostureAngles::of_posture(&held);
        assert!(
            angles.within_ranges(),
            "pick a point the sliders can show: {angles:?}"
        );
        // The posture mode's hold is the envelope's point to the 0.1° the angle sliders keep:
        // about the same largest muscle force.
        for (a, b) in s.posture.values().iter().zip(angles.values()) {
            assert!(
                (a - b).abs() <= 0.05 + 1e-9,
                "{:?} vs {angles:?}",
                s.posture
            );
        }
        assert!(f.status.is_solved());
        let max = f.nmfp.iter().copied().fold(0.0, f64::max);
        let want = env.points[k].max_nmfp.expect("solved");
        assert!((max - want).abs() < 0.02 * want + 0.002, "{max} vs {want}");
    }
    h.snapshot("app_envelope_point_opened");

    // Not following changes, a change of load makes it stale (kept, marked); a new one can be
    // cancelled.
    h.state_mut().envelope.live = false;
    let mut s = h.state().settings.scenario.clone();
    s.load = LoadInput::Kg(3.0);
    h.state_mut().set_scenario(s.clone());
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    assert!(h.state().envelope.stale(&s));
    assert!(h.query_all_by_label_contains("earlier setting").count() > 0);
    h.state_mut().envelope.start(&s);
    h.state_mut().envelope.cancel();
    assert!(!h.state().envelope.running());
    assert!(h.state().envelope.result.is_some(), "the last result stays");

    // Following changes (the default, D77), the envelope is re-solved for the new load by
    // itself, coarse to fine, and equals the envelope of that setting computed on its own.
    h.state_mut().envelope.live = true;
    let mut s = h.state().settings.scenario.clone();
    s.load = LoadInput::Kg(2.0);
    h.state_mut().set_scenario(s.clone());
    h.run_steps(2);
    assert!(h.state_mut().wait_for_envelope(SOLVE), "followed");
    h.run_steps(2);
    assert!(!h.state().envelope.stale(&s));
    let followed = h.state().envelope.result.clone().expect("an envelope").0;
    let fresh = shoulderlab::envelope::compute_envelope(
        &s.trial().expect("trial"),
        &shoulderlab::model::asset::ModelAsset::default_asset().expect("asset"),
        &followed.grid,
        &s.solve_options(),
        &shoulderlab::envelope::EnvelopeProgress::new(),
    )
    .expect("fresh");
    for (a, f) in followed.points.iter().zip(&fresh.points) {
        assert_eq!((a.status, a.load_kg), (f.status, f.load_kg));
        if let (Some(x), Some(y)) = (a.max_nmfp, f.max_nmfp) {
            assert!((x - y).abs() <= 1e-6 * (1.0 + y), "{x} vs {y}");
        }
    }

    // Back to the trial: its own reach target, not the envelope point's (issue 33 item 8).
    assert_ne!(s.target, scenario.target);
    // (The mode switch's path: set_mode is what its radio button does.)
    h.state_mut().set_mode(Mode::Trial);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    assert_eq!(h.state().settings.scenario.mode, Mode::Trial);
    assert_eq!(h.state().settings.scenario.target, scenario.target);
    assert_eq!(h.state().settings.scenario.load, LoadInput::Kg(2.0));
}

// Posture mode (issue 17): the mode switch, the sliders' posture solved as one static frame,
// the hand dragged in the 3D view, an unsolved posture, the hand force by its direction.

/// Click the mode switch's radio button `name` and wait for the solve it asks for.
fn switch_mode(h: &mut Harness<'static, ShoulderApp>, name: &str) {
    // The panel may be scrolled down (to the envelope): bring the switch into view.
    h.get_by_role_and_label(Role::RadioButton, name)
        .scroll_to_me();
    h.run_steps(2);
    h.get_by_role_and_label(Role::RadioButton, name).click();
    h.run_steps(2);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
}

#[test]
fn switching_to_posture_mode_and_back_keeps_the_settings() {
    let mut h = harness();
    let mut edited = Scenario {
        theta: 0.7,
        load: LoadInput::Kg(1.5),
        hand_force: shoulderlab::scenario::HandForce::new(0.0, -10.0, 0.0),
        ..Scenario::default()
    };
    edited.target.azimuth_deg = 30.0;
    edited.disabled[3] = true;
    h.state_mut().set_scenario(edited.clone());
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);

    switch_mode(&mut h, "posture");
    {
        let app = h.state();
        let s = &app.settings.scenario;
        assert_eq!(s.mode, Mode::Posture);
        assert_eq!(
            Scenario {
                mode: Mode::Trial,
                ..s.clone()
            },
            edited,
            "only the mode changed"
        );
        let c = app.current.as_ref().expect("solved");
        assert!(c.scenario.is_posture());
        assert_eq!(c.evaluation.frames.len(), 3, "one posture held still");
        let hold = c.hold.as_ref().expect("a posture's forces");
        assert_eq!(hold.status, "solved", "{:?}", hold.unsolved);
        assert_eq!(hold.load_kg, 1.5);
        assert!(app.error.is_none(), "{:?}", app.error);
    }
    // The time series give way to bars and tables, the timeline to a line.
    assert!(h.query_all_by_label_contains("the 10 highest").count() > 0);
    assert!(
        h.query_all_by_label_contains("joint contact forces")
            .count()
            > 0
    );
    assert!(h.query_all_by_label_contains("no timeline").count() > 0);
    assert!(h.query_all_by_label_contains("Play").count() == 0);
    assert!(h.query_all_by_label_contains("plane of elevation").count() > 0);

    switch_mode(&mut h, "trial");
    let app = h.state();
    assert_eq!(app.settings.scenario, edited, "back to the same trial");
    let c = app.current.as_ref().expect("solved");
    assert_eq!(c.evaluation.frames.len(), 175);
    assert!(c.hold.is_none());
    assert!(h.query_all_by_label_contains("Play").count() > 0);
}

#[test]
fn posture_mode_screen_from_the_trials_hold() {
    let mut h = harness();
    switch_mode(&mut h, "posture");
    assert_eq!(h.state().settings.scenario.posture, DEFAULT_POSTURE);
    h.snapshot("app_posture");

    // "from the trial's hold": the posture the reach holds, whose grip is on the target.
    h.get_by_label("from the trial's hold").click();
    h.run_steps(2);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    let app = h.state();
    let c = app.current.as_ref().expect("solved");
    let angles = app.settings.scenario.posture;
    assert_ne!(angles, DEFAULT_POSTURE);
    let grip = grip_position(&c.model, &angles.posture());
    let t = DEFAULT_TARGET;
    let d = t.direction();
    let target = d * (t.distance_pct / 100.0 * max_reach(&c.model, &d));
    assert!(
        (grip - target).norm() < 1e-3,
        "the grip is {} m from the target",
        (grip - target).norm()
    );
    assert_eq!(c.scenario.posture, angles, "the hold was solved");
    // One solve of the hold, its angles on the sliders' 0.1° steps: the ghost is the posture
    // shown before the click, whenever the solve finished.
    assert_eq!(
        app.previous.as_ref().map(|p| p.scenario.posture),
        Some(DEFAULT_POSTURE)
    );
    for v in angles.values() {
        assert!(
            ((v * 10.0).round() - v * 10.0).abs() < 1e-9,
            "{v} on a 0.1° step"
        );
    }
    h.snapshot("app_posture_hold");
}

#[test]
fn dragging_the_hand_poses_the_arm_and_the_sliders_follow() {
    let mut h = harness();
    switch_mode(&mut h, "posture");
    let before = h.state().settings.scenario.posture;
    let handle = h.state().hand_handle_pos().expect("a handle at the grip");
    let to = handle + egui::vec2(-30.0, -25.0);
    h.hover_at(handle);
    h.run_steps(2);
    h.drag_at(handle);
    h.run_steps(2);
    let mid = handle + egui::vec2(-15.0, -12.0);
    h.hover_at(mid);
    h.run_steps(2);
    assert!(
        h.state().hand_drag.is_some(),
        "the press grabbed the handle"
    );
    h.hover_at(to);
    h.run_steps(2);
    h.drop_at(to);
    h.run_steps(2);
    assert!(h.state().hand_drag.is_none());
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    let app = h.state();
    let after = app.settings.scenario.posture;
    assert_ne!(
        after, before,
        "the angles followed the drag ({})",
        app.status
    );
    assert_eq!(
        (after.torso_deg, after.forearm_deg),
        (before.torso_deg, before.forearm_deg),
        "the IK keeps the torso and the forearm"
    );
    // The grip is where the pointer let go (the camera held still during the drag).
    let now = app.hand_handle_pos().expect("handle");
    assert!(
        now.distance(to) < 2.0,
        "handle at {now:?}, dropped at {to:?}"
    );
    assert!(app.current.as_ref().expect("solved").scenario.posture == after);
}

#[test]
fn an_unsolved_posture_says_so_and_shows_no_forces() {
    let mut h = harness();
    // 15 kg: the top of the panel's load slider (which would clamp more to it).
    let s = Scenario {
        mode: Mode::Posture,
        load: LoadInput::Kg(15.0),
        ..Scenario::default()
    };
    h.state_mut().set_scenario(s);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    let app = h.state();
    let hold = app
        .current
        .as_ref()
        .and_then(|c| c.hold.clone())
        .expect("a posture");
    assert_eq!(hold.status, "not solved");
    let msg = app.error.as_deref().expect("warning");
    assert!(msg.contains("the posture could not be solved"), "{msg}");
    assert_eq!(app.settings.scenario.load, LoadInput::Kg(15.0));
    assert!(
        h.query_all_by_label_contains("no muscle or contact forces")
            .count()
            > 0
    );
    assert!(h.query_all_by_label_contains("force [N]").count() == 0);
    // The view's warning speaks of the posture, not of a frame, and not in Rust's words.
    let scene = h.state().scene(1.6).expect("scene");
    assert!(
        scene
            .warnings
            .iter()
            .any(|w| w.starts_with("the posture is not solved (infeasible)")),
        "{:?}",
        scene.warnings
    );
    assert!(
        scene
            .warnings
            .iter()
            .all(|w| !w.contains("frame 1") && !w.contains("Infeasible")),
        "{:?}",
        scene.warnings
    );
    h.snapshot("app_posture_unsolved");
}

#[test]
fn the_hand_force_can_be_entered_by_magnitude_and_direction() {
    let mut h = harness();
    let s = Scenario {
        hand_force: shoulderlab::scenario::HandForce::new(0.0, -40.0, 0.0),
        ..Scenario::default()
    };
    h.state_mut().set_scenario(s.clone());
    h.run_steps(2);
    h.get_by_role_and_label(Role::RadioButton, "|F| and direction")
        .click();
    h.run_steps(3);
    let app = h.state();
    assert!(app.settings.hand_force_entry.by_direction);
    assert_eq!(
        app.settings.scenario, s,
        "switching the entry changes no force"
    );
    assert_eq!(
        (
            app.settings.hand_force_entry.azimuth_deg,
            app.settings.hand_force_entry.elevation_deg
        ),
        (180.0, 0.0),
        "a push forward on a handle: the force on the hand points back"
    );
}

#[test]
fn a_motion_file_opened_in_posture_mode_is_shown_and_the_posture_kept() {
    use shoulderlab::motion::reach::landmark_motion;
    use shoulderlab::motion::trc::write_trc;
    use shoulderlab::motion::MarkerData;
    let mut h = harness();
    h.state_mut().set_mode(Mode::Posture);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    // A short motion file: the default posture held for 12 frames.
    let model = h.state().current.as_ref().expect("solved").model.clone();
    let motion = landmark_motion(&model, &[DEFAULT_POSTURE.posture(); 12], 25.0, "held");
    let dir = std::env::temp_dir().join(format!("shoulderlab-app-posture-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("held.trc");
    write_trc(&MarkerData::from(&motion), &path).expect("write");

    h.state_mut().open_motion_file(&path);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    let s = h.state().settings.scenario.clone();
    assert_eq!(s.mode, Mode::Trial, "a file is a trial: it is shown");
    assert_eq!(s.file.as_deref(), Some(path.as_path()));
    assert_eq!(s.posture, DEFAULT_POSTURE);
    assert_eq!(
        h.state()
            .current
            .as_ref()
            .expect("solved")
            .evaluation
            .frames
            .len(),
        12
    );
    // Posture mode and back: the file stays the trial.
    h.state_mut().set_mode(Mode::Posture);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    assert_eq!(
        h.state().settings.scenario.file.as_deref(),
        Some(path.as_path())
    );
    assert!(h
        .state()
        .current
        .as_ref()
        .expect("solved")
        .scenario
        .is_posture());
    h.state_mut().set_mode(Mode::Trial);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    let c = h.state().current.clone().expect("solved");
    assert_eq!(c.evaluation.frames.len(), 12);
    assert!(c.hold.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Compare two settings: the shown result pinned as A stays the plots' ghost through later
/// changes (not the previous result), and the table gives A, B and B − A.
#[test]
fn a_pinned_result_is_compared_with_what_is_shown() {
    use shoulderlab::app::compare::{comparison_rows, Measures};
    let mut h = harness();
    assert!(h.query_all_by_label_contains("Pin this as A").count() > 0);
    h.get_by_label("Pin this as A").click();
    h.run_steps(2);
    let a = h.state().pinned.clone().expect("pinned");
    assert_eq!(a.scenario, Scenario::default());
    // Two changes: with A pinned the ghost stays A, not the result in between.
    for load in [10.0, 40.0] {
        let mut s = h.state().settings.scenario.clone();
        s.load = LoadInput::PercentOfStrength(load);
        h.state_mut().set_scenario(s);
        assert!(h.state_mut().wait_for_solve(SOLVE));
        h.run_steps(2);
    }
    let (reference, name) = h.state().reference().expect("a reference");
    assert_eq!(name, "A");
    assert_eq!(reference.scenario, a.scenario);
    let b = h.state().current.clone().expect("shown");
    let rows = comparison_rows(&Measures::of(&a), &Measures::of(&b));
    let peak = &rows[0];
    let (ta, tb) = (
        a.evaluation.summary.dynamic.max_nm,
        b.evaluation.summary.dynamic.max_nm,
    );
    assert!(tb > ta, "40 % lifts more than 25 %: {tb} vs {ta}");
    assert_eq!(peak[1], format!("{ta:.1}"));
    assert_eq!(peak[2], format!("{tb:.1}"));
    assert!(peak[3].starts_with('+'), "{peak:?}");
    assert!(h.query_all_by_label_contains("B − A").count() > 0);
    assert!(
        h.query_all_by_label_contains("peak shoulder torque")
            .count()
            > 0
    );
    // A taller window, so that the table under the trial summary is in the picture.
    h.set_size(egui::vec2(1400.0, 1250.0));
    h.run_steps(3);
    h.snapshot("app_compare");
    // Unpinned, the ghost is the previous result again.
    h.get_by_label("Unpin A").click();
    h.run_steps(2);
    assert!(h.state().pinned.is_none());
    assert_eq!(h.state().reference().map(|r| r.1), Some("previous"));
}

/// The 3D view is drawn again only when its picture changes: idle frames (a hover over the
/// plots, a repaint) reuse the last drawing; a turned camera, a scrubbed frame or a View item
/// (the room, origins and insertions, a selected muscle's moment arm) draws it again.
#[test]
fn the_view_is_redrawn_only_when_its_picture_changes() {
    let mut h = harness();
    let Some(before) = h.state().viewport_draws() else {
        eprintln!("no GPU: skipping");
        return;
    };
    h.run_steps(4);
    assert_eq!(
        h.state().viewport_draws(),
        Some(before),
        "idle frames reuse the view"
    );
    let mut camera = h.state().last_camera().expect("camera");
    camera.yaw += 0.2;
    h.state_mut().camera = Some(camera);
    h.run_steps(1);
    let turned = h.state().viewport_draws().expect("draws");
    assert!(turned > before, "a turned camera redraws");
    h.state_mut().settings.room = false;
    h.run_steps(1);
    let scene = h.state().scene(1.6).expect("scene");
    assert!(!scene
        .items
        .iter()
        .any(|i| matches!(i.kind, shoulderlab::scene::ItemKind::Seat)));
    assert!(
        h.state().viewport_draws().expect("draws") > turned,
        "the room off redraws"
    );
    h.state_mut().settings.attachments = true;
    h.state_mut().settings.moment_arms = true;
    h.state_mut().selected = Some(20);
    h.run_steps(2);
    let scene = h.state().scene(1.6).expect("scene");
    let count = |f: &dyn Fn(&shoulderlab::scene::ItemKind) -> bool| {
        scene.items.iter().filter(|i| f(&i.kind)).count()
    };
    use shoulderlab::scene::ItemKind;
    assert_eq!(count(&|k| matches!(k, ItemKind::Attachment { .. })), 76);
    assert_eq!(count(&|k| *k == ItemKind::MomentArm(20)), 4);
    assert!(scene
        .labels
        .iter()
        .any(|l| l.text.starts_with("moment arm about GH")));
}

/// The browser fetches the anatomical bone meshes beside its module, after the first solve:
/// until they arrive, or when they do not, the view shows the procedural bones (with a status
/// message, not an error); when they arrive the shown result gets them without a new solve,
/// and View ▸ Anatomical bones still switches between the two.
#[test]
fn bone_meshes_that_arrive_later_are_shown_without_a_new_solve() {
    let mut h = harness();
    assert_eq!(h.state().bones_shown(), Some(BoneStyle::Anatomical));
    // As in the browser before the fetch: the result has no anatomical meshes.
    h.state_mut().current.as_mut().expect("solved").anatomical = None;
    h.run_steps(2);
    assert_eq!(h.state().bones_shown(), Some(BoneStyle::Procedural));
    for bad in [
        Err(BrowserError::from("cannot fetch pkg/bones.slbm: blocked")),
        Ok(b"SLBM but not really".to_vec()),
    ] {
        h.state_mut().receive_bone_meshes(bad);
        h.run_steps(2);
        let app = h.state();
        assert_eq!(app.bones_shown(), Some(BoneStyle::Procedural));
        assert!(app.status.contains("procedural bones"), "{}", app.status);
        assert!(app.error.is_none(), "{:?}", app.error);
    }
    let evaluation = h
        .state()
        .current
        .as_ref()
        .expect("solved")
        .evaluation
        .clone();
    h.state_mut()
        .receive_bone_meshes(Ok(DEFAULT_BONE_MESHES.to_vec()));
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.bones_shown(), Some(BoneStyle::Anatomical));
    let shown = &app.current.as_ref().expect("solved").evaluation;
    assert!(std::sync::Arc::ptr_eq(shown, &evaluation), "no new solve");
    assert!(!app.solving());
    h.state_mut().settings.bones = BoneStyle::Procedural;
    h.run_steps(1);
    assert_eq!(h.state().bones_shown(), Some(BoneStyle::Procedural));
    h.state_mut().settings.bones = BoneStyle::Anatomical;
    h.run_steps(1);
    assert_eq!(h.state().bones_shown(), Some(BoneStyle::Anatomical));
    // Another subject's model gets them too.
    let s = Scenario {
        subject: shoulderlab::model::subject::Subject::female_mean(),
        ..h.state().settings.scenario.clone()
    };
    h.state_mut().set_scenario(s);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(2);
    let app = h.state();
    assert_eq!(app.settings.scenario.subject.name, "female-mean");
    assert_eq!(app.bones_shown(), Some(BoneStyle::Anatomical));
}

#[test]
fn settings_edited_by_hand_are_brought_into_range_and_the_status_says_so() {
    let mut settings = shoulderlab::app::Settings::default();
    settings.scenario.subject.stature_m = 2.4;
    settings.scenario.theta = f64::NAN;
    let mut app = ShoulderApp::with_settings(settings, None);
    app.show_timings = false;
    assert!(app.wait_for_solve(SOLVE), "solved");
    assert_eq!(app.settings.scenario.subject.stature_m, 2.1);
    assert_eq!(app.settings.scenario.theta, Scenario::default().theta);
    assert!(app.error.is_none(), "{:?}", app.error);
    assert!(
        app.status
            .starts_with("the saved stature 2.400 m is outside 1.4–2.1 m: set to 2.100 m; the saved θ is not a number: set to"),
        "{}",
        app.status
    );
    assert!(app.status.ends_with("Solved 175 frames"), "{}", app.status);
}

/// Every character in the string literals the app can show (src/, but for the command line, the
/// asset derivation, the Markdown description and the unit tests), paired with the file it is in.
fn characters_the_app_shows() -> Vec<(char, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let skipped = [
        "src/cli",
        "src/main.rs",
        "src/model/derive",
        "src/export/describe.rs",
    ];
    let mut files = vec![root.join("src")];
    let mut found = std::collections::BTreeMap::<char, String>::new();
    while let Some(path) = files.pop() {
        let rel = path.strip_prefix(root).expect("under the root");
        let rel = rel.to_string_lossy().replace('\\', "/");
        if skipped.iter().any(|s| rel.starts_with(s)) {
            continue;
        }
        if path.is_dir() {
            for entry in std::fs::read_dir(&path).expect("a source folder") {
                files.push(entry.expect("an entry").path());
            }
            continue;
        }
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("a source file");
        for line in text.lines() {
            let code = line.trim_start();
            if code.starts_with("#[cfg(test)]") {
                break; // the unit tests close the file
            }
            if code.starts_with("//") {
                continue;
            }
            // The characters between double quotes (string literals, a `\"` skipped); a trailing
            // comment after the code is left out.
            let mut inside = false;
            let mut escaped = false;
            let mut previous = ' ';
            for c in line.chars() {
                if !inside && c == '/' && previous == '/' {
                    break;
                }
                if inside && !escaped && c == '"' {
                    inside = false;
                } else if !inside && c == '"' && previous != '\'' {
                    inside = true;
                } else if inside && !c.is_ascii() {
                    found.entry(c).or_insert_with(|| rel.clone());
                }
                escaped = inside && c == '\\' && !escaped;
                previous = c;
            }
        }
    }
    found.into_iter().collect()
}

/// The browser's subset of Ubuntu Light (`assets/fonts/ubuntu-light-web.ttf`, issue 18) draws every
/// character the app's own text uses, the printable ASCII, Latin-1 and Latin Extended-A, each with
/// the advance of the desktop's full font (so a line is laid out as on the desktop); and the
/// desktop's font draws them too (else the app would show egui's replacement box).
#[test]
fn the_web_font_draws_every_character_of_the_app_as_the_desktop_font() {
    use egui::epaint::text::{Fonts, TextOptions};
    use egui::{FontFamily, FontId};
    use shoulderlab::app::fonts;

    let shown = characters_the_app_shows();
    assert!(
        shown.iter().any(|(c, _)| *c == 'θ') && shown.iter().any(|(c, _)| *c == '°'),
        "the scan finds the app's θ and °: {shown:?}"
    );
    let mut wanted: Vec<(char, String)> = (0x20u32..0x7f)
        .chain(0xa0..0x180)
        .filter_map(char::from_u32)
        .map(|c| (c, "the subset's promise".to_owned()))
        .collect();
    wanted.extend(shown);

    let mut desktop = Fonts::new(TextOptions::default(), fonts::definitions());
    let mut web = Fonts::new(
        TextOptions::default(),
        fonts::definitions_with(fonts::WEB_TEXT_FONT),
    );
    let mut desktop = desktop.with_pixels_per_point(1.0);
    let mut web = web.with_pixels_per_point(1.0);
    let font = FontId::new(14.0, FontFamily::Proportional);
    let mut missing = Vec::new();
    for (c, file) in &wanted {
        if c.is_whitespace() && *c != ' ' && *c != '\u{a0}' {
            continue; // control-like spaces have no glyph in any font
        }
        let (d, w) = (desktop.has_glyph(&font, *c), web.has_glyph(&font, *c));
        if !d || !w {
            missing.push(format!(
                "{c:?} (U+{:04X}, {file}): desktop {d}, web {w}",
                *c as u32
            ));
            continue;
        }
        let (dw, ww) = (desktop.glyph_width(&font, *c), web.glyph_width(&font, *c));
        if dw != ww {
            missing.push(format!(
                "{c:?}: advance {dw} on the desktop, {ww} on the web"
            ));
        }
    }
    assert!(
        missing.is_empty(),
        "characters the fonts cannot draw alike:\n{}",
        missing.join("\n")
    );
    // And the subset is smaller: the point of it.
    assert!(fonts::WEB_TEXT_FONT.len() * 2 < epaint_default_fonts::UBUNTU_LIGHT.len());
}

// Issue 33: playback on the clock, plots that line up and teach, menus and panels that do not
// fight the user, no internal words, the page at a projector's 1024 × 768.

/// Playback follows the app's own clock (the harness's simulated one: each step is a frame
/// of `step_dt` seconds, however long it took to draw): at every speed the cursor moves by the
/// speed times the clock, skipping samples when frames are slow (0.43 s a frame, as on the CPU
/// adapter, is about 11 samples of the 25 Hz trial), and loops at the end.
#[test]
fn playback_follows_the_apps_clock_at_every_speed() {
    for step_dt in [0.25_f32, 0.43] {
        let mut h = harness_with([1400.0, 860.0], step_dt);
        for speed in [0.1, 0.25, 0.5, 1.0, 2.0] {
            h.state_mut().settings.speed = speed;
            h.state_mut().set_time(0.5);
            h.state_mut().playback.playing = true;
            // The first frame anchors the clock where the cursor is.
            h.run_steps(1);
            let start = h.state().playback.time_s;
            let clock0 = h.ctx.input(|i| i.time);
            let f0 = h.state().frame().expect("frame");
            let steps = 5;
            h.run_steps(steps);
            let played = h.state().playback.time_s - start;
            // The app's own clock (egui's frame time), which the harness advances.
            let clock = h.ctx.input(|i| i.time) - clock0;
            assert!(clock >= steps as f64 * step_dt as f64 - 1e-6, "{clock}");
            assert!(
                (played - speed * clock).abs() < 1e-6,
                "at {speed}× with {step_dt} s frames: {played:.4} s of trial in {clock:.2} s"
            );
            let skipped = h.state().frame().expect("frame") - f0;
            assert!(
                skipped as f64 >= (speed * clock * 25.0).floor() - 1.0,
                "{skipped} samples"
            );
            h.state_mut().playback.playing = false;
            h.run_steps(1);
        }
        // Past the end it loops to the start (7 s trial at 2×: within a few frames).
        let end = *h
            .state()
            .current
            .as_ref()
            .expect("solved")
            .evaluation
            .times_s
            .last()
            .expect("times");
        h.state_mut().set_time(end - 0.1);
        h.state_mut().playback.playing = true;
        h.run_steps(3);
        let t = h.state().playback.time_s;
        assert!(t < end - 0.1, "looped to {t}");
        assert!(h.state().playback.playing);
    }
}

/// The GH stability plot's axes are fixed (the ϑ = 1 extent whatever ϑ is): at ϑ = 0.44 the
/// polygon is drawn smaller, inside the dashed ϑ = 1 outline; the axes name anterior and
/// superior; the plot's bottom is on screen, above the timeline.
#[test]
fn the_stability_plot_shows_theta_at_a_fixed_scale() {
    let mut h = harness();
    // Its names above it (not a legend over it), and room for the square plot and its axis
    // (at least 120 points and 30) between them and the timeline.
    let timeline_top = h.get_by_label("Play").rect().top();
    let names = h.get_by_label("stability limit (θ = 1.00)").rect();
    assert!(
        names.bottom() + 150.0 <= timeline_top,
        "the stability plot's names at {names:?}, the timeline at {timeline_top}"
    );
    h.snapshot("app_stability_theta_1");
    let s = Scenario {
        theta: 0.44,
        ..Scenario::default()
    };
    h.state_mut().set_scenario(s);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    assert!(
        h.query_all_by_label_contains("dashed: the limit at θ = 1")
            .count()
            > 0
    );
    assert!(h.query_all_by_label("stability limit (θ = 0.44)").count() > 0);
    h.snapshot("app_stability_theta_0_44");
}

/// File and View stay open while their fields and checkboxes are used.
#[test]
fn the_file_and_view_menus_stay_open_while_edited() {
    let mut h = harness();
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label("Export folder").click();
    h.run_steps(2);
    assert!(
        h.query_all_by_label_contains("Image size").count() > 0,
        "the File menu is still open after a click in the export folder"
    );
    h.snapshot("app_file_menu_open");
    h.key_press(egui::Key::Escape);
    h.run_steps(2);
    h.get_by_label("View").click();
    h.run_steps(2);
    let wraps = h.state().settings.wraps;
    h.get_by_label("Wrapping surfaces").click();
    h.run_steps(2);
    assert_ne!(
        h.state().settings.wraps,
        wraps,
        "the checkbox took the click"
    );
    h.get_by_label("Muscle labels").click();
    h.run_steps(2);
    assert!(
        h.state().settings.labels,
        "a second checkbox, the menu still open"
    );
    assert!(
        h.query_all_by_label_contains("Origins and insertions")
            .count()
            > 0
    );
}

/// A warning does not move the controls: the line it takes is there without one.
#[test]
fn a_warning_does_not_shift_the_controls() {
    let mut h = harness();
    let slider = |h: &Harness<'static, ShoulderApp>| {
        h.get_by_role_and_label(Role::Slider, "stability multiplier θ")
            .rect()
    };
    let before = slider(&h);
    h.state_mut().error = Some("a long warning that would have pushed the page down".into());
    h.run_steps(3);
    assert!(h.query_all_by_label_contains("a long warning").count() > 0);
    assert_eq!(slider(&h), before, "the θ slider stayed where it was");
}

/// The view's PNG goes where the save dialog says, never over an earlier one unless asked.
#[test]
fn the_png_export_does_not_overwrite_an_earlier_one() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-app-png-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let mut h = harness();
    h.state_mut().settings.export_dir = dir.clone();
    let first = h
        .state_mut()
        .export_png([64, 48])
        .expect("saved")
        .expect("at once");
    let second = h
        .state_mut()
        .export_png([64, 48])
        .expect("saved")
        .expect("at once");
    assert_ne!(first, second, "the second export took a free name");
    assert!(dir.join("shoulderlab_view.png").exists());
    assert!(dir.join("shoulderlab_view_2.png").exists());
    let keep = std::fs::read(dir.join("shoulderlab_view.png")).expect("read");
    let refused = h
        .state_mut()
        .export_png_as([32, 32], &dir.join("shoulderlab_view.png"), false);
    assert!(refused.is_err(), "an existing file is not replaced unasked");
    assert_eq!(
        std::fs::read(dir.join("shoulderlab_view.png")).expect("read"),
        keep
    );
    h.state_mut()
        .export_png_as([32, 32], &dir.join("shoulderlab_view.png"), true)
        .expect("replaced when asked");
    assert_ne!(
        std::fs::read(dir.join("shoulderlab_view.png")).expect("read"),
        keep
    );
    // The menu's item opens the save dialog with the next free name.
    h.get_by_label("File").click();
    h.run_steps(2);
    h.get_by_label("Save PNG of the view…").click();
    h.run_steps(2);
    let d = h.state().files.dialog.clone().expect("the save dialog");
    assert_eq!(d.typed, "shoulderlab_view_3.png");
    assert_eq!(d.dir, dir);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Disabling a muscle under the pointer re-solves without moving the rows under it; the new
/// order is shown once the pointer leaves the list.
#[test]
fn the_muscle_list_does_not_resort_under_the_pointer() {
    let mut h = harness();
    let top = {
        let e = &h.state().current.as_ref().expect("solved").evaluation;
        (0..e.summary.peak_nmfp.len())
            .max_by(|a, b| e.summary.peak_nmfp[*a].total_cmp(&e.summary.peak_nmfp[*b]))
            .expect("elements")
    };
    let name = format!(
        "{:2} {}",
        top + 1,
        shoulderlab::model::asset::ELEMENT_NAMES[top]
    );
    // The list's row (the muscle plot names it too, further right).
    let row_of = |h: &Harness<'static, ShoulderApp>| {
        h.query_all_by_label(&name)
            .map(|n| n.rect())
            .find(|r| r.left() < 400.0)
            .expect("the list's row")
    };
    // Scrolled into view (the list is below the fold of the left panel).
    h.query_all_by_label(&name)
        .find(|n| n.rect().left() < 400.0)
        .expect("the list's row")
        .scroll_to_me();
    h.run_steps(3);
    let row = row_of(&h);
    assert!(row.bottom() < 860.0, "the row is on screen: {row:?}");
    h.hover_at(row.center());
    h.run_steps(2);
    // The row's checkbox, as a click on it does.
    let mut s = h.state().settings.scenario.clone();
    s.disabled[top] = true;
    h.state_mut().set_scenario(s);
    assert!(h.state_mut().wait_for_solve(SOLVE));
    h.run_steps(3);
    assert_eq!(row_of(&h), row, "the row stayed under the pointer");
    h.hover_at(egui::pos2(900.0, 300.0));
    h.run_steps(3);
    assert!(
        row_of(&h).top() > row.top(),
        "re-sorted once the pointer left: the disabled element carries nothing"
    );
}

/// No Rust names on screen: the timeline names the phase in words.
#[test]
fn the_timeline_names_the_phase_in_words() {
    let mut h = harness();
    h.state_mut().set_time(0.0);
    h.run_steps(2);
    assert!(
        h.query_all_by_label_contains("at rest before the reach")
            .count()
            > 0
    );
    assert_eq!(h.query_all_by_label_contains("RestBefore").count(), 0);
    h.state_mut().set_time(3.5);
    h.run_steps(2);
    assert!(
        h.query_all_by_label_contains("holding at the target")
            .count()
            > 0
    );
}

/// A measured joint force opened beside the motion is drawn on the contact plot (issue 31).
#[test]
fn a_measured_joint_force_is_drawn_on_the_contact_plot() {
    let mut h = harness();
    let mut csv = String::from("time_s,fx_n,fy_n,fz_n\n");
    for k in 0..=70 {
        let t = k as f64 * 0.1;
        csv.push_str(&format!(
            "{t:.1},{},{},{}\n",
            300.0 + 20.0 * t,
            100.0,
            -50.0
        ));
    }
    csv.push_str("7.1,nan,nan,nan\n");
    h.state_mut()
        .open_measured_force_bytes("implant.csv", csv.as_bytes());
    h.run_steps(3);
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    let m = h.state().measured.clone().expect("measured");
    assert_eq!(m.source, "implant.csv");
    assert_eq!(m.runs().len(), 1, "the missing sample ends the run");
    assert!(
        (m.magnitude_n[0].expect("a sample")
            - (300f64.powi(2) + 100f64.powi(2) + 50f64.powi(2)).sqrt())
        .abs()
            < 1e-9
    );
    assert!(
        h.query_all_by_label_contains("dashed: the GH force measured (implant.csv)")
            .count()
            > 0
    );
    h.snapshot("app_measured_contact");
    // A bad file names itself and leaves the plot as it was.
    h.state_mut()
        .open_measured_force_bytes("bad.csv", b"time_s,fx_n\n0,1\n");
    h.run_steps(2);
    let msg = h.state().error.clone().expect("an error");
    assert!(msg.contains("bad.csv"), "{msg}");
    assert_eq!(
        h.state().measured.as_ref().map(|m| m.source.as_str()),
        Some("implant.csv")
    );
}

/// The muscle and contact-force plots against a joint angle (issue 31 item 5): the choice is
/// the app's setting, the plots' axis names it, the cursor stays the shown frame, and a
/// measured force is drawn at the trial's elevation at each of its times.
#[test]
fn the_force_plots_can_be_drawn_against_arm_elevation() {
    let mut h = harness();
    let mut csv = String::from("time_s,fx_n,fy_n,fz_n\n");
    for k in 0..=70 {
        let t = k as f64 * 0.1;
        csv.push_str(&format!("{t:.1},{},100,-50\n", 300.0 + 20.0 * t));
    }
    h.state_mut()
        .open_measured_force_bytes("implant.csv", csv.as_bytes());
    h.state_mut().settings.plot_x = PlotAxis::Elevation;
    h.state_mut().set_time(3.5);
    h.run_steps(3);
    assert!(h.state().error.is_none(), "{:?}", h.state().error);
    assert!(
        h.query_all_by_value("x: humerus elevation [°]").count() > 0,
        "the plots' axis choice is shown"
    );
    // The timeline's cursor is where it was (the torque plot keeps time).
    assert!((h.state().playback.time_s - 3.5).abs() < 0.05);
    h.snapshot("app_plots_against_elevation");
    h.state_mut().settings.plot_x = PlotAxis::Time;
    h.run_steps(2);
    assert_eq!(h.query_all_by_value("x: humerus elevation [°]").count(), 0);
    assert!(h.query_all_by_value("x: time [s]").count() > 0);
}

/// At a projector's 1024 × 768 the plots' column is not cut: posture mode's table, its
/// capacity column and the contact line are inside the window, and the trial's plots scroll
/// (their bar shown) rather than hide the stability plot.
#[test]
fn the_page_at_1024_by_768() {
    let mut h = harness_with([1024.0, 768.0], 0.25);
    h.snapshot("app_1024_trial");
    switch_mode(&mut h, "posture");
    for label in ["% of capacity", "GH on the glenoid"] {
        let mut found = 0;
        for n in h.query_all_by_label_contains(label) {
            let r = n.rect();
            assert!(r.right() <= 1024.0, "{label} cut at {r:?}");
            found += 1;
        }
        assert!(found > 0, "{label} is shown");
    }
    assert_eq!(h.query_all_by_label_contains("-0 N").count(), 0);
    h.snapshot("app_1024_posture");
}

/// The shoulder moment's axes carry their anatomical names, and the signs are the motions'
/// (docs/model.md D70): an arm held forward needs flexion (+x), held out to the side
/// abduction (−y).
#[test]
fn torques_are_named_anatomically_with_the_right_signs() {
    use shoulderlab::scenario::PostureAngles;
    let mut h = harness();
    assert!(
        h.query_all_by_label_contains("x: flexion + / extension −")
            .count()
            > 0
    );
    for (plane, want_axis, sign) in [(90.0, 0, 1.0), (0.0, 1, -1.0)] {
        let s = Scenario {
            mode: Mode::Posture,
            posture: PostureAngles {
                plane_deg: plane,
                elevation_deg: 90.0,
                rotation_deg: 0.0,
                elbow_deg: 0.0,
                ..DEFAULT_POSTURE
            },
            ..Scenario::default()
        };
        h.state_mut().set_scenario(s);
        assert!(h.state_mut().wait_for_solve(SOLVE));
        h.run_steps(2);
        let e = &h.state().current.as_ref().expect("solved").evaluation;
        let m = e.dynamics.static_loads[0].shoulder.moment_lab;
        assert!(
            m[want_axis] * sign > 0.5 * m.norm(),
            "plane {plane}: moment {m:?}"
        );
    }
}
