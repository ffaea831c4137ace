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

/// The `#[repr(C)]` structs of src/render/gpu_types.rs against naga's reading of the WGSL
/// structs they mirror: same member names in the same order, same offsets and sizes, same
/// struct size, so that a change on one side alone fails. `Globals` is a uniform, laid out by
/// WGSL's host-shareable rules, which naga's `offset` and `span` give. A vertex-input struct
/// is read through the pipeline's `VertexBufferLayout` instead (naga's offsets for it follow
/// the uniform rules and mean nothing): its members, in declaration order, are packed tightly
/// by their types' sizes, and each `@location` must be the Rust attribute of that location,
/// with the member's format and offset.
#[cfg(feature = "gui")]
mod gpu_layout {
    use std::mem::{offset_of, size_of};

    use naga::{AddressSpace, Binding, Handle, Module, Scalar, Type, TypeInner, VectorSize};
    use shoulderlab::render::{Globals, LineVertex, MeshVertex};
    use shoulderlab::shaders::{source, PIPELINES};

    /// (name, offset, size, WGSL type) of each listed field of a Rust struct, names as
    /// written.
    macro_rules! fields {
        ($t:ty: $($f:ident),* $(,)?) => {{
            let zero = <$t>::default();
            vec![$((
                stringify!($f).to_string(),
                offset_of!($t, $f),
                std::mem::size_of_val(&zero.$f),
                wgsl_type_of(&zero.$f).to_string(),
            )),*]
        }};
    }

    /// A Rust field type's WGSL counterpart.
    trait WgslType {
        const WGSL: &'static str;
    }
    impl WgslType for f32 {
        const WGSL: &'static str = "f32";
    }
    impl WgslType for u32 {
        const WGSL: &'static str = "u32";
    }
    impl WgslType for [f32; 2] {
        const WGSL: &'static str = "vec2<f32>";
    }
    impl WgslType for [f32; 3] {
        const WGSL: &'static str = "vec3<f32>";
    }
    impl WgslType for [f32; 4] {
        const WGSL: &'static str = "vec4<f32>";
    }
    impl WgslType for [[f32; 4]; 4] {
        const WGSL: &'static str = "mat4x4<f32>";
    }

