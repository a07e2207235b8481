//! Textures on the device: each [`material::texture::Texture`] uploaded once with all its mip
//! levels (kept while the texture lives, by identity, as meshes are), samplers by value, and the
//! bind group of the textures each textured draw binds.
//!
//! - Formats: `Rgba8UnormSrgb` for [`ColorSpace::Srgb`] (the sampler decodes each texel to
//!   linear before it filters, as `Sampler::sample` does), `Rgba8Unorm` for
//!   [`ColorSpace::Linear`]; the levels are material's own, so both backends filter the same
//!   texels.
//! - Samplers follow [`Sampler`]: address modes per axis, mag and min filters, the mipmap filter.
//!   `mipmap: None` (level 0 only, with the min filter when minified) is Vulkan's emulation of
//!   OpenGL's non-mipmapped minification: mipmap filter nearest and `lod_max_clamp` 0.25. (A
//!   clamp of 0 would make every sample magnified, λ ≤ 0, and so use the mag filter.)
//! - A side above the device's `max_texture_dimension_2d` is a [`GpuError::LimitExceeded`].

use crate::GpuError;
use crate::raw::uses_normal_map;
use material::texture::{ColorSpace, Filter, Sampler, Texture, TextureRef, Wrap};
use material::{Draw, Mesh};
use std::collections::HashMap;
use std::sync::{Arc, Weak};

/// How a draw is drawn, from its textures (see [`material::Textures`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Variant {
    /// With the untextured pipelines: no texture is read (an alpha cutoff without a base
    /// texture that `base_alpha` passes cuts nothing).
    Plain,
    /// With the textured pipelines.
    Textured,
    /// Not at all: an alpha cutoff above `base_alpha` without a base texture cuts every pixel.
    Cut,
}

/// The variant of `draw`.
pub(crate) fn variant(draw: &Draw) -> Variant {
    let t = &draw.textures;
    if t.base.is_some() || t.emissive.is_some() || uses_normal_map(draw) {
        Variant::Textured
    } else if t.alpha_cutoff.is_some_and(|c| t.base_alpha < c) {
        Variant::Cut
    } else {
        Variant::Plain
    }
}

/// Whether `mesh` is drawable at all (backends skip malformed and empty meshes).
pub(crate) fn drawable(mesh: &Mesh) -> bool {
    mesh.validate().is_ok() && !mesh.indices.is_empty()
}

#[derive(Debug)]
struct Uploaded {
    /// Held weakly: the entry is dropped with the texture (a texture cannot change while an
    /// `Arc` to it exists).
    texture: Weak<Texture>,
    view: wgpu::TextureView,
}

/// The textures of one bind group: base, emissive, normal map, each by identity and sampler.
type GroupKey = [Option<(usize, Sampler)>; 3];

#[derive(Debug)]
struct Group {
    textures: [Option<Weak<Texture>>; 3],
    group: wgpu::BindGroup,
}

/// The uploaded textures, the samplers, and the textured draws' bind groups.
#[derive(Debug, Default)]
pub(crate) struct TextureCache {
    textures: HashMap<usize, Uploaded>,
    samplers: HashMap<Sampler, wgpu::Sampler>,
    groups: HashMap<GroupKey, Group>,
    /// A 1×1 texture bound where a draw has no texture of a kind (the shaders do not read it).
    unused: Option<wgpu::TextureView>,
}

fn key(texture: &Arc<Texture>) -> usize {
    Arc::as_ptr(texture) as usize
}

/// Whether `weak` still is `texture`.
fn same(weak: &Weak<Texture>, texture: &Arc<Texture>) -> bool {
    weak.upgrade().is_some_and(|t| Arc::ptr_eq(&t, texture))
}

