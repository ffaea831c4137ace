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

/// The `Globals` uniform (shaders/prelude.wgsl `struct Globals`, group 0 binding 0), 96 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct Globals {
    /// clip_from_world, column-major (WGSL `mat4x4<f32>`) [1/m].
    pub clip_from_world: [[f32; 4]; 4],
    /// Eye position, lab frame [m].
    pub eye: [f32; 3],
    /// Padding (WGSL `_pad0`): `light` is a `vec3<f32>`, aligned to 16 bytes.
    pub _pad0: f32,
    /// Unit direction towards the key light, lab frame [1].
    pub light: [f32; 3],
    /// 1 when the shader encodes sRGB itself (the target is a linear-unorm format, as egui's),
    /// 0 when the target's format encodes it.
    pub encode_srgb: f32,
}

impl Globals {
    /// The uniform for a camera `clip_from_world`, an eye at `eye` [m], a key light towards
    /// `light` (unit) and a target that encodes sRGB (`target_is_srgb`) or not.
    pub fn new(
        clip_from_world: glam::Mat4,
        eye: glam::Vec3,
        light: glam::Vec3,
        target_is_srgb: bool,
    ) -> Self {
        Self {
            clip_from_world: clip_from_world.to_cols_array_2d(),
            eye: eye.to_array(),
            _pad0: 0.0,
            light: light.to_array(),
            encode_srgb: if target_is_srgb { 0.0 } else { 1.0 },
        }
    }
}

/// One vertex of a triangle (shaders/mesh_vertex.wgsl `struct MeshVertex`): world-space
/// position and normal, colour and whether it is lit. 44 bytes, tightly packed.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeshVertex {
    /// Position, lab frame [m] (`@location(0)`).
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
    /// Position, lab frame [m] (`@location(0)`).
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