    fn wgsl_type_of<T: WgslType>(_: &T) -> &'static str {
        T::WGSL
    }

    /// The WGSL spelling of a naga type (the few the mirrored structs use).
    fn wgsl_type(module: &Module, ty: Handle<Type>) -> String {
        let scalar = |s: Scalar| match s {
            Scalar::F32 => "f32",
            Scalar::U32 => "u32",
            Scalar::I32 => "i32",
            _ => "?",
        };
        let n = u8::from;
        match module.types[ty].inner {
            TypeInner::Scalar(s) => scalar(s).to_string(),
            TypeInner::Vector { size, scalar: s } => format!("vec{}<{}>", n(size), scalar(s)),
            TypeInner::Matrix {
                columns,
                rows,
                scalar: s,
            } => format!("mat{}x{}<{}>", n(columns), n(rows), scalar(s)),
            ref other => format!("{other:?}"),
        }
    }

    fn parse(pipeline: &str) -> Module {
        let text = source(pipeline).expect("known pipeline");
        naga::front::wgsl::parse_str(&text)
            .unwrap_or_else(|e| panic!("{pipeline}.wgsl: {}", e.emit_to_string(&text)))
    }

    fn find_struct(module: &Module, name: &str) -> Handle<Type> {
        module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .map(|(h, _)| h)
            .unwrap_or_else(|| panic!("no WGSL struct `{name}`"))
    }

    fn members(module: &Module, ty: Handle<Type>) -> (&[naga::StructMember], u32) {
        match &module.types[ty].inner {
            TypeInner::Struct { members, span } => (members, *span),
            other => panic!("{:?} is not a struct: {other:?}", module.types[ty].name),
        }
    }

    fn size(module: &Module, ty: Handle<Type>) -> usize {
        module.types[ty].inner.size(module.to_ctx()) as usize
    }

    /// The vertex format a WGSL vertex input of type `ty` is read with.
    fn vertex_format(module: &Module, ty: Handle<Type>) -> Option<wgpu::VertexFormat> {
        use wgpu::VertexFormat as F;
        match module.types[ty].inner {
            TypeInner::Scalar(Scalar::F32) => Some(F::Float32),
            TypeInner::Vector {
                size,
                scalar: Scalar::F32,
            } => Some(match size {
                VectorSize::Bi => F::Float32x2,
                VectorSize::Tri => F::Float32x3,
                VectorSize::Quad => F::Float32x4,
            }),
            _ => None,
        }
    }

    #[test]
    fn globals_mirrors_the_wgsl_uniform() {
        let rust = fields!(
            Globals: clip_from_world,
            eye,
            fog_start,
            light,
            encode_srgb,
            fill,
            fog_end,
            rim,
            fog_strength,
            fog_colour
        );
        for (pipeline, _, _) in PIPELINES {
            let module = parse(pipeline);
            let ty = find_struct(&module, "Globals");
            // It is the uniform the pipelines bind at group 0, binding 0.
            let bound = module.global_variables.iter().any(|(_, g)| {
                g.ty == ty
                    && g.space == AddressSpace::Uniform
                    && g.binding
                        .as_ref()
                        .is_some_and(|b| b.group == 0 && b.binding == 0)
            });
            assert!(
                bound,
                "{pipeline}: Globals is not the uniform at @group(0) @binding(0)"
            );
            let (members, span) = members(&module, ty);
            let wgsl: Vec<(String, usize, usize, String)> = members
                .iter()
                .map(|m| {
                    (
                        m.name.clone().unwrap_or_default(),
                        m.offset as usize,
                        size(&module, m.ty),
                        wgsl_type(&module, m.ty),
                    )
                })
                .collect();
            assert_eq!(
                wgsl, rust,
                "{pipeline}: (member, offset, size, type) of shaders/prelude.wgsl `Globals` vs \
                 src/render/gpu_types.rs `Globals`"
            );
            assert_eq!(
                span as usize,
                size_of::<Globals>(),
                "{pipeline}: Globals size"
            );
        }
    }

    /// The module's vertex entry point `vs_main`.
    fn vertex_stage(module: &naga::Module) -> &naga::EntryPoint {
        module
            .entry_points
            .iter()
            .find(|e| e.name == "vs_main")
            .expect("vs_main")
    }

    fn check_vertex(
        pipeline: &str,
        name: &str,
        rust: Vec<(String, usize, usize, String)>,
        attributes: &[wgpu::VertexAttribute],
        layout: wgpu::VertexBufferLayout<'_>,
        rust_size: usize,
    ) {
        let module = parse(pipeline);
        let ty = find_struct(&module, name);
        // It is what the vertex stage reads.
        let vs = vertex_stage(&module);
        assert!(
            vs.function.arguments.iter().any(|a| a.ty == ty),
            "{pipeline}: vs_main does not take `{name}`"
        );
        let (members, _) = members(&module, ty);
        let mut offset = 0;
        let mut wgsl = Vec::new();
        for m in members {
            let member = m.name.clone().unwrap_or_default();
            let format = vertex_format(&module, m.ty)
                .unwrap_or_else(|| panic!("{pipeline}: {name}.{member}: no vertex format"));
            let Some(Binding::Location { location, .. }) = m.binding else {
                panic!("{pipeline}: {name}.{member} has no @location");
            };
            let attribute = attributes
                .iter()
                .find(|a| a.shader_location == location)
                .unwrap_or_else(|| {
                    panic!("{pipeline}: no Rust attribute for @location({location})")
                });
            assert_eq!(
                (attribute.format, attribute.offset as usize),
                (format, offset),
                "{pipeline}: {name}.{member} @location({location}): Rust attribute (format, \
                 offset) vs WGSL"
            );
            let bytes = size(&module, m.ty);
            assert_eq!(bytes as u64, format.size(), "{pipeline}: {name}.{member}");
            wgsl.push((member, offset, bytes, wgsl_type(&module, m.ty)));
            offset += bytes;
        }
        assert_eq!(
            wgsl, rust,
            "{pipeline}: (member, packed offset, size, type) of WGSL `{name}` vs \
             src/render/gpu_types.rs"
        );
        assert_eq!(
            attributes.len(),
            members.len(),
            "{pipeline}: {name} attribute count"
        );
        assert_eq!(offset, rust_size, "{pipeline}: {name} size");
        assert_eq!(
            layout.array_stride as usize, rust_size,
            "{pipeline}: {name} stride"
        );
        assert_eq!(layout.attributes, attributes, "{pipeline}: {name} layout");
    }

    #[test]
    fn mesh_vertex_mirrors_the_wgsl_vertex_input() {
        for pipeline in ["mesh", "translucent"] {
            check_vertex(
                pipeline,
                "MeshVertex",
                fields!(MeshVertex: position, normal, colour, lit),
                &MeshVertex::ATTRIBUTES,
                MeshVertex::layout(),
                size_of::<MeshVertex>(),
            );
        }
    }

    #[test]
    fn line_vertex_mirrors_the_wgsl_vertex_input() {
        check_vertex(
            "line",
            "LineVertex",
            fields!(LineVertex: position, colour),
            &LineVertex::ATTRIBUTES,
            LineVertex::layout(),
            size_of::<LineVertex>(),
        );
    }

    #[test]
    fn every_pipeline_has_its_mirrored_vertex_struct() {
        // A new pipeline must say which Rust struct its vertices mirror (above).
        let names: Vec<&str> = PIPELINES.iter().map(|(n, _, _)| *n).collect();
        assert_eq!(names, ["mesh", "translucent", "line", "background"]);
        // The background has no vertex buffer: its vertex stage reads only the vertex index.
        let module = parse("background");
        let vs = vertex_stage(&module);
        assert!(
            vs.function
                .arguments
                .iter()
                .all(|a| matches!(a.binding, Some(naga::Binding::BuiltIn(_)))),
            "the background's vertex stage takes built-ins only"
        );
    }
}
