//! Pearson correlation of hold-window nMFP and EMG, and the composite muscle groups
//! (docs/model.md §7).

use super::onoff::{Measure, Undefined};

/// Pearson's r of paired samples `x`, `y` (the shorter length is used).
/// Undefined for fewer than 3 pairs ([`Undefined::TooFewPairs`]) or when either series is
/// constant ([`Undefined::ZeroVariance`]).
pub fn pearson(x: &[f64], y: &[f64]) -> Measure {
    let n = x.len().min(y.len());
    if n < 3 {
        return Measure::Undefined(Undefined::TooFewPairs);
    }
    let (x, y) = (&x[..n], &y[..n]);
    let mx = x.iter().sum::<f64>() / n as f64;
    let my = y.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (dx, dy) = (a - mx, b - my);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return Measure::Undefined(Undefined::ZeroVariance);
    }
    Measure::Value((sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// A composite group of muscle elements (Appendix F numbers, 1-based).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MuscleGroup {
    /// Name.
    pub name: &'static str,
    /// Element numbers (Appendix F, 1–38).
    pub elements: &'static [usize],
}

/// All trapezius parts: elements 16–19.
pub const ALL_TRAPEZIUS: MuscleGroup = MuscleGroup {
    name: "all trapezius",
    elements: &[16, 17, 18, 19],
};
/// All deltoid parts: elements 20–22.
pub const ALL_DELTOID: MuscleGroup = MuscleGroup {
    name: "all deltoid",
    elements: &[20, 21, 22],
};
/// All pectoralis major parts: elements 5–6.
pub const ALL_PECTORALIS_MAJOR: MuscleGroup = MuscleGroup {
    name: "all pectoralis major",
    elements: &[5, 6],
};
/// The composite groups of docs/model.md §7.
pub const COMPOSITE_GROUPS: [MuscleGroup; 3] = [ALL_TRAPEZIUS, ALL_DELTOID, ALL_PECTORALIS_MAJOR];
