//! Smoothing and differentiation of landmark trajectories (docs/model.md §2.4, dissertation §2.4.2,
//! eqs 2.1–2.2).
//!
//! # Low-pass filter
//! A 2nd-order Butterworth low-pass, designed by the bilinear transform with the cut-off
//! pre-warped (`K = tan(π f_c / f_s)`), so that **one pass** has gain exactly `1/√2` (−3 dB) at
//! `f_c`. [`filtfilt`] applies it forward and then backward (zero phase), so the result has
//! gain `|H(f)|²`: 1 at DC and **exactly 0.5 (−6 dB) at the cut-off**. `f_c` is therefore the
//! −6 dB frequency of the zero-phase filter; no correction of the cut-off for the second pass
//! (such as Winter's 0.802 factor) is applied, as in the dissertation's "2nd order, 6 Hz,
//! applied twice". Default `f_c` = [`DEFAULT_CUTOFF_HZ`] = 6 Hz.
//!
//! End handling: before filtering, the signal is extended at each end by an odd reflection
//! about the end sample (`x[−k] = 2x[0] − x[k]`, which keeps the end value and slope), over
//! `min(n − 1, max(9, ⌈3 f_s / f_c⌉))` samples, and each pass starts from the filter's steady
//! state for its first (padded) sample. The padding is removed afterwards. This is the method of
//! `scipy.signal.filtfilt(…, padtype="odd")` with `lfilter_zi` initial conditions, with a
//! longer pad for low cut-offs. A constant signal comes back unchanged and a straight line
//! nearly so; the first and last ~`f_s / f_c` samples are the least reliable.
//!
//! # Derivatives
//! Central differences in the interior (docs/model.md §2.4):
//! `ẋ_n = (x_{n+1} − x_{n−1}) / (2Δt)`, `ẍ_n = (x_{n+1} − 2x_n + x_{n−1}) / Δt²`.
//! The first and last samples use explicit one-sided second-order differences:
//! `ẋ_0 = (−3x_0 + 4x_1 − x_2) / (2Δt)`, `ẍ_0 = (2x_0 − 5x_1 + 4x_2 − x_3) / Δt²`
//! (mirrored at the end; with only 3 samples `ẍ` at the ends is `(x_0 − 2x_1 + x_2) / Δt²`).
//! All are exact for quadratics. At least 3 samples are needed; sampling must be uniform.

use std::ops::{Add, Mul, Sub};

pub use super::error::FilterError;
use super::{Motion, MotionError};
use crate::math::Vec3;

/// Default low-pass cut-off \[Hz\] (docs/model.md §2.4).
pub const DEFAULT_CUTOFF_HZ: f64 = 6.0;

/// A 2nd-order Butterworth low-pass section (transposed direct form II):
/// `H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Butterworth2 {
    /// Numerator `[b0, b1, b2]`.
    pub b: [f64; 3],
    /// Denominator `[a1, a2]` (a0 = 1).
    pub a: [f64; 2],
}

impl Butterworth2 {
    /// Designs the low-pass for `cutoff_hz` at `sample_rate_hz` (bilinear transform,
    /// pre-warped, module docs).
    pub fn low_pass(cutoff_hz: f64, sample_rate_hz: f64) -> Result<Self, FilterError> {
        if !(cutoff_hz.is_finite()
            && sample_rate_hz.is_finite()
            && cutoff_hz > 0.0
            && cutoff_hz < 0.5 * sample_rate_hz)
        {
            return Err(FilterError::InvalidCutoff {
                cutoff_hz,
                sample_rate_hz,
            });
        }
        let k = (std::f64::consts::PI * cutoff_hz / sample_rate_hz).tan();
        let k2 = k * k;
        let s2 = std::f64::consts::SQRT_2;
        let norm = 1.0 + s2 * k + k2;
        let b0 = k2 / norm;
        Ok(Self {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k2 - 1.0) / norm, (1.0 - s2 * k + k2) / norm],
        })
    }

    /// Gain `|H(e^{iω})|` of one pass at `f_hz` for the sample rate `sample_rate_hz`.
    pub fn gain(&self, f_hz: f64, sample_rate_hz: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * f_hz / sample_rate_hz;
        let (s1, c1) = w.sin_cos();
        let (s2, c2) = (2.0 * w).sin_cos();
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let num = (b0 + b1 * c1 + b2 * c2).hypot(b1 * s1 + b2 * s2);
        let den = (1.0 + a1 * c1 + a2 * c2).hypot(a1 * s1 + a2 * s2);
        num / den
    }

    /// One causal pass over `x`, starting from the steady state for a constant input `x[0]`.
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let Some(&x0) = x.first() else {
            return Vec::new();
        };
        // Steady state of the transposed form for a constant input (DC gain 1): y = u.
        let mut z1 = (1.0 - b0) * x0;
        let mut z2 = (b2 - a2) * x0;
        x.iter()
            .map(|&xi| {
                let y = b0 * xi + z1;
                z1 = b1 * xi - a1 * y + z2;
                z2 = b2 * xi - a2 * y;
                y
            })
            .collect()
    }
}

