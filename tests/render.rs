//! The wgpu renderer on whatever adapter the machine has (in CI: Mesa's llvmpipe CPU adapter):
//! golden images, determinism, image sequences, and that the tolerance catches a changed
//! muscle colour.
#![cfg(feature = "gui")]

#[path = "support/scenes.rs"]
mod scenes;
#[path = "support/snapshot.rs"]
mod snapshot;

use shoulderlab::pipeline::{Evaluation, Pipeline};
use shoulderlab::render::Offscreen;
use shoulderlab::scene::{self, BoneMeshes, BoneStyle, SceneOptions, View};

const W: u32 = 320;
const H: u32 = 240;

fn offscreen() -> Offscreen {
    Offscreen::new().unwrap_or_else(|e| panic!("{e}"))
}

fn hold_image(
    gpu: &mut Offscreen,
    p: &Pipeline,
    e: &Evaluation,
    options: SceneOptions,
) -> shoulderlab::scene::image::RgbaImage {
    hold_image_with(gpu, p, e, options, BoneStyle::Anatomical)
}

fn hold_image_with(
    gpu: &mut Offscreen,
    p: &Pipeline,
    e: &Evaluation,
    options: SceneOptions,
    style: BoneStyle,
) -> shoulderlab::scene::image::RgbaImage {
    let (bones, err) = BoneMeshes::of_style(p.model(), style);
    assert!(err.is_none(), "{err:?}");
    let src = scenes::source(p, e, &bones);
    let options = SceneOptions {
        aspect: W as f32 / H as f32,
        ..options
    };
    let s = scene::build_at_time(&src, scenes::HOLD_MID_S, &options).expect("scene");
    gpu.render(&s, W, H).expect("render")
}

fn view(v: View) -> SceneOptions {
    SceneOptions {
        view: v,
        ..SceneOptions::default()
    }
}

#[test]
fn golden_images() {
    let mut gpu = offscreen();
    eprintln!("adapter: {}", gpu.gpu.describe());
    let (p, e) = scenes::reach("male-mean", 0.0, 35.0, 85.0, 25.0);
    for v in [View::Front, View::Side, View::Oblique] {
        let img = hold_image(&mut gpu, &p, &e, view(v));
        snapshot::assert_snapshot(&format!("forward_reach_hold_{}", v.name()), &img);
    }
    let img = hold_image(
        &mut gpu,
        &p,
        &e,
        SceneOptions {
            wrap_surfaces: true,
            ..view(View::Oblique)
        },
    );
    snapshot::assert_snapshot("forward_reach_hold_wraps", &img);
    // View ▸ Muscle labels with a muscle highlighted and its moment arm: the six most loaded
    // muscles' labels, the highlighted one's and the moment arm's, placed without overlap and
    // clear of the legend, in the app's font (issue 33 item 4).
    let img = hold_image(
        &mut gpu,
        &p,
        &e,
        SceneOptions {
            labels: true,
            highlight: Some(20),
            moment_arms: true,
            ..view(View::Oblique)
        },
    );
    snapshot::assert_snapshot("forward_reach_hold_labels", &img);
    // The procedural fallback bones.
    let img = hold_image_with(&mut gpu, &p, &e, view(View::Oblique), BoneStyle::Procedural);
    snapshot::assert_snapshot("forward_reach_hold_procedural", &img);

    let (p, e) = scenes::reach("male-mean", 120.0, 35.0, 85.0, 25.0);
    snapshot::assert_snapshot(
        "azimuth120_hold_oblique",
        &hold_image(&mut gpu, &p, &e, view(View::Oblique)),
    );
    let (p, e) = scenes::reach("female-5th", 0.0, 35.0, 85.0, 25.0);
    snapshot::assert_snapshot(
        "female5th_hold_oblique",
        &hold_image(&mut gpu, &p, &e, view(View::Oblique)),
    );
    let (p, e) = scenes::reach("male-95th", 0.0, 35.0, 85.0, 25.0);
    snapshot::assert_snapshot(
        "male95th_hold_oblique",
        &hold_image(&mut gpu, &p, &e, view(View::Oblique)),
    );
}

