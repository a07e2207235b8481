//! Light culling per screen tile (the compute pass before the render pass): a frame with about a
//! thousand ranged lights, a handful of which reach each pixel, renders as raster-cpu renders it
//! and as the same frame with culling off; so does a frame whose lights overflow a tile's list,
//! or a coarse tile's.
//! The lists hold every light that reaches a pixel of their tile, and few others.

mod common;

use common::meshes::{plane, sphere};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Cone, Light};
use material::{Camera, Draw, Encoding, Extras, Frame, Material, Mesh, Output, Rendered, ShadingMode};
use std::sync::Arc;

/// As tests/parity.rs.
const CHANNEL_TOLERANCE: u8 = 2;
const MIN_MATCHING: f64 = 0.995;

/// A deterministic pseudo-random number in [0, 1).
fn rand(seed: &mut u32) -> f32 {
    *seed ^= *seed << 13;
    *seed ^= *seed >> 17;
    *seed ^= *seed << 5;
    (*seed >> 8) as f32 / (1u32 << 24) as f32
}

fn colour(seed: &mut u32) -> Vec3 {
    Vec3::new(0.3 + 0.7 * rand(seed), 0.3 + 0.7 * rand(seed), 0.3 + 0.7 * rand(seed))
}

fn ranged(light: Light, range: f32) -> Light {
    light.with_attenuation(Attenuation::Range { range })
}

/// `n` ranged point lights scattered over the floor [−20, 20]², 0.4 above it, of range 2.2: about
/// six reach each point of the floor.
fn scattered(n: usize, seed: &mut u32) -> Vec<Light> {
    (0..n)
        .map(|_| {
            let p = Vec3::new(40.0 * rand(seed) - 20.0, 0.4, 40.0 * rand(seed) - 20.0);
            ranged(Light::point(p, colour(seed), 0.35), 2.2)
        })
        .collect()
}

fn scene(lights: Vec<Light>, width: u32, height: u32) -> Frame {
    let floor = Arc::new(plane(40.0, 16));
    let ball = Arc::new(sphere(1.0, 32, 16));
    let shiny = Material::new(Vec3::splat(0.2), Vec3::new(0.8, 0.7, 0.6), Vec3::splat(0.5), Vec3::ZERO, 32.0).unwrap();
    let draw = |mesh: &Arc<Mesh>, transform, shading| Draw {
        mesh: mesh.clone(),
        transform,
        material: shiny,
        shading,
        textures: material::Textures::NONE,
    };
    Frame {
        camera: Camera {
            eye: Vec3::new(0.0, 7.0, 12.0),
            target: Vec3::new(0.0, 0.0, -2.0),
            far: 200.0,
            ..Camera::default()
        },
        output: Output {
            width,
            height,
            background: Vec3::new(0.05, 0.05, 0.1),
            encoding: Encoding::Srgb,
            extras: Extras::ALL,
        },
        lights,
        draws: vec![
            draw(&floor, Mat4::IDENTITY, ShadingMode::Phong),
            draw(&ball, Mat4::from_translation(Vec3::new(-2.0, 1.0, 0.0)), ShadingMode::Phong),
            // Gouraud and flat draws loop every light, in the same frame.
            draw(&ball, Mat4::from_translation(Vec3::new(2.5, 1.0, 1.0)), ShadingMode::Gouraud),
            draw(&ball, Mat4::from_translation(Vec3::new(0.0, 1.0, -5.0)), ShadingMode::Flat),
        ],
        ..Frame::default()
    }
}

fn matching(a: &Rendered, b: &Rendered) -> (f64, u8) {
    let mut ok = 0usize;
    let mut max = 0u8;
    for (p, q) in a.rgba8.chunks_exact(4).zip(b.rgba8.chunks_exact(4)) {
        let d = (0..4).map(|i| p[i].abs_diff(q[i])).max().unwrap_or(0);
        max = max.max(d);
        ok += usize::from(d <= CHANNEL_TOLERANCE);
    }
    (ok as f64 / (a.width * a.height) as f64, max)
}

