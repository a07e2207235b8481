//! Golden images of the shipped scenes through the whole pipeline (scene file → world →
//! frame → CPU backend). A missing reference fails; `BLESS=1` writes it. On a mismatch,
//! `*-actual.png` and `*-diff.png` are written next to the reference.

#![cfg(feature = "cpu")]

use kappa::scene::Scene;
use kappa::{BackendChoice, select_backend};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Largest per-channel difference tolerated, and the share of pixels that may exceed it
/// (rasterization may shift single edge pixels between SIMD levels).
const CHANNEL_TOLERANCE: u8 = 3;
const PIXEL_SHARE: f64 = 0.002;

fn check(scene_file: &str, name: &str, width: u32, height: u32) {
    let mut scene = Scene::load(&root().join(scene_file)).unwrap_or_else(|e| panic!("{e}"));
    scene.set_size(width, height);
    let mut backend = select_backend(BackendChoice::Cpu).unwrap().backend;
    let (image, _) = kappa::render_scene(&mut scene, backend.as_mut()).unwrap();
    let actual = image::RgbaImage::from_raw(image.width, image.height, image.rgba8).unwrap();
    let dir = root().join("tests/golden");
    let reference = dir.join(format!("{name}.png"));
    if std::env::var_os("BLESS").is_some_and(|v| v == "1") {
        actual.save(&reference).unwrap();
        return;
    }
    let Ok(expected) = image::open(&reference) else {
        panic!("{} is missing: run with BLESS=1 to create it", reference.display());
    };
    let expected = expected.to_rgba8();
    assert_eq!(expected.dimensions(), actual.dimensions(), "size differs from {}", reference.display());
    let mut diff = image::RgbaImage::new(width, height);
    let mut bad = 0usize;
    for (x, y, a) in actual.enumerate_pixels() {
        let e = expected.get_pixel(x, y);
        let d = (0..3).map(|c| a[c].abs_diff(e[c])).max().unwrap_or(0);
        if d > CHANNEL_TOLERANCE {
            bad += 1;
        }
        let v = (d as u32 * 8).min(255) as u8;
        diff.put_pixel(x, y, image::Rgba([v, v, v, 255]));
    }
    let allowed = (PIXEL_SHARE * (width * height) as f64) as usize;
    if bad > allowed {
        let side = |suffix: &str| dir.join(format!("{name}-{suffix}.png"));
        actual.save(side("actual")).unwrap();
        diff.save(side("diff")).unwrap();
        panic!(
            "{name}: {bad} pixels differ by more than {CHANNEL_TOLERANCE} (allowed {allowed}); see {} (BLESS=1 to accept)",
            side("diff").display()
        );
    }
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
            Path::new(&root().join(format!("tests/golden/{name}.png"))).exists() || std::env::var_os("BLESS").is_some()
        );
    }
}
