//! The lighting system: lights and visible draws → a [`Frame`], in eye space.
//!
//! Global transforms are `f64`; the frame is gathered relative to the camera's eye (the eye at
//! the frame's origin, [`Frame::origin`] its world position), every translation and light
//! position less the eye in `f64`, so that nothing far from the world origin is rounded to `f32`
//! before it is near the eye (see [`material::EyeSpace`]).

use glam::{DMat4, DVec3, Mat4, Vec3};
use hecs::{Entity, World};
use lighting_math::{Light, LightKind, LightingOptions};
use material::{Camera, Draw, EyeSpace, Frame, Material, Output, ShadingMode, Textures};

use crate::auto_shading::{DrawContext, MeshStats, ShadingChoice, estimate};
use crate::bounds::{Aabb, Frustum};
use crate::components::{
    ActiveCamera, FramingCamera, GlobalTransform, LightSource, MeshHandle, Name, Parent, Shading, Transform,
};
use crate::report::{AutoChoice, GatherReport, LightCounts, ShadingCounts, Skipped};

/// The per-frame settings that are not components: output, reflection-model options, back-face
/// culling and the default shading choice (the scene file's `[output]` and `[shading]`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameSettings {
    /// Image size, background, encoding.
    pub output: Output,
    /// Phong/Blinn, viewer, two-sided, global ambient, terms.
    pub lighting: LightingOptions,
    /// Skip clockwise triangles.
    pub cull_back_faces: bool,
    /// The shading of draws without a [`Shading`] component: a fixed mode
    /// (`ShadingMode::Flat.into()`) or [`ShadingChoice::Auto`], resolved per draw when the frame
    /// is gathered (see [`crate::auto_shading`]).
    pub shading: ShadingChoice,
}

fn name_of(world: &World, e: Entity) -> String {
    world.get::<&Name>(e).map(|n| n.0.clone()).unwrap_or_else(|_| format!("entity {}", e.id()))
}

/// The lists of a [`GatherReport`] that name what was left out.
#[derive(Clone, Copy)]
enum List {
    Culled,
    Dropped,
    Invalid,
}

/// Where gathering notes what it leaves out: into a report when one is asked for; otherwise
/// nowhere, with no name looked up and no reason formatted.
struct Notes<'r>(Option<&'r mut GatherReport>);

impl Notes<'_> {
    fn skip(&mut self, world: &World, entity: Entity, list: List, reason: impl FnOnce() -> String) {
        let Some(r) = self.0.as_deref_mut() else { return };
        let s = Skipped { entity, name: name_of(world, entity), reason: reason() };
        match list {
            List::Culled => r.culled_draws.push(s),
            List::Dropped => r.dropped_lights.push(s),
            List::Invalid => r.invalid.push(s),
        }
    }

    fn auto(&mut self, world: &World, entity: Entity, choice: impl FnOnce(String) -> AutoChoice) {
        let Some(r) = self.0.as_deref_mut() else { return };
        r.auto.push(choice(name_of(world, entity)));
    }
}

/// The model-to-world matrix of an entity, or `None` when it has a transform or parent that
/// [`crate::propagate_transforms`] could not resolve (or has not been run for).
fn world_matrix(world: &World, e: Entity) -> Option<DMat4> {
    if let Ok(g) = world.get::<&GlobalTransform>(e) {
        return Some(g.0);
    }
    let placed = world.satisfies::<&Transform>(e) || world.satisfies::<&Parent>(e);
    (!placed).then_some(DMat4::IDENTITY)
}

/// The camera: the one marked [`ActiveCamera`], else the one with the lowest entity id, and the
/// [`FramingCamera`] only when there is no other; its eye, target and up are transformed by its
/// global transform. Returned in eye space (its eye at the origin), with the eye's world
/// position in `f64`.
fn gather_camera(world: &World) -> (Camera, DVec3, Option<Entity>) {
    let mut q = world.query::<(Entity, &Camera, Option<&ActiveCamera>, Option<&FramingCamera>)>();
    let best = q.iter().min_by_key(|(e, _, active, framing)| (framing.is_some(), active.is_none(), e.id()));
    let Some((e, cam)) = best.map(|(e, c, ..)| (e, *c)) else {
        let cam = Camera::default();
        return (EyeSpace::of(&cam).camera(&cam), cam.eye.as_dvec3(), None);
    };
    drop(q);
    let m = world_matrix(world, e).unwrap_or(DMat4::IDENTITY);
    let up = m.transform_vector3(cam.up.as_dvec3()).as_vec3().try_normalize().unwrap_or(cam.up);
    let eye = m.transform_point3(cam.eye.as_dvec3());
    let target = (m.transform_point3(cam.target.as_dvec3()) - eye).as_vec3();
    (Camera { eye: Vec3::ZERO, target, up, ..cam }, eye, Some(e))
}

