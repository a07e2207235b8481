//! Far from the origin, kappa holds where `f32` pipelines break (issue: a unit sphere with one
//! point light and the camera 4 units away, moved as a whole to x = z = offset).
//!
//! Two paths are checked, on every backend compiled in (the GPU one when an adapter exists;
//! `KAPPA_REQUIRE_GPU=1` makes its absence a failure):
//! - **scene**: the world built through the hecs API with `f64` translations (offsets with a
//!   fraction, 10⁷ + 0.37, that no `f32` holds), gathered in eye space by the lighting system;
//! - **frame**: a backend-neutral `Frame` built by hand in world space at whole offsets (exact
//!   in `f32`), which each backend moves to eye space itself (`material::EyeSpace`).
//!
//! Each image is compared with the same scene at the origin: at 10⁵, 10⁶ and 10⁷ at most
//! [`MAX_OFF`] of the pixels may differ by more than [`CHANNEL`]/255 (before eye space, 3.5 % did
//! at 10⁶ and 22 % at 10⁷). The per-pixel share is printed for the closing note.

#![cfg(feature = "cpu")]

use kappa::glam::{DVec3, Vec3};
use kappa::lighting_math::Light;
use kappa::material::{Camera, Draw, Encoding, Extras, Frame, Material, Output, Rendered, ShadingMode, shapes};
use kappa::scene::{LightSource, MeshHandle, Scene, Transform};
use kappa::{Backend, BackendChoice, select_backend};
use std::sync::Arc;

/// Per-channel difference (in 1/255) above which a pixel counts as off.
const CHANNEL: u8 = 3;
/// The share of pixels allowed off against the scene at the origin.
const MAX_OFF: f64 = 1e-4;
const SIZE: (u32, u32) = (160, 120);
const OFFSETS: [f64; 3] = [1e5, 1e6, 1e7];

fn output() -> Output {
    Output { width: SIZE.0, height: SIZE.1, background: Vec3::ZERO, encoding: Encoding::Srgb, extras: Extras::NONE }
}

fn shiny() -> Material {
    Material::new(Vec3::splat(0.1), Vec3::new(0.8, 0.5, 0.3), Vec3::splat(0.8), Vec3::ZERO, 60.0).unwrap()
}

/// The scene through the API, offset by `(o, 0, o)`: sphere at the offset, light at offset +
/// (2, 3, 4), camera at offset + (0, 0, 4) looking at the sphere, all placed by `f64`
/// translations.
fn scene_frame(o: f64) -> Frame {
    let mut scene = Scene::new();
    let at = |x: f64, y: f64, z: f64| Transform::from_translation(DVec3::new(o + x, y, o + z));
    let sphere = MeshHandle::new(shapes::uv_sphere(1.0, 48, 24));
    scene.world.spawn((sphere, at(0.0, 0.0, 0.0), shiny(), kappa::scene::Shading::fixed(ShadingMode::Phong)));
    scene.world.spawn((LightSource(Light::point(Vec3::ZERO, Vec3::ONE, 1.0)), at(2.0, 3.0, 4.0)));
    let camera = Camera { eye: Vec3::ZERO, target: Vec3::NEG_Z, ..Camera::default() };
    scene.world.spawn((camera, at(0.0, 0.0, 4.0)));
    scene.settings.output = output();
    scene.frame()
}

/// The same scene as a hand-built world-space frame at `(o, 0, o)` (`o` whole, exact in f32).
fn world_frame(o: f32) -> Frame {
    let c = Vec3::new(o, 0.0, o);
    let draw = Draw {
        mesh: Arc::new(shapes::uv_sphere(1.0, 48, 24)),
        transform: kappa::glam::Mat4::from_translation(c),
        material: shiny(),
        shading: ShadingMode::Phong,
        textures: material::Textures::NONE,
    };
    Frame {
        camera: Camera { eye: c + Vec3::new(0.0, 0.0, 4.0), target: c, ..Camera::default() },
        output: output(),
        lights: vec![Light::point(c + Vec3::new(2.0, 3.0, 4.0), Vec3::ONE, 1.0)],
        draws: vec![draw],
        ..Frame::default()
    }
}

/// The share of pixels differing by more than CHANNEL in any channel.
fn off(a: &Rendered, b: &Rendered) -> f64 {
    let bad = a
        .rgba8
        .chunks(4)
        .zip(b.rgba8.chunks(4))
        .filter(|(p, q)| p.iter().zip(*q).any(|(x, y)| x.abs_diff(*y) > CHANNEL))
        .count();
    bad as f64 / (a.rgba8.len() / 4) as f64
}

fn lit(r: &Rendered) -> usize {
    r.rgba8.chunks(4).filter(|p| p[0] > 40).count()
}

fn check(backend: &mut dyn Backend, path: &str, frame: impl Fn(f64) -> Frame) {
    let origin = backend.render(&frame(0.0)).unwrap();
    assert!(lit(&origin) > 2000, "{path}: the sphere at the origin is lit ({} pixels)", lit(&origin));
    for o in OFFSETS {
        let far = backend.render(&frame(o)).unwrap_or_else(|e| panic!("{path} at {o}: {e}"));
        let share = off(&origin, &far);
        println!("{} {path}: offset {o:e}: {:.4} % of pixels off by > {CHANNEL}/255", backend.name(), share * 100.0);
        assert!(share <= MAX_OFF, "{} {path} at {o:e}: {:.3} % of pixels off", backend.name(), share * 100.0);
    }
}

fn each_backend(mut f: impl FnMut(&mut dyn Backend)) {
    f(select_backend(BackendChoice::Cpu).unwrap().backend.as_mut());
    #[cfg(feature = "wgpu")]
    match select_backend(BackendChoice::Wgpu) {
        Ok(mut gpu) => f(gpu.backend.as_mut()),
        Err(e) => {
            assert!(std::env::var("KAPPA_REQUIRE_GPU").as_deref() != Ok("1"), "KAPPA_REQUIRE_GPU=1 but: {e}");
            println!("skipping the GPU backend: {e}");
        }
    }
    #[cfg(not(feature = "wgpu"))]
    println!("skipping the GPU backend: not compiled in (build with --features wgpu)");
}

#[test]
fn a_scene_far_from_the_origin_renders_as_at_the_origin() {
    // The fraction that an f32 at 10⁷ cannot hold (its step there is 1).
    each_backend(|b| check(b, "scene", |o| scene_frame(if o == 0.0 { 0.0 } else { o + 0.37 })));
}

#[test]
fn a_world_space_frame_far_from_the_origin_renders_as_at_the_origin() {
    each_backend(|b| check(b, "frame", |o| world_frame(o as f32)));
}

#[test]
fn the_gathered_frame_is_in_eye_space() {
    let f = scene_frame(1e7 + 0.37);
    assert_eq!(f.origin, DVec3::new(1e7 + 0.37, 0.0, 1e7 + 4.37));
    assert_eq!(f.camera.eye, Vec3::ZERO);
    assert_eq!(f.draws[0].transform.w_axis.truncate(), Vec3::new(0.0, 0.0, -4.0));
    assert_eq!(f.lights[0].position(), Some(Vec3::new(2.0, 3.0, 0.0)));
}
