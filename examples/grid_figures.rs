//! Figures over the study grid (both mean subjects, ϑ = 1.0) used to judge reach synthesis
//! (issue 14, item 6): unsolved frames, the largest frame-to-frame bone rotation relative to the
//! mean over the reach phase, the hold elbow flexion range, the mean of the normalised mean
//! torque, trials with a dynamic peak over 1.25 × the static one, and per muscle the fraction of
//! reaches whose peak nMFP exceeds 5 %. `cargo run --example grid_figures`.
use shoulderlab::model::asset::Bone;
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{dissertation_targets, Phase, DISSERTATION_LOADS_PCT};
use shoulderlab::pipeline::{Load, Pipeline, Trial};

fn main() {
    let subjects = [Subject::male_mean(), Subject::female_mean()];
    let mut unsolved_frames = 0usize;
    let mut trials_unsolved = 0usize;
    let mut trials = 0usize;
    let mut worst_rot_deg: f64 = 0.0;
    let mut worst_ratio: f64 = 0.0;
    let mut jumps = 0usize;
    let (mut elbow_min, mut elbow_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut mean_frac_sum = 0.0;
    let mut dyn_over = 0usize;
    let mut worst_dyn_ratio: f64 = 0.0;
    let mut over5 = vec![0usize; 38];
    let mut names = Vec::new();
    let start = std::time::Instant::now();
    for s in &subjects {
        for t in dissertation_targets() {
            let mut pipe = Pipeline::new(Trial::reach(s.clone(), t, Load::PercentOfStrength(0.0)))
                .expect("pipeline");
            if names.is_empty() {
                names = pipe
                    .model()
                    .elements
                    .iter()
                    .map(|e| e.name.clone())
                    .collect();
            }
            for &pct in &DISSERTATION_LOADS_PCT {
                pipe.set_load(Load::PercentOfStrength(pct));
                let ev = pipe.evaluate().expect("evaluate");
                trials += 1;
                let sm = &ev.summary;
                unsolved_frames += sm.infeasible_frames;
                trials_unsolved += usize::from(sm.infeasible_frames > 0);
                if sm.infeasible_frames > 0 && std::env::var("LIST").is_ok() {
                    let mut rows: Vec<&str> = ev
                        .frames
                        .iter()
                        .flat_map(|f| f.infeasible_rows.iter().map(|r| r.0))
                        .collect();
                    rows.sort();
                    rows.dedup();
                    let hold_elbow = ev.postures[100].elbow_flexion.to_degrees();
                    println!(
                        "{} {t:?} load {pct} %: {} unsolved, hold elbow {hold_elbow:.0}°, rows {rows:?}",
                        s.name, sm.infeasible_frames
                    );
                }
                mean_frac_sum += sm.dynamic.mean_fraction;
                let r = sm.dynamic.max_nm / sm.static_.max_nm;
                worst_dyn_ratio = worst_dyn_ratio.max(r);
                dyn_over += usize::from(r > 1.25);
                for (k, p) in sm.peak_nmfp.iter().enumerate() {
                    over5[k] += usize::from(*p > 0.05);
                }
                if pct != 0.0 {
                    continue;
                }
                let phases = ev.phases.clone().expect("phases");
                for (i, p) in ev.postures.iter().enumerate() {
                    if phases[i] == Phase::Hold {
                        let e = p.elbow_flexion.to_degrees();
                        elbow_min = elbow_min.min(e);
                        elbow_max = elbow_max.max(e);
                    }
                }
                let model = pipe.model();
                let poses: Vec<_> = ev.postures.iter().map(|p| model.pose(p).0).collect();
                for bone in [Bone::Thorax, Bone::Humerus, Bone::Forearm, Bone::Hand] {
                    let ang = shoulderlab::motion::reach::bone_turns_deg(&poses, bone);
                    let reach: Vec<f64> = ang
                        .iter()
                        .zip(&phases[1..])
                        .filter(|(_, p)| **p == Phase::Reach)
                        .map(|(a, _)| *a)
                        .collect();
                    let mean = reach.iter().sum::<f64>() / reach.len() as f64;
                    let max = ang.iter().copied().fold(0.0, f64::max);
                    worst_rot_deg = worst_rot_deg.max(max);
                    worst_ratio = worst_ratio.max(max / mean.max(1e-9));
                    if max > 2.5 * mean + 1.0 {
                        jumps += 1;
                    }
                }
            }
        }
    }
    println!("trials {trials}, {:.1} s", start.elapsed().as_secs_f64());
    println!("unsolved frames {unsolved_frames} in {trials_unsolved} trials");
    println!("largest frame-to-frame rotation {worst_rot_deg:.1} deg; worst max/mean over reach {worst_ratio:.2}; (bone, trial) jumps over 2.5 mean + 1 deg: {jumps}");
    println!("hold elbow flexion {elbow_min:.1}..{elbow_max:.1} deg");
    println!(
        "mean of normalised mean dynamic torque {:.4}",
        mean_frac_sum / trials as f64
    );
    println!(
        "trials with dynamic peak > 1.25 static peak: {dyn_over}; worst ratio {worst_dyn_ratio:.2}"
    );
    println!("per muscle fraction of reaches with peak nMFP > 5 %:");
    for (k, n) in over5.iter().enumerate() {
        println!(
            "  {:>2} {:<34} {:.3}",
            k + 1,
            names[k],
            *n as f64 / trials as f64
        );
    }
}
