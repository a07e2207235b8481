//! The textures of a glTF material → [`material::Textures`].
//!
//! - `pbrMetallicRoughness.baseColorTexture` → [`Textures::base`] ([`ColorSpace::Srgb`]),
//!   `emissiveTexture` → [`Textures::emissive`] (sRGB), `normalTexture` (with its `scale`) →
//!   [`Textures::normal`] ([`ColorSpace::Linear`]); each with its `texCoord` set and
//!   `KHR_texture_transform` (whose `texCoord`, when given, overrides the texture's).
//! - Samplers ([`sampler_of`]): `wrapS`/`wrapT` 33071 clamp to edge, 33648 mirrored repeat,
//!   10497 repeat (the default); `magFilter` 9728 nearest, 9729 linear; `minFilter` 9728 nearest
//!   and 9729 linear (level 0 only), 9984–9987 `{NEAREST,LINEAR}_MIPMAP_{NEAREST,LINEAR}`
//!   (the first word the filter within a level, the second between levels). An undefined filter
//!   is linear, and an undefined `minFilter` trilinear; a texture without a sampler gets
//!   [`Sampler::default`].
//! - `alphaMode`: `MASK` sets [`Textures::alpha_cutoff`] to `alphaCutoff` (0.5 by default);
//!   `BLEND` is drawn opaque (noted in the report); [`Textures::base_alpha`] is the alpha of
//!   `baseColorFactor`. The metallic mapping gives m_a = base colour, so
//!   [`Textures::ambient_from_base`] is true.
//! - `metallicRoughnessTexture` and `occlusionTexture` have no place in the classic material:
//!   noted and ignored.
//!
//! Each image is decoded once per colour space ([`super::images::decode`]), and shared between
//! the materials that use it (one `Arc<Texture>`); errors name the material texture
//! (`materials[2].pbrMetallicRoughness.baseColorTexture`) and the image.

use glam::Vec2;
use gltf::Document;
use gltf::texture::{MagFilter, MinFilter, WrappingMode};
use material::Mesh;
use material::texture::{ColorSpace, Filter, NormalMap, Sampler, Texture, TextureRef, Textures, UvTransform, Wrap};
use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use super::images;
use crate::error::ErrorKind;
use crate::limits::Limits;

/// A failure: its kind, the place and the reason.
pub type KindFail = (ErrorKind, String, String);

/// The kappa sampler of a glTF sampler (see the module's table).
pub fn sampler_of(s: &gltf::texture::Sampler) -> Sampler {
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        Some(MagFilter::Linear) | None => Filter::Linear,
    };
    let (min, mipmap) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
    };
    Sampler { wrap_u: wrap(s.wrap_s()), wrap_v: wrap(s.wrap_t()), mag, min, mipmap }
}

/// `KHR_texture_transform` as read from the file.
struct Transform {
    offset: [f32; 2],
    rotation: f32,
    scale: [f32; 2],
    tex_coord: Option<u32>,
}

impl Transform {
    fn of_info(info: &gltf::texture::Info) -> Option<Transform> {
        let t = info.texture_transform()?;
        Some(Transform { offset: t.offset(), rotation: t.rotation(), scale: t.scale(), tex_coord: t.tex_coord() })
    }

    /// The gltf crate parses the extension on `textureInfo` only: on `normalTextureInfo` it is
    /// read here from the extension's JSON.
    fn of_normal(n: &gltf::material::NormalTexture) -> Result<Option<Transform>, String> {
        let Some(v) = n.extension_value("KHR_texture_transform") else { return Ok(None) };
        let t: gltf::json::extensions::texture::TextureTransform =
            gltf::json::deserialize::from_value(v.clone()).map_err(|e| format!("KHR_texture_transform: {e}"))?;
        Ok(Some(Transform { offset: t.offset.0, rotation: t.rotation.0, scale: t.scale.0, tex_coord: t.tex_coord }))
    }

    fn uv(&self) -> Result<UvTransform, String> {
        let t = UvTransform { offset: Vec2::from(self.offset), rotation: self.rotation, scale: Vec2::from(self.scale) };
        if !(t.offset.is_finite() && t.rotation.is_finite() && t.scale.is_finite()) {
            return Err("KHR_texture_transform has non-finite values".into());
        }
        Ok(t)
    }
}

/// One texture slot of a material: the texture, its set and its transform.
struct Slot<'a> {
    texture: gltf::Texture<'a>,
    tex_coord: u32,
    transform: Option<Transform>,
    place: String,
}

