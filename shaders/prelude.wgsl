// Shared by every pipeline's shader (prepended by `shoulderlab::shaders::source`).
// `Globals` mirrors `GLOBALS_FLOATS` in src/render/mod.rs: 24 f32.

struct Globals {
    clip_from_world: mat4x4<f32>,
    // xyz: eye position [m]; w unused.
    eye: vec4<f32>,
    // xyz: unit direction towards the key light; w: 1 to encode sRGB in the shader (the
    // target is a linear-unorm format, as egui's), 0 when the target's format encodes it.
    light: vec4<f32>,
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
    if (globals.light.w > 0.5) {
        return linear_to_srgb(rgb);
    }
    return rgb;
}
