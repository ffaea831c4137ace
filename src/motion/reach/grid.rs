//! The study grid of reach targets (docs/model.md §2.2, dissertation §2.3.7).
//!
//! In: azimuths, elevations, distances. Out: [`Target`]s.

use super::types::Target;

/// The dissertation's study grid (docs/model.md §2.2): 5 azimuths × 3 elevations × 2 distances,
/// minus elevation 0 at azimuths −30° and 0° (occluded by the bench): 26 targets; with the three
/// loads (0, 25, 50 %) these are the 78 unique reaches.
pub fn dissertation_targets() -> Vec<Target> {
    grid_targets(
        &[-30.0, 0.0, 45.0, 90.0, 120.0],
        &[0.0, 35.0, 70.0],
        &[60.0, 85.0],
    )
    .into_iter()
    .filter(|t| !(t.elevation_deg == 0.0 && (t.azimuth_deg == -30.0 || t.azimuth_deg == 0.0)))
    .collect()
}

/// The three hand loads of the study [% of strength].
pub const DISSERTATION_LOADS_PCT: [f64; 3] = [0.0, 25.0, 50.0];

/// A custom full grid of targets.
pub fn grid_targets(azimuths: &[f64], elevations: &[f64], distances: &[f64]) -> Vec<Target> {
    let mut v = Vec::new();
    for &a in azimuths {
        for &e in elevations {
            for &d in distances {
                v.push(Target {
                    azimuth_deg: a,
                    elevation_deg: e,
                    distance_pct: d,
                });
            }
        }
    }
    v
}
