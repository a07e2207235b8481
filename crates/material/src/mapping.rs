//! From glTF metallic-roughness to a Phong material, and between Phong and Blinn exponents.
//!
//! # The metallic-roughness mapping
//! With base colour `c` (linear RGB; alpha ignored), metallic `m`, roughness `r` (both in
//! [0, 1]) and emissive `e`:
//!
//! | Phong | from glTF | why |
//! |---|---|---|
//! | m_d | `c·(1 − m)` | metals have no diffuse lobe |
//! | m_a | `m_d` | the scene-file convention: ambient follows diffuse |
//! | m_s | `0.04·(1 − m) + c·m` | the specular colour at normal incidence (F0) of the glTF BRDF |
//! | σ (Blinn) | `2/α² − 2`, `α = max(r², 10⁻³)`, at most 10⁶ | the Blinn exponent whose lobe matches a Beckmann distribution of width α (Walter et al. 2007) |
//! | m_e | `e` | emission passes through |
//!
//! The exponent is for the Blinn model (the scene-file default); use [`phong_from_blinn`] for
//! Phong specular.
//!
//! # Phong and Blinn exponents
//! Near the highlight, with φ the angle between R and E, `(R·E)^σ ≈ exp(−σφ²/2)`; with the
//! viewer in the plane of L and N, the angle between N and H is φ/2, so
//! `(N·H)^σ' ≈ exp(−σ'φ²/8)`. The two highlights have the same width when `σ' = 4σ`:
//! [`blinn_from_phong`] and [`phong_from_blinn`]. The tests measure the highlights' widths.

use crate::material::{Material, MaterialError};
use glam::Vec3;
use lighting_math::Surface;

/// The largest exponent the mapping produces (roughness 0).
pub const MAX_MAPPED_SHININESS: f32 = 1e6;

/// glTF 2.0 `pbrMetallicRoughness` factors and the emissive colour.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetallicRoughness {
    /// Base colour factor, linear RGB (times the vertex colour where one is used elsewhere).
    pub base_color: Vec3,
    /// Metalness in [0, 1].
    pub metallic: f32,
    /// Perceptual roughness in [0, 1].
    pub roughness: f32,
    /// Emissive factor, linear RGB (≥ 0; times `KHR_materials_emissive_strength` if given).
    pub emissive: Vec3,
}

impl Default for MetallicRoughness {
    /// The glTF defaults: white, fully metallic, fully rough, no emission.
    fn default() -> Self {
        MetallicRoughness { base_color: Vec3::ONE, metallic: 1.0, roughness: 1.0, emissive: Vec3::ZERO }
    }
}

fn unit_interval(field: &'static str, v: f32) -> Result<f32, MaterialError> {
    if v.is_finite() && (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(MaterialError { field, reason: format!("{v} is not in [0, 1]") })
    }
}

/// The Blinn exponent for a perceptual roughness in [0, 1] (see the module docs).
pub fn blinn_shininess_from_roughness(roughness: f32) -> f32 {
    let alpha = (roughness as f64 * roughness as f64).max(1e-3);
    ((2.0 / (alpha * alpha) - 2.0).max(0.0) as f32).min(MAX_MAPPED_SHININESS)
}

/// The Blinn exponent whose highlight is as wide as a Phong highlight of exponent `phong`: `4·phong`.
pub fn blinn_from_phong(phong: f32) -> f32 {
    4.0 * phong
}

/// The Phong exponent whose highlight is as wide as a Blinn highlight of exponent `blinn`: `blinn/4`.
pub fn phong_from_blinn(blinn: f32) -> f32 {
    blinn / 4.0
}

impl Material {
    /// Maps glTF metallic-roughness factors to a Phong material (see the module docs).
    pub fn from_metallic_roughness(mr: &MetallicRoughness) -> Result<Material, MaterialError> {
        for c in mr.base_color.to_array() {
            if !c.is_finite() || !(0.0..=1.0).contains(&c) {
                return Err(MaterialError {
                    field: "baseColorFactor",
                    reason: format!("{} is not in [0, 1]", mr.base_color),
                });
            }
        }
        let m = unit_interval("metallicFactor", mr.metallic)?;
        let r = unit_interval("roughnessFactor", mr.roughness)?;
        if !mr.emissive.is_finite() || mr.emissive.min_element() < 0.0 {
            return Err(MaterialError {
                field: "emissiveFactor",
                reason: format!("{} must be finite and ≥ 0", mr.emissive),
            });
        }
        let diffuse = mr.base_color * (1.0 - m);
        let specular = Vec3::splat(0.04 * (1.0 - m)) + mr.base_color * m;
        Material::from_surface(Surface {
            ambient: diffuse,
            diffuse,
            specular,
            emissive: mr.emissive,
            shininess: blinn_shininess_from_roughness(r),
        })
    }
}
