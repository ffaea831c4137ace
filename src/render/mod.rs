//! The wgpu renderer: draws a [`Scene`] into any `TextureView` — the app's viewport, or an
//! offscreen texture read back as an [`RgbaImage`] for screenshots, image sequences and golden
//! tests. It knows nothing of muscles or bones, only of the scene's items.
//!
//! - [`GpuContext`]: instance, adapter, device and queue (headless).
//! - [`Renderer`]: long-lived pipelines (lit meshes, translucent surfaces, lines, and meshes
//!   drawn through everything), rebuilt never; per-frame vertex buffers, grown as needed.
//!   [`Renderer::prepare`] uploads a scene, [`Renderer::paint`] records its draws into a render
//!   pass the caller owns (as egui's paint callbacks need), [`Renderer::render`] does both into
//!   a caller-supplied view with its own pass.
//! - [`Offscreen`]: render + readback (rows padded to 256 bytes) to an image.
//!
//! Everything stays within WebGL2 limits: vertex and uniform buffers only, no storage buffers,
//! no compute.

use crate::scene::image::RgbaImage;
use crate::scene::{overlay, Scene, Shape};

/// Errors of the GPU layer.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter at all.
    #[error(
        "no GPU adapter was found ({details}). ShoulderLab needs Vulkan, Metal, DX12 or OpenGL. \
         On a machine without a GPU install Mesa's software Vulkan driver, which gives a CPU \
         adapter (llvmpipe): `sudo apt-get install mesa-vulkan-drivers` on Debian or Ubuntu"
    )]
    NoAdapter {
        /// What wgpu said.
        details: String,
    },
    /// The device could not be created.
    #[error("the GPU adapter {adapter} refused to create a device: {message}")]
    Device {
        /// Adapter name.
        adapter: String,
        /// What wgpu said.
        message: String,
    },
    /// An image size the GPU cannot hold.
    #[error("image size {width}×{height} is not possible: {message}")]
    Size {
        /// Width [px].
        width: u32,
        /// Height [px].
        height: u32,
        /// Why.
        message: String,
    },
    /// Reading the image back failed.
    #[error("reading the rendered image back from the GPU failed: {0}")]
    Readback(String),
}

/// A headless GPU: instance, adapter, device, queue.
pub struct GpuContext {
    /// The adapter used.
    pub adapter: wgpu::Adapter,
    /// Device.
    pub device: wgpu::Device,
    /// Queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// The first adapter wgpu offers (a real GPU if there is one, else a software one such as
    /// llvmpipe), with WebGL2-level limits so that what works here works in the browser.
    pub fn headless() -> Result<Self, RenderError> {
        pollster::block_on(Self::headless_async())
    }

    async fn headless_async() -> Result<Self, RenderError> {
        // Vulkan/Metal/DX12 first; OpenGL only when none of those has an adapter (probing GL
        // without a display prints warnings and rarely helps). WGPU_BACKEND overrides both.
        let from_env = wgpu::Backends::from_env();
        let mut failures = Vec::new();
        let mut found = None;
        for backends in match from_env {
            Some(b) => vec![b],
            None => vec![wgpu::Backends::PRIMARY, wgpu::Backends::GL],
        } {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            match instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    ..Default::default()
                })
                .await
            {
                Ok(a) => {
                    found = Some(a);
                    break;
                }
                Err(e) => failures.push(format!("{backends:?}: {e}")),
            }
        }
        let adapter = found.ok_or_else(|| RenderError::NoAdapter {
            details: failures.join("; "),
        })?;
        let info = adapter.get_info();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("shoulderlab"),
                required_limits: wgpu::Limits::downlevel_webgl2_defaults()
                    .using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await
            .map_err(|e| RenderError::Device {
                adapter: info.name.clone(),
                message: e.to_string(),
            })?;
        Ok(Self {
            adapter,
            device,
            queue,
        })
    }

    /// "name (backend, device type)" of the adapter.
    pub fn describe(&self) -> String {
        let i = self.adapter.get_info();
        format!("{} ({:?}, {:?})", i.name, i.backend, i.device_type)
    }
}

