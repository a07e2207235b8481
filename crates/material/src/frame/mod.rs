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
//! - Flat shading lights each triangle once, with its face normal (from its world-space
//!   vertices, following the winding) at its centroid; both backends use this colour for every
//!   pixel of the triangle (no provoking vertex is involved).

mod camera;
mod draw;
mod encoding;
mod mesh;
mod output;
mod rendered;
mod shading;

pub use camera::{Camera, CameraError};
pub use draw::Draw;
pub use encoding::{Encoding, linear_to_srgb};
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
}

impl Frame {
    /// The total number of triangles over all draws.
    pub fn triangle_count(&self) -> usize {
        self.draws.iter().map(|d| d.mesh.triangle_count()).sum()
    }
}
