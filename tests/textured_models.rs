//! The textured models of `assets/models/` (the Khronos samples BoxTextured,
//! TextureCoordinateTest and VertexColorTest, and the generated normal-mapped `bumpy_cube` and
//! `texture_modes`) as `kappa render MODEL` draws them: the same picture on both backends
//! (render-wgpu when the `wgpu` feature is on and an adapter exists; `KAPPA_REQUIRE_GPU=1` makes
//! its absence a failure), within the parity tolerance of `crates/render-wgpu/tests/parity.rs`
//! (99.5 % of pixels within 2/255), in all three shading modes, at 320×256. (Where a texture
//! sits at the boundary of mip levels 0 and 1 the backends' levels of detail differ the most:
//! llvmpipe approximates λ, and blended 0.388 where the exact weight is 0.415 in
//! `crates/render-wgpu/tests/textures.rs`; the 64² textures of `bumpy_cube` at 200×160 agree on
//! 99.46 %, at most 4/255 apart.) What each looks like on the CPU
//! is the golden contact sheet `docs/models.png` (`tests/golden.rs`); here, the textures must
//! also show: every model differs from itself rendered with its textures taken away.

#![cfg(feature = "cpu")]

use kappa::material::{Rendered, ShadingMode, Textures};
use kappa::scene::Scene;
use kappa::{BackendChoice, select_backend};
use std::path::PathBuf;

const MODELS: [&str; 5] = [
    "khronos/BoxTextured.gltf",
    "khronos/TextureCoordinateTest.gltf",
    "khronos/VertexColorTest.gltf",
    "bumpy_cube.gltf",
    "texture_modes.glb",
];

fn load(model: &str, mode: ShadingMode) -> Scene {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/models").join(model);
    let mut scene = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    scene.set_size(320, 256);
    scene.settings.shading = mode.into();
    scene
}

fn cpu(scene: &mut Scene) -> Rendered {
    let mut backend = select_backend(BackendChoice::Cpu).unwrap().backend;
    backend.render(&scene.frame()).unwrap()
}

/// The share of pixels whose channels all lie within `tolerance`/255 of each other.
#[cfg(feature = "wgpu")]
fn share_within(a: &Rendered, b: &Rendered, tolerance: u8) -> f64 {
    let px = a.rgba8.chunks(4).zip(b.rgba8.chunks(4));
    let good = px.filter(|(p, q)| (0..3).all(|c| p[c].abs_diff(q[c]) <= tolerance)).count();
    good as f64 / (a.width * a.height) as f64
}

#[test]
fn every_textured_model_shows_its_textures() {
    for model in MODELS {
        let mut scene = load(model, ShadingMode::Phong);
        scene.settings.output.extras.depth = true;
        let textured = cpu(&mut scene);
        let mut bare = scene.frame();
        let n = bare.draws.iter().filter(|d| !d.textures.is_empty()).count();
        assert!(n > 0, "{model}: no textured draw");
        for d in &mut bare.draws {
            d.textures = Textures::NONE;
        }
        let plain = select_backend(BackendChoice::Cpu).unwrap().backend.render(&bare).unwrap();
        // Of the pixels the model covers.
        let covered: Vec<usize> = (0..textured.depth.len()).filter(|&i| textured.depth[i] < 1.0).collect();
        let changed = covered
            .iter()
            .filter(|&&i| (0..3).any(|c| textured.rgba8[4 * i + c].abs_diff(plain.rgba8[4 * i + c]) > 2))
            .count();
        let share = changed as f64 / covered.len().max(1) as f64;
        println!("{model}: {:.1} % of its {} pixels change without its textures", share * 100.0, covered.len());
        assert!(share > 0.1, "{model}: only {:.1} % of its pixels change without its textures", share * 100.0);
    }
}

