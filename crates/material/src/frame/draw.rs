//! One mesh drawn with a transform, a material and a shading mode.

use super::{Mesh, ShadingMode};
use crate::material::Material;
use crate::texture::Textures;
use glam::{Mat3, Mat4};
use std::sync::Arc;

/// One mesh drawn with one transform, material and shading mode.
#[derive(Clone, Debug)]
pub struct Draw {
    /// The mesh (shared between draws).
    pub mesh: Arc<Mesh>,
    /// Model to world space.
    pub transform: Mat4,
    /// The material of every triangle.
    pub material: Material,
    /// How the draw is shaded.
    pub shading: ShadingMode,
    /// The material's textures ([`Textures::NONE`] for none).
    pub textures: Textures,
}

impl Draw {
    /// An untextured draw.
    pub fn new(mesh: Arc<Mesh>, transform: Mat4, material: Material, shading: ShadingMode) -> Draw {
        Draw { mesh, transform, material, shading, textures: Textures::NONE }
    }

    /// The normal matrix: the inverse transpose of the transform's upper 3×3 (the identity
    /// when that is singular or non-finite, so normals stay finite).
    pub fn normal_matrix(&self) -> Mat3 {
        let m = Mat3::from_mat4(self.transform);
        let det = m.determinant();
        if det.is_finite() && det != 0.0 { m.inverse().transpose() } else { Mat3::IDENTITY }
    }

    /// True when the transform mirrors (negative determinant): the backends then swap the
    /// winding so that the mesh keeps its front faces.
    pub fn mirrored(&self) -> bool {
        Mat3::from_mat4(self.transform).determinant() < 0.0
    }
}
