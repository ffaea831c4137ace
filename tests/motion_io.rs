//! Motion input (docs/model.md §2.3–2.4): readers (TRC, CSV, C3D), validation messages, gap filling,
//! landmark mapping, the zero-phase Butterworth filter and the differences.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use shoulderlab::math::Vec3;
use shoulderlab::motion::c3d::{parse_c3d_bytes, read_c3d};
use shoulderlab::motion::csv::{parse_csv, UnitSource};
use shoulderlab::motion::filter::{
    filtfilt, filtfilt_trajectory, first_derivative, second_derivative, DEFAULT_CUTOFF_HZ,
};
use shoulderlab::motion::trc::{parse_trc, read_trc, write_trc};
use shoulderlab::motion::{
    fill_gaps, to_motion, LandmarkMap, LengthUnit, MarkerData, Motion, MotionError,
};

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/motion")
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("motion_io");
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

/// Error text of a result that must fail.
fn err_text<T: std::fmt::Debug>(r: Result<T, MotionError>) -> String {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e.to_string(),
    }
}

fn assert_contains(text: &str, parts: &[&str]) {
    for p in parts {
        assert!(text.contains(p), "message {text:?} lacks {p:?}");
    }
}

// ---------------------------------------------------------------- filter

/// Amplitude of the `f_hz` component of `y[range]` (least squares on sin and cos).
fn amplitude(y: &[f64], f_hz: f64, fs: f64, range: std::ops::Range<usize>) -> f64 {
    let w = 2.0 * std::f64::consts::PI * f_hz / fs;
    let (mut ss, mut sc, mut cc, mut ys, mut yc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for i in range {
        let (s, c) = (w * i as f64).sin_cos();
        ss += s * s;
        sc += s * c;
        cc += c * c;
        ys += y[i] * s;
        yc += y[i] * c;
    }
    let det = ss * cc - sc * sc;
    let a = (ys * cc - yc * sc) / det;
    let b = (yc * ss - ys * sc) / det;
    a.hypot(b)
}

#[test]
fn filter_dc_gain_is_one() {
    let x = vec![0.731; 200];
    let y = filtfilt(&x, DEFAULT_CUTOFF_HZ, 25.0).expect("filter");
    for v in &y {
        assert!((v - 0.731).abs() < 1e-12, "{v}");
    }
}

#[test]
fn filter_two_pass_gain_is_half_at_cutoff() {
    for (fs, fc) in [(25.0, 6.0), (100.0, 6.0), (250.0, 10.0)] {
        let n = 20_000;
        let w = 2.0 * std::f64::consts::PI * fc / fs;
        let x: Vec<f64> = (0..n).map(|i| (w * i as f64 + 0.3).sin()).collect();
        let y = filtfilt(&x, fc, fs).expect("filter");
        let g = amplitude(&y, fc, fs, 2000..n - 2000);
        assert!((g - 0.5).abs() < 1e-3, "fs {fs} fc {fc}: gain {g}");
        // Pass band and stop band, for orientation.
        let low: Vec<f64> = (0..n).map(|i| (w * 0.1 * i as f64).sin()).collect();
        let gl = amplitude(
            &filtfilt(&low, fc, fs).expect("filter"),
            fc * 0.1,
            fs,
            2000..n - 2000,
        );
        assert!((gl - 1.0).abs() < 1e-3, "pass band gain {gl}");
    }
}

#[test]
fn filter_is_zero_phase() {
    // A symmetric pulse stays centred and symmetric.
    let n = 201;
    let c = 100;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let d = (i as f64 - c as f64) / 3.0;
            (-d * d).exp()
        })
        .collect();
    let y = filtfilt(&x, 6.0, 100.0).expect("filter");
    let peak = y
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, _)| i)
        .expect("non-empty");
    assert_eq!(peak, c);
    let centroid: f64 =
        y.iter().enumerate().map(|(i, v)| i as f64 * v).sum::<f64>() / y.iter().sum::<f64>();
    assert!((centroid - c as f64).abs() < 1e-9, "centroid {centroid}");
    for k in 1..50 {
        assert!((y[c - k] - y[c + k]).abs() < 1e-9, "asymmetric at ±{k}");
    }
    // A causal single pass would delay the pulse; the two-pass result is smoothed in place.
    assert!(y[c] < x[c]);
}

#[test]
fn filter_trajectory_and_bad_cutoff() {
    let traj: Vec<Vec3> = (0..50)
        .map(|i| Vec3::new(1.0, 2.0, i as f64 * 0.0))
        .collect();
    let y = filtfilt_trajectory(&traj, 6.0, 25.0).expect("filter");
    assert!((y[10] - Vec3::new(1.0, 2.0, 0.0)).norm() < 1e-12);
    let e = filtfilt(&[0.0; 10], 13.0, 25.0)
        .expect_err("must be refused")
        .to_string();
    assert_contains(&e, &["13 Hz", "half the sample rate"]);
    let e = filtfilt(&[0.0, 1.0, f64::NAN, 2.0], 6.0, 25.0)
        .expect_err("must be refused")
        .to_string();
    assert_contains(&e, &["sample 2", "NaN"]);
}

