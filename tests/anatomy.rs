//! The anatomical bone meshes (`assets/model/bones.slbm`, derived from the DAS4 meshes): within
//! their budget, well formed, and where the model's landmarks say the bones are — GH at the
//! centre of the humeral head, the scapular and clavicular landmarks on the bone surface, EJC
//! between the epicondyles — and scaled with the subject as the landmarks are. The derivation
//! itself is re-run (feature `derive`, reference data present) and compared with the file.

use shoulderlab::math::Vec3;
use shoulderlab::model::asset::{Bone, ModelAsset};
use shoulderlab::model::bone_mesh::{BoneMeshAsset, BonePart, DEFAULT_BONE_MESHES};
use shoulderlab::model::geometry::Model;
use shoulderlab::scene::{BoneMeshes, BoneStyle};

fn asset() -> BoneMeshAsset {
    BoneMeshAsset::shipped().expect("the shipped bone meshes decode")
}

fn reference_model() -> Model {
    Model::new(ModelAsset::default_asset().expect("asset"), 1.0)
}

fn points(part: &BonePart) -> Vec<Vec3> {
    part.positions
        .iter()
        .map(|p| Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect()
}

fn part<'a>(a: &'a BoneMeshAsset, name: &str) -> &'a BonePart {
    a.parts
        .iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("no part {name}"))
}

/// Distance from `p` to triangle `abc`.
fn point_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> f64 {
    (p - shoulderlab::math::closest_point_on_triangle(p, a, b, c)).norm()
}

/// Whether `p` is inside the closed mesh (parity of the crossings of a ray; Möller–Trumbore).
fn inside(part: &BonePart, p: &Vec3) -> bool {
    let v = points(part);
    let dir = Vec3::new(0.5773, 0.5774, 0.5775).normalize();
    let mut crossings = 0;
    for t in part.indices.chunks_exact(3) {
        let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
        let (e1, e2) = (b - a, c - a);
        let h = dir.cross(&e2);
        let det = e1.dot(&h);
        if det.abs() < 1e-15 {
            continue;
        }
        let s = (p - a) / det;
        let u = s.dot(&h);
        let q = s.cross(&e1);
        let w = dir.dot(&q);
        if u < 0.0 || w < 0.0 || u + w > 1.0 {
            continue;
        }
        if e2.dot(&q) > 0.0 {
            crossings += 1;
        }
    }
    crossings % 2 == 1
}

/// Distance from `p` to the mesh: 0 inside, else to the nearest triangle.
fn distance_to_surface(part: &BonePart, p: &Vec3) -> f64 {
    if inside(part, p) {
        return 0.0;
    }
    let v = points(part);
    part.indices
        .chunks_exact(3)
        .map(|t| point_triangle(p, &v[t[0] as usize], &v[t[1] as usize], &v[t[2] as usize]))
        .fold(f64::INFINITY, f64::min)
}

/// Least-squares sphere through `pts` (algebraic fit: |p|² = 2 c·p + k): (centre, radius).
fn fit_sphere(pts: &[Vec3]) -> (Vec3, f64) {
    let mut ata = nalgebra::Matrix4::<f64>::zeros();
    let mut atb = nalgebra::Vector4::<f64>::zeros();
    for p in pts {
        let row = nalgebra::Vector4::new(2.0 * p.x, 2.0 * p.y, 2.0 * p.z, 1.0);
        ata += row * row.transpose();
        atb += row * p.norm_squared();
    }
    let x = ata.lu().solve(&atb).expect("sphere fit");
    let c = Vec3::new(x[0], x[1], x[2]);
    (c, (x[3] + c.norm_squared()).sqrt())
}

#[test]
fn the_meshes_fit_the_budget_and_are_well_formed() {
    let a = asset();
    assert!(
        DEFAULT_BONE_MESHES.len() < 1_500_000,
        "{} bytes",
        DEFAULT_BONE_MESHES.len()
    );
    let n = a.triangle_count();
    assert!((20_000..=60_000).contains(&n), "{n} triangles");
    for bone in Bone::ALL {
        assert!(a.parts_of(bone).next().is_some(), "{bone:?} has no mesh");
    }
    for p in &a.parts {
        assert_eq!(p.positions.len(), p.normals.len(), "{}", p.name);
        assert!(
            p.triangle_count() > 100,
            "{}: {}",
            p.name,
            p.triangle_count()
        );
        for n in &p.normals {
            let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-3, "{}: normal {n:?}", p.name);
        }
        // Outward winding: the enclosed volume is positive.
        let v = points(p);
        let vol: f64 = p
            .indices
            .chunks_exact(3)
            .map(|t| v[t[0] as usize].dot(&v[t[1] as usize].cross(&v[t[2] as usize])) / 6.0)
            .sum();
        assert!(vol > 0.0, "{}: volume {vol}", p.name);
    }
    let context: Vec<&str> = a
        .parts
        .iter()
        .filter(|p| p.context)
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(context, ["skull", "jaw"]);
}

