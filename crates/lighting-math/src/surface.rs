//! The material colours at a shaded point.

use glam::Vec3;

/// The material colours at a surface point: m_a, m_d, m_s, m_e (linear RGB) and shininess σ.
///
/// This is the raw input of the equation; the `material` crate validates it and names presets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Surface {
    /// m_a, the ambient reflectance.
    pub ambient: Vec3,
    /// m_d, the diffuse reflectance.
    pub diffuse: Vec3,
    /// m_s, the specular reflectance.
    pub specular: Vec3,
    /// m_e, the emitted colour.
    pub emissive: Vec3,
    /// σ, the specular exponent (≥ 0; `0^0 = 1`).
    pub shininess: f32,
}

impl Default for Surface {
    /// The scene-file default material: diffuse and ambient 0.8 grey, no specular, σ = 32.
    fn default() -> Self {
        Surface {
            ambient: Vec3::splat(0.8),
            diffuse: Vec3::splat(0.8),
            specular: Vec3::ZERO,
            emissive: Vec3::ZERO,
            shininess: 32.0,
        }
    }
}

impl Surface {
    /// The same surface with its diffuse colour modulated by `tint` (for example a vertex colour).
    pub fn tinted(mut self, tint: Vec3) -> Surface {
        self.diffuse *= tint;
        self
    }
}