/// A light's geometry mapped to world space by `m`.
pub fn light_to_world(light: &Light, m: Mat4) -> Light {
    light_to_eye(light, m.as_dmat4(), &EyeSpace { origin: DVec3::ZERO })
}

/// A light's geometry mapped by `m` (model to world, `f64`) into `space`, positions rounded to
/// `f32` once.
fn light_to_eye(light: &Light, m: DMat4, space: &EyeSpace) -> Light {
    let dir = |d: Vec3| m.transform_vector3(d.as_dvec3()).as_vec3().normalize_or_zero();
    let at = |p: Vec3| (m.transform_point3(p.as_dvec3()) - space.origin).as_vec3();
    let kind = match light.kind {
        LightKind::Point { position, attenuation } => LightKind::Point { position: at(position), attenuation },
        LightKind::Spot { position, direction, attenuation, cone } => {
            LightKind::Spot { position: at(position), direction: dir(direction), attenuation, cone }
        }
        LightKind::Directional { direction } => LightKind::Directional { direction: dir(direction) },
        LightKind::Ambient => LightKind::Ambient,
    };
    Light { kind, ..*light }
}

struct Visible {
    entity: Entity,
    draw: Draw,
    bounds: Aabb,
    /// `Auto`'s bound and the mesh's measures, for a draw shaded `auto`.
    auto: Option<(f32, MeshStats)>,
}

fn gather_draws(
    world: &World,
    settings: &FrameSettings,
    (frustum, space): (&Frustum, &EyeSpace),
    notes: &mut Notes,
) -> Vec<Visible> {
    let mut query = world.query::<(Entity, &MeshHandle, Option<&Material>, Option<&Shading>, Option<&Textures>)>();
    let mut items: Vec<_> = query.iter().collect();
    items.sort_by_key(|(e, ..)| e.id());
    let mut visible = Vec::new();
    for (e, handle, mat, shading, textures) in items {
        let Some(m) = world_matrix(world, e) else {
            notes.skip(world, e, List::Invalid, || "on a parent cycle (no global transform)".into());
            continue;
        };
        let m = space.transform_f64(m);
        if let Err(err) = handle.validity() {
            notes.skip(world, e, List::Invalid, || format!("invalid mesh: {err}"));
            continue;
        }
        let Some(bounds) = handle.bounds().and_then(|b| b.transformed(m)) else {
            notes.skip(world, e, List::Invalid, || "mesh without finite vertices".into());
            continue;
        };
        if !frustum.intersects(&bounds) {
            notes.skip(world, e, List::Culled, || "outside the view frustum".into());
            continue;
        }
        let (mode, auto) = match shading.map_or(settings.shading, |s| s.0) {
            ShadingChoice::Fixed(mode) => (mode, None),
            // Resolved once the lights are gathered (see `resolve_auto`).
            ShadingChoice::Auto { max_error } => (ShadingMode::Phong, Some((max_error, *handle.stats()))),
        };
        let draw = Draw {
            mesh: handle.mesh().clone(),
            transform: m,
            material: mat.copied().unwrap_or_default(),
            shading: mode,
            // Cloning bumps the reference counts of the textures only; none without the component.
            textures: textures.cloned().unwrap_or(Textures::NONE),
        };
        visible.push(Visible { entity: e, draw, bounds, auto });
    }
    visible
}

