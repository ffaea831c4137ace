//! Evaluated trials for the scene and render tests.

#![allow(dead_code)]

use shoulderlab::model::subject::Subject;
use shoulderlab::motion::reach::Target;
use shoulderlab::pipeline::{Evaluation, Load, Pipeline, Trial};
use shoulderlab::scene::{BoneMeshes, SceneSource};

/// A solved reach: (pipeline, evaluation).
pub fn reach(
    subject: &str,
    azimuth: f64,
    elevation: f64,
    distance: f64,
    load_pct: f64,
) -> (Pipeline, Evaluation) {
    let subject = Subject::preset(subject).expect("preset");
    let trial = Trial::reach(
        subject,
        Target {
            azimuth_deg: azimuth,
            elevation_deg: elevation,
            distance_pct: distance,
        },
        Load::PercentOfStrength(load_pct),
    );
    let mut p = Pipeline::new(trial).expect("trial");
    let e = p.evaluate().expect("evaluation");
    (p, e)
}

/// The middle of the hold (the reach synthesizer's default timing: rest 0.5 s, reach 1.5 s,
/// hold 3 s).
pub const HOLD_MID_S: f64 = 3.5;

/// The scene source of a solved trial (ϑ as the trial was solved with).
pub fn source<'a>(p: &'a Pipeline, e: &'a Evaluation, bones: &'a BoneMeshes) -> SceneSource<'a> {
    SceneSource {
        model: p.model(),
        evaluation: e,
        bones,
        stability_multiplier: p.trial().params.stability_multiplier,
        first_frame: 0,
    }
}

/// The reach envelope of the mean male with no load over a coarse grid (5 azimuths × 5
/// elevations × 4 distances: 100 points), for the scene and render tests.
pub fn coarse_envelope() -> shoulderlab::envelope::Envelope {
    use shoulderlab::envelope::{compute_envelope, EnvelopeGrid, EnvelopeProgress, GridAxis};
    let s = shoulderlab::scenario::Scenario {
        load: Load::Kg(0.0),
        ..shoulderlab::scenario::Scenario::default()
    };
    let grid = EnvelopeGrid {
        azimuth: GridAxis::new(-45.0, 135.0, 45.0),
        elevation: GridAxis::new(-30.0, 90.0, 30.0),
        distance: GridAxis::new(40.0, 100.0, 20.0),
    };
    compute_envelope(
        &s.trial().expect("trial"),
        &shoulderlab::model::asset::ModelAsset::default_asset().expect("asset"),
        &grid,
        &s.solve_options(),
        &EnvelopeProgress::new(),
    )
    .expect("envelope")
}
