//! The whole pipeline: equilibrium of every solved frame over the study grid, nested feasible
//! sets in ϑ, infeasible frames, caching, parallel = serial, determinism of study rows.

use shoulderlab::equilibrium::{assemble, glenoid_frame, ExternalLoads, GH, STAB};
use shoulderlab::model::asset::N_ELEMENTS;
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{dissertation_targets, Target, DISSERTATION_LOADS_PCT};
use shoulderlab::pipeline::{Evaluation, Load, Pipeline, Trial};
use shoulderlab::solve::SolveStatus;

fn forward() -> Target {
    Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    }
}

/// Re-assemble a frame's system and check the solution against it: ‖A x − b‖ ≤ 1e-6 relative,
/// bounds to 1e-9, stability coefficients ≥ 0, GH force inside the cone.
fn check_frame(p: &Pipeline, eval: &Evaluation, i: usize) -> Result<(), String> {
    let f = &eval.frames[i];
    if !f.status.is_solved() {
        return Ok(());
    }
    let l = &eval.dynamics.dynamic_loads[i];
    let ext = ExternalLoads {
        shoulder_force: l.shoulder.force_lab,
        shoulder_moment: l.shoulder.moment_lab,
        elbow_flexion_torque: l.elbow_flexion_torque_nm,
    };
    let prob = assemble(p.model(), &eval.geometry[i], &ext, &p.trial().params);
    let x = nalgebra::DVector::from_vec(f.x.clone());
    let (_, rel) = prob.residual(&x);
    if rel > 1e-6 {
        return Err(format!("frame {i}: relative residual {rel}"));
    }
    for (j, v) in f.x.iter().enumerate() {
        if *v < prob.lower[j] - 1e-9 || *v > prob.upper[j] + 1e-9 {
            return Err(format!(
                "frame {i}: unknown {j} = {v} outside [{}, {}]",
                prob.lower[j], prob.upper[j]
            ));
        }
    }
    let c: Vec<f64> = f.x[STAB..STAB + 8].to_vec();
    if c.iter().any(|v| *v < -1e-9) {
        return Err(format!("frame {i}: negative stability coefficient {c:?}"));
    }
    // The head's force on the glenoid J = −G equals Σ c_j S_j with c ≥ 0: inside the cone.
    let s = glenoid_frame(
        p.model(),
        &eval.geometry[i],
        p.trial().params.stability_multiplier,
    )
    .directions;
    let j = -nalgebra::Vector3::new(f.x[GH], f.x[GH + 1], f.x[GH + 2]);
    let cone: nalgebra::Vector3<f64> = s.iter().zip(&c).map(|(sj, cj)| sj * *cj).sum();
    if (j - cone).norm() > 1e-6 * (1.0 + j.norm()) {
        return Err(format!(
            "frame {i}: GH force {j:?} not the cone combination {cone:?}"
        ));
    }
    Ok(())
}

/// The 78-reach grid for both mean subjects at ϑ = 1.0: every frame is solved (issue 14 item 4;
/// docs/model.md §11.1 item 4) and re-checked against its re-assembled system.
#[test]
fn every_frame_of_the_study_grid_is_solved_and_in_equilibrium() {
    let subjects = [Subject::male_mean(), Subject::female_mean()];
    let mut failures = Vec::new();
    let mut solved = 0usize;
    let mut unsolved = 0usize;
    for subject in &subjects {
        for target in dissertation_targets() {
            let mut p = Pipeline::new(Trial::reach(
                subject.clone(),
                target,
                Load::PercentOfStrength(0.0),
            ))
            .expect("pipeline");
            assert_eq!(p.trial().params.stability_multiplier, 1.0);
            for pct in DISSERTATION_LOADS_PCT {
                p.set_load(Load::PercentOfStrength(pct));
                let eval = p.evaluate().expect("evaluates");
                for (i, f) in eval.frames.iter().enumerate() {
                    if f.status.is_solved() {
                        solved += 1;
                    } else {
                        unsolved += 1;
                        failures.push(format!(
                            "{} {target:?} {pct}%: frame {i} not solved ({:?}, rows {:?})",
                            subject.name, f.status, f.infeasible_rows
                        ));
                        if f.infeasible_rows.is_empty() && f.status == SolveStatus::Infeasible {
                            failures.push(format!(
                                "{} {target:?} {pct}%: frame {i} infeasible without rows",
                                subject.name
                            ));
                        }
                    }
                    if let Err(e) = check_frame(&p, &eval, i) {
                        failures.push(format!("{} {target:?} {pct}%: {e}", subject.name));
                    }
                }
            }
        }
    }
    eprintln!("{solved} frames solved, {unsolved} not solved");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(solved, 2 * 78 * 175);
}