fn gather_lights(world: &World, visible: &[Visible], space: &EyeSpace, notes: &mut Notes) -> Vec<Light> {
    let mut query = world.query::<(Entity, &LightSource)>();
    let mut items: Vec<_> = query.iter().collect();
    items.sort_by_key(|(e, _)| e.id());
    let mut lights = Vec::new();
    for (e, source) in items {
        let Some(m) = world_matrix(world, e) else {
            notes.skip(world, e, List::Invalid, || "on a parent cycle (no global transform)".into());
            continue;
        };
        let light = light_to_eye(&source.0, m, space);
        if let Err(err) = light.validate() {
            notes.skip(world, e, List::Invalid, || format!("invalid light in world space: {err}"));
            continue;
        }
        if light.ambient == Vec3::ZERO && light.diffuse == Vec3::ZERO && light.specular == Vec3::ZERO {
            // Switched off: it adds exactly zero to every term, so no backend sees it.
            notes.skip(world, e, List::Dropped, || "every colour is zero (switched off)".into());
            continue;
        }
        if let (Some(range), Some(p)) = (light.range(), light.position())
            && !visible.iter().any(|v| v.bounds.distance_to(p) <= range)
        {
            notes.skip(world, e, List::Dropped, || format!("range {range} reaches no visible draw"));
            continue;
        }
        lights.push(light);
    }
    lights
}

/// Gathers the frame: the camera, every light in world space that has a colour and whose range
/// (if it has one) reaches a visible draw, and every draw whose world-space bounding box meets the view frustum.
///
/// Run [`crate::propagate_transforms`] first; entities with a transform but no
/// [`GlobalTransform`] are left out (see [`gather_frame_report`] for what was left out, and
/// why: this function looks up no name and formats no reason).
pub fn gather_frame(world: &World, settings: &FrameSettings) -> Frame {
    gather(world, settings, Notes(None)).0
}

/// [`gather_frame`], and a report of what it gathered and left out (the names and reasons of
/// culled draws, dropped lights and invalid entities).
pub fn gather_frame_report(world: &World, settings: &FrameSettings) -> (Frame, GatherReport) {
    let mut report = GatherReport::default();
    let (frame, camera) = gather(world, settings, Notes(Some(&mut report)));
    report.camera = camera;
    report.draws = frame.draws.len();
    report.triangles = frame.draws.iter().map(|d| d.mesh.triangle_count()).sum();
    report.lights = LightCounts::of(&frame.lights);
    report.shading = ShadingCounts::of(frame.draws.iter().map(|d| d.shading));
    (frame, report)
}

/// Gives every draw shaded `auto` the cheapest mode its estimate allows (in place; no
/// allocation but the report's).
fn resolve_auto(
    world: &World,
    settings: &FrameSettings,
    (camera, lights): (&Camera, &[Light]),
    visible: &mut [Visible],
    notes: &mut Notes,
) {
    for v in visible.iter_mut() {
        let Some((max_error, stats)) = &v.auto else { continue };
        let ctx = DrawContext {
            stats,
            transform: v.draw.transform,
            bounds: v.bounds,
            material: &v.draw.material,
            lights,
            lighting: &settings.lighting,
            camera,
            output: &settings.output,
        };
        let est = estimate(&ctx);
        let mode = est.choose(*max_error);
        v.draw.shading = mode;
        let max_error = *max_error;
        notes.auto(world, v.entity, |name| AutoChoice { entity: v.entity, name, mode, max_error, estimate: est });
    }
}

fn gather(world: &World, settings: &FrameSettings, mut notes: Notes) -> (Frame, Option<Entity>) {
    let (camera, origin, cam_entity) = gather_camera(world);
    let space = EyeSpace { origin };
    let frustum = Frustum::from_view_projection(camera.view_projection(settings.output.aspect()));
    let mut visible = gather_draws(world, settings, (&frustum, &space), &mut notes);
    let lights = gather_lights(world, &visible, &space, &mut notes);
    resolve_auto(world, settings, (&camera, &lights), &mut visible, &mut notes);
    let draws: Vec<Draw> = visible.into_iter().map(|v| v.draw).collect();
    let frame = Frame {
        camera,
        output: settings.output,
        lighting: settings.lighting,
        cull_back_faces: settings.cull_back_faces,
        lights,
        draws,
        origin,
    };
    (frame, cam_entity)
}

/// Runs every system in order: [`crate::propagate_transforms`], then [`gather_frame`].
pub fn build_frame(world: &mut World, settings: &FrameSettings) -> Frame {
    crate::propagate_transforms(world);
    gather_frame(world, settings)
}

/// [`build_frame`] with the report of [`gather_frame_report`] (entities on parent cycles end
/// up in its invalid list).
pub fn build_frame_report(world: &mut World, settings: &FrameSettings) -> (Frame, GatherReport) {
    crate::propagate_transforms(world);
    gather_frame_report(world, settings)
}
