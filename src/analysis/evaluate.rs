//! Model-versus-EMG evaluation of a set of trials (docs/model.md §7): the library entry point of
//! `shoulderlab evaluate --emg emg.csv`.

use std::collections::BTreeSet;
use std::fmt;
use std::path::Path;

use super::correlation::{pearson, COMPOSITE_GROUPS};
use super::emg::{read_emg_csv, EmgData, EmgTrial};
use super::muscle_names::muscle_key;
use super::onoff::{concordance, emg_on, model_on, Concordance, Measure, OnOff};
use super::window::{end_of_reach, hold_window, mean_in_window, HoldWindow, ReachEndOptions};
use super::AnalysisError;
use crate::model::asset::{ELEMENT_NAMES, N_ELEMENTS};

/// One model trial, as plain data (what the muscle force stage produces).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelTrial {
    /// Trial id; matches the `trial` column of the EMG file.
    pub id: String,
    /// Sample times \[s\], increasing, on the same time origin as the trial's EMG.
    pub times_s: Vec<f64>,
    /// Resultant shoulder torque |M| per frame \[N·m\] (it ends the reach phase).
    pub shoulder_torque_nm: Vec<f64>,
    /// nMFP (f / F_max, eq 4.2) of the 38 elements per frame \[1\]; index k − 1 is element k.
    pub nmfp: Vec<[f64; N_ELEMENTS]>,
}

/// Thresholds and rules of [`evaluate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EvaluationOptions {
    /// End-of-reach rule.
    pub reach_end: ReachEndOptions,
    /// nMFP above which a muscle is on by model \[1\] (dissertation: 0.05).
    pub model_on_threshold: f64,
    /// EMG above rest above which a muscle is on by EMG \[% MVC\] (dissertation: 5).
    pub emg_on_threshold_pct_mvc: f64,
}

impl Default for EvaluationOptions {
    fn default() -> Self {
        Self {
            reach_end: ReachEndOptions::default(),
            model_on_threshold: super::MODEL_ON_THRESHOLD,
            emg_on_threshold_pct_mvc: super::EMG_ON_THRESHOLD_PCT_MVC,
        }
    }
}

/// One recorded muscle in one trial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleTrial {
    /// Element number (Appendix F, 1–38).
    pub element: usize,
    /// On/off by model and by EMG in the reach phase.
    pub on_off: OnOff,
    /// Hold-window mean nMFP \[1\] (`None`: no model sample in the window).
    pub hold_nmfp: Option<f64>,
    /// Hold-window mean EMG \[% MVC\] (`None`: no EMG sample in the window).
    pub hold_emg_pct_mvc: Option<f64>,
}

/// One evaluated trial.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialEvaluation {
    /// Trial id.
    pub id: String,
    /// Subject.
    pub subject: String,
    /// Target azimuth \[deg\].
    pub azimuth_deg: f64,
    /// End of the reach phase \[s\] (model time).
    pub reach_end_s: f64,
    /// False when [`end_of_reach`] found no end and the start of the model hold window was
    /// used instead.
    pub reach_end_found: bool,
    /// Hold window of the model trial.
    pub model_hold: HoldWindow,
    /// Hold window of the EMG trial.
    pub emg_hold: HoldWindow,
    /// The recorded muscles, in the EMG file's column order.
    pub muscles: Vec<MuscleTrial>,
}

/// Concordance of one recorded muscle over the matched trials.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleConcordance {
    /// Element number (Appendix F).
    pub element: usize,
    /// Eqs 4.7–4.13.
    pub concordance: Concordance,
}

/// Pearson r of hold-window nMFP and EMG for one muscle or group, subject and azimuth.
#[derive(Clone, Debug, PartialEq)]
pub struct CorrelationRow {
    /// Muscle key (`20_middle_deltoid`) or composite group name (`all deltoid`).
    pub target: String,
    /// Subject.
    pub subject: String,
    /// Azimuth stratum \[deg\]; `None` = all azimuths pooled.
    pub azimuth_deg: Option<f64>,
    /// Trials with both hold means.
    pub n: usize,
    /// Pearson r.
    pub r: Measure,
}

