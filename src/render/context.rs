//! The headless GPU: instance, adapter, device and queue, asked for with WebGL2-level limits.
//!
//! In: the machine's adapters (and `WGPU_BACKEND`). Out: a [`GpuContext`], or
//! [`RenderError::NoAdapter`] / [`RenderError::Device`] saying what to install.

use super::RenderError;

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
