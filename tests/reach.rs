//! Reach synthesis: inverse kinematics over the study grid, timing, errors, TRC round trip.

use shoulderlab::model::asset::{Bone, ModelAsset};
use shoulderlab::model::geometry::Model;
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{
    dissertation_targets, synthesize_reach, Phase, ReachError, ReachTiming, Target,
    DISSERTATION_LOADS_PCT,
};
use shoulderlab::motion::trc::{read_trc, write_trc};
use shoulderlab::motion::MarkerData;

fn model_for(subject: &Subject) -> Model {
    let asset = ModelAsset::default_asset().expect("asset");
    let scale = subject.scale_factor(&asset);
    Model::new(asset, scale)
}

#[test]
fn grid_has_78_unique_reaches() {
    let targets = dissertation_targets();
    assert_eq!(targets.len(), 26);
    assert_eq!(targets.len() * DISSERTATION_LOADS_PCT.len(), 78);
    assert!(!targets
        .iter()
        .any(|t| t.elevation_deg == 0.0 && t.azimuth_deg <= 0.0));
}

/// The hand is within 1 mm of the target during the whole hold, for every reach of the study
/// grid and every preset subject (the load does not change the kinematics).
#[test]
fn hand_on_target_during_hold_for_every_reach_and_subject() {
    let trials = grid_trials();
    let subjects: std::collections::BTreeSet<&str> =
        trials.iter().map(|(s, ..)| s.name.as_str()).collect();
    assert!(subjects.len() >= 2);
    let mut f = Vec::new();
    for (subject, target, _, trial) in trials {
        let grip = &trial.motion.landmarks["grip"];
        let worst = trial
            .phases
            .iter()
            .zip(grip)
            .filter(|(p, _)| **p == Phase::Hold)
            .map(|(_, g)| (g - trial.target_point).norm())
            .fold(0.0, f64::max);
        if worst > 1e-3 {
            f.push(format!(
                "{}: {target:?}: hand {worst} m from the target",
                subject.name
            ));
        }
    }
    assert!(f.is_empty(), "{} failures:\n{}", f.len(), f.join("\n"));
}

#[test]
fn timing_phases_and_frames() {
    let model = model_for(&Subject::male_mean());
    let t = Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let trial = synthesize_reach(&model, &t, &ReachTiming::default()).expect("reachable");
    assert_eq!(trial.motion.len(), 175);
    assert_eq!(trial.motion.sample_rate_hz, 25.0);
    let count = |p: Phase| trial.phases.iter().filter(|x| **x == p).count();
    assert_eq!(count(Phase::RestBefore), 13); // t = 0 … 0.48 s
    assert_eq!(count(Phase::Reach), 37);
    assert_eq!(count(Phase::Hold), 75);
    assert_eq!(count(Phase::Return), 38);
    // The hand starts and ends at home and moves smoothly in between.
    let grip = &trial.motion.landmarks["grip"];
    assert!((grip[0] - trial.home_point).norm() < 1e-6);
    assert!((grip[174] - trial.home_point).norm() < 1e-6);
    for w in grip.windows(2) {
        assert!(
            (w[1] - w[0]).norm() < 0.06,
            "a jump of {} m between frames",
            (w[1] - w[0]).norm()
        );
    }
    // Landmarks present for the later stages.
    for n in [
        "IJ", "C7", "L5S1", "SCJ", "AC", "HHC", "EJC", "WJC", "grip", "MCP2", "MCP5",
    ] {
        assert_eq!(trial.motion.landmarks[n].len(), 175, "{n}");
    }
    // At 100 % the arm is (nearly) straight or the torso leans as far as it may.
    let full = synthesize_reach(
        &model,
        &Target {
            distance_pct: 100.0,
            ..t
        },
        &ReachTiming::default(),
    )
    .expect("100 % reachable");
    let hold = full.postures[100];
    assert!(
        hold.elbow_flexion.to_degrees() < 10.0 || full.torso_lean.to_degrees() > 44.0,
        "{hold:?}"
    );
    let gh = {
        let (poses, _, _) = model.pose(&hold);
        poses.get(Bone::Humerus).origin
    };
    assert!(gh.z > 0.3, "the shoulder stays above the seat");
}

