//! The [`Renderer`]: long-lived pipelines (a gradient background, lit meshes, translucent
//! surfaces, lines, and meshes drawn through everything), built once, and per-frame vertex buffers, grown as needed.
//!
//! In: a [`Scene`] and the target's aspect ([`Renderer::prepare`]), then a render pass or a
//! view to draw into ([`Renderer::paint`], [`Renderer::render`]). Out: draws recorded into that
//! pass. Vertices are baked in world space on the CPU as [`MeshVertex`] / [`LineVertex`]; the
//! camera and light go in the [`Globals`] uniform.

use super::gpu_types::{Globals, Lighting, LineVertex, MeshVertex};
use super::DEPTH_FORMAT;
use crate::scene::{Mesh, Scene, Shape};
use std::mem::size_of;
use std::sync::Arc;

/// Triangles as shared vertices and an index list (each mesh's vertices transformed once, not
/// once per corner: on a CPU adapter the vertex work is a large part of a frame).
#[derive(Default)]
struct Indexed {
    vertices: Vec<MeshVertex>,
    indices: Vec<u32>,
}

impl Indexed {
    /// Append `other` after these vertices.
    fn append(&mut self, other: Indexed) {
        let base = self.vertices.len() as u32;
        self.vertices.extend(other.vertices);
        self.indices
            .extend(other.indices.into_iter().map(|i| base + i));
    }
}

/// A GPU buffer of `usage` that grows when a frame needs more, and a copy of what it holds, so
/// that a new scene uploads only the blocks that changed (a new result changes the muscles'
/// colours, not the bones: in the browser the upload of the whole scene was several
/// milliseconds of the frame that shows a new result).
struct Grow {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: Option<wgpu::Buffer>,
    /// What the buffer holds (its first bytes).
    held: Vec<u8>,
}

/// Bytes compared (and uploaded) together; a multiple of wgpu's copy alignment.
const UPLOAD_BLOCK: usize = 4096;

impl Grow {
    fn new(label: &'static str, usage: wgpu::BufferUsages) -> Self {
        Self {
            label,
            usage,
            buffer: None,
            held: Vec::new(),
        }
    }

    fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        if bytes.is_empty() {
            return;
        }
        let size = bytes.len() as u64;
        if self.buffer.as_ref().is_none_or(|b| b.size() < size) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: size.next_power_of_two().max(1024),
                usage: self.usage | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
            self.held.clear();
        }
        let Some(b) = &self.buffer else {
            return;
        };
        // The blocks from the first that differs from what the buffer holds to the last.
        let differs = |k: usize| {
            let r = k * UPLOAD_BLOCK..((k + 1) * UPLOAD_BLOCK).min(bytes.len());
            self.held.get(r.clone()) != Some(&bytes[r])
        };
        let blocks = bytes.len().div_ceil(UPLOAD_BLOCK);
        let Some(first) = (0..blocks).find(|&k| differs(k)) else {
            return;
        };
        let last = (first..blocks).rev().find(|&k| differs(k)).unwrap_or(first);
        let start = first * UPLOAD_BLOCK;
        let end = ((last + 1) * UPLOAD_BLOCK).min(bytes.len());
        // Whole 4-byte words, as write_buffer needs (vertices and indices are; a last partial
        // word, which these buffers never have, goes padded).
        let words = end - (end - start) % wgpu::COPY_BUFFER_ALIGNMENT as usize;
        if words > start {
            queue.write_buffer(b, start as u64, &bytes[start..words]);
        }
        if words < end {
            let mut tail = bytes[words..end].to_vec();
            tail.resize(wgpu::COPY_BUFFER_ALIGNMENT as usize, 0);
            queue.write_buffer(b, words as u64, &tail);
        }
        // What lies before `start` is held already.
        self.held.truncate(start);
        self.held.extend_from_slice(&bytes[start..]);
    }
}

/// The vertices (and, for triangles, the indices) of one pipeline's draw, grown as needed.
struct GrowBuffer {
    vertex: Grow,
    index: Grow,
    /// Vertices to draw (unindexed) or indices (indexed).
    count: u32,
    indexed: bool,
}

