//! A loaded scene: the world plus the frame settings, from a scene file or a glTF file.

use glam::{Mat4, Vec3};
use hecs::World;
use lighting_math::Light;
use material::{Camera, Frame};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::bounds::Aabb;
use crate::components::{ActiveCamera, FramingCamera, LightSource, MeshHandle, Name, Parent, Transform};
use crate::error::{ErrorKind, LoadError, Location};
use crate::gather::{FrameSettings, build_frame, build_frame_report};
use crate::gltf::{GltfAsset, GltfReport, load_gltf_with};
use crate::limits::Limits;
use crate::report::GatherReport;
use crate::scene_file::{ObjectTextures, SceneFile, TextureContext, parse_scene_with};
use crate::spawn::{SpawnOptions, spawn_asset};
use crate::{GlobalTransform, propagate_transforms};

/// Where the camera came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraSource {
    /// The scene file's `[camera]`.
    SceneFile,
    /// A perspective camera of a glTF file.
    Gltf,
    /// Placed to frame the bounds of every mesh (a [`FramingCamera`]).
    Framed,
    /// Set by the program ([`Scene::set_camera`]).
    Program,
}

/// What loading found and left out.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LoadReport {
    /// The file loaded.
    pub file: PathBuf,
    /// Each glTF file loaded, with what its loader left out (and, for a scene file, the
    /// primitives its objects' texture files could not be applied to).
    pub gltf: Vec<(PathBuf, GltfReport)>,
    /// Where the camera came from.
    pub camera: CameraSource,
    /// True when a glTF file without lights got the default lights.
    pub default_lights_added: bool,
}

/// A world and the settings to gather and render frames of it.
pub struct Scene {
    /// The entities: meshes, lights, cameras.
    pub world: World,
    /// Output, lighting options, default shading.
    pub settings: FrameSettings,
    /// What loading found.
    pub report: LoadReport,
    /// The camera entity [`Scene::set_camera`] spawned.
    program_camera: Option<hecs::Entity>,
}

/// The default lights of a glTF file that has none: a classic three-point rig, placed relative
/// to the camera (f its forward axis, r its right, u its up; each direction is the way the light
/// travels), all white:
///
/// | light | direction | intensity |
/// |---|---|---|
/// | key | `0.6f + 0.4r − 0.4u` (from the upper left, in front) | 0.75 |
/// | fill | `0.5f − 0.9r − 0.15u` (from the right, low) | 0.25 |
/// | rim | `−f − 0.25r − 0.7u` (from above, behind the model) | 0.4 |
/// | ambient | | 0.1 |
///
/// Seen from the [`frame_bounds`] three-quarter view, the three visible faces of a box get
/// clearly different shades (Lambert: 0.81 on the top, 0.57 on the left, 0.33 on the right),
/// and the ambient light shows a metal's colour (the metallic mapping gives m_a the base colour).
pub fn default_lights(camera: &Camera) -> [Light; 4] {
    let f = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
    let r = f.cross(Vec3::Y).normalize_or(Vec3::X);
    let u = r.cross(f);
    let light = |d: Vec3, i: f32| Light::directional(d.normalize(), Vec3::ONE, i);
    [
        light(0.6 * f + 0.4 * r - 0.4 * u, 0.75),
        light(0.5 * f - 0.9 * r - 0.15 * u, 0.25),
        light(-f - 0.25 * r - 0.7 * u, 0.4),
        Light::ambient(Vec3::ONE, 0.1),
    ]
}

/// A camera with vertical field of view `fov_y_deg` that frames `bounds` for an image of aspect
/// `aspect`: a three-quarter view from above (from the +X, +Y, +Z side: 27° up, 38° round from
/// the front), so that the top and two sides of a box show, at the distance where the bounding
/// sphere fits the narrower field of view.
pub fn frame_bounds(bounds: Aabb, fov_y_deg: f32, aspect: f32) -> Camera {
    let center = bounds.center();
    let radius = ((bounds.max - bounds.min).length() * 0.5).max(1e-3);
    let half_y = (fov_y_deg.to_radians() * 0.5).max(1e-3);
    let half_x = (half_y.tan() * aspect).atan();
    let dist = radius / half_y.min(half_x).sin() * 1.05;
    let eye = center + Vec3::new(1.0, 0.85, 1.3).normalize() * dist;
    Camera {
        eye,
        target: center,
        up: Vec3::Y,
        fov_y_deg,
        near: (dist - radius).max(dist * 1e-3) * 0.9,
        far: (dist + radius) * 1.1,
    }
}

