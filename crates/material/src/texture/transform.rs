//! `KHR_texture_transform`: an offset, a rotation and a scale of texture coordinates.

use glam::{Mat3, Vec2};

/// A texture-coordinate transform, as `KHR_texture_transform` defines it:
/// `uv' = T(offset) · R(rotation) · S(scale) · uv`, with the rotation matrix
/// `[[cos r, sin r], [−sin r, cos r]]` (rows), a rotation counter-clockwise in the image as
/// glTF draws it (v down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Added last.
    pub offset: Vec2,
    /// Radians.
    pub rotation: f32,
    /// Applied first.
    pub scale: Vec2,
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform::IDENTITY
    }
}

impl UvTransform {
    /// No change.
    pub const IDENTITY: UvTransform = UvTransform { offset: Vec2::ZERO, rotation: 0.0, scale: Vec2::ONE };

    /// True when it changes nothing.
    pub fn is_identity(&self) -> bool {
        *self == UvTransform::IDENTITY
    }

    /// The 3×3 matrix (column vectors, homogeneous uv).
    pub fn matrix(&self) -> Mat3 {
        let (s, c) = self.rotation.sin_cos();
        // Columns of T·R·S: R's columns are (cos, −sin) and (sin, cos).
        Mat3::from_cols(
            glam::Vec3::new(c * self.scale.x, -s * self.scale.x, 0.0),
            glam::Vec3::new(s * self.scale.y, c * self.scale.y, 0.0),
            glam::Vec3::new(self.offset.x, self.offset.y, 1.0),
        )
    }

    /// The transformed coordinates.
    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.matrix().transform_point2(uv)
    }

    /// The linear part applied to a derivative (no offset).
    #[inline]
    pub fn apply_vector(&self, d: Vec2) -> Vec2 {
        self.matrix().transform_vector2(d)
    }
}