impl GrowBuffer {
    fn new(label: &'static str) -> Self {
        Self {
            vertex: Grow::new(label, wgpu::BufferUsages::VERTEX),
            index: Grow::new(label, wgpu::BufferUsages::INDEX),
            count: 0,
            indexed: false,
        }
    }

    /// Unindexed vertices (the lines).
    fn upload<T: bytemuck::Pod>(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[T]) {
        self.count = data.len() as u32;
        self.indexed = false;
        self.vertex.write(device, queue, bytemuck::cast_slice(data));
    }

    /// Indexed triangles.
    fn upload_indexed(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &Indexed) {
        self.count = data.indices.len() as u32;
        self.indexed = true;
        self.vertex
            .write(device, queue, bytemuck::cast_slice(&data.vertices));
        self.index
            .write(device, queue, bytemuck::cast_slice(&data.indices));
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &wgpu::RenderPipeline) {
        let Some(v) = self.vertex.buffer.as_ref().filter(|_| self.count > 0) else {
            return;
        };
        pass.set_pipeline(pipeline);
        pass.set_vertex_buffer(0, v.slice(..));
        match (&self.index.buffer, self.indexed) {
            (Some(i), true) => {
                pass.set_index_buffer(i.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..self.count, 0, 0..1);
            }
            (None, true) => {}
            (_, false) => pass.draw(0..self.count, 0..1),
        }
    }
}

/// A mesh item as baked: which mesh (by address, kept alive by [`Baked::mesh`]), where, in
/// which colour, lit or not (the bits of each float).
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct BakeKey {
    mesh: usize,
    world_from_local: [u32; 16],
    colour: [u32; 4],
    lit: u32,
}

impl BakeKey {
    fn of(mesh: &Arc<Mesh>, world_from_local: glam::Mat4, colour: [f32; 4], lit: f32) -> Self {
        Self {
            mesh: Arc::as_ptr(mesh) as usize,
            world_from_local: world_from_local.to_cols_array().map(f32::to_bits),
            colour: colour.map(f32::to_bits),
            lit: lit.to_bits(),
        }
    }
}

/// A mesh's vertices in world space, its triangles (indices from 0) and its centre.
struct Baked {
    /// The mesh (so that its address names it while it is kept).
    _mesh: Arc<Mesh>,
    vertices: Vec<MeshVertex>,
    indices: Vec<u32>,
    centre: glam::Vec3,
}

impl Baked {
    fn new(mesh: &Arc<Mesh>, m: glam::Mat4, colour: [f32; 4], lit: f32) -> Self {
        let n = glam::Mat3::from_mat4(m);
        let count = mesh.positions.len().min(mesh.normals.len());
        let mut centre = glam::Vec3::ZERO;
        let mut vertices = Vec::with_capacity(count);
        for (p, nn) in mesh.positions.iter().zip(&mesh.normals) {
            let p = m.transform_point3(glam::Vec3::from(*p));
            let nn = (n * glam::Vec3::from(*nn)).normalize_or_zero();
            centre += p;
            vertices.push(MeshVertex {
                position: p.to_array(),
                normal: nn.to_array(),
                colour,
                lit,
            });
        }
        // Whole triangles whose corners all exist, as the mesh lists them.
        let mut indices = Vec::with_capacity(mesh.indices.len());
        for t in mesh.indices.chunks_exact(3) {
            if t.iter().all(|&i| (i as usize) < count) {
                indices.extend_from_slice(t);
            }
        }
        Self {
            _mesh: mesh.clone(),
            vertices,
            indices,
            centre: centre / count.max(1) as f32,
        }
    }
}

/// The pipelines and per-frame buffers.
pub struct Renderer {
    background: wgpu::RenderPipeline,
    opaque: wgpu::RenderPipeline,
    translucent: wgpu::RenderPipeline,
    lines: wgpu::RenderPipeline,
    through: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    bind_group: wgpu::BindGroup,
    opaque_vb: GrowBuffer,
    translucent_vb: GrowBuffer,
    line_vb: GrowBuffer,
    through_vb: GrowBuffer,
    /// The meshes of the last scene, baked into world space.
    baked: std::collections::HashMap<BakeKey, Baked>,
    /// Colour format drawn into.
    pub format: wgpu::TextureFormat,
    /// MSAA sample count (1 = off).
    pub sample_count: u32,
    clear: [f32; 4],
}

