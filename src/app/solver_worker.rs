//! The browser's solver worker: the side of [`super::solver`]'s seam that runs in a Web Worker
//! with its own instance of the module (`web/solver-worker.js` drives it through `src/web.rs`).
//!
//! In: jobs as bytes ([`super::wire`]). Out: answers as bytes, and the progress of the job in
//! flight. The same [`SolveCore`] as the desktop's worker thread evaluates them, in slices.

use std::time::Duration;

use super::platform::{Instant, Wire};
use super::solver::{Answer, Job, Reply, SolveCore, SolveFailure};
use super::wire::unreadable_job;
use crate::pipeline::PipelineError;

/// Frames the browser's worker does per slice at first ([`SolveService`]).
const FIRST_SLICE_FRAMES: usize = 8;
/// How long a slice of the browser's worker should take: between slices it reads newer
/// requests, so this is how late a newer request cancels the one in flight.
const SLICE_TARGET: Duration = Duration::from_millis(12);

/// The browser's solver worker (a Web Worker with its own instance of the module, driven by
/// `web/solver-worker.js` through `src/web.rs`): jobs arrive as bytes ([`super::wire`]), the
/// same [`SolveCore`] as the desktop's thread evaluates them in slices of about
/// `SLICE_TARGET`
/// ([`Progress::set_budget`](crate::pipeline::progress::Progress::set_budget), the frame
/// budget adapted to the time a frame
/// takes), and between slices the worker reads newer jobs: a newer job replaces (cancels) the
/// one in flight after its current slice, and its cached stages serve the newer one as on the
/// desktop. Answers leave as bytes.
pub struct SolveService {
    core: SolveCore,
    /// The job in flight and when its first slice started.
    job: Option<(Job, Instant)>,
    /// An answer ready to leave (a job that could not be read is answered at once).
    ready: Option<Vec<u8>>,
    /// Frames per slice.
    slice_frames: usize,
    /// Keep [`SolveService::slice_frames`] as it is (tests), instead of adapting it to the pace.
    fixed_slices: bool,
}

impl Default for SolveService {
    fn default() -> Self {
        Self::new()
    }
}

impl SolveService {
    /// Nothing cached, nothing in flight.
    pub fn new() -> Self {
        Self {
            core: SolveCore::new(),
            job: None,
            ready: None,
            slice_frames: FIRST_SLICE_FRAMES,
            fixed_slices: false,
        }
    }

    /// A newer job (its bytes, [`super::wire`]): it replaces the one in flight.
    pub fn submit(&mut self, bytes: &[u8]) {
        match Job::from_wire(bytes) {
            Ok(job) => {
                if let Some((old, _)) = self.job.take() {
                    old.progress.cancel();
                }
                self.ready = None;
                self.job = Some((job, Instant::now()));
            }
            Err(e) => {
                self.job = None;
                self.ready = Some(unreadable_job(bytes, &e.0));
            }
        }
    }

    /// Whether a job is in flight or an answer waits.
    pub fn busy(&self) -> bool {
        self.job.is_some() || self.ready.is_some()
    }

    /// (frames solved, frames to solve) of the job in flight; (0, 0) when idle.
    pub fn progress(&self) -> (usize, usize) {
        self.job
            .as_ref()
            .map_or((0, 0), |(j, _)| j.progress.frames())
    }

