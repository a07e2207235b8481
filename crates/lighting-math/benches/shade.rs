//! Scalar `Lighting::shade` per point against `Lighting::shade_batch` at every SIMD level this
//! CPU has: 64k points × {1, 8, 64} lights (a mix of point, spot and directional lights).
//!
//! `cargo bench -p lighting-math --bench shade -- --warm-up-time 1 --measurement-time 3`

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::Vec3;
use lighting_math::{Attenuation, BatchInput, Cone, Eye, Light, Lighting, LightingOptions, SimdLevel, Surface};
use std::hint::black_box;

const POINTS: usize = 65_536;

fn lights(n: usize) -> Vec<Light> {
    (0..n)
        .map(|i| {
            let f = i as f32;
            let p = Vec3::new((f * 1.7).sin() * 4.0, 3.0 + (f * 0.3).cos(), (f * 2.3).cos() * 4.0);
            match i % 3 {
                0 => {
                    Light::point(p, Vec3::new(1.0, 0.9, 0.8), 4.0).with_attenuation(Attenuation::Range { range: 12.0 })
                }
                1 => Light::spot(p, -p, Vec3::ONE, 6.0)
                    .with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.1, quadratic: 0.02 })
                    .with_cone(Cone::Smooth { inner_deg: 15.0, outer_deg: 35.0 }),
                _ => Light::directional(Vec3::new(0.3, -1.0, 0.2), Vec3::splat(0.3), 1.0),
            }
        })
        .collect()
}

struct Points {
    p: [Vec<f32>; 3],
    n: [Vec<f32>; 3],
}

fn points() -> Points {
    let side = (POINTS as f64).sqrt() as usize;
    let mut p = [Vec::new(), Vec::new(), Vec::new()];
    let mut n = [Vec::new(), Vec::new(), Vec::new()];
    for i in 0..POINTS {
        let (u, v) = ((i % side) as f32 / side as f32, (i / side) as f32 / side as f32);
        let (x, z) = (u * 8.0 - 4.0, v * 8.0 - 4.0);
        let y = 0.3 * (x * 1.3).sin() * (z * 0.7).cos();
        let nrm = Vec3::new(-0.39 * (x * 1.3).cos() * (z * 0.7).cos(), 1.0, 0.21 * (x * 1.3).sin() * (z * 0.7).sin());
        for (a, b) in p.iter_mut().zip([x, y, z]) {
            a.push(b);
        }
        for (a, b) in n.iter_mut().zip(nrm.to_array()) {
            a.push(b);
        }
    }
    Points { p, n }
}

fn bench(c: &mut Criterion) {
    let best = SimdLevel::best_available();
    let levels: Vec<SimdLevel> = [SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512]
        .into_iter()
        .filter(|l| l.lanes() <= best.lanes())
        .collect();
    println!("lighting-math shade bench: best SIMD level on this CPU: {} ({} lanes)", best.name(), best.lanes());
    let pts = points();
    let surface = Surface { specular: Vec3::splat(0.5), shininess: 48.0, ..Surface::default() };
    let eye = Eye::looking_at(Vec3::new(0.0, 6.0, 9.0), Vec3::ZERO);
    let mut out = [vec![0.0f32; POINTS], vec![0.0f32; POINTS], vec![0.0f32; POINTS]];
    let mut group = c.benchmark_group("shade");
    group.throughput(Throughput::Elements(POINTS as u64));
    group.sample_size(10);
    for n in [1usize, 8, 64] {
        let lighting = Lighting::new(&lights(n), LightingOptions::default(), eye);
        group.bench_with_input(BenchmarkId::new("shade_f32_per_point", n), &n, |b, _| {
            b.iter(|| {
                #[allow(clippy::needless_range_loop)] // one index into nine SoA arrays
                for i in 0..POINTS {
                    let p = Vec3::new(pts.p[0][i], pts.p[1][i], pts.p[2][i]);
                    let nn = Vec3::new(pts.n[0][i], pts.n[1][i], pts.n[2][i]);
                    let c = lighting.shade(p, nn, false, &surface).sum();
                    out[0][i] = c.x;
                    out[1][i] = c.y;
                    out[2][i] = c.z;
                }
                black_box(&out);
            })
        });
        for level in &levels {
            let input = BatchInput {
                position: [&pts.p[0], &pts.p[1], &pts.p[2]],
                normal: [&pts.n[0], &pts.n[1], &pts.n[2]],
                back_facing: &[],
                tint: None,
                ambient_tint: None,
                emissive_tint: None,
            };
            group.bench_with_input(BenchmarkId::new(format!("batch_{}", level.name()), n), &n, |b, _| {
                b.iter(|| {
                    let [r, g, bl] = &mut out;
                    lighting.shade_batch(*level, &input, &surface, [r, g, bl]).expect("equal lengths");
                    black_box(&out);
                })
            });
        }
        // Small batches (one triangle's three vertices, a 4×4 pixel block): the per-call cost.
        for (name, len) in [("batch_small_3", 3usize), ("batch_small_16", 16)] {
            let input = BatchInput {
                position: [&pts.p[0][..len], &pts.p[1][..len], &pts.p[2][..len]],
                normal: [&pts.n[0][..len], &pts.n[1][..len], &pts.n[2][..len]],
                back_facing: &[],
                tint: None,
                ambient_tint: None,
                emissive_tint: None,
            };
            group.bench_with_input(BenchmarkId::new(format!("{name}_{}", best.name()), n), &n, |b, _| {
                b.iter(|| {
                    for _ in 0..POINTS / len {
                        let [r, g, bl] = &mut out;
                        let o = [&mut r[..len], &mut g[..len], &mut bl[..len]];
                        lighting.shade_batch(best, black_box(&input), &surface, o).expect("equal lengths");
                    }
                    black_box(&out);
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