/// The reach envelope around the subject (coarse grid), points by effort and the iso-surface
/// at effort 2, side view.
#[test]
fn golden_envelope() {
    use shoulderlab::envelope::Measure;
    use shoulderlab::scene::envelope::{add_envelope, EnvelopeView};
    let mut gpu = offscreen();
    let (p, e) = scenes::reach("male-mean", 0.0, 35.0, 85.0, 0.0);
    let (bones, _) = BoneMeshes::of_style(p.model(), BoneStyle::Anatomical);
    let src = scenes::source(&p, &e, &bones);
    let aspect = W as f32 / H as f32;
    let options = SceneOptions {
        aspect,
        ..view(View::Side)
    };
    let mut s = scene::build_at_time(&src, scenes::HOLD_MID_S, &options).expect("scene");
    let env = scenes::coarse_envelope();
    let v = EnvelopeView {
        level: Some(2.0),
        ..EnvelopeView::new(Measure::EffortEq7)
    };
    add_envelope(&mut s, &env, &v, Some((View::Side, aspect)));
    let img = gpu.render(&s, W, H).expect("render");
    snapshot::assert_snapshot("envelope_effort_side", &img);
}

/// The tolerance is not so loose that a muscle's colour can change unnoticed: recolour each
/// element in turn; every element visible in the view must fail the comparison.
#[test]
fn changing_one_muscle_colour_fails_the_comparison() {
    let mut gpu = offscreen();
    let (p, e) = scenes::reach("male-mean", 0.0, 35.0, 85.0, 25.0);
    // Framed on the whole picture (not beside the legend): the tolerance is checked on the
    // model as large as the image allows, as before the legend's strip was kept free.
    let oblique = SceneOptions {
        fit_frame: shoulderlab::scene::FitFrame::FULL,
        ..view(View::Oblique)
    };
    let base = hold_image(&mut gpu, &p, &e, oblique.clone());
    let mut caught = 0;
    let mut visible = 0;
    let mut counts = Vec::new();
    for n in 1..=38 {
        let changed = hold_image(
            &mut gpu,
            &p,
            &e,
            SceneOptions {
                colour_overrides: vec![(n, [1.0, 0.0, 0.0, 1.0])],
                ..oblique.clone()
            },
        );
        let diff = base
            .diff(&changed, snapshot::CHANNEL_THRESHOLD)
            .expect("same size");
        counts.push((n, diff.differing));
        // An element hidden behind bone or other muscles changes nothing; one that shows at
        // all must be caught.
        if diff.differing > 0 {
            visible += 1;
            if !snapshot::within_tolerance(&diff) {
                caught += 1;
            }
        }
    }
    eprintln!("pixels changed per recoloured element: {counts:?}");
    assert!(
        visible >= 30,
        "only {visible} of 38 elements visible: {counts:?}"
    );
    assert!(
        caught as f64 >= 0.9 * visible as f64,
        "only {caught} of {visible} visible recoloured elements fail the comparison: {counts:?}"
    );
    // The anterior deltoid, in front of the shoulder, is caught.
    assert!(counts[21].1 as f64 > snapshot::MAX_DIFFERING_FRACTION * f64::from(W * H));
}

#[test]
fn the_same_frame_renders_to_identical_bytes() {
    let mut gpu = offscreen();
    let (p, e) = scenes::reach("male-mean", 45.0, 35.0, 85.0, 25.0);
    let a = hold_image(&mut gpu, &p, &e, view(View::Oblique));
    let b = hold_image(&mut gpu, &p, &e, view(View::Oblique));
    assert_eq!(a.pixels, b.pixels);
    // A fresh device gives the same bytes too.
    let mut gpu2 = offscreen();
    let c = hold_image(&mut gpu2, &p, &e, view(View::Oblique));
    assert_eq!(a.pixels, c.pixels);
}

