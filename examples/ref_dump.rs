use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{dissertation_targets, Target};
use shoulderlab::pipeline::{Load, Pipeline, Trial};
use shoulderlab::solve::*;
use std::io::Write;
use std::time::Instant;
fn main() {
    let out = std::env::args().nth(1).unwrap();
    let mut f = std::fs::File::create(out).unwrap();
    let targets: Vec<Target> = dissertation_targets().into_iter().step_by(5).collect();
    let t = Instant::now();
    let mut n = 0;
    for (k, target) in targets.iter().enumerate() {
        let subject = if k % 2 == 0 {
            Subject::male_mean()
        } else {
            Subject::female_mean()
        };
        let mut p = Pipeline::new(Trial::reach(
            subject,
            *target,
            Load::PercentOfStrength(25.0 * (k % 3) as f64),
        ))
        .unwrap();
        let mut params = p.trial().params.clone();
        params.stability_multiplier = [1.0, 0.7, 0.4][k % 3];
        p.set_params(params).unwrap();
        let m = p.frames().unwrap().len();
        for i in (0..m).step_by(3) {
            let q = p.system(i).unwrap().unwrap();
            let s = solve(&q).unwrap();
            n += 1;
            let xs: Vec<String> = s.x.iter().map(|v| format!("{v:e}")).collect();
            writeln!(f, "{:?} {} {}", s.status, s.objective, xs.join(" ")).unwrap();
        }
    }
    eprintln!(
        "{n} frames, {:.2} ms/frame",
        1e3 * t.elapsed().as_secs_f64() / n as f64
    );
}
