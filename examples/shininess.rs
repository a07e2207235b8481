//! The shininess σ: the highlight narrows and sharpens as σ grows.
//!
//! - row 1, **Phong** (R·E)^σ, σ = 4, 16, 64, 256;
//! - row 2, **Blinn** (N·H)^σ with the same σ: a wider highlight, since the angle between N and
//!   H is about half the angle between R and E;
//! - row 3, **Blinn with 4σ**: close to Phong with σ again (the usual conversion; exact for
//!   a light and eye in the same direction).
//!
//! `cargo run --release --example shininess [-- --window]` writes
//! `target/examples/shininess.png`.

mod common;

use kappa::prelude::*;
use kappa::sheet::compose;

fn sphere(specular: Specular, sigma: f32) -> Scene {
    let mut s = common::scene(150, 150, Vec3::new(0.0, 0.0, 3.4), Vec3::ZERO);
    s.settings.lighting.specular = specular;
    let m = common::material(Vec3::new(0.05, 0.1, 0.05), Vec3::new(0.2, 0.45, 0.25), Vec3::splat(0.9), sigma);
    common::object(&mut s, shapes::uv_sphere(1.0, 96, 48), Vec3::ZERO, m);
    common::light(&mut s, Light::point(Vec3::new(2.5, 2.0, 2.0), Vec3::ONE, 1.0));
    common::light(&mut s, Light::ambient(Vec3::ONE, 0.5));
    s
}

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let mut panels = Vec::new();
    let rows = [("Phong", Specular::Phong, 1.0), ("Blinn", Specular::Blinn, 1.0), ("Blinn 4x", Specular::Blinn, 4.0)];
    for (name, specular, factor) in rows {
        for sigma in [4.0, 16.0, 64.0, 256.0] {
            let label = format!("{name} s={}", sigma * factor);
            panels.push(common::panel(backend, &mut sphere(specular, sigma * factor), label)?);
        }
    }
    Ok(compose(&panels, 4))
}

common::lecture_example!("shininess", picture);
