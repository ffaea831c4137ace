//! `shoulderlab evaluate --contact` (issue 31): the predicted GH contact force against a measured
//! one, on small synthetic files (units, frames, offsets, bad input) and on the reference
//! OrthoLoad trial (skipped without ../shared).

use std::path::{Path, PathBuf};
#[path = "support/s8r_files.rs"]
mod s8r_files;

use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

fn tmpdir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("contact-{name}"));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("tmp");
    d
}

fn text(o: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

/// A seated subject's right arm in ShoulderLab's axes (+X right, +Y forward, +Z up) [m],
/// flexing forward from 15° to 60°, 25 Hz, as a TRC file with hand markers.
fn zup_trc(frames: usize) -> String {
    let names = [
        "IJ", "C7", "L5S1", "AC", "EL", "EM", "RS", "US", "MCP2", "MCP5", "grip",
    ];
    let mut s = String::from("PathFileType\t4\t(X/Y/Z)\tarm.trc\n");
    s.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    s.push_str(&format!(
        "25\t25\t{frames}\t{}\tm\t25\t1\t{frames}\n",
        names.len()
    ));
    s.push_str("Frame#\tTime");
    for n in names {
        s.push_str(&format!("\t{n}\t\t"));
    }
    s.push_str("\n\t");
    for i in 1..=names.len() {
        s.push_str(&format!("\tX{i}\tY{i}\tZ{i}"));
    }
    s.push('\n');
    for f in 0..frames {
        let th = (15.0 + 45.0 * f as f64 / (frames - 1) as f64).to_radians();
        let phi = th + 20f64.to_radians();
        let ac = [0.17, -0.01, 1.21];
        let gh = [0.17, 0.0, 1.17];
        let e = [gh[0], gh[1] + 0.3 * th.sin(), gh[2] - 0.3 * th.cos()];
        let w = [e[0], e[1] + 0.25 * phi.sin(), e[2] - 0.25 * phi.cos()];
        let g = [w[0], w[1] + 0.08 * phi.sin(), w[2] - 0.08 * phi.cos()];
        let pts: [[f64; 3]; 11] = [
            [0.0, 0.0, 1.22],
            [0.0, -0.14, 1.28],
            [0.0, -0.12, 0.72],
            ac,
            [e[0] + 0.04, e[1], e[2]],
            [e[0] - 0.04, e[1], e[2]],
            [w[0] + 0.025, w[1], w[2]],
            [w[0] - 0.025, w[1], w[2]],
            [g[0] + 0.03, g[1], g[2]],
            [g[0] - 0.03, g[1], g[2]],
            g,
        ];
        s.push_str(&format!("{}\t{}", f + 1, f as f64 / 25.0));
        for p in pts {
            s.push_str(&format!("\t{}\t{}\t{}", p[0], p[1], p[2]));
        }
        s.push('\n');
    }
    s
}

/// Column `name` of a CSV text, parsed (empty cells as None).
fn column(csv: &str, name: &str) -> Vec<Option<f64>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let k = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    lines
        .map(|l| l.split(',').nth(k).and_then(|c| c.parse().ok()))
        .collect()
}

