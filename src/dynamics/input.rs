//! The motion the inverse dynamics reads: the checks on its sampling and parameters, the arm's
//! landmark trajectories (with the hand's ulnar/radial pair chosen), low-passed before any
//! differentiation (docs/model.md §2.4).
//!
//! In: a [`Motion`], the hand load \[kg\] and [`DynamicsOptions`]. Out: Δt \[s\] and the
//! [`ArmLandmarks`], or the [`DynamicsError`] of the first landmark or frame that is wrong.

use super::{DynamicsError, DynamicsOptions, HandForce, EJC, GRIP, HHC, MCP2, MCP5, RS, US, WJC};
use crate::math::Vec3;
use crate::motion::filter::filtfilt_trajectory;
use crate::motion::{Motion, MIN_FRAMES};

/// The arm's landmark trajectories [m], lab frame, one sample per frame, filtered when the
/// options ask for it.
pub(super) struct ArmLandmarks {
    /// Glenohumeral joint centre.
    pub hhc: Vec<Vec3>,
    /// Elbow joint centre.
    pub ejc: Vec<Vec3>,
    /// Wrist joint centre.
    pub wjc: Vec<Vec3>,
    /// Grip centre.
    pub grip: Vec<Vec3>,
    /// The hand's ulnar point (MCP5, else US).
    pub ulnar: Vec<Vec3>,
    /// The hand's radial point (MCP2, else RS).
    pub radial: Vec<Vec3>,
    /// Names of the (ulnar, radial) landmarks used.
    pub hand_axis: (&'static str, &'static str),
}

/// Refuses a negative or non-finite hand load, a non-finite hand force and a straight-elbow
/// threshold outside (0, 45]°.
pub(super) fn check_parameters(
    load_kg: f64,
    hand_force: HandForce,
    options: &DynamicsOptions,
) -> Result<(), DynamicsError> {
    if let Some(&v) = hand_force.lab_n.iter().find(|v| !v.is_finite()) {
        return Err(DynamicsError::Parameter {
            field: "hand_force",
            value: v,
            message: "every component of the hand force must be a finite number of newtons",
        });
    }
    if !(load_kg.is_finite() && load_kg >= 0.0) {
        return Err(DynamicsError::Parameter {
            field: "load_kg",
            value: load_kg,
            message: "the hand load must be a mass of 0 kg or more",
        });
    }
    if !(options.straight_elbow_deg.is_finite()
        && options.straight_elbow_deg > 0.0
        && options.straight_elbow_deg <= 45.0)
    {
        return Err(DynamicsError::Parameter {
            field: "straight_elbow_deg",
            value: options.straight_elbow_deg,
            message: "the straight-elbow threshold must be in (0, 45] degrees",
        });
    }
    Ok(())
}

/// A trajectory by name, with the checks every required landmark gets.
fn trajectory<'a>(motion: &'a Motion, name: &str, hint: &str) -> Result<&'a [Vec3], DynamicsError> {
    let traj = motion
        .landmarks
        .get(name)
        .ok_or_else(|| DynamicsError::MissingLandmark {
            source_name: motion.source.clone(),
            landmark: name.to_string(),
            hint: hint.to_string(),
        })?;
    check_trajectory(motion, name, traj)?;
    Ok(traj)
}

fn check_trajectory(motion: &Motion, name: &str, traj: &[Vec3]) -> Result<(), DynamicsError> {
    if traj.len() != motion.times_s.len() {
        return Err(DynamicsError::Invalid {
            source_name: motion.source.clone(),
            message: format!(
                "landmark `{name}` has {} samples for {} frames",
                traj.len(),
                motion.times_s.len()
            ),
        });
    }
    if let Some(i) = traj.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(DynamicsError::NonFinite {
            source_name: motion.source.clone(),
            frame: i + 1,
            landmark: name.to_string(),
        });
    }
    Ok(())
}

