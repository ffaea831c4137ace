//! The WGSL sources of the renderer's pipelines, loaded from `shaders/` in one place. Plain
//! text, no GPU types, so that a CPU-only test can validate them with naga.
//!
//! Each pipeline's file is appended to `shaders/prelude.wgsl` (the shared `Globals` uniform
//! and sRGB helpers) and, for the triangle pipelines, `shaders/mesh_vertex.wgsl`. Entry points are `vs_main` and `fs_main`.

/// The shared prelude.
pub const PRELUDE: &str = include_str!("../shaders/prelude.wgsl");

/// The vertex stage shared by the pipelines that draw `MeshVertex` triangles
/// (`shoulderlab::render::MeshVertex` mirrors its `struct MeshVertex`).
pub const MESH_VERTEX: &str = include_str!("../shaders/mesh_vertex.wgsl");

/// (pipeline name, its WGSL file's text, whether it uses [`MESH_VERTEX`]), one file per
/// pipeline.
pub const PIPELINES: [(&str, &str, bool); 4] = [
    ("mesh", include_str!("../shaders/mesh.wgsl"), true),
    (
        "translucent",
        include_str!("../shaders/translucent.wgsl"),
        true,
    ),
    ("line", include_str!("../shaders/line.wgsl"), false),
    (
        "background",
        include_str!("../shaders/background.wgsl"),
        false,
    ),
];

/// The full source of a pipeline's shader (prelude, the shared vertex stage where used, the
/// pipeline's file), or None for an unknown name.
pub fn source(pipeline: &str) -> Option<String> {
    PIPELINES
        .iter()
        .find(|(name, _, _)| *name == pipeline)
        .map(|(_, text, mesh)| {
            let vertex = if *mesh { MESH_VERTEX } else { "" };
            format!("{PRELUDE}\n{vertex}\n{text}")
        })
}
