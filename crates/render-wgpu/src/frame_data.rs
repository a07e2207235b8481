//! Per-frame GPU data: the frame uniform, the light buffer and the per-draw uniforms.

use crate::GpuError;
use crate::layouts::{Layouts, PipelineKey};
use crate::meshes::{MeshCache, check_storage};
use crate::raw::{DrawRaw, FrameRaw, LIGHT_RAW_SIZE, LightRaw, OutputMode, ShadingRaw, to_raw};
use crate::targets::align_up;
use material::Frame;

/// One draw call of a frame.
#[derive(Debug)]
pub(crate) struct DrawCall {
    pub key: PipelineKey,
    pub mesh: std::sync::Arc<material::Mesh>,
    pub offset: u32,
    pub vertex_count: u32,
}

/// Buffers that are rewritten every frame and grown when a frame needs more room.
#[derive(Debug)]
pub(crate) struct FrameData {
    frame: wgpu::Buffer,
    lights: wgpu::Buffer,
    light_capacity: u64,
    draws: wgpu::Buffer,
    draw_capacity: u64,
    draw_stride: u64,
    pub frame_group: wgpu::BindGroup,
    pub draw_group: wgpu::BindGroup,
}

fn buffer(device: &wgpu::Device, label: &str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

fn frame_group(
    device: &wgpu::Device,
    layouts: &Layouts,
    frame: &wgpu::Buffer,
    lights: &wgpu::Buffer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kappa frame"),
        layout: &layouts.frame,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: frame.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: lights.as_entire_binding() },
        ],
    })
}

fn draw_group(device: &wgpu::Device, layouts: &Layouts, draws: &wgpu::Buffer) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kappa draws"),
        layout: &layouts.draw,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: draws,
                offset: 0,
                size: wgpu::BufferSize::new(size_of::<DrawRaw>() as u64),
            }),
        }],
    })
}

impl FrameData {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> FrameData {
        let draw_stride = align_up(
            size_of::<DrawRaw>() as u64,
            u64::from(device.limits().min_uniform_buffer_offset_alignment.max(1)),
        );
        let frame = buffer(device, "kappa frame", size_of::<FrameRaw>() as u64, wgpu::BufferUsages::UNIFORM);
        let lights = buffer(device, "kappa lights", LIGHT_RAW_SIZE, wgpu::BufferUsages::STORAGE);
        let draws = buffer(device, "kappa draws", draw_stride, wgpu::BufferUsages::UNIFORM);
        FrameData {
            frame_group: frame_group(device, layouts, &frame, &lights),
            draw_group: draw_group(device, layouts, &draws),
            frame,
            lights,
            light_capacity: 1,
            draws,
            draw_capacity: 1,
            draw_stride,
        }
    }

    /// Writes the lights (growing their buffer when needed) and the frame uniform.
    pub fn write_frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        frame: &Frame,
        mode: OutputMode,
    ) -> Result<(), GpuError> {
        let lights: Vec<LightRaw> = to_raw(&frame.lights);
        let count = u32::try_from(lights.len()).map_err(|_| GpuError::LimitExceeded {
            what: "lights",
            needed: lights.len() as u64,
            allowed: u32::MAX.into(),
        })?;
        self.write_lights(device, queue, layouts, &lights)?;
        let shading = ShadingRaw::new(&frame.lighting, &frame.camera.lighting_eye(), count);
        let raw = FrameRaw { shading, output_mode: mode as u32, pad: [0; 3] };
        queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&raw));
        Ok(())
    }

    /// Writes `lights` into the light buffer, growing it (and rebuilding the bind group) when
    /// the count exceeds its capacity. No pipeline depends on the count.
    pub fn write_lights(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        lights: &[LightRaw],
    ) -> Result<(), GpuError> {
        let needed = lights.len().max(1) as u64;
        check_storage(device, "light buffer (bytes)", needed * LIGHT_RAW_SIZE)?;
        if needed > self.light_capacity {
            let capacity = needed.next_power_of_two().min(
                device.limits().max_storage_buffer_binding_size.min(device.limits().max_buffer_size) / LIGHT_RAW_SIZE,
            );
            let capacity = capacity.max(needed);
            self.lights = buffer(device, "kappa lights", capacity * LIGHT_RAW_SIZE, wgpu::BufferUsages::STORAGE);
            self.light_capacity = capacity;
            self.frame_group = frame_group(device, layouts, &self.frame, &self.lights);
        }
        if !lights.is_empty() {
            queue.write_buffer(&self.lights, 0, bytemuck::cast_slice(lights));
        }
        Ok(())
    }

    /// The light buffer (shared with the compute pass).
    pub fn lights(&self) -> &wgpu::Buffer {
        &self.lights
    }

    /// Writes the per-draw uniforms of every drawable draw (valid mesh with triangles), uploads
    /// their meshes, and returns the draw calls in order.
    pub fn write_draws(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        meshes: &mut MeshCache,
        frame: &Frame,
        format: wgpu::TextureFormat,
    ) -> Result<Vec<DrawCall>, GpuError> {
        let view_proj = frame.camera.view_projection(frame.output.aspect());
        let mut bytes = Vec::new();
        let mut calls = Vec::new();
        for draw in &frame.draws {
            if draw.mesh.validate().is_err() || draw.mesh.indices.is_empty() {
                continue;
            }
            meshes.ensure(device, &layouts.mesh, &draw.mesh)?;
            let Some(buffers) = meshes.get(&draw.mesh) else { continue };
            let offset = bytes.len() as u64;
            let allowed = u64::from(u32::MAX);
            let offset32 = u32::try_from(offset).map_err(|_| GpuError::LimitExceeded {
                what: "draw uniforms (bytes)",
                needed: offset,
                allowed,
            })?;
            bytes.extend_from_slice(bytemuck::bytes_of(&DrawRaw::new(draw, view_proj)));
            bytes.resize(align_up(bytes.len() as u64, self.draw_stride) as usize, 0);
            let key = PipelineKey {
                mode: draw.shading,
                cull: frame.cull_back_faces,
                mirrored: draw.mirrored(),
                depth_only: false,
                format,
            };
            calls.push(DrawCall { key, mesh: draw.mesh.clone(), offset: offset32, vertex_count: buffers.vertex_count });
        }
        let needed = (bytes.len() as u64).max(self.draw_stride);
        let max = device.limits().max_buffer_size;
        if needed > max {
            return Err(GpuError::LimitExceeded { what: "draw uniforms (bytes)", needed, allowed: max });
        }
        if needed > self.draw_capacity * self.draw_stride {
            let capacity = (needed / self.draw_stride).next_power_of_two();
            let size = (capacity * self.draw_stride).min(max / self.draw_stride * self.draw_stride).max(needed);
            self.draws = buffer(device, "kappa draws", size, wgpu::BufferUsages::UNIFORM);
            self.draw_capacity = size / self.draw_stride;
            self.draw_group = draw_group(device, layouts, &self.draws);
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.draws, 0, &bytes);
        }
        Ok(calls)
    }
}
