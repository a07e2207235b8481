//! Procedural meshes (counter-clockwise front faces seen from outside): raster-cpu's shapes,
//! so both backends draw the very same geometry.

use glam::Vec3;
use material::Mesh;

// Not every test binary that includes `common` draws every shape.
#[allow(unused_imports)]
pub use material::shapes::{cube, plane, uv_sphere as sphere};

/// `mesh` with a colour per vertex derived from its position.
pub fn colored(mut mesh: Mesh) -> Mesh {
    let colors = mesh
        .positions
        .iter()
        .map(|p| Vec3::new(0.5 + 0.5 * p.x.sin(), 0.5 + 0.5 * (p.y * 2.0).cos(), 0.6 + 0.4 * p.z.sin()))
        .collect();
    mesh.colors = Some(colors);
    mesh
}
