//! The textures a draw binds, and how each reads its mesh.

use super::{Sampler, Texture, UvTransform};
use glam::Vec2;
use std::sync::Arc;

/// One texture as a material uses it: the image, its sampler, which texture-coordinate set of
/// the mesh it reads (`0`: [`Mesh::uv0`](crate::Mesh::uv0), `1`: [`Mesh::uv1`](crate::Mesh::uv1)),
/// and the transform applied to those coordinates.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureRef {
    /// The texture, shared between draws.
    pub texture: Arc<Texture>,
    /// How it is read.
    pub sampler: Sampler,
    /// The texture-coordinate set: 0 or 1 (any other reads set 0).
    pub texcoord: u32,
    /// `KHR_texture_transform`.
    pub transform: UvTransform,
}

impl TextureRef {
    /// A texture read with the default sampler from set 0, untransformed.
    pub fn new(texture: Arc<Texture>) -> TextureRef {
        TextureRef { texture, sampler: Sampler::default(), texcoord: 0, transform: UvTransform::IDENTITY }
    }

    /// The texture's level-0 size in texels, as a vector (for [`super::level_of_detail`]).
    pub fn size(&self) -> Vec2 {
        Vec2::new(self.texture.width() as f32, self.texture.height() as f32)
    }
}

/// A tangent-space normal map: N = normalize(T·x·s + B·y·s + N·z) with (x, y, z) = 2·texel − 1,
/// `s` the scale, and B = w · sign(det M) · (N × T) from the mesh's tangent (xyz, w) moved to
/// world space by the model matrix M (a mirroring M turns the handedness over). A two-sided back
/// face is lit with the mapped normal turned over.
#[derive(Clone, Debug, PartialEq)]
pub struct NormalMap {
    /// The map (a [`super::ColorSpace::Linear`] texture).
    pub texture: TextureRef,
    /// glTF's `normalTexture.scale`: scales x and y.
    pub scale: f32,
}

/// The textures of one draw. Every texture is optional; a draw without any
/// ([`Textures::is_empty`]) is shaded exactly as before textures existed, at no extra cost.
///
/// Per pixel (before lighting): `m_d ← m_d · vertex colour · base.rgb`, `m_a ← m_a · vertex
/// colour · base.rgb` when there is a base texture and [`Textures::ambient_from_base`] (the
/// vertex colour scales the base colour, which m_a then follows; otherwise m_a is left as set, as
/// in untextured draws, where vertex colours scale m_d only), `m_e ← m_e · emissive.rgb`, and a normal map
/// replaces the interpolated normal (per-pixel shading only: Gouraud and flat shading light
/// vertices and faces, where a map has no meaning). Gouraud shading lights each vertex with the
/// untextured material, split into the part the texture scales and the rest, interpolates both
/// and multiplies the first by the texture per pixel, so texture detail is kept between
/// vertices; flat shading does the same with its one colour per triangle.
#[derive(Clone, Debug, PartialEq)]
pub struct Textures {
    /// The base colour texture (sRGB): scales m_d, and m_a when `ambient_from_base`.
    pub base: Option<TextureRef>,
    /// The emissive texture (sRGB): scales m_e.
    pub emissive: Option<TextureRef>,
    /// The normal map (per-pixel shading).
    pub normal: Option<NormalMap>,
    /// glTF's `alphaMode: MASK`: pixels whose alpha (`base_alpha` times the base texture's
    /// alpha) is below the cutoff are not drawn (no colour, no depth). `None`: opaque, alpha
    /// ignored.
    pub alpha_cutoff: Option<f32>,
    /// The base colour factor's alpha.
    pub base_alpha: f32,
    /// m_a follows the base colour, texture and vertex colour (glTF materials, and scene-file
    /// materials that do not set `ambient`); `false` keeps m_a as set. Read only with a base
    /// texture.
    pub ambient_from_base: bool,
}

impl Default for Textures {
    fn default() -> Self {
        Textures::NONE
    }
}

impl Textures {
    /// No texture, opaque.
    pub const NONE: Textures = Textures {
        base: None,
        emissive: None,
        normal: None,
        alpha_cutoff: None,
        base_alpha: 1.0,
        ambient_from_base: true,
    };

    /// True when the draw binds no texture and cuts nothing.
    pub fn is_empty(&self) -> bool {
        self.base.is_none() && self.emissive.is_none() && self.normal.is_none() && self.alpha_cutoff.is_none()
    }

    /// The texture-coordinate sets the textures read (bit 0: set 0, bit 1: set 1).
    pub fn texcoord_sets(&self) -> u32 {
        let set = |t: Option<&TextureRef>| t.map_or(0, |t| if t.texcoord == 1 { 2 } else { 1 });
        set(self.base.as_ref()) | set(self.emissive.as_ref()) | set(self.normal.as_ref().map(|n| &n.texture))
    }
}
