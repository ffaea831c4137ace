//! Diagnostic (issue 36 item 1): the axial-rotation moment arm of the rotator-cuff elements
//! over the grid (plane 0/60/90, elevation 10/45/90, rotation −60…60 by 30, elbow 30)
//! and the test's grid (coronal abduction 0/45/90, rotation −60…60 by 10, elbow 90), with an
//! optional replacement of one element's wrap side: `cargo run --example cuff_sweep -- [N x,y,z [surface]]`.
use shoulderlab::model::asset::{Bone, ModelAsset};
use shoulderlab::model::geometry::{Model, Posture};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut text = std::fs::read_to_string(
        std::env::var("ASSET").unwrap_or_else(|_| "assets/model/shoulder.toml".into()),
    )
    .expect("asset");
    if args.len() >= 3 {
        let n: usize = args[1].parse().expect("element");
        let m0 = ModelAsset::from_toml_str(&text, "a").expect("asset");
        let name = m0.elements[n - 1].name.clone();
        let at = text
            .find(&format!("name = \"{name}\""))
            .expect("element in TOML");
        let ws = at + text[at..].find("wrap_side = [").expect("side");
        let we = ws + text[ws..].find(']').expect("]") + 1;
        text.replace_range(ws..we, &format!("wrap_side = [{}]", args[2]));
        if args.len() >= 4 {
            let wr = at + text[at..].find("wrap = \"").expect("wrap");
            let wre = wr + 8 + text[wr + 8..].find('"').expect("\"") + 1;
            text.replace_range(wr..wre, &format!("wrap = \"{}\"", args[3]));
        }
    }
    let asset = ModelAsset::from_toml_str(&text, "edited").expect("edited asset");
    if let Ok(out) = std::env::var("POSTCARD_OUT") {
        std::fs::write(out, asset.to_postcard()).expect("write postcard");
        return;
    }
    let m = Model::new(asset, 1.0);
    let arm = |p: &Posture, e: usize| {
        let f = m.frame(p);
        let hum = f.poses.get(Bone::Humerus).rot;
        let st = f.poses.get(Bone::Thorax).rot;
        let prox = -(st.transpose() * hum.column(0).into_owned());
        100.0 * f.gh_moment_arms[e - 1].expect("GH").dot(&prox)
    };
    for (e, internal) in [
        (24, false),
        (25, false),
        (31, false),
        (26, true),
        (27, true),
        (28, true),
    ] {
        let mut wrong = 0;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut worst = String::new();
        for plane in [0.0, 60.0, 90.0] {
            for el in [10.0, 45.0, 90.0] {
                for r in [-60.0, -30.0, 0.0, 30.0, 60.0] {
                    let p = Posture::from_degrees(plane, el, r, 30.0, 0.0, 0.0).expect("range");
                    let v = arm(&p, e);
                    lo = lo.min(v);
                    hi = hi.max(v);
                    if (internal && v <= 0.0) || (!internal && v >= 0.0) {
                        wrong += 1;
                        worst = format!("{worst} ({plane},{el},{r}):{v:.2}");
                    }
                }
            }
        }
        let (mut tlo, mut thi) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut twrong = 0;
        for abd in [0.0, 45.0, 90.0] {
            for k in -6..=6 {
                let p = Posture::from_degrees(0.0, abd, 10.0 * k as f64, 90.0, 0.0, 0.0)
                    .expect("range");
                let v = arm(&p, e);
                tlo = tlo.min(v);
                thi = thi.max(v);
                if (internal && v <= 0.0) || (!internal && v >= 0.0) {
                    twrong += 1;
                }
            }
        }
        println!("{e:>2} issue grid {lo:+.2}..{hi:+.2} wrong {wrong}/45; test grid {tlo:+.2}..{thi:+.2} wrong {twrong}/39 {worst}");
    }
    // Length continuity: 1° walks in elevation (planes −30…150 by 15, rotation −60…60 by 30)
    // and in rotation (planes 0/60/90, elevation 10…150 by 20); the largest step [mm] per element.
    let mut worst = vec![(0.0f64, String::new()); 6];
    let els = [24usize, 25, 26, 27, 28, 31];
    let mut walk = |pts: Vec<Posture>, tag: &str| {
        let mut prev: Option<Vec<f64>> = None;
        for (k, p) in pts.iter().enumerate() {
            let f = m.frame(p);
            let l: Vec<f64> = els.iter().map(|&e| f.paths[e - 1].length).collect();
            if let Some(q) = &prev {
                for j in 0..6 {
                    let d = 1000.0 * (l[j] - q[j]).abs();
                    if d > worst[j].0 {
                        worst[j] = (d, format!("{tag} step {k}"));
                    }
                }
            }
            prev = Some(l);
        }
    };
    for plane in (-30..=150).step_by(15) {
        for r in [-60, -30, 0, 30, 60] {
            let pts = (0..=150)
                .map(|el| {
                    Posture::from_degrees(plane as f64, el as f64, r as f64, 30.0, 0.0, 0.0)
                        .expect("range")
                })
                .collect();
            walk(pts, &format!("elev plane {plane} rot {r}"));
        }
    }
    for plane in [0, 60, 90] {
        for el in (10..=150).step_by(20) {
            let pts = (-60..=60)
                .map(|r| {
                    Posture::from_degrees(plane as f64, el as f64, r as f64, 30.0, 0.0, 0.0)
                        .expect("range")
                })
                .collect();
            walk(pts, &format!("rot plane {plane} elev {el}"));
        }
    }
    for (j, e) in els.iter().enumerate() {
        println!(
            "{e:>2} largest 1° length step {:.2} mm at {}",
            worst[j].0, worst[j].1
        );
    }
}
