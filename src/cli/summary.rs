//! `shoulderlab summary`: a scenario (the default, `shoulderlab::scenario::Scenario::default`,
//! or a scenario file with flags over it) solved and summarised without the app window: `run`
//! without `--out`.

use anyhow::Result;
use clap::Args;

use super::args::TrialArgs;
use super::Status;

#[derive(Args, Clone, Default)]
pub struct SummaryArgs {
    #[command(flatten)]
    pub trial: TrialArgs,
}

pub fn summary(a: &SummaryArgs) -> Result<Status> {
    let s = a.trial.scenario()?;
    super::run::run_scenario(&s, None, None, a.trial.scenario.allow_implausible)
}
