// Shared by every pipeline's shader (prepended by `shoulderlab::shaders::source`).

// Mirrors `Globals` in src/render/gpu_types.rs (96 bytes; tests/shaders.rs checks the
// offsets).
struct Globals {
    clip_from_world: mat4x4<f32>,
    // Eye position [m].
    eye: vec3<f32>,
    _pad0: f32,
    // Unit direction towards the key light.
    light: vec3<f32>,
    // 1 to encode sRGB in the shader (the target is a linear-unorm format, as egui's), 0 when
    // the target's format encodes it.
    encode_srgb: f32,
};

@group(0) @binding(0) var<uniform> globals: Globals;

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + vec3<f32>(0.055)) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - vec3<f32>(0.055);
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

// Linear colour → what the target wants.
fn to_target(rgb: vec3<f32>) -> vec3<f32> {
    if (globals.encode_srgb > 0.5) {
        return linear_to_srgb(rgb);
    }
    return rgb;
}
