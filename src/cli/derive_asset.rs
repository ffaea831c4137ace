//! `shoulderlab derive-asset`: the model asset and the anatomical bone meshes regenerated from
//! the reference data (`../shared/reference`, or `--reference DIR`).

use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::Args;

use shoulderlab::export::Writer;
use shoulderlab::model::derive::{default_reference_dir, derive_asset, derive_bone_meshes};

#[derive(Args, Clone)]
pub struct DeriveAssetArgs {
    /// The reference data directory.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// Where to write the asset (refuses to overwrite an existing file unless --force).
    #[arg(long, default_value = "assets/model/shoulder.toml")]
    pub out: PathBuf,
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
    writer.check(&a.meshes_out)?;
    let asset = derive_asset(&dir)?;
    asset.validate("derived asset")?;
    let meshes = derive_bone_meshes(&dir)?;
    writer.write(&a.out, asset.to_toml_string().as_bytes())?;
    let bytes = meshes.encode();
    writer.write(&a.meshes_out, &bytes)?;
    eprintln!("wrote {} from {}", a.out.display(), dir.display());
    eprintln!(
        "wrote {} ({} parts, {} triangles, {} bytes)",
        a.meshes_out.display(),
        meshes.parts.len(),
        meshes.triangle_count(),
        bytes.len()
    );
    Ok(super::Status::Done)
}
