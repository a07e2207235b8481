//! The validated Phong material.

use glam::Vec3;
use lighting_math::Surface;

/// Why a material is not valid: which field, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("material field `{field}`: {reason}")]
pub struct MaterialError {
    /// The field at fault: `ambient`, `diffuse`, `specular`, `emissive`, `shininess`, or a glTF
    /// field of the metallic-roughness mapping.
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

/// A Phong material: ambient, diffuse, specular and emissive colours (linear RGB, each
/// component finite and ≥ 0) and shininess σ (finite, ≥ 0, any magnitude).
///
/// Built only through validating constructors, so a `Material` is always usable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    pub(crate) surface: Surface,
}

impl Default for Material {
    /// The scene-file default: diffuse = ambient = 0.8 grey, no specular, σ = 32.
    fn default() -> Self {
        Material { surface: Surface::default() }
    }
}

fn check_color(field: &'static str, c: Vec3) -> Result<(), MaterialError> {
    if !c.is_finite() {
        return Err(MaterialError { field, reason: format!("{c} is not finite") });
    }
    if c.min_element() < 0.0 {
        return Err(MaterialError { field, reason: format!("{c} has a negative component") });
    }
    Ok(())
}

impl Material {
    /// A material from m_a, m_d, m_s, m_e and σ; errors name the first invalid field.
    pub fn new(
        ambient: Vec3,
        diffuse: Vec3,
        specular: Vec3,
        emissive: Vec3,
        shininess: f32,
    ) -> Result<Material, MaterialError> {
        Material::from_surface(Surface { ambient, diffuse, specular, emissive, shininess })
    }

    /// Validates raw material colours.
    pub fn from_surface(surface: Surface) -> Result<Material, MaterialError> {
        check_color("ambient", surface.ambient)?;
        check_color("diffuse", surface.diffuse)?;
        check_color("specular", surface.specular)?;
        check_color("emissive", surface.emissive)?;
        let s = surface.shininess;
        if !s.is_finite() || s < 0.0 {
            return Err(MaterialError { field: "shininess", reason: format!("{s} must be finite and ≥ 0") });
        }
        Ok(Material { surface })
    }

    /// The colours as the lighting equation takes them.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }
    /// m_a.
    pub fn ambient(&self) -> Vec3 {
        self.surface.ambient
    }
    /// m_d.
    pub fn diffuse(&self) -> Vec3 {
        self.surface.diffuse
    }
    /// m_s.
    pub fn specular(&self) -> Vec3 {
        self.surface.specular
    }
    /// m_e.
    pub fn emissive(&self) -> Vec3 {
        self.surface.emissive
    }
    /// σ.
    pub fn shininess(&self) -> f32 {
        self.surface.shininess
    }

    /// The same material with another ambient colour.
    pub fn with_ambient(self, c: Vec3) -> Result<Material, MaterialError> {
        Material::from_surface(Surface { ambient: c, ..self.surface })
    }
    /// The same material with another diffuse colour.
    pub fn with_diffuse(self, c: Vec3) -> Result<Material, MaterialError> {
        Material::from_surface(Surface { diffuse: c, ..self.surface })
    }
    /// The same material with another specular colour.
    pub fn with_specular(self, c: Vec3) -> Result<Material, MaterialError> {
        Material::from_surface(Surface { specular: c, ..self.surface })
    }
    /// The same material with another emissive colour.
    pub fn with_emissive(self, c: Vec3) -> Result<Material, MaterialError> {
        Material::from_surface(Surface { emissive: c, ..self.surface })
    }
    /// The same material with another shininess.
    pub fn with_shininess(self, s: f32) -> Result<Material, MaterialError> {
        Material::from_surface(Surface { shininess: s, ..self.surface })
    }
}
