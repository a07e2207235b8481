//! Renders the benchmark scene in a loop and prints each frame time (for profilers):
//! `cargo run --release -p raster-cpu --example prof -- phong 8 20`
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Light};
use material::{Camera, Draw, Frame, Material, Output, ShadingMode};
use raster_cpu::{Renderer, shapes};
use std::sync::Arc;
use std::time::Instant;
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

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = ShadingMode::parse(&args[1]).unwrap();
    let n: usize = args[2].parse().unwrap();
    let iters: usize = args[3].parse().unwrap();
    let f = frame(mode, n);
    let mut r = Renderer::new();
    let mut img = r.render(&f).unwrap();
    for _ in 0..iters {
        let s = Instant::now();
        r.render_into(&f, &mut img).unwrap();
        std::hint::black_box(&img);
        eprintln!("{:.2} ms {:?}", s.elapsed().as_secs_f64() * 1e3, r.last_stats());
    }
}