    /// One slice of the job in flight: its answer's bytes when it finished in this slice (or
    /// could not be read), else `None` (call again).
    pub fn step(&mut self) -> Option<Vec<u8>> {
        if let Some(r) = self.ready.take() {
            return Some(r);
        }
        let (job, started) = self.job.as_ref()?;
        let slice = Instant::now();
        job.progress.set_budget(self.slice_frames);
        let result = self.core.solve(job);
        // Aim the next slice at SLICE_TARGET from this one's pace.
        if !self.fixed_slices {
            let took = slice.elapsed().as_secs_f64().max(1e-4);
            let pace = self.slice_frames as f64 / took;
            self.slice_frames = (pace * SLICE_TARGET.as_secs_f64()).clamp(1.0, 400.0) as usize;
        }
        let result = match result {
            Err(SolveFailure::Pipeline(PipelineError::Paused)) => return None,
            r => r,
        };
        let elapsed = started.elapsed();
        let id = job.id;
        self.job = None;
        let reply = Reply {
            id,
            result: result.map(|evaluation| Answer {
                evaluation,
                elapsed,
            }),
        };
        Some(reply.to_wire())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::Progress;
    use crate::scenario::{Mode, Scenario};

    fn job(id: u64, scenario: Scenario) -> Job {
        Job {
            id,
            scenario,
            motion: None,
            progress: Progress::new(),
        }
    }

    /// Step the service until it answers; the answer and the number of slices.
    fn run(service: &mut SolveService) -> (Reply, usize) {
        for slices in 1..10_000 {
            if let Some(bytes) = service.step() {
                return (Reply::from_wire(&bytes).expect("a reply"), slices);
            }
        }
        panic!("no answer");
    }

    /// What the page gets from the worker (bytes both ways, solved in slices) is what the
    /// desktop's thread gives, to the last bit (the Debug form shows every field, NaN too).
    #[test]
    fn the_worker_answers_as_the_desktop_does_bit_for_bit() {
        for scenario in [
            Scenario::default(),
            Scenario {
                mode: Mode::Posture,
                ..Scenario::default()
            },
        ] {
            let direct = SolveCore::new()
                .solve(&job(1, scenario.clone()))
                .expect("solves");
            let mut service = SolveService::new();
            (service.slice_frames, service.fixed_slices) = (20, true);
            service.submit(&job(7, scenario.clone()).to_wire());
            assert!(service.busy());
            let (reply, slices) = run(&mut service);
            assert!(!service.busy());
            assert_eq!(reply.id, 7);
            let answer = reply.result.expect("solved");
            if !scenario.is_posture() {
                assert!(slices > 2, "solved in {slices} slices");
            }
            assert_eq!(
                format!("{:?}", answer.evaluation),
                format!("{direct:?}"),
                "{scenario:?}"
            );
        }
    }

    /// A newer job replaces the one in flight after its current slice: only the newer one is
    /// answered, from the stages the older one left (its geometry), and equals a fresh solve.
    #[test]
    fn a_newer_job_replaces_the_one_in_flight_after_its_slice() {
        let mut service = SolveService::new();
        (service.slice_frames, service.fixed_slices) = (20, true);
        service.submit(&job(1, Scenario::default()).to_wire());
        for _ in 0..12 {
            assert!(service.step().is_none(), "the first job is still in flight");
        }
        let newer = Scenario {
            theta: 0.6,
            ..Scenario::default()
        };
        service.submit(&job(2, newer.clone()).to_wire());
        let (reply, _) = run(&mut service);
        assert_eq!(reply.id, 2);
        assert!(
            service.step().is_none() && !service.busy(),
            "nothing for job 1"
        );
        let fresh = SolveCore::new().solve(&job(3, newer)).expect("solves");
        let got = reply.result.expect("solved").evaluation;
        assert_eq!(format!("{got:?}"), format!("{fresh:?}"));
    }

    /// A motion read in memory (the browser's picker) travels with its job.
    #[test]
    fn a_motion_read_in_memory_travels_with_its_job() {
        let trial = Scenario::default().trial().expect("trial");
        let motion = crate::pipeline::Pipeline::new(trial)
            .expect("pipeline")
            .motion()
            .expect("motion")
            .clone();
        let scenario = Scenario {
            file: Some("picked.trc".into()),
            ..Scenario::default()
        };
        let mut j = job(4, scenario);
        j.motion = Some(motion.clone());
        let back = Job::from_wire(&j.to_wire()).expect("reads");
        assert_eq!(back.id, 4);
        assert_eq!(back.scenario, j.scenario);
        assert_eq!(format!("{:?}", back.motion), format!("{:?}", Some(motion)));
    }

    /// Bytes that are not a job get an answer saying so (under the job's id when they have
    /// one), not silence; a failure crosses as its message.
    #[test]
    fn an_unreadable_job_is_answered_with_why() {
        let mut service = SolveService::new();
        let mut bytes = 9u64.to_le_bytes().to_vec();
        bytes.extend([0xff; 5]);
        service.submit(&bytes);
        let (reply, _) = run(&mut service);
        assert_eq!(reply.id, 9);
        let Err(e) = reply.result else {
            panic!("no failure")
        };
        assert!(e.to_string().contains("could not read the request"), "{e}");
        service.submit(&[1, 2]);
        let (reply, _) = run(&mut service);
        assert_eq!(reply.id, 0);

        let bad = Scenario {
            theta: -3.0,
            ..Scenario::default()
        };
        let expected = SolveCore::new()
            .solve(&job(1, bad.clone()))
            .expect_err("refused")
            .to_string();
        service.submit(&job(5, bad).to_wire());
        let (reply, _) = run(&mut service);
        let Err(e) = reply.result else {
            panic!("no failure")
        };
        assert_eq!(e.to_string(), expected);
    }
}
