//! Every ordinary posture held (issue 36 item 2; docs/model.md §5.5.5 and Decision D66): over
//! the posture grid — plane of elevation −30…150° by 15°, elevation 0…150° by 10°, axial
//! rotation −60…60° by 30°, elbow 0…120° by 30° — the static hold solves with no load and with
//! 2 kg in the hand at ϑ = 1.0, for the mean male and the 5th-percentile female. A posture may
//! be an exception only where a published source shows that people cannot hold it; the list
//! is [`EXCEPTIONS`] and docs/model.md §5.5.5 (none today).
//!
//! 5200 postures × 2 loads × 2 subjects, the static holds solved on two threads, one pipeline
//! (one scaled model) per thread and setting.

use shoulderlab::dynamics::Load;
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::geometry::Posture;
use shoulderlab::model::subject::Subject;
use shoulderlab::pipeline::{MotionSource, Pipeline, Trial};

/// A grid posture: plane, elevation, axial rotation, elbow [°].
type GridPosture = (i32, i32, i32, i32);

/// Postures a person demonstrably cannot hold, with the source (the posture and why). None is
/// needed today.
const EXCEPTIONS: &[(GridPosture, &str)] = &[];

fn grid() -> Vec<(i32, i32, i32, i32)> {
    let mut out = Vec::new();
    for plane in (-30..=150).step_by(15) {
        for elevation in (0..=150).step_by(10) {
            for rotation in (-60..=60).step_by(30) {
                for elbow in (0..=120).step_by(30) {
                    out.push((plane, elevation, rotation, elbow));
                }
            }
        }
    }
    out
}

/// The postures of `postures` that `subject` cannot hold with `load` at ϑ = 1, with the rows.
fn unsolved(
    subject: &Subject,
    load: Load,
    postures: &[(i32, i32, i32, i32)],
) -> Vec<((i32, i32, i32, i32), String)> {
    let asset = ModelAsset::default_asset().expect("asset");
    let first = Posture::hanging();
    let mut trial = Trial::static_posture(subject.clone(), first, load);
    trial.params.stability_multiplier = 1.0;
    let mut pipeline = Pipeline::with_asset(trial, asset).expect("pipeline");
    pipeline.parallel = false;
    let mut out = Vec::new();
    for &(plane, elevation, rotation, elbow) in postures {
        let p = Posture::from_degrees(
            plane as f64,
            elevation as f64,
            rotation as f64,
            elbow as f64,
            0.0,
            0.0,
        )
        .expect("grid inside the posture ranges");
        pipeline.set_source(MotionSource::Posture(p));
        let eval = pipeline.evaluate().expect("evaluate");
        let f = &eval.frames[0];
        if !f.status.is_solved() {
            let rows: Vec<&str> = f.infeasible_rows.iter().map(|(r, _)| *r).collect();
            out.push((
                (plane, elevation, rotation, elbow),
                format!("{:?}: {}", f.status, rows.join(", ")),
            ));
        }
    }
    out
}

///
/// Not met yet (issue 36 item 2 open): after D66, 816 of the 20 800 holds are not solved (497
/// for the 5th-percentile female, 319 for the mean male; 424 on the arm's torque about z, 249
/// about y; most at full internal or external rotation, ±60°, and above 100° of elevation).
/// Counted with subscapularis I on the shaft cylinder, an intermediate state of D66. Counted
/// again 2026-12-25 (dev build, 27 s): 1048 with subscapularis I back on the head sphere
/// (before D68), 1335 after D68 (292 new, 5 fewer; the new ones at internal rotation −30/−60°,
/// planes 90–150°, mostly at elevation 0–10°, where subscapularis II–III no longer go the long
/// way round the shaft: docs/model.md D68). Run with `--ignored` to list them.
#[test]
#[ignore = "issue 36 item 2: ordinary static holds not solved yet (1335 of 20 800 at the last count, after D68)"]
fn every_ordinary_posture_is_held() {
    let postures = grid();
    assert_eq!(postures.len(), 13 * 16 * 5 * 5);
    let mut jobs = Vec::new();
    for name in ["male-mean", "female-5th"] {
        let subject = Subject::preset(name).expect("preset");
        for load in [Load::Kg(0.0), Load::Kg(2.0)] {
            // Two halves per setting, so that the two threads share the work evenly.
            let half = postures.len() / 2;
            jobs.push((subject.clone(), load, postures[..half].to_vec()));
            jobs.push((subject.clone(), load, postures[half..].to_vec()));
        }
    }
    let failures = std::sync::Mutex::new(Vec::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((subject, load, postures)) = jobs.get(i) else {
                    break;
                };
                for (p, why) in unsolved(subject, *load, postures) {
                    if EXCEPTIONS.iter().any(|(q, _)| *q == p) {
                        continue;
                    }
                    failures.lock().expect("lock").push(format!(
                        "{} {load:?}: plane {} elevation {} rotation {} elbow {}: {why}",
                        subject.name, p.0, p.1, p.2, p.3
                    ));
                }
            });
        }
    });
    let mut failures = failures.into_inner().expect("lock");
    failures.sort();
    assert!(
        failures.is_empty(),
        "{} of {} static holds not solved:\n{}",
        failures.len(),
        postures.len() * 4,
        failures.join("\n")
    );
}

