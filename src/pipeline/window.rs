//! A few frames of a trial solved without the rest: what `shoulderlab render` of one image needs
//! from a long motion file (issue 16: a frame of a 50 000-frame file solved the whole trial).
//!
//! The motion and the inverse dynamics are computed for the whole trial, as in
//! [`Pipeline::evaluate`]: the zero-phase filter and the derivatives run over all of it, so a
//! frame's loads are the same numbers. Only the warm-start chunks ([`Pipeline::warm_start_chunk`])
//! that hold the asked frames get their geometry and are solved, each from its first frame as in
//! the whole solve, so their results equal the whole evaluation's bit for bit.

use std::ops::Range;

use super::{summarise, Evaluation, MotionStage, Pipeline, PipelineError};
use crate::analysis::exertion::TimeWindow;
use crate::equilibrium::geometry_system;
use crate::model::geometry::BonePoses;

/// An evaluation of some frames of a trial ([`Pipeline::evaluate_frames`]).
#[derive(Debug)]
pub struct WindowEvaluation {
    /// The evaluation of frames `first..first + evaluation.times_s.len()` of the trial: every
    /// per-frame series of it starts at frame `first`. Its summary covers those frames only
    /// (its window is their time span); its dynamics' torque summaries are the whole trial's.
    pub evaluation: Evaluation,
    /// The trial's frame (0-based) that is the evaluation's frame 0.
    pub first: usize,
    /// Frames in the whole trial.
    pub trial_frames: usize,
}

impl Pipeline {
    /// Evaluate frames `frames` (0-based; clamped to the trial, at least one frame) without
    /// solving the rest of the trial: see the module docs. When the whole trial is already
    /// solved and its geometry kept, the window is cut from it instead.
    pub fn evaluate_frames(
        &mut self,
        frames: Range<usize>,
    ) -> Result<WindowEvaluation, PipelineError> {
        self.ensure_motion()?;
        self.ensure_dynamics()?;
        let (Some(m), Some((id, load_kg))) = (&self.motion, &self.dynamics) else {
            return Err(PipelineError::Cancelled);
        };
        let n = m.postures.len();
        if n == 0 {
            return Err(PipelineError::EmptyWindow {
                window: format!("{}:{}", frames.start, frames.end),
                first_s: 0.0,
                last_s: 0.0,
            });
        }
        let chunk = self.warm_start_chunk.max(1);
        let last = frames.end.max(frames.start.saturating_add(1)).min(n).max(1) - 1;
        let start = frames.start.min(last);
        // Whole chunks, so that each is warm-started from its own first frame as in the whole
        // solve.
        let lo = start / chunk * chunk;
        let hi = (last / chunk * chunk + chunk).min(n);
        let (geometry, results) = match (&self.geometry, &self.solved) {
            (Some(g), Some(solved)) => (g.geometry[lo..hi].to_vec(), solved[lo..hi].to_vec()),
            _ => {
                let geometry: Vec<_> = m.postures[lo..hi]
                    .iter()
                    .map(|p| self.model.frame(p))
                    .collect();
                let systems: Vec<_> = geometry
                    .iter()
                    .map(|g| geometry_system(&self.model, g))
                    .collect();
                let job = self.chunk_job(&m.postures, id, Some(&systems), lo);
                job.progress.start(hi - lo, 0);
                let mut results = Vec::with_capacity(hi - lo);
                for k in lo / chunk..hi.div_ceil(chunk) {
                    results.extend(job.solve(k)?);
                }
                (geometry, results)
            }
        };
        let evaluation = window_of(self, m, id, *load_kg, lo..hi, geometry, results);
        Ok(WindowEvaluation {
            evaluation,
            first: lo,
            trial_frames: n,
        })
    }

    /// The bone poses of every frame of the trial, without the muscle geometry (for a camera
    /// fitted to the whole trial while only a window is evaluated), running the motion stage
    /// only.
    pub fn bone_poses(&mut self) -> Result<Vec<BonePoses>, PipelineError> {
        self.ensure_motion()?;
        let m = self.motion.as_ref().ok_or(PipelineError::Cancelled)?;
        Ok(m.postures.iter().map(|p| self.model.pose(p).0).collect())
    }
}

/// The evaluation of frames `r` (with their geometry and results).
fn window_of(
    p: &Pipeline,
    m: &MotionStage,
    id: &crate::dynamics::InverseDynamics,
    load_kg: f64,
    r: Range<usize>,
    geometry: Vec<crate::model::geometry::GeometryFrame>,
    frames: Vec<super::FrameResult>,
) -> Evaluation {
    let times_s = m.motion.times_s[r.clone()].to_vec();
    let dynamics = id.window(r.clone());
    let window = TimeWindow {
        start_s: times_s[0],
        end_s: times_s[times_s.len() - 1],
    };
    let (summary, fmax_n) = summarise(
        &p.model,
        &p.trial,
        &times_s,
        m.target_point,
        &dynamics,
        load_kg,
        &frames,
        window,
    );
    Evaluation {
        target_point: m.target_point,
        times_s,
        phases: m.phases.as_ref().map(|ph| ph[r.clone()].to_vec()),
        girdle: p.girdles(&m.postures[r.clone()]),
        postures: m.postures[r].to_vec(),
        geometry,
        dynamics,
        frames,
        summary,
        fmax_n,
        hand_force: p.trial.hand_force,
        axes: m.report.axes.clone(),
        hand: m.report.hand.clone(),
    }
}