/// What [`evaluate`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct EvaluationReport {
    /// The EMG source.
    pub source: String,
    /// The options used.
    pub options: EvaluationOptions,
    /// Recorded muscles (element numbers).
    pub muscles: Vec<usize>,
    /// Matched trials, in EMG order.
    pub trials: Vec<TrialEvaluation>,
    /// EMG trials without a model trial.
    pub unmatched_emg: Vec<String>,
    /// Model trials without EMG.
    pub unmatched_model: Vec<String>,
    /// Concordance per recorded muscle.
    pub concordance: Vec<MuscleConcordance>,
    /// Correlations: every recorded muscle, then every composite group with at least one
    /// recorded part; per subject; per azimuth and pooled.
    pub correlations: Vec<CorrelationRow>,
}

fn check_model_trial(t: &ModelTrial) -> Result<(), AnalysisError> {
    let bad = |message: String| AnalysisError::ModelTrial {
        trial: t.id.clone(),
        message,
    };
    let n = t.times_s.len();
    if n == 0 {
        return Err(bad("no samples".into()));
    }
    if t.shoulder_torque_nm.len() != n || t.nmfp.len() != n {
        return Err(bad(format!(
            "{n} times, {} torques, {} nMFP frames; they must match",
            t.shoulder_torque_nm.len(),
            t.nmfp.len()
        )));
    }
    if let Some(i) = (0..n).find(|&i| {
        !t.times_s[i].is_finite()
            || !t.shoulder_torque_nm[i].is_finite()
            || t.nmfp[i].iter().any(|v| !v.is_finite())
    }) {
        return Err(bad(format!(
            "frame {i} (t = {} s) has a non-finite value; infeasible frames must be handled \
             before evaluation",
            t.times_s[i]
        )));
    }
    if t.times_s.windows(2).any(|w| w[1] <= w[0]) {
        return Err(bad("times do not increase".into()));
    }
    Ok(())
}

fn evaluate_trial(
    model: &ModelTrial,
    emg: &EmgTrial,
    muscles: &[usize],
    options: &EvaluationOptions,
) -> Option<TrialEvaluation> {
    let model_hold = hold_window(&model.times_s)?;
    let emg_hold = hold_window(&emg.times_s)?;
    let end = end_of_reach(
        &model.times_s,
        &model.shoulder_torque_nm,
        &options.reach_end,
    );
    let (reach_end_s, reach_end_found) = match end {
        Some(e) => (e.time_s, true),
        None => (model_hold.start_s, false),
    };
    let in_reach = |t: f64| t <= reach_end_s + super::window::TIME_SLACK_S;
    let muscles = muscles
        .iter()
        .enumerate()
        .map(|(m, &k)| {
            let nmfp: Vec<f64> = model.nmfp.iter().map(|f| f[k - 1]).collect();
            let reach_nmfp: Vec<f64> = model
                .times_s
                .iter()
                .zip(&nmfp)
                .filter(|(t, _)| in_reach(**t))
                .map(|(_, v)| *v)
                .collect();
            let series = &emg.emg_pct_mvc[m];
            let reach_emg: Vec<f64> = emg
                .times_s
                .iter()
                .zip(series)
                .filter(|(t, _)| in_reach(**t))
                .map(|(_, v)| *v)
                .collect();
            MuscleTrial {
                element: k,
                on_off: OnOff {
                    model: model_on(&reach_nmfp, options.model_on_threshold),
                    emg: emg_on(
                        &reach_emg,
                        emg.rest_pct_mvc[m],
                        options.emg_on_threshold_pct_mvc,
                    ),
                },
                hold_nmfp: mean_in_window(&model.times_s, &nmfp, &model_hold),
                hold_emg_pct_mvc: mean_in_window(&emg.times_s, series, &emg_hold),
            }
        })
        .collect();
    Some(TrialEvaluation {
        id: emg.id.clone(),
        subject: emg.subject.clone(),
        azimuth_deg: emg.azimuth_deg,
        reach_end_s,
        reach_end_found,
        model_hold,
        emg_hold,
        muscles,
    })
}

/// Hold-window means of model and EMG of each trial for one target: `(trial, nMFP, EMG)`.
type HoldPairs<'a> = Vec<(&'a TrialEvaluation, f64, f64)>;

