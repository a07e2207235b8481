//! The backend-neutral frame: everything a backend needs to draw one image.
//!
//! A [`Frame`] is built by the `scene` crate's lighting system (or by hand) and consumed as is
//! by every backend (`raster-cpu`, `render-wgpu`), which know nothing of hecs or glTF.
//!
//! # Conventions
//! - World space is right-handed, +Y up; the camera looks down its −Z axis (glTF conventions).
//! - Column vectors: a point transforms as `M · p`. [`Draw::transform`] maps model to world
//!   space; normals use its inverse transpose ([`Draw::normal_matrix`]).
//! - Clip space is wgpu's: x, y in [−w, w], depth z in [0, w] (0 at the near plane);
//!   [`Camera::projection`] builds it.
//! - Screen space: pixel (0, 0) is the top-left pixel, pixel centres are at half-integers,
//!   coverage follows the top-left fill rule; counter-clockwise on screen is front-facing.
//! - Both backends render in [`EyeSpace`]: world space moved so that the camera's eye is at the
//!   origin, translations and light positions subtracted in `f64`, so that scenes far from the
//!   world origin keep `f32` precision. The `scene` crate gathers frames already in eye space
//!   ([`Frame::origin`] is then the eye's world position).
//! - Flat shading lights each triangle once, with its face normal (from its world-space
//!   vertices, following the winding) at its centroid; both backends use this colour for every
//!   pixel of the triangle (no provoking vertex is involved).

mod camera;
mod draw;
mod encoding;
mod eye_space;
mod mesh;
mod output;
mod rendered;
mod shading;

pub use camera::{Camera, CameraError};
pub use draw::Draw;
pub use encoding::{Encoding, linear_to_srgb};
pub use eye_space::EyeSpace;
pub use mesh::{Mesh, MeshError};
pub use output::{Extras, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, Output, OutputError};
pub use rendered::Rendered;
pub use shading::ShadingMode;

use lighting_math::{Light, LightingOptions};

/// Everything a backend needs to draw one image.
#[derive(Clone, Debug, Default)]
pub struct Frame {
    /// The camera.
    pub camera: Camera,
    /// Image size, background, encoding.
    pub output: Output,
    /// The reflection model's options (Phong/Blinn, viewer, two-sided, global ambient, terms).
    pub lighting: LightingOptions,
    /// Skip triangles whose screen winding is clockwise.
    pub cull_back_faces: bool,
    /// Lights in world space.
    pub lights: Vec<Light>,
    /// What to draw.
    pub draws: Vec<Draw>,
    /// Where the frame's origin lies in the world of the program that built it: world
    /// coordinates are the frame's plus `origin`. Zero for a frame built in world space; the
    /// `scene` crate gathers frames in eye space (camera eye at the frame's origin) and sets it
    /// to the eye's world position, in `f64`. The backends do not read it (lighting and
    /// projection depend only on positions relative to one another).
    pub origin: glam::DVec3,
}

impl Frame {
    /// A point of the frame in the world of the program that built it (`origin + p`, rounded
    /// to `f32`; see [`Frame::origin`]).
    pub fn world_point(&self, p: glam::Vec3) -> glam::Vec3 {
        (self.origin + p.as_dvec3()).as_vec3()
    }

    /// The camera in the world of the program that built the frame (its eye and target moved
    /// by [`Frame::origin`]).
    pub fn world_camera(&self) -> Camera {
        Camera { eye: self.world_point(self.camera.eye), target: self.world_point(self.camera.target), ..self.camera }
    }

    /// The total number of triangles over all draws.
    pub fn triangle_count(&self) -> usize {
        self.draws.iter().map(|d| d.mesh.triangle_count()).sum()
    }
}
