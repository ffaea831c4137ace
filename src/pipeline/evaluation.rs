//! What an evaluation gives: the solved state of each frame ([`FrameResult`], docs/model.md §5.6),
//! the per-trial summaries ([`TrialSummary`], docs/model.md §8) and the whole [`Evaluation`].
//!
//! In: the solved frames, the inverse dynamics and the trial. Out: the summaries (peak and
//! hold-window nMFP, torque summaries, effort by eqs 7 and 8, frames not solved).

use crate::analysis::exertion::TimeWindow;
use crate::analysis::window::hold_mean;
use crate::dynamics::{summarise_torque, InverseDynamics, TorqueSummary};
use crate::effort::{effort_eq7, effort_eq8, EffortInputs};
use crate::equilibrium::{
    Axis, ExternalLoads, GeometrySystem, Joint, SystemParameters, Unknown, ROW_NAMES,
};
use crate::math::Vec3;
use crate::model::asset::N_ELEMENTS;
use crate::model::geometry::{GeometryFrame, Model, Posture};
use crate::motion::reach::Phase;
use crate::solve::{ForceProblem, SolveStatus, SolverKind};

use super::trial::{MotionSource, Trial};

/// The solved state of one frame (docs/model.md §5.6).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FrameResult {
    /// The 60 unknowns (ordering in [`crate::equilibrium`]).
    pub x: Vec<f64>,
    /// Normalised muscle force f / F_max (nMFP, eq 4.2), 38 values (0 for disabled elements).
    pub nmfp: Vec<f64>,
    /// Force of the humeral head on the glenoid in glenoid coordinates \[N\]: (compression along
    /// n_g, superior shear, anterior shear).
    pub gh_force_glenoid: [f64; 3],
    /// Solver status.
    pub status: SolveStatus,
    /// Relative equilibrium residual.
    pub relative_residual: f64,
    /// Equality rows that cannot be met (infeasible frames): (row name, residual).
    #[serde(deserialize_with = "crate::math::static_str::named")]
    pub infeasible_rows: Vec<(&'static str, f64)>,
    /// The solver whose answer this is (Clarabel also where the fast solver fell back to it).
    pub solver: SolverKind,
}

impl FrameResult {
    /// |G|, the magnitude of the GH contact force \[N\] (of the solved unknowns; meaningful
    /// where [`FrameResult::status`] is solved).
    pub fn gh_contact_n(&self) -> f64 {
        let g = |axis| self.x[Unknown::Contact(Joint::Gh, axis).index()];
        Vec3::new(g(Axis::X), g(Axis::Y), g(Axis::Z)).norm()
    }
}

/// Per-trial summaries (docs/model.md §8).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrialSummary {
    /// Hand load \[kg\].
    pub load_kg: f64,
    /// The exertion window \[s\] the torque summaries and effort run over
    /// ([`crate::analysis::exertion`]: lift-off to return for a synthesized reach).
    pub window: TimeWindow,
    /// Frames inside the window.
    pub window_frames: usize,
    /// Dynamic resultant shoulder torque summary over the window.
    pub dynamic: TorqueSummary,
    /// Static resultant shoulder torque summary over the window (JSON key `static`).
    #[serde(rename = "static")]
    pub static_: TorqueSummary,
    /// Effort by eq 7 (0–10 Borg CR-10, raw regression value), synthesized reaches only.
    pub effort_eq7: Option<f64>,
    /// Effort by eq 8 (0–10 Borg CR-10, raw regression value), synthesized reaches only.
    pub effort_eq8: Option<f64>,
    /// Frames not solved (infeasible or not converged).
    pub infeasible_frames: usize,
    /// Largest relative equilibrium residual of the solved frames (NaN, written as null or an
    /// empty cell, when none is solved).
    pub max_residual: f64,
    /// Peak nMFP per element over the trial (solved frames; NaN, written as null, when no frame
    /// is solved).
    pub peak_nmfp: Vec<f64>,
    /// Mean nMFP per element in the hold window (midpoint ± 0.5 s; docs/model.md §7).
    pub hold_nmfp: Vec<f64>,
}