#[test]
fn both_backends_draw_the_textured_models_alike() {
    #[cfg(feature = "wgpu")]
    {
        let mut gpu = match select_backend(BackendChoice::Wgpu) {
            Ok(gpu) => gpu.backend,
            Err(e) => {
                assert!(std::env::var("KAPPA_REQUIRE_GPU").as_deref() != Ok("1"), "KAPPA_REQUIRE_GPU=1 but: {e}");
                println!("skipping: no GPU backend: {e}");
                return;
            }
        };
        for model in MODELS {
            for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
                let mut scene = load(model, mode);
                let frame = scene.frame();
                let a = select_backend(BackendChoice::Cpu).unwrap().backend.render(&frame).unwrap();
                let b = gpu.render(&frame).unwrap();
                let share = share_within(&a, &b, 2);
                if std::env::var_os("KAPPA_DUMP").is_some() {
                    let name = format!("/tmp/{}-{}", model.replace('/', "_"), mode.name());
                    kappa::save_png(&a, std::path::Path::new(&format!("{name}-cpu.png"))).unwrap();
                    kappa::save_png(&b, std::path::Path::new(&format!("{name}-gpu.png"))).unwrap();
                }
                println!("{model} {}: {:.3} % of pixels within 2/255", mode.name(), share * 100.0);
                assert!(
                    std::env::var_os("KAPPA_DUMP").is_some() || share >= 0.995,
                    "{model} {}: only {:.3} % within 2/255",
                    mode.name(),
                    share * 100.0
                );
            }
        }
    }
    #[cfg(not(feature = "wgpu"))]
    println!("skipping: the GPU backend is not compiled in (build with --features wgpu)");
}

/// A mirroring transform turns the tangent frame's handedness over: a normal-mapped quad drawn
/// through `scale(−1, 1, 1)` under the mirrored light is the mirror image of the quad drawn
/// straight (the map tilts both x and y, so a bitangent left unturned shows).
#[test]
fn a_mirrored_normal_mapped_quad_is_the_mirror_image() {
    use kappa::glam::{Mat4, Vec2, Vec3, Vec4};
    use kappa::lighting_math::Light;
    use kappa::material::texture::{ColorSpace, NormalMap, Texture, TextureRef};
    use kappa::material::{Camera, Draw, Encoding, Frame, Material, Mesh, Output};
    use std::sync::Arc;
    let texel = Vec3::new(0.35, -0.3, 0.887).normalize() * 0.5 + Vec3::splat(0.5);
    let px = [(texel.x * 255.0).round() as u8, (texel.y * 255.0).round() as u8, (texel.z * 255.0).round() as u8, 255];
    let map = NormalMap { texture: TextureRef::new(Arc::new(Texture::solid(px, ColorSpace::Linear))), scale: 1.0 };
    // A quad wider than the view, in the z = 0 plane, facing +z.
    let quad = Arc::new(Mesh {
        positions: vec![
            Vec3::new(-3.0, -3.0, 0.0),
            Vec3::new(3.0, -3.0, 0.0),
            Vec3::new(3.0, 3.0, 0.0),
            Vec3::new(-3.0, 3.0, 0.0),
        ],
        normals: vec![Vec3::Z; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        uv0: Some(vec![Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)]),
        tangents: Some(vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4]),
        ..Mesh::default()
    });
    let frame = |transform: Mat4, light_x: f32| {
        let material = Material::new(Vec3::ZERO, Vec3::splat(0.8), Vec3::splat(0.5), Vec3::ZERO, 20.0).unwrap();
        let mut d = Draw::new(quad.clone(), transform, material, ShadingMode::Phong);
        d.textures = Textures { normal: Some(map.clone()), ..Textures::NONE };
        Frame {
            camera: Camera { eye: Vec3::new(0.0, 0.0, 2.0), target: Vec3::ZERO, ..Camera::default() },
            output: Output { width: 64, height: 48, encoding: Encoding::Linear, ..Output::default() },
            lights: vec![Light::point(Vec3::new(light_x, 0.7, 1.0), Vec3::ONE, 1.0)],
            draws: vec![d],
            ..Frame::default()
        }
    };
    let straight = frame(Mat4::IDENTITY, 0.8);
    let mirrored = frame(Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)), -0.8);
    let check = |name: &str, a: &Rendered, b: &Rendered| {
        let (w, h) = (a.width as usize, a.height as usize);
        let mut worst = 0u8;
        for y in 0..h {
            for x in 0..w {
                let (p, q) = (4 * (y * w + x), 4 * (y * w + (w - 1 - x)));
                worst = worst.max((0..3).map(|c| a.rgba8[p + c].abs_diff(b.rgba8[q + c])).max().unwrap_or(0));
            }
        }
        assert!(worst <= 2, "{name}: the mirrored quad is {worst}/255 off the straight one's mirror image");
    };
    let mut cpu = select_backend(BackendChoice::Cpu).unwrap().backend;
    let (a, b) = (cpu.render(&straight).unwrap(), cpu.render(&mirrored).unwrap());
    check("cpu", &a, &b);
    #[cfg(feature = "wgpu")]
    match select_backend(BackendChoice::Wgpu) {
        Ok(mut gpu) => {
            let (a, b) = (gpu.backend.render(&straight).unwrap(), gpu.backend.render(&mirrored).unwrap());
            check("wgpu", &a, &b);
        }
        Err(e) => {
            assert!(std::env::var("KAPPA_REQUIRE_GPU").as_deref() != Ok("1"), "KAPPA_REQUIRE_GPU=1 but: {e}");
            println!("skipping the GPU backend: {e}");
        }
    }
}

