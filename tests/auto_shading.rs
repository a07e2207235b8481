//! `mode = "auto"` on scenes built to need each mode, checked in both directions by rendering
//! through raster-cpu: the chosen mode's image is within `max_error` (1/255, 8-bit sRGB) of the
//! Phong image on all but [`MAX_SHARE`] of the pixels, and where a cheaper mode was passed over
//! (flat on the fine sphere; flat and Gouraud on the shiny coarse one), that mode's image
//! exceeds it on far more.
//!
//! The per-case errors are printed (`cargo test --test auto_shading -- --nocapture`).

#![cfg(feature = "cpu")]

use kappa::glam::{Quat, Vec3};
use kappa::lighting_math::Light;
use kappa::material::{Camera, Encoding, Extras, Material, Output, Rendered, ShadingMode, shapes};
use kappa::scene::{DEFAULT_MAX_ERROR, LightSource, MeshHandle, Scene, Shading, ShadingChoice, Transform};
use kappa::{BackendChoice, select_backend};

/// The share of pixels allowed beyond `max_error` for the chosen mode: the terminator, where
/// `N·L` crosses 0 and no per-vertex or per-triangle mode follows the kink.
const MAX_SHARE: f64 = 0.005;
/// The share of pixels beyond `max_error` that shows a passed-over mode was rightly passed over
/// (twice what the chosen mode is allowed).
const MIN_SHARE_REJECTED: f64 = 2.0 * MAX_SHARE;
const SIZE: (u32, u32) = (160, 120);
/// `max_error` in 8-bit steps.
const STEPS: u8 = 1;

fn scene(mesh: kappa::material::Mesh, material: Material, rotation: Quat, camera: Camera, lights: &[Light]) -> Scene {
    let mut s = Scene::new();
    s.settings.output = Output {
        width: SIZE.0,
        height: SIZE.1,
        background: Vec3::ZERO,
        encoding: Encoding::Srgb,
        extras: Extras::NONE,
    };
    s.world.spawn((
        MeshHandle::new(mesh),
        material,
        Transform::default().with_rotation(rotation),
        Shading(ShadingChoice::AUTO),
    ));
    for l in lights {
        s.world.spawn((LightSource(*l),));
    }
    s.set_camera(camera);
    s
}

fn matte() -> Material {
    Material::new(Vec3::splat(0.2), Vec3::new(0.7, 0.5, 0.3), Vec3::ZERO, Vec3::ZERO, 1.0).unwrap()
}

/// The share of pixels whose channels differ by more than [`STEPS`], and the largest difference.
fn off(a: &Rendered, b: &Rendered) -> (f64, u8) {
    let mut bad = 0usize;
    let mut worst = 0u8;
    for (p, q) in a.rgba8.chunks(4).zip(b.rgba8.chunks(4)) {
        let d = p.iter().zip(q).map(|(x, y)| x.abs_diff(*y)).max().unwrap_or(0);
        worst = worst.max(d);
        bad += usize::from(d > STEPS);
    }
    (bad as f64 / (a.rgba8.len() / 4) as f64, worst)
}

fn covered(r: &Rendered) -> usize {
    r.rgba8.chunks(4).filter(|p| p[..3].iter().any(|&c| c > 0)).count()
}