/// Evaluates model trials against EMG (docs/model.md §7):
/// - the reach phase runs from the trial's first sample to [`end_of_reach`] of the resultant
///   shoulder torque (model time; where no end is found, the model hold window's start, flagged
///   in [`TrialEvaluation::reach_end_found`]); EMG samples at times up to the same instant
///   count as the reach phase (both time axes start at the trial's start);
/// - on/off per muscle and trial by [`model_on`] / [`emg_on`] over the reach phase;
/// - [`concordance`] per recorded muscle over the matched trials;
/// - [`pearson`] of hold-window means (each series' own hold window) over trials, per muscle
///   and subject, for each azimuth and pooled. The EMG enters in % MVC as recorded (a rest
///   offset does not change r). **Composite groups** ([`COMPOSITE_GROUPS`]): the model value
///   is the mean hold nMFP over **all** elements of the group, the EMG value the mean over the
///   group's **recorded** channels; a group without a recorded channel is skipped.
///
/// Trials are matched by id. Unmatched trials on either side are listed in the report; it is an
/// error when none match.
pub fn evaluate(
    model: &[ModelTrial],
    emg: &EmgData,
    options: &EvaluationOptions,
) -> Result<EvaluationReport, AnalysisError> {
    for t in model {
        check_model_trial(t)?;
    }
    let mut trials = Vec::new();
    let mut unmatched_emg = Vec::new();
    for e in &emg.trials {
        match model.iter().find(|m| m.id == e.id) {
            Some(m) => trials.extend(evaluate_trial(m, e, &emg.muscles, options)),
            None => unmatched_emg.push(e.id.clone()),
        }
    }
    if trials.is_empty() {
        let ids: Vec<&str> = model.iter().take(5).map(|m| m.id.as_str()).collect();
        return Err(AnalysisError::NoMatchedTrials {
            file: emg.source.clone(),
            n_emg: emg.trials.len(),
            model: if ids.is_empty() {
                "none".into()
            } else {
                ids.join(", ")
            },
        });
    }
    let unmatched_model = model
        .iter()
        .filter(|m| !emg.trials.iter().any(|e| e.id == m.id))
        .map(|m| m.id.clone())
        .collect();

    let concordance = emg
        .muscles
        .iter()
        .enumerate()
        .map(|(i, &k)| MuscleConcordance {
            element: k,
            concordance: concordance(
                &trials
                    .iter()
                    .map(|t: &TrialEvaluation| t.muscles[i].on_off)
                    .collect::<Vec<_>>(),
            ),
        })
        .collect();

    // Targets: each recorded muscle, then each composite group with a recorded part.
    let mut targets: Vec<(String, HoldPairs)> = Vec::new();
    for (i, &k) in emg.muscles.iter().enumerate() {
        let pairs = trials
            .iter()
            .filter_map(|t| Some((t, t.muscles[i].hold_nmfp?, t.muscles[i].hold_emg_pct_mvc?)))
            .collect();
        targets.push((muscle_key(k), pairs));
    }
    for g in COMPOSITE_GROUPS {
        let recorded: Vec<usize> = (0..emg.muscles.len())
            .filter(|&i| g.elements.contains(&emg.muscles[i]))
            .collect();
        if recorded.is_empty() {
            continue;
        }
        let mut pairs = Vec::new();
        for t in &trials {
            let Some(m) = model.iter().find(|m| m.id == t.id) else {
                continue;
            };
            let model_vals: Option<Vec<f64>> = g
                .elements
                .iter()
                .map(|&k| {
                    let s: Vec<f64> = m.nmfp.iter().map(|f| f[k - 1]).collect();
                    mean_in_window(&m.times_s, &s, &t.model_hold)
                })
                .collect();
            let emg_vals: Option<Vec<f64>> = recorded
                .iter()
                .map(|&i| t.muscles[i].hold_emg_pct_mvc)
                .collect();
            if let (Some(a), Some(b)) = (model_vals, emg_vals) {
                let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
                pairs.push((t, mean(&a), mean(&b)));
            }
        }
        targets.push((g.name.to_string(), pairs));
    }
    let subjects: BTreeSet<&str> = trials.iter().map(|t| t.subject.as_str()).collect();
    let mut azimuths: Vec<f64> = trials.iter().map(|t| t.azimuth_deg).collect();
    azimuths.sort_by(f64::total_cmp);
    azimuths.dedup();
    let mut correlations = Vec::new();
    for (target, pairs) in &targets {
        for s in &subjects {
            let strata = azimuths.iter().map(|a| Some(*a)).chain([None]);
            for az in strata {
                let (x, y): (Vec<f64>, Vec<f64>) = pairs
                    .iter()
                    .filter(|(t, _, _)| t.subject == *s && az.is_none_or(|a| t.azimuth_deg == a))
                    .map(|(_, x, y)| (*x, *y))
                    .unzip();
                if x.is_empty() {
                    continue;
                }
                correlations.push(CorrelationRow {
                    target: target.clone(),
                    subject: s.to_string(),
                    azimuth_deg: az,
                    n: x.len(),
                    r: pearson(&x, &y),
                });
            }
        }
    }
    Ok(EvaluationReport {
        source: emg.source.clone(),
        options: *options,
        muscles: emg.muscles.clone(),
        trials,
        unmatched_emg,
        unmatched_model,
        concordance,
        correlations,
    })
}

