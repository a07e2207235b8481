//! kappa: a small, modular, ECS-style renderer of classic local illumination
//! (κ = c_a + I_d·c_d + I_s·c_s).
//!
//! This facade ties the crates together: [`scene`] (the hecs world, glTF and scene-file
//! loading, the lighting system) gathers a backend-neutral [`material::Frame`], and a
//! [`Backend`] draws it. Backends are cargo features: `cpu` (default, the `raster-cpu`
//! software rasterizer) and `wgpu` (the `render-wgpu` GPU backend); with both enabled the
//! backend is chosen at run time ([`BackendChoice`]).
//!
//! # Example: embed kappa in a game loop
//! ```
//! use kappa::{material::{Camera, Material, Mesh}, scene::{LightSource, MeshHandle, Scene, Transform}};
//! use kappa::lighting_math::Light;
//! use kappa::glam::Vec3;
//!
//! let mut scene = Scene::new();
//! scene.set_size(64, 48);
//! let quad = MeshHandle::new(Mesh {
//!     positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(-1.0, 1.0, 0.0)],
//!     normals: vec![Vec3::Z; 4],
//!     indices: vec![0, 1, 2, 0, 2, 3],
//!     ..Mesh::default()
//! });
//! let matte_red = Material::new(Vec3::ZERO, Vec3::new(0.8, 0.0, 0.0), Vec3::ZERO, Vec3::ZERO, 1.0).unwrap();
//! let wall = scene.world.spawn((quad, Transform::default(), matte_red));
//! let lamp = scene.world.spawn((LightSource(Light::point(Vec3::new(0.0, 0.0, 2.0), Vec3::ONE, 1.0)), Transform::default()));
//! scene.world.spawn((Camera { eye: Vec3::new(0.0, 0.0, 4.0), ..Camera::default() },));
//!
//! let mut backend = kappa::select_backend(kappa::BackendChoice::Auto).unwrap().backend;
//! // One image for the whole loop: `render_into` reuses its buffers (on the CPU backend a
//! // warmed-up frame allocates nothing).
//! let mut image = kappa::material::Rendered { width: 0, height: 0, rgba8: Vec::new(), linear: Vec::new(), depth: Vec::new() };
//! let mut first = Vec::new();
//! for frame_number in 0..2 {
//!     // Move the light each frame, then gather and render.
//!     scene.world.get::<&mut Transform>(lamp).unwrap().translation.x = frame_number as f64 * 1.5;
//!     let frame = scene.frame();
//!     assert_eq!(frame.draws.len(), 1);
//!     backend.render_into(&frame, &mut image).unwrap();
//!     let centre = ((24 * 64 + 32) * 4) as usize;
//!     assert!(image.rgba8[centre] > 150 && image.rgba8[centre + 1] == 0, "the wall is lit red");
//!     if frame_number == 0 {
//!         first = image.rgba8.clone();
//!     }
//! }
//! assert_ne!(first, image.rgba8, "the light moved");
//! // Swap the material: now the wall is green.
//! scene.world.insert_one(wall, Material::preset("green_plastic").unwrap()).unwrap();
//! let image = backend.render(&scene.frame()).unwrap();
//! let centre = ((24 * 64 + 32) * 4) as usize;
//! assert!(image.rgba8[centre + 1] > image.rgba8[centre]);
//! // kappa::save_png(&image, std::path::Path::new("frame.png")) writes it out.
//! ```

pub use lighting_math;
pub use material;
pub use material::shapes;
#[cfg(feature = "cpu")]
pub use raster_cpu;
#[cfg(feature = "wgpu")]
pub use render_wgpu;
pub use scene;
pub use scene::{glam, hecs};

mod backend;
pub mod bench_meshes;
mod error;
pub mod input;
pub mod orbit;
mod output;
pub mod prelude;
pub mod sheet;
#[cfg(feature = "window")]
pub mod window;

#[cfg(all(feature = "window", not(any(feature = "cpu", feature = "wgpu"))))]
compile_error!("the `window` feature needs a backend: enable `cpu` or `wgpu`");

pub use backend::{Backend, BackendChoice, Selected, select_backend};
pub use error::Error;
pub use orbit::Orbit;
pub use output::{render_scene, save_png};
#[cfg(feature = "window")]
pub use window::run;

/// The README's Rust examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