/// Gathers with auto (returning what it chose, and the report's line), then renders each mode.
fn check(name: &str, mut scene: Scene, want: ShadingMode) {
    let (frame, report) = scene.frame_report();
    assert_eq!(frame.draws.len(), 1, "{name}: {report}");
    let chosen = frame.draws[0].shading;
    let auto = &report.auto[0];
    println!("{name}: {auto}");
    assert_eq!(chosen, want, "{name}: auto chose {} ({auto})", chosen.name());
    if want == ShadingMode::Gouraud {
        assert!(auto.estimate.triangle_px < 3.0, "{name}: triangles of {} px", auto.estimate.triangle_px);
    }
    assert_eq!(auto.mode, chosen);

    let mut backend = select_backend(BackendChoice::Cpu).unwrap().backend;
    let mut render = |mode: ShadingMode| {
        scene.force_shading(mode);
        backend.render(&scene.frame()).unwrap()
    };
    let phong = render(ShadingMode::Phong);
    assert!(covered(&phong) > 3000, "{name}: the object covers {} pixels", covered(&phong));
    if chosen != ShadingMode::Phong {
        let (share, worst) = off(&render(chosen), &phong);
        println!(
            "{name}: {} against phong: {:.3} % of pixels off by > {STEPS}/255 (worst {worst}/255)",
            chosen.name(),
            share * 100.0
        );
        assert!(share <= MAX_SHARE, "{name}: {} is off on {:.3} % of pixels", chosen.name(), share * 100.0);
    }
    for cheaper in [ShadingMode::Flat, ShadingMode::Gouraud] {
        if cheaper as u8 >= chosen as u8 {
            continue;
        }
        let (share, worst) = off(&render(cheaper), &phong);
        println!(
            "{name}: {} (passed over) against phong: {:.3} % off by > {STEPS}/255 (worst {worst}/255)",
            cheaper.name(),
            share * 100.0
        );
        assert!(share >= MIN_SHARE_REJECTED, "{name}: {} would have done ({:.3} % off)", cheaper.name(), share * 100.0);
    }
}

#[test]
fn a_faceted_matte_cube_under_a_directional_light_is_flat() {
    let camera = Camera { eye: Vec3::new(2.5, 2.0, 3.5), target: Vec3::ZERO, ..Camera::default() };
    let lights = [Light::directional(Vec3::new(-0.4, -1.0, -0.6), Vec3::ONE, 0.8), Light::ambient(Vec3::ONE, 0.2)];
    check("cube", scene(shapes::cube(0.8), matte(), Quat::from_rotation_y(0.3), camera, &lights), ShadingMode::Flat);
}

#[test]
fn a_fine_matte_sphere_of_small_triangles_is_gouraud() {
    // 256×128: the longest edges span under 3 pixels at the sphere's nearest depth (most are
    // 1 to 2 pixels).
    let camera = Camera { eye: Vec3::new(0.0, 0.0, 4.0), target: Vec3::ZERO, ..Camera::default() };
    let lights = [Light::point(Vec3::new(2.0, 2.5, 5.0), Vec3::ONE, 0.9), Light::ambient(Vec3::ONE, 0.15)];
    let s = scene(shapes::uv_sphere(1.0, 256, 128), matte(), Quat::from_rotation_x(0.4), camera, &lights);
    check("fine sphere", s, ShadingMode::Gouraud);
}

#[test]
fn a_coarse_sphere_with_a_sharp_highlight_close_up_is_phong() {
    let camera = Camera { eye: Vec3::new(0.0, 0.0, 3.0), target: Vec3::ZERO, ..Camera::default() };
    let shiny = Material::new(Vec3::splat(0.1), Vec3::new(0.6, 0.2, 0.2), Vec3::splat(0.8), Vec3::ZERO, 150.0).unwrap();
    let lights = [Light::point(Vec3::new(1.5, 1.5, 4.0), Vec3::ONE, 1.0), Light::ambient(Vec3::ONE, 0.1)];
    let s = scene(shapes::uv_sphere(1.0, 16, 8), shiny, Quat::IDENTITY, camera, &lights);
    check("coarse shiny sphere", s, ShadingMode::Phong);
}

#[test]
fn a_looser_bound_lets_the_shiny_sphere_go_cheaper_and_the_default_is_one_step() {
    assert_eq!(DEFAULT_MAX_ERROR, 1.0 / 255.0);
    let camera = Camera { eye: Vec3::new(0.0, 0.0, 3.0), target: Vec3::ZERO, ..Camera::default() };
    let shiny = Material::new(Vec3::splat(0.1), Vec3::new(0.6, 0.2, 0.2), Vec3::splat(0.8), Vec3::ZERO, 150.0).unwrap();
    let lights = [Light::point(Vec3::new(1.5, 1.5, 4.0), Vec3::ONE, 1.0)];
    let mut s = scene(shapes::uv_sphere(1.0, 16, 8), shiny, Quat::IDENTITY, camera, &lights);
    s.force_shading(ShadingChoice::Auto { max_error: 1.0 });
    assert_eq!(s.frame().draws[0].shading, ShadingMode::Flat);
}
