//! Arbitrary text as a landmark map (TOML): the reader may refuse it, never panic
//! (src/motion/landmarks.rs).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::motion::LandmarkMap;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(map) = LandmarkMap::from_config_str(text, "fuzz.toml") {
            assert!(!map.candidates.is_empty());
        }
    }
});
