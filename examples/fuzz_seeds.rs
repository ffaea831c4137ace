//! Pick a fuzz target's seed corpus from a grown corpus, without a sanitizer build: every input
//! is run through the target's readers, grouped by what the readers make of it (its outcome
//! class: accepted, and how far downstream it got, with its shape bucketed; or refused, by the
//! error's first and last lines with their numbers and quoted names masked), and the smallest inputs of each class are
//! kept (fuzz/README.md, "Seed corpora").
//!
//! ```sh
//! cargo run --no-default-features --example fuzz_seeds -- fuzz_trc fuzz/corpus/fuzz_trc fuzz/seeds/fuzz_trc 2
//! ```
//! (TARGET, the grown corpus, the seed folder to write (created; files named as in the corpus),
//! and how many inputs to keep per class.)

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use shoulderlab::analysis::{parse_emg_csv, parse_trials_csv};
use shoulderlab::effort::parse_ratings_csv;
use shoulderlab::motion::{
    c3d, csv, fill_gaps, load_motion_bytes, to_motion, trc, LandmarkMap, MarkerData,
    DEFAULT_MAX_GAP_FRAMES,
};

/// An error message's first and last lines (a TOML error quotes the offending source between
/// them) with their numbers and quoted parts masked: the class of the refusal.
fn class(e: &dyn std::fmt::Display) -> String {
    let full = e.to_string();
    let lines: Vec<&str> = full.lines().filter(|l| !l.trim().is_empty()).collect();
    let text = match (lines.first(), lines.last()) {
        (Some(a), Some(b)) if lines.len() > 1 => format!("{a} … {b}"),
        (Some(a), _) => a.to_string(),
        _ => String::new(),
    };
    let mut out = String::new();
    let mut quoted = None;
    for c in text.chars() {
        match quoted {
            Some(q) if c == q => {
                quoted = None;
                out.push(c);
            }
            Some(_) => {}
            None if c == '"' || c == '`' => {
                quoted = Some(c);
                out.push(c);
                out.push('…');
            }
            None if c.is_ascii_digit() => {
                if !out.ends_with('#') {
                    out.push('#');
                }
            }
            None => out.push(c),
        }
    }
    out.chars().take(160).collect()
}

/// ⌈log2(n + 1)⌉: sizes 0, 1, 2–3, 4–7, … fall in one bucket each.
fn bucket(n: usize) -> u32 {
    usize::BITS - n.leading_zeros()
}

fn markers_shape(m: &MarkerData) -> String {
    let gaps = m.markers.values().any(|v| v.iter().any(Option::is_none));
    format!(
        "markers {} frames {} gaps {gaps}",
        bucket(m.markers.len()),
        bucket(m.times_s.len())
    )
}

/// What the target's readers make of `data` (the module docs).
fn outcome(target: &str, data: &[u8]) -> String {
    let text = std::str::from_utf8(data);
    match target {
        "fuzz_trc" => match trc::parse_trc_bytes(data, "fuzz.trc") {
            Ok(mut m) => {
                let shape = markers_shape(&m);
                let gaps = fill_gaps(&mut m, 5).map(|_| ()).map_err(|e| class(&e));
                let motion = to_motion(&m, &LandmarkMap::default(), &[])
                    .map(|_| ())
                    .map_err(|e| class(&e));
                format!("ok {shape}; gaps {gaps:?}; motion {motion:?}")
            }
            Err(e) => format!("err {}", class(&e)),
        },
        "fuzz_trc_run" => match load_motion_bytes(
            "fuzz.trc",
            data,
            &LandmarkMap::default(),
            DEFAULT_MAX_GAP_FRAMES,
        ) {
            Ok(l) => format!(
                "ok frames {} implausible {}",
                bucket(l.motion.len()),
                l.implausible.len().min(3)
            ),
            Err(e) => format!("err {}", class(&e)),
        },
        "fuzz_csv" => match csv::parse_csv_bytes(data, "fuzz.csv") {
            Ok(mut r) => {
                let shape = markers_shape(&r.data);
                let gaps = fill_gaps(&mut r.data, 5).map(|_| ()).map_err(|e| class(&e));
                let motion = to_motion(&r.data, &LandmarkMap::default(), &["IJ"])
                    .map(|_| ())
                    .map_err(|e| class(&e));
                format!("ok {shape}; gaps {gaps:?}; motion {motion:?}")
            }
            Err(e) => format!("err {}", class(&e)),
        },
        "fuzz_c3d" => match c3d::parse_c3d_bytes(data, "fuzz.c3d") {
            Ok(m) => format!("ok {}", markers_shape(&m)),
            Err(e) => format!("err {}", class(&e)),
        },
        _ => {
            let Ok(text) = text else {
                return "not utf-8".into();
            };
            match target {
                "fuzz_landmarks" => match LandmarkMap::from_config_str(text, "fuzz.toml") {
                    Ok(m) => format!("ok {}", bucket(m.candidates.len())),
                    Err(e) => format!("err {}", class(&e)),
                },
                "fuzz_ratings" => match parse_ratings_csv(text, "fuzz.csv") {
                    Ok(t) => format!("ok implausible {}", t.implausible().len().min(3)),
                    Err(e) => format!("err {}", class(&e)),
                },
                "fuzz_emg" => match parse_emg_csv(text, "fuzz.csv") {
                    Ok(_) => "ok".into(),
                    Err(e) => format!("err {}", class(&e)),
                },
                "fuzz_trials" => match parse_trials_csv(text, "fuzz.csv") {
                    Ok(rows) => format!("ok rows {}", bucket(rows.len())),
                    Err(e) => format!("err {}", class(&e)),
                },
                other => format!("unknown target {other}"),
            }
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [target, corpus, seeds, keep] = &args[..] else {
        return Err("usage: fuzz_seeds TARGET CORPUS SEEDS KEEP_PER_CLASS".into());
    };
    let keep: usize = keep.parse()?;
    let mut files: Vec<(u64, PathBuf)> = std::fs::read_dir(corpus)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .map(|p| (p.metadata().map(|m| m.len()).unwrap_or(u64::MAX), p))
        .collect();
    // Smallest first; ties by name, so that the choice is the same on every run.
    files.sort();
    let quiet = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let mut classes: BTreeMap<String, Vec<&Path>> = BTreeMap::new();
    for (_, p) in &files {
        let data = std::fs::read(p)?;
        let key = std::panic::catch_unwind(|| outcome(target, &data))
            .unwrap_or_else(|_| "panic".to_string());
        let kept = classes.entry(key).or_default();
        if kept.len() < keep {
            kept.push(p);
        }
    }
    std::panic::set_hook(quiet);
    std::fs::create_dir_all(seeds)?;
    let mut bytes = 0;
    let mut n = 0;
    for p in classes.values().flatten() {
        let name = p.file_name().ok_or("a file name")?;
        std::fs::copy(p, Path::new(seeds).join(name))?;
        bytes += p.metadata()?.len();
        n += 1;
    }
    println!(
        "{target}: {} inputs, {} classes, kept {n} ({bytes} bytes) in {seeds}",
        files.len(),
        classes.len()
    );
    Ok(())
}