/// Floats in the `Globals` uniform (shaders/prelude.wgsl): clip_from_world (16), eye (4),
/// light (4).
pub const GLOBALS_FLOATS: usize = 24;
/// Floats per `MeshVertex` (mesh.wgsl, translucent.wgsl): position 3, normal 3, colour 4.
const MESH_FLOATS: usize = 10;
/// Floats per `LineVertex` (line.wgsl): position 3, colour 4.
const LINE_FLOATS: usize = 7;
/// Depth buffer format (available on WebGL2).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
/// The offscreen colour format (sRGB-encoding, so shaders output linear colour).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

/// A vertex buffer that grows when a frame needs more.
struct GrowBuffer {
    label: &'static str,
    buffer: Option<wgpu::Buffer>,
    vertices: u32,
}

impl GrowBuffer {
    fn new(label: &'static str) -> Self {
        Self {
            label,
            buffer: None,
            vertices: 0,
        }
    }

    fn upload(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[f32], per: usize) {
        self.vertices = (data.len() / per) as u32;
        if data.is_empty() {
            return;
        }
        let bytes: &[u8] = bytemuck::cast_slice(data);
        let size = bytes.len() as u64;
        if self.buffer.as_ref().is_none_or(|b| b.size() < size) {
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(self.label),
                size: size.next_power_of_two().max(1024),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }));
        }
        if let Some(b) = &self.buffer {
            queue.write_buffer(b, 0, bytes);
        }
    }

    fn draw(&self, pass: &mut wgpu::RenderPass<'_>, pipeline: &wgpu::RenderPipeline) {
        if let (Some(b), true) = (&self.buffer, self.vertices > 0) {
            pass.set_pipeline(pipeline);
            pass.set_vertex_buffer(0, b.slice(..));
            pass.draw(0..self.vertices, 0..1);
        }
    }
}