impl TextureCache {
    /// The bind group of `draw`'s textures (base, emissive, and the normal map when the draw
    /// uses it), uploading textures and making samplers as needed.
    pub fn bind_group(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layout: &wgpu::BindGroupLayout,
        draw: &Draw,
    ) -> Result<wgpu::BindGroup, GpuError> {
        let t = &draw.textures;
        let normal = t.normal.as_ref().filter(|_| uses_normal_map(draw)).map(|n| &n.texture);
        let refs: [Option<&TextureRef>; 3] = [t.base.as_ref(), t.emissive.as_ref(), normal];
        let group_key: GroupKey = refs.map(|r| r.map(|r| (key(&r.texture), r.sampler)));
        if let Some(g) = self.groups.get(&group_key) {
            let alive = g.textures.iter().zip(&refs).all(|(w, r)| match (w, r) {
                (Some(w), Some(r)) => same(w, &r.texture),
                _ => true,
            });
            if alive {
                return Ok(g.group.clone());
            }
        }
        let mut views = Vec::with_capacity(3);
        for r in refs {
            views.push(match r {
                Some(r) => self.upload(device, queue, &r.texture)?,
                None => self.unused(device, queue),
            });
        }
        let samplers: Vec<wgpu::Sampler> =
            refs.iter().map(|r| self.sampler(device, r.map_or(Sampler::default(), |r| r.sampler))).collect();
        let mut entries = Vec::with_capacity(6);
        for (i, (view, sampler)) in views.iter().zip(&samplers).enumerate() {
            let binding = 2 + 2 * i as u32;
            entries.push(wgpu::BindGroupEntry { binding, resource: wgpu::BindingResource::TextureView(view) });
            entries
                .push(wgpu::BindGroupEntry { binding: binding + 1, resource: wgpu::BindingResource::Sampler(sampler) });
        }
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kappa textures"),
            layout,
            entries: &entries,
        });
        let textures = refs.map(|r| r.map(|r| Arc::downgrade(&r.texture)));
        self.groups.insert(group_key, Group { textures, group: group.clone() });
        Ok(group)
    }

    /// The view of `texture`, uploaded on first use.
    fn upload(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        texture: &Arc<Texture>,
    ) -> Result<wgpu::TextureView, GpuError> {
        let k = key(texture);
        if let Some(u) = self.textures.get(&k)
            && same(&u.texture, texture)
        {
            return Ok(u.view.clone());
        }
        let view = upload(device, queue, texture)?;
        self.textures.insert(k, Uploaded { texture: Arc::downgrade(texture), view: view.clone() });
        Ok(view)
    }

    fn unused(&mut self, device: &wgpu::Device, queue: &wgpu::Queue) -> wgpu::TextureView {
        self.unused
            .get_or_insert_with(|| {
                let white = Texture::solid([255; 4], ColorSpace::Linear);
                // A 1×1 texture is within every device's limits.
                upload(device, queue, &white).unwrap_or_else(|_| {
                    device.create_texture(&descriptor(1, 1, 1, ColorSpace::Linear)).create_view(&Default::default())
                })
            })
            .clone()
    }

    fn sampler(&mut self, device: &wgpu::Device, sampler: Sampler) -> wgpu::Sampler {
        self.samplers.entry(sampler).or_insert_with(|| device.create_sampler(&sampler_descriptor(&sampler))).clone()
    }

    /// Drops the textures that no longer exist and the bind groups that bound them.
    pub fn prune(&mut self) {
        self.textures.retain(|_, u| u.texture.strong_count() > 0);
        self.groups.retain(|_, g| g.textures.iter().flatten().all(|w| w.strong_count() > 0));
    }

    /// How many textures are uploaded.
    pub fn len(&self) -> usize {
        self.textures.len()
    }

    /// How many samplers exist.
    pub fn samplers(&self) -> usize {
        self.samplers.len()
    }
}

