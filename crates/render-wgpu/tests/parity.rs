//! The same frames through raster-cpu and render-wgpu: at least 99.5% of the pixels within
//! 2/255 per channel. On failure both images and a difference image are written to
//! `target/parity/` (with `KAPPA_PARITY_IMAGES=1`, for every scene).

mod common;

use common::meshes::{colored, cube, plane, sphere};
use glam::Vec2;
use glam::{Mat4, Quat, Vec3};
use lighting_math::{Attenuation, Cone, Light, LightingOptions, Specular, TermSet, Viewer};
use material::texture::{ColorSpace, Filter, NormalMap, Sampler, Texture, TextureRef, Textures, UvTransform};
use material::{Camera, Draw, Encoding, Frame, Material, Mesh, Output, Rendered, ShadingMode};
use std::path::PathBuf;
use std::sync::Arc;

const WIDTH: u32 = 192;
const HEIGHT: u32 = 144;
/// The largest per-channel difference a pixel may have to count as matching.
const CHANNEL_TOLERANCE: u8 = 2;
/// The share of pixels that must match.
const MIN_MATCHING: f64 = 0.995;

fn shiny() -> Material {
    Material::new(Vec3::new(0.2, 0.1, 0.05), Vec3::new(0.8, 0.5, 0.3), Vec3::splat(0.6), Vec3::ZERO, 48.0).unwrap()
}

fn matte(c: Vec3) -> Material {
    Material::new(c * 0.3, c, Vec3::splat(0.1), Vec3::ZERO, 8.0).unwrap()
}

fn draw(mesh: &Arc<Mesh>, transform: Mat4, material: Material, shading: ShadingMode) -> Draw {
    Draw { mesh: mesh.clone(), transform, material, shading, textures: material::Textures::NONE }
}

fn base(eye: Vec3, lights: Vec<Light>, draws: Vec<Draw>) -> Frame {
    Frame {
        camera: Camera { eye, target: Vec3::new(0.0, 0.2, 0.0), ..Camera::default() },
        output: Output {
            width: WIDTH,
            height: HEIGHT,
            background: Vec3::new(0.02, 0.03, 0.05),
            encoding: Encoding::Srgb,
            extras: material::Extras::ALL,
        },
        lighting: LightingOptions::default(),
        cull_back_faces: false,
        lights,
        draws,
        origin: Default::default(),
    }
}

struct Meshes {
    sphere: Arc<Mesh>,
    cube: Arc<Mesh>,
    floor: Arc<Mesh>,
    colored_sphere: Arc<Mesh>,
}

fn meshes() -> Meshes {
    Meshes {
        sphere: Arc::new(sphere(1.0, 32, 16)),
        cube: Arc::new(cube(0.6)),
        floor: Arc::new(plane(6.0, 8)),
        colored_sphere: Arc::new(colored(sphere(1.0, 24, 12))),
    }
}

fn scene_of(m: &Meshes, mode: ShadingMode) -> Vec<Draw> {
    vec![
        draw(&m.sphere, Mat4::from_translation(Vec3::new(-0.9, 0.6, 0.0)), shiny(), mode),
        draw(
            &m.cube,
            Mat4::from_rotation_translation(
                Quat::from_euler(glam::EulerRot::XYZ, 0.4, 0.7, 0.1),
                Vec3::new(1.1, 0.5, 0.3),
            ),
            matte(Vec3::new(0.3, 0.6, 0.9)),
            mode,
        ),
        draw(&m.floor, Mat4::from_translation(Vec3::new(0.0, -0.6, 0.0)), matte(Vec3::splat(0.7)), mode),
    ]
}

fn eye() -> Vec3 {
    Vec3::new(0.8, 2.0, 5.5)
}

