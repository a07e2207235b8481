//! Embedding kappa in a loop: load the showcase, then each frame move a light, swap a
//! material, gather and render, and write the frames as PNGs.
//!
//! `cargo run --release --example orbit -- [FRAMES] [OUT_DIR]` (defaults: 8 frames into
//! `target/orbit/`).

use kappa::glam::Vec3;
use kappa::lighting_math::Light;
use kappa::material::Material;
use kappa::scene::{LightSource, Name, Scene, Transform};
use kappa::{BackendChoice, Error};
use std::path::PathBuf;

fn main() -> Result<(), Error> {
    let mut args = std::env::args().skip(1);
    let frames: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(8);
    let out = PathBuf::from(args.next().unwrap_or_else(|| "target/orbit".into()));
    std::fs::create_dir_all(&out).map_err(|e| Error::Write { path: out.clone(), reason: e.to_string() })?;

    let mut scene = Scene::load(std::path::Path::new("assets/scenes/showcase.toml"))?;
    scene.set_size(320, 240);
    // A small green light that circles the objects, defined at its rig's origin.
    let lamp = scene.world.spawn((
        LightSource(Light::point(Vec3::ZERO, Vec3::new(0.2, 1.0, 0.3), 2.0)),
        Transform::default(),
        Name("orbiting lamp".into()),
    ));
    // The chrome sphere's drawn primitive (the third object of the scene file).
    let sphere = scene
        .world
        .query::<(kappa::hecs::Entity, &Name, &kappa::scene::MeshHandle)>()
        .iter()
        .find(|(_, n, _)| n.0.starts_with("object[2]/"))
        .map(|(e, ..)| e);

    let selected = kappa::select_backend(BackendChoice::Auto)?;
    if let Some(note) = &selected.fallback {
        eprintln!("{note}");
    }
    let mut backend = selected.backend;
    for i in 0..frames {
        let angle = i as f32 / frames as f32 * std::f32::consts::TAU;
        if let Ok(mut t) = scene.world.get::<&mut Transform>(lamp) {
            t.translation = Vec3::new(3.0 * angle.cos(), 1.5, 3.0 * angle.sin());
        }
        if let (Some(e), true) = (sphere, i == frames / 2) {
            let _ = scene.world.insert_one(e, Material::preset("ruby").unwrap_or_default());
        }
        let (frame, report) = scene.frame_report();
        let image = backend.render(&frame)?;
        let path = out.join(format!("frame-{i:03}.png"));
        kappa::save_png(&image, &path)?;
        println!("{}: {} draws, {} lights", path.display(), report.draws, report.lights.total());
    }
    Ok(())
}
