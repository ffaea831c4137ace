//! Motion input (docs/model.md §2.3–§2.4): landmark trajectories from files (TRC, C3D, CSV), the
//! landmark map from lab marker names to model landmarks, gap handling, filtering and
//! differentiation. Reach synthesis produces the same [`Motion`].
//!
//! In: a file path (or synthesized trajectories). Out: a [`Motion`] in the lab frame, metres.
//!
//! ```text
//! file ── trc::read_trc / csv::read_csv / c3d::read_c3d ──▶ MarkerData (metres, gaps = None)
//!      ── gaps::fill_gaps (explicit, reported) ──▶ MarkerData without gaps
//!      ── landmarks::to_motion (LandmarkMap, EJC/WJC) ──▶ Motion
//!      ── filter::low_pass_trajectory, filter::derivatives ──▶ smoothed positions, velocities,
//!         accelerations (docs/model.md §2.4)
//! ```
//!
//! Every reader validates its input (see [`MarkerData::validate`]) and returns a
//! [`MotionError`] naming the file, line or frame, marker and what to do; none panics on bad
//! input. Frame numbers in messages are 1-based (the first sample is frame 1, as in a TRC
//! `Frame#` column); indices in structs are 0-based.

pub mod axes;
pub mod c3d;
pub mod csv;
pub mod data;
pub mod error;
pub mod filter;
pub mod gaps;
pub mod hand;
pub mod joint_centres;
pub mod landmarks;
pub mod postures;
pub mod reach;
pub mod trc;

pub use axes::{Axes, AxesReport};
pub(crate) use data::{check_times, frame_at, parse_number, parse_sample};
pub use data::{parse_unit, LengthUnit, MarkerData, MarkerSelect, Motion, MIN_FRAMES};
pub use error::MotionError;
pub(crate) use error::{decode_text, read_bytes, write_atomically};
pub use gaps::{fill_gaps, FilledGap, GapReport};
pub use landmarks::{to_motion, LandmarkMap};
pub use postures::postures_from_landmarks;

/// A motion file read and mapped to model landmarks, with what was done to it.
#[derive(Clone, Debug)]
pub struct LoadedMotion {
    /// Landmark trajectories.
    pub motion: Motion,
    /// Gaps that were filled (reported, never silent).
    pub gaps: GapReport,
    /// Where the length unit came from (CSV only: declared or detected).
    pub unit_note: Option<String>,
    /// Markers implausibly far from the others ([`MarkerData::implausible_markers`]; the
    /// command line refuses them unless `--allow-implausible`).
    pub implausible: Vec<String>,
    /// The axis convention the file was read in and how it was known ([`axes::orient`]).
    pub axes: AxesReport,
}

/// Landmarks a motion file must give (directly or as midpoints) for the arm's inverse dynamics.
/// `grip` is required where the file has a marker for it; without one (and without hand
/// markers) the pipeline places the hand from the forearm ([`hand`]).
pub const REQUIRED_ARM_LANDMARKS: [&str; 3] = ["EJC", "WJC", "grip"];

/// The required landmarks for `data` read with `map`: [`REQUIRED_ARM_LANDMARKS`], less `grip`
/// when no marker carries it.
fn required_for(data: &MarkerData, map: &LandmarkMap) -> Vec<&'static str> {
    REQUIRED_ARM_LANDMARKS
        .into_iter()
        .filter(|l| *l != "grip" || map.find_marker(l, data).is_some())
        .collect()
}

/// Default longest gap filled by interpolation \[frames\] (0.4 s at 25 Hz).
pub const DEFAULT_MAX_GAP_FRAMES: usize = 10;

/// Read a TRC, C3D or CSV motion file (by extension), fill gaps up to `max_gap_frames` (reported)
/// and map its markers to model landmarks. The one entry point for files: the CLI and the app
/// use it alike.
pub fn load_motion_file(
    path: &std::path::Path,
    map: &LandmarkMap,
    max_gap_frames: usize,
) -> Result<LoadedMotion, MotionError> {
    load_motion_file_in(path, map, max_gap_frames, None)
}

/// [`load_motion_file`] with the file's axis convention (`--axes`; `None`: read it from the
/// thorax markers, else ShoulderLab's `zup`; [`axes`]).
pub fn load_motion_file_in(
    path: &std::path::Path,
    map: &LandmarkMap,
    max_gap_frames: usize,
    axes: Option<Axes>,
) -> Result<LoadedMotion, MotionError> {
    let name = path.display().to_string();
    // Refuse an unknown type before reading a possibly large file.
    motion_file_kind(&name)?;
    load_motion_bytes_in(&name, &read_bytes(path)?, map, max_gap_frames, axes)
}