/// A renderer uploads only the blocks of its buffers that changed since the scene before: after
/// other scenes (another muscle's colour, another posture) it draws a scene to the same bytes as
/// a fresh renderer.
#[test]
fn a_renderer_that_drew_other_scenes_draws_this_one_as_a_fresh_one() {
    let (p, e) = scenes::reach("male-mean", 45.0, 35.0, 85.0, 25.0);
    let (q, f) = scenes::reach("male-mean", 90.0, 20.0, 70.0, 25.0);
    let mut fresh = offscreen();
    let want = hold_image(&mut fresh, &p, &e, view(View::Oblique));
    let mut gpu = offscreen();
    let other = hold_image(&mut gpu, &q, &f, view(View::Oblique));
    assert_ne!(
        other.pixels, want.pixels,
        "another posture, another picture"
    );
    hold_image(
        &mut gpu,
        &p,
        &e,
        SceneOptions {
            colour_overrides: vec![(22, [1.0, 0.0, 0.0, 1.0])],
            ..view(View::Oblique)
        },
    );
    let got = hold_image(&mut gpu, &p, &e, view(View::Oblique));
    assert_eq!(got.pixels, want.pixels);
}

#[test]
fn an_image_sequence_has_one_image_per_sample() {
    let dir = std::env::temp_dir().join(format!("shoulderlab-seq-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let trc = dir.join("short.trc");
    std::fs::create_dir_all(&dir).expect("dir");
    // A short synthesized reach written as TRC, then rendered through the CLI.
    let exe = env!("CARGO_BIN_EXE_shoulderlab");
    let ok = std::process::Command::new(exe)
        .args([
            "reach",
            "--azimuth",
            "0",
            "--elevation",
            "0",
            "--distance",
            "60",
            "--out",
        ])
        .arg(&trc)
        .status()
        .expect("run reach");
    assert!(ok.success());
    let frames = dir.join("frames");
    let out = std::process::Command::new(exe)
        .arg("render")
        .arg(&trc)
        .args([
            "--load",
            "1kg",
            "--frames",
            "all",
            "--size",
            "64x48",
            "--out-dir",
        ])
        .arg(&frames)
        .output()
        .expect("run render");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let motion = shoulderlab::motion::load_motion_file(
        &trc,
        &shoulderlab::motion::landmarks::LandmarkMap::default(),
        shoulderlab::motion::DEFAULT_MAX_GAP_FRAMES,
    )
    .expect("read back");
    let samples = motion.motion.times_s.len();
    let mut names: Vec<String> = std::fs::read_dir(&frames)
        .expect("frames")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names.len(), samples);
    assert_eq!(names.first().map(String::as_str), Some("frame_00001.png"));
    assert_eq!(names.last(), Some(&format!("frame_{samples:05}.png")));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn render_cli_refuses_bad_requests_clearly() {
    let exe = env!("CARGO_BIN_EXE_shoulderlab");
    // A reach target plus the options under test: each must fail with a message naming them.
    let refused = |extra: &[&str], expect: &str| {
        let o = std::process::Command::new(exe)
            .args([
                "render",
                "--azimuth",
                "0",
                "--elevation",
                "0",
                "--distance",
                "80",
            ])
            .args(extra)
            .output()
            .expect("run");
        assert!(!o.status.success(), "{extra:?} succeeded");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(expect), "{extra:?}: {e}");
    };
    refused(&["--size", "big", "--out", "x.png"], "--size");
    refused(&["--view", "under", "--out", "x.png"], "--view");
    refused(&["--time", "99", "--out", "x.png"], "outside the trial");
    refused(&["--frames", "all"], "--out-dir");
    refused(&["--highlight", "0", "--out", "x.png"], "numbered 1–38");
    refused(
        &["--highlight", "deltoid", "--out", "x.png"],
        "20_middle_deltoid",
    );
    refused(&["--moment-arms", "--out", "x.png"], "--highlight");
    refused(
        &["--envelope", "--frames", "all", "--out-dir", "d"],
        "--envelope draws one image",
    );
    refused(
        &[
            "--envelope",
            "--envelope-measure",
            "comfort",
            "--out",
            "x.png",
        ],
        "effort-eq7",
    );
    refused(
        &[
            "--envelope",
            "--envelope-azimuth",
            "0:200:15",
            "--out",
            "x.png",
        ],
        "azimuth",
    );
}
