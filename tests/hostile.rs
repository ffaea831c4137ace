//! Hostile but realistic use of the command line (issue 16): outputs that must not lose data,
//! failures that must not be printed as results, closed pipes, and files shaped as labs and
//! OpenSim write them. Every test here failed on the code before issue 16.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shoulderlab-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp");
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// A synthesized forward reach as a TRC file in `dir`.
fn reach_trc(dir: &Path) -> PathBuf {
    let trc = dir.join("ok.trc");
    if trc.exists() {
        return trc;
    }
    let out = bin()
        .args([
            "reach",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "85",
            "--out",
        ])
        .arg(&trc)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    trc
}

/// Whether a table or document has a NaN or inf written as a number.
/// The markers of a TRC written by `reach` as the CSV motion layout (`time, NAME_x, NAME_y,
/// NAME_z, …`), declared in `units` (the TRC's values are metres).
fn trc_as_csv(trc: &Path, units: &str) -> String {
    let text = std::fs::read_to_string(trc).expect("trc");
    let lines: Vec<&str> = text.lines().collect();
    let names: Vec<&str> = lines[3]
        .split('\t')
        .skip(2)
        .filter(|n| !n.is_empty())
        .collect();
    let mut csv = format!("# units={units}\ntime");
    for n in &names {
        csv.push_str(&format!(",{n}_x,{n}_y,{n}_z"));
    }
    csv.push('\n');
    for l in lines.iter().skip(5).filter(|l| !l.trim().is_empty()) {
        let cells: Vec<&str> = l.split('\t').skip(1).collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    csv
}

fn has_non_finite(text: &str) -> bool {
    text.split([',', '\t', '\n', ' ', ':'])
        .map(|c| c.trim().trim_matches('"').to_ascii_lowercase())
        .any(|c| {
            matches!(
                c.as_str(),
                "nan" | "inf" | "-inf" | "infinity" | "-infinity"
            )
        })
}

fn mkfifo(path: &Path) {
    let st = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(st.success());
}

fn is_fifo(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    std::fs::symlink_metadata(path)
        .map(|m| m.file_type().is_fifo())
        .unwrap_or(false)
}

// ---- item 1: the output layer -------------------------------------------------------------

#[test]
fn run_out_never_writes_over_its_input_inside_the_folder() {
    let dir = tmpdir("input-in-out");
    let trc = reach_trc(&dir);
    let input = dir.join("in");
    std::fs::create_dir_all(&input).expect("dir");
    let motion = input.join("frames.csv");
    std::fs::copy(&trc, input.join("frames.trc")).expect("copy");
    // A motion file called frames.csv in the output folder (CSV layout, metres).
    let csv = trc_as_csv(&trc, "m");
    std::fs::write(&motion, &csv).expect("write");
    let out = bin()
        .current_dir(&dir)
        .args(["run", "in/frames.csv", "--out", "in", "--force"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("is an input"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&motion).expect("read"), csv);
    assert!(
        !input.join("summary.json").exists(),
        "nothing of the set written"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn torques_csv_refuses_a_symlink_even_with_force() {
    let dir = tmpdir("symlink");
    let trc = reach_trc(&dir);
    let real = dir.join("real.csv");
    std::fs::write(&real, "keep me").expect("write");
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&real, &link).expect("symlink");
    let out = bin()
        .arg("torques")
        .arg(&trc)
        .arg("--csv")
        .arg(&link)
        .arg("--force")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("symbolic link"), "{}", stderr(&out));
    assert!(std::fs::symlink_metadata(&link)
        .expect("link")
        .file_type()
        .is_symlink());
    assert_eq!(std::fs::read_to_string(&real).expect("real"), "keep me");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn torques_csv_refuses_a_fifo_even_with_force() {
    let dir = tmpdir("fifo-torques");
    let trc = reach_trc(&dir);
    let fifo = dir.join("device.csv");
    mkfifo(&fifo);
    let out = bin()
        .arg("torques")
        .arg(&trc)
        .arg("--csv")
        .arg(&fifo)
        .arg("--force")
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("FIFO"), "{}", stderr(&out));
    assert!(is_fifo(&fifo), "the FIFO is still a FIFO");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_out_with_a_fifo_in_the_set_writes_nothing_and_keeps_the_old_set() {
    let dir = tmpdir("fifo-set");
    let out_dir = dir.join("out");
    std::fs::create_dir_all(&out_dir).expect("dir");
    std::fs::write(out_dir.join("frames.csv"), "old frames").expect("write");
    mkfifo(&out_dir.join("summary.csv"));
    let out = bin()
        .args([
            "run",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "85",
            "--force",
            "--out",
        ])
        .arg(&out_dir)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("FIFO"), "{}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(out_dir.join("frames.csv")).expect("read"),
        "old frames"
    );
    assert!(is_fifo(&out_dir.join("summary.csv")));
    assert!(!out_dir.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn run_out_needs_force_over_an_earlier_set() {
    let dir = tmpdir("force-set");
    let out_dir = dir.join("out");
    let args = [
        "run",
        "--azimuth",
        "0",
        "--elevation",
        "35",
        "--distance",
        "85",
        "--out",
    ];
    let first = bin().args(args).arg(&out_dir).output().expect("runs");
    assert!(first.status.success(), "{}", stderr(&first));
    let before = std::fs::read(out_dir.join("frames.csv")).expect("frames");
    let again = bin()
        .args(args)
        .arg(&out_dir)
        .args(["--load", "10%"])
        .output()
        .expect("runs");
    assert_eq!(again.status.code(), Some(2));
    assert!(stderr(&again).contains("--force"), "{}", stderr(&again));
    assert_eq!(
        std::fs::read(out_dir.join("frames.csv")).expect("frames"),
        before
    );
    let forced = bin()
        .args(args)
        .arg(&out_dir)
        .args(["--load", "10%", "--force"])
        .output()
        .expect("runs");
    assert!(forced.status.success(), "{}", stderr(&forced));
    assert_ne!(
        std::fs::read(out_dir.join("frames.csv")).expect("frames"),
        before
    );
    let leftovers: Vec<_> = std::fs::read_dir(&out_dir)
        .expect("dir")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect();
    assert!(leftovers.is_empty(), "temporaries left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn dump_system_is_validated_before_anything_is_written() {
    let dir = tmpdir("dump");
    let reach = [
        "run",
        "--azimuth",
        "0",
        "--elevation",
        "35",
        "--distance",
        "85",
    ];
    // Without --out it was silently ignored.
    let out = bin()
        .args(reach)
        .args(["--dump-system", "3"])
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--out"), "{}", stderr(&out));
    // Frame 0 and a frame past the end: refused, the folder untouched.
    let out_dir = dir.join("out");
    for k in ["0", "9999"] {
        let out = bin()
            .args(reach)
            .args(["--dump-system", k, "--out"])
            .arg(&out_dir)
            .output()
            .expect("runs");
        assert_eq!(out.status.code(), Some(2), "{k}: {}", stderr(&out));
        assert!(
            !out_dir.join("frames.csv").exists(),
            "--dump-system {k}: nothing written"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn pose_svg_needs_force_and_dash_is_standard_output() {
    let dir = tmpdir("pose-svg");
    let svg = dir.join("pose.svg");
    std::fs::write(&svg, "old drawing").expect("write");
    let out = bin()
        .args(["pose", "--svg"])
        .arg(&svg)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--force"), "{}", stderr(&out));
    assert_eq!(std::fs::read_to_string(&svg).expect("svg"), "old drawing");
    let out = bin()
        .args(["pose", "--force", "--svg"])
        .arg(&svg)
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(std::fs::read_to_string(&svg)
        .expect("svg")
        .starts_with("<svg"));
    let out = bin()
        .current_dir(&dir)
        .args(["pose", "--svg", "-"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).starts_with("<svg"), "{}", stdout(&out));
    assert!(
        !dir.join("-").exists(),
        "`-` is standard output, not a file"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn torques_csv_dash_writes_the_table_to_standard_output() {
    let dir = tmpdir("dash");
    let trc = reach_trc(&dir);
    let out = bin()
        .current_dir(&dir)
        .arg("torques")
        .arg(&trc)
        .args(["--csv", "-"])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.starts_with("time_s,"), "{text}");
    assert_eq!(text.lines().count(), 176);
    assert!(
        stderr(&out).contains("mean / τS"),
        "the summary goes to stderr"
    );
    assert!(!dir.join("-").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- item 2: a failure is never a value ---------------------------------------------------

#[test]
fn unsolved_frames_are_explained_and_never_written_as_nan() {
    let dir = tmpdir("unsolved");
    let trc = reach_trc(&dir);
    let out_dir = dir.join("out");
    let out = bin()
        .arg("run")
        .arg(&trc)
        .args(["--load", "1000%", "--allow-implausible", "--out"])
        .arg(&out_dir)
        .output()
        .expect("runs");
    let text = stdout(&out);
    assert_eq!(
        out.status.code(),
        Some(1),
        "finished with unsolved frames: {text}{}",
        stderr(&out)
    );
    assert!(!text.contains("NaN"), "{text}");
    assert!(text.contains("175 of 175 frames not solved"), "{text}");
    assert!(
        text.contains("1000 % of strength") && text.contains("--load"),
        "{text}"
    );
    for f in ["frames.csv", "summary.csv", "summary.json", "forces.sto"] {
        let body = std::fs::read_to_string(out_dir.join(f)).expect(f);
        assert!(!has_non_finite(&body), "{f} holds NaN or inf");
    }
    let summary = std::fs::read_to_string(out_dir.join("summary.csv")).expect("summary");
    // The first element's row: no peak and no hold value (empty cells), and the status says why.
    let header: Vec<&str> = summary.lines().next().expect("header").split(',').collect();
    let row: Vec<&str> = summary.lines().nth(1).expect("row").split(',').collect();
    let cell = |name: &str| row[header.iter().position(|h| *h == name).expect(name)];
    assert_eq!(
        (cell("peak_nmfp"), cell("hold_nmfp"), cell("status")),
        ("", "", "no frame solved"),
        "{summary}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).expect("json"))
            .expect("json");
    assert!(json["elements"][0]["hold_nmfp"].is_null());
    assert_eq!(json["elements"][0]["status"], "no frame solved");
    assert_eq!(json["unsolved"]["frames"], 175);
    assert!(
        json["summary"].get("static").is_some(),
        "key `static`, not `static_`"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_huge_load_is_printed_short_and_never_as_inf() {
    let dir = tmpdir("huge-load");
    let trc = reach_trc(&dir);
    let out = bin()
        .arg("torques")
        .arg(&trc)
        .args(["--load=1e308kg", "--allow-implausible", "--csv"])
        .arg(dir.join("t.csv"))
        .output()
        .expect("runs");
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(text.contains("100e306 kg"), "{text}");
    assert!(!text.contains("inf") && !text.contains("NaN"), "{text}");
    let csv = std::fs::read_to_string(dir.join("t.csv")).expect("csv");
    assert!(!has_non_finite(&csv), "{csv}");
    assert!(csv.lines().nth(1).expect("row").ends_with("not finite"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn effort_outside_the_borg_scale_is_not_reported_as_a_rating() {
    let out = bin()
        .args([
            "run",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "30",
            "--load",
            "0kg",
        ])
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let line = text
        .lines()
        .find(|l| l.contains("Borg CR-10"))
        .expect("effort line");
    assert!(!line.contains("-0.") && !line.contains(" -"), "{line}");
    assert!(line.contains("outside the scale"), "{line}");
    assert!(stderr(&out).contains("outside the Borg CR-10 scale"));
}

// ---- item 6: broken pipes -----------------------------------------------------------------

#[test]
fn a_closed_pipe_ends_quietly_after_the_files_are_written() {
    let dir = tmpdir("pipe");
    let trc = reach_trc(&dir);
    let csv = dir.join("loads.csv");
    let mut child = bin()
        .arg("torques")
        .arg(&trc)
        .arg("--csv")
        .arg(&csv)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    // The reader goes away before the first line (`| head -0`).
    drop(child.stdout.take());
    let out = child.wait_with_output().expect("wait");
    assert_eq!(out.status.code(), Some(141), "{}", stderr(&out));
    assert!(stderr(&out).is_empty(), "quiet: {}", stderr(&out));
    assert_eq!(
        std::fs::read_to_string(&csv)
            .expect("csv written")
            .lines()
            .count(),
        176
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// An EMG file of one trial (`t01`, subject s01) at `azimuth`, with `value` % MVC.
fn emg_file(dir: &Path, azimuth: f64, value: &str) -> PathBuf {
    let mut text =
        String::from("trial,subject,azimuth_deg,time_s,20_middle_deltoid\nrest,,,,1.0\n");
    for k in 0..175 {
        text.push_str(&format!("t01,s01,{azimuth},{},{value}\n", k as f64 * 0.04));
    }
    let p = dir.join(format!("emg_{azimuth}_{}.csv", value.replace('-', "m")));
    std::fs::write(&p, text).expect("write");
    p
}

fn trials_file(dir: &Path, load: &str) -> PathBuf {
    let p = dir.join(format!("trials_{}.csv", load.replace('%', "pct")));
    std::fs::write(
        &p,
        format!("trial,subject,azimuth,elevation,distance,load\nt01,male-mean,0,35,85,{load}\n"),
    )
    .expect("write");
    p
}

#[test]
fn evaluate_refuses_emg_of_another_azimuth_and_implausible_emg() {
    let dir = tmpdir("evaluate");
    let trials = trials_file(&dir, "25%");
    let run = |emg: &Path, trials: &Path| {
        bin()
            .arg("evaluate")
            .arg("--emg")
            .arg(emg)
            .arg("--trials")
            .arg(trials)
            .output()
            .expect("runs")
    };
    let out = run(&emg_file(&dir, 45.0, "20"), &trials);
    assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
    assert!(stderr(&out).contains("azimuth 45°"), "{}", stderr(&out));
    for bad in ["-50", "1e308"] {
        let out = run(&emg_file(&dir, 0.0, bad), &trials);
        assert_eq!(out.status.code(), Some(2), "{bad}: {}", stdout(&out));
        assert!(stderr(&out).contains("% MVC"), "{}", stderr(&out));
    }
    let ok = run(&emg_file(&dir, 0.0, "20"), &trials);
    assert!(ok.status.success(), "{}", stderr(&ok));
    // A trial whose every frame fails is left out with a warning, not compared.
    let heavy = trials_file(&dir, "1000%");
    let out = bin()
        .arg("evaluate")
        .arg("--emg")
        .arg(emg_file(&dir, 0.0, "20"))
        .arg("--trials")
        .arg(&heavy)
        .arg("--allow-implausible")
        .output()
        .expect("runs");
    assert_ne!(out.status.code(), Some(0), "{}", stdout(&out));
    assert!(stderr(&out).contains("left out"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fit_effort_refuses_constant_and_implausible_ratings() {
    let dir = tmpdir("ratings");
    let write = |name: &str, rows: &[(f64, f64)]| {
        let mut t = String::from("subject,trial,effort,tau_n,stature_m\n");
        for (k, (e, s)) in rows.iter().enumerate() {
            t.push_str(&format!("s01,t{k},{e},{},{s}\n", 0.1 + 0.05 * k as f64));
        }
        let p = dir.join(name);
        std::fs::write(&p, t).expect("write");
        p
    };
    let fit = |p: &Path| bin().arg("fit-effort").arg(p).output().expect("runs");
    let constant = fit(&write("constant.csv", &[(3.0, 1.75); 6]));
    assert_eq!(constant.status.code(), Some(2), "{}", stdout(&constant));
    assert!(
        stderr(&constant).contains("differ"),
        "{}",
        stderr(&constant)
    );
    let rows = [
        (-3.0, 1.75),
        (2.0, 1.75),
        (4.0, 1.75),
        (25.0, 1.75),
        (5.0, 1.75),
        (6.0, 1.75),
    ];
    let out = fit(&write("borg.csv", &rows));
    assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
    assert!(
        stderr(&out).contains("Borg CR-10 scale"),
        "{}",
        stderr(&out)
    );
    let rows = [
        (1.0, -1.75),
        (2.0, 1.75),
        (4.0, 1.75),
        (3.0, 1.75),
        (5.0, 1.75),
        (6.0, 1.75),
    ];
    let out = fit(&write("stature.csv", &rows));
    assert_eq!(out.status.code(), Some(2), "{}", stdout(&out));
    assert!(stderr(&out).contains("stature_m -1.75"), "{}", stderr(&out));
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- item 5: readers for real files -------------------------------------------------------

/// `ok.trc` rewritten: header values separated by double tabs, NumFrames as `175.0`, and an
/// extra marker `LFHD` (not in the landmark map) missing in its first three frames.
fn lab_trc(dir: &Path) -> PathBuf {
    let trc = reach_trc(dir);
    let text = std::fs::read_to_string(&trc).expect("trc");
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        match i {
            2 => {
                let v: Vec<&str> = line.split('\t').collect();
                let m: usize = v[3].parse().expect("markers");
                let mut v: Vec<String> = v.iter().map(|s| s.to_string()).collect();
                v[2] = format!("{}.0", v[2]);
                v[3] = (m + 1).to_string();
                out.push(v.join("\t\t"));
            }
            3 => out.push(format!("{}\tLFHD\t\t", line.trim_end_matches('\t'))),
            4 => {
                let n = line.matches('X').count() + 1;
                out.push(format!("{}\tX{n}\tY{n}\tZ{n}", line.trim_end_matches('\t')));
            }
            _ if i >= 5 && !line.trim().is_empty() => {
                let frame: usize = line
                    .split('\t')
                    .next()
                    .and_then(|f| f.parse().ok())
                    .unwrap_or(0);
                let extra = if frame <= 3 {
                    "\t\t\t".to_string()
                } else {
                    "\t0.1\t0.2\t1.6".to_string()
                };
                out.push(format!("{line}{extra}"));
            }
            _ => out.push(line.to_string()),
        }
    }
    let p = dir.join("lab.trc");
    std::fs::write(&p, out.join("\n") + "\n").expect("write");
    p
}

#[test]
fn a_lab_trc_with_double_tabs_a_decimal_count_and_a_gap_in_an_unused_marker_is_read() {
    let dir = tmpdir("lab-trc");
    let trc = lab_trc(&dir);
    let out = bin().arg("torques").arg(&trc).output().expect("runs");
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(
        stdout(&out).contains("175 frames at 25 Hz"),
        "{}",
        stdout(&out)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unknown_landmark_keys_are_refused_with_the_known_ones() {
    let dir = tmpdir("landmarks");
    let trc = reach_trc(&dir);
    let toml = dir.join("map.toml");
    std::fs::write(&toml, "[landmarks]\nSHOULDER = \"RSHO\"\nIJ = \"CLAV\"\n").expect("write");
    let out = bin()
        .arg("torques")
        .arg(&trc)
        .arg("--landmarks")
        .arg(&toml)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(
        err.contains("SHOULDER") && err.contains("AC") && err.contains("grip"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn messages_give_each_cause_once_and_hint_at_the_unit() {
    let out = bin()
        .args(["torques", "/nonexistent/motion.trc"])
        .output()
        .expect("runs");
    let err = stderr(&out);
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    // A file in metres declared as millimetres: the joint centres nearly coincide.
    let dir = tmpdir("units");
    let trc = reach_trc(&dir);
    let csv = trc_as_csv(&trc, "mm");
    let wrong = dir.join("wrong_unit.csv");
    std::fs::write(&wrong, csv).expect("write");
    let out = bin().arg("torques").arg(&wrong).output().expect("runs");
    assert_eq!(out.status.code(), Some(2));
    let err = stderr(&out);
    assert!(err.contains("1000×") && err.contains("units"), "{err}");
    assert!(!err.contains("e-5 m"), "engineering notation: {err}");
    let _ = std::fs::remove_dir_all(&dir);
}

// ---- item 3: plausibility limits ----------------------------------------------------------

#[test]
fn implausible_inputs_are_refused_unless_allowed() {
    let dir = tmpdir("implausible");
    let trc = reach_trc(&dir);
    let refused = |args: &[&str], what: &str| {
        let out = bin().args(args).output().expect("runs");
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", stdout(&out));
        let err = stderr(&out);
        assert!(
            err.contains(what) && err.contains("--allow-implausible"),
            "{err}"
        );
    };
    let t = trc.to_str().expect("utf-8");
    refused(&["torques", t, "--load=1e308kg"], "50 kg");
    refused(&["run", t, "--load", "500kg"], "50 kg");
    refused(&["run", t, "--load", "1000%"], "300 % of strength");
    refused(
        &[
            "run",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "1",
        ],
        "inside the body",
    );
    // A 1e9 Hz file with a matching time column.
    let text = std::fs::read_to_string(&trc).expect("trc");
    let fast: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            let mut c: Vec<String> = l.split('\t').map(str::to_string).collect();
            if i == 2 {
                c[0] = "1000000000".into();
                c[1] = "1000000000".into();
                c[5] = "1000000000".into();
            } else if i >= 5 && c.len() > 2 {
                let frame: f64 = c[0].parse().expect("frame");
                c[1] = ((frame - 1.0) * 1e-9).to_string();
            }
            c.join("\t")
        })
        .collect();
    let fast_trc = dir.join("fast.trc");
    std::fs::write(&fast_trc, fast.join("\n") + "\n").expect("write");
    refused(
        &["torques", fast_trc.to_str().expect("utf-8")],
        "sample rate",
    );
    // 1e308 in a marker the calculation does not use: not read (issue 31: markers the
    // landmark map does not use are not read beyond the header, whatever they contain).
    let lab = lab_trc(&dir);
    let text = std::fs::read_to_string(&lab).expect("lab");
    let unused = text.replacen("\t0.1\t0.2\t1.6\n", "\t1e308\t0.2\t1.6\n", 1);
    let unused_trc = dir.join("unused.trc");
    std::fs::write(&unused_trc, unused).expect("write");
    let o = bin()
        .args(["torques", unused_trc.to_str().expect("utf-8")])
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", stderr(&o));
    // In a marker it uses (the first, AC): refused, naming it.
    let huge: Vec<String> = text
        .lines()
        .map(|l| match l.strip_prefix("1\t") {
            Some(_) => {
                let mut v: Vec<&str> = l.split('\t').collect();
                v[2] = "1e308";
                v.join("\t")
            }
            None => l.to_string(),
        })
        .collect();
    let huge_trc = dir.join("huge.trc");
    std::fs::write(&huge_trc, huge.join("\n") + "\n").expect("write");
    refused(&["torques", huge_trc.to_str().expect("utf-8")], "`AC`");
    let allowed = bin()
        .args([
            "torques",
            huge_trc.to_str().expect("utf-8"),
            "--allow-implausible",
        ])
        .output()
        .expect("runs");
    assert!(allowed.status.success(), "{}", stderr(&allowed));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--cutoff` (every command that reads motion): the low-pass cut-off the earlier message asked
/// to lower is an option now; it changes the dynamic torques and not the static ones, `none`
/// uses the landmarks as given, and a cut-off the sample rate cannot carry is refused naming
/// the option.
#[test]
fn the_cutoff_is_an_option_and_a_bad_one_is_refused_naming_it() {
    let dir = tmpdir("cutoff");
    let trc = reach_trc(&dir);
    let csv = |c: &str| -> String {
        let out = dir.join(format!("t_{c}.csv"));
        let o = bin()
            .arg("torques")
            .arg(&trc)
            .args(["--cutoff", c, "--csv"])
            .arg(&out)
            .output()
            .expect("runs");
        assert!(o.status.success(), "--cutoff {c}: {}", stderr(&o));
        std::fs::read_to_string(&out).expect("csv")
    };
    let (six, three, none) = (csv("6"), csv("3"), csv("none"));
    assert_ne!(six, three, "a lower cut-off changes the dynamic torques");
    assert_ne!(six, none);
    for c in ["0", "-2", "abc", "nan"] {
        let o = bin()
            .arg("torques")
            .arg(&trc)
            .args(["--cutoff", c])
            .output()
            .expect("runs");
        assert_eq!(o.status.code(), Some(2), "--cutoff {c}");
        assert!(stderr(&o).contains("--cutoff"), "{}", stderr(&o));
    }
    // 20 Hz on a 25 Hz file: above half the sample rate; the message names the option.
    let o = bin()
        .arg("run")
        .arg(&trc)
        .args(["--cutoff", "20"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(e.contains("lower it with --cutoff"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A TRC whose DataRate contradicts a uniformly sampled Time column: the message blames the
/// header's rate (what is wrong), not the time column, and names both rates.
#[test]
fn a_data_rate_that_contradicts_the_times_is_blamed_on_the_header() {
    let dir = tmpdir("datarate");
    let trc = reach_trc(&dir);
    let text = std::fs::read_to_string(&trc).expect("trc");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[2] = lines[2].replacen("25\t25", "100\t100", 1);
    let bad = dir.join("rate100.trc");
    std::fs::write(&bad, lines.join("\n") + "\n").expect("write");
    let o = bin().arg("torques").arg(&bad).output().expect("runs");
    assert_eq!(o.status.code(), Some(2));
    let e = stderr(&o);
    assert!(
        e.contains("declared sample rate 100") && e.contains("25.000 Hz") && e.contains("DataRate"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
