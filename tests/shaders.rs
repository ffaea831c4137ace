//! Every WGSL shader parses and validates with naga, and translates to GLSL ES 3.0 for WebGL2
//! (what wgpu's GL backend does in the browser), without a GPU.

use naga::back::glsl;
use naga::valid::{Capabilities, ValidationFlags, Validator};
use shoulderlab::shaders::{source, PIPELINES};

#[test]
fn every_shader_validates_and_fits_webgl2() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    // Every file in shaders/ is a pipeline or the prelude: none is left unchecked.
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("shaders/")
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    files.sort();
    let mut expected: Vec<String> = PIPELINES
        .iter()
        .map(|(n, _, _)| format!("{n}.wgsl"))
        .chain(["prelude.wgsl".to_string(), "mesh_vertex.wgsl".to_string()])
        .collect();
    expected.sort();
    assert_eq!(
        files, expected,
        "shaders/ and shoulderlab::shaders::PIPELINES disagree"
    );

    for (name, _, _) in PIPELINES {
        let text = source(name).expect("known pipeline");
        let module = naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{name}.wgsl: {}", e.emit_to_string(&text)));
        // WebGL2 has none of the optional capabilities.
        let info = Validator::new(ValidationFlags::all(), Capabilities::empty())
            .validate(&module)
            .unwrap_or_else(|e| panic!("{name}.wgsl: {}", e.emit_to_string(&text)));
        for (stage, entry) in [
            (naga::ShaderStage::Vertex, "vs_main"),
            (naga::ShaderStage::Fragment, "fs_main"),
        ] {
            let mut out = String::new();
            let options = glsl::Options {
                version: glsl::Version::Embedded {
                    version: 300,
                    is_webgl: true,
                },
                ..glsl::Options::default()
            };
            let pipeline = glsl::PipelineOptions {
                shader_stage: stage,
                entry_point: entry.to_string(),
                multiview: None,
            };
            let mut writer = glsl::Writer::new(
                &mut out,
                &module,
                &info,
                &options,
                &pipeline,
                naga::proc::BoundsCheckPolicies::default(),
            )
            .unwrap_or_else(|e| panic!("{name}.wgsl {entry}: no GLSL ES 3.0 writer: {e}"));
            writer
                .write()
                .unwrap_or_else(|e| panic!("{name}.wgsl {entry}: GLSL ES 3.0: {e}"));
            assert!(out.contains("#version 300 es"), "{name} {entry}");
        }
    }
}

#[test]
fn unknown_pipeline_has_no_source() {
    assert!(source("nope").is_none());
}
