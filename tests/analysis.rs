//! Evaluation methods (docs/model.md §7): hold window, end of reach, on/off, concordance
//! (eqs 4.7–4.13), Pearson correlation with composite groups, and the EMG file reader. Every
//! expected number is worked out by hand in a comment.

use shoulderlab::analysis::{
    concordance, emg_on, end_of_reach, evaluate, hold_mean, hold_window, mean_in_window, model_on,
    muscle_from_name, parse_emg_csv, pearson, AnalysisError, EvaluationOptions, Measure,
    ModelTrial, OnOff, ReachEndOptions, Undefined,
};
use shoulderlab::model::asset::N_ELEMENTS;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn value(m: Measure) -> f64 {
    m.value().unwrap_or_else(|| panic!("undefined: {m}"))
}

// ───────────────────────────── windows ─────────────────────────────

#[test]
fn hold_window_is_the_middle_second() {
    // 0.0 … 6.0 s at 10 Hz: midpoint 3.0 s, window 2.5 … 3.5 s, samples 2.5, 2.6, …, 3.5 (11).
    let t: Vec<f64> = (0..=60).map(|k| k as f64 * 0.1).collect();
    let w = hold_window(&t).expect("window");
    assert!(close(w.start_s, 2.5, 1e-12) && close(w.end_s, 3.5, 1e-12) && w.covered);
    // Mean of v = t over the window: 3.0.
    assert!(close(hold_mean(&t, &t).expect("mean"), 3.0, 1e-12));
    // Mean of v = t²: Σ (3 + d)² over d = −0.5 … 0.5 step 0.1 is 11·9 + 6·Σd + Σd²
    // = 99 + 0 + 2 (0.01 + 0.04 + 0.09 + 0.16 + 0.25) = 100.1; mean 100.1 / 11 = 9.1.
    let sq: Vec<f64> = t.iter().map(|x| x * x).collect();
    assert!(close(
        mean_in_window(&t, &sq, &w).expect("mean"),
        9.1,
        1e-12
    ));
    // A 0.6 s trial does not cover the window; empty trials have none.
    let short = [0.0, 0.2, 0.4, 0.6];
    assert!(!hold_window(&short).expect("window").covered);
    assert!(hold_window(&[]).is_none());
}

#[test]
fn reach_ends_when_the_torque_settles_for_200_ms() {
    // 25 Hz, 6 s. Torque ramps 0 → 10 N·m over 1.5 s, holds 10 until 4.5 s, ramps back to 0.
    // Hold value 10 (the hold window 2.5–3.5 s is on the plateau); tolerance max(0.1, 5 % of
    // 10) = 0.5 N·m. The ramp 10 t / 1.5 is within 0.5 of 10 from t = 1.425 s: the first
    // sample there is t = 1.44 s (9.6 N·m), and the next 200 ms (1.44 … 1.64 s) all stay
    // within, so the reach ends at 1.44 s (sample 36).
    let t: Vec<f64> = (0..=150).map(|k| k as f64 * 0.04).collect();
    let torque: Vec<f64> = t
        .iter()
        .map(|&x| {
            if x < 1.5 {
                10.0 * x / 1.5
            } else if x <= 4.5 {
                10.0
            } else {
                10.0 * (6.0 - x) / 1.5
            }
        })
        .collect();
    let end = end_of_reach(&t, &torque, &ReachEndOptions::default()).expect("end");
    assert_eq!(end.index, 36);
    assert!(close(end.time_s, 1.44, 1e-12));
    assert!(close(end.reference, 10.0, 1e-12) && close(end.tolerance, 0.5, 1e-12));

    // An overshoot: within tolerance at 1.00–1.12 s (4 samples, 120 ms), out at 1.16–1.56 s
    // (13 N·m), then at 10 N·m from 1.60 s on. 1.00 s fails (1.16 s lies inside its 200 ms),
    // so the reach ends at 1.60 s.
    let torque2: Vec<f64> = t
        .iter()
        .map(|&x| {
            if x < 1.0 - 1e-9 {
                5.0
            } else if x <= 1.12 + 1e-9 {
                10.0
            } else if x < 1.6 - 1e-9 {
                13.0
            } else {
                10.0
            }
        })
        .collect();
    let end = end_of_reach(&t, &torque2, &ReachEndOptions::default()).expect("end");
    assert!(close(end.time_s, 1.60, 1e-12), "{end:?}");

    // A signal that never settles (±3 N·m oscillation, 2.5 Hz): no end of reach.
    let wobble: Vec<f64> = t
        .iter()
        .map(|&x| 10.0 + 3.0 * (2.0 * std::f64::consts::PI * 2.5 * x).sin())
        .collect();
    assert!(end_of_reach(&t, &wobble, &ReachEndOptions::default()).is_none());
}

