//! An external force on the hand besides the load mass (the specification's Decision of
//! 2026-12-18; docs/model.md §3.4, Decision D54): a push, a pull or a press at the grip centre.
//!
//! In: three components \[N\] in the lab frame (docs/model.md §1: +X right, +Y anterior,
//! +Z up), as numbers or as the text `FX,FY,FZ` of the command line, the settings file and the
//! share link. Out: a [`HandForce`] that [`super::inverse_dynamics`] adds at the grip.
//!
//! # Sign convention
//! The force is the one the **environment applies to the hand** (3DSSPP's hand forces), the
//! same sense as the load's weight: a load of mass m acts on the hand as `(0, 0, −m g)`, so
//! `HandForce::new(0.0, 0.0, -m * 9.81)` loads the arm statically exactly as `m` kg at the grip
//! does. Pushing a handle forward (+Y) with 20 N means the handle pushes back on the hand:
//! `0,-20,0`. Pulling a drawer towards the body: the drawer pulls the hand forward, `0,20,0`.

use crate::math::Vec3;

/// An external force at the grip centre \[N\], lab frame, applied by the environment to the
/// hand (module docs). The default is no force.
///
/// Written and read as `FX,FY,FZ` (shortest round-trip numbers; spaces allowed):
///
/// ```
/// use shoulderlab::dynamics::HandForce;
/// let f: HandForce = "0, -20, 0".parse().expect("three numbers");
/// assert_eq!(f, HandForce::new(0.0, -20.0, 0.0));
/// assert_eq!(f.to_string(), "0,-20,0");
/// assert_eq!(f.magnitude_n(), 20.0);
/// assert!("1,2".parse::<HandForce>().is_err());
/// assert!("nan,0,0".parse::<HandForce>().is_err());
/// assert!(HandForce::default().is_zero());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(transparent)]
pub struct HandForce {
    /// (FX, FY, FZ) \[N\], lab frame.
    pub lab_n: [f64; 3],
}

/// A hand force that is not three finite numbers.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HandForceError {
    /// Not three comma-separated numbers.
    #[error(
        "hand force {text:?}: give three numbers FX,FY,FZ in N, lab frame (+X right, +Y \
         forward, +Z up), the force on the hand, e.g. 0,-20,0 for a 20 N forward push"
    )]
    Syntax {
        /// What was given.
        text: String,
    },
    /// A component that is NaN or infinite.
    #[error("hand force {text:?}: every component must be a finite number of newtons")]
    NonFinite {
        /// What was given.
        text: String,
    },
}

impl HandForce {
    /// No hand force.
    pub const ZERO: HandForce = HandForce { lab_n: [0.0; 3] };

    /// The force (FX, FY, FZ) \[N\], lab frame.
    pub const fn new(x_n: f64, y_n: f64, z_n: f64) -> Self {
        Self {
            lab_n: [x_n, y_n, z_n],
        }
    }

    /// The force as a vector \[N\], lab frame.
    pub fn vector(self) -> Vec3 {
        Vec3::from(self.lab_n)
    }

    /// |F| \[N\].
    pub fn magnitude_n(self) -> f64 {
        self.vector().norm()
    }

    /// Whether every component is zero (the default: no hand force).
    pub fn is_zero(self) -> bool {
        self.lab_n.iter().all(|v| *v == 0.0)
    }

    /// The force of magnitude `magnitude_n` \[N\] along a direction given as an azimuth \[deg\]
    /// from +y (forward), positive towards +x (right), and an elevation \[deg\] above the
    /// horizontal (+z up): F = |F| (cos E sin A, cos E cos A, sin E), the convention of the
    /// reach target's direction.
    pub fn from_direction(magnitude_n: f64, azimuth_deg: f64, elevation_deg: f64) -> Self {
        let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
        let f = [e.cos() * a.sin(), e.cos() * a.cos(), e.sin()].map(|c| {
            let v = magnitude_n * c;
            // Rounding leaves 1e-15 N where a component is zero: keep it zero.
            if v.abs() < 1e-9 * magnitude_n.abs().max(1.0) {
                0.0
            } else {
                v
            }
        });
        Self { lab_n: f }
    }

