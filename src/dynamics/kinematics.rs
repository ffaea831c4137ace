//! Segment orientation, angular velocity and angular acceleration (docs/model.md §3, dissertation
//! eqs 2.3–2.4).
//!
//! In: a segment's orientation history `lab_from_segment` (one rotation per frame, uniform
//! sampling Δt). Out: orientation angles, angular velocity ω \[rad/s\] and angular
//! acceleration α \[rad/s²\], both in the **lab** frame.
//!
//! Two equivalent routes, both by the central differences of docs/model.md §2.4 (one-sided at the
//! ends, [`crate::motion::filter`]):
//! - **Rotation matrices** ([`angular_from_rotations`], the default of the inverse dynamics):
//!   `Ṙ Rᵀ = [ω]×` and `R̈ Rᵀ = [α]× + [ω]×²`; since `[ω]×²` is symmetric, ω and α are the
//!   axial vectors of the skew-symmetric parts of `Ṙ Rᵀ` and `R̈ Rᵀ`. No singularity.
//! - **Euler angles** ([`angular_from_euler`]): with `R = R₁(a) R₂(b) R₃(c)` and the unit
//!   axes `u₁ = e₁`, `u₂ = R₁(a) e₂`, `u₃ = R₁(a) R₂(b) e₃` (lab frame),
//!   `ω = ȧ u₁ + ḃ u₂ + ċ u₃` and
//!   `α = ä u₁ + b̈ u₂ + c̈ u₃ + (ȧ u₁) × (ḃ u₂) + (ȧ u₁ + ḃ u₂) × (ċ u₃)`.
//!   Angles are unwrapped in time before differencing. Singular at the gimbal lock
//!   (|b| = 90°): for the lab-referenced 3-2-1 sequence that is a vertical segment (the hanging
//!   arm), for 2-3-1 a hand pointing straight forward or back — hence only a cross-check.
//!
//! Sequences (dissertation eq 2.3: 3-2-1 for upper arm and forearm; eq 2.4: 2-3-1 for the
//! hand). First rotation flexion/extension ψ, second ab/adduction θ, third axial φ; all are
//! intrinsic rotations about **positive** axes: `lab_from_segment = Rz(ψ) Ry(θ) Rx(φ)` (3-2-1)
//! or `Ry(ψ) Rz(θ) Rx(φ)` (2-3-1). **Decision**: the angles describe each segment relative to
//! the lab frame (not to its proximal segment); the dissertation uses them to obtain each
//! segment's absolute angular motion. (The shoulder-rhythm sequence of docs/model.md §4.3, with its
//! −y second axis, is a different convention: [`crate::math::Euler321`].)

use crate::math::{rot_x, rot_y, rot_z, Rot, Vec3};
use crate::motion::filter::{first_derivative, second_derivative, FilterError};

/// An Euler-angle sequence of [`euler_angles`] (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum EulerSequence {
    /// 3-2-1: `Rz(ψ) Ry(θ) Rx(φ)` (upper arm, forearm; dissertation eq 2.3).
    Zyx,
    /// 2-3-1: `Ry(ψ) Rz(θ) Rx(φ)` (hand; dissertation eq 2.4).
    Yzx,
}

impl EulerSequence {
    /// The rotation axes (0 = x, 1 = y, 2 = z) of the first, second and third rotation.
    fn axes(self) -> [usize; 3] {
        match self {
            EulerSequence::Zyx => [2, 1, 0],
            EulerSequence::Yzx => [1, 2, 0],
        }
    }
}

fn rot_about(axis: usize, a: f64) -> Rot {
    match axis {
        0 => rot_x(a),
        1 => rot_y(a),
        _ => rot_z(a),
    }
}

/// `lab_from_segment` from angles `[ψ, θ, φ]` \[rad\] of `seq`.
pub fn euler_to_rot(angles: [f64; 3], seq: EulerSequence) -> Rot {
    let [i, j, k] = seq.axes();
    rot_about(i, angles[0]) * rot_about(j, angles[1]) * rot_about(k, angles[2])
}

/// Angles `[ψ, θ, φ]` \[rad\] of `seq` with θ ∈ [−90°, 90°] and ψ, φ ∈ (−180°, 180°]. At the
/// gimbal lock (|cos θ| < 1e-12) ψ is set to 0 and φ takes the whole remaining rotation.
pub fn euler_angles(r: &Rot, seq: EulerSequence) -> [f64; 3] {
    match seq {
        // R = Rz(a) Ry(b) Rx(c): first column (cb ca, cb sa, −sb); third row
        // (−sb, cb sc, cb cc).
        EulerSequence::Zyx => {
            let b = (-r[(2, 0)]).clamp(-1.0, 1.0).asin();
            if b.cos() > 1e-12 {
                [r[(1, 0)].atan2(r[(0, 0)]), b, r[(2, 1)].atan2(r[(2, 2)])]
            } else {
                let rest = rot_y(b).transpose() * r;
                [0.0, b, rest[(2, 1)].atan2(rest[(1, 1)])]
            }
        }
        // R = Ry(a) Rz(b) Rx(c): first column (ca cb, sb, −sa cb); second row
        // (sb, cb cc, −cb sc).
        EulerSequence::Yzx => {
            let b = r[(1, 0)].clamp(-1.0, 1.0).asin();
            if b.cos() > 1e-12 {
                [
                    (-r[(2, 0)]).atan2(r[(0, 0)]),
                    b,
                    (-r[(1, 2)]).atan2(r[(1, 1)]),
                ]
            } else {
                let rest = rot_z(b).transpose() * r;
                [0.0, b, rest[(2, 1)].atan2(rest[(1, 1)])]
            }
        }
    }
}