/// Fill the gaps of the markers the landmark map uses, and only those (a gap in a marker the
/// calculation never reads is not an error): strictly for the markers of the required
/// landmarks (directly, or the two a midpoint is made of); for the optional landmarks'
/// markers where it can be done (a marker left with a gap is left out of the motion by
/// [`to_motion`]).
fn fill_used_gaps(
    data: &mut MarkerData,
    map: &LandmarkMap,
    max_gap_frames: usize,
) -> Result<GapReport, MotionError> {
    let mut required: Vec<String> = Vec::new();
    for r in required_for(data, map) {
        match map.find_marker(r, data) {
            Some(m) => required.push(m.to_string()),
            None => {
                for (landmark, a, b) in landmarks::MIDPOINT_LANDMARKS {
                    if *landmark == r {
                        required.extend(
                            [a, b]
                                .iter()
                                .filter_map(|l| map.find_marker(l, data))
                                .map(str::to_string),
                        );
                    }
                }
            }
        }
    }
    required.sort();
    required.dedup();
    let names: Vec<&str> = required.iter().map(String::as_str).collect();
    let mut report = gaps::fill_gaps_of(data, &names, max_gap_frames)?;
    let optional: Vec<String> = map
        .candidates
        .keys()
        .filter_map(|l| map.find_marker(l, data))
        .map(str::to_string)
        .filter(|m| !required.contains(m))
        .collect();
    for m in optional {
        if let Ok(r) = gaps::fill_gaps_of(data, &[m.as_str()], max_gap_frames) {
            report.filled.extend(r.filled);
        }
    }
    Ok(report)
}

/// The motion file type from a file name's extension (`trc`, `c3d` or `csv`, any case).
fn motion_file_kind(name: &str) -> Result<&'static str, MotionError> {
    let ext = std::path::Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    match ext.as_str() {
        "trc" => Ok("trc"),
        "c3d" => Ok("c3d"),
        "csv" => Ok("csv"),
        _ => Err(MotionError::Invalid {
            file: name.to_string(),
            message: "unknown motion file type: use .trc, .c3d or .csv".into(),
        }),
    }
}

/// [`load_motion_file`] for a file already in memory (the browser's file picker): `name` gives
/// the type by its extension and names the file in messages.
pub fn load_motion_bytes(
    name: &str,
    bytes: &[u8],
    map: &LandmarkMap,
    max_gap_frames: usize,
) -> Result<LoadedMotion, MotionError> {
    load_motion_bytes_in(name, bytes, map, max_gap_frames, None)
}

/// [`load_motion_bytes`] with the file's axis convention ([`load_motion_file_in`]). Only the
/// markers `map` uses are read ([`LandmarkMap::used_markers`]): the others' columns are not
/// parsed, whatever they hold.
pub fn load_motion_bytes_in(
    name: &str,
    bytes: &[u8],
    map: &LandmarkMap,
    max_gap_frames: usize,
    axes: Option<Axes>,
) -> Result<LoadedMotion, MotionError> {
    let select = |names: &[String]| map.used_markers(names);
    let (data, unit_note) = match motion_file_kind(name)? {
        "trc" => (trc::parse_trc_bytes_selected(bytes, name, &select)?, None),
        "c3d" => {
            let mut d = c3d::parse_c3d_bytes(bytes, name)?;
            let names: Vec<String> = d.markers.keys().cloned().collect();
            let keep = map.used_markers(&names);
            for (n, k) in names.iter().zip(keep) {
                if !k {
                    d.markers.remove(n);
                }
            }
            (d, None)
        }
        _ => {
            let c = csv::parse_csv_bytes_selected(bytes, name, &select)?;
            let unit = match c.unit {
                LengthUnit::M => "m",
                LengthUnit::Cm => "cm",
                LengthUnit::Mm => "mm",
            };
            let how = match c.unit_source {
                csv::UnitSource::Declared => "declared by `# units=`",
                csv::UnitSource::Detected => "detected from the coordinates' size",
            };
            let note = format!("length unit {unit} ({how})");
            (c.data, Some(note))
        }
    };
    let mut loaded = load_marker_data_in(data, map, max_gap_frames, axes)?;
    loaded.unit_note = unit_note;
    Ok(loaded)
}

/// Marker data already in memory and in metres (e.g. numpy arrays from the Python package),
/// mapped as a file's are: validated ([`MarkerData::validate`]), its implausible markers
/// listed, the gaps (`None` samples) of the markers the landmark map uses filled up to
/// `max_gap_frames` (reported), then mapped to model landmarks. The axes are read from the
/// thorax markers ([`load_marker_data_in`] takes a convention).
pub fn load_marker_data(
    data: MarkerData,
    map: &LandmarkMap,
    max_gap_frames: usize,
) -> Result<LoadedMotion, MotionError> {
    load_marker_data_in(data, map, max_gap_frames, None)
}

/// [`load_marker_data`] with the data's axis convention (`None`: read from the thorax
/// markers, else `zup`; [`axes::orient`]).
pub fn load_marker_data_in(
    mut data: MarkerData,
    map: &LandmarkMap,
    max_gap_frames: usize,
    axes: Option<Axes>,
) -> Result<LoadedMotion, MotionError> {
    data.validate()?;
    let implausible = data.implausible_markers();
    let axes = axes::orient(&mut data, map, axes)?;
    let gaps = fill_used_gaps(&mut data, map, max_gap_frames)?;
    let motion = to_motion(&data, map, &required_for(&data, map))?;
    Ok(LoadedMotion {
        motion,
        gaps,
        unit_note: None,
        implausible,
        axes,
    })
}
