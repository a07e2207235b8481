//! Accuracy: the f32/SIMD render against the f64 reference render of the same frame. At least
//! 99.9 % of the pixels must have every channel within 1/255, in linear (clamped to [0, 1]) and
//! in the encoded 8-bit image, for every shading mode, several light kinds and every SIMD level.

mod common;

use common::{light, scene};
use glam::Vec3;
use lighting_math::SimdLevel;
use material::shapes;
use material::{Frame, Rendered, ShadingMode};
use raster_cpu::{Renderer, render_reference};

const MODES: [ShadingMode; 3] = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong];

/// Fraction of pixels whose channels are all within 1/255 (linear, clamped) and 1 (8-bit).
fn agreement(a: &Rendered, b: &Rendered) -> (f64, f64) {
    let n = a.linear.len();
    let lin = a
        .linear
        .iter()
        .zip(&b.linear)
        .filter(|(x, y)| (0..3).all(|c| (x[c].clamp(0.0, 1.0) - y[c].clamp(0.0, 1.0)).abs() <= 1.0 / 255.0))
        .count();
    let enc = a
        .rgba8
        .chunks_exact(4)
        .zip(b.rgba8.chunks_exact(4))
        .filter(|(x, y)| (0..4).all(|c| x[c].abs_diff(y[c]) <= 1))
        .count();
    (lin as f64 / n as f64, enc as f64 / n as f64)
}

fn levels() -> Vec<SimdLevel> {
    let best = SimdLevel::best_available();
    // CI names the level its CPU has: a test there must not pass by skipping it.
    if let Ok(v) = std::env::var("KAPPA_REQUIRE_SIMD") {
        let want = SimdLevel::parse(&v).unwrap_or_else(|| panic!("KAPPA_REQUIRE_SIMD={v}: expected avx2 or avx512"));
        assert!(best.lanes() >= want.lanes(), "KAPPA_REQUIRE_SIMD={v}, but this CPU runs at most {}", best.name());
    }
    [SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512].into_iter().filter(|l| l.lanes() <= best.lanes()).collect()
}

fn check(name: &str, frame: &Frame) {
    let reference = render_reference(frame).unwrap();
    assert_eq!(reference.depth, Renderer::new().render(frame).unwrap().depth, "{name}: rasterization differs");
    for level in levels() {
        let fast = Renderer::with_simd(level).render(frame).unwrap();
        let (lin, enc) = agreement(&fast, &reference);
        eprintln!("{name} {}: {:.4} % linear, {:.4} % 8-bit within 1/255", level.name(), lin * 100.0, enc * 100.0);
        assert!(
            lin >= 0.999 && enc >= 0.999,
            "{name} on {}: {:.4} % (linear), {:.4} % (8-bit) within 1/255",
            level.name(),
            lin * 100.0,
            enc * 100.0
        );
    }
}

#[test]
fn every_mode_and_light_kind_matches_the_reference() {
    for kind in ["point", "spot", "spot_classic", "directional", "ambient", "range", "mixed"] {
        for mode in MODES {
            check(&format!("{}-{kind}", mode.name()), &scene(320, 240, mode, light(kind)));
        }
    }
}

#[test]
fn options_match_the_reference() {
    for mode in MODES {
        let mut f = scene(320, 240, mode, light("mixed"));
        f.lighting.two_sided = true;
        f.lighting.specular = lighting_math::Specular::Phong;
        f.lighting.viewer = lighting_math::Viewer::Infinite;
        f.lighting.global_ambient = Vec3::splat(0.05);
        let mut sphere = shapes::uv_sphere(0.9, 32, 16);
        sphere.colors = Some(sphere.positions.iter().map(|p| (*p + Vec3::ONE) * 0.5).collect());
        f.draws[0].mesh = std::sync::Arc::new(sphere);
        f.draws[1].transform *= glam::Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
        check(&format!("{}-options", mode.name()), &f);
    }
}

/// The reference is a different computation: a fast path that shaded wrongly would show here.
#[test]
fn agreement_detects_a_different_image() {
    let f = scene(64, 48, ShadingMode::Phong, light("point"));
    let mut g = f.clone();
    g.lights[0].diffuse *= 1.05;
    let (lin, _) = agreement(&Renderer::new().render(&g).unwrap(), &render_reference(&f).unwrap());
    assert!(lin < 0.999, "a 5 % brighter light went unnoticed ({lin})");
}

