//! The components of a kappa world.
//!
//! An entity is drawn when it has a [`MeshHandle`]; it takes its [`material::Material`] (or the
//! default material), its [`material::Textures`] (without them, it draws untextured; their
//! texture-coordinate sets and a normal map's tangents must be in the mesh, or the backends
//! leave those textures out) and an optional [`Shading`] override. An entity lights the scene when it
//! has a [`LightSource`], and views it when it has a [`material::Camera`]. Any entity may have a
//! local [`Transform`] and a [`Parent`]; [`crate::propagate_transforms`] turns those into a
//! [`GlobalTransform`] (model to world space) that every other system reads.

use glam::{DMat4, DVec3, Quat, Vec3};
use hecs::{Entity, World};
use lighting_math::Light;
use material::{Mesh, MeshError, ShadingMode};
use std::sync::{Arc, OnceLock};

use crate::auto_shading::{MeshStats, ShadingChoice};
use crate::bounds::Aabb;

/// A local transform: translation, rotation and scale, composed as `T·R·S` (a point maps as
/// `T·R·S·p`), relative to the [`Parent`] if there is one, else to the world.
///
/// The translation is `f64`, and transforms compose in `f64` down to the [`GlobalTransform`]; the
/// lighting system then moves everything to the camera's eye (still in `f64`) before anything
/// becomes `f32`, so that a scene 10⁷ units from the origin renders as it does at the origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// Translation (`f64`: far from the origin an `f32` is only good to a unit at 10⁷).
    pub translation: DVec3,
    /// Rotation (a unit quaternion).
    pub rotation: Quat,
    /// Per-axis scale.
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform::IDENTITY
    }
}

impl Transform {
    /// No translation, rotation or scale.
    pub const IDENTITY: Transform = Transform { translation: DVec3::ZERO, rotation: Quat::IDENTITY, scale: Vec3::ONE };

    /// A translation only (a `Vec3` or a `DVec3`).
    pub fn from_translation(translation: impl Into<DVec3>) -> Transform {
        Transform { translation: translation.into(), ..Transform::IDENTITY }
    }

    /// The same transform with another rotation.
    pub fn with_rotation(self, rotation: Quat) -> Transform {
        Transform { rotation, ..self }
    }

    /// The same transform with another scale.
    pub fn with_scale(self, scale: Vec3) -> Transform {
        Transform { scale, ..self }
    }

    /// The matrix `T·R·S`, in `f64`.
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_scale_rotation_translation(self.scale.as_dvec3(), self.rotation.as_dquat(), self.translation)
    }
}

/// The parent of an entity in the transform hierarchy.
///
/// Build it with [`set_parent`], which refuses links that would close a cycle. A cycle made by
/// other means (moving a `Parent` between entities) is detected by
/// [`crate::propagate_transforms`], which reports the entities involved and gives them no
/// [`GlobalTransform`].
#[derive(Debug, PartialEq, Eq)]
pub struct Parent(pub(crate) Entity);

impl Parent {
    /// The parent entity.
    pub fn entity(&self) -> Entity {
        self.0
    }
}

/// Why [`set_parent`] refused a link.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum HierarchyError {
    /// One of the two entities does not exist.
    #[error("entity {0:?} does not exist")]
    NoSuchEntity(Entity),
    /// The parent is the child itself or one of its descendants.
    #[error("making {parent:?} the parent of {child:?} would close a cycle")]
    Cycle {
        /// The would-be child.
        child: Entity,
        /// The would-be parent.
        parent: Entity,
    },
}

/// Makes `parent` the parent of `child`, refusing links that would close a cycle.
pub fn set_parent(world: &mut World, child: Entity, parent: Entity) -> Result<(), HierarchyError> {
    for e in [child, parent] {
        if !world.contains(e) {
            return Err(HierarchyError::NoSuchEntity(e));
        }
    }
    let mut at = Some(parent);
    let mut steps = 0usize;
    while let Some(e) = at {
        if e == child || steps > world.len() as usize {
            return Err(HierarchyError::Cycle { child, parent });
        }
        at = world.get::<&Parent>(e).ok().map(|p| p.0);
        steps += 1;
    }
    world.insert_one(child, Parent(parent)).map_err(|_| HierarchyError::NoSuchEntity(child))
}

/// Model to world space, in `f64`, written by [`crate::propagate_transforms`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GlobalTransform(pub DMat4);

/// A shared mesh with its model-space bounding box and its validity, computed once (the mesh
/// behind the `Arc` cannot change), and the measures `mode = "auto"` needs, computed the first
/// time a draw of it is shaded `auto` and shared by every clone of the handle.
#[derive(Clone, Debug)]
pub struct MeshHandle {
    mesh: Arc<Mesh>,
    bounds: Option<Aabb>,
    validity: Result<(), MeshError>,
    stats: Arc<OnceLock<MeshStats>>,
}

impl MeshHandle {
    /// Wraps a mesh.
    pub fn new(mesh: Mesh) -> MeshHandle {
        MeshHandle::from_arc(Arc::new(mesh))
    }

    /// Shares a mesh that is already behind an `Arc`.
    pub fn from_arc(mesh: Arc<Mesh>) -> MeshHandle {
        let bounds = Aabb::of_points(&mesh.positions);
        let validity = mesh.validate();
        MeshHandle { mesh, bounds, validity, stats: Arc::default() }
    }

    /// The mesh.
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }

    /// The model-space bounding box of the finite positions (`None` when there are none).
    pub fn bounds(&self) -> Option<Aabb> {
        self.bounds
    }

    /// [`Mesh::validate`] of the mesh, as checked when the handle was made.
    pub fn validity(&self) -> &Result<(), MeshError> {
        &self.validity
    }

    /// The camera-independent measures of the mesh that [`crate::auto_shading`] reads, measured
    /// on the first call (one pass over the triangles) and cached.
    pub fn stats(&self) -> &MeshStats {
        self.stats.get_or_init(|| MeshStats::of(&self.mesh))
    }
}

/// A light, given in the entity's local space: positions and directions are transformed by the
/// entity's [`GlobalTransform`] (when it has one) when the frame is gathered.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSource(pub Light);

/// A per-object shading choice, overriding the frame's default: a fixed mode, or
/// [`ShadingChoice::Auto`], resolved per frame by the lighting system (see
/// [`crate::auto_shading`]). `Shading::from(ShadingMode::Flat)` or [`Shading::fixed`] for a
/// fixed mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shading(pub ShadingChoice);

impl Shading {
    /// Always `mode`.
    pub const fn fixed(mode: ShadingMode) -> Shading {
        Shading(ShadingChoice::Fixed(mode))
    }

    /// The cheapest mode within `max_error` (a fraction of full scale; see [`crate::auto_shading`]).
    pub const fn auto(max_error: f32) -> Shading {
        Shading(ShadingChoice::Auto { max_error })
    }
}

impl From<ShadingMode> for Shading {
    fn from(mode: ShadingMode) -> Shading {
        Shading::fixed(mode)
    }
}

impl From<ShadingChoice> for Shading {
    fn from(choice: ShadingChoice) -> Shading {
        Shading(choice)
    }
}

/// A human-readable name, used in reports.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name(pub String);

/// Marks the camera to render from when the world has several.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ActiveCamera;

/// Marks the camera [`crate::Scene`] placed itself to frame the meshes (see
/// [`crate::Scene::reframe`]). It is used only while the world holds no other camera: any camera
/// the program or a file spawns wins over it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FramingCamera;
