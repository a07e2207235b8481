//! The report's scenes: each built afresh for every configuration (so that no setting leaks
//! from one to the next), with the scene its reference is rendered from.

use kappa::Error;
use kappa::glam::Vec3;
use kappa::lighting_math::Light;
use kappa::material::{Camera, Material, shapes};
use kappa::scene::{LightSource, MeshHandle, Scene, Transform};
use std::path::Path;
use std::rc::Rc;

/// Builds a scene.
pub type Build = Rc<dyn Fn() -> Result<Scene, Error>>;

/// One scene of the report.
pub struct ReportScene {
    pub name: String,
    /// The scene as the configuration renders it.
    pub build: Build,
    /// The scene the reference is rendered from (the same, or the finest mesh of its family).
    pub reference: Build,
}

fn from_file(path: std::path::PathBuf) -> Build {
    Rc::new(move || Ok(Scene::load(&path)?))
}

/// The tessellation family: one shiny sphere, two lights, `segments` around.
fn sphere(segments: u32) -> Build {
    Rc::new(move || {
        let mut scene = Scene::new();
        let shiny =
            Material::new(Vec3::new(0.1, 0.05, 0.03), Vec3::new(0.8, 0.4, 0.2), Vec3::splat(0.7), Vec3::ZERO, 80.0)
                .map_err(|e| Error::Backend(e.to_string()))?;
        let mesh = MeshHandle::new(shapes::uv_sphere(1.0, segments, segments / 2));
        scene.world.spawn((mesh, Transform::default(), shiny));
        scene.world.spawn((LightSource(Light::point(Vec3::new(2.0, 2.5, 3.0), Vec3::ONE, 1.0)),));
        scene.world.spawn((LightSource(Light::directional(Vec3::new(1.0, -0.3, -0.5), Vec3::splat(0.4), 1.0)),));
        scene.set_camera(Camera { eye: Vec3::new(0.0, 0.3, 3.2), target: Vec3::ZERO, ..Camera::default() });
        Ok(scene)
    })
}

/// Every scene: the benchmark scenes, the showcase, a Khronos glTF sample and the sphere at
/// three tessellation levels.
pub fn all(root: &Path) -> Result<Vec<ReportScene>, Error> {
    let mut out = Vec::new();
    let dir = root.join("assets/bench");
    // The benchmark scenes' meshes are generated (and git-ignored): written where missing.
    let generated = dir.join("generated");
    kappa::bench_meshes::ensure(&generated)
        .map_err(|e| Error::Write { path: generated.clone(), reason: e.to_string() })?;
    let mut bench: Vec<_> = std::fs::read_dir(&dir)
        .map_err(|e| Error::Backend(format!("{}: {e}", dir.display())))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    bench.sort();
    let named = bench
        .into_iter()
        .chain([root.join("assets/scenes/showcase.toml"), root.join("assets/models/khronos/OrientationTest.gltf")]);
    for path in named {
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let build = from_file(path);
        out.push(ReportScene { name, build: build.clone(), reference: build });
    }
    let finest = sphere(256);
    for segments in [16, 48, 256] {
        out.push(ReportScene {
            name: format!("sphere-{segments}"),
            build: sphere(segments),
            reference: finest.clone(),
        });
    }
    Ok(out)
}
