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
        let l = normalize(globals.light);
        let key = max(dot(n, l), 0.0);
        let fill = max(dot(n, normalize(vec3<f32>(-l.x, -l.y, 0.3))), 0.0);
        let h = normalize(l + view);
        let spec = pow(max(dot(n, h), 0.0), 48.0) * 0.10;
        // Ambient + key + fill: a surface facing the key light shows about its own colour.
        rgb = min(base * (0.40 + 0.60 * key + 0.15 * fill) + vec3<f32>(spec), vec3<f32>(1.0));
    }
    return vec4<f32>(to_target(rgb), 1.0);
}
