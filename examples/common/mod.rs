//! What the lecture examples share: their command line, a small scene builder, rendering a
//! scene into a labelled panel, and writing or showing the picture. Each example's lesson is in
//! its own file.
#![allow(dead_code)]

use clap::Parser;
use kappa::prelude::*;
use kappa::sheet::Panel;
use kappa::window::WindowOptions;
use std::path::PathBuf;
use std::process::ExitCode;

/// The command line of every lecture example.
#[derive(Parser, Debug)]
pub struct Args {
    /// Where to write the picture (default: target/examples/NAME.png).
    #[arg(short = 'o', long = "output", value_name = "OUT.png")]
    pub out: Option<PathBuf>,
    /// The backend drawing the panels.
    #[arg(long, value_name = "cpu|wgpu|auto", default_value = "cpu", value_parser = backend)]
    pub backend: BackendChoice,
    /// Also show the picture in a window.
    #[arg(long)]
    pub window: bool,
    /// With --window: close it after this many frames.
    #[arg(long, requires = "window")]
    pub frames: Option<u64>,
}

fn backend(v: &str) -> Result<BackendChoice, String> {
    v.parse().map_err(|e: Error| e.to_string())
}

/// Runs an example: draws `picture` with the chosen backend, writes it, shows it with --window.
pub fn run(name: &str, picture: fn(&mut dyn Backend) -> Result<Rendered, Error>) -> ExitCode {
    match try_run(name, picture) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{name}: {e}");
            ExitCode::FAILURE
        }
    }
}

fn try_run(name: &str, picture: fn(&mut dyn Backend) -> Result<Rendered, Error>) -> Result<(), Error> {
    let args = Args::parse();
    let selected = select_backend(args.backend)?;
    if let Some(note) = &selected.fallback {
        eprintln!("{name}: {note}");
    }
    let mut backend = selected.backend;
    let sheet = picture(backend.as_mut())?;
    let out = args.out.unwrap_or_else(|| PathBuf::from(format!("target/examples/{name}.png")));
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::Write { path: dir.to_path_buf(), reason: e.to_string() })?;
    }
    save_png(&sheet, &out)?;
    println!("{name}: wrote {} ({}x{}, {})", out.display(), sheet.width, sheet.height, backend.description());
    if args.window {
        let options = WindowOptions {
            title: name.into(),
            size: (sheet.width, sheet.height),
            frames: args.frames,
            ..WindowOptions::default()
        };
        kappa::window::show(options, |_, image| {
            if image.width == 0 {
                *image = sheet.clone();
            }
            Control::Continue
        })?;
    }
    Ok(())
}

/// An empty scene of `width`×`height` pixels, seen from `eye` looking at `target`, with a dark
/// grey background.
pub fn scene(width: u32, height: u32, eye: Vec3, target: Vec3) -> Scene {
    let mut scene = Scene::new();
    scene.set_size(width, height);
    scene.settings.output.background = Vec3::splat(0.015);
    scene.set_camera(Camera { eye, target, fov_y_deg: 40.0, ..Camera::default() });
    scene
}

/// Spawns `mesh` at `at` with `material`.
pub fn object(scene: &mut Scene, mesh: Mesh, at: Vec3, material: Material) -> Entity {
    scene.world.spawn((MeshHandle::new(mesh), Transform::from_translation(at), material))
}

/// Spawns `light`.
pub fn light(scene: &mut Scene, light: Light) -> Entity {
    scene.world.spawn((LightSource(light),))
}

/// Renders `scene` into a panel labelled `label`.
pub fn panel(backend: &mut dyn Backend, scene: &mut Scene, label: impl Into<String>) -> Result<Panel, Error> {
    Ok(Panel::new(label, backend.render(&scene.frame())?))
}

/// A material from its colours (`Material::new` rejects only negative or non-finite values,
/// which these examples never pass).
pub fn material(ambient: Vec3, diffuse: Vec3, specular: Vec3, shininess: f32) -> Material {
    Material::new(ambient, diffuse, specular, Vec3::ZERO, shininess).unwrap_or_default()
}

/// The `main` of a lecture example (see [`run`]) and its test: its picture, drawn on the CPU,
/// matches its golden image in `tests/golden/examples/`.
macro_rules! lecture_example {
    ($name:literal, $picture:ident) => {
        fn main() -> std::process::ExitCode {
            common::run($name, $picture)
        }

        #[cfg(test)]
        mod golden_test {
            #[test]
            fn picture_matches_its_golden() {
                super::common::golden($name, super::$picture);
            }
        }
    };
}
pub(crate) use lecture_example;

/// The golden test of [`lecture_example`].
#[cfg(test)]
pub fn golden(name: &str, picture: fn(&mut dyn Backend) -> Result<Rendered, Error>) {
    let mut backend = select_backend(BackendChoice::Cpu).unwrap().backend;
    let image = picture(backend.as_mut()).unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/examples");
    golden::compare(&dir, name, &image);
}

#[cfg(test)]
#[path = "../../tests/common/golden.rs"]
mod golden;
