//! One import for a game: `use kappa::prelude::*;`.
//!
//! It brings the scene and its components, lights and their options, materials and presets,
//! textures and samplers, the backend-neutral frame types, the procedural [`shapes`], the backend choice, and glam's
//! vector types.
//!
//! ```
//! use kappa::prelude::*;
//!
//! let mut scene = Scene::new();
//! scene.set_size(48, 32);
//! scene.world.spawn((MeshHandle::new(shapes::uv_sphere(1.0, 24, 12)), Transform::default(), Material::preset("jade").unwrap()));
//! scene.world.spawn((LightSource(Light::point(Vec3::new(2.0, 2.0, 3.0), Vec3::ONE, 1.0)),));
//! scene.set_camera(Camera { eye: Vec3::new(0.0, 0.0, 4.0), ..Camera::default() });
//! let mut backend = select_backend(BackendChoice::Auto).unwrap().backend;
//! let image = backend.render(&scene.frame()).unwrap();
//! assert_eq!((image.width, image.height), (48, 32));
//! ```

pub use crate::Orbit;
pub use crate::input::{Control, Input, Key};
pub use crate::{Backend, BackendChoice, Error, Selected, render_scene, save_png, select_backend};
pub use lighting_math::{Attenuation, Cone, Light, LightKind, LightingOptions, Specular, TermSet, Viewer};
pub use material::shapes;
pub use material::texture::{ColorSpace, Filter, NormalMap, Sampler, Texture, TextureRef, Textures, UvTransform, Wrap};
pub use material::{Camera, Encoding, Extras, Frame, Material, Mesh, Output, Rendered, ShadingMode};
pub use scene::glam::{DMat4, DVec3, Mat3, Mat4, Quat, Vec2, Vec3, Vec4};
pub use scene::hecs::{Entity, World};
pub use scene::{
    ActiveCamera, FrameSettings, GlobalTransform, LightSource, MeshHandle, Name, Parent, Scene, Shading, Transform,
    set_parent,
};