// ───────────────────────────── on/off, concordance ─────────────────────────────

#[test]
fn on_off_thresholds_are_strict() {
    // nMFP must exceed 0.05; EMG must exceed rest by more than 5 % MVC.
    assert!(!model_on(&[0.01, 0.05, 0.049], 0.05));
    assert!(model_on(&[0.0, 0.051], 0.05));
    assert!(!emg_on(&[3.0, 7.0], 2.0, 5.0)); // 7 − 2 = 5, not > 5
    assert!(emg_on(&[3.0, 7.01], 2.0, 5.0));
    assert!(!model_on(&[], 0.05) && !emg_on(&[], 0.0, 5.0));
}

fn trials(spec: &[(bool, bool, usize)]) -> Vec<OnOff> {
    spec.iter()
        .flat_map(|&(model, emg, n)| std::iter::repeat_n(OnOff { model, emg }, n))
        .collect()
}

#[test]
fn concordance_reproduces_hand_computed_values() {
    // 10 trials: model on & EMG on ×4, model off & EMG on ×1, model on & EMG off ×2,
    // model off & EMG off ×3. Σ EMG_on = 5, Σ EMG_off = 5, Σ MFP_on = 6.
    // On C = 4/5 = 0.8, On D = 1/5 = 0.2, Off D = 2/5 = 0.4, Off C = 3/5 = 0.6,
    // PA_EMG = 5/10 = 0.5, PA_MFP = 6/10 = 0.6, CR = (0.8 + 0.6) / (0.2 + 0.4) = 7/3.
    let c = concordance(&trials(&[
        (true, true, 4),
        (false, true, 1),
        (true, false, 2),
        (false, false, 3),
    ]));
    assert_eq!((c.n, c.n_emg_on, c.n_model_on), (10, 5, 6));
    assert!(close(value(c.on_c), 0.8, 1e-12));
    assert!(close(value(c.on_d), 0.2, 1e-12));
    assert!(close(value(c.off_d), 0.4, 1e-12));
    assert!(close(value(c.off_c), 0.6, 1e-12));
    assert!(close(value(c.pa_emg), 0.5, 1e-12));
    assert!(close(value(c.pa_mfp), 0.6, 1e-12));
    assert!(close(value(c.cr), 7.0 / 3.0, 1e-12));
}

#[test]
fn concordance_divisions_by_zero_are_explicit() {
    // Every trial EMG-on: On C = 1/2, On D = 1/2; Off C, Off D divide by 0; CR has an
    // undefined part.
    let c = concordance(&trials(&[(true, true, 1), (false, true, 1)]));
    assert!(close(value(c.on_c), 0.5, 1e-12));
    assert_eq!(c.off_c, Measure::Undefined(Undefined::NoEmgOffTrials));
    assert_eq!(c.off_d, Measure::Undefined(Undefined::NoEmgOffTrials));
    assert_eq!(c.cr, Measure::Undefined(Undefined::PartUndefined));
    // Every trial EMG-off.
    let c = concordance(&trials(&[(false, false, 3)]));
    assert_eq!(c.on_c, Measure::Undefined(Undefined::NoEmgOnTrials));
    assert!(close(value(c.off_c), 1.0, 1e-12));
    // Perfect agreement both ways: On D + Off D = 0.
    let c = concordance(&trials(&[(true, true, 2), (false, false, 2)]));
    assert_eq!(c.cr, Measure::Undefined(Undefined::NoDiscordance));
    // No trials.
    let c = concordance(&[]);
    assert_eq!(c.pa_emg, Measure::Undefined(Undefined::NoTrials));
    assert!(c.cr.or_nan().is_nan());
}