/// Every light kind, attenuation and cone form, shading mode and option, in at least 12 frames;
/// then textured scenes.
fn scenes() -> Vec<(&'static str, Frame)> {
    let m = meshes();
    let point = Light::point(Vec3::new(2.0, 3.0, 2.5), Vec3::new(1.0, 0.95, 0.9), 1.2);
    let classic = Light::point(Vec3::new(-2.0, 2.0, 1.5), Vec3::new(1.0, 0.6, 0.3), 6.0)
        .with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.3, quadratic: 0.2 });
    let ranged = Light::point(Vec3::new(0.5, 1.5, 1.5), Vec3::new(0.4, 0.8, 1.0), 5.0)
        .with_attenuation(Attenuation::Range { range: 4.0 });
    let spot_classic = Light::spot(Vec3::new(0.0, 4.0, 1.0), Vec3::new(0.0, -1.0, -0.2).normalize(), Vec3::ONE, 2.0)
        .with_cone(Cone::Classic { cutoff_deg: 35.0, exponent: 6.0 });
    let spot_smooth = Light::spot(Vec3::new(-1.0, 3.5, 2.0), Vec3::new(0.2, -1.0, -0.4).normalize(), Vec3::ONE, 3.0)
        .with_cone(Cone::Smooth { inner_deg: 15.0, outer_deg: 30.0 })
        .with_attenuation(Attenuation::Classic { constant: 0.5, linear: 0.1, quadratic: 0.05 });
    let sun = Light::directional(Vec3::new(-0.4, -1.0, -0.6), Vec3::new(1.0, 0.9, 0.8), 0.9);
    let sky = Light::ambient(Vec3::new(0.3, 0.35, 0.5), 0.4);

    let mut v = Vec::new();
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let name = match mode {
            ShadingMode::Flat => "flat point+ambient",
            ShadingMode::Gouraud => "gouraud point+ambient",
            ShadingMode::Phong => "phong point+ambient",
        };
        v.push((name, base(eye(), vec![point, sky], scene_of(&m, mode))));
    }
    v.push(("phong classic attenuation", base(eye(), vec![classic, sky], scene_of(&m, ShadingMode::Phong))));
    v.push(("gouraud range attenuation", base(eye(), vec![ranged, sun], scene_of(&m, ShadingMode::Gouraud))));
    v.push(("phong classic spot", base(eye(), vec![spot_classic], scene_of(&m, ShadingMode::Phong))));
    v.push(("phong smooth spot", base(eye(), vec![spot_smooth, sky], scene_of(&m, ShadingMode::Phong))));
    v.push(("flat directional", base(eye(), vec![sun], scene_of(&m, ShadingMode::Flat))));

    let mut f = base(eye(), vec![point, sun], scene_of(&m, ShadingMode::Phong));
    f.lighting = LightingOptions { specular: Specular::Phong, viewer: Viewer::Infinite, ..LightingOptions::default() };
    v.push(("phong specular, infinite viewer", f));

    let mut f = base(eye(), vec![point, spot_smooth], scene_of(&m, ShadingMode::Gouraud));
    f.lighting = LightingOptions { specular: Specular::Phong, viewer: Viewer::Local, ..LightingOptions::default() };
    v.push(("gouraud phong specular", f));

    // Back faces: the floor seen from below, lit one- and two-sided, in every mode.
    for (name, two_sided, mode) in [
        ("phong one-sided back faces", false, ShadingMode::Phong),
        ("phong two-sided back faces", true, ShadingMode::Phong),
        ("gouraud two-sided back faces", true, ShadingMode::Gouraud),
        ("flat two-sided back faces", true, ShadingMode::Flat),
    ] {
        let below = vec![
            draw(&m.floor, Mat4::from_translation(Vec3::new(0.0, 0.8, 0.0)), shiny(), mode),
            draw(&m.sphere, Mat4::from_translation(Vec3::new(0.0, -0.5, -0.5)), matte(Vec3::ONE), mode),
        ];
        let mut f =
            base(Vec3::new(0.5, -2.5, 4.0), vec![Light::point(Vec3::new(0.0, -1.5, 2.0), Vec3::ONE, 1.5), sky], below);
        f.lighting.two_sided = two_sided;
        v.push((name, f));
    }

    // Back-face culling, and mirrored transforms that keep their front faces.
    let mut f = base(eye(), vec![point, sky], scene_of(&m, ShadingMode::Phong));
    f.draws.push(draw(
        &m.floor,
        Mat4::from_rotation_x(-2.5) * Mat4::from_translation(Vec3::new(0.0, 0.0, 1.0)),
        shiny(),
        ShadingMode::Phong,
    ));
    f.cull_back_faces = true;
    v.push(("culling", f));
    let mirror = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
    let mut mirrored = scene_of(&m, ShadingMode::Flat);
    for d in &mut mirrored {
        d.transform = mirror * d.transform;
    }
    mirrored[0].shading = ShadingMode::Phong;
    let mut f = base(eye(), vec![point, spot_classic], mirrored);
    f.cull_back_faces = true;
    v.push(("mirrored, culled", f));

    // Vertex colours tint the diffuse colour; non-uniform scale (the normal matrix).
    let tinted = vec![
        draw(
            &m.colored_sphere,
            Mat4::from_scale_rotation_translation(
                Vec3::new(1.4, 0.8, 1.0),
                Quat::from_rotation_y(0.5),
                Vec3::new(-0.6, 0.5, 0.0),
            ),
            matte(Vec3::ONE),
            ShadingMode::Phong,
        ),
        draw(
            &m.colored_sphere,
            Mat4::from_translation(Vec3::new(1.3, 0.5, 0.5)),
            matte(Vec3::ONE),
            ShadingMode::Gouraud,
        ),
        draw(
            &m.colored_sphere,
            Mat4::from_scale_rotation_translation(Vec3::splat(0.5), Quat::IDENTITY, Vec3::new(0.3, -0.2, 1.8)),
            matte(Vec3::ONE),
            ShadingMode::Flat,
        ),
    ];
    v.push(("vertex colours, non-uniform scale", base(eye(), vec![point, sun, sky], tinted)));

    // Linear encoding, global ambient, emissive, one term only.
    let mut f = base(eye(), vec![point, ranged], scene_of(&m, ShadingMode::Phong));
    f.output.encoding = Encoding::Linear;
    f.lighting.global_ambient = Vec3::new(0.1, 0.05, 0.0);
    f.draws[1].material = f.draws[1].material.with_emissive(Vec3::new(0.2, 0.0, 0.1)).unwrap();
    v.push(("linear encoding, global ambient, emissive", f));
    let mut f = base(eye(), vec![point, spot_classic], scene_of(&m, ShadingMode::Phong));
    f.lighting.terms = TermSet::SPECULAR;
    v.push(("specular term only", f));

    // Many lights of every kind; the near plane cutting the floor.
    let many: Vec<Light> = (0..64)
        .map(|i| {
            let a = i as f32 * 0.7;
            let p = Vec3::new(3.0 * a.cos(), 0.5 + (i % 5) as f32 * 0.6, 3.0 * a.sin());
            let c = Vec3::new(0.5 + 0.5 * a.sin(), 0.5 + 0.5 * (a * 1.3).cos(), 0.6) * 0.08;
            match i % 4 {
                0 => Light::point(p, c, 1.0),
                1 => Light::point(p, c, 3.0).with_attenuation(Attenuation::Range { range: 3.5 }),
                2 => Light::spot(p, (Vec3::ZERO - p).normalize(), c, 2.0)
                    .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 35.0 }),
                _ => Light::directional(-p.normalize(), c, 0.5),
            }
        })
        .collect();
    v.push(("64 lights", base(eye(), many, scene_of(&m, ShadingMode::Phong))));
    let mut f = base(Vec3::new(0.0, 0.1, 2.0), vec![point, sky], scene_of(&m, ShadingMode::Gouraud));
    f.camera.target = Vec3::new(0.0, -0.3, 0.0);
    f.camera.near = 0.5;
    v.push(("near plane clipping", f));
    v.extend(textured_scenes(&m));
    v
}

