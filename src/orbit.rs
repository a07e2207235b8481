//! A camera that orbits a target: rotate with the left mouse button, pan with the right or
//! middle one, zoom with the wheel (the viewer's controls; any game loop can use it).

use crate::input::Input;
use material::Camera;
use scene::glam::{Vec2, Vec3};

/// A camera on a sphere around `target`: `yaw` around +Y and `pitch` above the horizon (radians),
/// at `distance`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Orbit {
    /// The point looked at.
    pub target: Vec3,
    /// Distance from the target to the eye (> 0).
    pub distance: f32,
    /// Angle around +Y, radians (0: the eye on +Z of the target).
    pub yaw: f32,
    /// Angle above the horizontal plane, radians, within ±89°.
    pub pitch: f32,
    /// The lens and clip planes of the camera it came from (near and far follow the zoom).
    pub lens: Camera,
}

/// Radians per pixel of drag.
const ROTATE: f32 = 0.01;
/// Zoom factor per wheel line.
const ZOOM: f32 = 0.9;
const MAX_PITCH: f32 = 89.0 * std::f32::consts::PI / 180.0;

impl Orbit {
    /// The orbit through `camera`'s eye around its target.
    pub fn from_camera(camera: &Camera) -> Orbit {
        let offset = camera.eye - camera.target;
        let distance = offset.length();
        let (distance, dir) =
            if distance.is_finite() && distance > 0.0 { (distance, offset / distance) } else { (1.0, Vec3::Z) };
        Orbit {
            target: camera.target,
            distance,
            yaw: dir.x.atan2(dir.z),
            pitch: dir.y.clamp(-1.0, 1.0).asin().clamp(-MAX_PITCH, MAX_PITCH),
            lens: *camera,
        }
    }

    /// The camera: eye on the orbit, looking at the target, +Y up; the near and far planes
    /// scaled with the distance (as the original camera's were to its own distance).
    pub fn camera(&self) -> Camera {
        let dir = Vec3::new(self.pitch.cos() * self.yaw.sin(), self.pitch.sin(), self.pitch.cos() * self.yaw.cos());
        let original = (self.lens.eye - self.lens.target).length();
        let scale = if original.is_finite() && original > 0.0 { self.distance / original } else { 1.0 };
        Camera {
            eye: self.target + dir * self.distance,
            target: self.target,
            up: Vec3::Y,
            near: self.lens.near * scale,
            far: self.lens.far * scale,
            ..self.lens
        }
    }

    /// Applies a frame's mouse input: drag rotates, pan moves the target in the view plane
    /// (by as much as the point under the cursor moves), scroll zooms. True when it moved.
    pub fn apply(&mut self, input: &Input) -> bool {
        let moved = input.drag != Vec2::ZERO || input.pan != Vec2::ZERO || input.scroll != 0.0;
        self.yaw -= input.drag.x * ROTATE;
        self.pitch = (self.pitch + input.drag.y * ROTATE).clamp(-MAX_PITCH, MAX_PITCH);
        if input.pan != Vec2::ZERO {
            let cam = self.camera();
            let forward = (cam.target - cam.eye).normalize_or_zero();
            let right = forward.cross(Vec3::Y).normalize_or_zero();
            let up = right.cross(forward);
            let height = input.size.1.max(1) as f32;
            let per_pixel = 2.0 * self.distance * (self.lens.fov_y_deg.to_radians() * 0.5).tan() / height;
            self.target += (-right * input.pan.x + up * input.pan.y) * per_pixel;
        }
        self.distance = (self.distance * ZOOM.powf(input.scroll)).clamp(1e-4, 1e7);
        moved
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn an_orbit_reproduces_its_camera_and_follows_the_mouse() {
        let cam = Camera { eye: Vec3::new(3.0, 2.0, 4.0), target: Vec3::new(0.0, 1.0, 0.0), ..Camera::default() };
        let mut o = Orbit::from_camera(&cam);
        assert!(close(o.camera().eye, cam.eye) && close(o.camera().target, cam.target));
        // Scroll one line in: 10 % closer, the same direction.
        let mut input = Input::new(0, 0.0, 0.0, (100, 100));
        input.scroll = 1.0;
        assert!(o.apply(&input));
        let d = (o.camera().eye - cam.target).length();
        assert!((d - 0.9 * (cam.eye - cam.target).length()).abs() < 1e-4);
        // Drag right: the eye swings around +Y, the height stays.
        let mut input = Input::new(1, 0.0, 0.0, (100, 100));
        input.drag = Vec2::new(50.0, 0.0);
        let before = o.camera().eye;
        o.apply(&input);
        let after = o.camera().eye;
        assert!((after.y - before.y).abs() < 1e-4 && !close(after, before));
        // Pitch never flips over the pole.
        input.drag = Vec2::new(0.0, 1e6);
        o.apply(&input);
        assert!(o.pitch <= MAX_PITCH && o.camera().eye.y > cam.target.y);
        // Pan moves the target and the eye together.
        let (t0, e0) = (o.camera().target, o.camera().eye);
        let mut input = Input::new(2, 0.0, 0.0, (100, 100));
        input.pan = Vec2::new(10.0, 0.0);
        o.apply(&input);
        assert!(close(o.camera().eye - o.camera().target, e0 - t0) && !close(o.camera().target, t0));
        assert!(!o.apply(&Input::new(3, 0.0, 0.0, (100, 100))), "no input, no motion");
    }
}
