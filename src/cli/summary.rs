//! `shoulderlab summary`: the default scenario (`shoulderlab::scenario::Scenario::default`)
//! solved and summarised without the app window.

use anyhow::Result;

use shoulderlab::scenario::Scenario;

use super::Status;

pub fn summary() -> Result<Status> {
    super::run::run_scenario(&Scenario::default(), None, None, false)
}