fn world_bounds(world: &mut World) -> Option<Aabb> {
    propagate_transforms(world);
    let mut q = world.query::<(&MeshHandle, Option<&GlobalTransform>)>();
    q.iter()
        .filter_map(|(h, g)| h.bounds()?.transformed(g.map_or(Mat4::IDENTITY, |g| g.0.as_mat4())))
        .reduce(Aabb::union)
}

/// Whether the world holds a camera other than the [`FramingCamera`].
fn has_camera(world: &World) -> bool {
    world.query::<&Camera>().without::<&FramingCamera>().iter().next().is_some()
}

fn framing_cameras(world: &World) -> Vec<hecs::Entity> {
    world.query::<hecs::Entity>().with::<&FramingCamera>().iter().collect()
}

impl Scene {
    /// An empty world with the default settings.
    pub fn new() -> Scene {
        let report = LoadReport {
            file: PathBuf::new(),
            gltf: Vec::new(),
            camera: CameraSource::Framed,
            default_lights_added: false,
        };
        Scene { world: World::new(), settings: FrameSettings::default(), report, program_camera: None }
    }

    /// Loads a scene file (`.toml`) or a glTF file (`.gltf`, `.glb`), within the default
    /// [`Limits`].
    pub fn load(path: &Path) -> Result<Scene, LoadError> {
        Scene::load_with(path, &Limits::default())
    }

