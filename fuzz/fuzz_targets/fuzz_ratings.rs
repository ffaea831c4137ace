//! Arbitrary text as a ratings CSV, then the plausibility check and every fit: none may panic
//! (src/effort/reader.rs, fit.rs, report.rs).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::effort::{fit_effort, parse_ratings_csv};

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(table) = parse_ratings_csv(text, "fuzz.csv") {
            let _ = table.implausible();
            let _ = fit_effort(&table).to_string();
        }
    }
});