/// Lowering ϑ shrinks the feasible set: the optimal objective can only rise.
#[test]
fn lowering_theta_never_lowers_the_objective() {
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    ))
    .expect("pipeline");
    let mut previous: Option<Vec<f64>> = None;
    for theta in [1.0, 0.8, 0.6, 0.4] {
        let mut params = p.trial().params.clone();
        params.stability_multiplier = theta;
        p.set_params(params).expect("valid");
        let eval = p.evaluate().expect("evaluates");
        let obj: Vec<f64> = eval
            .frames
            .iter()
            .map(|f| {
                if f.status.is_solved() {
                    (0..N_ELEMENTS)
                        .map(|k| (f.x[k] / p.model().elements[k].pcsa_cm2).powi(3))
                        .sum()
                } else {
                    f64::INFINITY
                }
            })
            .collect();
        if let Some(prev) = &previous {
            for (i, (a, b)) in prev.iter().zip(&obj).enumerate() {
                assert!(
                    *b >= *a * (1.0 - 1e-6) - 1e-9,
                    "frame {i}: objective fell from {a} to {b} at ϑ = {theta}"
                );
            }
        }
        previous = Some(obj);
    }
}

#[test]
fn infeasible_frames_are_reported_and_the_trial_goes_on() {
    // The heaviest load (of 14, 12, … kg) at which some frames solve and others cannot.
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::Kg(14.0),
    ))
    .expect("pipeline");
    let mut eval = p.evaluate().expect("evaluates");
    for kg in [12.0, 10.0, 8.0, 6.0] {
        if eval.frames.iter().any(|f| f.status.is_solved()) {
            break;
        }
        p.set_load(Load::Kg(kg));
        eval = p.evaluate().expect("evaluates");
    }
    let bad: Vec<_> = eval
        .frames
        .iter()
        .filter(|f| !f.status.is_solved())
        .collect();
    let good = eval.frames.len() - bad.len();
    assert!(
        !bad.is_empty() && good > 0,
        "{} infeasible, {good} solved",
        bad.len()
    );
    for f in &bad {
        assert_eq!(f.status, SolveStatus::Infeasible);
        assert!(
            !f.infeasible_rows.is_empty(),
            "an infeasible frame names its rows"
        );
    }
    assert_eq!(eval.summary.infeasible_frames, bad.len());
    for (i, f) in eval.frames.iter().enumerate() {
        if f.status.is_solved() {
            check_frame(&p, &eval, i).expect("solved frames hold");
        }
    }
}

#[test]
fn caches_rerun_only_what_changed() {
    let mut p = Pipeline::new(Trial::reach(
        Subject::female_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    ))
    .expect("pipeline");
    assert_eq!(p.cached(), (false, false, false));
    let a = p.evaluate().expect("evaluates");
    assert_eq!(p.cached(), (true, true, true));
    let mut params = p.trial().params.clone();
    params.stability_multiplier = 0.5;
    p.set_params(params).expect("valid");
    assert_eq!(p.cached(), (true, true, false), "ϑ re-runs only the solve");
    let b = p.evaluate().expect("evaluates");
    assert_ne!(a.frames[100].x, b.frames[100].x, "ϑ changes the forces");
    p.set_load(Load::PercentOfStrength(50.0));
    assert_eq!(
        p.cached(),
        (true, false, false),
        "the load re-runs dynamics and the solve"
    );
    let c = p.evaluate().expect("evaluates");
    assert!(c.summary.load_kg > b.summary.load_kg);
    let mut bad = p.trial().params.clone();
    bad.stability_multiplier = 1.5;
    assert!(p.set_params(bad).is_err());
}

