// Lit opaque meshes: bones, muscles, arrows, joint centres. World-space positions, normals
// and sRGB colours are baked per vertex on the CPU (`MeshVertex`, src/render/gpu_types.rs).

// Vertex stage: mesh_vertex.wgsl.

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let base = srgb_to_linear(in.colour.rgb);
    var rgb = base;
    if (in.lit > 0.5) {
        var n = normalize(in.normal);
        let view = normalize(globals.eye - in.world);
        // Two-sided: thin plates are lit from whichever side is seen.
        if (dot(n, view) < 0.0) {
            n = -n;
        }
        // Key, fill and rim with a hemispheric ambient (prelude `shade`): a surface facing
        // the key light shows about its own colour.
        rgb = shade(base, n, view);
    }
    return vec4<f32>(to_target(depth_cue(rgb, in.world)), 1.0);
}
