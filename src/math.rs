//! Math aliases and helpers for the numeric core (f64, nalgebra).
//!
//! Conventions, stated once:
//! - Rotations are `Rot` (3 × 3 orthonormal, right-handed). A rotation named `a_from_b` maps
//!   coordinates in frame `b` to coordinates in frame `a`: `p_in_a = a_from_b * p_in_b`.
//! - A pose (`Pose`) is a rotation plus the origin of the child frame expressed in the parent frame.
//! - Points say their frame in their name (`origin_in_scapula`); unqualified points are in the lab.
//! - Angles inside the code are radians; degrees only at the edges (CLI, files).

use nalgebra::{Matrix3, Vector3};

/// A 3-vector \[m\] or direction.
pub type Vec3 = Vector3<f64>;
/// A 3 × 3 rotation matrix (columns are the child frame's axes in the parent frame).
pub type Rot = Matrix3<f64>;

/// `v` for a person: three decimals within 0.001 ≤ |v| < 10 000 (and for 0), otherwise three
/// significant digits in engineering notation (`12.3e6`, `100e306`, `1.50e-6`); `-0.000` is
/// shown as `0.000`; NaN and ±inf as `not a number` / `infinite`.
pub fn eng(v: f64) -> String {
    if v.is_nan() {
        return "not a number".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "infinite" } else { "−infinite" }.to_string();
    }
    let a = v.abs();
    if a == 0.0 || (1e-3..1e4).contains(&a) {
        let text = format!("{v:.3}");
        return if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            "0.000".to_string()
        } else {
            text
        };
    }
    // Three significant digits in scientific form, then the exponent moved to a multiple of 3.
    let sci = format!("{v:.2e}");
    let (m, e) = sci.split_once('e').unwrap_or((sci.as_str(), "0"));
    let (m, e): (f64, i32) = (m.parse().unwrap_or(v), e.parse().unwrap_or(0));
    let shift = e.rem_euclid(3);
    let mantissa = m * 10f64.powi(shift);
    let digits = (2 - shift) as usize;
    format!("{mantissa:.digits$}e{}", e - shift)
}

