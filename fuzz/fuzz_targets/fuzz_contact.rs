//! Arbitrary bytes into the measured contact-force readers (OrthoLoad text and CSV, in every
//! frame), then compared with a small predicted series at several offsets: none may panic
//! (src/analysis/contact.rs).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shoulderlab::analysis::contact::{compare_contact, parse_contact_bytes, ContactFrame};
use shoulderlab::math::Vec3;

fuzz_target!(|data: &[u8]| {
    for frame in [None, Some(ContactFrame::Glenoid), Some(ContactFrame::Lab)] {
        if let Ok(m) = parse_contact_bytes(data, "fuzz.txt", frame, Some(800.0)) {
            let times: Vec<f64> = (0..20).map(|i| i as f64 * 0.05).collect();
            let pred: Vec<Option<Vec3>> = times
                .iter()
                .map(|t| (*t != 0.5).then(|| Vec3::new(10.0, -200.0 * t, 50.0)))
                .collect();
            for offset in [0.0, m.default_offset_s, -1e300, f64::NAN] {
                let _ = compare_contact(&times, &pred, &m, offset, 800.0);
            }
        }
    }
});
