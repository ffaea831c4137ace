use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::geometry::{Model, Posture};
use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::{max_reach, reach_posture, synthesize_reach, ReachTiming, Target};
use std::time::Instant;
fn main() {
    let asset = ModelAsset::default_asset().unwrap();
    let s = Subject::male_mean();
    let model = Model::new(asset.clone(), s.scale_factor(&asset));
    let target = Target {
        azimuth_deg: 0.0,
        elevation_deg: 35.0,
        distance_pct: 85.0,
    };
    let t = Instant::now();
    let d = max_reach(&model, &target);
    let a = t.elapsed();
    let p = target.direction() * (0.85 * d);
    let t = Instant::now();
    let _ = reach_posture(&model, &p);
    let b = t.elapsed();
    let t = Instant::now();
    let _ = synthesize_reach(&model, &target, &ReachTiming::default()).unwrap();
    let c = t.elapsed();
    let t = Instant::now();
    for _ in 0..1000 {
        let _ = model.pose(&Posture::hanging());
    }
    let e = t.elapsed();
    println!(
        "max_reach {:?} reach_posture {:?} synth {:?} pose {:?}",
        a,
        b,
        c,
        e / 1000
    );
}
