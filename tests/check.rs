//! `shoulderlab check` as a user runs it: the shipped cases of `examples/regression/` pass, a
//! moved number or image fails with its actual results and a diff image, the JUnit report
//! counts what happened, `--update` refuses to replace expectations without `--force`, and a
//! case that cannot be checked is an error.
//!
//! The expected numbers of `examples/regression/` follow the model: after a deliberate change
//! of the model, `shoulderlab check examples/regression --update --force` regenerates them
//! (docs/regression.md).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/regression")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shoulderlab-check-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp");
    d
}

/// The shipped cases copied into `dir` (the tests change their copies, never the originals).
fn copy_examples(dir: &Path) {
    for e in std::fs::read_dir(examples()).expect("examples/regression") {
        let p = e.expect("entry").path();
        if p.is_file() {
            std::fs::copy(&p, dir.join(p.file_name().expect("name"))).expect("copy");
        } else if p.is_dir() && p.file_name().is_some_and(|n| n != "actual") {
            let sub = dir.join(p.file_name().expect("name"));
            std::fs::create_dir_all(&sub).expect("dir");
            for f in std::fs::read_dir(&p).expect("sub") {
                let f = f.expect("entry").path();
                std::fs::copy(&f, sub.join(f.file_name().expect("name"))).expect("copy");
            }
        }
    }
}

/// Without the renderer (built without `gui`), the numbers only.
fn image_args() -> &'static [&'static str] {
    if cfg!(feature = "gui") {
        &[]
    } else {
        &["--no-images"]
    }
}