#[test]
fn pearson_reproduces_a_hand_computed_value() {
    // x = 1, 2, 3, 4; y = 2, 4, 5, 9: x̄ = 2.5, ȳ = 5;
    // Sxy = (−1.5)(−3) + (−0.5)(−1) + (0.5)(0) + (1.5)(4) = 4.5 + 0.5 + 0 + 6 = 11
    // Sxx = 2.25 + 0.25 + 0.25 + 2.25 = 5; Syy = 9 + 1 + 0 + 16 = 26
    // r = 11 / √130 = 0.964763821…
    let r = value(pearson(&[1.0, 2.0, 3.0, 4.0], &[2.0, 4.0, 5.0, 9.0]));
    assert!(close(r, 0.964_763_821_237_732_2, 1e-12), "{r}");
    assert_eq!(
        pearson(&[1.0, 2.0], &[3.0, 4.0]),
        Measure::Undefined(Undefined::TooFewPairs)
    );
    assert_eq!(
        pearson(&[1.0, 1.0, 1.0], &[3.0, 4.0, 5.0]),
        Measure::Undefined(Undefined::ZeroVariance)
    );
}

// ───────────────────────────── a small synthetic EMG set ─────────────────────────────
//
// One subject, 4 trials (t1, t2, t3 at azimuth 0°, t4 at 90°), 9 samples each at
// t = 0, 0.5, …, 4.0 s. Hold window: midpoint 2.0 s ± 0.5 → samples 1.5, 2.0, 2.5 s.
// Resultant shoulder torque 0, 5, 10, 10, 10, 10, 10, 5, 0 N·m: hold value 10, and at 1.0 s
// the torque is 10 and the 200 ms after it (only that sample) stay within 0.5 → reach ends at
// 1.0 s; the reach phase is the samples at 0, 0.5, 1.0 s.
// Every series is [start, r, r, h, h, h, late, late, start]: peak r in the reach phase, hold
// value h, and a "late" value after the hold (nMFP 0.9, EMG 50 % MVC) that must NOT count as
// reach phase (it would turn everything on).
//
// Muscle     rest  trial  model r  EMG r (−rest)  on (model, EMG)   hold nMFP  hold EMG
// 20 middle  2.0   t1     0.10     10 (8)         (on,  on)         0.10       12
// deltoid          t2     0.03      9 (7)         (off, on)         0.20       15
//                  t3     0.20      4 (2)         (on,  off)        0.30       21
//                  t4     0.04      3 (1)         (off, off)        0.40       30
// 22 anterior 1.0  all    0.50     20 (19)        (on,  on)         0.20       10,11,12,13
// 18 upper    3.0  all    0.01      4 (1)         (off, off)        0.05,0.10,0.15,0.20 / 5,7,9,11
// trapezius
// Model-only elements: 21 posterior deltoid nMFP 0.3 throughout; every other element 0.

const TIMES: [f64; 9] = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0];
const TORQUE: [f64; 9] = [0.0, 5.0, 10.0, 10.0, 10.0, 10.0, 10.0, 5.0, 0.0];
const TRIALS: [(&str, f64); 4] = [("t1", 0.0), ("t2", 0.0), ("t3", 0.0), ("t4", 90.0)];

