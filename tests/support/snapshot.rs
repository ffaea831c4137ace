//! Golden-image comparison: the one tolerance every snapshot test uses.
//!
//! `tests/snapshots/<name>.png` is the golden. `UPDATE_SNAPSHOTS=1` rewrites it; a missing
//! golden fails. On a mismatch the actual image and a diff image are written to
//! `target/snapshot-failures/` to look at.

#![allow(dead_code)]

use std::path::PathBuf;

use shoulderlab::scene::image::{ImageDiff, RgbaImage};

/// A pixel differs when a channel differs by more than this (0–255): the tolerance of users'
/// image checks too (`shoulderlab::check`), so both are one number.
pub const CHANNEL_THRESHOLD: u8 = shoulderlab::check::GOLDEN_CHANNEL_TOLERANCE;
/// At most this fraction of pixels may differ: 3 pixels of a 320 × 240 golden
/// (`shoulderlab::check::GOLDEN_MAX_DIFFERING` says why it can be this tight).
pub const MAX_DIFFERING_FRACTION: f64 = shoulderlab::check::GOLDEN_MAX_DIFFERING;

pub fn snapshot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// Whether `diff` is within the tolerance.
pub fn within_tolerance(diff: &ImageDiff) -> bool {
    (diff.differing as f64) <= MAX_DIFFERING_FRACTION * diff.total as f64
}

/// Compare `image` with the golden `name`, or rewrite the golden when UPDATE_SNAPSHOTS=1.
pub fn assert_snapshot(name: &str, image: &RgbaImage) {
    let path = snapshot_dir().join(format!("{name}.png"));
    if std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(snapshot_dir()).expect("snapshot dir");
        image.write_png(&path).expect("write golden");
        eprintln!("updated {}", path.display());
        return;
    }
    let golden = RgbaImage::read_png(&path).unwrap_or_else(|e| {
        panic!("golden image missing or unreadable ({e}); run the test with UPDATE_SNAPSHOTS=1 to create it, then look at it")
    });
    let diff = golden.diff(image, CHANNEL_THRESHOLD).unwrap_or_else(|| {
        panic!(
            "{name}: size {}×{} differs from the golden's {}×{}",
            image.width, image.height, golden.width, golden.height
        )
    });
    if !within_tolerance(&diff) {
        let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/snapshot-failures");
        let _ = std::fs::create_dir_all(&dir);
        let _ = image.write_png(&dir.join(format!("{name}.actual.png")));
        if let Some(d) = golden.diff_image(image, CHANNEL_THRESHOLD) {
            let _ = d.write_png(&dir.join(format!("{name}.diff.png")));
        }
        panic!(
            "{name}: {} of {} pixels differ by more than {CHANNEL_THRESHOLD} (largest {}); see {}",
            diff.differing,
            diff.total,
            diff.max_channel,
            dir.display()
        );
    }
}