fn info<'d>(i: gltf::texture::Info<'d>, place: String) -> Slot<'d> {
    Slot { texture: i.texture(), tex_coord: i.tex_coord(), transform: Transform::of_info(&i), place }
}

/// Reads the textures of the materials a file's primitives use, decoding each image once per
/// colour space.
pub struct Loader<'a> {
    doc: &'a Document,
    buffers: &'a [Vec<u8>],
    dir: &'a Path,
    limits: &'a Limits,
    images: HashMap<(usize, ColorSpace), Arc<Texture>>,
    materials: HashMap<usize, Textures>,
}

impl<'a> Loader<'a> {
    /// A loader for the file `doc` whose buffers are loaded and whose folder is `dir`.
    pub fn new(doc: &'a Document, buffers: &'a [Vec<u8>], dir: &'a Path, limits: &'a Limits) -> Loader<'a> {
        Loader { doc, buffers, dir, limits, images: HashMap::new(), materials: HashMap::new() }
    }

    /// The textures of `material` (read once per material; what is ignored is noted in `notes`
    /// the first time).
    pub fn material(&mut self, m: &gltf::Material, notes: &mut Vec<String>) -> Result<Textures, KindFail> {
        let Some(index) = m.index() else { return Ok(Textures::NONE) };
        if let Some(t) = self.materials.get(&index) {
            return Ok(t.clone());
        }
        let t = self.read_material(m, index, notes)?;
        self.materials.insert(index, t.clone());
        Ok(t)
    }

    fn read_material(
        &mut self,
        m: &gltf::Material,
        index: usize,
        notes: &mut Vec<String>,
    ) -> Result<Textures, KindFail> {
        let at = |slot: &str| format!("materials[{index}].{slot}");
        let pbr = m.pbr_metallic_roughness();
        let base = match pbr.base_color_texture() {
            Some(i) => Some(self.slot(info(i, at("pbrMetallicRoughness.baseColorTexture")), ColorSpace::Srgb)?),
            None => None,
        };
        let emissive = match m.emissive_texture() {
            Some(i) => Some(self.slot(info(i, at("emissiveTexture")), ColorSpace::Srgb)?),
            None => None,
        };
        let normal = match m.normal_texture() {
            Some(n) => {
                let place = at("normalTexture");
                let transform = Transform::of_normal(&n).map_err(|r| (ErrorKind::Gltf, place.clone(), r))?;
                let slot = Slot { texture: n.texture(), tex_coord: n.tex_coord(), transform, place };
                Some(NormalMap { texture: self.slot(slot, ColorSpace::Linear)?, scale: n.scale() })
            }
            None => None,
        };
        let alpha_cutoff = alpha_cutoff(m, index, notes);
        note_unsupported(m, index, notes);
        let base_alpha = pbr.base_color_factor()[3];
        Ok(Textures { base, emissive, normal, alpha_cutoff, base_alpha, ambient_from_base: true })
    }

    fn slot(&mut self, slot: Slot<'_>, space: ColorSpace) -> Result<TextureRef, KindFail> {
        let fail = |r: String| (ErrorKind::Gltf, slot.place.clone(), r);
        let t = slot.texture.index();
        let image = self.doc.as_json().textures.get(t).map(|t| t.source.value());
        let image = image.ok_or_else(|| fail(format!("texture {t} does not exist")))?;
        let texture =
            self.image(image, space).map_err(|(k, r)| (k, slot.place.clone(), format!("textures[{t}]: {r}")))?;
        let (transform, tex_coord) = match &slot.transform {
            Some(x) => (x.uv().map_err(fail)?, x.tex_coord.unwrap_or(slot.tex_coord)),
            None => (UvTransform::IDENTITY, slot.tex_coord),
        };
        let sampler = sampler_of(&slot.texture.sampler());
        Ok(TextureRef { texture, sampler, texcoord: tex_coord, transform })
    }

    /// Image `index` decoded in `space`, once.
    fn image(&mut self, index: usize, space: ColorSpace) -> Result<Arc<Texture>, (ErrorKind, String)> {
        if let Some(t) = self.images.get(&(index, space)) {
            return Ok(t.clone());
        }
        let named = |r: String| format!("images[{index}]: {r}");
        // One byte past the limit shows a file beside the asset is over it.
        let most = self.limits.file_bytes.saturating_add(1);
        let (bytes, mime) =
            images::source(self.doc, self.buffers, self.dir, index, most).map_err(|r| (ErrorKind::Gltf, named(r)))?;
        let over = Limits::check("file_bytes", "bytes", bytes.len() as u64, self.limits.file_bytes);
        over.map_err(|r| (ErrorKind::Limit, named(r)))?;
        let texture = images::decode(&bytes, mime.as_deref(), space, self.limits).map_err(|(k, r)| (k, named(r)))?;
        let texture = Arc::new(texture);
        self.images.insert((index, space), texture.clone());
        Ok(texture)
    }
}

