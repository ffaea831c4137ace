//! Segment frames (dissertation Table 2.2, docs/model.md §3) and the straight-elbow rule for the
//! flexion axis (module docs of [`crate::dynamics`]).
//!
//! In: the [`ArmLandmarks`] and the straight-elbow threshold \[deg\]. Out: the segments' unit
//! long axes and mean lengths ([`LongAxes`]), then every frame's `lab_from_segment` rotation
//! of the upper arm, forearm and hand and the frames where the elbow was nearly straight
//! ([`SegmentFrames`]).

use super::bsp::{Segment, SegmentLengths};
use super::input::ArmLandmarks;
use super::{DynamicsError, EJC, GRIP, HHC, WJC};
use crate::math::{Rot, Vec3};

/// Unit long axes (x of each segment frame), lab frame, one per frame, and the mean lengths.
pub(super) struct LongAxes {
    /// HHC → EJC.
    pub upper_arm: Vec<Vec3>,
    /// EJC → WJC.
    pub forearm: Vec<Vec3>,
    /// WJC → grip.
    pub hand: Vec<Vec3>,
    /// Mean joint-centre lengths over the trial \[m\].
    pub lengths: SegmentLengths,
}

/// Every frame's `lab_from_segment` rotations.
pub(super) struct SegmentFrames {
    /// Upper arm.
    pub upper_arm: Vec<Rot>,
    /// Forearm.
    pub forearm: Vec<Rot>,
    /// Hand.
    pub hand: Vec<Rot>,
    /// Frames (0-based) where the flexion axis was blended or held.
    pub straight_elbow_frames: Vec<usize>,
}

fn degenerate(source: &str, frame: usize, segment: &'static str, message: String) -> DynamicsError {
    DynamicsError::Degenerate {
        source_name: source.to_string(),
        frame: frame + 1,
        segment,
        message,
    }
}

fn unit_perp(v: &Vec3, x: &Vec3) -> Option<Vec3> {
    (v - x * v.dot(x)).try_normalize(1e-9)
}

/// Axis used when no frame of the trial has a bent elbow (module docs).
fn lab_fallback_axis(x_upper: &Vec3) -> Vec3 {
    let lab_x = Vec3::x();
    let lab_z = Vec3::z();
    let reference = if x_upper.cross(&lab_x).norm() >= 0.5 {
        lab_x
    } else {
        lab_z
    };
    unit_perp(&reference, x_upper).unwrap_or(lab_z)
}

/// The segments' long axes and mean lengths; refuses joint centres that coincide.
pub(super) fn long_axes(lm: &ArmLandmarks, source: &str) -> Result<LongAxes, DynamicsError> {
    let n = lm.hhc.len();
    let mut x_u = Vec::with_capacity(n);
    let mut x_f = Vec::with_capacity(n);
    let mut x_h = Vec::with_capacity(n);
    let mut sum_len = [0.0f64; 3];
    for i in 0..n {
        for (k, (seg, p, d, pn, dn, out)) in [
            (
                Segment::UpperArm,
                &lm.hhc[i],
                &lm.ejc[i],
                HHC,
                EJC,
                &mut x_u,
            ),
            (Segment::Forearm, &lm.ejc[i], &lm.wjc[i], EJC, WJC, &mut x_f),
            (Segment::Hand, &lm.wjc[i], &lm.grip[i], WJC, GRIP, &mut x_h),
        ]
        .into_iter()
        .enumerate()
        {
            let v = d - p;
            let len = v.norm();
            if len.is_nan() || len <= 1e-4 {
                return Err(degenerate(
                    source,
                    i,
                    seg.name(),
                    format!(
                        "`{pn}` and `{dn}` coincide ({} m apart); if the file's length unit \
                         is wrong (millimetres declared or taken as metres), every length is \
                         1000× too small: check the TRC `Units` or the CSV `# units=` line",
                        crate::math::eng(len)
                    ),
                ));
            }
            sum_len[k] += len;
            out.push(v / len);
        }
    }
    let lengths = SegmentLengths {
        upper_arm_m: sum_len[0] / n as f64,
        forearm_m: sum_len[1] / n as f64,
        hand_m: sum_len[2] / n as f64,
    };
    Ok(LongAxes {
        upper_arm: x_u,
        forearm: x_f,
        hand: x_h,
        lengths,
    })
}

/// The segment frames of every frame, with the flexion axis of the straight-elbow rule
/// (module docs): below `sin(straight_elbow_deg)` blended with the previous frame's axis,
/// below a fifth of it held.
pub(super) fn segment_frames(
    lm: &ArmLandmarks,
    axes: &LongAxes,
    straight_elbow_deg: f64,
    source: &str,
) -> Result<SegmentFrames, DynamicsError> {
    let (x_u, x_f, x_h) = (&axes.upper_arm, &axes.forearm, &axes.hand);
    let (ulnar_name, radial_name) = lm.hand_axis;
    let n = x_u.len();
    let s_hi = straight_elbow_deg.to_radians().sin();
    let s_lo = 0.2 * s_hi;
    let seed = (0..n)
        .find_map(|i| {
            let c = x_u[i].cross(&x_f[i]);
            (c.norm() >= s_hi).then(|| c.normalize())
        })
        .unwrap_or_else(|| lab_fallback_axis(&x_u[0]));
    let mut straight_elbow_frames = Vec::new();
    let mut r_u = Vec::with_capacity(n);
    let mut r_f = Vec::with_capacity(n);
    let mut r_h = Vec::with_capacity(n);
    let mut prev_z = seed;
    for i in 0..n {
        let (xu, xf) = (x_u[i], x_f[i]);
        let c = xu.cross(&xf);
        let s = c.norm();
        let z = if s >= s_hi {
            c / s
        } else {
            straight_elbow_frames.push(i);
            let z_ref = unit_perp(&prev_z, &xu).unwrap_or_else(|| lab_fallback_axis(&xu));
            if s > s_lo {
                let cu = c / s;
                let cu = if cu.dot(&z_ref) < 0.0 { -cu } else { cu };
                let w = (s - s_lo) / (s_hi - s_lo);
                unit_perp(&(cu * w + z_ref * (1.0 - w)), &xu).unwrap_or(z_ref)
            } else {
                z_ref
            }
        };
        prev_z = z;
        // z ⊥ x_u by construction; for the forearm it is exact only for a bent elbow.
        let z_f = unit_perp(&z, &xf).ok_or_else(|| {
            degenerate(
                source,
                i,
                "forearm",
                "flexion axis along the forearm".into(),
            )
        })?;
        r_u.push(Rot::from_columns(&[xu, z.cross(&xu), z]));
        r_f.push(Rot::from_columns(&[xf, z_f.cross(&xf), z_f]));
        let xh = x_h[i];
        let y_h = unit_perp(&(lm.ulnar[i] - lm.radial[i]), &xh).ok_or_else(|| {
            degenerate(
                source,
                i,
                "hand",
                format!("the line from `{radial_name}` to `{ulnar_name}` is parallel to the one from WJC to the grip (or the two coincide)"),
            )
        })?;
        r_h.push(Rot::from_columns(&[xh, y_h, xh.cross(&y_h)]));
    }
    Ok(SegmentFrames {
        upper_arm: r_u,
        forearm: r_f,
        hand: r_h,
        straight_elbow_frames,
    })
}
