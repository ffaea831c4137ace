//! The model asset: contents, regeneration from ../shared/reference, and refusal of bad assets.

use shoulderlab::model::asset::{
    snake_case, AssetError, Bone, ModelAsset, DEFAULT_ASSET_PATH, DEFAULT_ASSET_POSTCARD,
    DEFAULT_ASSET_POSTCARD_PATH, DEFAULT_ASSET_TOML, ELEMENT_NAMES,
};
#[cfg(feature = "derive")]
use shoulderlab::model::derive::{default_reference_dir, derive_asset};
use shoulderlab::model::geometry::Posture;

fn asset() -> ModelAsset {
    ModelAsset::default_asset().expect("committed asset is valid")
}

#[test]
fn has_38_elements_numbered_and_named_as_appendix_f() {
    let a = asset();
    assert_eq!(a.elements.len(), 38);
    for (i, e) in a.elements.iter().enumerate() {
        assert_eq!(e.number, i + 1);
        assert_eq!(e.name, ELEMENT_NAMES[i]);
        assert!(e.pcsa_cm2 > 0.0);
        assert!(!e.provenance.is_empty());
    }
    assert_eq!(a.elements[3].name, "Omohyoid");
    assert_eq!(a.elements[37].name, "Brachioradialis");
    assert_eq!(
        snake_case("Pectoralis Major I (Sternal)"),
        "pectoralis_major_i_sternal"
    );
    for n in [4, 13, 14, 15] {
        assert!(
            a.elements[n - 1].estimated,
            "element {n} has no open data and must be marked estimated"
        );
    }
}

#[test]
fn attachments_on_anatomically_right_bones() {
    use Bone::*;
    // (number, origin bone, insertion bone), from anatomy.
    let expect = [
        (1, Thorax, Humerus),
        (2, Thorax, Humerus),
        (3, Thorax, Scapula),
        (4, Thorax, Scapula),
        (5, Thorax, Humerus),
        (6, Clavicle, Humerus),
        (7, Thorax, Scapula),
        (8, Thorax, Scapula),
        (9, Thorax, Scapula),
        (10, Thorax, Scapula),
        (11, Thorax, Scapula),
        (12, Thorax, Scapula),
        (13, Thorax, Clavicle),
        (14, Thorax, Clavicle),
        (15, Thorax, Clavicle),
        (16, Thorax, Scapula),
        (17, Thorax, Scapula),
        (18, Thorax, Scapula),
        (19, Thorax, Clavicle),
        (20, Scapula, Humerus),
        (21, Scapula, Humerus),
        (22, Clavicle, Humerus),
        (23, Scapula, Humerus),
        (24, Scapula, Humerus),
        (25, Scapula, Humerus),
        (26, Scapula, Humerus),
        (27, Scapula, Humerus),
        (28, Scapula, Humerus),
        (29, Scapula, Humerus),
        (30, Scapula, Humerus),
        (31, Scapula, Humerus),
        (32, Scapula, Forearm),
        (33, Scapula, Forearm),
        (34, Scapula, Forearm),
        (35, Humerus, Forearm),
        (36, Humerus, Forearm),
        (37, Humerus, Forearm),
        (38, Humerus, Forearm),
    ];
    let a = asset();
    for (n, o, i) in expect {
        let e = &a.elements[n - 1];
        let first = e.path.first().map(|p| p.bone);
        let last = e.path.last().map(|p| p.bone);
        assert_eq!((first, last), (Some(o), Some(i)), "element {n} {}", e.name);
    }
    // Wrapping scheme of docs/model.md §4.5.
    for n in [20, 21, 22] {
        assert_eq!(a.elements[n - 1].wrap.as_deref(), Some("deltoid_head"));
    }
    // The cuff (Decision D66): infraspinatus and teres minor behind DAS4's shaft cylinders,
    // subscapularis II–III in front of the same shaft cylinder, subscapularis I and the
    // supraspinatus over the head sphere.
    for (n, wrap) in [
        (24, "infra_cyl"),
        (25, "infra_cyl"),
        (26, "cuff_head"),
        (27, "subscap_cyl"),
        (28, "subscap_cyl"),
        (29, "cuff_head"),
        (31, "ter_min_cyl"),
    ] {
        assert_eq!(a.elements[n - 1].wrap.as_deref(), Some(wrap), "element {n}");
    }
    for n in [10, 11, 12] {
        assert_eq!(a.elements[n - 1].wrap.as_deref(), Some("ribcage"));
    }
    // The deltoid sphere is larger than the cuff sphere (docs/model.md §4.2).
    assert!(a.wraps["deltoid_head"].radius > a.wraps["cuff_head"].radius);
    assert_eq!(a.scapulothoracic.len(), 2);
    assert_eq!(a.ligaments.len(), 3);
}

