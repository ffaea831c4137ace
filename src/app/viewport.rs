//! The 3D viewport: the shared [`Renderer`] draws the scene into a texture of the viewport's
//! size (with its own depth buffer), which egui shows as an image through egui-wgpu. The same
//! draw path as the offscreen screenshots, so what the app shows is what the tests check.
//! The app draws with 4× multisampling ([`SAMPLES`]) into a multisampled texture resolved into
//! the one egui shows.

use crate::render::{Renderer, DEPTH_FORMAT};

/// The viewport texture's format: plain unorm holding sRGB-encoded bytes (the shaders encode),
/// which is what egui expects of the textures it shows.
const VIEWPORT_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
use crate::scene::Scene;

/// Samples per pixel of the app's view (4: MSAA, which every wgpu backend supports for
/// `Rgba8Unorm`).
pub const SAMPLES: u32 = 4;

/// GPU state of the viewport.
pub struct Viewport {
    renderer: Renderer,
    /// (resolved texture, its view, the multisampled view, the depth view, size).
    colour: Option<(
        wgpu::Texture,
        wgpu::TextureView,
        wgpu::TextureView,
        wgpu::TextureView,
        [u32; 2],
    )>,
    texture_id: Option<egui::TextureId>,
    /// The scene last drawn into the texture (at its size): a frame that would draw the same
    /// picture is not drawn again (hovering a plot or typing repaints the app, not the view).
    drawn: Option<Scene>,
    /// How many times the scene was drawn (for tests and benchmarks).
    pub draws: u64,
}

impl Viewport {
    /// A viewport drawing with the app's device.
    pub fn new(device: &wgpu::Device) -> Self {
        Self {
            renderer: Renderer::new(device, VIEWPORT_FORMAT, SAMPLES),
            colour: None,
            texture_id: None,
            drawn: None,
            draws: 0,
        }
    }

    /// Draw `scene` at `size` \[px\] and return the egui texture that shows it.
    pub fn draw(
        &mut self,
        rs: &egui_wgpu::RenderState,
        scene: &Scene,
        size: [u32; 2],
    ) -> Option<egui::TextureId> {
        let size = [size[0].clamp(16, 4096), size[1].clamp(16, 4096)];
        let device = &rs.device;
        if self.colour.as_ref().is_none_or(|c| c.4 != size) {
            let extent = wgpu::Extent3d {
                width: size[0],
                height: size[1],
                depth_or_array_layers: 1,
            };
            let tex = device.create_texture(&wgpu::TextureDescriptor {
                label: Some("viewport colour"),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: VIEWPORT_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                    | wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            });
            let view = tex.create_view(&Default::default());
            let msaa = device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("viewport colour (multisampled)"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: SAMPLES,
                    dimension: wgpu::TextureDimension::D2,
                    format: VIEWPORT_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default());
            let depth = device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("viewport depth"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: SAMPLES,
                    dimension: wgpu::TextureDimension::D2,
                    format: DEPTH_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default());
            let mut r = rs.renderer.write();
            match self.texture_id {
                Some(id) => {
                    r.update_egui_texture_from_wgpu_texture(
                        device,
                        &view,
                        wgpu::FilterMode::Linear,
                        id,
                    );
                }
                None => {
                    self.texture_id =
                        Some(r.register_native_texture(device, &view, wgpu::FilterMode::Linear));
                }
            }
            self.colour = Some((tex, view, msaa, depth, size));
            self.drawn = None;
        }
        if self.drawn.as_ref().is_some_and(|d| d.same_picture(scene)) {
            return self.texture_id;
        }
        let (_, view, msaa, depth, _) = self.colour.as_ref()?;
        self.renderer
            .prepare(device, &rs.queue, scene, size[0] as f32 / size[1] as f32);
        self.renderer
            .render(device, &rs.queue, msaa, Some(view), depth);
        self.draws += 1;
        self.drawn = Some(scene.clone());
        self.texture_id
    }
}