/// A live view cancels the solve in flight when a slider moves again: cancelling before the
/// evaluation stops it at the first stage; cancelling from another thread stops it within a
/// frame, keeps the finished stages cached and nothing half-solved, and the next evaluation
/// (with a fresh progress) gives the same frames as a pipeline that was never cancelled.
#[test]
fn an_evaluation_is_cancelled_at_its_next_frame_and_leaves_no_half_solved_stage() {
    use shoulderlab::pipeline::{PipelineError, Progress};
    use shoulderlab::solve::SolverKind;
    let trial = Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    );
    let mut p = Pipeline::new(trial.clone()).expect("pipeline");
    p.progress.cancel();
    assert!(matches!(p.evaluate(), Err(PipelineError::Cancelled)));
    assert_eq!(p.cached(), (false, false, false));
    assert_eq!(p.progress.frames(), (0, 0));

    // Cancel from another thread once the first frame is solved. Serial Clarabel (a few ms a
    // frame) leaves the watcher hundreds of milliseconds to see it before the trial is done.
    p.progress = Progress::new();
    p.parallel = false;
    p.solve_options.solver = SolverKind::Clarabel;
    let watcher = p.progress.clone();
    let handle = std::thread::spawn(move || loop {
        if watcher.frames().0 >= 1 {
            watcher.cancel();
            return watcher.frames();
        }
        std::thread::yield_now();
    });
    let r = p.evaluate();
    let seen = handle.join().expect("watcher");
    assert!(matches!(r, Err(PipelineError::Cancelled)), "{:?}", r.err());
    let (done, total) = p.progress.frames();
    assert_eq!(total, 175);
    assert!(
        done >= seen.0 && done < total,
        "stopped after {done} of {total} frames (the watcher saw {seen:?})"
    );
    assert_eq!(
        p.cached(),
        (true, true, false),
        "finished stages stay, no half solve"
    );

    p.progress = Progress::new();
    p.solve_options.solver = SolverKind::Fast;
    let again = p.evaluate().expect("evaluates");
    assert_eq!(p.progress.frames(), (175, 175));
    let fresh = Pipeline::new(trial)
        .expect("pipeline")
        .evaluate()
        .expect("evaluates");
    for (a, b) in again.frames.iter().zip(&fresh.frames) {
        assert_eq!(a.x, b.x);
    }
}