/// sRGB → linear RGB.
fn srgb_to_linear(c: [f32; 4]) -> [f32; 3] {
    let lin = |c: f32| {
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    [lin(c[0]), lin(c[1]), lin(c[2])]
}

/// (nearest, farthest) distance of the vertices from `eye` [m]; (0, 1) for none.
fn depth_range(vertices: &[MeshVertex], eye: glam::Vec3) -> (f32, f32) {
    let (lo, hi) = vertices
        .iter()
        .fold((f32::INFINITY, 0.0f32), |(lo, hi), v| {
            let d = glam::Vec3::from(v.position).distance(eye);
            (lo.min(d), hi.max(d))
        });
    if lo.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    }
}

fn shader(device: &wgpu::Device, name: &str) -> wgpu::ShaderModule {
    let text = crate::shaders::source(name).unwrap_or_default();
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl(text.into()),
    })
}

struct PipelineSpec<'a> {
    name: &'a str,
    shader: &'a str,
    /// None: no vertex buffer (the background's corners come from the vertex index).
    vertex: Option<wgpu::VertexBufferLayout<'a>>,
    topology: wgpu::PrimitiveTopology,
    blend: bool,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    cull: Option<wgpu::Face>,
}

impl Renderer {
    /// Pipelines drawing into targets of `format` with `sample_count` samples (1, or 4 for
    /// MSAA) and a [`DEPTH_FORMAT`] depth buffer.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: wgpu::BufferSize::new(size_of::<Globals>() as u64),
                },
                count: None,
            }],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &bind_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let make = |s: PipelineSpec| {
            let module = shader(device, s.shader);
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(s.name),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[s.vertex],
                },
                primitive: wgpu::PrimitiveState {
                    topology: s.topology,
                    cull_mode: s.cull,
                    ..Default::default()
                },
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(s.depth_write),
                    depth_compare: Some(s.depth_compare),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: s.blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        let opaque = make(PipelineSpec {
            name: "opaque meshes",
            shader: "mesh",
            vertex: Some(MeshVertex::layout()),
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: false,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Less,
            cull: None,
        });
        let translucent = make(PipelineSpec {
            name: "translucent surfaces",
            shader: "translucent",
            vertex: Some(MeshVertex::layout()),
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: true,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Less,
            cull: None,
        });
        let lines = make(PipelineSpec {
            name: "lines",
            shader: "line",
            vertex: Some(LineVertex::layout()),
            topology: wgpu::PrimitiveTopology::LineList,
            blend: true,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Less,
            cull: None,
        });
        // Meshes seen through everything (joint centres inside bones): front faces only.
        let through = make(PipelineSpec {
            name: "meshes through bone",
            shader: "mesh",
            vertex: Some(MeshVertex::layout()),
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: false,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
            cull: Some(wgpu::Face::Back),
        });
        // A gradient behind everything: drawn first, writing no depth.
        let background = make(PipelineSpec {
            name: "background",
            shader: "background",
            vertex: None,
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: false,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
            cull: None,
        });
        Self {
            background,
            opaque,
            translucent,
            lines,
            through,
            globals,
            bind_group,
            opaque_vb: GrowBuffer::new("opaque vertices"),
            translucent_vb: GrowBuffer::new("translucent vertices"),
            line_vb: GrowBuffer::new("line vertices"),
            through_vb: GrowBuffer::new("through vertices"),
            baked: std::collections::HashMap::new(),
            format,
            sample_count,
            clear: [1.0; 4],
        }
    }

    /// Upload a scene for an image of `aspect` (width / height): the camera, and every item
    /// baked into world-space vertices (translucent items sorted back to front).
    pub fn prepare(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        aspect: f32,
    ) {
        let cam = &scene.camera;
        let eye = cam.eye();

        let mut before = std::mem::take(&mut self.baked);
        let mut baked_now = std::collections::HashMap::new();
        let mut opaque = Indexed::default();
        let mut through = Indexed::default();
        let mut lines: Vec<LineVertex> = Vec::new();
        let mut translucent: Vec<(f32, Indexed)> = Vec::new();
        for item in &scene.items {
            let colour = item.colour;
            let lit = if item.flags.lit { 1.0 } else { 0.0 };
            match &item.shape {
                Shape::Mesh(mesh) => {
                    let mut own = Indexed::default();
                    let out = if item.flags.translucent {
                        &mut own
                    } else if item.flags.overlay {
                        &mut through
                    } else {
                        &mut opaque
                    };
                    // The same mesh where it was in the scene before (the bones, the room, while
                    // a new result recolours the muscles) is copied, not transformed again.
                    let key = BakeKey::of(mesh, item.world_from_local, colour, lit);
                    let baked = before
                        .remove(&key)
                        .unwrap_or_else(|| Baked::new(mesh, item.world_from_local, colour, lit));
                    let base = out.vertices.len() as u32;
                    out.vertices.extend_from_slice(&baked.vertices);
                    out.indices.extend(baked.indices.iter().map(|&i| base + i));
                    if item.flags.translucent {
                        translucent.push((baked.centre.distance(eye), own));
                    }
                    baked_now.insert(key, baked);
                }
                Shape::Lines(points) => {
                    for p in points.chunks_exact(2).flatten() {
                        let p = item.world_from_local.transform_point3(glam::Vec3::from(*p));
                        lines.push(LineVertex {
                            position: p.to_array(),
                            colour,
                        });
                    }
                }
            }
        }
        // The lights follow the camera; the depth cue spans the opaque items' depth.
        let lighting = Lighting::camera_rig(
            eye,
            glam::Vec3::from(cam.target),
            depth_range(&opaque.vertices, eye),
            srgb_to_linear(scene.background),
        );
        let globals = Globals::new(
            cam.clip_from_world(aspect),
            eye,
            &lighting,
            self.format.is_srgb(),
        );
        queue.write_buffer(&self.globals, 0, bytemuck::bytes_of(&globals));
        // Back to front; ties keep scene order, so the result is deterministic.
        translucent.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut sorted = Indexed::default();
        for (_, t) in translucent {
            sorted.append(t);
        }
        self.baked = baked_now;
        self.opaque_vb.upload_indexed(device, queue, &opaque);
        self.through_vb.upload_indexed(device, queue, &through);
        self.line_vb.upload(device, queue, &lines);
        self.translucent_vb.upload_indexed(device, queue, &sorted);
        self.clear = scene.background;
    }

    /// Record the prepared scene's draws into `pass` (whose targets match this renderer's
    /// format, sample count and [`DEPTH_FORMAT`]).
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.bind_group, &[]);
        pass.set_pipeline(&self.background);
        pass.draw(0..3, 0..1);
        self.opaque_vb.draw(pass, &self.opaque);
        self.line_vb.draw(pass, &self.lines);
        self.translucent_vb.draw(pass, &self.translucent);
        self.through_vb.draw(pass, &self.through);
    }

    /// Clear `target` (and `depth`) to the scene's background and draw the prepared scene. With
    /// MSAA, `target` is the multisampled view and `resolve` the view it resolves into.
    pub fn render(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        target: &wgpu::TextureView,
        resolve: Option<&wgpu::TextureView>,
        depth: &wgpu::TextureView,
    ) {
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("scene"),
        });
        self.encode(&mut encoder, target, resolve, depth);
        queue.submit([encoder.finish()]);
    }

    /// Record a pass that clears and draws the prepared scene (as [`Renderer::render`]) into
    /// `encoder`.
    pub(super) fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        target: &wgpu::TextureView,
        resolve: Option<&wgpu::TextureView>,
        depth: &wgpu::TextureView,
    ) {
        // The background is sRGB; the clear colour is in the target's encoding.
        let lin = |c: f32| {
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        let b = self.clear;
        let clear = if self.format.is_srgb() {
            wgpu::Color {
                r: f64::from(lin(b[0])),
                g: f64::from(lin(b[1])),
                b: f64::from(lin(b[2])),
                a: f64::from(b[3]),
            }
        } else {
            wgpu::Color {
                r: f64::from(b[0]),
                g: f64::from(b[1]),
                b: f64::from(b[2]),
                a: f64::from(b[3]),
            }
        };
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target,
                depth_slice: None,
                resolve_target: resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(clear),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        self.paint(&mut pass);
    }
}
