//! `shoulderlab derive-asset`: the model asset and the anatomical bone meshes regenerated from
//! the reference data (`../shared/reference`, or `--reference DIR`).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::export::Writer;
use shoulderlab::model::asset::ModelAsset;
use shoulderlab::model::derive::{default_reference_dir, derive_asset, derive_bone_meshes};

#[derive(Args, Clone)]
pub struct DeriveAssetArgs {
    /// The reference data directory.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Where to write the asset (refuses to overwrite an existing file unless --force).
    #[arg(long, default_value = "assets/model/shoulder.toml")]
    pub out: PathBuf,
    /// Where to write the asset's binary form, which the browser build reads
    /// (model::asset::DEFAULT_ASSET_POSTCARD).
    #[arg(long, default_value = "assets/model/shoulder.postcard")]
    pub binary_out: PathBuf,
    /// Where to write the anatomical bone meshes (format: src/model/bone_mesh.rs).
    #[arg(long, default_value = "assets/model/bones.slbm")]
    pub meshes_out: PathBuf,
    /// Overwrite existing files.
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
    writer.check(&a.binary_out)?;
    writer.check(&a.meshes_out)?;
    let asset = derive_asset(&dir)?;
    asset.validate("derived asset")?;
    let meshes = derive_bone_meshes(&dir)?;
    let toml = asset.to_toml_string();
    // The binary form of the asset as read back from the TOML, so that the two are the same
    // numbers (tests/asset.rs checks it).
    let binary = ModelAsset::from_toml_str(&toml, &a.out.display().to_string())?.to_postcard();
    writer.write(&a.out, toml.as_bytes())?;
    writer.write(&a.binary_out, &binary)?;
    let bytes = meshes.encode();
    writer.write(&a.meshes_out, &bytes)?;
    eprintln!(
        "wrote {} and {} from {}",
        a.out.display(),
        a.binary_out.display(),
        dir.display()
    );
    eprintln!(
        "wrote {} ({} parts, {} triangles, {} bytes)",
        a.meshes_out.display(),
        meshes.parts.len(),
        meshes.triangle_count(),
        bytes.len()
    );
    Ok(super::Status::Done)
}
