//! `shoulderlab moment-arms` (issue 33): the sweep's table against `pose`'s numbers at the same
//! posture, the anatomical axes against the sternum-frame moment arm, the excursion moment arm
//! against the elbow's, and the refusals.

use std::collections::HashMap;
use std::process::Command;

use shoulderlab::analysis::moment_arms::{sweep, AnatomicalArms, AngleSweep};
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::geometry::{Model, Posture};
use shoulderlab::model::subject::Subject;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("shoulderlab-arms-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("tmp");
    d
}

/// The CSV as rows of column → cell.
fn read_csv(text: &str) -> Vec<HashMap<String, String>> {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            // Quoted cells here hold no commas (names and the subject).
            let cells: Vec<String> = l
                .split(',')
                .map(|c| c.trim_matches('"').to_string())
                .collect();
            assert_eq!(cells.len(), header.len(), "{l}");
            header.iter().cloned().zip(cells).collect()
        })
        .collect()
}

fn num(row: &HashMap<String, String>, col: &str) -> f64 {
    row[col]
        .parse()
        .unwrap_or_else(|_| panic!("{col} = {:?} is not a number", row[col]))
}

#[test]
fn the_sweep_gives_poses_numbers_at_every_posture_it_walks() {
    let dir = tmpdir("pose");
    let csv = dir.join("arms.csv");
    let _ = std::fs::remove_file(&csv);
    let out = bin()
        .args([
            "moment-arms",
            "--sweep",
            "elevation",
            "0:150:5",
            "--plane",
            "90",
            "--elements",
            "20,21,22",
            "--out",
        ])
        .arg(&csv)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).expect("written");
    assert_eq!(
        text.lines().next().expect("header"),
        shoulderlab::export::MOMENT_ARM_COLUMNS.join(",")
    );
    assert!(!text.contains("NaN") && !text.contains("inf"), "{text}");
    let rows = read_csv(&text);
    assert_eq!(rows.len(), 31 * 3);
    // The elements in the order asked, angle by angle.
    let firsts: Vec<&str> = rows[..3].iter().map(|r| r["element"].as_str()).collect();
    assert_eq!(firsts, ["20", "21", "22"]);
    for angle in [0.0, 60.0, 150.0] {
        let pose = bin()
            .args(["pose", "--json", "--plane", "90", "--arm-elevation"])
            .arg(angle.to_string())
            .output()
            .expect("runs");
        let report: serde_json::Value = serde_json::from_slice(&pose.stdout).expect("pose JSON");
        for k in [20usize, 21, 22] {
            let e = &report["elements"][k - 1];
            assert_eq!(e["number"], k);
            let row = rows
                .iter()
                .find(|r| num(r, "angle_deg") == angle && r["element"] == k.to_string())
                .expect("row");
            assert_eq!(num(row, "plane_deg"), 90.0);
            assert_eq!(num(row, "humeral_elevation_deg"), angle);
            assert_eq!(num(row, "elbow_deg"), 30.0, "the default posture's elbow");
            let close = |a: f64, b: f64, what: &str| {
                assert!(
                    (a - b).abs() < 1e-12,
                    "element {k} at {angle}°: {what} {a} (moment-arms) vs {b} (pose)"
                );
            };
            close(
                num(row, "length_m"),
                e["length_m"].as_f64().expect("m"),
                "length",
            );
            let gh: Vec<f64> = e["gh_moment_arm_m"]
                .as_array()
                .expect("crosses GH")
                .iter()
                .map(|v| v.as_f64().expect("number"))
                .collect();
            close(num(row, "gh_x_m"), gh[0], "GH x");
            close(num(row, "gh_y_m"), gh[1], "GH y");
            close(num(row, "gh_z_m"), gh[2], "GH z");
            close(num(row, "flexion_arm_m"), gh[0], "flexion (thorax +x)");
            close(num(row, "abduction_arm_m"), -gh[1], "abduction (thorax −y)");
            // The deltoid does not cross the elbow: an empty cell, not a zero.
            assert_eq!(row["elbow_flexion_arm_m"], "");
            assert!(e["elbow_moment_arm_m"].is_null());
        }
    }
    // The anterior deltoid flexes the arm raised forward (Ackland et al. 2008, sagittal-plane
    // flexion; tests/moment_arms.rs; the posterior deltoid's extension is D53's open row there).
    let at = |k: usize, a: f64, col: &str| {
        let r = rows
            .iter()
            .find(|r| num(r, "angle_deg") == a && r["element"] == k.to_string())
            .expect("row");
        num(r, col)
    };
    assert!(at(22, 60.0, "flexion_arm_m") > 0.0);
    // Without --force the table is not written over.
    let again = bin()
        .args(["moment-arms", "--sweep", "elbow", "0:10:5", "--out"])
        .arg(&csv)
        .output()
        .expect("runs");
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    assert_eq!(std::fs::read_to_string(&csv).expect("kept"), text);
}

