// Translucent surfaces: wrapping surfaces, the stability cone, the target. Drawn after the
// opaque items, back to front, blended, without writing depth. Edges seen at a grazing angle
// are more opaque, so that a surface's outline reads while its inside stays see-through.
// Vertex layout as mesh.wgsl (`MeshVertex`); every vertex is shaded (`lit` is not read).

// Vertex stage: mesh_vertex.wgsl.

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let base = srgb_to_linear(in.colour.rgb);
    let n = normalize(in.normal);
    let view = normalize(globals.eye - in.world);
    let facing = abs(dot(n, view));
    let l = normalize(globals.light);
    let key = abs(dot(n, l));
    let rgb = depth_cue(min(base * (0.55 + 0.45 * key), vec3<f32>(1.0)), in.world);
    let alpha = clamp(in.colour.a * (1.0 + 1.5 * (1.0 - facing)), 0.0, 0.9);
    return vec4<f32>(to_target(rgb), alpha);
}
