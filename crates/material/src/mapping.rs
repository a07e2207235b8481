//! From glTF metallic-roughness to a Phong material, and between Phong and Blinn exponents.
//!
//! # The metallic-roughness mapping
//! With base colour `c` (linear RGB; alpha ignored), metallic `m`, roughness `r` (both in
//! [0, 1]) and emissive `e`:
//!
//! | Phong | from glTF | why |
//! |---|---|---|
//! | m_d | `c·(1 − m)` | metals have no diffuse lobe |
//! | m_a | `c` | the base colour, for metals too: ambient light shows a metal's colour (with `m_d = 0` it would show nothing but highlights) |
//! | m_s | `0.04·(1 − m) + c·m` | the specular colour at normal incidence (F0) of the glTF BRDF |
//! | σ (Blinn) | `−2·ln 2 / ln(1 − k)`, `k = (√2 − 1)·α²/(1 − α²)`, `α = max(r², 10⁻³)`; 0 where `k ≥ 1` (r ≳ 0.917); at most 10⁶ | the Blinn lobe `(N·H)^σ` as wide at half maximum as the GGX lobe of the glTF BRDF |
//! | m_e | `e` | emission passes through |
//!
//! glTF's BRDF uses the GGX (Trowbridge–Reitz) distribution `D(θ_h) ∝ α²/(cos²θ_h·(α² − 1) + 1)²`
//! with `α = r²`. It falls to half its peak where `cos²θ_h = 1 − k`; the Blinn exponent with
//! `cos^σ θ_h = 1/2` there is the σ above (≈ 3.35/α² for smooth surfaces). Beyond
//! `α² = 1/√2` the GGX lobe never falls to half over the hemisphere, and σ is 0. (The
//! often-quoted `2/α² − 2` of Walter et al. 2007 matches the *Beckmann* distribution, whose
//! lobe is about 1.3× wider than GGX's at the same α.) The tests measure both widths.
//!
//! The exponent is for the Blinn model (the scene-file default); use [`phong_from_blinn`] for
//! Phong specular.
//!
//! # Phong and Blinn exponents
//! Near the highlight, with φ the angle between R and E, `(R·E)^σ ≈ exp(−σφ²/2)`; with the
//! viewer in the plane of L and N, the angle between N and H is φ/2, so
//! `(N·H)^σ' ≈ exp(−σ'φ²/8)`. The two highlights have the same width when `σ' = 4σ`:
//! [`blinn_from_phong`] and [`phong_from_blinn`]. The tests measure the highlights' widths: in
//! the plane of incidence they agree within 1.1% at σ = 8 and 0.01% at σ = 1000; across that
//! plane, Blinn's highlight is narrower by the factor cos(incidence) (0.5 at 60°), which no
//! single exponent can match.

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

/// The Blinn exponent for a perceptual roughness in [0, 1]: the lobe `(N·H)^σ` with the full
/// width at half maximum of glTF's GGX lobe (see the module docs). Decreasing in roughness,
/// from [`MAX_MAPPED_SHININESS`] at 0 to 0 from about 0.917 on; NaN maps to 0.
pub fn blinn_shininess_from_roughness(roughness: f32) -> f32 {
    let r = (roughness as f64).clamp(0.0, 1.0);
    if r.is_nan() {
        return 0.0;
    }
    let a2 = (r * r).max(1e-3).powi(2);
    if a2 >= core::f64::consts::FRAC_1_SQRT_2 {
        return 0.0;
    }
    let k = (core::f64::consts::SQRT_2 - 1.0) * a2 / (1.0 - a2);
    let sigma = -2.0 * core::f64::consts::LN_2 / (-k).ln_1p();
    (sigma as f32).clamp(0.0, MAX_MAPPED_SHININESS)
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
            ambient: mr.base_color,
            diffuse,
            specular,
            emissive: mr.emissive,
            shininess: blinn_shininess_from_roughness(r),
        })
    }
}