/// A `side × side` sRGB texture of smooth stripes and waves (periods of half the side and
/// more, so that mip levels differ little where a backend's λ and the other's do).
fn waves(side: u32, phase: f32) -> Arc<Texture> {
    let tau = std::f32::consts::TAU;
    let mut rgba8 = Vec::with_capacity((4 * side * side) as usize);
    for y in 0..side {
        for x in 0..side {
            let (u, v) = (x as f32 / side as f32, y as f32 / side as f32);
            let c = |f: f32| (255.0 * (0.55 + 0.35 * f)) as u8;
            rgba8.extend([
                c((tau * (2.0 * u + phase)).sin()),
                c((tau * (u + 2.0 * v - phase)).cos()),
                c((tau * (v + 0.5 * phase)).sin() * (tau * u).cos()),
                255,
            ]);
        }
    }
    Arc::new(Texture::from_rgba8(side, side, rgba8, ColorSpace::Srgb).expect("texture"))
}

/// A `side × side` sRGB checkerboard of single texels, bright and dark, over a slow colour wave
/// (one period across the texture, small amplitude): its mip levels from 1 on are the wave
/// alone, smooth.
fn fine_checker(side: u32) -> Arc<Texture> {
    let tau = std::f32::consts::TAU;
    let mut rgba8 = Vec::with_capacity((4 * side * side) as usize);
    for y in 0..side {
        for x in 0..side {
            let (u, v) = (x as f32 / side as f32, y as f32 / side as f32);
            let k = if (x + y) % 2 == 0 { 1.0 } else { 0.3 };
            let c = |f: f32| (255.0 * k * (0.7 + 0.15 * f)) as u8;
            rgba8.extend([c((tau * u).sin()), c((tau * v).cos()), c((tau * (u + v)).sin()), 255]);
        }
    }
    Arc::new(Texture::from_rgba8(side, side, rgba8, ColorSpace::Srgb).expect("texture"))
}

