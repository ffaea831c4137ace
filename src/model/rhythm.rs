//! Shoulder rhythm: clavicle and scapula orientation from humerus orientation
//! (dissertation eqs 3.1–3.2, docs/model.md §4.3), and the ribcage constraint.
//!
//! In: humerus Euler angles (3, −2, 1) in the sternum frame. Out: clavicle and scapula Euler
//! angles in the sternum frame. Rhythms are pluggable through [`ShoulderRhythm`].

use crate::math::{deg, Euler321};

/// Clavicle and scapula orientation in the sternum frame (Euler 3, −2, 1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Girdle {
    /// Clavicle angles.
    pub clavicle: Euler321,
    /// Scapula angles.
    pub scapula: Euler321,
}

/// Anything that places the shoulder girdle for a humerus orientation: the dissertation's
/// regression, another published rhythm, or measured scapular orientation.
pub trait ShoulderRhythm: Send + Sync + std::fmt::Debug {
    /// Girdle orientation for a humerus orientation (all in the sternum frame).
    fn girdle(&self, humerus: &Euler321) -> Girdle;
    /// A short name for reports.
    fn name(&self) -> String;
}

/// The two readings of the clavicle α_c factor (docs/model.md §4.3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AlphaCForm {
    /// **Decision** (default): factor `(1 + 0.08·α_h/90)`, by analogy with the β_s factor.
    #[default]
    Decision,
    /// The dissertation text read literally: factor `(0.08·α_h)`.
    Literal,
}

/// Dickerson's rhythm regression (dissertation eqs 3.1–3.2).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DickersonRhythm {
    /// Which α_c form to use.
    pub alpha_c: AlphaCForm,
}

impl ShoulderRhythm for DickersonRhythm {
    fn girdle(&self, humerus: &Euler321) -> Girdle {
        // Angles in degrees, as the regression is written.
        let [ah, bh, gh] = humerus.degrees();
        let e = bh + 90.0;
        let cos = |d: f64| deg(d).cos();
        let sin = |d: f64| deg(d).sin();
        let factor = match self.alpha_c {
            AlphaCForm::Decision => 1.0 + 0.08 * ah / 90.0,
            AlphaCForm::Literal => 0.08 * ah,
        };
        // Eq 3.1 (clavicle).
        let ac = -35.15 + 11.15 * cos(0.75 * e) * factor;
        let bc = 9.0 + 18.0 * (1.0 - cos(0.8 * e));
        let gc = 3.0 + 30.0 * (1.0 - cos(0.75 * e));
        // Eq 3.2 (scapula).
        let as_ = 200.0 + 20.0 * cos(0.75 * e);
        let bs = -87.0 + 42.0 * cos(-0.75 * bh - 70.0) * (0.1 * gh / 90.0 + 1.0);
        let gs = 82.0 + 8.0 * cos((ah + 10.0) * sin(0.75 * e));
        Girdle {
            clavicle: Euler321::from_degrees(ac, bc, gc),
            scapula: Euler321::from_degrees(as_, bs, gs),
        }
    }

    fn name(&self) -> String {
        match self.alpha_c {
            AlphaCForm::Decision => "dickerson2005".into(),
            AlphaCForm::Literal => "dickerson2005-literal".into(),
        }
    }
}

/// Measured (or otherwise given) girdle orientation, independent of the humerus.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MeasuredGirdle(pub Girdle);

impl ShoulderRhythm for MeasuredGirdle {
    fn girdle(&self, _humerus: &Euler321) -> Girdle {
        self.0
    }
    fn name(&self) -> String {
        "measured".into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn check_values_hanging_arm() {
        // docs/model.md §4.3 check values.
        let g = DickersonRhythm::default().girdle(&Euler321::from_degrees(0.0, -90.0, 0.0));
        let c = g.clavicle.degrees();
        let s = g.scapula.degrees();
        assert!((s[0] - 220.0).abs() < 1e-6, "{s:?}");
        // −87 + 42·cos(2.5°), hand-computed: −45.039975.
        assert!((s[1] + 45.039975).abs() < 1e-6, "{s:?}");
        assert!((s[2] - 90.0).abs() < 1e-6, "{s:?}");
        assert!((c[0] + 24.0).abs() < 1e-6, "{c:?}");
        assert!(
            (c[1] - 9.0).abs() < 1e-6 && (c[2] - 3.0).abs() < 1e-6,
            "{c:?}"
        );
    }
}