/// Renders `frame` with culling on and off and on raster-cpu: culling changes no pixel, and the
/// image matches raster-cpu's as tests/parity.rs asks.
fn check(name: &str, frame: &Frame) {
    let Some(mut gpu) = common::gpu(name) else { return };
    let on = gpu.render(frame).expect("render, culling on");
    gpu.set_light_culling(false);
    let off = gpu.render(frame).expect("render, culling off");
    gpu.set_light_culling(true);
    let again = gpu.render(frame).expect("render, culling on again");
    let cpu = raster_cpu::Renderer::new().render(frame).expect("raster-cpu");
    let lit = on.rgba8.chunks_exact(4).filter(|p| p[0] > 40 || p[1] > 40).count();
    assert!(lit * 4 > (frame.output.width * frame.output.height) as usize, "{name}: too dark to compare ({lit} lit)");
    assert_eq!(on.rgba8, again.rgba8, "{name}: culling on twice");
    // The lists keep the lights' order and leave out only exact zeros: the very same sums.
    assert_eq!(on.linear, off.linear, "{name}: culling changed a pixel");
    assert_eq!(on.rgba8, off.rgba8, "{name}: culling changed a pixel");
    assert_eq!(on.depth, off.depth, "{name}: culling changed the depth");
    let (m, max) = matching(&on, &cpu);
    assert!(
        m >= MIN_MATCHING,
        "{name}: {:.3} % of pixels within {CHANNEL_TOLERANCE}/255 of raster-cpu (max {max})",
        m * 100.0
    );
}

#[test]
fn a_thousand_ranged_lights_render_as_without_culling_and_as_raster_cpu() {
    let mut seed = 0x9e37_79b9;
    let lights = scattered(1000, &mut seed);
    // About six lights per point of the floor, none reaching everywhere.
    let reaching = |p: Vec3| lights.iter().filter(|l| (l.position().unwrap() - p).length() < 2.2).count();
    let counts: Vec<usize> = (0..100)
        .map(|i| reaching(Vec3::new((i % 10) as f32 * 3.0 - 14.0, 0.0, (i / 10) as f32 * 3.0 - 14.0)))
        .collect();
    let mean = counts.iter().sum::<usize>() as f64 / counts.len() as f64;
    assert!((3.0..12.0).contains(&mean), "{mean} lights reach a point on average");
    check("thousand-lights", &scene(lights, 160, 120));
}

#[test]
fn unculled_lights_reach_every_tile_beside_culled_ones() {
    let mut seed = 0x1234_5678;
    let mut lights = vec![
        Light::ambient(Vec3::new(0.05, 0.04, 0.03), 1.0),
        Light::directional(Vec3::new(-0.3, -1.0, -0.2), Vec3::new(0.2, 0.2, 0.3), 0.5),
        // Unranged: classic attenuation reaches everywhere.
        Light::point(Vec3::new(0.0, 4.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Classic {
            constant: 1.0,
            linear: 0.1,
            quadratic: 0.05,
        }),
    ];
    lights.extend(scattered(600, &mut seed));
    // Ranged spots too, some with ambient colours (zero beyond the range as well).
    for i in 0..40 {
        let p = Vec3::new(i as f32 - 20.0, 1.5, 2.0 * (i % 5) as f32 - 6.0);
        let spot = Light::spot(p, Vec3::new(0.2, -1.0, 0.1), colour(&mut seed), 0.6)
            .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 35.0 })
            .with_colors(Vec3::splat(0.02), Vec3::splat(0.5), Vec3::splat(0.5));
        lights.push(ranged(spot, 3.0));
    }
    check("mixed-lights", &scene(lights, 128, 96));
}

#[test]
fn an_overflowing_tile_falls_back_to_every_light() {
    let mut seed = 0xdead_beef;
    let mut lights = scattered(300, &mut seed);
    // 400 lights over one spot of the floor, each reaching far enough to cover a few tiles: far
    // more than a tile's list holds.
    for _ in 0..400 {
        let p = Vec3::new(rand(&mut seed) - 0.5, 0.5 + rand(&mut seed), rand(&mut seed) - 2.5);
        lights.push(ranged(Light::point(p, colour(&mut seed), 0.01), 3.0));
    }
    check("overflow", &scene(lights, 128, 96));
}

