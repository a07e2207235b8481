//! Golden images of the shipped scenes through the whole pipeline (scene file → world →
//! frame → CPU backend). A missing reference fails; `BLESS=1` writes it. On a mismatch,
//! `*-actual.png` and `*-diff.png` are written next to the reference.

#![cfg(feature = "cpu")]

use kappa::scene::Scene;
use kappa::{BackendChoice, select_backend};
use std::path::{Path, PathBuf};

mod common;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn check(scene_file: &str, name: &str, width: u32, height: u32) {
    let mut scene = Scene::load(&root().join(scene_file)).unwrap_or_else(|e| panic!("{e}"));
    scene.set_size(width, height);
    let mut backend = select_backend(BackendChoice::Cpu).unwrap().backend;
    let (image, _) = kappa::render_scene(&mut scene, backend.as_mut()).unwrap();
    common::golden::compare(&root().join("tests/golden"), name, &image);
}

#[test]
fn showcase() {
    check("assets/scenes/showcase.toml", "showcase", 320, 240);
}

#[test]
fn gltf_lights_scene() {
    check("assets/scenes/lights-gltf.toml", "lights-gltf", 240, 160);
}

#[test]
fn references_exist_for_every_golden_test() {
    for name in ["showcase", "lights-gltf"] {
        assert!(
            Path::new(&root().join(format!("tests/golden/{name}.png"))).exists() || common::golden::blessing(),
            "tests/golden/{name}.png is missing: run with BLESS=1 to create it"
        );
    }
}

/// The README's contact sheet (`docs/examples.png`) is the examples' golden pictures, scaled to
/// 400 pixels wide, two to a row: it cannot fall behind them.
#[test]
fn the_readme_contact_sheet_shows_the_examples_goldens() {
    use kappa::material::Rendered;
    use kappa::sheet::{Panel, compose};
    let names = [
        "shading_modes",
        "light_types",
        "phong_terms",
        "shininess",
        "attenuation_and_cones",
        "materials",
        "small_game",
        "textures",
    ];
    let panels: Vec<Panel> = names
        .iter()
        .map(|name| {
            let path = root().join(format!("tests/golden/examples/{name}.png"));
            let img = image::open(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display())).to_rgba8();
            let h = (img.height() as f64 * 400.0 / img.width() as f64).round() as u32;
            let small = image::imageops::resize(&img, 400, h, image::imageops::FilterType::Triangle);
            Panel::new(*name, Rendered { width: 400, height: h, rgba8: small.into_raw(), ..Rendered::default() })
        })
        .collect();
    common::golden::compare(&root().join("docs"), "examples", &compose(&panels, 2));
}

/// Every model of `assets/models/` (and `assets/models/khronos/`) as `kappa render MODEL` shows
/// it, with the automatic camera and the default lights, on one contact sheet: `docs/models.png`
/// is its golden image (the default look a person sees first).
#[test]
fn the_models_contact_sheet_shows_every_model_with_the_default_look() {
    use kappa::sheet::{Panel, compose};
    let mut files: Vec<PathBuf> = ["assets/models", "assets/models/khronos"]
        .iter()
        .flat_map(|d| std::fs::read_dir(root().join(d)).unwrap().map(|e| e.unwrap().path()))
        .filter(|p| p.extension().is_some_and(|e| e == "gltf" || e == "glb"))
        .collect();
    files.sort();
    assert!(files.len() >= 15, "{} models", files.len());
    let mut backend = select_backend(BackendChoice::Cpu).unwrap().backend;
    let panels: Vec<Panel> = files
        .iter()
        .map(|p| {
            let mut scene = Scene::load(p).unwrap_or_else(|e| panic!("{e}"));
            scene.set_size(200, 150);
            let (image, _) = kappa::render_scene(&mut scene, backend.as_mut()).unwrap();
            Panel::new(p.file_stem().unwrap().to_string_lossy(), image)
        })
        .collect();
    common::golden::compare(&root().join("docs"), "models", &compose(&panels, 4));
}