#[test]
fn the_anatomical_axes_and_the_excursion_moment_arm() {
    let asset = ModelAsset::default_asset().expect("asset");
    let m = Model::new(asset.clone(), Subject::male_mean().scale_factor(&asset));
    // Arm hanging: the humerus' long axis from the elbow to GH is the thorax's +z, so the
    // internal-rotation arm is the sternum-frame z component.
    let hanging = Posture::from_degrees(0.0, 0.0, 0.0, 90.0, 0.0, 0.0).expect("range");
    let f = m.frame(&hanging);
    for k in 1..=38 {
        if let (Some(gh), Some(a)) = (f.gh_moment_arms[k - 1], AnatomicalArms::of_element(&f, k)) {
            assert!((a.internal_rotation_m - gh.z).abs() < 1e-12, "element {k}");
            assert_eq!((a.flexion_m, a.abduction_m), (gh.x, -gh.y));
        }
    }
    // Subscapularis rotates the arm internally, infraspinatus and teres minor externally
    // (their actions in every anatomy text; Ackland et al. 2008 measured them so).
    for k in [26, 27, 28] {
        let a = AnatomicalArms::of_element(&f, k).expect("crosses GH");
        assert!(a.internal_rotation_m > 0.0, "subscapularis {k}: {a:?}");
    }
    for k in [24, 25, 31] {
        let a = AnatomicalArms::of_element(&f, k).expect("crosses GH");
        assert!(a.internal_rotation_m < 0.0, "external rotator {k}: {a:?}");
    }
    // The elbow swept: −dL/dθ equals the elbow flexion moment arm of the elements that cross
    // the elbow alone (brachialis, brachioradialis) and of those crossing both joints too (the
    // shoulder is held).
    let held = Posture::from_degrees(90.0, 20.0, 0.0, 0.0, 0.0, 0.0).expect("range");
    let s = AngleSweep::parse("elbow", "10:140:10").expect("range");
    let r = sweep(&m, &held, &s, &[32, 33, 34, 35, 36, 37, 38]);
    assert_eq!(r.samples.len(), 14 * 7);
    for x in &r.samples {
        let elbow = x.elbow_m.expect("crosses the elbow");
        let exc = x.excursion_m.expect("finite");
        assert!(
            (exc - elbow).abs() < 5e-4,
            "element {} at {}°: excursion {exc} vs elbow arm {elbow}",
            x.element,
            x.angle_deg
        );
    }
}

#[test]
fn bad_sweeps_and_elements_are_named() {
    let run = |args: &[&str]| {
        let out = bin().arg("moment-arms").args(args).output().expect("runs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stderr).to_string(),
        )
    };
    let (code, err) = run(&["--sweep", "wrist", "0:90:5"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("`wrist`") && err.contains("elevation"),
        "{err}"
    );
    let (code, err) = run(&["--sweep", "elevation", "0:200:5"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("200") && err.contains("arm elevation"),
        "{err}"
    );
    let (code, err) = run(&["--sweep", "elevation", "0:150:0"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("FROM:TO:STEP"), "{err}");
    let (code, err) = run(&["--sweep", "elevation", "0:150:5", "--arm-elevation", "30"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("--arm-elevation") && err.contains("--sweep"),
        "{err}"
    );
    let (code, err) = run(&["--sweep", "elbow", "0:90:5", "--elements", "20,40"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--elements") && err.contains("`40`"), "{err}");
    let (code, err) = run(&["--sweep", "elbow", "0:90:5", "--plane", "400"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--plane"), "{err}");
    // To standard output: the CSV there, the message on standard error.
    let out = bin()
        .args([
            "moment-arms",
            "--sweep",
            "plane",
            "0:90:45",
            "--elements",
            "deltoid",
            "--out",
            "-",
        ])
        .output()
        .expect("runs");
    assert!(out.status.success());
    let csv = String::from_utf8_lossy(&out.stdout);
    assert_eq!(csv.lines().count(), 1 + 3 * 3, "{csv}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("3 angles × 3 elements"));
    // The printed table names the held angles.
    let out = bin()
        .args([
            "moment-arms",
            "--sweep",
            "rotation",
            "-30:30:30",
            "--elements",
            "24",
        ])
        .output()
        .expect("runs");
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{table}");
    assert!(
        table.contains("plane of elevation 90°") && table.contains("infraspinatus_i_upper"),
        "{table}"
    );
}