fn series(start: f64, r: f64, h: f64, late: f64) -> [f64; 9] {
    [start, r, r, h, h, h, late, late, start]
}

/// (model r, model h, EMG r, EMG h) per trial for elements 20, 22, 18.
fn muscle_table(element: usize) -> [(f64, f64, f64, f64); 4] {
    match element {
        20 => [
            (0.10, 0.10, 10.0, 12.0),
            (0.03, 0.20, 9.0, 15.0),
            (0.20, 0.30, 4.0, 21.0),
            (0.04, 0.40, 3.0, 30.0),
        ],
        22 => [
            (0.5, 0.2, 20.0, 10.0),
            (0.5, 0.2, 20.0, 11.0),
            (0.5, 0.2, 20.0, 12.0),
            (0.5, 0.2, 20.0, 13.0),
        ],
        _ => [
            (0.01, 0.05, 4.0, 5.0),
            (0.01, 0.10, 4.0, 7.0),
            (0.01, 0.15, 4.0, 9.0),
            (0.01, 0.20, 4.0, 11.0),
        ],
    }
}

const RECORDED: [(usize, f64); 3] = [(20, 2.0), (22, 1.0), (18, 3.0)];

fn model_trials() -> Vec<ModelTrial> {
    TRIALS
        .iter()
        .enumerate()
        .map(|(i, (id, _))| {
            let mut nmfp = vec![[0.0; N_ELEMENTS]; 9];
            for (k, _) in RECORDED {
                let (r, h, _, _) = muscle_table(k)[i];
                for (frame, v) in nmfp.iter_mut().zip(series(0.0, r, h, 0.9)) {
                    frame[k - 1] = v;
                }
            }
            for frame in &mut nmfp {
                frame[21 - 1] = 0.3;
            }
            ModelTrial {
                id: id.to_string(),
                times_s: TIMES.to_vec(),
                shoulder_torque_nm: TORQUE.to_vec(),
                nmfp,
            }
        })
        .collect()
}

fn emg_csv() -> String {
    let mut s = String::from(
        "# synthetic EMG, % MVC\ntrial,subject,azimuth_deg,time_s,20_middle_deltoid,\
         anterior_deltoid,upper_trapezius\nrest,,,,2.0,1.0,3.0\n",
    );
    for (i, (id, az)) in TRIALS.iter().enumerate() {
        let cols: Vec<[f64; 9]> = RECORDED
            .iter()
            .map(|&(k, rest)| {
                let (_, _, r, h) = muscle_table(k)[i];
                series(rest, r, h, 50.0)
            })
            .collect();
        for (j, t) in TIMES.iter().enumerate() {
            s.push_str(&format!(
                "{id},s01,{az},{t},{},{},{}\n",
                cols[0][j], cols[1][j], cols[2][j]
            ));
        }
    }
    s
}

