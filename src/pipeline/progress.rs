//! How far an evaluation has got, and its cancel switch.
//!
//! In: the solve stage counting frames; another thread cancelling. Out: (frames solved,
//! frames to solve), and [`PipelineError::Cancelled`] at the next check after a cancel.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;

use super::error::PipelineError;

/// How far an evaluation has got, and a way to stop it: a live view that re-solves after every
/// slider move cancels the solve in flight. Clones share the same state, so one clone can be
/// given to [`Pipeline::progress`](crate::pipeline::Pipeline::progress) and another read or cancelled from another thread.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    cancel: Arc<AtomicBool>,
    frames_done: Arc<AtomicUsize>,
    frames_total: Arc<AtomicUsize>,
    /// Frames (of geometry or solved) an evaluation may do before it pauses; 0: no limit.
    budget: Arc<AtomicUsize>,
    /// Frames done since the budget was set.
    spent: Arc<AtomicUsize>,
}

impl Progress {
    /// Not cancelled, nothing solved.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stop the evaluation at the next frame (or stage): it returns
    /// [`PipelineError::Cancelled`]. Cancelling is permanent for this progress and its clones.
    pub fn cancel(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    /// Whether [`Progress::cancel`] was called.
    pub fn is_cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    /// (frames solved, frames to solve) of the solve stage; (0, 0) before it starts, and
    /// both equal to the trial's frame count once the solve is done or was cached.
    pub fn frames(&self) -> (usize, usize) {
        (
            self.frames_done.load(Ordering::Relaxed),
            self.frames_total.load(Ordering::Relaxed),
        )
    }

    /// Let the evaluation do about `frames` frames of work (a frame's geometry, or a frame
    /// solved; the solve pauses between its chunks of frames, so it may do up to a chunk
    /// more) and then return [`PipelineError::Paused`], keeping what it did; `0` removes the
    /// limit. Counting starts anew with each call. The browser's solver worker evaluates in
    /// such slices so that it can read newer requests between them.
    pub fn set_budget(&self, frames: usize) {
        self.spent.store(0, Ordering::Relaxed);
        self.budget.store(frames, Ordering::Relaxed);
    }

    /// Whether a budget is set ([`Progress::set_budget`]).
    pub fn is_budgeted(&self) -> bool {
        self.budget.load(Ordering::Relaxed) > 0
    }

    /// Set (frames solved, frames to solve) as another instance reports them (the browser's
    /// solver worker runs the evaluation; the page shows its progress).
    pub fn report(&self, done: usize, total: usize) {
        self.start(total, done);
    }

    /// Cancelled, or the budget used up.
    pub(super) fn check_pause(&self) -> Result<(), PipelineError> {
        self.check()?;
        let budget = self.budget.load(Ordering::Relaxed);
        if budget > 0 && self.spent.load(Ordering::Relaxed) >= budget {
            Err(PipelineError::Paused)
        } else {
            Ok(())
        }
    }

    /// `frames` frames of work done (counted against the budget).
    pub(super) fn spend(&self, frames: usize) {
        self.spent.fetch_add(frames, Ordering::Relaxed);
    }

    pub(super) fn check(&self) -> Result<(), PipelineError> {
        if self.is_cancelled() {
            Err(PipelineError::Cancelled)
        } else {
            Ok(())
        }
    }

    /// One more frame solved.
    pub(super) fn frame_done(&self) {
        self.frames_done.fetch_add(1, Ordering::Relaxed);
    }

    pub(super) fn start(&self, total: usize, done: usize) {
        self.frames_total.store(total, Ordering::Relaxed);
        self.frames_done.store(done, Ordering::Relaxed);
    }
}
