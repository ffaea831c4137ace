//! Kinematic checks of reach synthesis over the study grid for one subject preset (default
//! male-mean): per target the hold elbow flexion, lean, axial-rotation range and the largest
//! frame-to-frame rotation of each bone against its mean over the reach phase.
//! `cargo run --example reach_kinematics [-- PRESET]`; with SYNTH_ONLY=1 it only synthesizes
//! the grid 10 times (time the process: CPU seconds / 260 = per trial).
use shoulderlab::model::asset::{Bone, ModelAsset};
use shoulderlab::model::geometry::Model;
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::*;

fn main() {
    let name = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "male-mean".into());
    let subject = Subject::preset(&name).expect("preset");
    let asset = ModelAsset::default_asset().expect("asset");
    let scale = subject.scale_factor(&asset);
    let model = Model::new(asset, scale);
    if std::env::var("SYNTH_ONLY").is_ok() {
        // Synthesis only, 10 × the grid: divide the process CPU time by 260.
        for _ in 0..10 {
            for t in dissertation_targets() {
                let _ = std::hint::black_box(synthesize_reach(&model, &t, &ReachTiming::default()));
            }
        }
        return;
    }
    for t in dissertation_targets() {
        let start = std::time::Instant::now();
        let tr = match synthesize_reach(&model, &t, &ReachTiming::default()) {
            Ok(tr) => tr,
            Err(e) => {
                println!("{t:?}: {e}");
                continue;
            }
        };
        let ms = start.elapsed().as_secs_f64() * 1e3;
        let hold = tr.postures[100];
        let g: Vec<f64> = tr
            .postures
            .iter()
            .map(|p| axial_rotation(p).to_degrees())
            .collect();
        let (gmin, gmax) = g.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, v| {
            (a.0.min(*v), a.1.max(*v))
        });
        let poses: Vec<_> = tr.postures.iter().map(|p| model.pose(p).0).collect();
        let mut worst = String::new();
        for bone in [Bone::Thorax, Bone::Humerus, Bone::Forearm, Bone::Hand] {
            let ang = shoulderlab::motion::reach::bone_turns_deg(&poses, bone);
            let reach: Vec<f64> = ang
                .iter()
                .zip(&tr.phases[1..])
                .filter(|(_, p)| **p == Phase::Reach)
                .map(|(a, _)| *a)
                .collect();
            let mean = reach.iter().sum::<f64>() / reach.len() as f64;
            let (imax, max) =
                ang.iter()
                    .enumerate()
                    .fold((0, 0.0), |a, (i, v)| if *v > a.1 { (i, *v) } else { a });
            let flag = if max > 2.5 * mean + 1.0 { "!" } else { "" };
            worst += &format!(" {bone:?} {max:.1}/{mean:.2}@{imax}{flag}");
        }
        let bad = tr
            .postures
            .iter()
            .filter(|p| within_ranges(p).is_err())
            .count();
        println!(
            "A{:>4} E{:>3} D{:>3}: dmax {:.3} lean {:>5.1} hold [{:>6.1} {:>6.1} {:>6.1}] elbow {:>5.1} γ {gmin:>6.1}..{gmax:>6.1} out {bad} |{worst} ({ms:.1} ms)",
            t.azimuth_deg, t.elevation_deg, t.distance_pct, tr.d_max_m, tr.torso_lean.to_degrees(),
            hold.humerus.degrees()[0], hold.humerus.degrees()[1] + 90.0, axial_rotation(&hold).to_degrees(), hold.elbow_flexion.to_degrees()
        );
    }
}