/// Zero-phase low-pass of a uniformly sampled signal: [`Butterworth2`] forward then backward,
/// with odd-reflection padding (module docs). Gain 1 at DC, 0.5 at `cutoff_hz`.
pub fn filtfilt(x: &[f64], cutoff_hz: f64, sample_rate_hz: f64) -> Result<Vec<f64>, FilterError> {
    let filter = Butterworth2::low_pass(cutoff_hz, sample_rate_hz)?;
    check_samples(x.iter().copied(), x.len(), 3)?;
    let n = x.len();
    let pad = pad_length(n, cutoff_hz, sample_rate_hz);
    let mut ext = Vec::with_capacity(n + 2 * pad);
    ext.extend((1..=pad).rev().map(|k| 2.0 * x[0] - x[k]));
    ext.extend_from_slice(x);
    ext.extend((1..=pad).map(|k| 2.0 * x[n - 1] - x[n - 1 - k]));
    let mut y = filter.filter(&ext);
    y.reverse();
    let mut y = filter.filter(&y);
    y.reverse();
    Ok(y[pad..pad + n].to_vec())
}

/// Padding length of [`filtfilt`]: `min(n − 1, max(9, ⌈3 f_s / f_c⌉))`.
pub fn pad_length(n: usize, cutoff_hz: f64, sample_rate_hz: f64) -> usize {
    let settle = (3.0 * sample_rate_hz / cutoff_hz).ceil();
    let settle = if settle.is_finite() && settle > 0.0 {
        settle.min(1e9) as usize
    } else {
        9
    };
    settle.max(9).min(n.saturating_sub(1))
}

/// [`filtfilt`] applied to each coordinate of a trajectory \[m\].
pub fn filtfilt_trajectory(
    x: &[Vec3],
    cutoff_hz: f64,
    sample_rate_hz: f64,
) -> Result<Vec<Vec3>, FilterError> {
    let mut out = vec![Vec3::zeros(); x.len()];
    for k in 0..3 {
        let c: Vec<f64> = x.iter().map(|p| p[k]).collect();
        for (o, v) in out.iter_mut().zip(filtfilt(&c, cutoff_hz, sample_rate_hz)?) {
            o[k] = v;
        }
    }
    Ok(out)
}

fn check_samples(x: impl Iterator<Item = f64>, len: usize, min: usize) -> Result<(), FilterError> {
    if len < min {
        return Err(FilterError::TooShort { len, min });
    }
    let mut x = x;
    if let Some(index) = x.position(|v| !v.is_finite()) {
        return Err(FilterError::NonFinite { index });
    }
    Ok(())
}

fn check_step(dt: f64) -> Result<(), FilterError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(FilterError::InvalidStep { dt })
    }
}

/// What the differences need of a sample type: `f64` and [`Vec3`] both qualify.
pub trait Sample: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<f64, Output = Self> {}
impl<T: Copy + Add<Output = T> + Sub<Output = T> + Mul<f64, Output = T>> Sample for T {}

/// First derivative by central differences, one-sided second-order at the ends (module docs);
/// `dt` = sample interval \[s\]. Units: those of `x` per second.
pub fn first_derivative<T: Sample>(x: &[T], dt: f64) -> Result<Vec<T>, FilterError> {
    check_step(dt)?;
    let n = x.len();
    if n < 3 {
        return Err(FilterError::TooShort { len: n, min: 3 });
    }
    let h = 1.0 / (2.0 * dt);
    let mut d = Vec::with_capacity(n);
    d.push((x[1] * 4.0 - x[0] * 3.0 - x[2]) * h);
    for i in 1..n - 1 {
        d.push((x[i + 1] - x[i - 1]) * h);
    }
    d.push((x[n - 1] * 3.0 - x[n - 2] * 4.0 + x[n - 3]) * h);
    Ok(d)
}

