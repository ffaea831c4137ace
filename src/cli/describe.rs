//! `shoulderlab describe`: the built-in model as tables — the 38 elements and the equilibrium
//! system's unknowns and rows — generated from the code (`shoulderlab::export::describe`);
//! docs/model.md embeds them and a test checks that it holds the current ones.

use std::path::PathBuf;

use anyhow::{Context, Result};
use clap::Args;

use shoulderlab::export::describe;
use shoulderlab::model::asset::ModelAsset;

#[derive(Args, Clone)]
pub struct DescribeArgs {
    /// Print the tables as the blocks docs/model.md embeds (with their BEGIN/END GENERATED
    /// lines) instead of the bare tables.
    #[arg(long)]
    pub markdown: bool,
    /// With --markdown: print this document with its generated blocks replaced (the file is
    /// only read; scripts/model-doc writes the result back).
    #[arg(long, value_name = "DOC", requires = "markdown")]
    pub splice: Option<PathBuf>,
}

pub fn describe(a: &DescribeArgs) -> Result<super::Status> {
    let asset = ModelAsset::default_asset()?;
    let text = match (&a.splice, a.markdown) {
        (Some(doc), _) => {
            let old = std::fs::read_to_string(doc)
                .with_context(|| format!("cannot read the document {}", doc.display()))?;
            describe::splice(&old, &asset).with_context(|| format!("{}", doc.display()))?
        }
        (None, true) => describe::markdown(&asset),
        (None, false) => format!(
            "{}\n{}",
            describe::elements_table(&asset),
            describe::system_table()
        ),
    };
    super::say!(super::Console::stdout(), "{}", text.trim_end())?;
    Ok(super::Status::Done)
}