#[test]
fn evaluation_reproduces_hand_computed_concordance_and_correlation() {
    let emg = parse_emg_csv(&emg_csv(), "emg.csv").expect("EMG");
    assert_eq!(emg.muscles, vec![20, 22, 18]);
    assert_eq!(emg.trials.len(), 4);
    assert_eq!(emg.trials[0].rest_pct_mvc, vec![2.0, 1.0, 3.0]);
    let report = evaluate(&model_trials(), &emg, &EvaluationOptions::default()).expect("report");
    assert!(report.unmatched_emg.is_empty() && report.unmatched_model.is_empty());
    for t in &report.trials {
        assert!(
            t.reach_end_found && close(t.reach_end_s, 1.0, 1e-12),
            "{t:?}"
        );
    }

    // 20 middle deltoid: (on,on), (off,on), (on,off), (off,off): Σ EMG_on = 2, Σ EMG_off = 2,
    // Σ MFP_on = 2. On C = 1/2, On D = 1/2, Off D = 1/2, Off C = 1/2, PA_EMG = PA_MFP = 2/4,
    // CR = (0.5 + 0.5) / (0.5 + 0.5) = 1.
    let c = &report.concordance[0];
    assert_eq!(c.element, 20);
    let k = c.concordance;
    for m in [k.on_c, k.on_d, k.off_d, k.off_c, k.pa_emg, k.pa_mfp] {
        assert!(close(value(m), 0.5, 1e-12), "{k:?}");
    }
    assert!(close(value(k.cr), 1.0, 1e-12));
    // 22 anterior deltoid: all (on,on): On C = 4/4 = 1, On D = 0, Off C / Off D undefined.
    let k = report.concordance[1].concordance;
    assert!(close(value(k.on_c), 1.0, 1e-12) && close(value(k.on_d), 0.0, 1e-12));
    assert_eq!(k.off_c, Measure::Undefined(Undefined::NoEmgOffTrials));
    assert_eq!(k.cr, Measure::Undefined(Undefined::PartUndefined));
    assert!(close(value(k.pa_emg), 1.0, 1e-12) && close(value(k.pa_mfp), 1.0, 1e-12));
    // 18 upper trapezius: all (off,off), though its late samples (0.9, 50 % MVC) are high:
    // On C undefined, Off C = 1, Off D = 0, PA = 0.
    let k = report.concordance[2].concordance;
    assert_eq!(k.on_c, Measure::Undefined(Undefined::NoEmgOnTrials));
    assert!(close(value(k.off_c), 1.0, 1e-12) && close(value(k.off_d), 0.0, 1e-12));
    assert!(close(value(k.pa_emg), 0.0, 1e-12) && close(value(k.pa_mfp), 0.0, 1e-12));

    let r = |target: &str, az: Option<f64>| {
        report
            .correlations
            .iter()
            .find(|c| c.target == target && c.azimuth_deg == az && c.subject == "s01")
            .unwrap_or_else(|| panic!("no row {target} {az:?}"))
    };
    // 20, azimuth 0 (t1–t3): x = 0.1, 0.2, 0.3; y = 12, 15, 21. x̄ = 0.2, ȳ = 16;
    // Sxy = (−0.1)(−4) + 0 + (0.1)(5) = 0.9; Sxx = 0.02; Syy = 16 + 1 + 25 = 42;
    // r = 0.9 / √(0.02 · 42) = 0.9 / √0.84 = 0.981980506…
    let row = r("20_middle_deltoid", Some(0.0));
    assert_eq!(row.n, 3);
    assert!(
        close(value(row.r), 0.981_980_506_061_965_7, 1e-12),
        "{row:?}"
    );
    // 20, all azimuths: x = 0.1 … 0.4, y = 12, 15, 21, 30; x̄ = 0.25, ȳ = 19.5;
    // Sxy = 1.125 + 0.225 + 0.075 + 1.575 = 3.0; Sxx = 0.05; Syy = 56.25 + 20.25 + 2.25
    // + 110.25 = 189; r = 3 / √9.45 = 0.975900072…
    let row = r("20_middle_deltoid", None);
    assert_eq!(row.n, 4);
    assert!(
        close(value(row.r), 0.975_900_072_948_533_2, 1e-12),
        "{row:?}"
    );
    // 20, azimuth 90: one trial.
    assert_eq!(
        r("20_middle_deltoid", Some(90.0)).r,
        Measure::Undefined(Undefined::TooFewPairs)
    );
    // 22: the model's hold nMFP is constant.
    assert_eq!(
        r("22_anterior_deltoid", None).r,
        Measure::Undefined(Undefined::ZeroVariance)
    );
    // 18: EMG = 5 + 40 (nMFP − 0.05) exactly: r = 1.
    assert!(close(
        value(r("18_trapezius_iii_upper", None).r),
        1.0,
        1e-12
    ));

    // All deltoid (20–22): model = mean of 20, 21 (0.3), 22 (0.2) = (h20 + 0.5) / 3, an
    // affine map of h20 (r is unchanged by it); EMG = mean of the recorded 20 and 22:
    // (12+10)/2 = 11, (15+11)/2 = 13, (21+12)/2 = 16.5, (30+13)/2 = 21.5.
    // Azimuth 0: dx ∝ −1, 0, 1; ȳ = 13.5, dy = −2.5, −0.5, 3; Sxy = 5.5, Sxx = 2,
    // Syy = 6.25 + 0.25 + 9 = 15.5; r = 5.5 / √31 = 0.987829161…
    assert!(close(
        value(r("all deltoid", Some(0.0)).r),
        0.987_829_161_147_262,
        1e-12
    ));
    // Pooled: dx ∝ −1.5, −0.5, 0.5, 1.5; ȳ = 15.5, dy = −4.5, −2.5, 1, 6; Sxy = 6.75 + 1.25
    // + 0.5 + 9 = 17.5; Sxx = 5; Syy = 20.25 + 6.25 + 1 + 36 = 63.5; r = 17.5 / √317.5
    // = 0.982123683…
    assert!(close(
        value(r("all deltoid", None).r),
        0.982_123_683_216_049,
        1e-12
    ));
    // All trapezius (16–19): model = h18 / 4 (the others are 0), EMG = the upper trapezius:
    // r = 1. All pectoralis major: no recorded part, so no row.
    assert!(close(value(r("all trapezius", None).r), 1.0, 1e-12));
    assert!(!report
        .correlations
        .iter()
        .any(|c| c.target == "all pectoralis major"));

    // The report prints.
    let shown = report.to_string();
    assert!(
        shown.contains("Concordance") && shown.contains("20 Middle Deltoid"),
        "{shown}"
    );
}

