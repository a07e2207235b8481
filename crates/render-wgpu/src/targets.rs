//! Render targets and the read-back of colour and depth into CPU memory.

use crate::GpuError;
use crate::context::Gpu;
use crate::layouts::DEPTH_FORMAT;

/// The colour format of headless renders: the linear colour, read back and encoded on the CPU
/// with `material::Encoding`, the same encoder raster-cpu uses.
pub(crate) const LINEAR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;

/// `value` rounded up to a multiple of `align`.
pub(crate) fn align_up(value: u64, align: u64) -> u64 {
    value.div_ceil(align) * align
}

/// A depth texture of some size (for rendering into a surface or a caller's view).
#[derive(Debug)]
pub(crate) struct Depth {
    pub size: (u32, u32),
    pub texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

impl Depth {
    pub fn new(device: &wgpu::Device, width: u32, height: u32, copy: bool) -> Depth {
        let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT;
        if copy {
            usage |= wgpu::TextureUsages::COPY_SRC;
        }
        let texture = texture(device, "kappa depth", width, height, DEPTH_FORMAT, usage);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Depth { size: (width, height), texture, view }
    }
}

fn texture(
    device: &wgpu::Device,
    label: &str,
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
    usage: wgpu::TextureUsages,
) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some(label),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage,
        view_formats: &[],
    })
}

/// The headless targets of one size and the buffers they are read back through.
#[derive(Debug)]
pub(crate) struct Offscreen {
    pub size: (u32, u32),
    color: wgpu::Texture,
    pub color_view: wgpu::TextureView,
    pub depth: Depth,
    color_buffer: wgpu::Buffer,
    depth_buffer: wgpu::Buffer,
    color_row: u32,
    depth_row: u32,
}

/// Bytes per pixel of the colour and depth targets.
const COLOR_BYTES: u64 = 16;
const DEPTH_BYTES: u64 = 4;

impl Offscreen {
    /// Targets of `width × height`, or a limit error when the read-back buffers would be too big.
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Result<Offscreen, GpuError> {
        let align = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let color_row = align_up(u64::from(width) * COLOR_BYTES, align);
        let depth_row = align_up(u64::from(width) * DEPTH_BYTES, align);
        let max = device.limits().max_buffer_size;
        let color_size = color_row * u64::from(height);
        if color_size > max {
            return Err(GpuError::LimitExceeded {
                what: "colour read-back buffer (bytes)",
                needed: color_size,
                allowed: max,
            });
        }
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let color = texture(device, "kappa colour", width, height, LINEAR_FORMAT, usage);
        let color_view = color.create_view(&wgpu::TextureViewDescriptor::default());
        let readback = |label, size| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            })
        };
        Ok(Offscreen {
            size: (width, height),
            color_buffer: readback("kappa colour read-back", color_size),
            depth_buffer: readback("kappa depth read-back", depth_row * u64::from(height)),
            color,
            color_view,
            depth: Depth::new(device, width, height, true),
            // Both rows fit u32: width ≤ max_texture_dimension_2d and 16·width·height ≤ max_buffer_size.
            color_row: u32::try_from(color_row).unwrap_or(u32::MAX),
            depth_row: u32::try_from(depth_row).unwrap_or(u32::MAX),
        })
    }

    /// Records the copies of colour and depth into the read-back buffers.
    pub fn copy(&self, encoder: &mut wgpu::CommandEncoder) {
        let (width, height) = self.size;
        let extent = wgpu::Extent3d { width, height, depth_or_array_layers: 1 };
        let copies = [
            (&self.color, wgpu::TextureAspect::All, &self.color_buffer, self.color_row),
            (&self.depth.texture, wgpu::TextureAspect::DepthOnly, &self.depth_buffer, self.depth_row),
        ];
        for (texture, aspect, buffer, row) in copies {
            encoder.copy_texture_to_buffer(
                wgpu::TexelCopyTextureInfo { texture, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect },
                wgpu::TexelCopyBufferInfo {
                    buffer,
                    layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None },
                },
                extent,
            );
        }
    }

    /// Maps the read-back buffers (after the copies were submitted) and writes the linear
    /// colour and the depth, row-major without the row padding, into `linear` and `depth`
    /// (cleared first; their allocations are reused).
    pub fn read_into(&self, gpu: &Gpu, linear: &mut Vec<[f32; 3]>, depth: &mut Vec<f32>) -> Result<(), GpuError> {
        let (width, height) = (self.size.0 as usize, self.size.1 as usize);
        let f32_at = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        linear.clear();
        linear.reserve(width * height);
        read_rows(gpu, &self.color_buffer, self.color_row as usize, width * COLOR_BYTES as usize, height, |row| {
            linear.extend(row.chunks_exact(16).map(|c| [f32_at(&c[0..4]), f32_at(&c[4..8]), f32_at(&c[8..12])]));
        })?;
        depth.clear();
        depth.reserve(width * height);
        read_rows(gpu, &self.depth_buffer, self.depth_row as usize, width * DEPTH_BYTES as usize, height, |row| {
            depth.extend(row.chunks_exact(4).map(f32_at));
        })
    }
}

/// Maps `buffer`, waits, and hands `row` each of `height` rows of `row_bytes`, the rows
/// `stride` apart in the buffer.
pub(crate) fn read_rows(
    gpu: &Gpu,
    buffer: &wgpu::Buffer,
    stride: usize,
    row_bytes: usize,
    height: usize,
    mut row: impl FnMut(&[u8]),
) -> Result<(), GpuError> {
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    gpu.wait()?;
    gpu.take_errors()?;
    match rx.try_recv() {
        Ok(Ok(())) => {}
        Ok(Err(e)) => return Err(GpuError::Wgpu(format!("mapping the read-back buffer: {e}"))),
        Err(_) => return Err(GpuError::Wgpu("the read-back buffer was not mapped after waiting".into())),
    }
    {
        let view = buffer.get_mapped_range(..).map_err(|e| GpuError::Wgpu(format!("read-back range: {e}")))?;
        for r in view.chunks(stride).take(height) {
            row(r.get(..row_bytes).unwrap_or(r));
        }
    }
    buffer.unmap();
    Ok(())
}