#[test]
fn a_measurement_made_of_the_prediction_matches_in_every_frame_and_unit() {
    let dir = tmpdir("self");
    let trc = dir.join("arm.trc");
    std::fs::write(&trc, zup_trc(40)).expect("write");
    let run = bin()
        .args(["run", "--load", "1kg", "--out"])
        .arg(dir.join("run"))
        .arg(&trc)
        .output()
        .expect("runs");
    assert!(run.status.code().is_some_and(|c| c <= 1), "{}", text(&run));
    let frames = std::fs::read_to_string(dir.join("run/frames.csv")).expect("frames");
    let t = column(&frames, "time_s");
    let comp = column(&frames, "gh_compression_n");
    let sup = column(&frames, "gh_superior_shear_n");
    let ant = column(&frames, "gh_anterior_shear_n");
    // The joint angles are in the table: elevation from 15° to 60° (the markers say so).
    let el = column(&frames, "humerus_elevation_deg");
    let (e0, e1) = (el[0].expect("angle"), el[el.len() - 1].expect("angle"));
    assert!(
        (e0 - 15.0).abs() < 3.0 && (e1 - 60.0).abs() < 3.0,
        "{e0} {e1}"
    );
    assert!(column(&frames, "scapula_gamma_deg")[0].is_some());
    // The measured file: the glenoid components, 0.4 s later in its own time, in kN and ms.
    let mut csv = String::from("# synthetic\ntime_ms,fx_kn,fy_kn,fz_kn\n");
    for i in 0..t.len() {
        let (Some(ti), Some(c), Some(s), Some(a)) = (t[i], comp[i], sup[i], ant[i]) else {
            csv.push_str(&format!(
                "{},NaN,NaN,NaN\n",
                (t[i].unwrap_or(0.0) + 0.4) * 1000.0
            ));
            continue;
        };
        csv.push_str(&format!(
            "{},{},{},{}\n",
            (ti + 0.4) * 1000.0,
            a / 1000.0,
            s / 1000.0,
            -c / 1000.0
        ));
    }
    let measured = dir.join("measured.csv");
    std::fs::write(&measured, &csv).expect("write");
    let out = dir.join("cmp");
    let o = bin()
        .args([
            "evaluate", "--load", "1kg", "--frame", "glenoid", "--offset", "0.4",
        ])
        .args(["--body-weight", "800", "--contact"])
        .arg(&measured)
        .arg("--out")
        .arg(&out)
        .arg(&trc)
        .output()
        .expect("runs");
    let said = text(&o);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{said}");
    assert!(said.contains("RMSE 0.0 N (0.0 % BW)"), "{said}");
    assert!(
        said.contains("peak ratio 1.00") && said.contains("r 1.000"),
        "{said}"
    );
    assert!(
        said.contains("best lag +0.00 s") || said.contains("best lag -0.00 s"),
        "{said}"
    );
    assert!(said.contains("x 0.0 N, y 0.0 N, z 0.0 N"), "{said}");
    let table = std::fs::read_to_string(out.join("contact.csv")).expect("table");
    assert_eq!(table.lines().count(), 41);
    assert!(table.starts_with("time_s,measured_time_s,predicted_x_n"));
    let svg = std::fs::read_to_string(out.join("contact.svg")).expect("svg");
    assert!(svg.starts_with("<svg") && svg.contains("predicted") && svg.contains("RMSE"));
    // The same numbers read as the thorax frame: the magnitudes still agree, the components
    // do not (they are in another frame).
    let o = bin()
        .args([
            "evaluate", "--load", "1kg", "--frame", "thorax", "--offset", "0.4",
        ])
        .args(["--body-weight", "80kg", "--contact"])
        .arg(&measured)
        .arg(&trc)
        .output()
        .expect("runs");
    let said = text(&o);
    assert!(said.contains("RMSE 0.0 N"), "{said}");
    assert!(!said.contains("x 0.0 N, y 0.0 N, z 0.0 N"), "{said}");
    assert!(said.contains("body weight 784.8 N"), "{said}");
    // Without the offset the measurement starts 0.4 s late: a lag, a larger RMSE.
    let o = bin()
        .args([
            "evaluate",
            "--load",
            "1kg",
            "--frame",
            "glenoid",
            "--contact",
        ])
        .arg(&measured)
        .arg(&trc)
        .output()
        .expect("runs");
    let said = text(&o);
    assert!(said.contains("best lag -0.40 s"), "{said}");
    assert!(!said.contains("RMSE 0.0 N"), "{said}");
}

