//! Frame time per shading mode at 1920×1080 with 1, 8 and 64 lights, and the SIMD levels of
//! the per-pixel path back to back.
//!
//! The scene: 12 spheres (24×12 segments) on a 32×32-cell floor, 8 384 triangles. Lights: one
//! directional light, plus point lights with a finite range (culled per 16×16 block) for the 8-
//! and 64-light cases. After criterion's measurements, a summary prints ms per frame, ns per
//! pixel-light (visible pixels × lights), triangles per second, and the lights per pixel the
//! per-pixel path evaluated after culling, from a median of timed frames. The same frame with a
//! base colour texture on every draw is timed per mode too (`render-1080p-textured-*`).
//!
//! `cargo bench -p raster-cpu --bench render -- --measurement-time 2 --warm-up-time 1`

use criterion::{Criterion, criterion_main};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Light, SimdLevel};
use material::shapes;
use material::{Camera, Draw, Frame, Material, Output, ShadingMode};
use raster_cpu::Renderer;
use std::hint::black_box;
use std::sync::Arc;
use std::time::Instant;

const MODES: [ShadingMode; 3] = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong];
const LIGHTS: [usize; 3] = [1, 8, 64];

fn lights(n: usize) -> Vec<Light> {
    let mut l = vec![Light::directional(Vec3::new(-0.4, -1.0, -0.3), Vec3::splat(0.8), 1.0)];
    for i in 1..n {
        let a = i as f32 * 2.399_963; // golden angle: lights spread over the floor
        let r = 1.0 + 7.0 * (i as f32 / n as f32).sqrt();
        let c = Vec3::new(0.5 + 0.5 * a.cos(), 0.5 + 0.5 * (a * 1.3).sin(), 0.6);
        l.push(
            Light::point(Vec3::new(r * a.cos(), 0.8, r * a.sin() - 2.0), c, 2.0)
                .with_attenuation(Attenuation::Range { range: 3.0 }),
        );
    }
    l
}

fn frame(mode: ShadingMode, n_lights: usize) -> Frame {
    let mesh = Arc::new(shapes::uv_sphere(0.8, 24, 12));
    let material =
        Material::new(Vec3::splat(0.1), Vec3::new(0.8, 0.5, 0.3), Vec3::splat(0.5), Vec3::ZERO, 32.0).unwrap();
    let mut draws: Vec<Draw> = (0..12)
        .map(|i| Draw {
            mesh: mesh.clone(),
            transform: Mat4::from_translation(Vec3::new((i % 4) as f32 * 2.2 - 3.3, 0.8, (i / 4) as f32 * -2.2)),
            material,
            shading: mode,
            textures: material::Textures::NONE,
        })
        .collect();
    draws.push(Draw {
        mesh: Arc::new(shapes::plane(20.0, 32)),
        transform: Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0)),
        material,
        shading: mode,
        textures: material::Textures::NONE,
    });
    Frame {
        camera: Camera {
            eye: Vec3::new(0.0, 4.0, 7.0),
            target: Vec3::new(0.0, 0.0, -2.5),
            fov_y_deg: 50.0,
            ..Camera::default()
        },
        output: Output { width: 1920, height: 1080, ..Output::default() },
        lights: lights(n_lights),
        draws,
        ..Frame::default()
    }
}

/// `frame(mode, 8)` with a 256×256 base colour texture (trilinear, repeating four times over
/// the floor) on every draw: the textured path's cost (the spheres have no coordinates and read
/// one texel, the floor samples per pixel).
fn textured(mode: ShadingMode) -> Frame {
    use material::texture::{ColorSpace, Texture, TextureRef, Textures, UvTransform};
    let texels: Vec<u8> = (0..256u32 * 256)
        .flat_map(|i| {
            let (x, y) = (i % 256, i / 256);
            [(x ^ y) as u8, (x * 3) as u8, (y * 5) as u8, 255]
        })
        .collect();
    let tex = Arc::new(Texture::from_rgba8(256, 256, texels, ColorSpace::Srgb).unwrap());
    let transform = UvTransform { scale: glam::Vec2::splat(4.0), ..UvTransform::IDENTITY };
    let textures = Textures { base: Some(TextureRef { transform, ..TextureRef::new(tex) }), ..Textures::NONE };
    let mut f = frame(mode, 8);
    for d in &mut f.draws {
        d.textures = textures.clone();
    }
    f
}

fn levels() -> Vec<SimdLevel> {
    let best = SimdLevel::best_available();
    [SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512].into_iter().filter(|l| l.lanes() <= best.lanes()).collect()
}