#[test]
fn an_overflowing_coarse_tile_falls_back_to_every_light() {
    // More lights than a coarse tile's list holds (1,024), all over one small patch of the
    // floor, beside the scattered ones: its tiles test every light of the frame instead.
    let mut seed = 0xc0a5_e001;
    let mut lights = scattered(200, &mut seed);
    for _ in 0..1100 {
        // Within one coarse tile of the 128 × 96 picture: away from its middle column and the
        // row 64 pixels down, where its coarse tiles meet.
        let p = Vec3::new(rand(&mut seed) - 3.5, 0.2, rand(&mut seed) - 3.5);
        lights.push(ranged(Light::point(p, colour(&mut seed), 0.02), 0.4));
    }
    check("coarse-overflow", &scene(lights, 128, 96));
}

#[test]
fn culling_follows_the_camera_far_from_the_origin() {
    // Eye space: the lists are built from eye-space lights, whatever the world coordinates.
    let mut seed = 0x0bad_cafe;
    let mut frame = scene(scattered(500, &mut seed), 96, 72);
    let offset = Vec3::new(1.0e5, -3.0e4, 2.0e5);
    frame.camera.eye += offset;
    frame.camera.target += offset;
    for l in &mut frame.lights {
        if let lighting_math::LightKind::Point { position, .. } = &mut l.kind {
            *position += offset;
        }
    }
    for d in &mut frame.draws {
        d.transform = Mat4::from_translation(offset) * d.transform;
    }
    check("far-from-origin", &frame);
}

#[test]
fn tile_lists_hold_every_light_of_their_pixels_and_few_more() {
    // The floor alone, seen at a grazing angle far away: each tile's list against the lights
    // that reach the floor points of its pixel centres (found by casting each pixel's ray).
    let mut seed = 0x5eed_0001;
    let lights = scattered(1000, &mut seed);
    let mut frame = scene(lights.clone(), 320, 180);
    frame.draws.truncate(1);
    let Some(mut gpu) = common::gpu("tile-lists") else { return };
    gpu.render(&frame).expect("render");
    let got = gpu.last_tile_lights().expect("read back the lists").expect("a frame with ranged lights culls");
    let (w, h) = (frame.output.width, frame.output.height);
    let inv = frame.camera.view_projection(w as f32 / h as f32).inverse();
    let tile = 16;
    let (tx, ty) = got.tiles;
    assert_eq!((tx, ty), (w.div_ceil(tile), h.div_ceil(tile)));
    let mut exact = vec![std::collections::BTreeSet::new(); (tx * ty) as usize];
    for y in 0..h {
        for x in 0..w {
            let ndc = Vec3::new((x as f32 + 0.5) / w as f32 * 2.0 - 1.0, 1.0 - (y as f32 + 0.5) / h as f32 * 2.0, 0.0);
            let (a, b) = (inv.project_point3(ndc), inv.project_point3(ndc.with_z(1.0)));
            let s = a.y / (a.y - b.y);
            let p = a + (b - a) * s;
            if !(s > 0.0 && p.x.abs() < 20.0 && p.z.abs() < 20.0) {
                continue;
            }
            let t = &mut exact[((y / tile) * tx + x / tile) as usize];
            for (i, l) in lights.iter().enumerate() {
                if (l.position().unwrap() - p).length() < 2.2 * 0.999 {
                    t.insert(i);
                }
            }
        }
    }
    let mut sums = (0usize, 0usize);
    for (i, (count, exact)) in got.counts.iter().zip(&exact).enumerate() {
        let count = count.expect("no tile overflows") as usize;
        assert!(count >= exact.len(), "tile {i}: {count} lights listed, {} reach its pixels", exact.len());
        sums = (sums.0 + count, sums.1 + exact.len());
    }
    let ratio = sums.0 as f64 / sums.1 as f64;
    println!(
        "tile lists: {:.2} lights on average, {:.2} reach the pixels ({ratio:.3}×)",
        got.mean(),
        sums.1 as f64 / got.counts.len() as f64
    );
    // Measured on lavapipe: 1.13; 1.37 without the sub-frustum's box, 2.4 without the depths.
    assert!(ratio < 1.25, "the lists hold {ratio:.2} times the lights that reach their pixels");
}
