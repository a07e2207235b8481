//! Frame time per shading mode at 1920×1080 with 1, 8 and 64 lights, and the SIMD levels of
//! the per-pixel path back to back.
//!
//! The scene: 12 spheres (24×12 segments) on a 32×32-cell floor, 8 384 triangles. Lights: one
//! directional light, plus point lights with a finite range (culled per tile) for the 8- and
//! 64-light cases. After criterion's measurements, a summary prints ms per frame, ns per
//! pixel-light (visible pixels × lights) and triangles per second from a median of timed frames.
//!
//! `cargo bench -p raster-cpu --bench render -- --measurement-time 2 --warm-up-time 1`

use criterion::{Criterion, criterion_main};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Light, SimdLevel};
use material::{Camera, Draw, Frame, Material, Output, ShadingMode};
use raster_cpu::{Renderer, shapes};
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
        })
        .collect();
    draws.push(Draw {
        mesh: Arc::new(shapes::plane(20.0, 32)),
        transform: Mat4::from_translation(Vec3::new(0.0, 0.0, -3.0)),
        material,
        shading: mode,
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
    g.finish();
    let mut g = c.benchmark_group("render-1080p-simd");
    for level in levels() {
        let mut r = Renderer::with_simd(level);
        let f = frame(ShadingMode::Phong, 8);
        g.bench_function(format!("phong/8-lights/{}", level.name()), |b| b.iter(|| black_box(r.render(&f).unwrap())));
    }
    g.finish();
}

/// Median wall time of `n` frames, in seconds.
fn median_time(r: &mut Renderer, f: &Frame, n: usize) -> f64 {
    let mut t: Vec<f64> = (0..n)
        .map(|_| {
            let s = Instant::now();
            black_box(r.render(f).unwrap());
            s.elapsed().as_secs_f64()
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[n / 2]
}

fn summary(_: &mut Criterion) {
    println!("\nsummary (median of 15 frames, 1920x1080):");
    println!(
        "{:<8} {:>7} {:>7} {:>9} {:>11} {:>14} {:>10}",
        "mode", "lights", "simd", "ms/frame", "ns/px-light", "Mtriangles/s", "visible px"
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
        let t = median_time(&mut r, &f, 15);
        let s = r.last_stats();
        println!(
            "{:<8} {:>7} {:>7} {:>9.2} {:>11.3} {:>14.2} {:>10}",
            mode.name(),
            n,
            level.name(),
            t * 1e3,
            t * 1e9 / (s.pixels_visible as f64 * n as f64),
            s.triangles_in as f64 / t / 1e6,
            s.pixels_visible
        );
    }
}

// `criterion_group!` defines an undocumented `pub fn`: keep it in a private module.
mod groups {
    criterion::criterion_group!(benches, super::bench, super::summary);
}
criterion_main!(groups::benches);
