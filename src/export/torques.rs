//! The per-frame loads of a trial's inverse dynamics (`shoulderlab torques --csv`).
//!
//! In: an [`InverseDynamics`]. Out: CSV text, one row per frame: `time_s`, the shoulder force
//! and moment (lab frame, [`crate::dynamics::JointLoad`] convention), the resultant shoulder
//! torque (dynamic and static), the external elbow flexion torque (dynamic and static), the
//! elbow and wrist forces (lab), and a `status`: `ok`, or `not finite` where a value overflowed
//! (its cell is then empty; never NaN or inf).

use std::fmt::Write as _;

use super::format::cell;
use crate::dynamics::InverseDynamics;

/// The columns of [`torques_csv`].
pub const TORQUES_HEADER: &str = "time_s,shoulder_fx_n,shoulder_fy_n,shoulder_fz_n,\
shoulder_mx_nm,shoulder_my_nm,shoulder_mz_nm,shoulder_torque_nm,static_shoulder_torque_nm,\
elbow_flexion_torque_nm,static_elbow_flexion_torque_nm,elbow_fx_n,elbow_fy_n,elbow_fz_n,\
wrist_fx_n,wrist_fy_n,wrist_fz_n,status";

/// The per-frame loads as CSV (module docs).
pub fn torques_csv(id: &InverseDynamics) -> String {
    let mut text = String::from(TORQUES_HEADER);
    text.push('\n');
    for (i, t) in id.times_s.iter().enumerate() {
        let (dl, sl) = (&id.dynamic_loads[i], &id.static_loads[i]);
        let (f, m) = (dl.shoulder.force_lab, dl.shoulder.moment_lab);
        let (ef, wf) = (dl.elbow.force_lab, dl.wrist.force_lab);
        let values = [
            *t,
            f.x,
            f.y,
            f.z,
            m.x,
            m.y,
            m.z,
            dl.shoulder_torque_nm,
            sl.shoulder_torque_nm,
            dl.elbow_flexion_torque_nm,
            sl.elbow_flexion_torque_nm,
            ef.x,
            ef.y,
            ef.z,
            wf.x,
            wf.y,
            wf.z,
        ];
        for v in values {
            text.push_str(&cell(v));
            text.push(',');
        }
        let status = if values.iter().all(|v| v.is_finite()) {
            "ok"
        } else {
            "not finite"
        };
        let _ = writeln!(text, "{status}");
    }
    text
}