/// A plot's tick step: 1, 2 or 5 × a power of ten, at least `raw` (1 for a `raw` that is not a
/// positive number).
pub fn nice_step(raw: f64) -> f64 {
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

/// Degrees to radians.
pub fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// Rotation about +x by `a` \[rad\].
pub fn rot_x(a: f64) -> Rot {
    let (s, c) = a.sin_cos();
    Rot::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

/// Rotation about +y by `a` \[rad\].
pub fn rot_y(a: f64) -> Rot {
    let (s, c) = a.sin_cos();
    Rot::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// Rotation about +z by `a` \[rad\].
pub fn rot_z(a: f64) -> Rot {
    let (s, c) = a.sin_cos();
    Rot::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation about a unit axis by `a` \[rad\] (Rodrigues).
pub fn rot_axis(axis: &Vec3, a: f64) -> Rot {
    let k = axis.normalize();
    let kx = k.cross_matrix();
    Rot::identity() + kx * a.sin() + kx * kx * (1.0 - a.cos())
}

/// Euler angles of the sequence (3, −2, 1) \[rad\]: α about +z, then β about the new −y, then γ
/// about the newest +x (dissertation §3.2.1, docs/model.md §4.3). With this sequence a humerus at
/// (0, −90°, 0) hangs straight down.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Euler321 {
    /// First rotation, about +z \[rad\].
    pub alpha: f64,
    /// Second rotation, about the intermediate −y \[rad\].
    pub beta: f64,
    /// Third rotation, about the second intermediate +x \[rad\].
    pub gamma: f64,
}

impl Euler321 {
    /// From angles in degrees.
    pub fn from_degrees(alpha: f64, beta: f64, gamma: f64) -> Self {
        Self {
            alpha: deg(alpha),
            beta: deg(beta),
            gamma: deg(gamma),
        }
    }

    /// Angles in degrees `[α, β, γ]`.
    pub fn degrees(&self) -> [f64; 3] {
        [
            self.alpha.to_degrees(),
            self.beta.to_degrees(),
            self.gamma.to_degrees(),
        ]
    }

    /// `parent_from_child = Rz(α) · R−y(β) · Rx(γ)`.
    pub fn to_rot(&self) -> Rot {
        rot_z(self.alpha) * rot_y(-self.beta) * rot_x(self.gamma)
    }

    /// The inverse of [`Euler321::to_rot`], with β ∈ [−90°, 90°]. At the gimbal lock
    /// (|β| = 90°) α is kept and γ absorbs the remaining rotation, so that
    /// `from_rot_near(r, alpha).to_rot() == r` still holds.
    pub fn from_rot_near(r: &Rot, alpha_hint: f64) -> Self {
        // R = Rz(α) Ry(−β) Rx(γ); first column = (cosβ cosα, cosβ sinα, sinβ).
        let sb = r[(2, 0)].clamp(-1.0, 1.0);
        let beta = sb.asin();
        let cb = (r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt();
        if cb > 1e-9 {
            let alpha = r[(1, 0)].atan2(r[(0, 0)]);
            // Third row of R is (sinβ, cosβ·sinγ, cosβ·cosγ).
            let gamma = r[(2, 1)].atan2(r[(2, 2)]);
            Self { alpha, beta, gamma }
        } else {
            // Gimbal lock: only α ∓ γ is defined. Keep α, solve γ.
            let alpha = alpha_hint;
            let rest = (rot_z(alpha) * rot_y(-beta)).transpose() * r;
            let gamma = rest[(2, 1)].atan2(rest[(1, 1)]);
            Self { alpha, beta, gamma }
        }
    }

    /// [`Euler321::from_rot_near`] with α = 0 as the hint at the gimbal lock.
    pub fn from_rot(r: &Rot) -> Self {
        Self::from_rot_near(r, 0.0)
    }
}

/// A rigid pose: `parent_from_child` rotation and the child origin in the parent frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pose {
    /// `parent_from_child` rotation.
    pub rot: Rot,
    /// Child origin in the parent frame \[m\].
    pub origin: Vec3,
}

impl Pose {
    /// The identity pose.
    pub fn identity() -> Self {
        Self {
            rot: Rot::identity(),
            origin: Vec3::zeros(),
        }
    }

    /// A point given in the child frame, expressed in the parent frame.
    pub fn apply(&self, p_in_child: &Vec3) -> Vec3 {
        self.origin + self.rot * p_in_child
    }

    /// A point given in the parent frame, expressed in the child frame.
    pub fn inverse_apply(&self, p_in_parent: &Vec3) -> Vec3 {
        self.rot.transpose() * (p_in_parent - self.origin)
    }
}

/// Deviation of `r` from a proper rotation: `max(‖RᵀR − I‖∞, |det R − 1|)`.
pub fn rotation_error(r: &Rot) -> f64 {
    let e = r.transpose() * r - Rot::identity();
    let m = e.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    m.max((r.determinant() - 1.0).abs())
}

/// A right-handed frame from an origin, a point on +x and a point in the xy plane with y > 0.
/// Returns `parent_from_frame` (columns x, y, z), or `None` if the points are collinear.
pub fn frame_from_points(origin: &Vec3, on_x: &Vec3, in_xy: &Vec3) -> Option<Rot> {
    let x = (on_x - origin).try_normalize(1e-12)?;
    let v = in_xy - origin;
    let y = (v - x * v.dot(&x)).try_normalize(1e-12)?;
    let z = x.cross(&y);
    Some(Rot::from_columns(&[x, y, z]))
}

/// The point of triangle `abc` nearest `p` (Ericson, Real-Time Collision Detection §5.1.5).
pub fn closest_point_on_triangle(p: &Vec3, a: &Vec3, b: &Vec3, c: &Vec3) -> Vec3 {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return b + (c - b) * w;
    }
    let denom = 1.0 / (va + vb + vc);
    let (v, w) = (vb * denom, vc * denom);
    a + ab * v + ac * w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_hanging_arm_points_down() {
        let r = Euler321::from_degrees(0.0, -90.0, 0.0).to_rot();
        let x = r.column(0);
        assert!((x - Vec3::new(0.0, 0.0, -1.0)).norm() < 1e-12);
    }

    #[test]
    fn euler_round_trip_generic() {
        for a in [-170.0, -30.0, 0.0, 45.0, 120.0] {
            for b in [-85.0, -40.0, 0.0, 30.0, 80.0] {
                for g in [-150.0, -10.0, 0.0, 60.0] {
                    let e = Euler321::from_degrees(a, b, g);
                    let back = Euler321::from_rot(&e.to_rot());
                    let d = back.degrees();
                    assert!(
                        (d[0] - a).abs() < 1e-9
                            && (d[1] - b).abs() < 1e-9
                            && (d[2] - g).abs() < 1e-9
                    );
                }
            }
        }
    }

    #[test]
    fn euler_gimbal_lock_reproduces_rotation() {
        let e = Euler321::from_degrees(30.0, -90.0, 20.0);
        let r = e.to_rot();
        let back = Euler321::from_rot_near(&r, e.alpha);
        assert!((back.to_rot() - r).norm() < 1e-12);
    }
}

/// Serde for the `&'static str` names some results carry (equation rows, landmark names), so that
/// a result can cross to another module instance as bytes (the browser's solver worker,
/// `app::wire`) and come back as the same names. A name read back is the program's own
/// (interned: each distinct name is allocated once for the life of the program), so reading many
/// results does not grow memory.
pub mod static_str {
    use std::sync::Mutex;

    use serde::{Deserialize, Deserializer};

    /// Names read back so far.
    static INTERNED: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());

    /// The program's one copy of `s`.
    pub fn intern(s: &str) -> &'static str {
        let mut known = INTERNED.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(k) = known.iter().find(|k| **k == s) {
            return k;
        }
        let k: &'static str = Box::leak(s.to_owned().into_boxed_str());
        known.push(k);
        k
    }

    /// A `&'static str` field.
    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
        Ok(intern(&String::deserialize(d)?))
    }

    /// A `(&'static str, &'static str)` field.
    pub fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<(&'static str, &'static str), D::Error> {
        let (a, b) = <(String, String)>::deserialize(d)?;
        Ok((intern(&a), intern(&b)))
    }

    /// A `Vec<(&'static str, T)>` field.
    pub fn named<'de, D: Deserializer<'de>, T: Deserialize<'de>>(
        d: D,
    ) -> Result<Vec<(&'static str, T)>, D::Error> {
        let v = Vec::<(String, T)>::deserialize(d)?;
        Ok(v.into_iter().map(|(n, x)| (intern(&n), x)).collect())
    }
}
