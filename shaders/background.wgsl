// The background: a neutral vertical gradient about the scene's background colour (lighter at
// the top, slightly darker at the bottom), drawn first as one triangle that covers the target.
// No vertex buffer: the corners come from the vertex index.

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    // 0 at the bottom of the image, 1 at the top.
    @location(0) height: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> VertexOut {
    // (−1, −1), (3, −1), (−1, 3): a triangle whose inside covers the clip square.
    let x = f32(i32(i & 1u) * 4 - 1);
    let y = f32(i32(i >> 1u) * 4 - 1);
    var out: VertexOut;
    out.clip = vec4<f32>(x, y, 1.0, 1.0);
    out.height = 0.5 * (y + 1.0);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let t = clamp(in.height, 0.0, 1.0);
    let c = globals.fog_colour.rgb * mix(0.80, 1.03, t);
    return vec4<f32>(to_target(min(c, vec3<f32>(1.0))), 1.0);
}
