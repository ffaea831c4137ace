//! Users' own regression tests (`shoulderlab check DIR`): a folder of cases, each a scenario
//! file with the results it is expected to give, compared within tolerances.
//!
//! In: a folder. Out: its [`Case`]s ([`find_cases`]); for each, the expected numbers
//! ([`Expected`], read from its expectation file) compared with an evaluation's
//! ([`values_of`], [`Expected::compare`]), the expected images compared with rendered ones
//! ([`compare_images`]; the rendering itself is the caller's, since the renderer is a layer
//! above), and the outcome of every case as one line ([`CaseResult::line`]) and as a JUnit XML
//! report ([`junit_xml`]) that CI systems read.
//!
//! # The folder
//! ```text
//! DIR/
//!   reach.toml              a case: a scenario file (`shoulderlab run --scenario reach.toml`)
//!   reach.expected.json     its expectations: named values with tolerances, images
//!   reach.hold.png          its expected image `hold` (named in reach.expected.json)
//!   posture/overhead.toml   cases may sit in subfolders (the case is `posture/overhead`)
//! ```
//! Every `*.toml` file under `DIR` is a case, except in folders whose name starts with `.`
//! and the folder of actual results ([`ACTUAL_FOLDER`]). A case without an expectation file
//! fails, saying to run `shoulderlab check DIR --update`.
//!
//! # The expectation file (`NAME.expected.json`, [`EXPECTED_SCHEMA`])
//! ```json
//! {
//!   "schema": 1,
//!   "values": {
//!     "torque.dynamic.max_nm": { "value": 9.87, "abs": 0.001, "rel": 0.0001 },
//!     "frames.unsolved": { "value": 0, "abs": 0, "rel": 0 }
//!   },
//!   "images": [ { "name": "hold", "view": "oblique", "width": 320, "height": 240 } ]
//! }
//! ```
//! A value passes when |actual − expected| ≤ `abs` + `rel` · |expected| (the rule of numpy's
//! `isclose`); `null` is a value that no solved frame gives (e.g. the peak nMFP of a trial with
//! no frame solved), and passes only against `null`. Only the values named in the file are
//! compared: delete a line to stop checking it, add one of [`value_names`] to start. The
//! default set (written by `--update` for a new case, [`DEFAULT_VALUES`]) is the summary's
//! torques (dynamic and static: max, mean, integrated), effort by eqs 7 and 8 (reaches), the
//! peak nMFP of each of the 38 elements, the peak GH contact force and the number of frames
//! not solved. `--update` rewrites the values and images and keeps each value's tolerances and
//! each image's settings.
//!
//! # Images
//! An image ([`ImageSpec`]) is the trial drawn as `shoulderlab render` draws it (a view, a
//! size, a frame or time; optionally the reach envelope), compared pixel by pixel: a pixel
//! differs when a channel differs by more than `channel_tolerance` (0–255), and the image
//! fails when more than `max_differing_fraction` of its pixels differ. The defaults are the
//! project's own golden images' ([`GOLDEN_CHANNEL_TOLERANCE`], [`GOLDEN_MAX_DIFFERING`]).
//! Pixels depend on the GPU adapter that draws them: images made on one adapter (the
//! project's are made on Mesa's llvmpipe CPU adapter) may differ on another by more than
//! that. The expectation records the adapter that drew it (`adapter`), and a failure on
//! another adapter says so.

pub mod expect;
pub mod image;
pub mod junit;
pub mod result;

use std::path::{Path, PathBuf};

pub use expect::{
    value_names, values_of, Expected, ExpectedValue, Mismatch, DEFAULT_VALUES, EXPECTED_SCHEMA,
};
pub use image::{
    compare_images, EnvelopeImage, ImageOutcome, ImageSpec, GOLDEN_CHANNEL_TOLERANCE,
    GOLDEN_MAX_DIFFERING,
};
pub use junit::junit_xml;
pub use result::{CaseOutcome, CaseResult};

/// The folder (inside the cases' folder, unless `--out` names another) that receives the
/// actual results and diff images of failed cases; never read as cases.
pub const ACTUAL_FOLDER: &str = "actual";

/// The end of an expectation file's name: `NAME.expected.json` beside `NAME.toml`.
pub const EXPECTED_SUFFIX: &str = ".expected.json";

/// One case of a check folder (module docs): its name and its files.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Case {
    /// The case's name: its scenario file's path under the folder, without `.toml`, with `/`
    /// between folders (`posture/overhead`).
    pub name: String,
    /// The scenario file.
    pub scenario: PathBuf,
    /// The expectation file (may not exist yet).
    pub expected: PathBuf,
}

