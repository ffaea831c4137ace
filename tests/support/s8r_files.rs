//! The OrthoLoad S8R forward-flexion trial of `../shared/reference/orthoload-s8r-ff`: the lab's
//! motion file and the implant's measured force, or `None` (with a note on stderr) when the
//! reference data are not there, so that a test skips cleanly.

use std::path::{Path, PathBuf};

/// (motion file, measured force file).
pub fn s8r_files() -> Option<(PathBuf, PathBuf)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let refdir = root.join("../shared/reference/orthoload-s8r-ff");
    let trc = refdir.join("transformed_MSffkg1.trc");
    let force = refdir.join("S8R_200809_1_39_MSffkg1_tx.txt");
    if !trc.exists() || !force.exists() {
        eprintln!("skipped: {} not found", refdir.display());
        return None;
    }
    Some((trc, force))
}