/// The pipelines and per-frame buffers.
pub struct Renderer {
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
    /// Colour format drawn into.
    pub format: wgpu::TextureFormat,
    /// MSAA sample count (1 = off).
    pub sample_count: u32,
    clear: [f32; 4],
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
    attributes: &'a [wgpu::VertexAttribute],
    stride: u64,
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
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: (GLOBALS_FLOATS * 4) as u64,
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
        let mesh_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let line_attrs = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4];
        let make = |s: PipelineSpec| {
            let module = shader(device, s.shader);
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(s.name),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: s.stride,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: s.attributes,
                    })],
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
        let mesh_stride = (MESH_FLOATS * 4) as u64;
        let opaque = make(PipelineSpec {
            name: "opaque meshes",
            shader: "mesh",
            attributes: &mesh_attrs,
            stride: mesh_stride,
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: false,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Less,
            cull: None,
        });
        let translucent = make(PipelineSpec {
            name: "translucent surfaces",
            shader: "translucent",
            attributes: &mesh_attrs,
            stride: mesh_stride,
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: true,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Less,
            cull: None,
        });
        let lines = make(PipelineSpec {
            name: "lines",
            shader: "line",
            attributes: &line_attrs,
            stride: (LINE_FLOATS * 4) as u64,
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
            attributes: &mesh_attrs,
            stride: mesh_stride,
            topology: wgpu::PrimitiveTopology::TriangleList,
            blend: false,
            depth_write: false,
            depth_compare: wgpu::CompareFunction::Always,
            cull: Some(wgpu::Face::Back),
        });
        Self {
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
        let light = (glam::Vec3::new(0.35, 0.8, 0.9)
            + (eye - glam::Vec3::from(cam.target)).normalize_or_zero() * 0.6)
            .normalize_or(glam::Vec3::Z);
        let mut g = [0f32; GLOBALS_FLOATS];
        g[..16].copy_from_slice(&cam.clip_from_world(aspect).to_cols_array());
        g[16..19].copy_from_slice(&eye.to_array());
        g[20..23].copy_from_slice(&light.to_array());
        g[23] = if self.format.is_srgb() { 0.0 } else { 1.0 };
        queue.write_buffer(&self.globals, 0, bytemuck::cast_slice(&g));

        let mut opaque = Vec::new();
        let mut through = Vec::new();
        let mut lines = Vec::new();
        let mut translucent: Vec<(f32, Vec<f32>)> = Vec::new();
        for item in &scene.items {
            let c = item.colour;
            let colour = [c[0], c[1], c[2], if item.flags.lit { c[3] } else { -c[3] }];
            match &item.shape {
                Shape::Mesh(mesh) => {
                    let m = item.world_from_local;
                    let n = glam::Mat3::from_mat4(m);
                    let mut out = Vec::with_capacity(mesh.indices.len() * MESH_FLOATS);
                    let mut centre = glam::Vec3::ZERO;
                    for &i in &mesh.indices {
                        let i = i as usize;
                        let (Some(p), Some(nn)) = (mesh.positions.get(i), mesh.normals.get(i))
                        else {
                            continue;
                        };
                        let p = m.transform_point3(glam::Vec3::from(*p));
                        let nn = (n * glam::Vec3::from(*nn)).normalize_or_zero();
                        centre += p;
                        out.extend_from_slice(&p.to_array());
                        out.extend_from_slice(&nn.to_array());
                        out.extend_from_slice(&colour);
                    }
                    if item.flags.translucent {
                        let k = (out.len() / MESH_FLOATS).max(1) as f32;
                        translucent.push(((centre / k).distance(eye), out));
                    } else if item.flags.overlay {
                        through.extend(out);
                    } else {
                        opaque.extend(out);
                    }
                }
                Shape::Lines(points) => {
                    for p in points.chunks_exact(2).flatten() {
                        let p = item.world_from_local.transform_point3(glam::Vec3::from(*p));
                        lines.extend_from_slice(&p.to_array());
                        lines.extend_from_slice(&c);
                    }
                }
            }
        }
        // Back to front; ties keep scene order, so the result is deterministic.
        translucent.sort_by(|a, b| b.0.total_cmp(&a.0));
        let translucent: Vec<f32> = translucent.into_iter().flat_map(|(_, v)| v).collect();
        self.opaque_vb.upload(device, queue, &opaque, MESH_FLOATS);
        self.through_vb.upload(device, queue, &through, MESH_FLOATS);
        self.line_vb.upload(device, queue, &lines, LINE_FLOATS);
        self.translucent_vb
            .upload(device, queue, &translucent, MESH_FLOATS);
        self.clear = scene.background;
    }

    /// Record the prepared scene's draws into `pass` (whose targets match this renderer's
    /// format, sample count and [`DEPTH_FORMAT`]).
    pub fn paint(&self, pass: &mut wgpu::RenderPass<'_>) {
        pass.set_bind_group(0, &self.bind_group, &[]);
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

    fn encode(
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

struct Targets {
    width: u32,
    height: u32,
    colour: wgpu::Texture,
    msaa: Option<wgpu::TextureView>,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
}

/// Offscreen rendering with readback: the path of every screenshot, image sequence and golden
/// test.
pub struct Offscreen {
    /// The GPU.
    pub gpu: GpuContext,
    renderer: Renderer,
    targets: Option<Targets>,
    /// Composite the legend, time, warnings and labels onto the image (on by default).
    pub annotate: bool,
}

impl Offscreen {
    /// A headless GPU and a renderer without MSAA (snapshot paths stay exact).
    pub fn new() -> Result<Self, RenderError> {
        Self::with_msaa(1)
    }

    /// As [`Offscreen::new`], with `samples` MSAA samples (1 or 4).
    pub fn with_msaa(samples: u32) -> Result<Self, RenderError> {
        Ok(Self::with_gpu(GpuContext::headless()?, samples))
    }

    /// Offscreen rendering on an existing device (the app's), with `samples` MSAA samples.
    pub fn with_gpu(gpu: GpuContext, samples: u32) -> Self {
        let renderer = Renderer::new(&gpu.device, OFFSCREEN_FORMAT, samples.max(1));
        Self {
            gpu,
            renderer,
            targets: None,
            annotate: true,
        }
    }

    fn targets(&mut self, width: u32, height: u32) -> Result<&Targets, RenderError> {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > max || height > max {
            return Err(RenderError::Size {
                width,
                height,
                message: format!("each side must be 1–{max} pixels on this adapter"),
            });
        }
        let reuse = self
            .targets
            .as_ref()
            .is_some_and(|t| t.width == width && t.height == height);
        if !reuse {
            let device = &self.gpu.device;
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let samples = self.renderer.sample_count;
            let colour = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("offscreen colour"),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: OFFSCREEN_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
            let msaa = (samples > 1).then(|| {
                device
                    .create_texture(&wgpu::TextureDescriptor {
                        label: Some("offscreen msaa"),
                        size,
                        mip_level_count: 1,
                        sample_count: samples,
                        dimension: wgpu::TextureDimension::D2,
                        format: OFFSCREEN_FORMAT,
                        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                        view_formats: &[],
                    })
                    .create_view(&Default::default())
            });
            let depth = device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("offscreen depth"),
                    size,
                    mip_level_count: 1,
                    sample_count: samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: DEPTH_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default());
            // Rows of a texture-to-buffer copy are padded to 256 bytes.
            let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
            let padded_row = (width * 4).div_ceil(align) * align;
            let readback = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("readback"),
                size: u64::from(padded_row) * u64::from(height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            });
            self.targets = Some(Targets {
                width,
                height,
                colour,
                msaa,
                depth,
                readback,
                padded_row,
            });
        }
        self.targets
            .as_ref()
            .ok_or_else(|| RenderError::Readback("no render targets".into()))
    }

    /// Render `scene` into a `width` × `height` image and read it back.
    pub fn render(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<RgbaImage, RenderError> {
        let pending = self.start_render(scene, width, height)?;
        self.gpu
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        self.finish_render(&pending)?
            .ok_or_else(|| RenderError::Readback("the GPU did not map the image".into()))
    }

    /// Render `scene` and start reading it back without waiting: where nothing may block (the
    /// browser), call [`Offscreen::finish_render`] on later frames until it gives the image.
    pub fn start_render(
        &mut self,
        scene: &Scene,
        width: u32,
        height: u32,
    ) -> Result<PendingImage, RenderError> {
        self.targets(width, height)?;
        let Self {
            gpu,
            renderer,
            targets,
            annotate,
        } = self;
        let t = targets
            .as_ref()
            .ok_or_else(|| RenderError::Readback("no render targets".into()))?;
        renderer.prepare(&gpu.device, &gpu.queue, scene, width as f32 / height as f32);
        let view = t.colour.create_view(&Default::default());
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("offscreen"),
            });
        match &t.msaa {
            Some(ms) => renderer.encode(&mut encoder, ms, Some(&view), &t.depth),
            None => renderer.encode(&mut encoder, &view, None, &t.depth),
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.colour,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(t.padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
        gpu.queue.submit([encoder.finish()]);
        let mapped = std::sync::Arc::new(std::sync::Mutex::new(None));
        let done = mapped.clone();
        t.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                if let Ok(mut d) = done.lock() {
                    *d = Some(r.map_err(|e| e.to_string()));
                }
            });
        Ok(PendingImage {
            mapped,
            width,
            height,
            scene: annotate.then(|| scene.clone()),
        })
    }

    /// The image of a [`Offscreen::start_render`] once the GPU has mapped it (None: not yet).
    pub fn finish_render(
        &mut self,
        pending: &PendingImage,
    ) -> Result<Option<RgbaImage>, RenderError> {
        let state = pending
            .mapped
            .lock()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .clone();
        match state {
            None => return Ok(None),
            Some(Err(e)) => return Err(RenderError::Readback(e)),
            Some(Ok(())) => {}
        }
        let (width, height) = (pending.width, pending.height);
        let t = self
            .targets
            .as_ref()
            .filter(|t| t.width == width && t.height == height)
            .ok_or_else(|| RenderError::Readback("the render targets changed".into()))?;
        let slice = t.readback.slice(..);
        let mut pixels = Vec::with_capacity((width * height * 4) as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for row in data.chunks_exact(t.padded_row as usize) {
                pixels.extend_from_slice(&row[..(width * 4) as usize]);
            }
        }
        t.readback.unmap();
        let mut image = RgbaImage {
            width,
            height,
            pixels,
        };
        if let Some(scene) = &pending.scene {
            overlay::annotate(&mut image, scene);
        }
        Ok(Some(image))
    }
}

/// An offscreen image on its way back from the GPU ([`Offscreen::start_render`]).
pub struct PendingImage {
    /// Set by the GPU's map callback: Ok once mapped, or why mapping failed.
    mapped: std::sync::Arc<std::sync::Mutex<Option<Result<(), String>>>>,
    width: u32,
    height: u32,
    /// The scene, when the image is to be annotated.
    scene: Option<Scene>,
}
