//! Kinematics of one segment over a trial: its orientation angles, angular velocity and
//! acceleration ([`kinematics`](super::kinematics), by the route of [`AngularMethod`]), its
//! centre of mass and that point's acceleration (central differences, docs/model.md §2.4).
//!
//! In: the segment's `lab_from_segment` rotations, its proximal and distal joint trajectories
//! [m], the body segment parameters (CoM fraction), Δt \[s\]. Out: a [`SegmentMotion`].

use super::bsp::{BodySegmentParameters, Segment};
use super::kinematics::{self, EulerSequence};
use super::{AngularMethod, DynamicsError, SegmentMotion};
use crate::math::{Rot, Vec3};
use crate::motion::filter::{second_derivative, FilterError};

/// What every segment's kinematics shares: the trial's source (for messages), Δt, the angular
/// route and the body segment parameters.
pub(super) struct SegmentKinematics<'a> {
    /// The motion's source.
    pub source: &'a str,
    /// Sampling interval \[s\].
    pub dt: f64,
    /// Angular velocity / acceleration route.
    pub angular: AngularMethod,
    /// Body segment parameters (CoM fractions).
    pub bsp: &'a BodySegmentParameters,
}

/// The [`DynamicsError::Signal`] of a failed differentiation of `what`.
pub(super) fn signal(source: &str, what: &str) -> impl Fn(FilterError) -> DynamicsError {
    let source = source.to_string();
    let what = what.to_string();
    move |cause| DynamicsError::Signal {
        source_name: source.clone(),
        what: what.clone(),
        cause,
    }
}

impl SegmentKinematics<'_> {
    /// The motion of segment `seg` with rotations `rots`, angles in `seq`, between the joint
    /// trajectories `prox` and `dist` [m].
    pub fn motion(
        &self,
        seg: Segment,
        rots: Vec<Rot>,
        seq: EulerSequence,
        prox: &[Vec3],
        dist: &[Vec3],
    ) -> Result<SegmentMotion, DynamicsError> {
        let dt = self.dt;
        let mut angles: Vec<[f64; 3]> = rots
            .iter()
            .map(|r| kinematics::euler_angles(r, seq))
            .collect();
        kinematics::unwrap_angles(&mut angles);
        let (omega, alpha) = match self.angular {
            AngularMethod::RotationMatrix => kinematics::angular_from_rotations(&rots, dt),
            AngularMethod::EulerAngles => {
                if let Some(i) = angles.iter().position(|a| a[1].cos() < 1e-3) {
                    return Err(DynamicsError::GimbalLock {
                        source_name: self.source.to_string(),
                        frame: i + 1,
                        segment: seg.name(),
                        angle_deg: angles[i][1].to_degrees(),
                    });
                }
                kinematics::angular_from_euler(&angles, seq, dt)
            }
        }
        .map_err(signal(self.source, seg.name()))?;
        let f = self.bsp.get(seg).com_fraction;
        let com: Vec<Vec3> = prox
            .iter()
            .zip(dist)
            .map(|(p, d)| p + (d - p) * f)
            .collect();
        let com_acceleration =
            second_derivative(&com, dt).map_err(signal(self.source, seg.name()))?;
        Ok(SegmentMotion {
            lab_from_segment: rots,
            sequence: seq,
            angles_rad: angles,
            omega,
            alpha,
            com,
            com_acceleration,
        })
    }
}
