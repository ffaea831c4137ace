//! A fuzzed TRC file through what `torques` and `run` do with it: loading (gaps, landmarks),
//! the plausibility checks, inverse dynamics, the muscle force solve and every output table.
//! None may panic, and no table may hold NaN or inf (src/pipeline, src/export).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::export::{frames_csv, summary_csv, torques_csv};
use shoulderlab::motion::{load_motion_bytes, LandmarkMap, DEFAULT_MAX_GAP_FRAMES};
use shoulderlab::pipeline::{MotionSource, Pipeline};
use shoulderlab::scenario::{implausible_rate, Scenario};

/// Longest trial solved per input (the solve is the slow part).
const MAX_FRAMES: usize = 40;

fn no_non_finite(text: &str) -> bool {
    !text
        .split([',', '\n'])
        .any(|c| matches!(c.trim().to_ascii_lowercase().as_str(), "nan" | "inf" | "-inf"))
}

fuzz_target!(|data: &[u8]| {
    let Ok(loaded) = load_motion_bytes(
        "fuzz.trc",
        data,
        &LandmarkMap::default(),
        DEFAULT_MAX_GAP_FRAMES,
    ) else {
        return;
    };
    let motion = loaded.motion;
    if motion.len() > MAX_FRAMES || implausible_rate(motion.sample_rate_hz).is_some() {
        return;
    }
    if !loaded.implausible.is_empty() {
        return;
    }
    let Ok(mut trial) = Scenario::default().trial() else {
        return;
    };
    trial.source = MotionSource::Motion(motion);
    let Ok(mut p) = Pipeline::new(trial) else {
        return;
    };
    if let Ok((id, _)) = p.dynamics() {
        let t = torques_csv(id);
        // Non-finite torques are empty cells with status `not finite`, never NaN.
        assert!(no_non_finite(&t), "torques CSV holds NaN or inf");
    }
    if let Ok(eval) = p.evaluate() {
        assert!(no_non_finite(&frames_csv(&eval)), "frames CSV holds NaN or inf");
        assert!(no_non_finite(&summary_csv(&eval)), "summary CSV holds NaN or inf");
    }
});
