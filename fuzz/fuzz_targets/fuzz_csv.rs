//! Arbitrary bytes into the CSV reader (every marker, and only those the default landmark map
//! uses), then through the axis check, gap filling and landmark mapping: none may panic
//! (src/motion/csv.rs, src/motion/axes.rs). The seed corpus has the missing-sample tokens.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::motion::{axes, csv, fill_gaps, to_motion, LandmarkMap};

fuzz_target!(|data: &[u8]| {
    let map = LandmarkMap::default();
    if let Ok(mut read) = csv::parse_csv_bytes_selected(data, "fuzz.csv", &|n: &[String]| map.used_markers(n))
    {
        let _ = axes::orient(&mut read.data, &map, None);
    }
    if let Ok(mut read) = csv::parse_csv_bytes(data, "fuzz.csv") {
        let _ = fill_gaps(&mut read.data, 5);
        let _ = to_motion(&read.data, &map, &["IJ"]);
    }
});
