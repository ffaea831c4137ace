//! The data the renderer hands the GPU, as `#[repr(C)]` [`bytemuck::Pod`] structs, each the
//! mirror of a WGSL struct in `shaders/` (and named there). tests/shaders.rs checks every
//! member's offset and each struct's size against naga's reading of the WGSL, so that a change
//! on one side alone fails.
//!
//! In: the camera and light ([`Globals::new`]), a scene item's world-space vertices. Out: bytes
//! for the uniform and vertex buffers ([`bytemuck::cast_slice`]) and the vertex buffer layouts
//! the pipelines are built with.
//!
//! Layout rules: [`Globals`] is a uniform buffer, so it follows WGSL's host-shareable layout
//! (a `vec3<f32>` is aligned to 16 bytes; the padding is written out as fields). Vertices are
//! read through a `wgpu::VertexBufferLayout`, whose attributes are tightly packed at the
//! offsets given here: no padding.

use std::mem::{offset_of, size_of};

/// The `Globals` uniform (shaders/prelude.wgsl `struct Globals`, group 0 binding 0), 144
/// bytes: the camera, the three lights (key, fill, rim: directions towards them, lab frame)
/// and the depth cue (a fade towards the background with the distance from the eye).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Globals {
    /// clip_from_world, column-major (WGSL `mat4x4<f32>`) [1/m].
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position, lab frame \[m\].
    pub eye: [f32; 3],
    /// Distance from the eye where the depth cue starts \[m\].
    pub fog_start: f32,
    /// Unit direction towards the key light, lab frame \[1\].
    pub light: [f32; 3],
    /// 1 when the shader encodes sRGB itself (the target is a linear-unorm format, as egui's),
    /// 0 when the target's format encodes it.
    pub encode_srgb: f32,
    /// Unit direction towards the fill light, lab frame \[1\].
    pub fill: [f32; 3],
    /// Distance from the eye where the depth cue reaches `fog_strength` \[m\].
    pub fog_end: f32,
    /// Unit direction towards the rim light (behind the subject), lab frame \[1\].
    pub rim: [f32; 3],
    /// Largest fraction of the background colour mixed in \[1\].
    pub fog_strength: f32,
    /// Background colour the depth cue fades to, linear RGB (alpha unused).
    pub fog_colour: [f32; 4],
}

/// The lights and depth cue of a view (directions towards the lights, unit, lab frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lighting {
    /// Key light.
    pub key: glam::Vec3,
    /// Fill light (opposite side, weaker).
    pub fill: glam::Vec3,
    /// Rim light (from behind, outlines the silhouette).
    pub rim: glam::Vec3,
    /// Depth cue from `fog.0` to `fog.1` metres from the eye, at most `fog.2` of the
    /// background.
    pub fog: (f32, f32, f32),
    /// Background, linear RGB.
    pub background: [f32; 3],
}

impl Lighting {
    /// A three-point rig fixed to the camera, so that every view is lit alike: the key from
    /// above the camera's left shoulder, the fill low from the right, the rim from behind and
    /// above; the depth cue spans `depth` = (nearest, farthest) scene distance from the eye
    /// \[m\].
    pub fn camera_rig(
        eye: glam::Vec3,
        target: glam::Vec3,
        depth: (f32, f32),
        background: [f32; 3],
    ) -> Self {
        let fwd = (target - eye).normalize_or(glam::Vec3::NEG_Y);
        let right = fwd.cross(glam::Vec3::Z).normalize_or(glam::Vec3::X);
        let up = right.cross(fwd);
        let towards = |r: f32, u: f32, back: f32| {
            (right * r + up * u - fwd * back).normalize_or(glam::Vec3::Z)
        };
        Self {
            key: towards(-0.55, 0.75, 0.65),
            fill: towards(0.8, -0.15, 0.55),
            rim: towards(0.25, 0.55, -0.8),
            fog: (depth.0, depth.1.max(depth.0 + 1e-3), 0.38),
            background,
        }
    }
}

impl Globals {
    /// The uniform for a camera `clip_from_world`, an eye at `eye` \[m\], the `lighting` and a
    /// target that encodes sRGB (`target_is_srgb`) or not.
    pub fn new(
        clip_from_world: glam::Mat4,
        eye: glam::Vec3,
        lighting: &Lighting,
        target_is_srgb: bool,
    ) -> Self {
        let b = lighting.background;
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye: eye.to_array(),
            fog_start: lighting.fog.0,
            light: lighting.key.to_array(),
            encode_srgb: if target_is_srgb { 0.0 } else { 1.0 },
            fill: lighting.fill.to_array(),
            fog_end: lighting.fog.1,
            rim: lighting.rim.to_array(),
            fog_strength: lighting.fog.2,
            fog_colour: [b[0], b[1], b[2], 1.0],
        }
    }
}

/// One vertex of a triangle (shaders/mesh_vertex.wgsl `struct MeshVertex`): world-space
/// position and normal, colour and whether it is lit. 44 bytes, tightly packed.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    /// Position, lab frame \[m\] (`@location(0)`).
    pub position: [f32; 3],
    /// Unit normal, lab frame (`@location(1)`).
    pub normal: [f32; 3],
    /// sRGB colour, straight alpha (`@location(2)`).
    pub colour: [f32; 4],
    /// 1 = shaded by the lights, 0 = flat colour (`@location(3)`).
    pub lit: f32,
}

impl MeshVertex {
    /// The vertex attributes, at this struct's field offsets.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 4] = [
        attribute(0, wgpu::VertexFormat::Float32x3, offset_of!(Self, position)),
        attribute(1, wgpu::VertexFormat::Float32x3, offset_of!(Self, normal)),
        attribute(2, wgpu::VertexFormat::Float32x4, offset_of!(Self, colour)),
        attribute(3, wgpu::VertexFormat::Float32, offset_of!(Self, lit)),
    ];

    /// The vertex buffer layout of the triangle pipelines.
    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        layout::<Self>(&Self::ATTRIBUTES)
    }
}

/// One end of a line segment (shaders/line.wgsl `struct LineVertex`): world-space position and
/// colour. 28 bytes, tightly packed.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    /// Position, lab frame \[m\] (`@location(0)`).
    pub position: [f32; 3],
    /// sRGB colour, straight alpha (`@location(1)`).
    pub colour: [f32; 4],
}

impl LineVertex {
    /// The vertex attributes, at this struct's field offsets.
    pub const ATTRIBUTES: [wgpu::VertexAttribute; 2] = [
        attribute(0, wgpu::VertexFormat::Float32x3, offset_of!(Self, position)),
        attribute(1, wgpu::VertexFormat::Float32x4, offset_of!(Self, colour)),
    ];

    /// The vertex buffer layout of the line pipeline.
    pub fn layout() -> wgpu::VertexBufferLayout<'static> {
        layout::<Self>(&Self::ATTRIBUTES)
    }
}

const fn attribute(
    shader_location: u32,
    format: wgpu::VertexFormat,
    offset: usize,
) -> wgpu::VertexAttribute {
    wgpu::VertexAttribute {
        format,
        offset: offset as u64,
        shader_location,
    }
}

fn layout<T>(attributes: &'static [wgpu::VertexAttribute]) -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: size_of::<T>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes,
    }
}