/// Second derivative by central differences, one-sided second-order at the ends (module docs);
/// `dt` = sample interval \[s\]. Units: those of `x` per second squared.
pub fn second_derivative<T: Sample>(x: &[T], dt: f64) -> Result<Vec<T>, FilterError> {
    check_step(dt)?;
    let n = x.len();
    if n < 3 {
        return Err(FilterError::TooShort { len: n, min: 3 });
    }
    let h = 1.0 / (dt * dt);
    let centre = |i: usize| (x[i + 1] - x[i] * 2.0 + x[i - 1]) * h;
    let mut d = Vec::with_capacity(n);
    if n == 3 {
        let c = centre(1);
        return Ok(vec![c, c, c]);
    }
    d.push((x[0] * 2.0 - x[1] * 5.0 + x[2] * 4.0 - x[3]) * h);
    for i in 1..n - 1 {
        d.push(centre(i));
    }
    d.push((x[n - 1] * 2.0 - x[n - 2] * 5.0 + x[n - 3] * 4.0 - x[n - 4]) * h);
    Ok(d)
}

/// Low-pass filters every landmark of a motion with [`filtfilt`] (docs/model.md §2.4).
pub fn low_pass_motion(motion: &Motion, cutoff_hz: f64) -> Result<Motion, MotionError> {
    let mut out = motion.clone();
    for (name, traj) in &mut out.landmarks {
        *traj = filtfilt_trajectory(traj, cutoff_hz, motion.sample_rate_hz).map_err(|source| {
            MotionError::Signal {
                file: motion.source.clone(),
                landmark: name.clone(),
                source,
            }
        })?;
    }
    Ok(out)
}

/// Velocity and acceleration of every landmark of a motion [m/s, m/s²], by
/// [`first_derivative`] and [`second_derivative`] with `Δt = 1 / f_s`.
#[allow(clippy::type_complexity)]
pub fn motion_derivatives(
    motion: &Motion,
) -> Result<
    (
        std::collections::BTreeMap<String, Vec<Vec3>>,
        std::collections::BTreeMap<String, Vec<Vec3>>,
    ),
    MotionError,
> {
    let dt = 1.0 / motion.sample_rate_hz;
    let mut vel = std::collections::BTreeMap::new();
    let mut acc = std::collections::BTreeMap::new();
    for (name, traj) in &motion.landmarks {
        let err = |source| MotionError::Signal {
            file: motion.source.clone(),
            landmark: name.clone(),
            source,
        };
        vel.insert(name.clone(), first_derivative(traj, dt).map_err(err)?);
        acc.insert(name.clone(), second_derivative(traj, dt).map_err(err)?);
    }
    Ok((vel, acc))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn single_pass_gain_at_cutoff_is_one_over_sqrt2() {
        let f = Butterworth2::low_pass(6.0, 25.0).expect("valid");
        assert!((f.gain(6.0, 25.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert!((f.gain(0.0, 25.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn cutoff_above_nyquist_refused() {
        assert!(matches!(
            Butterworth2::low_pass(13.0, 25.0),
            Err(FilterError::InvalidCutoff { .. })
        ));
    }

    #[test]
    fn derivatives_of_vec3_quadratic() {
        let dt = 0.1;
        let x: Vec<Vec3> = (0..6)
            .map(|i| {
                let t = i as f64 * dt;
                Vec3::new(t * t, 2.0 * t, 1.0)
            })
            .collect();
        let v = first_derivative(&x, dt).expect("ok");
        let a = second_derivative(&x, dt).expect("ok");
        for (i, (vi, ai)) in v.iter().zip(&a).enumerate() {
            let t = i as f64 * dt;
            assert!((vi - Vec3::new(2.0 * t, 2.0, 0.0)).norm() < 1e-10);
            assert!((ai - Vec3::new(2.0, 0.0, 0.0)).norm() < 1e-8);
        }
    }
}
