//! What the pipeline knows about each draw of a frame, decided once per draw and frame.

use lighting_math::Surface;
use material::{Draw, ShadingMode};

/// What the pipeline knows about a draw.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DrawInfo {
    /// Index in the frame's draws.
    pub index: u32,
    /// Material colours.
    pub surface: Surface,
    /// Shading mode.
    pub mode: ShadingMode,
    /// Negative determinant: screen winding is swapped.
    pub mirrored: bool,
    /// The mesh has vertex colours.
    pub has_tint: bool,
    /// The mesh is valid (invalid draws are skipped).
    pub valid: bool,
    /// The draw's first vertex in the frame's vertex buffers.
    pub base: u32,
    /// What its textures ask of the pipeline.
    pub tex: TexFlags,
}

/// What a draw's textures ask of the pipeline, decided once per draw and frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct TexFlags {
    /// Shading reads a texture: the textured paths of every stage.
    pub shade: bool,
    /// A base colour texture.
    pub base: bool,
    /// m_a follows the base texture (a base texture and `ambient_from_base`).
    pub ambient: bool,
    /// An emissive texture.
    pub emissive: bool,
    /// A normal map in use (per-pixel shading, and the mesh has tangents).
    pub normal: bool,
    /// Alpha tested per pixel in the depth resolve (a cutoff and a base texture).
    pub mask: bool,
    /// Not drawn at all (a cutoff above `base_alpha`, no base texture).
    pub cut: bool,
}

impl TexFlags {
    /// The flags of `draw`.
    pub fn of(draw: &Draw) -> TexFlags {
        let t = &draw.textures;
        let base = t.base.is_some();
        let emissive = t.emissive.is_some();
        let normal = t.normal.is_some() && draw.shading == ShadingMode::Phong && draw.mesh.tangents.is_some();
        let (mask, cut) = match t.alpha_cutoff {
            Some(_) if base => (true, false),
            Some(c) => (false, t.base_alpha < c),
            None => (false, false),
        };
        TexFlags {
            shade: base || emissive || normal,
            base,
            ambient: base && t.ambient_from_base,
            emissive,
            normal,
            mask,
            cut,
        }
    }
}