#[test]
fn derivatives_exact_on_quadratics() {
    let (a, b, c) = (0.7, -1.3, 2.9);
    let x_of = |t: f64| a * t * t + b * t + c;
    for n in [3usize, 4, 5, 12] {
        let dt = 0.04;
        let t0 = 0.3;
        let x: Vec<f64> = (0..n).map(|i| x_of(t0 + i as f64 * dt)).collect();
        let v = first_derivative(&x, dt).expect("d1");
        let acc = second_derivative(&x, dt).expect("d2");
        assert_eq!(v.len(), n);
        assert_eq!(acc.len(), n);
        for i in 0..n {
            let t = t0 + i as f64 * dt;
            assert!(
                (v[i] - (2.0 * a * t + b)).abs() < 1e-9,
                "n {n} i {i}: v {}",
                v[i]
            );
            assert!((acc[i] - 2.0 * a).abs() < 1e-7, "n {n} i {i}: a {}", acc[i]);
        }
    }
    let e = first_derivative(&[1.0, 2.0], 0.1)
        .expect_err("must be refused")
        .to_string();
    assert_contains(&e, &["2 sample", "at least 3"]);
}

// ---------------------------------------------------------------- TRC

fn sample_markers() -> MarkerData {
    let n = 12;
    let fs = 25.0;
    let mut markers = BTreeMap::new();
    for (k, name) in ["RSHO", "RELB", "CLAV"].iter().enumerate() {
        let track = (0..n)
            .map(|i| {
                if k == 1 && (4..6).contains(&i) {
                    None
                } else {
                    let t = i as f64 / fs;
                    Some(Vec3::new(
                        0.1 * k as f64 + 0.013 * t.sin(),
                        1.234_567_891 - t / 3.0,
                        -0.42 + (k as f64) * t * t,
                    ))
                }
            })
            .collect();
        markers.insert(name.to_string(), track);
    }
    MarkerData {
        source: "synthetic".into(),
        sample_rate_hz: fs,
        times_s: (0..n).map(|i| i as f64 / fs).collect(),
        markers,
    }
}

#[test]
fn trc_round_trip() {
    let d = sample_markers();
    let path = tmp("round_trip.trc");
    write_trc(&d, &path).expect("write");
    let r = read_trc(&path).expect("read");
    assert_eq!(r.sample_rate_hz, d.sample_rate_hz);
    assert_eq!(r.times_s, d.times_s);
    // Numbers are written in shortest round-trip form: equal to the bit.
    assert_eq!(r.markers, d.markers);
    assert_eq!(r.source, path.display().to_string());
    // No temporary file is left behind.
    let leftovers: Vec<_> = std::fs::read_dir(path.parent().expect("dir"))
        .expect("list")
        .filter_map(Result::ok)
        // This test's own temporaries only: the other tests write beside it at the same time.
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(".round_trip.trc.tmp")
        })
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn trc_writes_a_motion() {
    let d = sample_markers();
    let mut motion = Motion {
        source: "synth".into(),
        sample_rate_hz: d.sample_rate_hz,
        times_s: d.times_s.clone(),
        landmarks: BTreeMap::new(),
    };
    motion.landmarks.insert(
        "AC".into(),
        d.markers["RSHO"].iter().map(|p| p.expect("full")).collect(),
    );
    let path = tmp("motion.trc");
    write_trc(&MarkerData::from(&motion), &path).expect("write");
    let r = read_trc(&path).expect("read");
    let back = to_motion(&r, &LandmarkMap::default(), &["AC"]).expect("map");
    assert_eq!(back.landmarks["AC"], motion.landmarks["AC"]);
}

#[test]
fn trc_reads_opensim_layout() {
    let d = read_trc(&data_dir().join("reach_opensim.trc")).expect("read");
    assert_eq!(d.len(), 5);
    assert_eq!(d.sample_rate_hz, 25.0);
    assert_eq!(d.times_s, vec![0.0, 0.04, 0.08, 0.12, 0.16]);
    assert_eq!(
        d.markers.keys().collect::<Vec<_>>(),
        vec!["CLAV", "RELB", "RSHO"]
    );
    // mm → m.
    let clav0 = d.markers["CLAV"][0].expect("present");
    assert!((clav0 - Vec3::new(0.010, 1.400, 0.020)).norm() < 1e-12);
    let relb4 = d.markers["RELB"][4].expect("present");
    assert!((relb4 - Vec3::new(-0.178, 1.154, -0.036)).norm() < 1e-12);
    // The missing sample.
    assert_eq!(d.markers["RSHO"][2], None);
    assert!(d.markers["RSHO"][3].is_some());
}