/// The browser's solver worker evaluates in slices (a frame budget): each slice pauses with
/// what it did kept (the geometry frame by frame, the solve in whole chunks), the next goes on
/// from there, and the result is the unsliced one bit for bit. A change of ϑ between slices
/// drops the paused solve's frames, not the finished geometry.
#[test]
fn a_budgeted_evaluation_pauses_goes_on_and_equals_the_whole_one() {
    use shoulderlab::pipeline::{PipelineError, Progress};
    let trial = Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    );
    let whole = Pipeline::new(trial.clone())
        .expect("pipeline")
        .evaluate()
        .expect("evaluates");
    let mut p = Pipeline::new(trial.clone()).expect("pipeline");
    p.progress = Progress::new();
    let (mut slices, mut last_done) = (0, 0);
    let sliced = loop {
        p.progress.set_budget(40);
        slices += 1;
        assert!(slices < 100, "no end after {slices} slices");
        match p.evaluate() {
            Ok(e) => break e,
            Err(PipelineError::Paused) => {
                let (done, total) = p.progress.frames();
                assert!(
                    done >= last_done,
                    "progress goes on: {done} after {last_done}"
                );
                assert!(done % 16 == 0 || done == total, "whole chunks: {done}");
                last_done = done;
            }
            Err(e) => panic!("{e}"),
        }
    };
    // 175 frames of geometry and 175 solved, 40 a slice (the solve may go on to the end of its
    // chunk of 16, so up to 55): at least 7 slices.
    assert!(slices >= 7, "{slices} slices");
    assert_eq!(p.progress.frames(), (175, 175));
    for (a, b) in sliced.frames.iter().zip(&whole.frames) {
        assert_eq!(a.x, b.x);
        assert_eq!(a.nmfp, b.nmfp);
    }
    assert_eq!(sliced.frames.len(), whole.frames.len());
    assert_eq!(
        shoulderlab::export::frames_csv(&sliced),
        shoulderlab::export::frames_csv(&whole)
    );

    // Pause in the middle of the solve, then change ϑ: the geometry stays, the solve restarts.
    let mut q = Pipeline::new(trial.clone()).expect("pipeline");
    q.progress.set_budget(175 + 32);
    assert!(matches!(q.evaluate(), Err(PipelineError::Paused)));
    assert_eq!(q.cached(), (true, true, false));
    assert!(q.progress.frames().0 >= 32, "{:?}", q.progress.frames());
    let mut params = trial.params.clone();
    params.stability_multiplier = 0.7;
    q.set_params(params.clone()).expect("params");
    q.progress.set_budget(0);
    let changed = q.evaluate().expect("evaluates");
    let mut fresh_trial = trial;
    fresh_trial.params = params;
    let fresh = Pipeline::new(fresh_trial)
        .expect("pipeline")
        .evaluate()
        .expect("evaluates");
    for (a, b) in changed.frames.iter().zip(&fresh.frames) {
        assert_eq!(a.x, b.x);
    }
}

#[test]
fn parallel_equals_serial_bit_for_bit_and_rows_are_deterministic() {
    let trial = Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    );
    let mut par = Pipeline::new(trial.clone()).expect("pipeline");
    let mut ser = Pipeline::new(trial).expect("pipeline");
    ser.parallel = false;
    let a = par.evaluate().expect("evaluates");
    let b = ser.evaluate().expect("evaluates");
    for (x, y) in a.frames.iter().zip(&b.frames) {
        assert_eq!(x.x, y.x);
        assert_eq!(x.nmfp, y.nmfp);
    }
    let csv_a = shoulderlab::export::frames_csv(&a);
    let csv_b = shoulderlab::export::frames_csv(&b);
    assert_eq!(csv_a, csv_b);
    assert_eq!(shoulderlab::export::study_header().len(), 26 + 2 * 38);
}

#[test]
fn disabling_infraspinatus_makes_loaded_frames_harder() {
    // Dissertation §4: with the infraspinatus removed most loads became infeasible; here the
    // objective rises or frames become infeasible, never the reverse.
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    ))
    .expect("pipeline");
    let base = p.evaluate().expect("evaluates");
    let mut params = p.trial().params.clone();
    params.disabled[23] = true;
    params.disabled[24] = true;
    p.set_params(params).expect("valid");
    let cut = p.evaluate().expect("evaluates");
    for (a, b) in base.frames.iter().zip(&cut.frames) {
        if b.status.is_solved() {
            assert!(b.x[23] == 0.0 && b.x[24] == 0.0);
            assert!(a.status.is_solved());
        }
    }
    assert!(cut.summary.infeasible_frames >= base.summary.infeasible_frames);
}

