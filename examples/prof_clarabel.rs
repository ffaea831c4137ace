use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::*;
use std::time::Instant;
fn main() {
    let mut p = Pipeline::new(Trial::reach(
        Subject::male_mean(),
        Target {
            azimuth_deg: 0.0,
            elevation_deg: 35.0,
            distance_pct: 85.0,
        },
        Load::PercentOfStrength(25.0),
    ))
    .unwrap();
    let n = p.frames().unwrap().len();
    let probs: Vec<_> = (0..n).map(|i| p.system(i).unwrap().unwrap()).collect();
    let t = Instant::now();
    let reps = 3;
    for _ in 0..reps {
        for q in &probs {
            solve(q).unwrap();
        }
    }
    let np = SolveOptions {
        polish: false,
        ..SolveOptions::default()
    };
    let t2 = Instant::now();
    for _ in 0..reps {
        for q in &probs {
            solve_with(q, &np).unwrap();
        }
    }
    println!(
        "no polish {:.3} ms/frame",
        1e3 * t2.elapsed().as_secs_f64() / (reps * n) as f64
    );
    let t3 = Instant::now();
    for _ in 0..reps {
        for q in &probs {
            let _ = q.a.clone().svd(true, true);
        }
    }
    println!(
        "svd 22x60 {:.3} ms",
        1e3 * t3.elapsed().as_secs_f64() / (reps * n) as f64
    );
    println!(
        "clarabel path {:.3} ms/frame",
        1e3 * t.elapsed().as_secs_f64() / (reps * n) as f64
    );
}
