//! The external hand force beyond the inverse dynamics (the specification's Decision of
//! 2026-12-18; docs/model.md §3.4, D54): it reaches the equilibrium rows, a static posture is solved with
//! it, the scenario carries it through the settings file and the share link, and the command
//! line takes `--hand-force FX,FY,FZ` and refuses bad values by the flag's name. (The
//! r × F checks of the inverse dynamics are in `tests/dynamics.rs`.)

use std::process::Command;

use shoulderlab::dynamics::HandForce;
use shoulderlab::equilibrium::{Axis, Equation, Row};
use shoulderlab::model::geometry::Posture;
use shoulderlab::model::subject::Subject;
use shoulderlab::pipeline::{Load, MotionSource, Pipeline, Trial};
use shoulderlab::scenario::link::{apply_fragment, scenario_to_fragment};
use shoulderlab::scenario::Scenario;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

/// Arm forward-flexed 60°, elbow bent 60°: a posture the unloaded model solves.
fn posture() -> Posture {
    Posture::from_degrees(90.0, 60.0, 0.0, 60.0, 0.0, 0.0).expect("in range")
}

fn hold(hand_force: HandForce, load: Load) -> Pipeline {
    let mut t = Trial::static_posture(Subject::male_mean(), posture(), load);
    t.hand_force = hand_force;
    Pipeline::new(t).expect("pipeline")
}

#[test]
fn the_hand_force_enters_the_equilibrium_rows_as_minus_f_and_minus_r_cross_f() {
    let f = HandForce::new(0.0, -20.0, 0.0);
    let mut with = hold(f, Load::Kg(1.0));
    let mut without = hold(HandForce::ZERO, Load::Kg(1.0));
    let a = with.system(0).expect("system").expect("frame 1");
    let b = without.system(0).expect("system").expect("frame 1");
    let m = with.motion().expect("motion");
    let r = m.landmarks["grip"][0] - m.landmarks["HHC"][0];
    let (dm, df) = (-r.cross(&f.vector()), -f.vector());
    for axis in Axis::ALL {
        let k = axis.index();
        let torque = Row::Component(Equation::ArmTorque, axis).index();
        let force = Row::Component(Equation::ArmForce, axis).index();
        assert!((a.b[torque] - b.b[torque] - dm[k]).abs() < 1e-9, "{axis:?}");
        assert!((a.b[force] - b.b[force] - df[k]).abs() < 1e-9, "{axis:?}");
    }
    // The geometric part is the same: only the right-hand side moved.
    assert_eq!(a.a, b.a);
    assert!(
        dm.norm() > 5.0,
        "a forward push at the hand loads the shoulder: {dm:?}"
    );
}

#[test]
fn a_static_posture_is_solved_and_its_frames_are_one_posture() {
    let f = HandForce::new(0.0, 0.0, -10.0);
    let mut p = hold(f, Load::Kg(0.0));
    assert!(matches!(p.trial().source, MotionSource::Posture(_)));
    assert!(
        !p.trial().dynamic,
        "a static posture is solved against the static loads"
    );
    let eval = p.evaluate().expect("evaluates");
    assert_eq!(
        eval.frames.len(),
        shoulderlab::pipeline::STATIC_POSTURE_FRAMES
    );
    assert!(eval.postures.iter().all(|q| *q == posture()));
    let first = &eval.frames[0];
    assert!(first.status.is_solved(), "{:?}", first.status);
    for (i, fr) in eval.frames.iter().enumerate() {
        assert!(fr.status.is_solved());
        for (x, y) in fr.x.iter().zip(&first.x) {
            assert!((x - y).abs() < 1e-3, "frame {i}: {x} vs {y} N");
        }
    }
    // 10 N pressing down acts as 10/g kg held: the same forces, to solver tolerance.
    let mut load = hold(HandForce::ZERO, Load::Kg(10.0 / 9.81));
    let l = load.evaluate().expect("evaluates");
    for (x, y) in l.frames[0].x.iter().zip(&first.x).take(38) {
        assert!((x - y).abs() < 1e-3, "{x} vs {y} N");
    }
    // Caching: a new hand force re-runs dynamics and the solve, not the geometry.
    p.set_hand_force(HandForce::new(5.0, 0.0, -10.0));
    assert_eq!(p.cached(), (true, false, false));
    let moved = p.evaluate().expect("evaluates");
    assert_ne!(moved.frames[0].x, first.x);
}

#[test]
fn the_scenario_carries_the_hand_force_in_the_settings_file_and_the_link() {
    let s = Scenario {
        hand_force: HandForce::new(-12.5, 20.0, 0.25),
        theta: 0.7,
        ..Scenario::default()
    };
    let json = serde_json::to_string(&s).expect("serialises");
    assert!(json.contains("\"hand_force\":[-12.5,20.0,0.25]"), "{json}");
    assert_eq!(serde_json::from_str::<Scenario>(&json).expect("reads"), s);
    let link = scenario_to_fragment(&s);
    assert!(link.contains("&hf=-12.5,20,0.25&"), "{link}");
    assert_eq!(apply_fragment(&Scenario::default(), &link), Ok(s.clone()));
    assert_eq!(s.trial().expect("valid").hand_force, s.hand_force);
    let args = s.command_args().1.join(" ");
    assert!(args.contains("--hand-force=-12.5,20,0.25"), "{args}");
    // The default has none, and says nothing of it.
    assert!(!scenario_to_fragment(&Scenario::default()).contains("hf="));
}