/// A synthesized trial written to TRC and run as a motion file: the posture angles recovered
/// from the landmarks equal the synthesized ones, and the muscle forces agree.
#[test]
fn motion_file_trial_recovers_postures_and_forces() {
    use shoulderlab::model::asset::ModelAsset;
    use shoulderlab::model::geometry::Model;
    use shoulderlab::motion::postures_from_landmarks;
    use shoulderlab::motion::reach::{synthesize_reach, ReachTiming};
    use shoulderlab::motion::trc::write_trc;
    use shoulderlab::motion::MarkerData;
    use shoulderlab::pipeline::MotionSource;
    let subject = Subject::male_mean();
    let asset = ModelAsset::default_asset().expect("asset");
    let model = Model::new(asset.clone(), subject.scale_factor(&asset));
    let trial = synthesize_reach(&model, &forward(), &ReachTiming::default()).expect("reach");
    let recovered = postures_from_landmarks(&trial.motion).expect("postures");
    for (i, (a, b)) in trial.postures.iter().zip(&recovered).enumerate() {
        if a.elbow_flexion.to_degrees() > 10.0 {
            assert!(
                (a.humerus.to_rot() - b.humerus.to_rot()).norm() < 1e-6,
                "frame {i}: humerus"
            );
        }
        assert!(
            (a.elbow_flexion - b.elbow_flexion).abs() < 1e-6,
            "frame {i}: elbow"
        );
        assert!(
            (a.torso_flexion - b.torso_flexion).abs() < 1e-6,
            "frame {i}: torso"
        );
    }
    let dir = std::env::temp_dir().join(format!("shoulderlab-pipe-file-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let path = dir.join("reach.trc");
    write_trc(&MarkerData::from(&trial.motion), &path).expect("write");
    let mut from_reach =
        Pipeline::new(Trial::reach(subject.clone(), forward(), Load::Kg(2.0))).expect("pipeline");
    let mut file_trial = Trial::reach(subject, forward(), Load::Kg(2.0));
    file_trial.source = MotionSource::File {
        path: path.clone(),
        landmarks: None,
        max_gap_frames: shoulderlab::motion::DEFAULT_MAX_GAP_FRAMES,
        axes: None,
    };
    let mut from_file = Pipeline::new(file_trial).expect("pipeline");
    let a = from_reach.evaluate().expect("reach");
    let b = from_file.evaluate().expect("file");
    assert_eq!(a.frames.len(), b.frames.len());
    let hold = 100;
    for k in 0..N_ELEMENTS {
        let (fa, fb) = (a.frames[hold].x[k], b.frames[hold].x[k]);
        assert!(
            (fa - fb).abs() < 1e-3 * (1.0 + fa.abs()),
            "element {}: {fa} vs {fb}",
            k + 1
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A subject facing another way in the lab is the same subject (D58): the landmarks of a reach
/// behind the body (its torso twisted towards the target) give back the synthesized torso —
/// lean, direction and twist — and the same markers turned 30° about the vertical give the
/// same muscle forces (a file used to lose the thorax's turn, so the arm was posed facing +Y
/// while the loads came from the turned markers).
#[test]
fn a_subject_facing_another_way_in_the_lab_gets_the_same_muscle_forces() {
    use shoulderlab::math::{rot_z, Vec3};
    use shoulderlab::model::asset::ModelAsset;
    use shoulderlab::model::geometry::Model;
    use shoulderlab::motion::postures_from_landmarks;
    use shoulderlab::motion::reach::{synthesize_reach, ReachTiming};
    use shoulderlab::pipeline::MotionSource;
    let subject = Subject::male_mean();
    let asset = ModelAsset::default_asset().expect("asset");
    let model = Model::new(asset.clone(), subject.scale_factor(&asset));
    let behind = Target {
        azimuth_deg: 120.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let trial = synthesize_reach(&model, &behind, &ReachTiming::default()).expect("reach");
    // D58, D59: 30° beyond the frontal plane, in full below 65° of elevation.
    let expected = 30.0;
    assert!(
        (trial.torso_twist.to_degrees() - expected).abs() < 1e-9,
        "twist {}°, expected {expected}°",
        trial.torso_twist.to_degrees()
    );
    let recovered = postures_from_landmarks(&trial.motion).expect("postures");
    for (i, (a, b)) in trial.postures.iter().zip(&recovered).enumerate() {
        let (ta, tb) = (a.torso(), b.torso());
        assert!((ta.lean - tb.lean).abs() < 1e-6, "frame {i}: lean");
        assert!((ta.twist - tb.twist).abs() < 1e-6, "frame {i}: twist");
        if ta.lean > 1e-3 {
            assert!(
                (ta.azimuth - tb.azimuth).abs() < 1e-6,
                "frame {i}: lean direction"
            );
        }
    }
    let run = |motion| {
        let mut t = Trial::reach(subject.clone(), behind, Load::Kg(1.0));
        t.source = MotionSource::Motion(motion);
        Pipeline::new(t)
            .expect("pipeline")
            .evaluate()
            .expect("evaluate")
    };
    let mut turned = trial.motion.clone();
    let r = rot_z(30f64.to_radians());
    for points in turned.landmarks.values_mut() {
        for p in points.iter_mut() {
            *p = r * *p + Vec3::new(0.4, -0.2, 0.0);
        }
    }
    let (a, b) = (run(trial.motion.clone()), run(turned));
    let mut compared = 0;
    for (i, (fa, fb)) in a.frames.iter().zip(&b.frames).enumerate() {
        assert_eq!(fa.status, fb.status, "frame {i}");
        if fa.status != SolveStatus::Solved {
            continue;
        }
        for k in 0..N_ELEMENTS {
            let (xa, xb) = (fa.x[k], fb.x[k]);
            assert!(
                (xa - xb).abs() < 1e-3 * (1.0 + xa.abs()),
                "frame {i}, element {}: {xa} vs {xb}",
                k + 1
            );
        }
        compared += 1;
    }
    assert!(compared > 150, "{compared} frames solved");
}

/// The exertion window (issue 14): a synthesized reach's torque summaries run from lift-off to
/// return (0.5 … 6.5 s: 150 of the 175 frames at 25 Hz), a given window replaces it, and the window travels
/// through the scenario, its run arguments and its share link.
#[test]
fn summaries_run_over_the_exertion_window() {
    use shoulderlab::analysis::exertion::TimeWindow;
    use shoulderlab::scenario::link::{apply_fragment, scenario_to_fragment};
    use shoulderlab::scenario::Scenario;
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        forward(),
        Load::PercentOfStrength(25.0),
    ))
    .expect("pipeline");
    let eval = p.evaluate().expect("evaluates");
    let s = &eval.summary;
    assert_eq!(s.window, TimeWindow::new(0.5, 6.5).expect("window"));
    assert_eq!(s.window_frames, 150);
    let whole = &eval.dynamics.dynamic_summary;
    assert!(s.dynamic.mean_nm > whole.mean_nm, "rest frames excluded");
    assert!(s.dynamic.integrated_nms < whole.integrated_nms);
    // A user window: the hold only.
    let mut trial = p.trial().clone();
    trial.window = Some(TimeWindow::new(2.0, 5.0).expect("window"));
    let mut q = Pipeline::new(trial).expect("pipeline");
    let e2 = q.evaluate().expect("evaluates");
    assert_eq!(e2.summary.window_frames, 76);
    assert!(e2.summary.dynamic.integrated_nms < s.dynamic.integrated_nms);
    // A window outside the motion is an error naming it.
    let mut trial = p.trial().clone();
    trial.window = Some(TimeWindow::new(20.0, 30.0).expect("window"));
    let Err(err) = Pipeline::new(trial).expect("pipeline").evaluate() else {
        panic!("a window outside the motion evaluates");
    };
    assert!(err.to_string().contains("20:30"), "{err}");
    // Scenario, run arguments and link.
    let sc = Scenario {
        window: Some(TimeWindow::new(0.5, 6.5).expect("window")),
        ..Scenario::default()
    };
    let (_, args) = sc.command_args();
    assert!(
        args.windows(2)
            .any(|w| w[0] == "--window" && w[1] == "0.5:6.5"),
        "{args:?}"
    );
    let frag = scenario_to_fragment(&sc);
    assert!(frag.contains("window=0.5%3A6.5"), "{frag}");
    assert_eq!(
        apply_fragment(&Scenario::default(), &frag).expect("link"),
        sc
    );
    assert!(apply_fragment(&Scenario::default(), "window=3:1").is_err());
    assert_eq!(sc.trial().expect("trial").window, sc.window);
}

/// The batch path of `run` (no geometry kept, the evaluation moved out of the pipeline) gives
/// the same results bit for bit as the drawing path, without the geometry; the system of a
/// frame is the same whether its geometry was kept or made again.
#[test]
fn a_lean_evaluation_equals_the_full_one_without_its_geometry() {
    let trial = || {
        Trial::reach(
            Subject::preset("female-mean").expect("preset"),
            forward(),
            Load::PercentOfStrength(25.0),
        )
    };
    let mut full = Pipeline::new(trial()).expect("pipeline");
    let a = full.evaluate().expect("evaluate");
    let mut lean = Pipeline::new(trial()).expect("pipeline");
    lean.keep_geometry = false;
    let sys_lean = lean.system(80).expect("system").expect("frame 81");
    let sys_full = full.system(80).expect("system").expect("frame 81");
    assert_eq!(format!("{sys_lean:?}"), format!("{sys_full:?}"));
    let b = lean.take_evaluation().expect("evaluate");
    assert_eq!(a.geometry.len(), 175);
    assert!(b.geometry.is_empty(), "no geometry kept");
    assert_eq!(a.frames.len(), b.frames.len());
    for (x, y) in a.frames.iter().zip(&b.frames) {
        assert_eq!(x.status, y.status);
        assert_eq!(
            x.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            y.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
    assert_eq!(format!("{:?}", a.summary), format!("{:?}", b.summary));
    assert_eq!(a.postures, b.postures);
    // Taken out, the caches are empty: the next evaluation runs every stage again, the same.
    assert_eq!(lean.cached(), (false, false, false));
    let c = lean.evaluate().expect("again");
    assert_eq!(format!("{:?}", c.summary), format!("{:?}", b.summary));
}

#[test]
fn a_window_evaluated_alone_equals_the_same_frames_of_the_whole_trial() {
    let trial = || {
        Trial::reach(
            Subject::preset("male-mean").expect("preset"),
            forward(),
            Load::PercentOfStrength(50.0),
        )
    };
    let mut whole = Pipeline::new(trial()).expect("pipeline");
    let all = whole.evaluate().expect("evaluate");
    let chunk = whole.warm_start_chunk;
    // Frame 90 (the hold) and a window across a chunk boundary, on a fresh pipeline each.
    for frames in [90..91, 30..50, 170..500] {
        let mut p = Pipeline::new(trial()).expect("pipeline");
        let w = p.evaluate_frames(frames.clone()).expect("window");
        let e = &w.evaluation;
        let n = e.times_s.len();
        assert_eq!(w.trial_frames, 175);
        assert_eq!(w.first % chunk, 0, "{frames:?}: starts a warm-start chunk");
        assert!(w.first <= frames.start.min(174), "{frames:?}");
        assert!(w.first + n >= frames.end.min(175), "{frames:?}");
        assert!(n < 175, "{frames:?}: not the whole trial ({n} frames)");
        let r = w.first..w.first + n;
        assert_eq!(e.times_s, all.times_s[r.clone()]);
        assert_eq!(e.postures, all.postures[r.clone()]);
        assert_eq!(
            e.phases.as_deref(),
            all.phases.as_ref().map(|p| &p[r.clone()])
        );
        assert_eq!(
            format!("{:?}", e.geometry),
            format!("{:?}", &all.geometry[r.clone()])
        );
        assert_eq!(
            e.dynamics.dynamic_loads,
            all.dynamics.dynamic_loads[r.clone()]
        );
        assert_eq!(
            e.dynamics.upper_arm.omega,
            all.dynamics.upper_arm.omega[r.clone()]
        );
        assert_eq!(e.frames.len(), n);
        for (k, (x, y)) in e.frames.iter().zip(&all.frames[r.clone()]).enumerate() {
            assert_eq!(x.status, y.status, "frame {}", w.first + k);
            assert_eq!(
                x.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                y.x.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "frame {}",
                w.first + k
            );
        }
        assert_eq!(e.summary.window_frames, n, "the summary covers the window");
    }
    // With the whole trial solved and kept, the window is cut from it: the same.
    let w = whole.evaluate_frames(90..91).expect("window");
    assert_eq!(w.evaluation.frames.len(), chunk);
    assert_eq!(
        format!("{:?}", w.evaluation.geometry),
        format!("{:?}", &all.geometry[w.first..w.first + chunk])
    );
    // The bone poses of every frame are those of the whole evaluation's geometry.
    let poses = whole.bone_poses().expect("poses");
    assert_eq!(poses.len(), 175);
    for (p, g) in poses.iter().zip(&all.geometry) {
        assert_eq!(p, &g.poses);
    }
}

/// A sampled population's study leaves out the subjects the body-segment regressions refuse
/// (D15), and says so; a study given such a subject refuses it before solving anything. (A
/// 1 000-subject study, seed 1, ran 23 minutes and then failed on `male-pop-…` at 1.459 m and
/// 131.5 kg, writing nothing.)
#[test]
fn a_population_study_leaves_out_the_subjects_the_regressions_refuse_before_solving() {
    use shoulderlab::study::{
        bsp_refusal, dissertation_study, left_out_note, population_for_study, population_subjects,
        PopulationSex,
    };
    let sampled = population_subjects(1000, 1, PopulationSex::Both);
    let (kept, left_out) = population_for_study(1000, 1, PopulationSex::Both);
    assert_eq!(kept.len() + left_out.len(), 1000);
    assert!(
        !left_out.is_empty(),
        "seed 1 samples subjects the regressions refuse"
    );
    assert!(left_out.len() < 20, "{} left out", left_out.len());
    assert!(left_out.iter().all(|l| bsp_refusal(&l.subject).is_some()));
    assert!(kept.iter().all(|s| bsp_refusal(s).is_none()));
    // In the sample's order, each subject once.
    let order: Vec<&str> = sampled.iter().map(|s| s.name.as_str()).collect();
    let kept_order: Vec<&str> = kept.iter().map(|s| s.name.as_str()).collect();
    let expected: Vec<&str> = order
        .iter()
        .copied()
        .filter(|n| !left_out.iter().any(|l| l.subject.name == *n))
        .collect();
    assert_eq!(kept_order, expected);
    let note = left_out_note(1000, &left_out);
    assert!(
        note.starts_with(&format!(
            "{} of 1000 sampled subjects left out",
            left_out.len()
        )) && note.contains(&left_out[0].subject.name),
        "{note}"
    );
    assert_eq!(left_out_note(1000, &[]), "");
    // Given to a study, a refused subject fails it before any trial is solved.
    let trials = std::sync::atomic::AtomicUsize::new(0);
    let people = vec![kept[0].clone(), left_out[0].subject.clone()];
    let err = dissertation_study(
        &people,
        &[1.0],
        shoulderlab::dynamics::HandForce::ZERO,
        shoulderlab::solve::SolverKind::default(),
        &|| {
            trials.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        },
    )
    .expect_err("refused");
    assert!(err.to_string().contains("body segment"), "{err}");
    assert_eq!(trials.load(std::sync::atomic::Ordering::Relaxed), 0);
}
