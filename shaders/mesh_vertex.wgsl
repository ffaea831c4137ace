// The vertex stage of the pipelines that draw `MeshVertex` triangles: mesh.wgsl and
// translucent.wgsl. Appended after the prelude for those pipelines only.

// Mirrors `MeshVertex` in src/render/gpu_types.rs (attributes tightly packed, 44 bytes;
// tests/shaders.rs checks the offsets).
struct MeshVertex {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    // sRGB colour, straight alpha.
    @location(2) colour: vec4<f32>,
    // 1: shaded by the lights; 0: flat colour.
    @location(3) lit: f32,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
    // Constant over a triangle, so > 0.5 reads it back exactly.
    @location(3) lit: f32,
};

@vertex
fn vs_main(v: MeshVertex) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.clip_from_world * vec4<f32>(v.position, 1.0);
    out.world = v.position;
    out.normal = v.normal;
    out.colour = v.colour;
    out.lit = v.lit;
    return out;
}