    /// [`Scene::load`] within `limits` (over one, the error's kind is [`ErrorKind::Limit`]).
    pub fn load_with(path: &Path, limits: &Limits) -> Result<Scene, LoadError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("toml") => Scene::scene_file_with(path, limits),
            Some("gltf") | Some("glb") => Scene::gltf_with(path, limits),
            _ => Err(LoadError::new(path, ErrorKind::Io, "", "expected a .toml scene file or a .gltf/.glb model")),
        }
    }

    /// Loads a glTF file: its default scene, its cameras (the first perspective one is used;
    /// without one, the camera frames the model) and its lights (without any, the
    /// [`default_lights`] are added).
    pub fn from_gltf(path: &Path) -> Result<Scene, LoadError> {
        Scene::gltf_with(path, &Limits::default())
    }

    fn gltf_with(path: &Path, limits: &Limits) -> Result<Scene, LoadError> {
        let asset = load_gltf_with(path, limits)?;
        let mut scene = Scene::new();
        scene.report.file = path.to_path_buf();
        spawn_asset(&mut scene.world, &asset, Default::default(), &file_stem(path), SpawnOptions::default());
        scene.report.gltf.push((path.to_path_buf(), asset.report.clone()));
        scene.finish_camera(None);
        if asset.lights().next().is_none() {
            let (cam, _) = scene.camera();
            for l in default_lights(&cam) {
                scene.world.spawn((LightSource(l), Name("default light".into())));
            }
            scene.report.default_lights_added = true;
        }
        Ok(scene)
    }

    /// Loads a scene file (see [`crate::scene_file`]).
    pub fn from_scene_file(path: &Path) -> Result<Scene, LoadError> {
        Scene::scene_file_with(path, &Limits::default())
    }

    fn scene_file_with(path: &Path, limits: &Limits) -> Result<Scene, LoadError> {
        let bytes = limits.read(path)?;
        let text = String::from_utf8(bytes).map_err(|e| {
            let at = e.utf8_error().valid_up_to();
            let text = String::from_utf8_lossy(&e.as_bytes()[..at]).into_owned();
            let reason = format!("not UTF-8 text (invalid byte {:#04x} at byte {at})", e.as_bytes()[at]);
            LoadError::new(path, ErrorKind::Syntax, "", reason).at(Some(Location::of_offset(&text, at)))
        })?;
        if text.trim().is_empty() {
            // Every section has defaults, but an empty file is a mistake, not a scene.
            return Err(LoadError::new(
                path,
                ErrorKind::Syntax,
                "",
                "the file is empty (a scene file needs at least one [[object]] or [[light]])",
            ));
        }
        let file = parse_scene_with(&text, path, limits)?;
        Scene::parsed_with(&file, path, limits)
    }

    /// Builds the world of a parsed scene file; `path` names it in errors.
    pub fn from_parsed(file: &SceneFile, path: &Path) -> Result<Scene, LoadError> {
        Scene::parsed_with(file, path, &Limits::default())
    }

    fn parsed_with(file: &SceneFile, path: &Path, limits: &Limits) -> Result<Scene, LoadError> {
        let mut scene = Scene::new();
        scene.report.file = path.to_path_buf();
        scene.settings = FrameSettings {
            output: file.output,
            lighting: file.lighting,
            cull_back_faces: file.cull_back_faces,
            shading: file.shading,
        };
        for (i, l) in file.lights.iter().enumerate() {
            scene.world.spawn((LightSource(*l), Name(format!("light[{i}]"))));
        }
        let mut cache: HashMap<PathBuf, GltfAsset> = HashMap::new();
        let mut object_textures = ObjectTextures::default();
        let (mut triangles, mut lights) = (0u64, file.lights.len() as u64);
        for (i, obj) in file.objects.iter().enumerate() {
            let place = format!("object[{i}].mesh");
            let ext = obj.mesh.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
            if !matches!(ext.as_deref(), Some("gltf") | Some("glb")) {
                return Err(LoadError::new(
                    path,
                    ErrorKind::Field,
                    place,
                    format!("`{}` is not a .gltf or .glb file", obj.mesh.display()),
                )
                .at(obj.mesh_at));
            }
            if !cache.contains_key(&obj.mesh) {
                if !obj.mesh.is_file() {
                    return Err(LoadError::new(
                        path,
                        ErrorKind::Field,
                        place,
                        format!("cannot read `{}`: no such file", obj.mesh.display()),
                    )
                    .at(obj.mesh_at));
                }
                let asset = load_gltf_with(&obj.mesh, limits).map_err(|mut e| {
                    e.reason = format!("{} (the mesh of object[{i}] in {})", e.reason, path.display());
                    e
                })?;
                scene.report.gltf.push((obj.mesh.clone(), asset.report.clone()));
                cache.insert(obj.mesh.clone(), asset);
            }
            let Some(asset) = cache.get(&obj.mesh) else { continue };
            triangles += asset.triangle_count() as u64;
            lights += asset.lights().count() as u64;
            let over = |r| LoadError::new(path, ErrorKind::Limit, format!("object[{i}]"), r).at(obj.mesh_at);
            Limits::check("triangles", "triangles in the scene", triangles, limits.triangles).map_err(over)?;
            Limits::check("lights", "lights in the scene", lights, limits.lights).map_err(over)?;
            let cx = TextureContext { scene: path, object: i, model: &obj.mesh, limits };
            let mut notes = Vec::new();
            let textured = object_textures.apply(asset, &obj.textures, &cx, &mut notes)?;
            if let Some((_, r)) = scene.report.gltf.iter_mut().find(|(p, _)| *p == obj.mesh) {
                r.ignored.extend(notes);
            }
            let opts = SpawnOptions { material: obj.material, shading: obj.shading };
            spawn_asset(
                &mut scene.world,
                textured.as_ref().unwrap_or(asset),
                obj.transform,
                &format!("object[{i}]"),
                opts,
            );
        }
        scene.finish_camera(file.camera);
        Ok(scene)
    }

    fn finish_camera(&mut self, camera: Option<Camera>) {
        self.report.camera = if let Some(cam) = camera {
            self.world.spawn((cam, ActiveCamera, Name("camera".into())));
            CameraSource::SceneFile
        } else if has_camera(&self.world) {
            CameraSource::Gltf
        } else {
            self.reframe();
            CameraSource::Framed
        };
    }

    /// Places the [`FramingCamera`] again, to frame the bounds of every mesh at the output's
    /// aspect ratio. While the world holds any other camera there is none: the framing camera
    /// is removed and nothing is placed, so that a camera the program spawns (before or after
    /// this call) is always the one rendered from.
    pub fn reframe(&mut self) {
        for e in framing_cameras(&self.world) {
            let _ = self.world.despawn(e);
        }
        if has_camera(&self.world) {
            return;
        }
        let bounds = world_bounds(&mut self.world).unwrap_or(Aabb { min: Vec3::splat(-1.0), max: Vec3::ONE });
        let cam = frame_bounds(bounds, 45.0, self.settings.output.aspect());
        self.world.spawn((cam, FramingCamera, Name("framing camera".into())));
    }

    /// Renders from `camera` (in world space) from now on: the camera entity an earlier call
    /// spawned is updated, any [`FramingCamera`] removed, and no other camera stays
    /// [`ActiveCamera`]. Returns the camera's entity.
    pub fn set_camera(&mut self, camera: Camera) -> hecs::Entity {
        for e in framing_cameras(&self.world) {
            let _ = self.world.despawn(e);
        }
        let ours = self.program_camera.filter(|&e| self.world.satisfies::<&Camera>(e));
        let others: Vec<hecs::Entity> =
            self.world.query::<hecs::Entity>().with::<&ActiveCamera>().iter().filter(|&e| Some(e) != ours).collect();
        for e in others {
            let _ = self.world.remove_one::<ActiveCamera>(e);
        }
        let e = match ours {
            Some(e) => {
                // Its own world-space placement: no transform of a former life applies.
                let _ = self.world.remove_one::<Transform>(e);
                let _ = self.world.remove_one::<Parent>(e);
                let _ = self.world.remove_one::<crate::GlobalTransform>(e);
                let _ = self.world.insert(e, (camera, ActiveCamera));
                e
            }
            None => self.world.spawn((camera, ActiveCamera, Name("camera".into()))),
        };
        self.program_camera = Some(e);
        self.report.camera = CameraSource::Program;
        e
    }

    /// Sets the image size, re-framing the camera if it was placed automatically.
    pub fn set_size(&mut self, width: u32, height: u32) {
        self.settings.output.width = width.max(1);
        self.settings.output.height = height.max(1);
        self.reframe();
    }

    /// Shades every draw with `mode` (a [`material::ShadingMode`] or a
    /// [`crate::ShadingChoice`], `auto` included): sets the default and removes per-object
    /// overrides.
    pub fn force_shading(&mut self, mode: impl Into<crate::ShadingChoice>) {
        self.settings.shading = mode.into();
        let with: Vec<hecs::Entity> =
            self.world.query::<(hecs::Entity, &crate::Shading)>().iter().map(|(e, _)| e).collect();
        for e in with {
            let _ = self.world.remove_one::<crate::Shading>(e);
        }
    }

    /// The camera the next frame will use, after transform propagation, and its entity.
    pub fn camera(&mut self) -> (Camera, Option<hecs::Entity>) {
        let (frame, report) = self.frame_report();
        (frame.world_camera(), report.camera)
    }

    /// Runs the systems and gathers the frame ([`build_frame`]).
    pub fn frame(&mut self) -> Frame {
        build_frame(&mut self.world, &self.settings)
    }

    /// [`Scene::frame`], and the report of what was gathered and left out
    /// ([`build_frame_report`]).
    pub fn frame_report(&mut self) -> (Frame, GatherReport) {
        build_frame_report(&mut self.world, &self.settings)
    }
}

impl Default for Scene {
    fn default() -> Self {
        Scene::new()
    }
}

fn file_stem(path: &Path) -> String {
    path.file_stem().map_or_else(|| "model".to_string(), |s| s.to_string_lossy().into_owned())
}