/// Everything a user reads about one trial.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Evaluation {
    /// The reach target \[m\], lab frame (synthesized reaches only).
    pub target_point: Option<Vec3>,
    /// Sample times \[s\].
    pub times_s: Vec<f64>,
    /// Phase of each frame (synthesized reaches only).
    pub phases: Option<Vec<Phase>>,
    /// Posture of each frame.
    pub postures: Vec<Posture>,
    /// Geometry of each frame (empty when the pipeline kept none: `Pipeline::keep_geometry`).
    pub geometry: Vec<GeometryFrame>,
    /// Inverse dynamics (dynamic and static).
    pub dynamics: InverseDynamics,
    /// Solved frames.
    pub frames: Vec<FrameResult>,
    /// Summaries.
    pub summary: TrialSummary,
    /// Maximum isometric force of each element \[N\] (the bounds used).
    pub fmax_n: Vec<f64>,
    /// The external hand force the trial was evaluated with (docs/model.md §3.4).
    pub hand_force: crate::dynamics::HandForce,
    /// The shoulder girdle of each frame (clavicle and scapula Euler angles in the sternum
    /// frame, as the rhythm and the ribcage constraint placed them; docs/model.md §4.3), for
    /// the joint angles of the frames table.
    #[serde(default)]
    pub girdle: Vec<crate::model::rhythm::Girdle>,
    /// A motion file's axis convention and how it was known (`None` for a synthesized reach).
    #[serde(default)]
    pub axes: Option<crate::motion::AxesReport>,
    /// Where the file had no hand markers: how the hand was placed from the forearm.
    #[serde(default)]
    pub hand: Option<crate::motion::hand::HandPlacement>,
}

impl Evaluation {
    /// The humeral head's force on the glenoid, J = −G \[N\], in `frame`, one per frame (`None`
    /// where the frame is not solved): for comparison with a measured joint force
    /// ([`crate::analysis::contact`]). `glenoid`: OrthoLoad's glenoid axes (X anterior shear, Y
    /// superior shear, Z lateral = −compression; docs/model.md §5.4); `thorax`: the ISB thorax
    /// axes (X anterior, Y superior, Z right) of the model's thorax in that frame's posture;
    /// `lab`: the motion file's own axes (undoing `--axes`; the lab frame for a synthesized
    /// reach).
    pub fn gh_contact_in(
        &self,
        frame: crate::analysis::contact::ContactFrame,
        model: &Model,
    ) -> Vec<Option<Vec3>> {
        use crate::analysis::contact::ContactFrame;
        let file_from_lab = self
            .axes
            .as_ref()
            .map(|a| a.lab_from_file().transpose())
            .unwrap_or_else(crate::math::Rot::identity);
        self.frames
            .iter()
            .enumerate()
            .map(|(i, f)| {
                if !f.status.is_solved() {
                    return None;
                }
                let g = |axis| f.x[Unknown::Contact(Joint::Gh, axis).index()];
                let j = -Vec3::new(g(Axis::X), g(Axis::Y), g(Axis::Z));
                Some(match frame {
                    ContactFrame::Glenoid => {
                        let [c, s, a] = f.gh_force_glenoid;
                        Vec3::new(a, s, -c)
                    }
                    ContactFrame::Thorax => {
                        let posture = self.postures.get(i)?;
                        let rot = model.thorax_pose(&posture.torso()).rot;
                        let t = rot.transpose() * j;
                        Vec3::new(t.y, t.z, t.x)
                    }
                    ContactFrame::Lab => file_from_lab * j,
                })
            })
            .collect()
    }
}

/// The loads the muscles must balance in one frame (docs/model.md §5.2 right-hand side).
pub(super) fn external_loads(l: &crate::dynamics::FrameLoads) -> ExternalLoads {
    ExternalLoads {
        shoulder_force: l.shoulder.force_lab,
        shoulder_moment: l.shoulder.moment_lab,
        elbow_flexion_torque: l.elbow_flexion_torque_nm,
    }
}

/// One frame's [`FrameResult`] from its solution (docs/model.md §5.6).
pub(super) fn frame_result(
    problem: &ForceProblem,
    system: &GeometrySystem,
    params: &SystemParameters,
    s: crate::solve::Solution,
) -> FrameResult {
    let nmfp = (0..N_ELEMENTS)
        .map(|k| {
            if problem.upper[k] > 0.0 {
                s.x[k] / problem.upper[k]
            } else {
                0.0
            }
        })
        .collect();
    let gf = system.glenoid.with_multiplier(params.stability_multiplier);
    // J_gh = −G: the head's force on the glenoid.
    let g = |axis| s.x[Unknown::Contact(Joint::Gh, axis).index()];
    let j = -Vec3::new(g(Axis::X), g(Axis::Y), g(Axis::Z));
    FrameResult {
        nmfp,
        gh_force_glenoid: [
            j.dot(&gf.compression),
            j.dot(&gf.superior),
            j.dot(&gf.anterior),
        ],
        status: s.status,
        relative_residual: s.relative_residual,
        infeasible_rows: s
            .infeasibility
            .map(|inf| inf.rows.iter().map(|(r, v)| (ROW_NAMES[*r], *v)).collect())
            .unwrap_or_default(),
        solver: s.solver,
        x: s.x.data.into(),
    }
}