/// A linear normal map of round bumps (heights h = sin·sin, normal (−∂h/∂u, −∂h/∂v, 1)).
fn bumps(side: u32, strength: f32) -> Arc<Texture> {
    let tau = std::f32::consts::TAU;
    let mut rgba8 = Vec::with_capacity((4 * side * side) as usize);
    for y in 0..side {
        for x in 0..side {
            let (u, v) = (tau * 2.0 * x as f32 / side as f32, tau * 2.0 * y as f32 / side as f32);
            let n = Vec3::new(-strength * u.cos() * v.sin(), -strength * u.sin() * v.cos(), 1.0).normalize();
            let e = |c: f32| (255.0 * (0.5 + 0.5 * c)).round() as u8;
            rgba8.extend([e(n.x), e(n.y), e(n.z), 255]);
        }
    }
    Arc::new(Texture::from_rgba8(side, side, rgba8, ColorSpace::Linear).expect("texture"))
}

/// Blocks of 8×8 texels, every other one cut (alpha 0), nearest-filtered.
fn holes(side: u32) -> Arc<Texture> {
    let mut rgba8 = Vec::with_capacity((4 * side * side) as usize);
    for y in 0..side {
        for x in 0..side {
            let open = (x / 8 + y / 8) % 2 == 0;
            rgba8.extend([230, 200, 150, if open { 0 } else { 255 }]);
        }
    }
    Arc::new(Texture::from_rgba8(side, side, rgba8, ColorSpace::Srgb).expect("texture"))
}

/// `mesh` with texture coordinates projected from the XY plane (u = x/2 + ½, v = ½ − y/2), set
/// 1 the same turned by 90° (for a sphere: no seam to wrap).
fn planar_uv(mut mesh: Mesh) -> Mesh {
    let uv: Vec<Vec2> = mesh.positions.iter().map(|p| Vec2::new(0.5 * p.x + 0.5, 0.5 - 0.5 * p.y)).collect();
    mesh.uv1 = Some(uv.iter().map(|t| Vec2::new(t.y, 1.0 - t.x)).collect());
    mesh.uv0 = Some(uv);
    mesh
}

fn with_textures(mut d: Draw, textures: Textures) -> Draw {
    d.textures = textures;
    d
}

