//! Offscreen rendering with readback: the path of every screenshot, image sequence and golden
//! test.
//!
//! In: a [`Scene`] and an image size. Out: an [`RgbaImage`] (rows read back padded to 256
//! bytes and unpadded), annotated with the legend, time, warnings and labels unless
//! [`Offscreen::annotate`] is off; [`Offscreen::start_render`] / [`Offscreen::finish_render`]
//! split the wait for the browser, where nothing may block.

use std::sync::{Arc, Mutex};

use super::context::GpuContext;
use super::pipelines::Renderer;
use super::{ReadbackError, RenderError, DEPTH_FORMAT, OFFSCREEN_FORMAT};
use crate::scene::image::RgbaImage;
use crate::scene::{overlay, Scene};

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
    /// The annotations' font (the app's).
    text: super::text::EguiText,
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
            text: super::text::EguiText::new(),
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
            .ok_or(RenderError::Readback(ReadbackError::NoTargets))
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
            .map_err(ReadbackError::from)?;
        self.finish_render(&pending)?
            .ok_or(RenderError::Readback(ReadbackError::NotMapped))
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
            ..
        } = self;
        let t = targets
            .as_ref()
            .ok_or(RenderError::Readback(ReadbackError::NoTargets))?;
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
        let mapped = Arc::new(Mutex::new(None));
        let done = mapped.clone();
        t.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                if let Ok(mut d) = done.lock() {
                    *d = Some(r);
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
            .map_err(|_| ReadbackError::Poisoned)?
            .clone();
        match state {
            None => return Ok(None),
            Some(Err(e)) => return Err(ReadbackError::Map(e).into()),
            Some(Ok(())) => {}
        }
        let (width, height) = (pending.width, pending.height);
        let t = self
            .targets
            .as_ref()
            .filter(|t| t.width == width && t.height == height)
            .ok_or(RenderError::Readback(ReadbackError::TargetsChanged))?;
        let slice = t.readback.slice(..);
        let mut pixels = Vec::with_capacity((width * height * 4) as usize);
        {
            let data = slice.get_mapped_range().map_err(ReadbackError::from)?;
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
            overlay::annotate(&mut image, scene, &mut self.text);
        }
        Ok(Some(image))
    }
}

/// An offscreen image on its way back from the GPU ([`Offscreen::start_render`]).
pub struct PendingImage {
    /// Set by the GPU's map callback: Ok once mapped, or why mapping failed.
    mapped: Arc<Mutex<Option<Result<(), wgpu::BufferAsyncError>>>>,
    width: u32,
    height: u32,
    /// The scene, when the image is to be annotated.
    scene: Option<Scene>,
}
