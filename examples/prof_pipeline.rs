//! Scratch: time the pipeline's stages for the default trial on one thread.
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{synthesize_reach, ReachTiming, Target};
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::equilibrium::geometry_system;
use std::time::Instant;
fn main() {
    let target = Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let trial = Trial::reach(Subject::male_mean(), target, Load::PercentOfStrength(25.0));
    let reps = 10;
    let t = Instant::now();
    for _ in 0..reps {
        let mut p = Pipeline::new(trial.clone()).unwrap();
        p.parallel = false;
        p.frames().unwrap();
    }
    let full = t.elapsed().as_secs_f64() / reps as f64;
    let mut p = Pipeline::new(trial.clone()).unwrap();
    p.parallel = false;
    let ev = p.evaluate().unwrap();
    let n = ev.frames.len();
    let t = Instant::now();
    for _ in 0..reps {
        let _ = synthesize_reach(p.model(), &target, &ReachTiming::default()).unwrap();
    }
    let synth = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    for _ in 0..reps {
        for q in &ev.postures {
            let _ = p.model().frame(q);
        }
    }
    let geom = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    for _ in 0..reps {
        for g in &ev.geometry {
            let _ = geometry_system(p.model(), g);
        }
    }
    let sys = t.elapsed().as_secs_f64() / reps as f64;
    let mut theta = 1.0;
    let t = Instant::now();
    for _ in 0..reps {
        theta = if theta == 1.0 { 0.7 } else { 1.0 };
        let mut params = p.trial().params.clone();
        params.stability_multiplier = theta;
        p.set_params(params).unwrap();
        p.frames().unwrap();
    }
    let resolve = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    for _ in 0..reps {
        let _ = p.evaluate().unwrap();
    }
    let evalc = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    for _ in 0..reps {
        p.set_load(Load::PercentOfStrength(if theta == 1.0 {
            25.0
        } else {
            50.0
        }));
        theta = if theta == 1.0 { 0.7 } else { 1.0 };
        p.frames().unwrap();
    }
    let reload = t.elapsed().as_secs_f64() / reps as f64;
    println!("{n} frames, ms per trial: full {:.1} | synth {:.1} geometry {:.1} systems {:.1} | re-solve {:.1} | evaluate (copies) {:.2} | load change (dynamics+solve) {:.1}", 1e3*full, 1e3*synth, 1e3*geom, 1e3*sys, 1e3*resolve, 1e3*evalc, 1e3*reload);
}