fn bench(c: &mut Criterion) {
    let level = SimdLevel::detect();
    println!(
        "raster-cpu bench: SIMD level {} ({} lanes), {} threads",
        level.name(),
        level.lanes(),
        rayon::current_num_threads()
    );
    let mut renderer = Renderer::with_simd(level);
    let mut g = c.benchmark_group(format!("render-1080p-{}", level.name()));
    for mode in MODES {
        for n in LIGHTS {
            let f = frame(mode, n);
            g.bench_function(format!("{}/{}-lights", mode.name(), n), |b| {
                b.iter(|| black_box(renderer.render(&f).unwrap()))
            });
        }
    }
    // The same frame rendered into a reused image (an animation loop): no 40 MB allocation.
    let f = frame(ShadingMode::Phong, 8);
    let mut image = renderer.render(&f).unwrap();
    g.bench_function("phong/8-lights/render_into", |b| b.iter(|| renderer.render_into(&f, black_box(&mut image))));
    g.finish();
    let mut g = c.benchmark_group(format!("render-1080p-textured-{}", level.name()));
    for mode in MODES {
        let f = textured(mode);
        g.bench_function(format!("{}/8-lights", mode.name()), |b| b.iter(|| black_box(renderer.render(&f).unwrap())));
    }
    g.finish();
    let mut g = c.benchmark_group("render-1080p-simd");
    for level in levels() {
        let mut r = Renderer::with_simd(level);
        let f = frame(ShadingMode::Phong, 8);
        g.bench_function(format!("phong/8-lights/{}", level.name()), |b| b.iter(|| black_box(r.render(&f).unwrap())));
    }
    g.finish();
}

/// CPU time (user + system) of this process so far, in seconds, where `/proc` tells it.
/// Unlike wall time it does not grow when other processes take the cores.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses): utime and stime are 12 and 13.
    let rest = stat.rsplit_once(')')?.1;
    let fields: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = fields.get(11)?.parse::<f64>().ok()? + fields.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0) // USER_HZ is 100 on Linux
}

/// Median and best wall time of `n` frames, in seconds.
fn median_time(r: &mut Renderer, f: &Frame, n: usize) -> (f64, f64) {
    let mut t: Vec<f64> = (0..n)
        .map(|_| {
            let s = Instant::now();
            black_box(r.render(f).unwrap());
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[n / 2], t[0])
}

fn summary(_: &mut Criterion) {
    println!("\nsummary (median and best of 15 frames, 1920x1080; ns/px-light = median / (visible pixels x lights);");
    println!("cpu ms = CPU time of all threads per frame; * = per-pixel path after per-block range culling:");
    println!("evaluated lights per pixel, and median time per evaluation):");
    println!(
        "{:<8} {:>6} {:>7} {:>9} {:>8} {:>8} {:>11} {:>13} {:>10} {:>11} {:>13}",
        "mode",
        "lights",
        "simd",
        "ms/frame",
        "best ms",
        "cpu ms",
        "ns/px-light",
        "Mtriangles/s",
        "visible px",
        "lights/px*",
        "ns/px-light*"
    );
    let mut rows = Vec::new();
    for mode in MODES {
        for n in LIGHTS {
            rows.push((mode, n, SimdLevel::detect()));
        }
    }
    for level in levels() {
        rows.push((ShadingMode::Phong, 8, level));
    }
    for (mode, n, level) in rows {
        let f = frame(mode, n);
        let mut r = Renderer::with_simd(level);
        r.render(&f).unwrap();
        let cpu0 = cpu_seconds();
        let (t, best) = median_time(&mut r, &f, 15);
        let cpu = match (cpu0, cpu_seconds()) {
            (Some(a), Some(b)) => (b - a) / 15.0,
            _ => f64::NAN,
        };
        let s = r.last_stats();
        let culled = s.pixel_lights as f64 / s.pixels_visible as f64;
        println!(
            "{:<8} {:>6} {:>7} {:>9.2} {:>8.2} {:>8.1} {:>11.3} {:>13.2} {:>10} {:>11.2} {:>13.3}",
            mode.name(),
            n,
            level.name(),
            t * 1e3,
            best * 1e3,
            cpu * 1e3,
            t * 1e9 / (s.pixels_visible as f64 * n as f64),
            s.triangles_in as f64 / t / 1e6,
            s.pixels_visible,
            culled,
            if s.pixel_lights > 0 { t * 1e9 / s.pixel_lights as f64 } else { f64::NAN },
        );
    }
}

// `criterion_group!` defines an undocumented `pub fn`: keep it in a private module.
mod groups {
    criterion::criterion_group!(benches, super::bench, super::summary);
}
criterion_main!(groups::benches);
