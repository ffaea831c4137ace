// Lit opaque meshes: bones, muscles, arrows, joint centres. World-space positions, normals
// and sRGB colours are baked per vertex on the CPU (src/render/mod.rs, `MeshVertex`).

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // sRGB colour, straight alpha; a < 0 marks unlit vertices (|a| is the alpha).
    @location(2) colour: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.colour = v.colour;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let base = srgb_to_linear(in.colour.rgb);
    var rgb = base;
    if (in.colour.a >= 0.0) {
        var n = normalize(in.normal);
        let view = normalize(globals.eye.xyz - in.world);
        // Two-sided: thin plates are lit from whichever side is seen.
        if (dot(n, view) < 0.0) {
            n = -n;
        }
        let l = normalize(globals.light.xyz);
        let key = max(dot(n, l), 0.0);
        let fill = max(dot(n, normalize(vec3<f32>(-l.x, -l.y, 0.3))), 0.0);
        let h = normalize(l + view);
        let spec = pow(max(dot(n, h), 0.0), 48.0) * 0.10;
        // Ambient + key + fill: a surface facing the key light shows about its own colour.
        rgb = min(base * (0.40 + 0.60 * key + 0.15 * fill) + vec3<f32>(spec), vec3<f32>(1.0));
    }
    return vec4<f32>(to_target(rgb), 1.0);
}