/// Needs the derive tools: `cargo test --features derive` (as CI runs it).
#[cfg(feature = "derive")]
#[test]
fn regenerating_from_reference_reproduces_the_committed_asset() {
    let Some(dir) = default_reference_dir() else {
        eprintln!("skipped: ../shared/reference is not present");
        return;
    };
    let derived = derive_asset(&dir).expect("derivation succeeds");
    assert_eq!(
        derived.to_toml_string(),
        DEFAULT_ASSET_TOML,
        "assets/model/shoulder.toml is stale: run `cargo run --features derive -- derive-asset --force`"
    );
}

/// The browser build reads the default asset from its binary form: it must be the TOML's
/// asset, number for number. `UPDATE_ASSETS=1` rewrites it from the TOML.
#[test]
fn the_binary_default_asset_is_the_toml_asset() {
    let from_toml =
        ModelAsset::from_toml_str(DEFAULT_ASSET_TOML, DEFAULT_ASSET_PATH).expect("valid TOML");
    let encoded = from_toml.to_postcard();
    if std::env::var("UPDATE_ASSETS").is_ok_and(|v| v == "1") {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DEFAULT_ASSET_POSTCARD_PATH);
        std::fs::write(&path, &encoded).expect("write the binary asset");
        eprintln!("wrote {} ({} bytes)", path.display(), encoded.len());
        return;
    }
    let decoded = ModelAsset::from_postcard(DEFAULT_ASSET_POSTCARD, DEFAULT_ASSET_POSTCARD_PATH)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(
        decoded == from_toml && DEFAULT_ASSET_POSTCARD == encoded.as_slice(),
        "{DEFAULT_ASSET_POSTCARD_PATH} is not the encoding of {DEFAULT_ASSET_PATH}: rewrite it with \
         UPDATE_ASSETS=1 cargo test --test asset binary"
    );
}

/// A damaged binary asset is refused with its name and what to do, never half read.
#[test]
fn a_damaged_binary_asset_is_refused_with_its_name() {
    let n = DEFAULT_ASSET_POSTCARD.len();
    for bytes in [&DEFAULT_ASSET_POSTCARD[..n / 2], &[0xff; 16][..], &[][..]] {
        let e = ModelAsset::from_postcard(bytes, "damaged.postcard").expect_err("refused");
        let text = e.to_string();
        assert!(
            text.starts_with("damaged.postcard: ") && text.contains("UPDATE_ASSETS=1"),
            "{text}"
        );
    }
}

fn refused(text: &str) -> String {
    match ModelAsset::from_toml_str(text, "bad.toml") {
        Ok(_) => panic!("a bad asset was accepted"),
        Err(e) => {
            let s = e.to_string();
            assert!(s.starts_with("bad.toml"), "message names the file: {s}");
            if let AssetError::Invalid { field, .. } = &e {
                assert!(!field.is_empty());
            }
            s
        }
    }
}

#[test]
fn bad_assets_are_refused_with_file_and_field() {
    let good = DEFAULT_ASSET_TOML;
    // A missing element: drop the last [[elements]] table and everything after it.
    let cut = good.rfind("[[elements]]").expect("has elements");
    let msg = refused(&good[..cut]);
    assert!(msg.contains("elements") && msg.contains("38"), "{msg}");

    // A NaN coordinate.
    let nan = good.replacen("AI = [0.197007, 0.0, 0.0]", "AI = [nan, 0.0, 0.0]", 1);
    assert_ne!(nan, good);
    let msg = refused(&nan);
    assert!(msg.contains("bones.scapula.landmarks.AI"), "{msg}");

    // An unknown bone name.
    let unknown = good.replacen("bone = \"thorax\"", "bone = \"pelvis\"", 1);
    let msg = refused(&unknown);
    assert!(msg.contains("pelvis") && msg.contains("bone"), "{msg}");

    // A negative PCSA.
    let first = good.find("pcsa_cm2 = ").expect("pcsa");
    let end = first + good[first..].find('\n').expect("line");
    let neg = format!("{}pcsa_cm2 = -3.0{}", &good[..first], &good[end..]);
    let msg = refused(&neg);
    assert!(msg.contains("elements[0].pcsa_cm2"), "{msg}");

    // A truncated file.
    let msg = refused(&good[..good.len() / 3]);
    assert!(!msg.is_empty());
}

#[test]
fn out_of_range_posture_is_an_error() {
    let e =
        Posture::from_degrees(0.0, 200.0, 0.0, 0.0, 0.0, 0.0).expect_err("elevation 200° refused");
    assert_eq!(e.field, "elevation");
    assert!(e.to_string().contains("elevation"));
    assert!(Posture::from_degrees(f64::NAN, 10.0, 0.0, 0.0, 0.0, 0.0).is_err());
    assert!(Posture::from_degrees(0.0, 10.0, 0.0, -5.0, 0.0, 0.0).is_err());
}
