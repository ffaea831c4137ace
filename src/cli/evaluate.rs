//! `shoulderlab evaluate`: model trials against EMG (MODEL.md §7): on/off concordance and
//! correlations.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use shoulderlab::analysis::evaluate::{evaluate_emg_file, ModelTrial};
use shoulderlab::analysis::read_trials_csv;
use shoulderlab::model::asset::N_ELEMENTS;
use shoulderlab::scenario::{subject_preset, Scenario};

#[derive(Args, Clone)]
pub struct EvaluateArgs {
    /// EMG CSV in % MVC (layout in `shoulderlab::analysis::emg`).
    #[arg(long)]
    pub emg: PathBuf,
    /// Trials CSV: `trial,subject,azimuth,elevation,distance,load` (load as 25% or 2.4kg).
    #[arg(long)]
    pub trials: PathBuf,
}

pub fn evaluate(a: &EvaluateArgs) -> Result<super::Status> {
    let mut model_trials = Vec::new();
    for row in read_trials_csv(&a.trials)? {
        let scenario = Scenario {
            subject: subject_preset(&row.subject)?,
            target: row.target,
            load: row.load,
            ..Scenario::default()
        };
        let eval = scenario.pipeline()?.evaluate()?;
        model_trials.push(ModelTrial {
            id: row.id,
            times_s: eval.times_s.clone(),
            shoulder_torque_nm: eval
                .dynamics
                .dynamic_loads
                .iter()
                .map(|l| l.shoulder_torque_nm)
                .collect(),
            nmfp: eval
                .frames
                .iter()
                .map(|f| {
                    let mut a = [0.0; N_ELEMENTS];
                    a.copy_from_slice(&f.nmfp);
                    a
                })
                .collect(),
        });
    }
    let report = evaluate_emg_file(&a.emg, &model_trials)?.to_string();
    super::say!(super::Console::stdout(), "{}", report.trim_end())?;
    Ok(super::Status::Done)
}