/// Reads an EMG file ([`read_emg_csv`]) and evaluates `model` against it with the default
/// options: the one-line entry point of `shoulderlab evaluate --emg emg.csv`.
pub fn evaluate_emg_file(
    emg_path: &Path,
    model: &[ModelTrial],
) -> Result<EvaluationReport, AnalysisError> {
    evaluate(
        model,
        &read_emg_csv(emg_path)?,
        &EvaluationOptions::default(),
    )
}

impl fmt::Display for EvaluationReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let o = &self.options;
        writeln!(
            f,
            "Model vs EMG: {} ({} matched trials, {} muscles)",
            self.source,
            self.trials.len(),
            self.muscles.len()
        )?;
        writeln!(
            f,
            "On by model: nMFP > {} in the reach phase; on by EMG: > {} % MVC above rest. \
             Reach ends when |M| stays within max({} N·m, {} %) of its hold value for {} ms.",
            o.model_on_threshold,
            o.emg_on_threshold_pct_mvc,
            o.reach_end.absolute_tolerance,
            o.reach_end.relative_tolerance * 100.0,
            o.reach_end.dwell_s * 1000.0
        )?;
        if !self.unmatched_emg.is_empty() {
            writeln!(
                f,
                "EMG trials without a model trial: {}",
                self.unmatched_emg.join(", ")
            )?;
        }
        if !self.unmatched_model.is_empty() {
            writeln!(
                f,
                "Model trials without EMG: {}",
                self.unmatched_model.join(", ")
            )?;
        }
        let fallback: Vec<&str> = self
            .trials
            .iter()
            .filter(|t| !t.reach_end_found)
            .map(|t| t.id.as_str())
            .collect();
        if !fallback.is_empty() {
            writeln!(
                f,
                "No end of reach found (hold-window start used): {}",
                fallback.join(", ")
            )?;
        }
        writeln!(f)?;
        writeln!(f, "Concordance (eqs 4.7–4.13)")?;
        writeln!(
            f,
            "  {:<34} {:>4} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
            "muscle", "N", "On C", "On D", "Off D", "Off C", "PA_EMG", "PA_MFP", "CR"
        )?;
        let cell = |m: &Measure| match m.value() {
            Some(v) => format!("{v:.3}"),
            None => "n/a".to_string(),
        };
        for c in &self.concordance {
            let k = &c.concordance;
            writeln!(
                f,
                "  {:<34} {:>4} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
                format!("{} {}", c.element, ELEMENT_NAMES[c.element - 1]),
                k.n,
                cell(&k.on_c),
                cell(&k.on_d),
                cell(&k.off_d),
                cell(&k.off_c),
                cell(&k.pa_emg),
                cell(&k.pa_mfp),
                cell(&k.cr)
            )?;
        }
        writeln!(
            f,
            "  (n/a: a division by zero; see the report's data for the reason)"
        )?;
        writeln!(f)?;
        writeln!(f, "Pearson r, hold-window nMFP vs EMG")?;
        writeln!(
            f,
            "  {:<34} {:<10} {:>9} {:>4} {:>8}",
            "muscle / group", "subject", "azimuth", "n", "r"
        )?;
        for r in &self.correlations {
            let az = r.azimuth_deg.map_or("all".to_string(), |a| format!("{a}"));
            let v = match r.r {
                Measure::Value(v) => format!("{v:.3}"),
                Measure::Undefined(u) => format!("n/a ({u})"),
            };
            writeln!(
                f,
                "  {:<34} {:<10} {:>9} {:>4} {:>8}",
                r.target, r.subject, az, r.n, v
            )?;
        }
        Ok(())
    }
}