/// The standard scene textured: a trilinear base texture on every draw (the sphere has no
/// coordinates: it reads (0, 0)), an emissive one and a normal map on the cube, a transformed
/// base on the floor read from a second set, an alpha-masked draw, and a large floor crossing
/// the near plane (clipped, with its coordinates and tangents).
fn textured_scene(mode: ShadingMode) -> Frame {
    use material::texture::{ColorSpace, NormalMap, Texture, TextureRef, Textures, UvTransform};
    use std::sync::Arc;
    let image = |w: u32, h: u32, f: &dyn Fn(f32, f32) -> [u8; 4]| {
        let px: Vec<u8> = (0..w * h).flat_map(|i| f((i % w) as f32 / w as f32, (i / w) as f32 / h as f32)).collect();
        px
    };
    let colour = image(64, 64, &|u, v| {
        let c = |x: f32| (127.5 + 127.5 * x) as u8;
        [
            c((u * 19.0).sin()),
            c((v * 13.0 + u * 5.0).cos()),
            c(((u - v) * 29.0).sin()),
            c((u * 7.0).cos() * (v * 9.0).sin()),
        ]
    });
    let base = Arc::new(Texture::from_rgba8(64, 64, colour, ColorSpace::Srgb).unwrap());
    let glow = image(8, 8, &|u, v| [(u * 255.0) as u8, 40, (v * 255.0) as u8, 255]);
    let glow = Arc::new(Texture::from_rgba8(8, 8, glow, ColorSpace::Srgb).unwrap());
    let bumps = image(32, 32, &|u, v| {
        let (x, y) = ((u * 25.0).sin() * 0.5, (v * 31.0).cos() * 0.5);
        let z = (1.0 - x * x - y * y).sqrt();
        [(x * 127.5 + 127.5) as u8, (y * 127.5 + 127.5) as u8, (z * 127.5 + 127.5) as u8, 255]
    });
    let bumps = Arc::new(Texture::from_rgba8(32, 32, bumps, ColorSpace::Linear).unwrap());
    let mut f = scene(320, 240, mode, light("mixed"));
    f.lighting.two_sided = true;
    let plain = Textures { base: Some(TextureRef::new(base.clone())), ..Textures::NONE };
    f.draws[0].textures = plain.clone();
    f.draws[1].textures = Textures {
        emissive: Some(TextureRef::new(glow)),
        normal: Some(NormalMap { texture: TextureRef::new(bumps), scale: 0.8 }),
        ambient_from_base: false,
        ..plain.clone()
    };
    f.draws[1].material =
        material::Material::new(Vec3::splat(0.1), Vec3::splat(0.7), Vec3::splat(0.5), Vec3::new(0.3, 0.2, 0.1), 30.0)
            .unwrap();
    let mut floor = (*f.draws[2].mesh).clone();
    floor.uv1 = floor.uv0.clone();
    f.draws[2].mesh = std::sync::Arc::new(floor);
    let transform = UvTransform { offset: glam::Vec2::new(0.1, 0.3), rotation: 0.4, scale: glam::Vec2::new(3.0, 2.0) };
    f.draws[2].textures = Textures {
        base: Some(TextureRef { texcoord: 1, transform, ..TextureRef::new(base.clone()) }),
        ..Textures::NONE
    };
    // A masked cube, and a floor under the camera reaching behind it.
    let mut masked = f.draws[1].clone();
    masked.transform = glam::Mat4::from_translation(Vec3::new(-0.2, 0.5, 1.5)) * glam::Mat4::from_rotation_y(0.9);
    masked.textures = Textures { alpha_cutoff: Some(0.5), ..plain.clone() };
    f.draws.push(masked);
    let mut big = f.draws[2].clone();
    big.mesh = Arc::new(shapes::plane(40.0, 4));
    big.transform = glam::Mat4::from_translation(Vec3::new(0.0, -0.3, 6.0));
    big.textures = Textures { normal: Some(NormalMap { texture: TextureRef::new(base), scale: 1.0 }), ..plain };
    f.draws.push(big);
    f
}

#[test]
fn textured_scenes_match_the_reference() {
    for mode in MODES {
        check(&format!("{}-textured", mode.name()), &textured_scene(mode));
    }
}