/// Makes a sequence of angles continuous in time: removes jumps of more than π between
/// consecutive samples of the first and third angle by adding multiples of 2π.
pub fn unwrap_angles(angles: &mut [[f64; 3]]) {
    use std::f64::consts::{PI, TAU};
    for i in 1..angles.len() {
        for k in [0, 2] {
            let prev = angles[i - 1][k];
            let mut a = angles[i][k];
            while a - prev > PI {
                a -= TAU;
            }
            while a - prev < -PI {
                a += TAU;
            }
            angles[i][k] = a;
        }
    }
}

/// The axial vector of the skew-symmetric part of `m`: `v` with `[v]× = (m − mᵀ) / 2`.
pub fn axial(m: &Rot) -> Vec3 {
    Vec3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Angular velocity \[rad/s\] and acceleration \[rad/s²\] in the lab frame from an orientation
/// history `lab_from_segment` sampled every `dt` seconds: axial vectors of `Ṙ Rᵀ` and
/// `R̈ Rᵀ` (module docs). At least 3 samples.
pub fn angular_from_rotations(
    rots: &[Rot],
    dt: f64,
) -> Result<(Vec<Vec3>, Vec<Vec3>), FilterError> {
    let rd = first_derivative(rots, dt)?;
    let rdd = second_derivative(rots, dt)?;
    let omega = rd
        .iter()
        .zip(rots)
        .map(|(d, r)| axial(&(d * r.transpose())))
        .collect();
    let alpha = rdd
        .iter()
        .zip(rots)
        .map(|(d, r)| axial(&(d * r.transpose())))
        .collect();
    Ok((omega, alpha))
}

/// Angular velocity \[rad/s\] and acceleration \[rad/s²\] in the lab frame from a history of
/// angles of `seq` (unwrapped, see [`unwrap_angles`]) sampled every `dt` seconds: the
/// Euler-angle route of the module docs. At least 3 samples.
pub fn angular_from_euler(
    angles: &[[f64; 3]],
    seq: EulerSequence,
    dt: f64,
) -> Result<(Vec<Vec3>, Vec<Vec3>), FilterError> {
    let v: Vec<Vec3> = angles.iter().map(|a| Vec3::new(a[0], a[1], a[2])).collect();
    let d1 = first_derivative(&v, dt)?;
    let d2 = second_derivative(&v, dt)?;
    let [i, j, k] = seq.axes();
    let e = |axis: usize| Vec3::ith(axis, 1.0);
    let mut omega = Vec::with_capacity(v.len());
    let mut alpha = Vec::with_capacity(v.len());
    for ((a, d), dd) in v.iter().zip(&d1).zip(&d2) {
        let r1 = rot_about(i, a[0]);
        let u1 = e(i);
        let u2 = r1 * e(j);
        let u3 = r1 * rot_about(j, a[1]) * e(k);
        let w1 = u1 * d[0];
        let w12 = w1 + u2 * d[1];
        omega.push(w12 + u3 * d[2]);
        alpha.push(
            u1 * dd[0] + u2 * dd[1] + u3 * dd[2] + w1.cross(&(u2 * d[1])) + w12.cross(&(u3 * d[2])),
        );
    }
    Ok((omega, alpha))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_round_trip_both_sequences() {
        for seq in [EulerSequence::Zyx, EulerSequence::Yzx] {
            for a in [-170.0f64, -30.0, 0.0, 45.0, 120.0] {
                for b in [-85.0f64, -40.0, 0.0, 30.0, 80.0] {
                    for c in [-150.0f64, -10.0, 0.0, 60.0] {
                        let ang = [a.to_radians(), b.to_radians(), c.to_radians()];
                        let back = euler_angles(&euler_to_rot(ang, seq), seq);
                        for q in 0..3 {
                            assert!((back[q] - ang[q]).abs() < 1e-9, "{seq:?} {ang:?} {back:?}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn gimbal_lock_reproduces_rotation() {
        for seq in [EulerSequence::Zyx, EulerSequence::Yzx] {
            let r = euler_to_rot([0.4, std::f64::consts::FRAC_PI_2, 0.3], seq);
            let back = euler_angles(&r, seq);
            assert!((euler_to_rot(back, seq) - r).norm() < 1e-9);
        }
    }

    #[test]
    fn unwrap_removes_jumps() {
        let mut a = [[3.1, 0.0, -3.1], [-3.1, 0.0, 3.1]];
        unwrap_angles(&mut a);
        assert!((a[1][0] - (-3.1 + std::f64::consts::TAU)).abs() < 1e-12);
        assert!((a[1][2] - (3.1 - std::f64::consts::TAU)).abs() < 1e-12);
    }
}