    /// (azimuth, elevation) \[deg\] of the force ([`HandForce::from_direction`]); `None` for
    /// no force. Straight up or down the azimuth is 0.
    pub fn direction_deg(self) -> Option<(f64, f64)> {
        let n = self.magnitude_n();
        if n.is_nan() || n <= 0.0 {
            return None;
        }
        let [x, y, z] = self.lab_n;
        let azimuth = if x.hypot(y) > 1e-12 * n {
            x.atan2(y).to_degrees()
        } else {
            0.0
        };
        Some((azimuth, (z / n).clamp(-1.0, 1.0).asin().to_degrees()))
    }

    /// Refuse a NaN or infinite component.
    pub fn validate(self) -> Result<(), HandForceError> {
        if self.lab_n.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(HandForceError::NonFinite {
                text: self.to_string(),
            })
        }
    }
}

impl std::fmt::Display for HandForce {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let [x, y, z] = self.lab_n;
        write!(f, "{x},{y},{z}")
    }
}

impl std::str::FromStr for HandForce {
    type Err = HandForceError;

    fn from_str(s: &str) -> Result<Self, HandForceError> {
        let syntax = || HandForceError::Syntax {
            text: s.to_string(),
        };
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        let [x, y, z] = parts.as_slice() else {
            return Err(syntax());
        };
        let num = |t: &str| t.parse::<f64>().map_err(|_| syntax());
        let f = HandForce::new(num(x)?, num(y)?, num(z)?);
        f.validate().map_err(|_| HandForceError::NonFinite {
            text: s.to_string(),
        })?;
        Ok(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_magnitude_and_direction_give_the_lab_components_and_back() {
        // Forward, right, down, and a push forward on a handle (the force on the hand: back).
        assert_eq!(
            HandForce::from_direction(40.0, 0.0, 0.0).lab_n,
            [0.0, 40.0, 0.0]
        );
        assert_eq!(
            HandForce::from_direction(40.0, 90.0, 0.0).lab_n,
            [40.0, 0.0, 0.0]
        );
        assert_eq!(
            HandForce::from_direction(40.0, 0.0, -90.0).lab_n,
            [0.0, 0.0, -40.0]
        );
        assert_eq!(
            HandForce::new(0.0, -40.0, 0.0).direction_deg(),
            Some((180.0, 0.0))
        );
        assert_eq!(
            HandForce::new(0.0, 0.0, 5.0).direction_deg(),
            Some((0.0, 90.0))
        );
        assert_eq!(HandForce::ZERO.direction_deg(), None);
        let f = HandForce::from_direction(25.0, -30.0, 20.0);
        assert!((f.magnitude_n() - 25.0).abs() < 1e-12);
        let (a, e) = f.direction_deg().expect("a force");
        assert!(
            (a + 30.0).abs() < 1e-9 && (e - 20.0).abs() < 1e-9,
            "{a} {e}"
        );
    }

    #[test]
    fn text_round_trips_and_bad_text_is_refused() {
        for f in [
            HandForce::new(0.0, -20.0, 0.0),
            HandForce::new(1.5e-3, 12.25, -981.0),
            HandForce::ZERO,
        ] {
            assert_eq!(f.to_string().parse::<HandForce>(), Ok(f));
        }
        for bad in ["1,2", "a,b,c", "1,2,3,4", "", "1;2;3", ",,"] {
            assert!(
                matches!(bad.parse::<HandForce>(), Err(HandForceError::Syntax { .. })),
                "{bad}"
            );
        }
        for bad in ["nan,0,0", "0,inf,0", "0,0,-1e400"] {
            assert!(
                matches!(
                    bad.parse::<HandForce>(),
                    Err(HandForceError::NonFinite { .. })
                ),
                "{bad}"
            );
        }
        assert!(HandForce::new(f64::NAN, 0.0, 0.0).validate().is_err());
    }

    #[test]
    fn serialises_as_three_numbers() {
        let f = HandForce::new(1.0, -2.0, 3.5);
        let json = serde_json::to_string(&f).expect("serialises");
        assert_eq!(json, "[1.0,-2.0,3.5]");
        assert_eq!(serde_json::from_str::<HandForce>(&json).expect("reads"), f);
    }
}
