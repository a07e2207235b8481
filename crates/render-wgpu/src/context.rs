//! The instance, adapter, device and queue, and the error plumbing around them.

use crate::GpuError;
use std::sync::{Arc, Mutex};

/// Errors wgpu reported (through the uncaptured-error handler) and the device-lost reason.
#[derive(Debug, Default)]
struct Sink {
    errors: Vec<String>,
    lost: Option<String>,
}

/// A device and its queue, with wgpu's errors captured instead of panicking.
#[derive(Debug)]
pub(crate) struct Gpu {
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    sink: Arc<Mutex<Sink>>,
}

/// The backends tried: Vulkan (lavapipe on CPU-only machines), Metal, DX12 and GL; the
/// `WGPU_BACKEND` environment variable overrides the choice.
pub(crate) fn instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle();
    desc.backends = wgpu::Backends::PRIMARY | wgpu::Backends::GL;
    desc.flags = wgpu::InstanceFlags::empty();
    wgpu::Instance::new(desc.with_env())
}

fn lock(sink: &Mutex<Sink>) -> std::sync::MutexGuard<'_, Sink> {
    sink.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Gpu {
    /// Picks an adapter (compatible with `surface` when given) and opens a device on it with
    /// `limits`, or the adapter's own limits when `None`.
    pub fn new(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
        limits: Option<wgpu::Limits>,
    ) -> Result<Gpu, GpuError> {
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            ..Default::default()
        };
        let adapter =
            pollster::block_on(instance.request_adapter(&options)).map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        check_capabilities(&adapter)?;
        let desc = wgpu::DeviceDescriptor {
            label: Some("kappa"),
            required_features: wgpu::Features::empty(),
            required_limits: limits.unwrap_or_else(|| adapter.limits()),
            ..Default::default()
        };
        let (device, queue) = pollster::block_on(adapter.request_device(&desc)).map_err(|e| {
            GpuError::Device(format!("{} ({}): {e}", adapter.get_info().name, adapter.get_info().backend))
        })?;
        crate::light_texels::check_device(&device)?;
        let sink = Arc::new(Mutex::new(Sink::default()));
        let errors = Arc::clone(&sink);
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| lock(&errors).errors.push(e.to_string())));
        let lost = Arc::clone(&sink);
        device.set_device_lost_callback(move |reason, message| {
            lock(&lost).lost = Some(format!("{reason:?}: {message}"));
        });
        Ok(Gpu { instance, adapter, device, queue, sink })
    }

    /// The adapter's name and backend, for example `llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan)`.
    pub fn adapter_name(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({})", info.name, info.backend)
    }

    /// Fails when the device has been lost.
    pub fn check_lost(&self) -> Result<(), GpuError> {
        match &lock(&self.sink).lost {
            Some(reason) => Err(GpuError::DeviceLost(reason.clone())),
            None => Ok(()),
        }
    }

    /// Fails with every error wgpu reported since the last call (or with the lost device).
    pub fn take_errors(&self) -> Result<(), GpuError> {
        self.check_lost()?;
        let mut sink = lock(&self.sink);
        if sink.errors.is_empty() {
            return Ok(());
        }
        let all = std::mem::take(&mut sink.errors).join("; ");
        Err(GpuError::Wgpu(all))
    }

    /// Waits until the queue is idle (and map callbacks have run).
    pub fn wait(&self) -> Result<(), GpuError> {
        let poll = wgpu::PollType::Wait { submission_index: None, timeout: Some(std::time::Duration::from_secs(120)) };
        self.device.poll(poll).map_err(|e| GpuError::Wgpu(format!("waiting for the GPU: {e}")))?;
        self.check_lost()
    }
}

/// The adapter must run compute shaders and read storage buffers in the vertex stage (flat
/// draws pull their triangles from storage, textured draws their texture coordinates and
/// tangents), and render to `Rgba32Float`.
fn check_capabilities(adapter: &wgpu::Adapter) -> Result<(), GpuError> {
    let name = adapter.get_info().name;
    let flags = adapter.get_downlevel_capabilities().flags;
    for (flag, what) in [
        (wgpu::DownlevelFlags::COMPUTE_SHADERS, "compute shaders"),
        (wgpu::DownlevelFlags::VERTEX_STORAGE, "storage buffers in vertex shaders"),
    ] {
        if !flags.contains(flag) {
            return Err(GpuError::Device(format!("adapter {name} does not support {what}")));
        }
    }
    let f = adapter.get_texture_format_features(wgpu::TextureFormat::Rgba32Float);
    if !f.allowed_usages.contains(wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC) {
        return Err(GpuError::Device(format!("adapter {name} cannot render to Rgba32Float")));
    }
    let limits = adapter.limits();
    if limits.max_storage_buffers_per_shader_stage < 3 {
        return Err(GpuError::LimitExceeded {
            what: "storage buffers per shader stage",
            needed: 3,
            allowed: limits.max_storage_buffers_per_shader_stage.into(),
        });
    }
    Ok(())
}