impl Case {
    /// The case for the scenario file `scenario` found under `root`.
    pub fn new(root: &Path, scenario: &Path) -> Self {
        let rel = scenario.strip_prefix(root).unwrap_or(scenario);
        let name = rel
            .with_extension("")
            .iter()
            .map(|p| p.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join("/");
        let stem = scenario
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let expected = scenario.with_file_name(format!("{stem}{EXPECTED_SUFFIX}"));
        Self {
            name,
            scenario: scenario.to_path_buf(),
            expected,
        }
    }

    /// The folder that holds the case's files.
    pub fn folder(&self) -> &Path {
        self.scenario.parent().unwrap_or(Path::new("."))
    }

    /// The file name stem of the case's files (`reach` for `reach.toml`).
    pub fn stem(&self) -> String {
        self.scenario
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// The expected image `image` of this case: `NAME.IMAGE.png` beside the scenario file.
    pub fn image_file(&self, image: &str) -> PathBuf {
        self.folder().join(format!("{}.{image}.png", self.stem()))
    }
}

/// A check folder that cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// The folder, or a folder in it, cannot be listed.
    #[error("{}: cannot read the folder: {source}", path.display())]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The folder has no case.
    #[error("{}: no case found (a case is a scenario file NAME.toml, with NAME.expected.json beside it once `shoulderlab check DIR --update` has written it)", path.display())]
    NoCase {
        /// The folder.
        path: PathBuf,
    },
    /// An expectation file that cannot be read or is not one.
    #[error("{}: {message}", path.display())]
    Expected {
        /// The file.
        path: PathBuf,
        /// What is wrong and what to do.
        message: String,
    },
}

/// Every case under `dir` (module docs), sorted by name. `skip` is a folder not to descend into
/// (the actual results' folder when it lies inside `dir`).
pub fn find_cases(dir: &Path, skip: Option<&Path>) -> Result<Vec<Case>, CheckError> {
    let mut files = Vec::new();
    collect(dir, dir, skip, &mut files)?;
    if files.is_empty() {
        return Err(CheckError::NoCase {
            path: dir.to_path_buf(),
        });
    }
    let mut cases: Vec<Case> = files.iter().map(|f| Case::new(dir, f)).collect();
    cases.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(cases)
}

fn collect(
    root: &Path,
    dir: &Path,
    skip: Option<&Path>,
    out: &mut Vec<PathBuf>,
) -> Result<(), CheckError> {
    let folder_error = |source| CheckError::Folder {
        path: dir.to_path_buf(),
        source,
    };
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(folder_error)?
        .map(|e| e.map(|e| e.path()))
        .collect::<Result<_, _>>()
        .map_err(folder_error)?;
    entries.sort();
    for p in entries {
        let name = p
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if p.is_dir() {
            let skipped = name.starts_with('.')
                || (dir == root && name == ACTUAL_FOLDER)
                || skip.is_some_and(|s| same_path(s, &p));
            if !skipped {
                collect(root, &p, skip, out)?;
            }
        } else if name.ends_with(".toml") && p.is_file() {
            out.push(p);
        }
    }
    Ok(())
}

fn same_path(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_are_the_scenario_files_under_the_folder_but_not_the_actual_results() {
        let dir = std::env::temp_dir().join(format!("shoulderlab-cases-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for f in [
            "b.toml",
            "a.toml",
            "a.expected.json",
            "sub/c.toml",
            "actual/a.toml",
            ".hidden/d.toml",
            "notes.md",
        ] {
            let p = dir.join(f);
            std::fs::create_dir_all(p.parent().expect("parent")).expect("dir");
            std::fs::write(&p, "").expect("write");
        }
        let cases = find_cases(&dir, None).expect("cases");
        let names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["a", "b", "sub/c"]);
        assert_eq!(cases[2].expected, dir.join("sub/c.expected.json"));
        assert_eq!(cases[0].image_file("hold"), dir.join("a.hold.png"));
        let skip = dir.join("sub");
        let cases = find_cases(&dir, Some(&skip)).expect("cases");
        assert_eq!(cases.len(), 2);
        let empty = dir.join("actual");
        std::fs::remove_file(empty.join("a.toml")).expect("rm");
        let e = find_cases(&empty, None).expect_err("no case");
        assert!(e.to_string().contains("no case found"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