#[test]
fn unmatched_trials_are_listed_and_none_matched_is_an_error() {
    let emg = parse_emg_csv(&emg_csv(), "emg.csv").expect("EMG");
    let mut model = model_trials();
    model[3].id = "t9".into();
    let report = evaluate(&model, &emg, &EvaluationOptions::default()).expect("report");
    assert_eq!(report.unmatched_emg, vec!["t4".to_string()]);
    assert_eq!(report.unmatched_model, vec!["t9".to_string()]);
    assert_eq!(report.trials.len(), 3);
    let e = evaluate(&model[3..], &emg, &EvaluationOptions::default()).expect_err("none");
    assert!(matches!(e, AnalysisError::NoMatchedTrials { .. }), "{e}");
    // A malformed model trial is refused by name.
    let mut bad = model_trials();
    bad[0].nmfp.pop();
    let e = evaluate(&bad, &emg, &EvaluationOptions::default()).expect_err("bad");
    assert!(e.to_string().contains("model trial `t1`"), "{e}");
}

// ───────────────────────────── EMG files ─────────────────────────────

#[test]
fn muscle_names_resolve() {
    assert_eq!(muscle_from_name("20_middle_deltoid"), Ok(20));
    assert_eq!(muscle_from_name("middle_deltoid"), Ok(20));
    assert_eq!(muscle_from_name("5_pectoralis_major_i_sternal"), Ok(5));
    assert_eq!(muscle_from_name("upper_trapezius"), Ok(18));
    let hint = muscle_from_name("20_anterior_deltoid").expect_err("mismatch");
    assert!(hint.contains("20_middle_deltoid"), "{hint}");
    assert!(muscle_from_name("39_extra").is_err());
}

fn emg_err(text: &str) -> AnalysisError {
    parse_emg_csv(text, "bad_emg.csv").expect_err("should fail")
}

const HEADER: &str = "trial,subject,azimuth_deg,time_s,20_middle_deltoid\n";

