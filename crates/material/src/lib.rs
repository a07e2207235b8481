//! Phong materials, the classic preset table, the glTF metallic-roughness mapping, and the
//! backend-neutral [`frame::Frame`] that every backend draws.
//!
//! ```
//! use material::{Material, MetallicRoughness};
//! use glam::Vec3;
//!
//! let brass = Material::preset("brass").unwrap();
//! assert_eq!(brass.shininess(), 0.21794872 * 128.0);
//! let err = Material::new(Vec3::ZERO, Vec3::new(-1.0, 0.0, 0.0), Vec3::ZERO, Vec3::ZERO, 8.0).unwrap_err();
//! assert_eq!(err.field, "diffuse");
//! let gold = Material::from_metallic_roughness(&MetallicRoughness {
//!     base_color: Vec3::new(1.0, 0.77, 0.34), metallic: 1.0, roughness: 0.3, emissive: Vec3::ZERO,
//! }).unwrap();
//! assert_eq!(gold.diffuse(), Vec3::ZERO);
//! ```

pub mod encode;
pub mod frame;
pub mod mapping;
pub mod material;
pub mod presets;
pub mod shapes;
pub mod texture;

pub use encode::Encoder;
pub use frame::{
    Camera, CameraError, Draw, Encoding, Extras, EyeSpace, Frame, MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE, Mesh, MeshError,
    Output, OutputError, Rendered, ShadingMode,
};
pub use mapping::{MetallicRoughness, blinn_from_phong, blinn_shininess_from_roughness, phong_from_blinn};
pub use material::{Material, MaterialError};
pub use presets::preset_names;
pub use texture::{Texture, TextureRef, Textures};
