//! Render targets and the read-back of colour and depth into CPU memory.

use crate::GpuError;
use crate::context::Gpu;
use crate::layouts::DEPTH_FORMAT;

/// The colour format of headless renders: the linear colour, read back and encoded on the CPU
/// with `material::Encoding`, the same encoder raster-cpu uses.
pub(crate) const LINEAR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
/// The colour format of headless RGBA8-only renders with linear encoding (the shader clamps).
pub(crate) const RGBA8_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;
/// The colour format of headless RGBA8-only renders with sRGB encoding (the target encodes).
pub(crate) const RGBA8_SRGB_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;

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
        // Read by the light-culling pass, for the depths of the pre-pass.
        let mut usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING;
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

/// One colour target with the buffer it is read back through.
#[derive(Debug)]
struct ReadTarget {
    texture: wgpu::Texture,
    view: wgpu::TextureView,
    buffer: wgpu::Buffer,
    /// Bytes per row in `buffer` (padded to `COPY_BYTES_PER_ROW_ALIGNMENT`).
    row: u32,
}

/// The headless targets of one size and the buffers they are read back through. Each is made
/// when a frame first needs it: an RGBA8-only frame renders into an 8-bit target and reads back
/// 4 bytes a pixel; the float target and the depth read-back exist only once a frame asks for
/// the linear colour or the depth.
#[derive(Debug)]
pub(crate) struct Offscreen {
    pub size: (u32, u32),
    /// RGBA8 targets by format (`Rgba8Unorm`, `Rgba8UnormSrgb`).
    rgba8: Vec<(wgpu::TextureFormat, ReadTarget)>,
    linear: Option<ReadTarget>,
    pub depth: Depth,
    depth_buffer: Option<(wgpu::Buffer, u32)>,
}

/// Bytes per pixel of the linear colour, 8-bit colour and depth targets.
const LINEAR_BYTES: u64 = 16;
const RGBA8_BYTES: u64 = 4;
const DEPTH_BYTES: u64 = 4;

/// What one headless frame renders into and reads back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct ReadBack {
    /// The colour target's format: [`LINEAR_FORMAT`] (read back as linear colour and encoded
    /// on the CPU) or an RGBA8 format (read back as the image itself).
    pub format: wgpu::TextureFormat,
    /// Whether the depth is read back.
    pub depth: bool,
}

fn row_bytes(width: u32, bytes: u64) -> u64 {
    align_up(u64::from(width) * bytes, u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT))
}

fn readback_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

impl ReadTarget {
    fn new(device: &wgpu::Device, size: (u32, u32), format: wgpu::TextureFormat) -> Result<ReadTarget, GpuError> {
        let bytes = if format == LINEAR_FORMAT { LINEAR_BYTES } else { RGBA8_BYTES };
        let row = row_bytes(size.0, bytes);
        let total = row * u64::from(size.1);
        let max = device.limits().max_buffer_size;
        if total > max {
            return Err(GpuError::LimitExceeded {
                what: "colour read-back buffer (bytes)",
                needed: total,
                allowed: max,
            });
        }
        let usage = wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC;
        let texture = texture(device, "kappa colour", size.0, size.1, format, usage);
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        Ok(ReadTarget {
            texture,
            view,
            buffer: readback_buffer(device, "kappa colour read-back", total),
            // The row fits u32: width ≤ max_texture_dimension_2d and row·height ≤ max_buffer_size.
            row: u32::try_from(row).unwrap_or(u32::MAX),
        })
    }
}

