//! The wgpu renderer: draws a [`Scene`](crate::scene::Scene) into any `TextureView` — the app's
//! viewport, or an offscreen texture read back as an
//! [`RgbaImage`](crate::scene::image::RgbaImage) for screenshots, image sequences and golden
//! tests. It knows nothing of muscles or bones, only of the scene's items.
//!
//! In: a scene. Out: pixels in a caller's view, or an image.
//!
//! - [`GpuContext`] (context.rs): instance, adapter, device and queue (headless).
//! - [`Renderer`] (pipelines.rs): long-lived pipelines (lit meshes, translucent surfaces,
//!   lines, and meshes drawn through everything), rebuilt never; per-frame vertex buffers,
//!   grown as needed. [`Renderer::prepare`] uploads a scene, [`Renderer::paint`] records its
//!   draws into a render pass the caller owns (as egui's paint callbacks need),
//!   [`Renderer::render`] does both into a caller-supplied view with its own pass.
//! - [`Globals`], [`MeshVertex`], [`LineVertex`] (gpu_types.rs): the `#[repr(C)]` Pod structs
//!   the GPU reads, mirrored by the WGSL structs of the same names in `shaders/`.
//! - [`Offscreen`] (offscreen.rs): render + readback (rows padded to 256 bytes) to an image,
//!   annotated in the app's font ([`text`]).
//!
//! Everything stays within WebGL2 limits: vertex and uniform buffers only, no storage buffers,
//! no compute.

mod context;
mod gpu_types;
mod offscreen;
mod pipelines;
pub mod text;

pub use context::GpuContext;
pub use gpu_types::{Globals, Lighting, LineVertex, MeshVertex};
pub use offscreen::{Offscreen, PendingImage};
pub use pipelines::Renderer;

/// Depth buffer format (available on WebGL2).
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth24Plus;
/// The offscreen colour format (sRGB-encoding, so shaders output linear colour).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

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
    Readback(#[from] ReadbackError),
}

/// Why an offscreen image could not be read back ([`RenderError::Readback`]).
#[derive(Debug, thiserror::Error)]
pub enum ReadbackError {
    /// The GPU refused to map the readback buffer.
    #[error("the GPU could not map the image buffer: {0}")]
    Map(#[from] wgpu::BufferAsyncError),
    /// The mapped buffer's range could not be read.
    #[error("the mapped image buffer could not be read: {0}")]
    Range(#[from] wgpu::MapRangeError),
    /// Waiting for the GPU failed.
    #[error("waiting for the GPU failed: {0}")]
    Poll(#[from] wgpu::PollError),
    /// The GPU finished without mapping the image.
    #[error("the GPU did not map the image")]
    NotMapped,
    /// There were no render targets to read from.
    #[error("no render targets")]
    NoTargets,
    /// The render targets were resized between starting and finishing the readback.
    #[error("the render targets changed; start the render again")]
    TargetsChanged,
    /// The map callback panicked while holding the result.
    #[error("the GPU's map callback panicked")]
    Poisoned,
}