/// The descriptor of a texture of `levels` mip levels in `space`.
fn descriptor(width: u32, height: u32, levels: u32, space: ColorSpace) -> wgpu::TextureDescriptor<'static> {
    wgpu::TextureDescriptor {
        label: Some("kappa texture"),
        size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: match space {
            ColorSpace::Srgb => wgpu::TextureFormat::Rgba8UnormSrgb,
            ColorSpace::Linear => wgpu::TextureFormat::Rgba8Unorm,
        },
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    }
}

/// Uploads every mip level of `texture` (checked against the device's limits first).
fn upload(device: &wgpu::Device, queue: &wgpu::Queue, texture: &Texture) -> Result<wgpu::TextureView, GpuError> {
    let max = device.limits().max_texture_dimension_2d;
    for (what, side) in [("texture width (texels)", texture.width()), ("texture height (texels)", texture.height())] {
        if side > max {
            return Err(GpuError::LimitExceeded { what, needed: side.into(), allowed: max.into() });
        }
    }
    let levels = texture.levels();
    let count = u32::try_from(levels.len()).unwrap_or(u32::MAX);
    let gpu = device.create_texture(&descriptor(texture.width(), texture.height(), count, texture.color_space()));
    for (i, level) in levels.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &gpu,
                mip_level: i as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            &level.rgba8,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * level.width),
                rows_per_image: Some(level.height),
            },
            wgpu::Extent3d { width: level.width, height: level.height, depth_or_array_layers: 1 },
        );
    }
    Ok(gpu.create_view(&wgpu::TextureViewDescriptor::default()))
}

/// The wgpu sampler of `s` (see the module docs for `mipmap: None`).
pub(crate) fn sampler_descriptor(s: &Sampler) -> wgpu::SamplerDescriptor<'static> {
    let address = |w: Wrap| match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
    };
    let filter = |f: Filter| match f {
        Filter::Nearest => wgpu::FilterMode::Nearest,
        Filter::Linear => wgpu::FilterMode::Linear,
    };
    let (mipmap_filter, lod_max_clamp) = match s.mipmap {
        Some(Filter::Nearest) => (wgpu::MipmapFilterMode::Nearest, 32.0),
        Some(Filter::Linear) => (wgpu::MipmapFilterMode::Linear, 32.0),
        None => (wgpu::MipmapFilterMode::Nearest, 0.25),
    };
    wgpu::SamplerDescriptor {
        label: Some("kappa sampler"),
        address_mode_u: address(s.wrap_u),
        address_mode_v: address(s.wrap_v),
        address_mode_w: wgpu::AddressMode::ClampToEdge,
        mag_filter: filter(s.mag),
        min_filter: filter(s.min),
        mipmap_filter,
        lod_min_clamp: 0.0,
        lod_max_clamp,
        compare: None,
        anisotropy_clamp: 1,
        border_color: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samplers_follow_the_material_sampler() {
        let s = Sampler {
            wrap_u: Wrap::MirroredRepeat,
            wrap_v: Wrap::ClampToEdge,
            mag: Filter::Nearest,
            min: Filter::Linear,
            mipmap: None,
        };
        let d = sampler_descriptor(&s);
        assert_eq!(
            (d.address_mode_u, d.address_mode_v),
            (wgpu::AddressMode::MirrorRepeat, wgpu::AddressMode::ClampToEdge)
        );
        assert_eq!((d.mag_filter, d.min_filter), (wgpu::FilterMode::Nearest, wgpu::FilterMode::Linear));
        // Level 0 only, yet minified samples (0 < λ ≤ 0.25) still take the min filter.
        assert_eq!((d.mipmap_filter, d.lod_max_clamp), (wgpu::MipmapFilterMode::Nearest, 0.25));
        let d = sampler_descriptor(&Sampler::default());
        assert_eq!((d.address_mode_u, d.mipmap_filter), (wgpu::AddressMode::Repeat, wgpu::MipmapFilterMode::Linear));
        assert!(d.lod_max_clamp >= 14.0, "every level of the largest texture is reachable");
    }
}
