//! `shoulderlab fit-effort`: the dissertation's effort models (eqs 7–8) fitted to a user's
//! rated trials.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

#[derive(Args, Clone)]
pub struct FitEffortArgs {
    /// Ratings CSV (see `shoulderlab::effort` docs for the layout).
    pub ratings: PathBuf,
    /// Let ratings outside 0–10 (CR-10's "above 10") and implausible subject columns through.
    #[arg(long)]
    pub allow_implausible: bool,
}

pub fn fit_effort(a: &FitEffortArgs) -> Result<super::Status> {
    let table = shoulderlab::effort::read_ratings_csv(&a.ratings)?;
    let found = table.implausible();
    if !a.allow_implausible && !found.is_empty() {
        anyhow::bail!(
            "{}; pass --allow-implausible to use it anyway",
            found.join("; ")
        );
    }
    let report = shoulderlab::effort::fit_effort(&table).to_string();
    super::say!(super::Console::stdout(), "{}", report.trim_end())?;
    Ok(super::Status::Done)
}