#[test]
fn bad_emg_files_give_clear_errors() {
    // Missing column.
    let e = emg_err("trial,subject,time_s,20_middle_deltoid\nrest,,,1\nt1,s1,0,3\n");
    assert!(
        matches!(e, AnalysisError::MissingColumn { ref column, line: 1, .. } if column == "azimuth_deg"),
        "{e:?}"
    );
    assert!(e.to_string().contains("bad_emg.csv, line 1"), "{e}");
    // Unknown muscle name: file, line, column and a hint.
    let e = emg_err("trial,subject,azimuth_deg,time_s,deltoid_big\nrest,,,,1\nt1,s1,0,0,3\n");
    let msg = e.to_string();
    assert!(
        matches!(
            e,
            AnalysisError::UnknownMuscle {
                line: 1,
                column: 5,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        msg.contains("bad_emg.csv, line 1, column 5") && msg.contains("deltoid_big"),
        "{msg}"
    );
    assert!(
        msg.contains("20_middle_deltoid"),
        "hint lists deltoids: {msg}"
    );
    // A number that does not match its name.
    let e = emg_err("trial,subject,azimuth_deg,time_s,22_middle_deltoid\nrest,,,,1\nt1,s1,0,0,3\n");
    assert!(e.to_string().contains("22_anterior_deltoid"), "{e}");
    // NaN: line and column.
    let e = emg_err(&format!(
        "{HEADER}rest,,,,1\nt1,s1,0,0,3\nt1,s1,0,0.04,NaN\n"
    ));
    assert!(
        matches!(e, AnalysisError::Number { line: 4, column: 5, ref field, .. } if field == "20_middle_deltoid"),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("bad_emg.csv, line 4, column 5"),
        "{e}"
    );
    // Empty time cell.
    let e = emg_err(&format!("{HEADER}rest,,,,1\nt1,s1,0,,3\n"));
    assert!(
        matches!(
            e,
            AnalysisError::Number {
                line: 3,
                column: 4,
                ..
            }
        ),
        "{e:?}"
    );
    // Missing rest level.
    let e = emg_err(&format!("{HEADER}rest,s2,,,1\nt1,s1,0,0,3\n"));
    assert!(
        matches!(e, AnalysisError::MissingRest { ref subject, .. } if subject == "s1"),
        "{e:?}"
    );
    // Times not increasing, two subjects in a trial, wrong cell count, duplicate element.
    let e = emg_err(&format!(
        "{HEADER}rest,,,,1\nt1,s1,0,0.1,3\nt1,s1,0,0.1,3\n"
    ));
    assert!(
        matches!(e, AnalysisError::Inconsistent { line: 4, .. }),
        "{e:?}"
    );
    let e = emg_err(&format!("{HEADER}rest,,,,1\nt1,s1,0,0,3\nt1,s2,0,0.1,3\n"));
    assert!(
        matches!(e, AnalysisError::Inconsistent { line: 4, .. }),
        "{e:?}"
    );
    let e = emg_err(&format!("{HEADER}rest,,,,1\nt1,s1,0,0\n"));
    assert!(matches!(e, AnalysisError::Format { line: 3, .. }), "{e:?}");
    let e = emg_err("trial,subject,azimuth_deg,time_s,20_middle_deltoid,middle_deltoid\n");
    assert!(
        e.to_string()
            .contains("both name element 20_middle_deltoid"),
        "{e}"
    );
    // A file that is not there names the path.
    let e = shoulderlab::analysis::read_emg_csv(std::path::Path::new("/nonexistent/emg.csv"))
        .expect_err("no file");
    assert!(e.to_string().contains("/nonexistent/emg.csv"), "{e}");
}

#[test]
fn per_subject_rest_rows_override_the_shared_one() {
    let text = format!("{HEADER}rest,,,,1\nrest,s2,,,4\nt1,s1,0,0,3\nt2,s2,0,0,3\n");
    let emg = parse_emg_csv(&text, "emg.csv").expect("EMG");
    assert_eq!(emg.trials[0].rest_pct_mvc, vec![1.0]);
    assert_eq!(emg.trials[1].rest_pct_mvc, vec![4.0]);
}