/// The GH contact force [N] of the static hold of each posture of `walk` (None where not
/// solved), for `subject` with `load` at ϑ = 1.
fn gh_forces(subject: &Subject, load: Load, walk: &[Posture]) -> Vec<Option<f64>> {
    let asset = ModelAsset::default_asset().expect("asset");
    let mut trial = Trial::static_posture(subject.clone(), Posture::hanging(), load);
    trial.params.stability_multiplier = 1.0;
    let mut pipeline = Pipeline::with_asset(trial, asset).expect("pipeline");
    pipeline.parallel = false;
    walk.iter()
        .map(|p| {
            pipeline.set_source(MotionSource::Posture(*p));
            let eval = pipeline.evaluate().expect("evaluate");
            let f = &eval.frames[0];
            f.status.is_solved().then(|| f.gh_contact_n())
        })
        .collect()
}

/// Loads that move like the arm (issue 36 item 4): over a slow abduction (plane 0°) and a slow
/// flexion (plane 90°) walk 0–150° in 1° steps with 2 kg in the hand, elbow straight, the GH
/// contact force of the static holds changes by no more than 3 % of its value plus 5 N per
/// degree, for both mean subjects.
///
/// Not met yet (issue 36 item 4 open; counted 2026-12-25 after the merge with main): 78 steps
/// over the rule (male-mean abduction 24, flexion 16; female-mean 23, 15). The force rises
/// smoothly but steeply from the hanging arm (about 17 N per degree over the first 25° of
/// abduction for the mean male, against the 5–16 N the rule allows at those low values) and
/// falls by up to 44 N per degree past 130°; two are not smooth: the first degree of flexion
/// (231 → 162 N male, 228 → 139 N female: at 0° elevation the plane of elevation is
/// undefined, and the hold at plane 90° differs from the one at plane 0°) and a bump at 67°
/// of flexion (1024 → 1081 → 1021 N male, 930 → 880 N female). Run with `--ignored` to see
/// every step.
#[test]
#[ignore = "issue 36 item 4: the force's rise from the hanging arm is steeper than 3 % + 5 N per degree"]
fn gh_force_is_smooth_over_slow_abduction_and_flexion_walks() {
    let mut failures = Vec::new();
    for name in ["male-mean", "female-mean"] {
        let subject = Subject::preset(name).expect("preset");
        for (what, plane) in [("abduction", 0.0), ("flexion", 90.0)] {
            let walk: Vec<Posture> = (0..=150)
                .map(|e| Posture::from_degrees(plane, e as f64, 0.0, 0.0, 0.0, 0.0).expect("range"))
                .collect();
            let forces = gh_forces(&subject, Load::Kg(2.0), &walk);
            for (e, f) in forces.iter().enumerate() {
                if f.is_none() {
                    failures.push(format!("{name} {what} {e}°: not solved"));
                }
            }
            for (e, w) in forces.windows(2).enumerate() {
                let (Some(a), Some(b)) = (w[0], w[1]) else {
                    continue;
                };
                let allowed = 0.03 * a + 5.0;
                if (b - a).abs() > allowed {
                    failures.push(format!(
                        "{name} {what} {e}→{}°: GH force {a:.0} → {b:.0} N (step {:.0} N over \
                         the allowed {allowed:.0} N)",
                        e + 1,
                        (b - a).abs()
                    ));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
