//! Diagnostic (docs/model.md D68): a cylinder-wrapped element's attachments in the cylinder's
//! frame (distance from the axis d / r, height h / half-length, azimuth ψ) and its length along
//! an elevation walk: `cargo run --example cyl_probe -- ELEMENT PLANE ROTATION FROM TO`.
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::geometry::{posed_attachments, wrapped_segment, Model, Posture};
fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("number"))
        .collect();
    let (e, plane, rot, from, to) = (a[0] as usize, a[1], a[2], a[3], a[4]);
    let m = Model::new(ModelAsset::default_asset().expect("asset"), 1.0);
    let el = &m.elements[e - 1];
    let ew = el.wrap.expect("wraps");
    let w = &m.wraps[ew.surface];
    let n = 20;
    for k in 0..=n {
        let x = from + (to - from) * k as f64 / n as f64;
        let f = m.frame(&Posture::from_degrees(plane, x, rot, 30.0, 0.0, 0.0).expect("range"));
        let wp = f.poses.get(w.bone);
        let pts = posed_attachments(&el.path, &f.poses);
        let s = wrapped_segment(&pts, w.bone).expect("segment");
        let ax = w.axis.normalize();
        let t = if ax.x.abs() < 0.9 {
            shoulderlab::math::Vec3::x()
        } else {
            shoulderlab::math::Vec3::y()
        };
        let u = (t - ax * t.dot(&ax)).normalize();
        let v = ax.cross(&u);
        let desc = |p: &shoulderlab::math::Vec3| {
            let q = wp.inverse_apply(p) - w.centre;
            let h = q.dot(&ax);
            let (x, y) = (q.dot(&u), q.dot(&v));
            format!(
                "d/r {:5.2} h/half {:+5.2} psi {:+7.1}",
                x.hypot(y) / w.radius,
                h / w.half_length,
                y.atan2(x).to_degrees()
            )
        };
        println!(
            "{x:6.2} {:?} L {:.4}  m1 [{}]  m2 [{}]",
            f.paths[e - 1].wrap_state,
            f.paths[e - 1].length,
            desc(&pts[s].p),
            desc(&pts[s + 1].p)
        );
    }
}
