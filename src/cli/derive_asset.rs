//! `shoulderlab derive-asset`: the model asset regenerated from the reference data
//! (`../shared/reference`, or `--reference DIR`).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::export::Writer;
use shoulderlab::model::derive::{default_reference_dir, derive_asset};

#[derive(Args, Clone)]
pub struct DeriveAssetArgs {
    /// The reference data directory.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Where to write the asset (refuses to overwrite an existing file unless --force).
    #[arg(long, default_value = "assets/model/shoulder.toml")]
    pub out: PathBuf,
    /// Overwrite an existing file.
    #[arg(long)]
    pub force: bool,
}

pub fn derive(a: &DeriveAssetArgs) -> Result<super::Status> {
    let dir = match a.reference.clone().or_else(default_reference_dir) {
        Some(d) => d,
        None => bail!("no reference data: pass --reference DIR (the shared/reference folder)"),
    };
    let writer = Writer::new(a.force);
    writer.check(&a.out)?;
    let asset = derive_asset(&dir)?;
    asset.validate("derived asset")?;
    writer.write(&a.out, asset.to_toml_string().as_bytes())?;
    eprintln!("wrote {} from {}", a.out.display(), dir.display());
    Ok(super::Status::Done)
}