#[test]
fn gh_is_the_centre_of_the_humeral_head() {
    let a = asset();
    let humerus = points(part(&a, "humerus"));
    let m = reference_model();
    let gh = m.landmark(Bone::Humerus, "GH").expect("GH");
    // The head: the proximal vertices within 35 mm of GH; refit on those within 3 mm of the
    // first sphere (drops the tuberosities and the neck).
    let near: Vec<Vec3> = humerus
        .iter()
        .filter(|p| (*p - gh).norm() < 0.035 && p.x < 0.02)
        .copied()
        .collect();
    assert!(near.len() > 20, "{} head vertices", near.len());
    let (c0, r0) = fit_sphere(&near);
    let on: Vec<Vec3> = near
        .iter()
        .filter(|p| ((*p - c0).norm() - r0).abs() < 0.003)
        .copied()
        .collect();
    let (c, r) = fit_sphere(&on);
    let off = (c - gh).norm();
    eprintln!(
        "humeral head: {} vertices, radius {:.1} mm, centre {:.1} mm from GH",
        on.len(),
        r * 1e3,
        off * 1e3
    );
    assert!((0.018..0.030).contains(&r), "head radius {r}");
    assert!(
        off < 0.005,
        "GH is {:.1} mm from the head centre",
        off * 1e3
    );
}

#[test]
fn scapular_and_clavicular_landmarks_lie_on_the_bones() {
    let a = asset();
    let m = reference_model();
    let cases = [
        ("scapula", Bone::Scapula, "AA"),
        ("scapula", Bone::Scapula, "TS"),
        ("scapula", Bone::Scapula, "AI"),
        ("scapula", Bone::Scapula, "ACJ"),
        ("clavicle", Bone::Clavicle, "SCJ"),
        ("clavicle", Bone::Clavicle, "ACJ"),
    ];
    let mut off = Vec::new();
    for (mesh, bone, name) in cases {
        let p = m.landmark(bone, name).expect(name);
        let d = distance_to_surface(part(&a, mesh), &p);
        eprintln!("{name}: {:.1} mm from the {mesh}", d * 1e3);
        if d >= 0.005 {
            off.push(format!("{name} {:.1} mm off the {mesh}", d * 1e3));
        }
    }
    assert!(off.is_empty(), "{off:?}");
}

#[test]
fn ejc_lies_between_the_epicondyles() {
    let a = asset();
    let m = reference_model();
    let humerus = points(part(&a, "humerus"));
    let ejc = m.landmark(Bone::Humerus, "EJC").expect("EJC");
    // The distal humerus around EJC spans it medially and laterally (z) by more than 1.5 cm
    // each side, and anteriorly and posteriorly (y).
    let slab: Vec<&Vec3> = humerus
        .iter()
        .filter(|p| (p.x - ejc.x).abs() < 0.012)
        .collect();
    assert!(slab.len() > 5);
    let range = |f: &dyn Fn(&Vec3) -> f64| {
        slab.iter()
            .map(|p| f(p))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let (zlo, zhi) = range(&|p| p.z);
    let (ylo, yhi) = range(&|p| p.y);
    assert!(zlo < ejc.z - 0.015 && zhi > ejc.z + 0.015, "z {zlo}…{zhi}");
    assert!(ylo < ejc.y && yhi > ejc.y, "y {ylo}…{yhi}");
}

#[test]
fn the_meshes_scale_with_the_subject_as_the_landmarks_do() {
    let asset = ModelAsset::default_asset().expect("asset");
    let (small, large) = (Model::new(asset.clone(), 0.9), Model::new(asset, 1.1));
    let (ms, ml) = (
        BoneMeshes::of_style(&small, BoneStyle::Anatomical).0,
        BoneMeshes::of_style(&large, BoneStyle::Anatomical).0,
    );
    assert_eq!(ms.style, BoneStyle::Anatomical);
    for bone in Bone::ALL {
        let (a, b) = (ms.get(bone).expect("mesh"), ml.get(bone).expect("mesh"));
        assert_eq!(a.positions.len(), b.positions.len());
        for (p, q) in a.positions.iter().zip(&b.positions).step_by(97) {
            for k in 0..3 {
                assert!(
                    (p[k] * 1.1 / 0.9 - q[k]).abs() < 1e-5,
                    "{bone:?} {p:?} {q:?}"
                );
            }
        }
    }
    // The skull, the jaw and the left half of the thorax (D57).
    assert_eq!(ms.context().len(), 3);
}

/// Re-derives the meshes from `../shared/reference` (feature `derive`) and compares them with
/// the committed file, byte for byte; skipped without the reference data.
#[cfg(feature = "derive")]
#[test]
fn regenerating_the_meshes_reproduces_the_committed_file() {
    let Some(dir) = shoulderlab::model::derive::default_reference_dir() else {
        eprintln!("skipped: no ../shared/reference");
        return;
    };
    let derived = shoulderlab::model::derive::derive_bone_meshes(&dir).expect("derives");
    assert!(
        derived.encode() == DEFAULT_BONE_MESHES,
        "assets/model/bones.slbm differs from the derivation: run \
         `cargo run --features derive -- derive-asset --force`"
    );
}
