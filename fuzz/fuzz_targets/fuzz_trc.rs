//! Arbitrary bytes into the TRC reader (every marker, and only the markers the default landmark
//! map uses), then through the axis check (detected and given), gap filling, landmark mapping,
//! the hand placed from the forearm and the filter: none may panic (src/motion/trc.rs,
//! src/motion/axes.rs, src/motion/hand.rs). The seed corpus has lab-shaped files with the
//! missing-sample tokens (`NaN`, `-nan(ind)`, `-1.#IND`, `1.#QNAN`, `#N/A`), Y-up axes and no
//! hand markers.
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::model::subject::Sex;
use shoulderlab::motion::{axes, fill_gaps, filter, hand, to_motion, trc, Axes, LandmarkMap};

fuzz_target!(|data: &[u8]| {
    let map = LandmarkMap::default();
    if let Ok(selected) = trc::parse_trc_bytes_selected(data, "fuzz.trc", &|n: &[String]| map.used_markers(n))
    {
        for chosen in [None, Some(Axes::ISB), Some(Axes::ZUP)] {
            let mut d = selected.clone();
            let _ = axes::orient(&mut d, &map, chosen);
        }
    }
    if let Ok(mut markers) = trc::parse_trc_bytes(data, "fuzz.trc") {
        let _ = trc::format_trc(&markers, "fuzz.trc");
        let _ = fill_gaps(&mut markers, 5);
        if let Ok(mut motion) = to_motion(&markers, &map, &[]) {
            let _ = hand::place_hand_from_forearm(&mut motion, Sex::Female);
            let _ = filter::low_pass_motion(&motion, filter::DEFAULT_CUTOFF_HZ);
            let _ = filter::motion_derivatives(&motion);
        }
    }
});