/// Textured scenes: the three shading modes with base textures (sRGB, trilinear, repeated and
/// transformed), a normal map, an alpha mask, mipmapped minification of a tiled floor, both
/// texture-coordinate sets with an emissive texture and vertex colours.
fn textured_scenes(m: &Meshes) -> Vec<(&'static str, Frame)> {
    let point = Light::point(Vec3::new(2.0, 3.0, 2.5), Vec3::new(1.0, 0.95, 0.9), 1.2);
    let sky = Light::ambient(Vec3::new(0.3, 0.35, 0.5), 0.4);
    let (wood, tiles) = (waves(64, 0.0), waves(128, 0.3));
    let tiled = |t: &Arc<Texture>, k: f32| TextureRef {
        transform: UvTransform { scale: Vec2::splat(k), ..UvTransform::IDENTITY },
        ..TextureRef::new(t.clone())
    };
    let base = |r: TextureRef| Textures { base: Some(r), ..Textures::NONE };
    let planar_sphere = Arc::new(planar_uv(sphere(1.0, 32, 16)));
    let textured_scene = |mode: ShadingMode| {
        let mut d = scene_of(m, mode);
        d[0] = draw(&planar_sphere, d[0].transform, shiny(), mode);
        d[0].textures = base(TextureRef::new(wood.clone()));
        d[1].textures = base(tiled(&wood, 2.0));
        d[2].textures = Textures { ambient_from_base: false, ..base(tiled(&tiles, 3.0)) };
        d
    };
    let mut v = Vec::new();
    v.push(("textured flat", base_frame(vec![point, sky], textured_scene(ShadingMode::Flat))));
    v.push(("textured gouraud", base_frame(vec![point, sky], textured_scene(ShadingMode::Gouraud))));
    v.push(("textured phong", base_frame(vec![point, sky], textured_scene(ShadingMode::Phong))));

    // A normal map on the floor and the cube, lit at a grazing angle (magnified or barely
    // minified: mip levels of a normal map average its normals, so where the two backends'
    // λ differ a little, so would the shading).
    let grazing = Light::point(Vec3::new(-3.0, 0.8, 1.0), Vec3::ONE, 1.5);
    let map = NormalMap { texture: TextureRef::new(bumps(64, 0.8)), scale: 1.0 };
    let mut d = scene_of(m, ShadingMode::Phong);
    for i in [1, 2] {
        d[i].textures = Textures { normal: Some(map.clone()), ..base(tiled(&wood, 2.0)) };
    }
    v.push(("normal-mapped phong", base_frame(vec![grazing, sky], d)));

    // An alpha mask (nearest, level 0 only: the cut does not depend on λ): a cube with holes
    // before the sphere, the floor with holes over nothing.
    let mask = Textures {
        alpha_cutoff: Some(0.5),
        ..base(TextureRef { sampler: nearest_sampler(), ..TextureRef::new(holes(64)) })
    };
    let mut d = scene_of(m, ShadingMode::Phong);
    let cage =
        Mat4::from_scale_rotation_translation(Vec3::splat(2.0), Quat::from_rotation_y(0.4), Vec3::new(-0.4, 0.7, 1.0));
    d[1] = with_textures(draw(&m.cube, cage, matte(Vec3::ONE), ShadingMode::Phong), mask.clone());
    d[2] = with_textures(d[2].clone(), mask);
    d[2].shading = ShadingMode::Gouraud;
    v.push(("alpha mask", base_frame(vec![point, sky], d)));

    // Mipmapped minification: a floor tiled 16 times, minified everywhere (λ > 1), so that
    // level 0, a checkerboard of single texels, never shows: without mipmaps it would alias.
    let floor = draw(&m.floor, Mat4::from_scale(Vec3::new(4.0, 1.0, 6.0)), matte(Vec3::ONE), ShadingMode::Phong);
    let mut f = base_frame(vec![point, sky], vec![with_textures(floor, base(tiled(&fine_checker(256), 16.0)))]);
    (f.camera.eye, f.camera.target) = (Vec3::new(0.0, 1.2, 4.0), Vec3::new(0.0, -0.2, -2.0));
    v.push(("mipmapped minification (phong)", f.clone()));
    f.draws[0].shading = ShadingMode::Gouraud;
    v.push(("mipmapped minification (gouraud)", f));

    // Both sets: the base texture from set 1, an emissive texture from set 0 transformed, on
    // vertex-coloured spheres.
    let coloured = Arc::new(planar_uv(colored(sphere(1.0, 24, 12))));
    let glow = TextureRef {
        transform: UvTransform { offset: Vec2::new(0.1, 0.2), rotation: 0.5, scale: Vec2::new(1.5, 0.75) },
        ..TextureRef::new(waves(32, 0.6))
    };
    let two_sets = Textures {
        base: Some(TextureRef { texcoord: 1, ..TextureRef::new(wood.clone()) }),
        emissive: Some(glow),
        ..Textures::NONE
    };
    let lit = matte(Vec3::ONE).with_emissive(Vec3::new(0.3, 0.2, 0.1)).expect("emissive");
    let d = [(ShadingMode::Phong, -1.2), (ShadingMode::Gouraud, 0.0), (ShadingMode::Flat, 1.2)]
        .map(|(mode, x)| {
            with_textures(
                draw(
                    &coloured,
                    Mat4::from_scale_rotation_translation(
                        Vec3::splat(0.55),
                        Quat::from_rotation_y(x),
                        Vec3::new(x, 0.5, 0.0),
                    ),
                    lit,
                    mode,
                ),
                two_sets.clone(),
            )
        })
        .to_vec();
    v.push(("two texture-coordinate sets, emissive", base_frame(vec![point, sky], d)));
    v
}

fn base_frame(lights: Vec<Light>, draws: Vec<Draw>) -> Frame {
    base(eye(), lights, draws)
}

fn nearest_sampler() -> Sampler {
    Sampler { mag: Filter::Nearest, min: Filter::Nearest, mipmap: None, ..Sampler::default() }
}

fn out_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/parity")
}

