//! A heavy tile (most of the frame's triangles in one 64×64 tile) is split into parts rendered
//! as separate jobs, and the split changes no pixel: the image is bit-identical to the one
//! rendered on one thread, where nothing is split.

mod common;

use common::{draw, shiny};
use glam::{Mat4, Vec3};
use lighting_math::Light;
use material::shapes;
use material::{Camera, Extras, Frame, Output, ShadingMode};
use raster_cpu::Renderer;

/// A row of dense spheres along one ray from the eye, all inside the tile at (64..128, 0..64)
/// of a 256×128 image, lit per pixel.
fn heavy_frame() -> Frame {
    let f = 64.0 / (22.5f32).to_radians().tan(); // focal length in pixels (height 128, 45°)
    // The tile's centre, (96, 32), relative to the image centre (128, 64), y up.
    let ray = Vec3::new(-32.0 / f, 32.0 / f, -1.0);
    let mut draws = Vec::new();
    for k in 0..12 {
        let d = 5.5 + 1.5 * k as f32;
        let m = Mat4::from_translation(ray * d);
        draws.push(draw(shapes::uv_sphere(1.0, 48, 24), m, shiny(Vec3::new(0.9, 0.4, 0.2)), ShadingMode::Phong));
    }
    Frame {
        camera: Camera { eye: Vec3::ZERO, target: Vec3::NEG_Z, fov_y_deg: 45.0, far: 200.0, ..Camera::default() },
        output: Output { width: 256, height: 128, extras: Extras::ALL, ..Output::default() },
        lights: vec![Light::point(Vec3::new(2.0, 3.0, 2.0), Vec3::ONE, 1.0), Light::ambient(Vec3::ONE, 0.1)],
        draws,
        ..Frame::default()
    }
}

fn render_on(threads: usize, frame: &Frame) -> (material::Rendered, raster_cpu::RenderStats) {
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    pool.install(|| {
        let mut r = Renderer::new();
        let image = r.render(frame).unwrap();
        (image, r.last_stats())
    })
}

#[test]
fn a_heavy_tile_is_split_without_changing_a_pixel() {
    let frame = heavy_frame();
    let (one, one_stats) = render_on(1, &frame);
    let (two, two_stats) = render_on(2, &frame);
    let tiles = 4 * 2;
    assert_eq!(one_stats.tile_jobs, tiles, "one thread: one job per tile");
    assert_eq!(two_stats.tile_jobs, tiles - 1 + 4, "two threads: the heavy tile in four 32×32 parts");
    assert!(two_stats.pixels_lit > 1000, "the spheres cover the tile: {} pixels lit", two_stats.pixels_lit);
    assert_eq!(one.rgba8, two.rgba8);
    assert_eq!(one.linear, two.linear);
    assert_eq!(one.depth, two.depth);
    assert_eq!((one_stats.pixels_visible, one_stats.pixel_lights), (two_stats.pixels_visible, two_stats.pixel_lights));
    let (eight, eight_stats) = render_on(8, &frame);
    assert_eq!(eight_stats.tile_jobs, tiles - 1 + 16, "more than four threads: 16×16 parts");
    assert_eq!(one.rgba8, eight.rgba8);
}