fn trc_text(rows: &[&str], num_frames: usize) -> String {
    let mut s = format!(
        "PathFileType\t4\t(X/Y/Z)\tbad.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n\
         100\t100\t{num_frames}\t1\tmm\t100\t1\t{num_frames}\n\
         Frame#\tTime\tRSHO\t\t\n\
         \t\tX1\tY1\tZ1\n\
         \n"
    );
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

#[test]
fn trc_bad_inputs_are_refused_with_location() {
    let ok = ["1\t0.00\t1\t2\t3", "2\t0.01\t1\t2\t3", "3\t0.02\t1\t2\t3"];
    assert!(parse_trc(&trc_text(&ok, 3), "bad.trc").is_ok());

    // Truncated: fewer rows than NumFrames, and a cut-off last row.
    let e = err_text(parse_trc(&trc_text(&ok, 4), "bad.trc"));
    assert_contains(&e, &["bad.trc", "NumFrames = 4", "truncated"]);
    let e = err_text(parse_trc(
        &trc_text(
            &["1\t0.00\t1\t2\t3", "2\t0.01\t1\t2\t3", "3\t0.02\t1\t2"],
            3,
        ),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "line 9", "truncated"]);
    // Truncated inside the header.
    let e = err_text(parse_trc("PathFileType\t4\t(X/Y/Z)\tbad.trc\n", "bad.trc"));
    assert_contains(&e, &["bad.trc", "header values", "truncated"]);

    // NaN sample: file, line, frame and marker.
    let e = err_text(parse_trc(
        &trc_text(
            &["1\t0.00\t1\t2\t3", "2\t0.01\t1\tNaN\t3", "3\t0.02\t1\t2\t3"],
            3,
        ),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "line 8", "frame 2", "RSHO", "NaN"]);

    // Non-monotonic and duplicate time.
    let e = err_text(parse_trc(
        &trc_text(
            &["1\t0.00\t1\t2\t3", "2\t0.02\t1\t2\t3", "3\t0.01\t1\t2\t3"],
            3,
        ),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "line 9", "frame 3", "earlier"]);
    let e = err_text(parse_trc(
        &trc_text(
            &["1\t0.00\t1\t2\t3", "2\t0.01\t1\t2\t3", "3\t0.01\t1\t2\t3"],
            3,
        ),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "line 9", "frame 3", "duplicate"]);

    // Fewer than 3 frames.
    let e = err_text(parse_trc(&trc_text(&ok[..2], 2), "bad.trc"));
    assert_contains(&e, &["bad.trc", "2 frame", "at least 3"]);

    // Malformed number: line and column.
    let e = err_text(parse_trc(
        &trc_text(
            &["1\t0.00\t1\t2\t3", "2\t0.01\t1\t2,5\t3", "3\t0.02\t1\t2\t3"],
            3,
        ),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "line 8", "column 4", "RSHO Y", "`2,5`"]);

    // Not a TRC file; unknown units; marker count mismatch.
    let e = err_text(parse_trc("hello\n", "bad.trc"));
    assert_contains(&e, &["bad.trc", "line 1", "PathFileType"]);
    let e = err_text(parse_trc(
        &trc_text(&ok, 3).replace("\tmm\t", "\tinch\t"),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "inch", "mm, cm, m"]);
    let e = err_text(parse_trc(
        &trc_text(&ok, 3).replace("\t1\tmm", "\t2\tmm"),
        "bad.trc",
    ));
    assert_contains(&e, &["bad.trc", "line 4", "NumMarkers = 2"]);
}

#[test]
fn trc_missing_file_names_it() {
    let e = err_text(read_trc(Path::new("/nonexistent/trial.trc")));
    assert_contains(&e, &["/nonexistent/trial.trc", "cannot read"]);
}

// ---------------------------------------------------------------- CSV

#[test]
fn csv_units_declared() {
    let s =
        "# lab: test\n# units = cm\ntime,RSHO_x,RSHO_y,RSHO_z\n0,1,2,3\n0.04,,,\n0.08,1.5,2,3\n";
    let c = parse_csv(s, "t.csv").expect("valid");
    assert_eq!(c.unit, LengthUnit::Cm);
    assert_eq!(c.unit_source, UnitSource::Declared);
    assert_eq!(c.data.sample_rate_hz, 25.0);
    assert_eq!(c.data.markers["RSHO"][0], Some(Vec3::new(0.01, 0.02, 0.03)));
    assert_eq!(c.data.markers["RSHO"][1], None);
}

#[test]
fn csv_units_detected() {
    let m = "time,A_x,A_y,A_z\n0,0.1,1.2,-0.5\n0.01,0.1,1.2,-0.5\n0.02,0.1,1.2,-0.5\n";
    let c = parse_csv(m, "m.csv").expect("metres");
    assert_eq!(
        (c.unit, c.unit_source),
        (LengthUnit::M, UnitSource::Detected)
    );
    let mm = "time,A_x,A_y,A_z\n0,100,1200,-500\n0.01,101,1200,-500\n0.02,102,1200,-500\n";
    let c = parse_csv(mm, "mm.csv").expect("millimetres");
    assert_eq!(
        (c.unit, c.unit_source),
        (LengthUnit::Mm, UnitSource::Detected)
    );
    assert!((c.data.markers["A"][2].expect("present").x - 0.102).abs() < 1e-12);
}

#[test]
fn csv_units_ambiguous_is_refused() {
    let s = "time,A_x,A_y,A_z\n0,10,1200,-5\n0.01,10,1200,-5\n0.02,10,1200,-5\n";
    let e = err_text(parse_csv(s, "amb.csv"));
    assert_contains(&e, &["amb.csv", "ambiguous", "# units=mm"]);
    let e = err_text(parse_csv(
        "# units=furlong\ntime,A_x,A_y,A_z\n0,1,1,1\n0.1,1,1,1\n0.2,1,1,1\n",
        "u.csv",
    ));
    assert_contains(&e, &["u.csv", "line 1", "furlong"]);
}

#[test]
fn csv_bad_inputs_are_refused_with_location() {
    let head = "# units=mm\ntime,A_x,A_y,A_z\n";
    let e = err_text(parse_csv(
        &format!("{head}0,1,2,3\n0.1,1,x,3\n0.2,1,2,3\n"),
        "b.csv",
    ));
    assert_contains(&e, &["b.csv", "line 4", "column 3", "A y", "`x`"]);
    let e = err_text(parse_csv(
        &format!("{head}0,1,2,3\n0.1,1,2,3\n0.2,1,inf,3\n"),
        "b.csv",
    ));
    assert_contains(
        &e,
        &["b.csv", "line 5", "frame 3", "`A`", "NaN or infinite"],
    );
    let e = err_text(parse_csv(
        &format!("{head}0,1,2,3\n0.1,1,2,3\n0.1,1,2,3\n"),
        "b.csv",
    ));
    assert_contains(&e, &["b.csv", "line 5", "duplicate"]);
    let e = err_text(parse_csv(
        &format!("{head}0,1,2,3\n0.2,1,2,3\n0.1,1,2,3\n"),
        "b.csv",
    ));
    assert_contains(&e, &["b.csv", "line 5", "earlier"]);
    let e = err_text(parse_csv(
        &format!("{head}0,1,2,3\n0.1,1,2,3\n0.2,1"),
        "b.csv",
    ));
    assert_contains(&e, &["b.csv", "line 5", "truncated"]);
    let e = err_text(parse_csv(&format!("{head}0,1,2,3\n0.1,1,2,3\n"), "b.csv"));
    assert_contains(&e, &["b.csv", "2 frame", "at least 3"]);
    let e = err_text(parse_csv(
        &format!("{head}0,1,2,3\n0.1,1,,3\n0.2,1,2,3\n"),
        "b.csv",
    ));
    assert_contains(&e, &["b.csv", "line 4", "only some of its coordinates"]);
}

// ---------------------------------------------------------------- gaps and landmarks

#[test]
fn gaps_filled_reported_or_refused() {
    let mut d = sample_markers();
    let e = err_text(fill_gaps(&mut d.clone(), 1));
    assert_contains(&e, &["synthetic", "`RELB`", "frames 5–6", "2 frame"]);
    let report = fill_gaps(&mut d, 2).expect("fillable");
    assert_eq!(report.filled.len(), 1);
    assert_eq!(report.filled[0].marker, "RELB");
    assert_eq!(report.filled[0].start_index, 4);
    assert_eq!(report.frames_per_marker()["RELB"], 2);
    assert!(d.markers["RELB"].iter().all(Option::is_some));
    // A gap at the end is never filled.
    let mut d = sample_markers();
    if let Some(t) = d.markers.get_mut("CLAV") {
        t[11] = None;
    }
    let e = err_text(fill_gaps(&mut d, 10));
    assert_contains(&e, &["`CLAV`", "frames 12–12", "end of the trial"]);
}

#[test]
fn landmarks_from_file_with_config() {
    let d = read_trc(&data_dir().join("reach_opensim.trc")).expect("read");
    let map = LandmarkMap::from_config_file(&data_dir().join("landmarks.toml")).expect("config");
    // RSHO (AC) has a gap: a required landmark with a gap is an error that says so.
    let e = err_text(to_motion(&d, &map, &["IJ", "AC"]));
    assert_contains(
        &e,
        &["reach_opensim.trc", "`RSHO`", "frames 3–3", "fill_gaps"],
    );
    let mut d = d;
    fill_gaps(&mut d, 3).expect("fill");
    let m = to_motion(&d, &map, &["IJ", "AC", "EJC"]).expect("map");
    assert_eq!(m.landmarks["IJ"], m.landmarks["IJ"].clone());
    assert!((m.landmarks["IJ"][0] - Vec3::new(0.010, 1.400, 0.020)).norm() < 1e-12);
    assert!((m.landmarks["EJC"][0] - Vec3::new(-0.180, 1.150, -0.040)).norm() < 1e-12);
    assert_eq!(m.len(), 5);
    // A landmark nobody carries.
    let e = err_text(to_motion(&d, &map, &["WJC"]));
    assert_contains(
        &e,
        &["reach_opensim.trc", "`WJC`", "`RWJC`", "RS", "`RWRA`", "US"],
    );
}

// ---------------------------------------------------------------- C3D

/// Writes a C3D with the independent PyPI `c3d` package. `None` (with a skip message) when
/// python3 or the package is unavailable.
fn python_c3d(path: &Path) -> Option<()> {
    let script = r#"
import sys
import numpy as np
import c3d
w = c3d.Writer(point_rate=50.0, analog_rate=0.0, point_scale=-1.0, point_units='mm  ')
w.set_point_labels(['RSHO', 'RELB', 'RWRA'])
for i in range(10):
    pts = np.zeros((3, 5), dtype=np.float64)
    for j in range(3):
        pts[j, :3] = [100.0 * (j + 1) + i * 1.5, 200.0 + j - i * 0.25, 1000.0 + 10.0 * i * j]
    if i == 4:
        pts[1, 3] = -1.0  # residual -1: invalid sample
    w.add_frames([(pts, np.zeros((0, 0)))])
with open(sys.argv[1], 'wb') as h:
    w.write(h)
"#;
    let probe = Command::new("python3")
        .args(["-c", "import c3d, numpy"])
        .output();
    match probe {
        Ok(o) if o.status.success() => {}
        _ => {
            eprintln!(
                "SKIPPED c3d_written_by_python_c3d: python3 with the `c3d` and `numpy` packages \
                 is not available (install with `python3 -m pip install c3d numpy`)"
            );
            return None;
        }
    }
    let out = Command::new("python3")
        .args(["-c", script])
        .arg(path)
        .output()
        .expect("python3 runs");
    assert!(
        out.status.success(),
        "python c3d writer failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(())
}

#[test]
fn c3d_written_by_python_c3d() {
    let path = tmp("python.c3d");
    if python_c3d(&path).is_none() {
        return;
    }
    let d = read_c3d(&path).expect("read");
    assert_eq!(d.sample_rate_hz, 50.0);
    assert_eq!(d.len(), 10);
    assert!((d.times_s[9] - 9.0 / 50.0).abs() < 1e-12);
    assert_eq!(
        d.markers.keys().collect::<Vec<_>>(),
        vec!["RELB", "RSHO", "RWRA"]
    );
    for (j, name) in ["RSHO", "RELB", "RWRA"].iter().enumerate() {
        for i in 0..10 {
            let got = d.markers[*name][i];
            if j == 1 && i == 4 {
                assert_eq!(got, None, "invalid sample must be missing");
                continue;
            }
            let (i, jf) = (i as f64, j as f64);
            let want = Vec3::new(
                100.0 * (jf + 1.0) + i * 1.5,
                200.0 + jf - i * 0.25,
                1000.0 + 10.0 * i * jf,
            ) * 0.001;
            let got = got.expect("present");
            assert!(
                (got - want).norm() < 1e-6,
                "{name} frame {i}: {got:?} vs {want:?}"
            );
        }
    }

    // The same file cut short is refused as truncated.
    let bytes = std::fs::read(&path).expect("bytes");
    let e = err_text(parse_c3d_bytes(&bytes[..bytes.len() - 512], "cut.c3d"));
    assert_contains(&e, &["cut.c3d", "truncated"]);
}

#[test]
fn c3d_wrong_magic_and_truncated_are_refused() {
    let path = tmp("not.c3d");
    std::fs::write(&path, b"PathFileType\t4\t(X/Y/Z)\tnot a c3d\n".repeat(40)).expect("write");
    let e = err_text(read_c3d(&path));
    assert_contains(
        &e,
        &[&path.display().to_string(), "magic", "not a C3D file"],
    );

    let e = err_text(parse_c3d_bytes(&[0x02, 0x50, 0, 0], "short.c3d"));
    assert_contains(&e, &["short.c3d", "4 bytes", "truncated"]);

    // A hand-made header: 1 point, frames 1–100, parameters in block 2, data from block 3,
    // but only one data block present (needs 100 × 16 bytes).
    let mut b = vec![0u8; 3 * 512];
    b[0] = 2;
    b[1] = 0x50;
    b[2..4].copy_from_slice(&1u16.to_le_bytes());
    b[6..8].copy_from_slice(&1u16.to_le_bytes());
    b[8..10].copy_from_slice(&100u16.to_le_bytes());
    b[12..16].copy_from_slice(&(-1.0f32).to_le_bytes());
    b[16..18].copy_from_slice(&3u16.to_le_bytes());
    b[20..24].copy_from_slice(&50.0f32.to_le_bytes());
    b[512 + 3] = 0x54;
    let e = err_text(parse_c3d_bytes(&b, "trunc.c3d"));
    assert_contains(&e, &["trunc.c3d", "100 frames", "truncated"]);

    let mut b2 = b.clone();
    b2[512 + 3] = 0x99;
    let e = err_text(parse_c3d_bytes(&b2, "proc.c3d"));
    assert_contains(&e, &["proc.c3d", "processor"]);
}

/// Regression: a fuzzer-found file whose parameter dimensions overflow a multiplication inside
/// c3dio (a panic in builds with overflow checks) is refused with an error, not a panic.
#[test]
fn c3d_c3dio_param_overflow_is_an_error() {
    let path = data_dir().join("fuzz_c3dio_param_overflow.c3d");
    let e = err_text(read_c3d(&path));
    assert_contains(
        &e,
        &["fuzz_c3dio_param_overflow.c3d", "not a readable C3D file"],
    );
}

/// Found by `fuzz_c3d`: small files whose parameters make c3dio allocate gigabytes (the second
/// one only through records the pre-scan once stopped reading before c3dio did). The parameter
/// pre-scan refuses both before c3dio sees them.
#[test]
fn c3d_parameters_that_would_exhaust_memory_are_refused() {
    for name in ["fuzz_c3dio_oom.c3d", "fuzz_c3dio_oom2.c3d"] {
        let path = data_dir().join(name);
        let e = err_text(read_c3d(&path));
        // Refused by the pre-scan itself (not by a c3dio panic, which only debug builds raise).
        assert_contains(&e, &[name, "parameter", "malformed"]);
        assert!(
            !e.contains("c3dio could not") && !e.contains("c3dio:"),
            "{name}: {e}"
        );
    }
}

#[test]
fn a_motion_file_in_memory_loads_as_from_disk() {
    // The browser build hands the picked file's bytes to `load_motion_bytes`; the desktop reads
    // the same file with `load_motion_file`: one parser, one result, the same messages.
    use shoulderlab::motion::{load_motion_bytes, load_motion_file, DEFAULT_MAX_GAP_FRAMES};
    let map = LandmarkMap::default();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("web/e2e/reach_az45_el20_d70.trc");
    let bytes = std::fs::read(&path).expect("read");
    let name = path.display().to_string();
    let from_disk = load_motion_file(&path, &map, DEFAULT_MAX_GAP_FRAMES).expect("loads");
    let in_memory = load_motion_bytes(&name, &bytes, &map, DEFAULT_MAX_GAP_FRAMES).expect("loads");
    assert_eq!(in_memory.motion, from_disk.motion);
    assert_eq!(in_memory.motion.len(), 175);

    let bad = b"PathFileType\t4\t(X/Y/Z)\tbroken.trc\nnot a header\n";
    let e = err_text(load_motion_bytes(
        "broken.trc",
        bad,
        &map,
        DEFAULT_MAX_GAP_FRAMES,
    ));
    assert_contains(&e, &["broken.trc", "line 2", "DataRate"]);
    let e = err_text(load_motion_bytes(
        "trial.mot",
        &bytes,
        &map,
        DEFAULT_MAX_GAP_FRAMES,
    ));
    assert_contains(&e, &["trial.mot", "use .trc, .c3d or .csv"]);
    let c3d = std::fs::read(data_dir().join("fuzz_c3dio_oom2.c3d")).expect("read");
    let e = err_text(load_motion_bytes(
        "broken.C3D",
        &c3d,
        &map,
        DEFAULT_MAX_GAP_FRAMES,
    ));
    assert_contains(&e, &["broken.C3D", "name length is -128"]);
}

// ---------------------------------------------------------------- lab files (issue 31)

/// A lab-shaped TRC file as the OrthoLoad study writes it (issue 31): ISB axes (X forward, Y
/// up, Z right) in mm, origin at IJ, thorax markers IJ, PX, C7, T8, SC, the GH centre, the
/// epicondyles, the styloids in `RS2`/`US2` (the `RS`/`US` columns empty), **no hand markers**
/// (MCP2, MCP5 empty), and an unused marker `SCREWAA` holding text no reader could parse. The
/// arm flexes forward from 10° to 60°, the elbow at 30°. `token(frame, marker)` may replace a
/// sample's three cells with a missing-sample spelling.
fn lab_trc(frames: usize, token: &dyn Fn(usize, &str) -> Option<&'static str>) -> String {
    let names = [
        "IJ", "PX", "C7", "T8", "SC", "GH", "EM", "EL", "US", "RS", "US2", "RS2", "MCP2", "MCP5",
        "SCREWAA",
    ];
    let mut s = String::new();
    s.push_str("PathFileType\t4\t(X/Y/Z)\tC:\\lab\\transformed_trial.trc\n");
    s.push_str("DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n");
    s.push_str(&format!(
        "50.0\t50.0\t{frames}\t{}\tmm\t50.0\t1\t{frames}\n",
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
        let t = f as f64 / 50.0;
        let th = (10.0 + 50.0 * f as f64 / (frames - 1) as f64).to_radians();
        let phi = th + 30f64.to_radians();
        let gh = Vec3::new(-50.0, -30.0, 165.0);
        let ejc = gh + Vec3::new(th.sin(), -th.cos(), 0.0) * 300.0;
        let wjc = ejc + Vec3::new(phi.sin(), -phi.cos(), 0.0) * 250.0;
        let across = Vec3::new(phi.cos(), phi.sin(), 0.0) * 25.0;
        let pos = |n: &str| -> Option<Vec3> {
            Some(match n {
                "IJ" => Vec3::zeros(),
                "PX" => Vec3::new(50.0, -140.0, 1.0),
                "C7" => Vec3::new(-130.0, 85.0, -5.0),
                "T8" => Vec3::new(-195.0, -112.0, -15.0),
                "SC" => Vec3::new(-8.0, 8.0, 24.0),
                "GH" => gh,
                "EL" => ejc + Vec3::new(0.0, 0.0, 40.0),
                "EM" => ejc - Vec3::new(0.0, 0.0, 40.0),
                "RS2" => wjc + across,
                "US2" => wjc - across,
                _ => return None,
            })
        };
        s.push_str(&format!("{}\t{t}", f + 1));
        for n in names {
            match (n, token(f, n), pos(n)) {
                ("SCREWAA", _, _) => s.push_str("\tscrew\t#REF!\t1,5"),
                (_, Some(tok), _) => s.push_str(&format!("\t{tok}\t{tok}\t{tok}")),
                (_, None, Some(p)) => s.push_str(&format!("\t{}\t{}\t{}", p.x, p.y, p.z)),
                (_, None, None) => s.push_str("\t\t\t"),
            }
        }
        s.push('\n');
    }
    s
}

/// The landmark map the OrthoLoad files need (docs/lab-files.md).
fn lab_map() -> LandmarkMap {
    LandmarkMap::from_config_str(
        "[landmarks]\nRS = \"RS2\"\nUS = \"US2\"\nAC = \"ACd\"\n",
        "lab.toml",
    )
    .expect("map")
}

#[test]
fn lab_file_y_up_is_detected_turned_and_checked() {
    use shoulderlab::motion::axes::AxesSource;
    use shoulderlab::motion::{load_motion_bytes_in, Axes};
    let text = lab_trc(20, &|_, _| None);
    let map = lab_map();
    let l = load_motion_bytes_in("lab.trc", text.as_bytes(), &map, 10, None).expect("loads");
    assert_eq!(l.axes.source, AxesSource::Detected);
    assert_eq!(
        (l.axes.up.to_string(), l.axes.forward.to_string()),
        ("+y".into(), "+x".into())
    );
    assert_contains(
        &l.axes.note,
        &["read from the thorax markers", "--axes isb"],
    );
    // In the lab frame: C7 above and behind IJ, the GH centre to the right, the wrist below.
    let lm = &l.motion.landmarks;
    let (ij, c7, gh) = (lm["IJ"][0], lm["C7"][0], lm["HHC"][0]);
    assert!(c7.z > ij.z + 0.05 && c7.y < ij.y - 0.1, "{c7:?}");
    assert!((gh.x - 0.165).abs() < 1e-9, "{gh:?}");
    assert!(lm["WJC"][0].z < gh.z - 0.3);
    // No hand markers: no grip read (the pipeline places it), EJC/WJC from the pairs.
    assert!(!lm.contains_key("grip") && !lm.contains_key("MCP2"));
    // Given as isb: the same motion, said as given.
    let g =
        load_motion_bytes_in("lab.trc", text.as_bytes(), &map, 10, Some(Axes::ISB)).expect("loads");
    assert_eq!(g.motion, l.motion);
    assert_eq!(g.axes.source, AxesSource::Given);
    // Given as zup: the markers contradict it; the error says what they show and what to pass.
    let e = err_text(load_motion_bytes_in(
        "lab.trc",
        text.as_bytes(),
        &map,
        10,
        Some(Axes::ZUP),
    ));
    assert_contains(
        &e,
        &[
            "lab.trc",
            "--axes zup",
            "+z up",
            "along +y",
            "pass --axes isb",
        ],
    );
    // A Y-up lab's preset reads forward from the markers.
    let m = load_motion_bytes_in(
        "lab.trc",
        text.as_bytes(),
        &map,
        10,
        Some(Axes::parse("motive").expect("preset")),
    )
    .expect("loads");
    assert_eq!(m.motion, l.motion);
}

#[test]
fn lab_file_missing_sample_spellings_are_gaps() {
    use shoulderlab::motion::load_motion_bytes_in;
    let map = lab_map();
    for tok in ["NaN", "nan", "-nan(ind)", "-1.#IND", "1.#QNAN", "#N/A", ""] {
        // Two frames of the radial styloid missing: filled within --max-gap, reported.
        let text = lab_trc(20, &|f, n| {
            (n == "RS2" && (5..7).contains(&f)).then_some(tok)
        });
        let l = load_motion_bytes_in("lab.trc", text.as_bytes(), &map, 10, None)
            .unwrap_or_else(|e| panic!("{tok:?}: {e}"));
        assert_eq!(l.gaps.frames_per_marker().get("RS2"), Some(&2), "{tok:?}");
        assert_contains(&l.gaps.to_string(), &["RS2: frames 6–7 (2)"]);
        // Longer than --max-gap: refused, naming the marker, the frames and the option.
        let e = err_text(load_motion_bytes_in(
            "lab.trc",
            text.as_bytes(),
            &map,
            1,
            None,
        ));
        assert_contains(&e, &["lab.trc", "RS2", "frames 6–7", "--max-gap"]);
    }
    // A token in a marker the map does not use is never read (the SCREWAA cells are text).
    let text = lab_trc(20, &|_, n| (n == "MCP5").then_some("-nan(ind)"));
    assert!(load_motion_bytes_in("lab.trc", text.as_bytes(), &map, 10, None).is_ok());
    // Read in full, the unused marker's text is an error naming line and column.
    let e = err_text(parse_trc(&text, "lab.trc"));
    assert_contains(&e, &["lab.trc", "line 6", "SCREWAA", "`screw`"]);
    // Some coordinates NaN and the others numbers: refused, naming what is missing.
    let half = text.replacen("\t-50\t-30\t165", "\t-50\tNaN\t165", 1);
    let e = err_text(parse_trc(&half, "lab.trc"));
    assert_contains(&e, &["line 6", "frame 1", "`GH`", "only some", "Y `NaN`"]);
}

#[test]
fn lab_csv_missing_sample_spellings() {
    use shoulderlab::motion::csv::parse_csv_selected;
    let head = "# units=mm\ntime,A_x,A_y,A_z,B_x,B_y,B_z\n";
    for tok in ["NaN", "nan", "-nan(ind)", "-1.#IND", "1.#QNAN", "#N/A", ""] {
        let s = format!("{head}0,1,2,3,4,5,6\n0.1,{tok},{tok},{tok},4,5,6\n0.2,1,2,3,4,5,6\n");
        let c = parse_csv(&s, "n.csv").unwrap_or_else(|e| panic!("{tok:?}: {e}"));
        assert_eq!(c.data.markers["A"][1], None, "{tok:?}");
        assert!(c.data.markers["A"][0].is_some());
    }
    // Only the kept markers are read: B's cells hold text.
    let s = format!("{head}0,1,2,3,x,y,z\n0.1,1,2,3,x,y,z\n0.2,1,2,3,x,y,z\n");
    let c = parse_csv_selected(&s, "n.csv", &|n: &[String]| {
        n.iter().map(|m| m == "A").collect()
    })
    .expect("B is not read");
    assert!(c.data.markers.contains_key("A") && !c.data.markers.contains_key("B"));
    assert!(parse_csv(&s, "n.csv").is_err());
    // Infinity is not a missing sample.
    let s = format!("{head}0,1,2,3,4,5,6\n0.1,inf,2,3,4,5,6\n0.2,1,2,3,4,5,6\n");
    let e = err_text(parse_csv(&s, "n.csv"));
    assert_contains(&e, &["n.csv", "line 4", "`A`", "NaN or infinite"]);
}

#[test]
fn lab_file_without_hand_markers_gets_a_hand_from_the_forearm() {
    use shoulderlab::model::subject::Sex;
    use shoulderlab::motion::hand::place_hand_from_forearm;
    use shoulderlab::motion::load_motion_bytes_in;
    let text = lab_trc(20, &|_, _| None);
    let mut m = load_motion_bytes_in("lab.trc", text.as_bytes(), &lab_map(), 10, None)
        .expect("loads")
        .motion;
    let p = place_hand_from_forearm(&mut m, Sex::Male)
        .expect("placed")
        .expect("the file has no hand");
    // 250 mm forearm × 86.2 / 268.9 (de Leva 1996 Table 4, male), along the forearm.
    assert!((p.forearm_length_m - 0.25).abs() < 1e-9, "{p:?}");
    assert!((p.hand_length_m - 0.25 * 86.2 / 268.9).abs() < 1e-9);
    let (e, w, g) = (
        m.landmarks["EJC"][3],
        m.landmarks["WJC"][3],
        m.landmarks["grip"][3],
    );
    let along = (w - e).normalize();
    assert!(((g - w) - along * p.hand_length_m).norm() < 1e-9);
    assert_contains(
        &p.note,
        &["lab.trc", "no hand markers", "de Leva 1996", "80 mm"],
    );
}
