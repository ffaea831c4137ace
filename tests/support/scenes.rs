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
    }
}