fn save(path: &PathBuf, img: &Rendered) {
    let _ = image::save_buffer(path, &img.rgba8, img.width, img.height, image::ColorType::Rgba8);
}

/// Writes the two renders and their difference (scaled ×32) for a failing scene.
fn write_failure(name: &str, gpu: &Rendered, cpu: &Rendered) -> PathBuf {
    let dir = out_dir();
    let _ = std::fs::create_dir_all(&dir);
    let stem: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    save(&dir.join(format!("{stem}-wgpu.png")), gpu);
    save(&dir.join(format!("{stem}-cpu.png")), cpu);
    let diff: Vec<u8> = gpu
        .rgba8
        .chunks_exact(4)
        .zip(cpu.rgba8.chunks_exact(4))
        .flat_map(|(a, b)| {
            let d = |i: usize| (a[i].abs_diff(b[i]) as u32 * 32).min(255) as u8;
            [d(0), d(1), d(2), 255]
        })
        .collect();
    let path = dir.join(format!("{stem}-diff.png"));
    let _ = image::save_buffer(&path, &diff, gpu.width, gpu.height, image::ColorType::Rgba8);
    path
}

struct Stats {
    matching: f64,
    max_diff: u8,
    covered_gpu: f64,
    covered_cpu: f64,
}

fn compare(gpu: &Rendered, cpu: &Rendered) -> Stats {
    let n = (gpu.width * gpu.height) as usize;
    let mut ok = 0usize;
    let mut max_diff = 0u8;
    for (a, b) in gpu.rgba8.chunks_exact(4).zip(cpu.rgba8.chunks_exact(4)) {
        let d = (0..4).map(|i| a[i].abs_diff(b[i])).max().unwrap_or(0);
        max_diff = max_diff.max(d);
        if d <= CHANNEL_TOLERANCE {
            ok += 1;
        }
    }
    let covered = |r: &Rendered| r.depth.iter().filter(|d| **d < 1.0).count() as f64 / n as f64;
    Stats { matching: ok as f64 / n as f64, max_diff, covered_gpu: covered(gpu), covered_cpu: covered(cpu) }
}

#[test]
fn gpu_matches_cpu_on_every_scene() {
    let Some(mut gpu) = common::gpu("parity") else { return };
    let mut cpu = raster_cpu::Renderer::new();
    let scenes = scenes();
    let mut failures = Vec::new();
    eprintln!("{:<44} {:>9} {:>5} {:>8}", "scene", "matching", "max", "covered");
    for (name, frame) in &scenes {
        let g = gpu.render(frame).unwrap_or_else(|e| panic!("{name}: wgpu: {e}"));
        let c = cpu.render(frame).unwrap_or_else(|e| panic!("{name}: raster-cpu: {e}"));
        assert_eq!((g.width, g.height, g.rgba8.len()), (c.width, c.height, c.rgba8.len()), "{name}: sizes");
        let s = compare(&g, &c);
        eprintln!("{name:<44} {:>8.3}% {:>5} {:>7.1}%", s.matching * 100.0, s.max_diff, s.covered_gpu * 100.0);
        assert!(s.covered_gpu > 0.05 && s.covered_cpu > 0.05, "{name}: the scene covers too little to compare");
        if std::env::var_os("KAPPA_PARITY_IMAGES").is_some() {
            write_failure(name, &g, &c);
        }
        if s.matching < MIN_MATCHING {
            let path = write_failure(name, &g, &c);
            failures.push(format!(
                "{name}: {:.3}% of pixels within {CHANNEL_TOLERANCE}/255 (max diff {}), see {}",
                s.matching * 100.0,
                s.max_diff,
                path.display()
            ));
        }
    }
    assert!(failures.is_empty(), "parity failures:\n{}", failures.join("\n"));
}

/// The parity scenes are worth comparing: enough of them, each covering at least 5 % of its
/// image (checked on the CPU, so that it holds with or without a GPU).
#[test]
fn parity_scenes_cover_enough_of_their_images() {
    let scenes = scenes();
    assert!(scenes.len() >= 12);
    let mut cpu = raster_cpu::Renderer::new();
    for (name, frame) in &scenes {
        let c = cpu.render(frame).unwrap_or_else(|e| panic!("{name}: raster-cpu: {e}"));
        let covered = c.depth.iter().filter(|d| **d < 1.0).count() as f64 / c.depth.len().max(1) as f64;
        assert!(covered > 0.05, "{name}: covers {:.1} % of the image", covered * 100.0);
    }
}
