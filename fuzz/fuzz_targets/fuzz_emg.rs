//! Arbitrary text as an EMG CSV: the reader may refuse it, never panic (src/analysis/emg.rs).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::analysis::parse_emg_csv;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_emg_csv(text, "fuzz.csv");
    }
});
