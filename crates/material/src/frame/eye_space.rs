//! World space moved to the camera's eye: the frame's transforms and light positions
//! re-expressed relative to the eye, composed in `f64`, before the backends work in `f32`.
//!
//! In `f32` a coordinate near 10⁷ is only known to within 1 unit, so a pipeline that forms
//! world-space vertices or `view · model` in `f32` turns a unit sphere 10⁷ units from the
//! origin into noise. Lighting depends only on differences of positions and the projection only
//! on positions relative to the eye, so both backends render in this eye space instead: the eye
//! at the origin, and every translation and light position less the eye, subtracted in `f64`
//! (one rounding to `f32` at the end), so that far from the origin the picture is the one at the
//! origin.

use super::Camera;
use glam::{DMat4, DVec3, DVec4, Mat4, Vec3};
use lighting_math::{Light, LightKind};

/// The translation from world space to eye space (the eye at the origin).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EyeSpace {
    /// The eye, in world space.
    pub origin: DVec3,
}

impl EyeSpace {
    /// The eye space of `camera`.
    pub fn of(camera: &Camera) -> EyeSpace {
        EyeSpace { origin: camera.eye.as_dvec3() }
    }

    /// A world point in eye space.
    pub fn point(&self, p: Vec3) -> Vec3 {
        (p.as_dvec3() - self.origin).as_vec3()
    }

    /// A camera in this space: its eye and target less the origin (for the camera the space
    /// was made [`of`](EyeSpace::of), the eye lands at the origin).
    pub fn camera(&self, camera: &Camera) -> Camera {
        Camera { eye: self.point(camera.eye), target: self.point(camera.target), ..*camera }
    }

    /// Model to eye space: `translate(−eye) · transform`, composed in `f64`.
    pub fn transform(&self, transform: Mat4) -> Mat4 {
        let mut m = transform.as_dmat4();
        m.w_axis -= DVec4::from((self.origin, 0.0)) * m.w_axis.w;
        m.as_mat4()
    }

    /// An `f64` model-to-world matrix in eye space, rounded to `f32` once.
    pub fn transform_f64(&self, transform: DMat4) -> Mat4 {
        (DMat4::from_translation(-self.origin) * transform).as_mat4()
    }

    /// A light in eye space (point and spot lights move; directions do not).
    pub fn light(&self, light: &Light) -> Light {
        let kind = match light.kind {
            LightKind::Point { position, attenuation } => {
                LightKind::Point { position: self.point(position), attenuation }
            }
            LightKind::Spot { position, direction, attenuation, cone } => {
                LightKind::Spot { position: self.point(position), direction, attenuation, cone }
            }
            other => other,
        };
        Light { kind, ..*light }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_translations_are_subtracted_before_rounding() {
        let eye = Vec3::new(1.0e7, 0.0, 1.0e7 + 4.0);
        let space = EyeSpace::of(&Camera { eye, target: Vec3::new(1.0e7, 0.0, 1.0e7), ..Camera::default() });
        let model = Mat4::from_translation(Vec3::new(1.0e7, 0.0, 1.0e7));
        let m = space.transform(model);
        assert_eq!(m.w_axis, glam::Vec4::new(0.0, 0.0, -4.0, 1.0));
        assert_eq!(space.camera(&Camera { eye, ..Camera::default() }).eye, Vec3::ZERO);
        // In f32 the same product would be off by up to a unit: the eye-space one is exact.
        let p = m.transform_point3(Vec3::new(0.3, 0.2, 0.1));
        assert!((p - Vec3::new(0.3, 0.2, -3.9)).abs().max_element() < 1e-6, "{p}");
        let l = space.light(&Light::point(Vec3::new(1.0e7 + 2.0, 3.0, 1.0e7 + 4.0), Vec3::ONE, 1.0));
        assert_eq!(l.position(), Some(Vec3::new(2.0, 3.0, 0.0)));
        let d = DMat4::from_translation(DVec3::new(1.0e7 + 0.25, 0.0, 1.0e7 + 0.5));
        let f = EyeSpace { origin: DVec3::new(1.0e7, 0.0, 1.0e7 + 4.25) }.transform_f64(d);
        assert_eq!(f.w_axis.truncate(), Vec3::new(0.25, 0.0, -3.75));
    }
}
