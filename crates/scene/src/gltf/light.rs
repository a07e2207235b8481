//! `KHR_lights_punctual` → [`Light`].
//!
//! # Mapping
//! - Colour: linear RGB, as the extension defines it; `l_d = l_s = color · intensity`, `l_a = 0`.
//! - Units: the extension gives point and spot intensities in candela (lm/sr) and directional
//!   intensities in lux (lm/m²), with one scene unit = one metre. kappa's intensities are
//!   unitless multipliers of the colour; the value is used **as is**, so that a point light of
//!   `I` candela at distance `d` (with the inverse-square falloff below) gives
//!   `l_d = color · I / d²`, the illuminance in lux, and a directional light of `E` lux gives
//!   `l_d = color · E`. With the material's `m_d` as albedo-like reflectance, 1 lux onto a
//!   white Lambert surface at normal incidence gives a pixel value of 1 (no π, no exposure).
//! - Position: the node's origin; direction: the node's −Z axis (both through the node's
//!   world transform).
//! - Range: given → [`Attenuation::Range`] (`clamp(1 − (d/r)⁴, 0, 1) / d²`); absent → the
//!   light is infinite with the extension's plain inverse-square falloff,
//!   [`Attenuation::Classic`] `{0, 0, 1}`, i.e. `1/d²`.
//! - Spot cone: `innerConeAngle` and `outerConeAngle` (radians, defaults 0 and π/4) →
//!   [`Cone::Smooth`] in degrees, which is exactly the extension's smooth falloff.

use glam::Vec3;
use gltf::khr_lights_punctual::{Kind, Light as KhrLight};
use lighting_math::{Attenuation, Cone, Light};

/// Maps one KHR light in node space (origin, −Z); errors say which value is invalid.
pub fn map(l: &KhrLight) -> Result<Light, String> {
    let color = Vec3::from(l.color());
    let intensity = l.intensity();
    let attenuation = match l.range() {
        Some(range) => Attenuation::Range { range },
        None => Attenuation::Classic { constant: 0.0, linear: 0.0, quadratic: 1.0 },
    };
    let light = match l.kind() {
        Kind::Directional => Light::directional(Vec3::NEG_Z, color, intensity),
        Kind::Point => Light::point(Vec3::ZERO, color, intensity).with_attenuation(attenuation),
        Kind::Spot { inner_cone_angle, outer_cone_angle } => {
            Light::spot(Vec3::ZERO, Vec3::NEG_Z, color, intensity).with_attenuation(attenuation).with_cone(
                Cone::Smooth { inner_deg: inner_cone_angle.to_degrees(), outer_deg: outer_cone_angle.to_degrees() },
            )
        }
    };
    if !intensity.is_finite() || intensity < 0.0 {
        return Err(format!("intensity {intensity} must be finite and ≥ 0"));
    }
    light.validate().map_err(|e| e.to_string())?;
    Ok(light)
}