/// A target straight overhead is one point whatever azimuth it is given (its direction's
/// horizontal part is cos 90° ≈ 6e-17 times the azimuth's direction): the same d_max and the
/// same hold for every azimuth (before, azimuth 0° reached it leaning back 6.9° and 135° found
/// no posture).
#[test]
fn a_target_straight_overhead_is_the_same_whatever_its_azimuth() {
    use shoulderlab::motion::reach::hold_posture;
    let model = model_for(&Subject::male_mean());
    let at = |azimuth_deg: f64| {
        hold_posture(
            &model,
            &Target {
                azimuth_deg,
                elevation_deg: 90.0,
                distance_pct: 50.0,
            },
        )
    };
    let forward = at(0.0).expect("reachable straight ahead");
    for a in [-90.0, 45.0, 90.0, 135.0, 180.0] {
        let h = at(a).unwrap_or_else(|e| panic!("azimuth {a}: {e}"));
        let (p, q) = (&h.posture, &forward.posture);
        assert!(
            (h.d_max_m - forward.d_max_m).abs() < 1e-9,
            "azimuth {a}: d_max"
        );
        assert!(
            (p.humerus.to_rot() - q.humerus.to_rot()).norm() < 1e-6
                && (p.elbow_flexion - q.elbow_flexion).abs() < 1e-6
                && (p.torso_flexion - q.torso_flexion).abs() < 1e-6
                && p.torso_azimuth == q.torso_azimuth
                && p.torso_twist.abs() < 1e-9,
            "azimuth {a}: {p:?} vs {q:?}"
        );
    }
}