fn pose(args: &[&str]) -> (std::process::Output, serde_json::Value) {
    let out = bin()
        .args([
            "pose",
            "--plane",
            "90",
            "--arm-elevation",
            "60",
            "--elbow",
            "60",
            "--json",
        ])
        .args(args)
        .output()
        .expect("runs");
    let v = serde_json::from_slice(&out.stdout).unwrap_or(serde_json::Value::Null);
    (out, v)
}

#[test]
fn pose_json_gives_the_muscle_and_joint_contact_forces() {
    let (out, v) = pose(&["--load", "1kg", "--hand-force", "0,-20,0"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let h = &v["static_hold"];
    assert_eq!(h["status"], "solved");
    assert_eq!(h["hand_force_n"], serde_json::json!([0.0, -20.0, 0.0]));
    assert_eq!(h["load_kg"], 1.0);
    let elements = h["elements"].as_array().expect("elements");
    assert_eq!(elements.len(), 38);
    let total: f64 = elements.iter().filter_map(|e| e["force_n"].as_f64()).sum();
    assert!(total > 50.0, "the muscles hold the arm: {total} N");
    for e in elements {
        let (f, n, fmax) = (
            e["force_n"].as_f64(),
            e["nmfp"].as_f64(),
            e["fmax_n"].as_f64(),
        );
        let (f, n, fmax) = (f.expect("force"), n.expect("nMFP"), fmax.expect("F_max"));
        assert!(f >= -1e-6 && n <= 1.0 + 1e-6, "{e}");
        if fmax > 0.0 {
            assert!((f / fmax - n).abs() < 1e-9, "{e}");
        }
    }
    let c = &h["contacts"];
    for key in ["gh_n", "ac_n", "sc_n", "gh_on_glenoid_n"] {
        assert_eq!(c[key].as_array().map(|a| a.len()), Some(3), "{key}: {c}");
    }
    assert!(c["gh_resultant_n"].as_f64().expect("|G|") > 50.0);
    assert!(c["scapulothoracic_superior_n"].as_f64().is_some());
    // A pull the other way changes the forces.
    let (_, w) = pose(&["--load", "1kg", "--hand-force=0,20,0"]);
    assert_ne!(w["static_hold"]["contacts"]["gh_n"], c["gh_n"]);
    // The text report has the forces too.
    let text = bin()
        .args([
            "pose",
            "--plane",
            "90",
            "--arm-elevation",
            "60",
            "--elbow",
            "60",
        ])
        .args(["--hand-force", "0,-20,0"])
        .output()
        .expect("runs");
    let text = String::from_utf8_lossy(&text.stdout);
    assert!(
        text.contains("static hold") && text.contains("GH"),
        "{text}"
    );
}

#[test]
fn bad_hand_forces_are_refused_by_the_flags_name() {
    for bad in ["1,2", "a,b,c", "nan,0,0", "1,2,3,4"] {
        let out = bin()
            .args(["pose", "--hand-force", bad])
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "{bad}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--hand-force") && err.contains(bad),
            "{bad}: {err}"
        );
        assert!(out.stdout.is_empty());
    }
    for cmd in [
        vec!["pose"],
        vec![
            "run",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "85",
        ],
        vec!["torques", "no-such-file.trc"],
        vec!["study", "--out", "-"],
    ] {
        let out = bin()
            .args(&cmd)
            .args(["--hand-force", "1e9,0,0"])
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "{cmd:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--hand-force")
                && err.contains("500 N")
                && err.contains("--allow-implausible"),
            "{cmd:?}: {err}"
        );
        assert!(out.stdout.is_empty(), "{cmd:?}");
    }
}

#[test]
fn an_unsolved_posture_is_reported_as_not_solved_with_exit_status_1() {
    let (out, v) = pose(&["--hand-force", "0,0,-1e9", "--allow-implausible"]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let h = &v["static_hold"];
    assert_eq!(h["status"], "not solved");
    assert!(
        h["unsolved"]["message"]
            .as_str()
            .is_some_and(|m| m.contains("--hand-force")),
        "{h}"
    );
    assert!(h["elements"][0]["force_n"].is_null() && h["contacts"]["gh_n"].is_null());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("NaN"), "{text}");
}

#[test]
fn run_summary_json_carries_the_hand_force() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-hand-force-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = bin()
        .args([
            "run",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "85",
        ])
        .args(["--load", "1kg", "--hand-force=0,-10,0", "--out"])
        .arg(&dir)
        .output()
        .expect("runs");
    assert!(
        out.status.code().is_some_and(|c| c <= 1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = std::fs::read_to_string(dir.join("summary.json")).expect("written");
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    assert_eq!(
        v["scenario"]["hand_force_n"],
        serde_json::json!([0.0, -10.0, 0.0])
    );
    assert!(
        v["command"]
            .as_str()
            .is_some_and(|c| c.contains("--hand-force 0,-10,0")),
        "{v}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