/// The dynamic and static resultant shoulder torque summaries of `id` over the frames inside
/// `window` (docs/model.md §8; the exertion window, [`crate::analysis::exertion`]).
pub fn windowed_torques(
    id: &InverseDynamics,
    window: &TimeWindow,
) -> (TorqueSummary, TorqueSummary) {
    let inside = window.indices(&id.times_s);
    let windowed = |loads: &[crate::dynamics::FrameLoads]| {
        let torque: Vec<f64> = inside
            .iter()
            .filter_map(|&i| loads.get(i).map(|l| l.shoulder_torque_nm))
            .collect();
        let t: Vec<f64> = inside.iter().map(|&i| id.times_s[i]).collect();
        summarise_torque(&torque, &t, id.strength_nm)
    };
    (windowed(&id.dynamic_loads), windowed(&id.static_loads))
}

/// The per-trial summaries of solved `frames` (docs/model.md §8) and the force bound F_max of each
/// element \[N\]: peak nMFP over the solved frames, the hold-window mean nMFP (docs/model.md §7; NaN
/// where a frame in the window is not solved), the torque summaries, and effort by eqs 7 and 8
/// for a synthesized reach (docs/model.md §6); torques and effort over `window` (the trial's
/// [`Trial::exertion_window`]), which must hold at least one frame.
#[allow(clippy::too_many_arguments)]
pub fn summarise(
    model: &Model,
    trial: &Trial,
    times_s: &[f64],
    target_point: Option<Vec3>,
    id: &InverseDynamics,
    load_kg: f64,
    frames: &[FrameResult],
    window: TimeWindow,
) -> (TrialSummary, Vec<f64>) {
    let inside = window.indices(times_s);
    let (dynamic, static_) = windowed_torques(id, &window);
    let fmax_n: Vec<f64> = model
        .elements
        .iter()
        .enumerate()
        .map(|(i, e)| trial.params.max_force_n(i, e.pcsa_cm2))
        .collect();
    let solved: Vec<&FrameResult> = frames.iter().filter(|f| f.status.is_solved()).collect();
    let peak_nmfp = (0..N_ELEMENTS)
        .map(|k| {
            if solved.is_empty() {
                f64::NAN
            } else {
                solved.iter().map(|f| f.nmfp[k]).fold(0.0, f64::max)
            }
        })
        .collect();
    let hold_nmfp = (0..N_ELEMENTS)
        .map(|k| {
            let v: Vec<f64> = frames
                .iter()
                .map(|f| {
                    if f.status.is_solved() {
                        f.nmfp[k]
                    } else {
                        f64::NAN
                    }
                })
                .collect();
            hold_mean(times_s, &v).unwrap_or(f64::NAN)
        })
        .collect();
    // Effort (docs/model.md §6) needs the target: synthesized reaches only.
    let effort = match (&trial.source, &target_point) {
        (MotionSource::Reach { target, .. }, Some(tp)) => {
            let e = EffortInputs::from_trial(
                &dynamic,
                &trial.subject,
                tp,
                target.azimuth_deg,
                target.distance_pct,
            );
            Some((effort_eq7(e.tau_n), effort_eq8(&e)))
        }
        _ => None,
    };
    let summary = TrialSummary {
        load_kg,
        effort_eq7: effort.map(|e| e.0),
        effort_eq8: effort.map(|e| e.1),
        window,
        window_frames: inside.len(),
        dynamic,
        static_,
        infeasible_frames: frames.len() - solved.len(),
        max_residual: if solved.is_empty() {
            f64::NAN
        } else {
            solved
                .iter()
                .map(|f| f.relative_residual)
                .fold(0.0, f64::max)
        },
        peak_nmfp,
        hold_nmfp,
    };
    (summary, fmax_n)
}
