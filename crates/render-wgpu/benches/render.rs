//! `Renderer::render` (headless, with read-back) per shading mode and light count.

// criterion_group! defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Light};
use material::texture::{ColorSpace, Texture, TextureRef, Textures};
use material::{Camera, Draw, Frame, Material, Mesh, Output, ShadingMode};
use std::sync::Arc;

fn frame(mesh: &Arc<Mesh>, mode: ShadingMode, lights: usize, width: u32, height: u32) -> Frame {
    let lights = (0..lights)
        .map(|i| {
            let a = i as f32 * 2.399;
            Light::point(Vec3::new(3.0 * a.cos(), 2.0, 3.0 * a.sin()), Vec3::ONE, 1.0 / lights as f32)
                .with_attenuation(Attenuation::Range { range: 8.0 })
        })
        .collect();
    let draws = (0..9)
        .map(|k| Draw {
            mesh: mesh.clone(),
            transform: Mat4::from_translation(Vec3::new((k % 3) as f32 * 2.2 - 2.2, (k / 3) as f32 * 2.2 - 2.2, 0.0)),
            material: Material::preset("brass").unwrap_or_default(),
            shading: mode,
            textures: material::Textures::NONE,
        })
        .collect();
    Frame {
        camera: Camera { eye: Vec3::new(0.0, 0.0, 9.0), ..Camera::default() },
        output: Output { width, height, ..Output::default() },
        lights,
        draws,
        ..Frame::default()
    }
}

fn bench(c: &mut Criterion) {
    let mut gpu = match render_wgpu::Renderer::new() {
        Ok(g) => g,
        Err(e) => {
            eprintln!("render-wgpu bench: SKIPPED, no GPU adapter: {e}");
            return;
        }
    };
    eprintln!("render-wgpu bench on {}", gpu.adapter_name());
    let mesh = Arc::new(material::shapes::uv_sphere(1.0, 64, 32));
    let mut group = c.benchmark_group("wgpu_render_1280x720");
    group.sample_size(10);
    // The fixed cost of a frame: clear, read-back of colour and depth, CPU encoding.
    let mut empty = frame(&mesh, ShadingMode::Flat, 0, 1280, 720);
    empty.draws.clear();
    group.bench_function("empty", |b| b.iter(|| gpu.render(&empty).expect("render")));
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        for lights in [1usize, 8, 64] {
            let f = frame(&mesh, mode, lights, 1280, 720);
            let id = BenchmarkId::new(mode.name(), format!("{lights}_lights"));
            group.bench_with_input(id, &f, |b, f| b.iter(|| gpu.render(f).expect("render")));
        }
    }
    group.finish();
    textured(c, &mut gpu, &mesh);
    variants(c, &mut gpu, &mesh);
}

/// Specialised pipelines against the generic one (`Renderer::set_specialisation`), on Phong
/// frames whose lights or material leave code unused: 8 directional lights (no position,
/// attenuation or cone code), 8 point lights with classic attenuation (no range falloff, cone
/// or tile-list code), and the range-lit frame of the first group with a material without
/// specular colour.
fn variants(c: &mut Criterion, gpu: &mut render_wgpu::Renderer, mesh: &Arc<Mesh>) {
    let base = frame(mesh, ShadingMode::Phong, 8, 1280, 720);
    let mut directional = base.clone();
    directional.lights = (0..8)
        .map(|i| {
            let a = i as f32 * 0.785;
            Light::directional(Vec3::new(-0.6 * a.cos(), -0.6 * a.sin(), -0.8), Vec3::ONE, 0.125)
        })
        .collect();
    let mut classic = base.clone();
    for l in &mut classic.lights {
        *l = l.with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.1, quadratic: 0.05 });
    }
    let mut matte = base;
    for d in &mut matte.draws {
        d.material = d.material.with_specular(Vec3::ZERO).expect("material");
    }
    let mut group = c.benchmark_group("wgpu_render_1280x720_variants");
    group.sample_size(10);
    for (name, f) in [("directional", &directional), ("classic_point", &classic), ("no_specular", &matte)] {
        for specialise in [true, false] {
            gpu.set_specialisation(specialise);
            let id = BenchmarkId::new(name, if specialise { "specialised" } else { "generic" });
            group.bench_with_input(id, f, |b, f| b.iter(|| gpu.render(f).expect("render")));
        }
    }
    gpu.set_specialisation(true);
    group.finish();
}

/// The same frames with a base colour texture (256×256, trilinear) on every sphere: the cost of
/// the textured variants (the untextured group above must not change with textures).
fn textured(c: &mut Criterion, gpu: &mut render_wgpu::Renderer, mesh: &Arc<Mesh>) {
    let mut planar = (**mesh).clone();
    planar.uv0 = Some(planar.positions.iter().map(|p| glam::Vec2::new(0.5 + 0.5 * p.x, 0.5 - 0.5 * p.y)).collect());
    let planar = Arc::new(planar);
    let texels: Vec<u8> = (0..256u32 * 256).flat_map(|i| [(i % 256) as u8, (i / 256) as u8, 128, 255]).collect();
    let texture = Arc::new(Texture::from_rgba8(256, 256, texels, ColorSpace::Srgb).expect("texture"));
    let textures = Textures { base: Some(TextureRef::new(texture)), ..Textures::NONE };
    let mut group = c.benchmark_group("wgpu_render_1280x720_textured");
    group.sample_size(10);
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let mut f = frame(&planar, mode, 8, 1280, 720);
        for d in &mut f.draws {
            d.textures = textures.clone();
        }
        let id = BenchmarkId::new(mode.name(), "8_lights");
        group.bench_with_input(id, &f, |b, f| b.iter(|| gpu.render(f).expect("render")));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
