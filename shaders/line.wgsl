// Unlit one-pixel lines: the floor grid. World-space positions and sRGB colours.

// Mirrors `LineVertex` in src/render/gpu_types.rs (attributes tightly packed, 28 bytes;
// tests/shaders.rs checks the offsets).
struct LineVertex {
    @location(0) position: vec3<f32>,
    @location(1) colour: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
};

@vertex
fn vs_main(v: LineVertex) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.colour = v.colour;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return vec4<f32>(to_target(srgb_to_linear(in.colour.rgb)), in.colour.a);
}
