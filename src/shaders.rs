//! The WGSL sources of the renderer's pipelines, loaded from `shaders/` in one place. Plain
//! text, no GPU types, so that a CPU-only test can validate them with naga.
//!
//! Each pipeline's file is appended to `shaders/prelude.wgsl` (the shared `Globals` uniform
//! and sRGB helpers). Entry points are `vs_main` and `fs_main`.

/// The shared prelude.
pub const PRELUDE: &str = include_str!("../shaders/prelude.wgsl");

/// (pipeline name, its WGSL file's text), one file per pipeline.
pub const PIPELINES: [(&str, &str); 3] = [
    ("mesh", include_str!("../shaders/mesh.wgsl")),
    ("translucent", include_str!("../shaders/translucent.wgsl")),
    ("line", include_str!("../shaders/line.wgsl")),
];

/// The full source of a pipeline's shader (prelude + file), or None for an unknown name.
pub fn source(pipeline: &str) -> Option<String> {
    PIPELINES
        .iter()
        .find(|(name, _)| *name == pipeline)
        .map(|(_, text)| format!("{PRELUDE}\n{text}"))
}