/// `MASK`'s cutoff (0.5 by default); `None` for `OPAQUE` and for `BLEND`, which is noted.
fn alpha_cutoff(m: &gltf::Material, index: usize, notes: &mut Vec<String>) -> Option<f32> {
    match m.alpha_mode() {
        gltf::material::AlphaMode::Mask => Some(m.alpha_cutoff().unwrap_or(0.5)),
        gltf::material::AlphaMode::Blend => {
            notes.push(format!("materials[{index}]: alphaMode BLEND is drawn opaque (no blending)"));
            None
        }
        gltf::material::AlphaMode::Opaque => None,
    }
}

/// Notes the textures of `m` that the classic material has no place for.
fn note_unsupported(m: &gltf::Material, index: usize, notes: &mut Vec<String>) {
    let pbr = m.pbr_metallic_roughness();
    for (what, present) in [
        ("pbrMetallicRoughness.metallicRoughnessTexture", pbr.metallic_roughness_texture().is_some()),
        ("occlusionTexture", m.occlusion_texture().is_some()),
    ] {
        if present {
            notes.push(format!("materials[{index}].{what}: not supported (ignored)"));
        }
    }
}

/// The name of a texture slot, for notes.
fn slot_name(which: usize) -> &'static str {
    ["baseColorTexture", "emissiveTexture", "normalTexture"][which]
}

/// Fits a primitive's textures to its mesh: a texture whose coordinate set the mesh lacks (or
/// a set above 1, which kappa does not read) is dropped and noted; a normal map on a mesh
/// without tangents gets MikkTSpace tangents ([`crate::tangents`]). `place` names the
/// primitive in the notes.
pub fn fit(mesh: Mesh, mut t: Textures, place: &str, notes: &mut Vec<String>) -> Result<(Mesh, Textures), String> {
    let readable = |r: &TextureRef| r.texcoord <= 1 && mesh.uv(r.texcoord).is_some();
    let sets = [t.base.as_ref(), t.emissive.as_ref(), t.normal.as_ref().map(|n| &n.texture)];
    let unread: Vec<(usize, u32)> =
        sets.iter().enumerate().filter_map(|(i, r)| r.filter(|r| !readable(r)).map(|r| (i, r.texcoord))).collect();
    for &(which, set) in &unread {
        notes
            .push(format!("{place}: {} reads TEXCOORD_{set}, which the primitive lacks (not drawn)", slot_name(which)));
        match which {
            0 => t.base = None,
            1 => t.emissive = None,
            _ => t.normal = None,
        }
    }
    let mesh = match &t.normal {
        Some(n) if mesh.tangents.is_none() => crate::tangents::generate(&mesh, n.texture.texcoord)?,
        _ => mesh,
    };
    Ok((mesh, t))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gltf_filter_and_wrap_maps_to_its_sampler() {
        let json = r#"{"asset":{"version":"2.0"},"samplers":[
            {},
            {"magFilter":9728,"minFilter":9728,"wrapS":33071,"wrapT":33648},
            {"magFilter":9729,"minFilter":9729,"wrapS":33648,"wrapT":10497},
            {"minFilter":9984},{"minFilter":9985},{"minFilter":9986},{"minFilter":9987}]}"#;
        let doc = gltf::Gltf::from_slice(json.as_bytes()).unwrap().document;
        let s: Vec<Sampler> = doc.samplers().map(|s| sampler_of(&s)).collect();
        use Filter::{Linear as L, Nearest as N};
        assert_eq!(s[0], Sampler::default(), "undefined: repeat, linear, trilinear");
        assert_eq!(
            s[1],
            Sampler { wrap_u: Wrap::ClampToEdge, wrap_v: Wrap::MirroredRepeat, mag: N, min: N, mipmap: None }
        );
        assert_eq!(s[2], Sampler { wrap_u: Wrap::MirroredRepeat, wrap_v: Wrap::Repeat, mag: L, min: L, mipmap: None });
        let min_mip: Vec<(Filter, Option<Filter>)> = s[3..].iter().map(|s| (s.min, s.mipmap)).collect();
        assert_eq!(min_mip, [(N, Some(N)), (L, Some(N)), (N, Some(L)), (L, Some(L))]);
        assert!(s[3..].iter().all(|s| s.mag == L && s.wrap_u == Wrap::Repeat && s.wrap_v == Wrap::Repeat));
    }
}
