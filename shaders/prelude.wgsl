// Shared by every pipeline's shader (prepended by `shoulderlab::shaders::source`).

// Mirrors `Globals` in src/render/gpu_types.rs (144 bytes; tests/shaders.rs checks the
// offsets).
struct Globals {
    clip_from_world: mat4x4<f32>,
    // Eye position [m].
    eye: vec3<f32>,
    // Distance from the eye where the depth cue starts [m].
    fog_start: f32,
    // Unit direction towards the key light.
    light: vec3<f32>,
    // 1 to encode sRGB in the shader (the target is a linear-unorm format, as egui's), 0 when
    // the target's format encodes it.
    encode_srgb: f32,
    // Unit direction towards the fill light.
    fill: vec3<f32>,
    // Distance where the depth cue reaches fog_strength [m].
    fog_end: f32,
    // Unit direction towards the rim light (behind the subject).
    rim: vec3<f32>,
    // Largest fraction of the background mixed in.
    fog_strength: f32,
    // Background, linear RGB (alpha unused).
    fog_colour: vec4<f32>,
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

// Three-point lighting with a hemispheric ambient (sky above, warm ground below, lab +z up),
// for a unit normal `n` facing the viewer and the unit direction `view` towards the eye.
fn shade(base: vec3<f32>, n: vec3<f32>, view: vec3<f32>) -> vec3<f32> {
    let sky = vec3<f32>(0.42, 0.44, 0.48);
    let ground = vec3<f32>(0.20, 0.18, 0.16);
    let hemi = mix(ground, sky, 0.5 + 0.5 * n.z);
    let key = max(dot(n, normalize(globals.light)), 0.0);
    let fill = max(dot(n, normalize(globals.fill)), 0.0);
    // Rim: the silhouette, where the surface turns away from the eye, lit from behind.
    let edge = pow(1.0 - clamp(dot(n, view), 0.0, 1.0), 3.0);
    let rim = edge * (0.35 + 0.65 * max(dot(n, normalize(globals.rim)), 0.0));
    let h = normalize(normalize(globals.light) + view);
    let spec = pow(max(dot(n, h), 0.0), 40.0) * 0.12;
    let lit = base * (hemi + 0.72 * key + 0.22 * fill) + vec3<f32>(0.30 * rim + spec);
    return min(lit, vec3<f32>(1.0));
}

// Depth cue: fade towards the background with the distance from the eye, so that the far
// muscle layers recede.
fn depth_cue(rgb: vec3<f32>, world: vec3<f32>) -> vec3<f32> {
    let d = distance(globals.eye, world);
    let f = smoothstep(globals.fog_start, globals.fog_end, d) * globals.fog_strength;
    return mix(rgb, globals.fog_colour.rgb, f);
}

// Linear colour → what the target wants.
fn to_target(rgb: vec3<f32>) -> vec3<f32> {
    if (globals.encode_srgb > 0.5) {
        return linear_to_srgb(rgb);
    }
    return rgb;
}