fn check(dir: &Path, extra: &[&str]) -> Output {
    bin()
        .arg("check")
        .arg(dir)
        .args(image_args())
        .args(extra)
        .output()
        .expect("runs")
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn the_shipped_cases_pass() {
    let out = tmpdir("shipped");
    let junit = out.join("report.xml");
    let o = bin()
        .arg("check")
        .arg(examples())
        .args(image_args())
        .arg("--out")
        .arg(out.join("actual"))
        .arg("--junit")
        .arg(&junit)
        .output()
        .expect("runs");
    let t = text(&o);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{t}\nafter a deliberate model change: shoulderlab check examples/regression --update --force"
    );
    let pass = t.lines().filter(|l| l.starts_with("PASS ")).count();
    assert!(pass >= 4, "at least four cases: {t}");
    for case in ["reach", "motion", "posture", "envelope"] {
        assert!(
            t.lines()
                .any(|l| l.starts_with("PASS ") && l.contains(case)),
            "a {case} case: {t}"
        );
    }
    let xml = std::fs::read_to_string(&junit).expect("junit written");
    assert!(
        xml.contains(&format!("tests=\"{pass}\" failures=\"0\" errors=\"0\"")),
        "{xml}"
    );
    assert!(
        !out.join("actual").exists(),
        "nothing written for passing cases"
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_moved_number_fails_with_its_actual_results() {
    let dir = tmpdir("moved");
    copy_examples(&dir);
    // Move one expected value of the posture case by far more than its tolerance.
    let file = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .find(|p| {
            p.to_string_lossy().contains("posture")
                && p.to_string_lossy().ends_with(".expected.json")
        })
        .expect("a posture case");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).expect("read")).expect("json");
    let old = v["values"]["torque.static.max_nm"]["value"]
        .as_f64()
        .expect("a static torque");
    v["values"]["torque.static.max_nm"]["value"] = serde_json::json!(old + 1.0);
    std::fs::write(&file, serde_json::to_string_pretty(&v).expect("json")).expect("write");
    let junit = dir.join("report.xml");
    let o = check(&dir, &["--junit", junit.to_str().expect("utf-8")]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    let fail: Vec<&str> = t.lines().filter(|l| l.starts_with("FAIL ")).collect();
    assert_eq!(fail.len(), 1, "{t}");
    assert!(fail[0].contains("posture"), "{t}");
    assert!(
        t.contains("torque.static.max_nm:") && t.contains("off by -1.000e0"),
        "the value, the expected one and the difference: {t}"
    );
    let stem = file
        .file_name()
        .expect("name")
        .to_string_lossy()
        .replace(".expected.json", "");
    let actual = dir.join("actual").join(format!("{stem}.actual.json"));
    let a: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&actual).expect("actual written"))
            .expect("json");
    assert!(
        (a["values"]["torque.static.max_nm"]["value"]
            .as_f64()
            .expect("value")
            - old)
            .abs()
            < 1e-9
    );
    let xml = std::fs::read_to_string(&junit).expect("junit");
    assert!(xml.contains("failures=\"1\" errors=\"0\""), "{xml}");
    assert!(xml.contains("<failure"), "{xml}");

    // --update refuses to replace it without --force; with --force the case passes again.
    let o = check(&dir, &["--update"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(text(&o).contains("--force"), "{}", text(&o));
    let o = check(&dir, &["--update", "--force"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(text(&o).contains("UPDATED "), "{}", text(&o));
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        !actual.exists(),
        "the passing case's old actual results are removed"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[cfg(feature = "gui")]
#[test]
fn a_changed_image_fails_with_the_actual_image_and_a_diff() {
    use shoulderlab::scene::image::RgbaImage;
    let dir = tmpdir("image");
    copy_examples(&dir);
    let png = std::fs::read_dir(&dir)
        .expect("dir")
        .map(|e| e.expect("entry").path())
        .find(|p| p.extension().is_some_and(|x| x == "png"))
        .expect("an expected image");
    let mut img = RgbaImage::read_png(&png).expect("png");
    // Paint a block the size of a muscle element: far more than 3 pixels.
    for y in 10..30 {
        for x in 10..30 {
            img.blend(x, y, [255, 0, 255, 255]);
        }
    }
    img.write_png(&png).expect("write");
    let o = check(&dir, &[]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(1), "{t}");
    assert!(t.contains("pixels differ by more than 24"), "{t}");
    let name = png
        .file_name()
        .expect("name")
        .to_string_lossy()
        .into_owned();
    let stem = name.trim_end_matches(".png");
    assert!(dir
        .join("actual")
        .join(format!("{stem}.actual.png"))
        .is_file());
    let diff = RgbaImage::read_png(&dir.join("actual").join(format!("{stem}.diff.png")))
        .expect("diff written");
    assert_eq!(diff.get(20, 20), [255, 0, 0, 255], "red where it differs");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_case_that_cannot_be_checked_is_an_error_and_the_others_still_run() {
    let dir = tmpdir("broken");
    copy_examples(&dir);
    std::fs::write(dir.join("new.toml"), "theta = 0.5\n").expect("write");
    std::fs::write(dir.join("broken.toml"), "theta = \"high\"\n").expect("write");
    let junit = dir.join("report.xml");
    let o = check(&dir, &["--junit", junit.to_str().expect("utf-8")]);
    let t = text(&o);
    assert_eq!(o.status.code(), Some(2), "{t}");
    assert!(
        t.lines()
            .any(|l| l.starts_with("ERROR   new:") && l.contains("--update")),
        "{t}"
    );
    assert!(
        t.lines()
            .any(|l| l.starts_with("ERROR   broken:") && l.contains("broken.toml")),
        "{t}"
    );
    assert!(
        t.lines().filter(|l| l.starts_with("PASS ")).count() >= 4,
        "{t}"
    );
    let xml = std::fs::read_to_string(&junit).expect("junit");
    assert!(xml.contains("errors=\"2\""), "{xml}");
    // --update writes the new case (and only refuses the broken one).
    let o = check(&dir, &["--update"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(dir.join("new.expected.json").is_file());
    let e: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("new.expected.json")).expect("read"),
    )
    .expect("json");
    assert_eq!(e["schema"], 1);
    assert_eq!(
        e["values"].as_object().map(|v| v.len()),
        Some(6 + 2 + 38 + 2),
        "the default set"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_folder_without_cases_and_force_without_update_are_refused() {
    let dir = tmpdir("empty");
    let o = check(&dir, &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("no case found"), "{}", text(&o));
    let o = check(&examples(), &["--force"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("goes with --update"), "{}", text(&o));
    let o = check(&dir.join("missing"), &[]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("not a folder of cases"), "{}", text(&o));
    let _ = std::fs::remove_dir_all(&dir);
}