/// Checks frame count, sample rate and uniform sampling; returns Δt \[s\].
pub(super) fn check_sampling(motion: &Motion) -> Result<f64, DynamicsError> {
    let n = motion.times_s.len();
    if n < MIN_FRAMES {
        return Err(DynamicsError::TooFewFrames {
            source_name: motion.source.clone(),
            frames: n,
            min: MIN_FRAMES,
        });
    }
    let invalid = |message: String| DynamicsError::Invalid {
        source_name: motion.source.clone(),
        message,
    };
    let fs = motion.sample_rate_hz;
    if !(fs.is_finite() && fs > 0.0) {
        return Err(invalid(format!(
            "sample rate {fs} Hz is not a positive number"
        )));
    }
    let dt = 1.0 / fs;
    // Times uniformly sampled at another rate: the declared rate (a TRC's DataRate, a C3D's
    // frame rate) is what contradicts them, not the time column.
    let span = motion.times_s[n - 1] - motion.times_s[0];
    let mean = span / (n - 1) as f64;
    let uniform = mean.is_finite()
        && mean > 0.0
        && motion
            .times_s
            .windows(2)
            .all(|w| ((w[1] - w[0]) - mean).abs() <= 1e-3 * mean);
    if uniform && (mean - dt).abs() > 1e-3 * dt {
        return Err(invalid(format!(
            "the declared sample rate {} Hz contradicts the times, which step uniformly by {} s \
             ({} Hz): fix the rate in the file's header (a TRC's DataRate) or the time column",
            crate::math::eng(fs),
            crate::math::eng(mean),
            crate::math::eng(1.0 / mean)
        )));
    }
    for i in 1..n {
        let step = motion.times_s[i] - motion.times_s[i - 1];
        // Derivatives use Δt = 1/f_s; times rounded in a file may differ slightly.
        if !(step.is_finite() && (step - dt).abs() <= 1e-3 * dt) {
            return Err(invalid(format!(
                "frame {}: time step {step} s differs from 1 / sample rate = {dt} s; the inverse \
                 dynamics needs uniform sampling (resample the trial or fix the sample rate)",
                i + 1
            )));
        }
    }
    Ok(dt)
}

/// The arm's landmarks of `motion`, checked, and low-passed at `options.cutoff_hz` (docs/model.md
/// §2.4) when set.
pub(super) fn arm_landmarks(
    motion: &Motion,
    options: &DynamicsOptions,
) -> Result<ArmLandmarks, DynamicsError> {
    let src = &motion.source;
    let hhc = trajectory(motion, HHC, "the glenohumeral joint centre is the shoulder end of the upper arm; estimate it from AC and the thorax (docs/model.md §2.3)")?;
    let ejc = trajectory(
        motion,
        EJC,
        "the elbow joint centre ends the upper arm; map EJC or EL/EM in the landmark config",
    )?;
    let wjc = trajectory(
        motion,
        WJC,
        "the wrist joint centre ends the forearm; map WJC or RS/US in the landmark config",
    )?;
    let grip = trajectory(motion, GRIP, "the grip centre carries the hand load and ends the hand; map `grip` in the landmark config")?;
    let has =
        |a: &str, b: &str| motion.landmarks.contains_key(a) && motion.landmarks.contains_key(b);
    let (ulnar_name, radial_name) = if has(MCP5, MCP2) {
        (MCP5, MCP2)
    } else if has(US, RS) {
        (US, RS)
    } else {
        let missing = [MCP5, MCP2, US, RS]
            .into_iter()
            .find(|l| !motion.landmarks.contains_key(*l))
            .unwrap_or(MCP5);
        return Err(DynamicsError::MissingLandmark {
            source_name: src.clone(),
            landmark: missing.to_string(),
            hint: "the hand's y axis needs the ulnar and radial points MCP5 and MCP2, or the \
                   styloids US and RS; map one pair in the landmark config"
                .to_string(),
        });
    };
    let ulnar = trajectory(motion, ulnar_name, "")?;
    let radial = trajectory(motion, radial_name, "")?;

    // Optional low-pass (docs/model.md §2.4) before any differentiation.
    let smooth = |name: &str, x: &[Vec3]| -> Result<Vec<Vec3>, DynamicsError> {
        match options.cutoff_hz {
            Some(fc) => filtfilt_trajectory(x, fc, motion.sample_rate_hz).map_err(|cause| {
                DynamicsError::Signal {
                    source_name: src.clone(),
                    what: name.to_string(),
                    cause,
                }
            }),
            None => Ok(x.to_vec()),
        }
    };
    Ok(ArmLandmarks {
        hhc: smooth(HHC, hhc)?,
        ejc: smooth(EJC, ejc)?,
        wjc: smooth(WJC, wjc)?,
        grip: smooth(GRIP, grip)?,
        ulnar: smooth(ulnar_name, ulnar)?,
        radial: smooth(radial_name, radial)?,
        hand_axis: (ulnar_name, radial_name),
    })
}