#[test]
fn bad_contact_files_are_refused_with_file_line_and_what_to_do() {
    let dir = tmpdir("bad");
    let trc = dir.join("arm.trc");
    std::fs::write(&trc, zup_trc(20)).expect("write");
    let cases: [(&str, &str, &[&str], &[&str]); 5] = [
        (
            "no_frame.csv",
            "time_s,fx_n,fy_n,fz_n\n0,1,2,3\n0.1,1,2,3\n",
            &[],
            &["no_frame.csv", "--frame glenoid"],
        ),
        (
            "bad_cell.csv",
            "time_s,fx_n,fy_n,fz_n\n0,1,2,3\n0.1,1,two,3\n",
            &["--frame", "lab"],
            &["bad_cell.csv", "line 3, column 3 (fy_n)", "`two`"],
        ),
        (
            "units.csv",
            "time_s,fx_lbf,fy_n,fz_n\n0,1,2,3\n0.1,1,2,3\n",
            &["--frame", "lab"],
            &["units.csv", "unit `lbf`", "fx_n"],
        ),
        (
            "late.csv",
            "time_s,fx_n,fy_n,fz_n\n100,1,2,3\n100.1,1,2,3\n",
            &["--frame", "lab"],
            &["late.csv", "no frame to compare", "--offset"],
        ),
        (
            "ortho.txt",
            "Patient: X\nTime\tFgx\tFgy\tFgz\tFg\tMarker\n[s]\t[N]\t[N]\t[N]\t[N]\t[0/1/2/3]\n0.1\t1\t2\t3\t4\t0\n0.2\t1\t2\t3\t4\t1\n",
            &["--frame", "thorax"],
            &["ortho.txt", "glenoid frame", "--frame thorax"],
        ),
    ];
    for (name, body, extra, expect) in cases {
        let f = dir.join(name);
        std::fs::write(&f, body).expect("write");
        let o = bin()
            .args(["evaluate", "--contact"])
            .arg(&f)
            .args(extra)
            .arg(&trc)
            .output()
            .expect("runs");
        let said = text(&o);
        assert_eq!(o.status.code(), Some(2), "{name}: {said}");
        for e in expect {
            assert!(said.contains(e), "{name}: {said:?} lacks {e:?}");
        }
    }
    let o = bin()
        .args(["evaluate", "--contact", "/nonexistent/f.txt"])
        .arg(&trc)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("/nonexistent/f.txt"), "{}", text(&o));
}

/// The reference trial (../shared/reference/orthoload-s8r-ff), end to end with one command and
/// the four-line landmark map of docs/lab-files.md.
#[test]
fn reference_orthoload_trial_end_to_end() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let Some((trc, force)) = s8r_files::s8r_files() else {
        return;
    };
    let out = tmpdir("s8r");
    let o = bin()
        .args(["evaluate", "--contact"])
        .arg(&force)
        .arg(&trc)
        .arg("--landmarks")
        .arg(root.join("examples/lab-files/orthoload-s8r-landmarks.toml"))
        .args(["--load", "2.4kg", "--body-weight", "830", "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    let said = text(&o);
    assert!(o.status.code().is_some_and(|c| c <= 1), "{said}");
    // Said, not silent: the axes read from the thorax, the hand from the forearm.
    assert!(said.contains("note: axes: +y up, +x forward"), "{said}");
    assert!(said.contains("--axes isb"), "{said}");
    assert!(
        said.contains("warning:") && said.contains("no hand markers"),
        "{said}"
    );
    assert!(said.contains("offset 0.812 s"), "{said}");
    let table = std::fs::read_to_string(out.join("contact.csv")).expect("table");
    assert_eq!(table.lines().count(), 567);
    let compared = table.lines().filter(|l| l.ends_with(",compared")).count();
    assert!(compared > 500, "{compared} frames compared");
    // The measures are numbers (never NaN) and the forces of the order measured (130–350 N).
    let pm = column(&table, "predicted_n");
    let peak = pm.iter().flatten().fold(0.0f64, |a, b| a.max(*b));
    assert!(peak > 50.0 && peak < 3000.0, "peak {peak}");
    assert!(!said.contains("NaN"), "{said}");
}
