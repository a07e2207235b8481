//! The world of kappa: hecs components, the systems that turn them into a frame, and loading
//! from glTF 2.0 and scene files.
//!
//! - [`components`]: [`Transform`] (local TRS) with a [`Parent`] hierarchy, [`GlobalTransform`],
//!   [`MeshHandle`] (a shared `Arc<Mesh>`), [`material::Material`], [`LightSource`] (a light in
//!   local space), [`material::Camera`], [`Shading`] (per-object shading mode, or `auto`),
//!   [`material::Textures`] (the textures of a drawable entity; without it, it draws
//!   untextured).
//! - Systems, plain functions over a [`hecs::World`]: [`propagate_transforms`], then
//!   [`gather_frame`], which gathers the lights in world space and the draws inside the view
//!   frustum into a [`material::Frame`] for any backend, dropping lights that light nothing
//!   (switched off, every colour zero, or whose range reaches no visible draw), and resolving `auto` shading ([`auto_shading`]) to the cheapest mode within
//!   an error bound; [`gather_frame_report`] also reports what it gathered and skipped
//!   ([`GatherReport`]), at a cost [`gather_frame`] does not pay.
//! - Loading: [`gltf`] (glTF 2.0, `.gltf` and `.glb`, with its textures), [`scene_file`] (the
//!   scene-file format, documented there, with per-object texture files), [`Scene`] (either,
//!   plus the settings of the frame); [`tangents`] makes MikkTSpace tangents for normal maps.
//!
//! # Example
//! ```
//! use glam::Vec3;
//! use lighting_math::{Attenuation, Light};
//! use material::{Camera, Material, Mesh};
//! use scene::{build_frame_report, set_parent, FrameSettings, LightSource, MeshHandle, Transform};
//!
//! let mut world = hecs::World::new();
//! let triangle = MeshHandle::new(Mesh {
//!     positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
//!     normals: vec![Vec3::Z; 3],
//!     indices: vec![0, 1, 2],
//!     ..Mesh::default()
//! });
//! let parent = world.spawn((Transform::from_translation(Vec3::new(1.0, 0.0, 0.0)),));
//! let child = world.spawn((Transform::from_translation(Vec3::new(0.0, 1.0, 0.0)), triangle, Material::preset("jade").unwrap()));
//! set_parent(&mut world, child, parent).unwrap();
//! // A light in the child's local space, 2 units in front of it.
//! let light = Light::point(Vec3::new(0.0, 0.0, 2.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 10.0 });
//! let lamp = world.spawn((LightSource(light), Transform::default()));
//! set_parent(&mut world, lamp, child).unwrap();
//! world.spawn((Camera { eye: Vec3::new(1.0, 1.0, 5.0), target: Vec3::new(1.0, 1.0, 0.0), ..Camera::default() },));
//!
//! let (frame, report) = build_frame_report(&mut world, &FrameSettings::default());
//! assert_eq!(report.draws, 1);
//! // The frame is in eye space: the eye at its origin, `frame.origin` the eye's world position.
//! assert_eq!(frame.origin, glam::DVec3::new(1.0, 1.0, 5.0));
//! assert_eq!(frame.draws[0].transform.transform_point3(Vec3::ZERO), Vec3::new(0.0, 0.0, -5.0));
//! assert_eq!(frame.lights[0].position().map(|p| frame.world_point(p)), Some(Vec3::new(1.0, 1.0, 2.0)));
//!
//! // Change a component and gather again: move the parent; everything below it follows.
//! world.get::<&mut Transform>(parent).unwrap().translation = glam::DVec3::new(50.0, 0.0, 0.0);
//! let (frame, report) = build_frame_report(&mut world, &FrameSettings::default());
//! assert_eq!((report.draws, report.culled_draws.len()), (0, 1)); // now outside the frustum
//! assert!(frame.lights.is_empty()); // and the light's range reaches no visible draw
//! ```

pub use glam;
pub use hecs;

pub mod auto_shading;
pub mod bounds;
pub mod components;
pub mod error;
pub mod gather;
pub mod gltf;
pub mod limits;
pub mod propagate;
pub mod report;
pub mod scene;
pub mod scene_file;
pub mod spawn;
pub mod tangents;

pub use auto_shading::{DEFAULT_MAX_ERROR, Estimate, MeshStats, ShadingChoice};
pub use bounds::{Aabb, Frustum};
pub use components::{
    ActiveCamera, FramingCamera, GlobalTransform, HierarchyError, LightSource, MeshHandle, Name, Parent, Shading,
    Transform, set_parent,
};
pub use error::{ErrorKind, LoadError, Location};
pub use gather::{FrameSettings, build_frame, build_frame_report, gather_frame, gather_frame_report, light_to_world};
pub use gltf::{GltfAsset, GltfReport, load_gltf, load_gltf_slice, load_gltf_slice_with, load_gltf_with};
pub use limits::Limits;
/// The textures of a drawable entity (a component, beside its [`material::Material`]).
pub use material::texture::Textures;
pub use propagate::{HierarchyReport, propagate_transforms};
pub use report::{AutoChoice, GatherReport, LightCounts, ShadingCounts, Skipped};
pub use scene::{CameraSource, LoadReport, Scene, default_lights, frame_bounds};
pub use scene_file::{SceneFile, parse_scene, parse_scene_with};
pub use spawn::{SpawnOptions, spawn_asset};
