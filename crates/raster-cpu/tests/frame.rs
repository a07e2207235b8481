//! Frame-level behaviour: errors, skipped meshes, non-finite input, depth test, encoding,
//! statistics, and renderer reuse.

mod common;

use common::{draw, empty_frame, light, scene, screen_mesh};
use glam::{Mat4, Vec3};
use material::shapes;
use material::{Encoding, Material, Mesh, Rendered, ShadingMode};
use raster_cpu::{RasterError, Renderer, render_reference};

#[test]
fn output_and_camera_errors() {
    let mut r = Renderer::new();
    let mut f = empty_frame(0, 10);
    assert!(matches!(r.render(&f), Err(RasterError::Output(material::OutputError::Empty { width: 0, height: 10 }))));
    f.output.width = 20_000;
    assert!(matches!(r.render(&f), Err(RasterError::Output(material::OutputError::TooLarge { .. }))));
    f.output.width = 16384;
    f.output.height = 16384;
    assert!(matches!(r.render(&f), Err(RasterError::Output(material::OutputError::TooLarge { .. }))));
    let mut f = empty_frame(8, 8);
    f.camera.near = 0.0;
    let e = r.render(&f).unwrap_err();
    assert!(matches!(&e, RasterError::Camera { field: "near", .. }), "{e}");
    f.camera.near = 0.1;
    f.camera.fov_y_deg = f32::NAN;
    assert!(matches!(render_reference(&f), Err(RasterError::Camera { field: "fov_y_deg", .. })));
}

#[test]
fn invalid_meshes_are_skipped_and_bad_triangles_dropped() {
    let mut f = scene(64, 48, ShadingMode::Phong, light("point"));
    let good = Renderer::new().render(&f).unwrap();
    let mut bad = shapes::cube(0.5);
    bad.indices.push(1000);
    bad.indices.extend([0, 1]);
    f.draws.push(draw(bad, Mat4::IDENTITY, Material::default(), ShadingMode::Flat));
    let mut short = shapes::cube(0.5);
    short.normals.pop();
    f.draws.push(draw(short, Mat4::IDENTITY, Material::default(), ShadingMode::Gouraud));
    // Non-finite and degenerate triangles.
    let weird = Mesh {
        positions: vec![
            Vec3::new(f32::NAN, 0.0, 0.0),
            Vec3::ONE,
            Vec3::Y,
            Vec3::splat(f32::INFINITY),
            Vec3::X,
            Vec3::X * 2.0,
        ],
        normals: vec![Vec3::Z, Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ZERO, Vec3::Z, Vec3::Z, Vec3::Z],
        colors: None,
        indices: vec![0, 1, 2, 3, 4, 5, 1, 4, 5, 4, 4, 4, 2, 2, 1],
        ..Default::default()
    };
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        f.draws.push(draw(weird.clone(), Mat4::IDENTITY, Material::default(), mode));
    }
    f.draws.push(draw(shapes::cube(1.0), Mat4::from_scale(Vec3::ZERO), Material::default(), ShadingMode::Phong));
    f.draws.push(draw(
        shapes::cube(1.0),
        Mat4::from_scale(Vec3::splat(f32::NAN)),
        Material::default(),
        ShadingMode::Gouraud,
    ));
    let mut r = Renderer::new();
    let img = r.render(&f).unwrap();
    assert_eq!(r.last_stats().draws_skipped, 2);
    // Only the collinear-free finite triangle (1, 4, 5) of `weird` may add pixels: its normal at
    // vertex 1 is NaN (lit as degenerate: finite ambient only), so nothing is NaN.
    assert!(img.linear.iter().flatten().all(|c| c.is_finite()), "NaN leaked into the image");
    let differs = img.rgba8.chunks(4).zip(good.rgba8.chunks(4)).filter(|(a, b)| a != b).count();
    assert!(differs < 64 * 48 / 4, "the skipped draws changed {differs} pixels");
}

#[test]
fn depth_test_is_less_and_order_independent() {
    let f = empty_frame(32, 32);
    let near =
        screen_mesh(&f, &[[(0.0, 0.0), (0.0, 32.0), (32.0, 32.0)], [(0.0, 0.0), (32.0, 32.0), (32.0, 0.0)]], 0.3);
    let far = screen_mesh(&f, &[[(0.0, 0.0), (0.0, 32.0), (32.0, 32.0)], [(0.0, 0.0), (32.0, 32.0), (32.0, 0.0)]], 0.6);
    let red = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::X, 1.0).unwrap();
    let green = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::Y, 1.0).unwrap();
    for order in [[0, 1], [1, 0]] {
        let mut g = f.clone();
        let d = [
            draw(near.clone(), Mat4::IDENTITY, red, ShadingMode::Flat),
            draw(far.clone(), Mat4::IDENTITY, green, ShadingMode::Phong),
        ];
        g.draws = order.iter().map(|&i| d[i].clone()).collect();
        let img = Renderer::new().render(&g).unwrap();
        assert!(img.linear.iter().all(|c| *c == [1.0, 0.0, 0.0]), "order {order:?}");
        assert!(img.depth.iter().all(|z| (z - 0.3).abs() < 1e-5));
    }
    // Equal depth: the first draw wins (the test is strict).
    let mut g = f.clone();
    g.draws = vec![
        draw(near.clone(), Mat4::IDENTITY, green, ShadingMode::Flat),
        draw(near, Mat4::IDENTITY, red, ShadingMode::Gouraud),
    ];
    let img = Renderer::new().render(&g).unwrap();
    assert!(img.linear.iter().all(|c| *c == [0.0, 1.0, 0.0]));
}

