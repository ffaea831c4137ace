//! On/off classification of muscles and its concordance between model and EMG (docs/model.md §7,
//! dissertation eqs 4.7–4.13).

use std::fmt;

/// A muscle is "on" by model when its nMFP exceeds this at any time of the reach phase \[1\].
pub const MODEL_ON_THRESHOLD: f64 = 0.05;
/// A muscle is "on" by EMG when its EMG exceeds its rest level by more than this \[% MVC\].
pub const EMG_ON_THRESHOLD_PCT_MVC: f64 = 5.0;

/// On by model: `nmfp[k] > threshold` for some sample of the reach phase (`nmfp` holds the
/// reach-phase samples, \[1\]). False for an empty phase.
pub fn model_on(nmfp: &[f64], threshold: f64) -> bool {
    nmfp.iter().any(|v| *v > threshold)
}

/// On by EMG: `emg[k] − rest > threshold` for some sample of the reach phase (values in
/// % MVC). The EMG is expected to be a processed envelope (e.g. RMS or low-passed), not raw.
/// False for an empty phase.
pub fn emg_on(emg_pct_mvc: &[f64], rest_pct_mvc: f64, threshold_pct_mvc: f64) -> bool {
    emg_pct_mvc
        .iter()
        .any(|v| *v - rest_pct_mvc > threshold_pct_mvc)
}

/// A value that may be undefined, with the reason (instead of a silent NaN).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Measure {
    /// A defined value.
    Value(f64),
    /// Not defined, and why.
    Undefined(Undefined),
}

impl Measure {
    /// The value, if defined.
    pub fn value(&self) -> Option<f64> {
        match self {
            Measure::Value(v) => Some(*v),
            Measure::Undefined(_) => None,
        }
    }

    /// The value, or NaN when undefined.
    pub fn or_nan(&self) -> f64 {
        self.value().unwrap_or(f64::NAN)
    }
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Measure::Value(v) => match f.precision() {
                Some(p) => write!(f, "{v:.p$}"),
                None => write!(f, "{v}"),
            },
            Measure::Undefined(u) => write!(f, "n/a ({u})"),
        }
    }
}

/// Why a [`Measure`] is undefined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undefined {
    /// No trials at all.
    NoTrials,
    /// No trial is on by EMG: On C and On D divide by Σ EMG_on = 0.
    NoEmgOnTrials,
    /// No trial is off by EMG: Off C and Off D divide by Σ EMG_off = 0.
    NoEmgOffTrials,
    /// A part of the ratio is undefined.
    PartUndefined,
    /// On D + Off D = 0: no discordance, the ratio is unbounded.
    NoDiscordance,
    /// Fewer than 3 pairs: a correlation of 2 points is ±1 by construction.
    TooFewPairs,
    /// One of the two series does not vary.
    ZeroVariance,
}

impl fmt::Display for Undefined {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Undefined::NoTrials => "no trials",
            Undefined::NoEmgOnTrials => "no trial on by EMG",
            Undefined::NoEmgOffTrials => "no trial off by EMG",
            Undefined::PartUndefined => "a part is undefined",
            Undefined::NoDiscordance => "no discordant trials",
            Undefined::TooFewPairs => "fewer than 3 pairs",
            Undefined::ZeroVariance => "a series does not vary",
        })
    }
}

/// On/off state of one muscle in one trial.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct OnOff {
    /// On by model (MFP_on).
    pub model: bool,
    /// On by EMG (EMG_on).
    pub emg: bool,
}

/// Concordance of one muscle over N trials (dissertation eqs 4.7–4.13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Concordance {
    /// Trials N.
    pub n: usize,
    /// Trials on by EMG, Σ EMG_on.
    pub n_emg_on: usize,
    /// Trials on by model, Σ MFP_on.
    pub n_model_on: usize,
    /// On C = Σ MFP_on·EMG_on / Σ EMG_on (eq 4.7).
    pub on_c: Measure,
    /// On D = Σ MFP_off·EMG_on / Σ EMG_on (eq 4.8).
    pub on_d: Measure,
    /// Off D = Σ MFP_on·EMG_off / Σ EMG_off (eq 4.9).
    pub off_d: Measure,
    /// Off C = Σ MFP_off·EMG_off / Σ EMG_off (eq 4.10).
    pub off_c: Measure,
    /// PA_EMG = Σ EMG_on / N (eq 4.11).
    pub pa_emg: Measure,
    /// PA_MFP = Σ MFP_on / N (eq 4.12).
    pub pa_mfp: Measure,
    /// CR = (On C + Off C) / (On D + Off D) (eq 4.13).
    pub cr: Measure,
}

fn ratio(num: usize, den: usize, why: Undefined) -> Measure {
    if den == 0 {
        Measure::Undefined(why)
    } else {
        Measure::Value(num as f64 / den as f64)
    }
}

/// Concordance of one muscle over its trials (eqs 4.7–4.13). Divisions by zero are explicit:
/// On C / On D are undefined without EMG-on trials, Off C / Off D without EMG-off trials,
/// PA_* without trials, and CR when a part is undefined or On D + Off D = 0.
pub fn concordance(trials: &[OnOff]) -> Concordance {
    let n = trials.len();
    let count = |f: &dyn Fn(&OnOff) -> bool| trials.iter().filter(|t| f(t)).count();
    let emg_on = count(&|t| t.emg);
    let emg_off = n - emg_on;
    let model_on = count(&|t| t.model);
    let on_on = count(&|t| t.model && t.emg);
    let off_on = count(&|t| !t.model && t.emg);
    let on_off = count(&|t| t.model && !t.emg);
    let off_off = count(&|t| !t.model && !t.emg);
    let on_c = ratio(on_on, emg_on, Undefined::NoEmgOnTrials);
    let on_d = ratio(off_on, emg_on, Undefined::NoEmgOnTrials);
    let off_d = ratio(on_off, emg_off, Undefined::NoEmgOffTrials);
    let off_c = ratio(off_off, emg_off, Undefined::NoEmgOffTrials);
    let cr = match (on_c, off_c, on_d, off_d) {
        (Measure::Value(a), Measure::Value(b), Measure::Value(c), Measure::Value(d)) => {
            if c + d == 0.0 {
                Measure::Undefined(Undefined::NoDiscordance)
            } else {
                Measure::Value((a + b) / (c + d))
            }
        }
        _ => Measure::Undefined(Undefined::PartUndefined),
    };
    Concordance {
        n,
        n_emg_on: emg_on,
        n_model_on: model_on,
        on_c,
        on_d,
        off_d,
        off_c,
        pa_emg: ratio(emg_on, n, Undefined::NoTrials),
        pa_mfp: ratio(model_on, n, Undefined::NoTrials),
        cr,
    }
}
