//! The perspective camera and its validation.

use glam::{Mat4, Vec3};
use lighting_math::Eye;

/// A perspective camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// Camera position.
    pub eye: Vec3,
    /// Point looked at.
    pub target: Vec3,
    /// Up hint.
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
    /// Near clip distance (> 0).
    pub near: f32,
    /// Far clip distance (> near).
    pub far: f32,
}

impl Default for Camera {
    /// The scene-file defaults, with the eye at (0, 0, 5).
    fn default() -> Self {
        Camera {
            eye: Vec3::new(0.0, 0.0, 5.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_y_deg: 45.0,
            near: 0.1,
            far: 100.0,
        }
    }
}

/// Why a camera cannot build a finite projection: which field, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("camera {field}: {reason}")]
pub struct CameraError {
    /// The camera field at fault (`eye`, `target`, `up`, `near`, `far`, `fov_y_deg`).
    pub field: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

impl Camera {
    /// Checks that the camera builds a finite projection: finite eye, target and up,
    /// `0 < near < far` (both finite) and a field of view in (0°, 180°). Both backends refuse
    /// a frame whose camera fails this.
    pub fn validate(&self) -> Result<(), CameraError> {
        let err = |field: &'static str, reason: String| Err(CameraError { field, reason });
        for (field, v) in [("eye", self.eye), ("target", self.target), ("up", self.up)] {
            if !v.is_finite() {
                return err(field, format!("{v} is not finite"));
            }
        }
        if !(self.near.is_finite() && self.near > 0.0) {
            return err("near", format!("{} must be finite and > 0", self.near));
        }
        if !(self.far.is_finite() && self.far > self.near) {
            return err("far", format!("{} must be finite and > near ({})", self.far, self.near));
        }
        if !(self.fov_y_deg.is_finite() && self.fov_y_deg > 0.0 && self.fov_y_deg < 180.0) {
            return err("fov_y_deg", format!("{} must be in (0, 180) degrees", self.fov_y_deg));
        }
        Ok(())
    }

    /// World to view space (right-handed, looking down −Z). When `up` is parallel to the view
    /// direction, another up axis is picked so the matrix stays finite.
    pub fn view(&self) -> Mat4 {
        let dir = (self.target - self.eye).try_normalize().unwrap_or(Vec3::NEG_Z);
        let up = if self.up.cross(dir).length_squared() > 1e-12 {
            self.up
        } else if dir.cross(Vec3::Y).length_squared() > 1e-12 {
            Vec3::Y
        } else {
            Vec3::Z
        };
        Mat4::look_to_rh(self.eye, dir, up)
    }

    /// View to clip space, depth in [0, 1] (wgpu's convention).
    pub fn projection(&self, aspect: f32) -> Mat4 {
        Mat4::perspective_rh(self.fov_y_deg.to_radians(), aspect, self.near, self.far)
    }

    /// World to clip space.
    pub fn view_projection(&self, aspect: f32) -> Mat4 {
        self.projection(aspect) * self.view()
    }

    /// The camera's backward axis (from the target towards the eye), unit length.
    pub fn backward(&self) -> Vec3 {
        (self.eye - self.target).try_normalize().unwrap_or(Vec3::Z)
    }

    /// The eye for the lighting equation.
    pub fn lighting_eye(&self) -> Eye {
        Eye { position: self.eye, backward: self.backward() }
    }
}