#[test]
fn encoding_matches_rendered_from_linear() {
    for encoding in [Encoding::Srgb, Encoding::Linear] {
        let mut f = scene(80, 60, ShadingMode::Phong, light("mixed"));
        f.output.encoding = encoding;
        let img = Renderer::new().render(&f).unwrap();
        let expect = Rendered::from_linear(img.width, img.height, img.linear.clone(), img.depth.clone(), encoding);
        assert_eq!(img, expect);
        let bg = f.output.background;
        assert_eq!(img.linear[0], bg.to_array());
        assert_eq!(img.depth[0], 1.0);
    }
}

#[test]
fn stats_and_reuse() {
    let mut r = Renderer::new();
    let big = scene(120, 90, ShadingMode::Gouraud, light("range"));
    let first = r.render(&big).unwrap();
    let s = r.last_stats();
    assert_eq!(s.triangles_in, big.triangle_count());
    assert!(s.triangles_rasterized > 0 && s.triangles_rasterized <= s.triangles_in);
    assert_eq!(s.pixels_visible, first.depth.iter().filter(|&&d| d < 1.0).count());
    // A smaller frame in between must not leave anything behind.
    r.render(&scene(17, 9, ShadingMode::Flat, light("point"))).unwrap();
    assert_eq!(r.render(&big).unwrap(), first);
    // Rendering into an image of another size and content gives the same image.
    let mut reused = r.render(&scene(33, 200, ShadingMode::Phong, light("mixed"))).unwrap();
    r.render_into(&big, &mut reused).unwrap();
    assert_eq!(reused, first);
    assert_eq!(r.simd_level(), Renderer::new().simd_level());
}

/// A mirrored transform keeps its front faces (drawn under culling) and its flat face normal
/// (lit like the unmirrored mesh): a symmetric plane looks the same either way.
#[test]
fn mirrored_draws_keep_front_faces_and_normals() {
    let mut f = empty_frame(48, 32);
    f.camera.eye = Vec3::new(0.0, 3.0, 2.0);
    f.camera.target = Vec3::ZERO;
    f.cull_back_faces = true;
    f.lights.push(lighting_math::Light::directional(Vec3::new(0.3, -1.0, -0.2), Vec3::ONE, 0.8));
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let colours = |transform: Mat4| {
            let mut g = f.clone();
            g.draws.push(draw(shapes::plane(2.0, 1), transform, Material::default(), mode));
            let img = Renderer::new().render(&g).unwrap();
            let centre = img.linear[(16 * 48 + 24) as usize];
            (img.depth.iter().filter(|&&d| d < 1.0).count(), centre)
        };
        let (n, plain) = colours(Mat4::IDENTITY);
        let (m, mirrored) = colours(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)));
        assert!(n > 100, "{mode:?}: the plane is visible");
        assert!(n.abs_diff(m) <= 48, "{mode:?}: the mirrored plane was culled ({n} vs {m} pixels)");
        for c in 0..3 {
            assert!((plain[c] - mirrored[c]).abs() < 1e-3, "{mode:?}: {plain:?} vs {mirrored:?}");
        }
        assert!(plain[0] > 0.5, "{mode:?}: lit from the front ({plain:?})");
    }
}

/// Tiles run in parallel, yet the image does not depend on the number of threads.
#[test]
fn deterministic_across_thread_counts() {
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let f = scene(200, 150, mode, light("mixed"));
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| Renderer::new().render(&f).unwrap());
        let three = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .unwrap()
            .install(|| Renderer::new().render(&f).unwrap());
        assert_eq!(one, three, "{mode:?}");
    }
}

/// A frame without draws (every tile empty) is the background at depth 1, encoded as asked.
#[test]
fn empty_frame_is_background() {
    let mut f = empty_frame(150, 70);
    f.output.background = Vec3::new(0.2, 0.5, 1.5);
    let img = Renderer::new().render(&f).unwrap();
    assert!(img.linear.iter().all(|c| *c == [0.2, 0.5, 1.5]));
    assert!(img.depth.iter().all(|&d| d == 1.0));
    let expect = Rendered::from_linear(150, 70, img.linear.clone(), img.depth.clone(), Encoding::Srgb);
    assert_eq!(img, expect);
}
