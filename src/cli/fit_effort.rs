//! `shoulderlab fit-effort`: the dissertation's effort models (eqs 7–8) fitted to a user's
//! rated trials.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

#[derive(Args, Clone)]
pub struct FitEffortArgs {
    /// Ratings CSV (see `shoulderlab::effort` docs for the layout).
    pub ratings: PathBuf,
}

pub fn fit_effort(a: &FitEffortArgs) -> Result<super::Status> {
    let table = shoulderlab::effort::read_ratings_csv(&a.ratings)?;
    let report = shoulderlab::effort::fit_effort(&table).to_string();
    super::say!(super::Console::stdout(), "{}", report.trim_end())?;
    Ok(super::Status::Done)
}