/// A two-sided back face is lit with the mapped normal turned over (T, B and N): the back of a
/// normal-mapped quad looks exactly like a front-facing quad in the same place whose normal,
/// tangent and handedness are all reversed.
#[test]
fn the_back_of_a_two_sided_normal_mapped_quad_turns_the_whole_frame_over() {
    use kappa::glam::{Mat4, Vec2, Vec3, Vec4};
    use kappa::lighting_math::Light;
    use kappa::material::texture::{ColorSpace, NormalMap, Texture, TextureRef};
    use kappa::material::{Camera, Draw, Encoding, Frame, Material, Mesh, Output};
    use std::sync::Arc;
    let texel = Vec3::new(0.35, -0.3, 0.887).normalize() * 0.5 + Vec3::splat(0.5);
    let px = [(texel.x * 255.0).round() as u8, (texel.y * 255.0).round() as u8, (texel.z * 255.0).round() as u8, 255];
    let map = NormalMap { texture: TextureRef::new(Arc::new(Texture::solid(px, ColorSpace::Linear))), scale: 1.0 };
    let corners = vec![
        Vec3::new(-3.0, -3.0, 0.0),
        Vec3::new(3.0, -3.0, 0.0),
        Vec3::new(3.0, 3.0, 0.0),
        Vec3::new(-3.0, 3.0, 0.0),
    ];
    let uvs = vec![Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.0)];
    // Facing +z (its back seen from the camera at z = −2), and its reversed twin facing −z.
    let back = Mesh {
        positions: corners.clone(),
        normals: vec![Vec3::Z; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        uv0: Some(uvs.clone()),
        tangents: Some(vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4]),
        ..Mesh::default()
    };
    let front = Mesh {
        normals: vec![Vec3::NEG_Z; 4],
        indices: vec![0, 2, 1, 0, 3, 2],
        tangents: Some(vec![Vec4::new(-1.0, 0.0, 0.0, -1.0); 4]),
        ..back.clone()
    };
    let frame = |mesh: Mesh| {
        let material = Material::new(Vec3::ZERO, Vec3::splat(0.8), Vec3::splat(0.5), Vec3::ZERO, 20.0).unwrap();
        let mut d = Draw::new(Arc::new(mesh), Mat4::IDENTITY, material, ShadingMode::Phong);
        d.textures = Textures { normal: Some(map.clone()), ..Textures::NONE };
        let mut f = Frame {
            camera: Camera { eye: Vec3::new(0.0, 0.0, -2.0), target: Vec3::ZERO, ..Camera::default() },
            output: Output { width: 64, height: 48, encoding: Encoding::Linear, ..Output::default() },
            lights: vec![Light::point(Vec3::new(0.8, 0.7, -1.0), Vec3::ONE, 1.0)],
            draws: vec![d],
            ..Frame::default()
        };
        f.lighting.two_sided = true;
        f
    };
    let (seen_from_behind, reversed) = (frame(back), frame(front));
    let check = |name: &str, a: &Rendered, b: &Rendered| {
        let worst = a.rgba8.iter().zip(&b.rgba8).map(|(p, q)| p.abs_diff(*q)).max().unwrap_or(0);
        assert!(worst <= 1, "{name}: the back face is {worst}/255 off its reversed twin");
        assert!(a.rgba8.chunks(4).any(|p| p[0] > 20), "{name}: the quad is lit");
    };
    let mut cpu = select_backend(BackendChoice::Cpu).unwrap().backend;
    check("cpu", &cpu.render(&seen_from_behind).unwrap(), &cpu.render(&reversed).unwrap());
    #[cfg(feature = "wgpu")]
    match select_backend(BackendChoice::Wgpu) {
        Ok(mut gpu) => {
            let (a, b) = (gpu.backend.render(&seen_from_behind).unwrap(), gpu.backend.render(&reversed).unwrap());
            check("wgpu", &a, &b);
        }
        Err(e) => {
            assert!(std::env::var("KAPPA_REQUIRE_GPU").as_deref() != Ok("1"), "KAPPA_REQUIRE_GPU=1 but: {e}");
            println!("skipping the GPU backend: {e}");
        }
    }
}
