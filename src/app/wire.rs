//! What crosses between the page and the browser's solver worker (a Web Worker with a second
//! instance of the module, [`super::solver_worker::SolveService`]): a [`Job`] and its [`Reply`] as
//! bytes.
//!
//! Layout of both: the job id (8 bytes, little endian), then the payload in postcard (serde's
//! compact binary form; every `f64` as its 8 bytes, so NaN and the last bit survive): for a job
//! its scenario and the motion read in memory (a picked file), for a reply the evaluation and
//! its wall time \[µs\], or the failure's message. The id comes first so that a job that cannot
//! be read is still answered, as a failure ([`unreadable_job`]).

use std::time::Duration;

use super::platform::{BrowserError, RemoteJob, Wire};
use super::solver::{Answer, Job, Reply, SolveFailure};
use crate::motion::Motion;
use crate::pipeline::{Evaluation, Progress};
use crate::scenario::Scenario;

/// The id of `bytes`, and the rest.
fn split_id(bytes: &[u8]) -> Result<(u64, &[u8]), BrowserError> {
    match bytes.split_first_chunk::<8>() {
        Some((id, rest)) => Ok((u64::from_le_bytes(*id), rest)),
        None => Err(format!(
            "{} bytes are too few for a message of the solver",
            bytes.len()
        )
        .into()),
    }
}

/// `id` followed by `payload` in postcard, or the serializer's complaint.
fn with_id<T: serde::Serialize>(id: u64, payload: &T) -> Result<Vec<u8>, String> {
    let out = id.to_le_bytes().to_vec();
    postcard::to_extend(payload, out).map_err(|e| e.to_string())
}

/// The reply to a job whose bytes could not be read: a failure naming why, under the job's id
/// when the bytes have one (else 0, which no job has, so that the page ignores it).
pub fn unreadable_job(bytes: &[u8], why: &str) -> Vec<u8> {
    let id = split_id(bytes).map_or(0, |(id, _)| id);
    failure(id, &format!("the solver could not read the request: {why}"))
}

/// The bytes of a failed reply.
fn failure(id: u64, message: &str) -> Vec<u8> {
    let payload: Result<(&Evaluation, u64), &str> = Err(message);
    with_id(id, &payload).unwrap_or_else(|_| id.to_le_bytes().to_vec())
}

impl Wire for Job {
    fn to_wire(&self) -> Vec<u8> {
        // A job that cannot be written is sent as its id alone: the worker answers that it
        // could not read it, so the page shows a failure instead of waiting.
        with_id(self.id, &(&self.scenario, &self.motion))
            .unwrap_or_else(|_| self.id.to_le_bytes().to_vec())
    }

    fn from_wire(bytes: &[u8]) -> Result<Self, BrowserError> {
        let (id, rest) = split_id(bytes)?;
        let (scenario, motion): (Scenario, Option<Motion>) =
            postcard::from_bytes(rest).map_err(|e| BrowserError(e.to_string()))?;
        Ok(Self {
            id,
            scenario,
            motion,
            progress: Progress::new(),
        })
    }
}

impl RemoteJob for Job {
    fn progress(&self) -> &Progress {
        &self.progress
    }
}

impl Wire for Reply {
    fn to_wire(&self) -> Vec<u8> {
        let payload: Result<(&Evaluation, u64), String> = match &self.result {
            Ok(a) => Ok((
                &a.evaluation,
                u64::try_from(a.elapsed.as_micros()).unwrap_or(u64::MAX),
            )),
            Err(e) => Err(e.to_string()),
        };
        with_id(self.id, &payload).unwrap_or_else(|e| {
            failure(
                self.id,
                &format!("the solver could not send its answer: {e}"),
            )
        })
    }

    fn from_wire(bytes: &[u8]) -> Result<Self, BrowserError> {
        let (id, rest) = split_id(bytes)?;
        let payload: Result<Result<(Evaluation, u64), String>, _> = postcard::from_bytes(rest);
        let result = match payload {
            Ok(Ok((evaluation, us))) => Ok(Answer {
                evaluation,
                elapsed: Duration::from_micros(us),
            }),
            Ok(Err(message)) => Err(SolveFailure::Remote(message)),
            Err(e) => Err(SolveFailure::Remote(format!(
                "the page could not read the solver's answer: {e}"
            ))),
        };
        Ok(Self { id, result })
    }
}