fn copy_to_buffer(
    encoder: &mut wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    aspect: wgpu::TextureAspect,
    buffer: &wgpu::Buffer,
    row: u32,
    (width, height): (u32, u32),
) {
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo { texture, mip_level: 0, origin: wgpu::Origin3d::ZERO, aspect },
        wgpu::TexelCopyBufferInfo {
            buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
}

impl Offscreen {
    /// The depth target of `width × height`; colour targets and read-back buffers come with
    /// [`Offscreen::prepare`].
    pub fn new(device: &wgpu::Device, width: u32, height: u32) -> Offscreen {
        Offscreen {
            size: (width, height),
            rgba8: Vec::new(),
            linear: None,
            depth: Depth::new(device, width, height, true),
            depth_buffer: None,
        }
    }

    /// Makes the targets and buffers `what` needs (or a limit error when a read-back buffer
    /// would be too big) and returns the colour target's view.
    pub fn prepare(&mut self, device: &wgpu::Device, what: ReadBack) -> Result<(), GpuError> {
        if what.depth && self.depth_buffer.is_none() {
            let row = row_bytes(self.size.0, DEPTH_BYTES);
            let buffer = readback_buffer(device, "kappa depth read-back", row * u64::from(self.size.1));
            self.depth_buffer = Some((buffer, u32::try_from(row).unwrap_or(u32::MAX)));
        }
        let size = self.size;
        let target = if what.format == LINEAR_FORMAT {
            if self.linear.is_none() {
                self.linear = Some(ReadTarget::new(device, size, LINEAR_FORMAT)?);
            }
            self.linear.as_ref()
        } else {
            if !self.rgba8.iter().any(|(f, _)| *f == what.format) {
                self.rgba8.push((what.format, ReadTarget::new(device, size, what.format)?));
            }
            self.rgba8.iter().find(|(f, _)| *f == what.format).map(|(_, t)| t)
        };
        target.map(|_| ()).ok_or_else(|| GpuError::Wgpu("no offscreen colour target".into()))
    }

    /// The view of the colour target of `format`, once [`Offscreen::prepare`] made it.
    pub fn colour_view(&self, format: wgpu::TextureFormat) -> Option<&wgpu::TextureView> {
        self.colour(format).map(|t| &t.view)
    }

    fn colour(&self, format: wgpu::TextureFormat) -> Option<&ReadTarget> {
        if format == LINEAR_FORMAT {
            self.linear.as_ref()
        } else {
            self.rgba8.iter().find(|(f, _)| *f == format).map(|(_, t)| t)
        }
    }

    /// Records the copies of what `what` reads back into the read-back buffers.
    pub fn copy(&self, encoder: &mut wgpu::CommandEncoder, what: ReadBack) {
        if let Some(t) = self.colour(what.format) {
            copy_to_buffer(encoder, &t.texture, wgpu::TextureAspect::All, &t.buffer, t.row, self.size);
        }
        if let (true, Some((buffer, row))) = (what.depth, &self.depth_buffer) {
            copy_to_buffer(encoder, &self.depth.texture, wgpu::TextureAspect::DepthOnly, buffer, *row, self.size);
        }
    }

    /// Maps the read-back buffers of `what` (after the copies were submitted) and writes them,
    /// row-major without the row padding, into `out`: the linear colour into `out.linear` (a
    /// float target) or the image into `out.rgba8` (an 8-bit target), the depth into
    /// `out.depth` when asked; the buffers not read back are left empty. Returns the bytes read
    /// back.
    pub fn read_into(&self, gpu: &Gpu, what: ReadBack, out: &mut material::Rendered) -> Result<u64, GpuError> {
        let (width, height) = (self.size.0 as usize, self.size.1 as usize);
        let f32_at = |b: &[u8]| f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        let Some(t) = self.colour(what.format) else {
            return Err(GpuError::Wgpu("no offscreen colour target".into()));
        };
        let mut bytes = 0;
        out.linear.clear();
        out.rgba8.clear();
        out.depth.clear();
        if what.format == LINEAR_FORMAT {
            let linear = &mut out.linear;
            linear.reserve(width * height);
            read_rows(gpu, &t.buffer, t.row as usize, width * LINEAR_BYTES as usize, height, |row| {
                linear.extend(row.chunks_exact(16).map(|c| [f32_at(&c[0..4]), f32_at(&c[4..8]), f32_at(&c[8..12])]));
            })?;
            bytes += (width * height) as u64 * LINEAR_BYTES;
        } else {
            let rgba8 = &mut out.rgba8;
            rgba8.reserve(width * height * 4);
            read_rows(gpu, &t.buffer, t.row as usize, width * RGBA8_BYTES as usize, height, |row| {
                rgba8.extend_from_slice(row);
            })?;
            bytes += (width * height) as u64 * RGBA8_BYTES;
        }
        if let (true, Some((buffer, row))) = (what.depth, &self.depth_buffer) {
            let depth = &mut out.depth;
            depth.reserve(width * height);
            read_rows(gpu, buffer, *row as usize, width * DEPTH_BYTES as usize, height, |row| {
                depth.extend(row.chunks_exact(4).map(f32_at));
            })?;
            bytes += (width * height) as u64 * DEPTH_BYTES;
        }
        Ok(bytes)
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
