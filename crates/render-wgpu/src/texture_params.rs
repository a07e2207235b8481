//! The per-draw texture uniforms of textured draws ([`TexturesRaw`]) and group 1 of the textured
//! pipelines, which binds them beside the per-draw uniforms and the flat terms. Made when a
//! frame first has a textured draw; untextured frames never touch it.

use crate::GpuError;
use crate::frame_data::buffer;
use crate::layouts::Layouts;
use crate::raw::{DrawRaw, TexturesRaw};
use crate::targets::align_up;

/// The texture uniforms, rewritten every frame, grown when a frame needs more room.
#[derive(Debug)]
pub(crate) struct TextureParams {
    buffer: wgpu::Buffer,
    /// Bytes the buffer holds.
    capacity: u64,
    /// Bytes from one draw's uniform to the next (the dynamic-offset alignment).
    stride: u64,
    /// Group 1 of the textured pipelines, and the generation of the draw and flat buffers it
    /// binds.
    group: Option<(wgpu::BindGroup, u64)>,
}

impl TextureParams {
    /// Bytes from one draw's uniform to the next on `device`.
    pub fn stride(device: &wgpu::Device) -> u64 {
        align_up(size_of::<TexturesRaw>() as u64, u64::from(device.limits().min_uniform_buffer_offset_alignment.max(1)))
    }

    pub fn new(device: &wgpu::Device) -> TextureParams {
        let stride = TextureParams::stride(device);
        TextureParams {
            buffer: buffer(device, "kappa texture uniforms", stride, wgpu::BufferUsages::UNIFORM),
            capacity: stride,
            stride,
            group: None,
        }
    }

    /// Writes `bytes` (the frame's texture uniforms, `stride` apart), growing the buffer when
    /// needed, and (re)binds it with `draws` and `flat` unless the group already binds them
    /// (`generation` changes whenever either buffer is replaced).
    pub fn write(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        bytes: &[u8],
        (draws, flat, generation): (&wgpu::Buffer, &wgpu::Buffer, u64),
    ) -> Result<(), GpuError> {
        let needed = (bytes.len() as u64).max(self.stride);
        let max = device.limits().max_buffer_size;
        if needed > max {
            return Err(GpuError::LimitExceeded { what: "texture uniforms (bytes)", needed, allowed: max });
        }
        if needed > self.capacity {
            let size = needed.next_power_of_two().min(max / self.stride * self.stride).max(needed);
            self.buffer = buffer(device, "kappa texture uniforms", size, wgpu::BufferUsages::UNIFORM);
            self.capacity = size;
            self.group = None;
        }
        queue.write_buffer(&self.buffer, 0, bytes);
        if self.group.as_ref().is_none_or(|(_, g)| *g != generation) {
            self.group = Some((self.bind(device, layouts, draws, flat), generation));
        }
        Ok(())
    }

    fn bind(
        &self,
        device: &wgpu::Device,
        layouts: &Layouts,
        draws: &wgpu::Buffer,
        flat: &wgpu::Buffer,
    ) -> wgpu::BindGroup {
        let uniform = |buffer, size: usize| {
            wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer,
                offset: 0,
                size: wgpu::BufferSize::new(size as u64),
            })
        };
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kappa draws textured"),
            layout: &layouts.draw_textured,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: uniform(draws, size_of::<DrawRaw>()) },
                wgpu::BindGroupEntry { binding: 1, resource: uniform(&self.buffer, size_of::<TexturesRaw>()) },
                wgpu::BindGroupEntry { binding: 2, resource: flat.as_entire_binding() },
            ],
        })
    }

    /// Group 1 of the textured pipelines, once a frame wrote it.
    pub fn group(&self) -> Option<&wgpu::BindGroup> {
        self.group.as_ref().map(|(g, _)| g)
    }
}