#[test]
fn unreachable_and_bad_targets_are_clear_errors() {
    let model = model_for(&Subject::female_mean());
    let e = synthesize_reach(
        &model,
        &Target {
            azimuth_deg: 45.0,
            elevation_deg: 35.0,
            distance_pct: 110.0,
        },
        &ReachTiming::default(),
    )
    .expect_err("110 % is beyond reach");
    assert!(
        matches!(
            e,
            ReachError::BadTarget {
                field: "distance",
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("maximum reach"), "{e}");
    let e = synthesize_reach(
        &model,
        &Target {
            azimuth_deg: f64::NAN,
            elevation_deg: 35.0,
            distance_pct: 50.0,
        },
        &ReachTiming::default(),
    )
    .expect_err("NaN azimuth");
    assert!(e.to_string().contains("azimuth"));
    let bad_timing = ReachTiming {
        total_s: 2.0,
        ..ReachTiming::default()
    };
    let e = synthesize_reach(
        &model,
        &Target {
            azimuth_deg: 0.0,
            elevation_deg: 35.0,
            distance_pct: 50.0,
        },
        &bad_timing,
    )
    .expect_err("too short");
    assert!(e.to_string().contains("total_s"));
    // Straight behind at seat height no distance is within reach: the error says so, and
    // not "0.000 m … lower the distance".
    let e = synthesize_reach(
        &model,
        &Target {
            azimuth_deg: 180.0,
            elevation_deg: 0.0,
            distance_pct: 85.0,
        },
        &ReachTiming::default(),
    )
    .expect_err("no point of the line is within reach");
    assert!(matches!(e, ReachError::LineOutOfReach { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.contains("azimuth 180°, elevation 0°")
            && text.contains("choose another azimuth or elevation")
            && !text.contains("0.000 m")
            && !text.contains("lower the distance"),
        "{text}"
    );
}

#[test]
fn synthesized_trial_round_trips_through_trc() {
    let model = model_for(&Subject::male_mean());
    let t = Target {
        azimuth_deg: 45.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let trial = synthesize_reach(&model, &t, &ReachTiming::default()).expect("reachable");
    let dir = std::env::temp_dir().join(format!("shoulderlab-reach-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let path = dir.join("reach.trc");
    let written = MarkerData::from(&trial.motion);
    write_trc(&written, &path).expect("write");
    let back = read_trc(&path).expect("read");
    assert_eq!(back.times_s.len(), written.times_s.len());
    for (name, traj) in &written.markers {
        let b = &back.markers[name];
        for (x, y) in traj.iter().zip(b) {
            let (x, y) = (x.expect("complete"), y.expect("complete"));
            assert!((x - y).norm() < 1e-12, "{name}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Synthesize → write TRC → read TRC → identical torques (to file precision).
#[test]
fn synthesized_and_reread_trials_give_identical_torques() {
    use shoulderlab::dynamics::{inverse_dynamics, DynamicsOptions, HandForce};
    use shoulderlab::motion::{load_motion_file, LandmarkMap, DEFAULT_MAX_GAP_FRAMES};
    let subject = Subject::female_mean();
    let model = model_for(&subject);
    let t = Target {
        azimuth_deg: 90.0,
        elevation_deg: 35.0,
        distance_pct: 60.0,
    };
    let trial = synthesize_reach(&model, &t, &ReachTiming::default()).expect("reachable");
    let dir = std::env::temp_dir().join(format!("shoulderlab-torque-rt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let path = dir.join("reach.trc");
    write_trc(&MarkerData::from(&trial.motion), &path).expect("write");
    let loaded = load_motion_file(&path, &LandmarkMap::default(), DEFAULT_MAX_GAP_FRAMES)
        .expect("read back");
    assert!(loaded.gaps.is_empty());
    let opts = DynamicsOptions::default();
    let a =
        inverse_dynamics(&trial.motion, &subject, 2.0, HandForce::ZERO, &opts).expect("dynamics");
    let b =
        inverse_dynamics(&loaded.motion, &subject, 2.0, HandForce::ZERO, &opts).expect("dynamics");
    for (x, y) in a.dynamic_loads.iter().zip(&b.dynamic_loads) {
        assert!((x.shoulder.moment_lab - y.shoulder.moment_lab).norm() < 1e-9);
        assert!((x.shoulder.force_lab - y.shoulder.force_lab).norm() < 1e-9);
        assert!((x.elbow_flexion_torque_nm - y.elbow_flexion_torque_nm).abs() < 1e-9);
    }
    assert!((a.dynamic_summary.mean_nm - b.dynamic_summary.mean_nm).abs() < 1e-9);
    let _ = std::fs::remove_dir_all(&dir);
}

/// One synthesized grid reach: the subject, the target, its scaled model and the trial.
type GridTrial = (
    Subject,
    Target,
    Model,
    shoulderlab::motion::reach::SynthesizedTrial,
);

/// Every (subject preset, target) of the study grid, synthesized once for all the tests of this
/// file (in parallel on 2 threads, the first time it is asked for).
fn grid_trials() -> &'static [GridTrial] {
    static GRID: std::sync::OnceLock<Vec<GridTrial>> = std::sync::OnceLock::new();
    GRID.get_or_init(synthesize_grid)
}

fn synthesize_grid() -> Vec<GridTrial> {
    let jobs: Vec<(Subject, Target)> = Subject::PRESETS
        .iter()
        .filter_map(|n| Subject::preset(n))
        .flat_map(|s| {
            dissertation_targets()
                .into_iter()
                .map(move |t| (s.clone(), t))
        })
        .collect();
    let out = std::sync::Mutex::new(Vec::new());
    let next = std::sync::atomic::AtomicUsize::new(0);
    std::thread::scope(|scope| {
        for _ in 0..2 {
            scope.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some((subject, target)) = jobs.get(i) else {
                    break;
                };
                let model = model_for(subject);
                let trial = synthesize_reach(&model, target, &ReachTiming::default())
                    .unwrap_or_else(|e| panic!("{}: {target:?}: {e}", subject.name));
                out.lock()
                    .expect("lock")
                    .push((subject.clone(), *target, model, trial));
            });
        }
    });
    out.into_inner().expect("lock")
}

/// Issue 14 acceptance over the 26 grid targets × every subject preset (the load does not
/// change the kinematics): no jumps (for every bone the angle of the relative rotation between
/// consecutive frames stays under 2.5 × its mean over the reach phase + 1°), the hold elbow at
/// or above the comfortable minimum for D ≤ 85 %, and every posture inside the joint ranges
/// (elbow, humeral axial rotation −70…90°, torso lean and twist; docs/model.md §2.3).
#[test]
fn grid_reaches_are_smooth_comfortable_and_in_range() {
    use shoulderlab::motion::reach::{axial_rotation, within_ranges, COMFORT_ELBOW_MIN_DEG};
    let mut failures = Vec::new();
    let mut worst_ratio: f64 = 0.0;
    for (subject, t, model, trial) in grid_trials() {
        let who = format!(
            "{} A{} E{} D{}",
            subject.name, t.azimuth_deg, t.elevation_deg, t.distance_pct
        );
        let poses: Vec<_> = trial.postures.iter().map(|p| model.pose(p).0).collect();
        for bone in [Bone::Thorax, Bone::Humerus, Bone::Forearm, Bone::Hand] {
            let ang = shoulderlab::motion::reach::bone_turns_deg(&poses, bone);
            let reach: Vec<f64> = ang
                .iter()
                .zip(&trial.phases[1..])
                .filter(|(_, p)| **p == Phase::Reach)
                .map(|(a, _)| *a)
                .collect();
            let mean = reach.iter().sum::<f64>() / reach.len() as f64;
            let max = ang.iter().copied().fold(0.0, f64::max);
            worst_ratio = worst_ratio.max((max - 1.0) / mean.max(1e-12));
            if max >= 2.5 * mean + 1.0 {
                failures.push(format!(
                    "{who}: {bone:?} turns {max:.2}° in one frame (mean {mean:.2}°)"
                ));
            }
        }
        let hold = trial.postures[trial
            .phases
            .iter()
            .position(|p| *p == Phase::Hold)
            .expect("hold")];
        if t.distance_pct <= 85.0 && hold.elbow_flexion.to_degrees() < COMFORT_ELBOW_MIN_DEG - 1e-6
        {
            failures.push(format!(
                "{who}: hold elbow {:.2}°",
                hold.elbow_flexion.to_degrees()
            ));
        }
        for (i, p) in trial.postures.iter().enumerate() {
            if let Err((field, v)) = within_ranges(p) {
                failures.push(format!("{who}: frame {i}: {field} {v:.2}°"));
            }
            let rot = axial_rotation(p).to_degrees();
            if !(-70.0..=90.0).contains(&rot) {
                failures.push(format!("{who}: frame {i}: axial rotation {rot:.2}°"));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!("largest (frame rotation − 1°) / mean reach rotation: {worst_ratio:.2}");
}

/// Issue 36 item 6: the synthesized reach's joint speeds are continuous: for every bone, no
/// frame-to-frame change of its angular speed (the change of its per-frame turn) is larger
/// than its mean speed over the reach phase, over the 26 grid targets × every preset.
#[test]
fn grid_reach_speeds_are_continuous() {
    let mut failures = Vec::new();
    let mut worst = (0.0f64, String::new());
    for (subject, t, model, trial) in grid_trials() {
        let poses: Vec<_> = trial.postures.iter().map(|p| model.pose(p).0).collect();
        for bone in [Bone::Thorax, Bone::Humerus, Bone::Forearm, Bone::Hand] {
            let ang = shoulderlab::motion::reach::bone_turns_deg(&poses, bone);
            let reach: Vec<f64> = ang
                .iter()
                .zip(&trial.phases[1..])
                .filter(|(_, p)| **p == Phase::Reach)
                .map(|(a, _)| *a)
                .collect();
            let mean = reach.iter().sum::<f64>() / reach.len() as f64;
            if mean < 1e-6 {
                continue;
            }
            let (k, change) = ang
                .windows(2)
                .enumerate()
                .map(|(k, w)| (k, (w[1] - w[0]).abs()))
                .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            if change / mean > worst.0 {
                worst = (
                    change / mean,
                    format!(
                        "{} A{} E{} D{} {bone:?} frame {}: {:.2}° → {:.2}° (mean {mean:.2}°)",
                        subject.name,
                        t.azimuth_deg,
                        t.elevation_deg,
                        t.distance_pct,
                        k + 1,
                        ang[k],
                        ang[k + 1]
                    ),
                );
            }
            if change > mean {
                failures.push(format!(
                    "{} A{} E{} D{}: {bone:?} speed changes by {change:.2}° per frame at frame {} \
                     (turns {:.2}° → {:.2}°; mean {mean:.2}°)",
                    subject.name,
                    t.azimuth_deg,
                    t.elevation_deg,
                    t.distance_pct,
                    k + 1,
                    ang[k],
                    ang[k + 1]
                ));
            }
        }
    }
    eprintln!(
        "largest speed change / mean speed: {:.2} ({})",
        worst.0, worst.1
    );
    assert!(
        failures.is_empty(),
        "{} bones of {} reaches change speed abruptly:\n{}",
        failures.len(),
        grid_trials().len(),
        failures.join("\n")
    );
}

/// The peak dynamic shoulder torque of every grid trial (26 targets × 3 loads × every preset)
/// stays within 1.25 × its static peak (a self-paced reach; issue 14).
#[test]
fn dynamic_peak_within_a_quarter_of_the_static_peak() {
    use shoulderlab::pipeline::{Load, Pipeline, Trial};
    let mut failures = Vec::new();
    for name in Subject::PRESETS {
        let subject = Subject::preset(name).expect("preset");
        for t in dissertation_targets() {
            let mut pipe = Pipeline::new(Trial::reach(
                subject.clone(),
                t,
                Load::PercentOfStrength(0.0),
            ))
            .expect("pipeline");
            for pct in DISSERTATION_LOADS_PCT {
                pipe.set_load(Load::PercentOfStrength(pct));
                let (id, _) = pipe.dynamics().expect("dynamics");
                let (d, s) = (id.dynamic_summary.max_nm, id.static_summary.max_nm);
                if d > 1.25 * s {
                    failures.push(format!(
                        "{name} {t:?} load {pct} %: dynamic {d:.2} N·m, static {s:.2} N·m"
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// A hold solved on its own equals the same hold inside a trial (path independence: the reach
/// envelope relies on it), and the trial at 100 % of d_max reaches with a nearly straight elbow.
#[test]
fn hold_is_path_independent_and_d_max_is_a_straight_arm() {
    use shoulderlab::motion::reach::reach_posture;
    let model = model_for(&Subject::male_mean());
    for t in dissertation_targets() {
        let trial = synthesize_reach(&model, &t, &ReachTiming::default()).expect("trial");
        let alone = reach_posture(&model, &trial.target_point)
            .expect("hold")
            .posture;
        let hold = trial.postures[100];
        assert_eq!(trial.phases[100], Phase::Hold);
        assert_eq!(alone, hold, "{t:?}");
        let full = Target {
            distance_pct: 100.0,
            ..t
        };
        let trial = synthesize_reach(&model, &full, &ReachTiming::default())
            .unwrap_or_else(|e| panic!("{full:?}: {e}"));
        let elbow = trial.postures[100].elbow_flexion.to_degrees();
        // d_max is the straight arm's reach at the best of 10 leans (0, 5°, … 45°); the hold's
        // lean is continuous, so between two of them the elbow may stay a little bent.
        assert!(elbow < 10.0, "{full:?}: elbow {elbow}° at d_max");
    }
}

/// The torso twist of D58 with the elevation fade of D59: the azimuth beyond ±90° (up to 40°)
/// in full up to 65° of elevation, then × cos E / cos 65°, to 0 straight overhead; none in
/// front or to the side; continuous in the elevation.
#[test]
fn torso_twist_turns_in_full_up_to_65_degrees_and_fades_to_none_overhead() {
    use shoulderlab::motion::reach::lean::torso_twist;
    let at = |a: f64, e: f64| {
        let t = Target {
            azimuth_deg: a,
            elevation_deg: e,
            distance_pct: 100.0,
        };
        torso_twist(&t.direction()).to_degrees()
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
    assert!(close(at(120.0, 0.0), 30.0));
    assert!(close(at(120.0, 35.0), 30.0));
    assert!(close(at(120.0, 65.0), 30.0));
    let fade = 70f64.to_radians().cos() / 65f64.to_radians().cos();
    assert!(close(at(120.0, 70.0), 30.0 * fade), "{}", at(120.0, 70.0));
    assert!(at(120.0, 90.0).abs() < 1e-9);
    assert!(close(at(-150.0, 20.0), -40.0));
    assert!(close(at(100.0, 10.0), 10.0));
    for a in [0.0, 45.0, 90.0, -90.0] {
        assert!(at(a, 30.0).abs() < 1e-12, "azimuth {a}");
    }
    // Continuous in the elevation across the start of the fade.
    assert!((at(150.0, 65.0 - 1e-6) - at(150.0, 65.0 + 1e-6)).abs() < 1e-4);
}
