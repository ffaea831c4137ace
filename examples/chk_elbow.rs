use shoulderlab::model::asset::{Bone, ModelAsset};
use shoulderlab::model::geometry::Model;
use shoulderlab::model::subject::Subject;
fn main() {
    for s in [Subject::male_mean(), Subject::female_mean()] {
        let asset = ModelAsset::default_asset().unwrap();
        let model = Model::new(asset.clone(), s.scale_factor(&asset));
        let l_h = model.landmark(Bone::Humerus, "EJC").unwrap_or_default().x;
        let g = model.landmark(Bone::Hand, "grip").unwrap_or_default();
        let v_of = |theta: f64| {
            let (sn, c) = theta.sin_cos();
            nalgebra::Vector3::new(l_h + c * g.x - sn * g.y, sn * g.x + c * g.y, g.z)
        };
        let theta_max = 150f64.to_radians();
        let (dmax, dmin) = (v_of(0.0).norm(), v_of(theta_max).norm());
        let mut worst = 0.0f64;
        for i in 0..=10000 {
            let dist = dmin + (dmax - dmin) * i as f64 / 10000.0;
            let (mut lo, mut hi) = (0.0, theta_max);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if v_of(mid).norm() > dist {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let b = 0.5 * (lo + hi);
            let rho = g.x.hypot(g.y);
            let k = (dist * dist - l_h * l_h - g.norm_squared()) / (2.0 * l_h * rho);
            let c = (k.clamp(-1.0, 1.0).acos() - g.y.atan2(g.x)).clamp(0.0, theta_max);
            worst = worst.max((b - c).abs());
        }
        println!(
            "{}: g {:?} phi {:.3} deg, max |bisection - closed| {:e} rad",
            s.name,
            g,
            g.y.atan2(g.x).to_degrees(),
            worst
        );
    }
}
