//! The lights as texels: where the shaders read the lights of a frame that does not fit the
//! uniform window (more than [`UNIFORM_LIGHT_CAPACITY`] lights), and where the generic pipelines
//! and the compute shading pass read every frame's lights.
//!
//! A light's index differs between the pixels of a SIMD group wherever the loop runs over a
//! tile's list, and is not a constant in any loop. lavapipe (Mesa 22.3) loads a storage buffer at
//! such an index one lane at a time, with a branch per lane and component, where it fetches texels
//! with gathers: on `use-many-lights` (1,000 lights) the frame took 0.88 times as long with the
//! lights read as texels (`docs/BENCHMARKS.md`). The uniform window stays the faster place for
//! the frames it holds.
//!
//! Layout (mirrored by lighting.wgsl's `light_at`): light `i` is the [`TEXELS_PER_LIGHT`]
//! `Rgba32Float` texels `(TEXELS_PER_LIGHT · (i mod LIGHTS_PER_ROW) + j, ⌊i / LIGHTS_PER_ROW⌋)`,
//! `j = 0 … 5`, holding the 24 words of its [`LightRaw`] in order (`u32` fields as their bits).

use crate::GpuError;
use crate::frame_data::grown;
use crate::raw::{LIGHT_RAW_SIZE, LightRaw};

#[cfg(doc)]
use crate::raw::UNIFORM_LIGHT_CAPACITY;

/// Texels per light: a [`LightRaw`] is six `vec4`s.
pub(crate) const TEXELS_PER_LIGHT: u32 = (LIGHT_RAW_SIZE / 16) as u32;
/// Lights per texture row (lighting.wgsl's `LIGHTS_PER_ROW`).
pub(crate) const LIGHTS_PER_ROW: u32 = 256;
/// Texels per row: the narrowest largest texture side a device must have.
pub(crate) const ROW_TEXELS: u32 = LIGHTS_PER_ROW * TEXELS_PER_LIGHT;
const ROW_BYTES: usize = ROW_TEXELS as usize * 16;

/// The light texture and its view.
#[derive(Debug)]
pub(crate) struct LightTexels {
    texture: wgpu::Texture,
    pub view: wgpu::TextureView,
}

/// The rows `lights` lights take (at least one: the texture is bound even when empty).
fn rows_for(lights: u64) -> u64 {
    lights.div_ceil(u64::from(LIGHTS_PER_ROW)).max(1)
}

/// Refuses a device whose textures cannot hold a row of light texels (WebGPU guarantees 8,192
/// texels a side, its downlevel WebGL 2 limits 2,048).
pub(crate) fn check_device(device: &wgpu::Device) -> Result<(), GpuError> {
    let allowed = device.limits().max_texture_dimension_2d;
    if allowed < ROW_TEXELS {
        return Err(GpuError::LimitExceeded {
            what: "largest texture side (texels; a row of light texels)",
            needed: ROW_TEXELS.into(),
            allowed: allowed.into(),
        });
    }
    Ok(())
}

/// The most lights a light texture of `device` holds.
fn capacity(device: &wgpu::Device) -> u64 {
    u64::from(device.limits().max_texture_dimension_2d) * u64::from(LIGHTS_PER_ROW)
}

impl LightTexels {
    /// A texture of one row.
    pub fn new(device: &wgpu::Device) -> LightTexels {
        LightTexels::with_rows(device, 1)
    }

    fn with_rows(device: &wgpu::Device, rows: u32) -> LightTexels {
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("kappa light texels"),
            size: wgpu::Extent3d { width: ROW_TEXELS, height: rows, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        LightTexels { texture, view }
    }

    /// Makes room for `lights` lights: `Ok(true)` when the texture was replaced (its bind groups
    /// must be rebuilt), an error when the device's texture size cannot hold them.
    pub fn reserve(&mut self, device: &wgpu::Device, lights: u64) -> Result<bool, GpuError> {
        let allowed = capacity(device);
        if lights > allowed {
            return Err(GpuError::LimitExceeded { what: "lights", needed: lights, allowed });
        }
        let needed = rows_for(lights);
        if needed <= u64::from(self.texture.height()) {
            return Ok(false);
        }
        let max_rows = u64::from(device.limits().max_texture_dimension_2d);
        *self = LightTexels::with_rows(device, grown(needed, max_rows) as u32);
        Ok(true)
    }

    /// Writes `lights` from the first texel on (the caller reserved room for them).
    pub fn write(&self, queue: &wgpu::Queue, lights: &[LightRaw]) {
        let bytes: &[u8] = bytemuck::cast_slice(lights);
        let full_rows = bytes.len() / ROW_BYTES;
        let (full, rest) = bytes.split_at(full_rows * ROW_BYTES);
        self.write_rows(queue, full, 0, ROW_TEXELS, full_rows as u32);
        self.write_rows(queue, rest, full_rows as u32, (rest.len() / 16) as u32, 1);
    }

    fn write_rows(&self, queue: &wgpu::Queue, bytes: &[u8], y: u32, width: u32, rows: u32) {
        if bytes.is_empty() {
            return;
        }
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d { x: 0, y, z: 0 },
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width * 16), rows_per_image: None },
            wgpu::Extent3d { width, height: rows, depth_or_array_layers: 1 },
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_light_is_six_texels_and_a_row_holds_whole_lights() {
        assert_eq!(u64::from(TEXELS_PER_LIGHT) * 16, LIGHT_RAW_SIZE);
        assert_eq!(ROW_BYTES as u64, u64::from(LIGHTS_PER_ROW) * LIGHT_RAW_SIZE);
        assert_eq!((rows_for(0), rows_for(1), rows_for(256), rows_for(257)), (1, 1, 1, 2));
    }

    #[test]
    fn lighting_wgsl_reads_the_same_layout() {
        let wgsl = crate::shaders::LIGHTING_WGSL;
        assert!(wgsl.contains(&format!("const LIGHTS_PER_ROW: u32 = {LIGHTS_PER_ROW}u;")));
        assert!(wgsl.contains(&format!("let x = (i % LIGHTS_PER_ROW) * {TEXELS_PER_LIGHT}u;")));
        for j in 1..TEXELS_PER_LIGHT {
            assert!(wgsl.contains(&format!("vec2<u32>(x + {j}u, y)")), "texel {j} of a light");
        }
    }
}
