//! The classic material presets (the OpenGL teaching table: ambient, diffuse and specular
//! colours and a shininess each), one sphere per preset, labelled with its name as
//! `Material::preset` takes it and the scene file's `preset = "…"` field.
//!
//! `cargo run --release --example materials [-- --window]` writes
//! `target/examples/materials.png`.

mod common;

use kappa::material::preset_names;
use kappa::prelude::*;
use kappa::sheet::compose;

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let mut panels = Vec::new();
    for name in preset_names() {
        let mut s = common::scene(128, 112, Vec3::new(0.0, 0.0, 3.2), Vec3::ZERO);
        let m = Material::preset(name).unwrap_or_default();
        common::object(&mut s, shapes::uv_sphere(1.0, 64, 32), Vec3::ZERO, m);
        let white = Light::point(Vec3::new(2.0, 2.5, 3.0), Vec3::ONE, 1.0).with_colors(Vec3::ONE, Vec3::ONE, Vec3::ONE);
        common::light(&mut s, white);
        panels.push(common::panel(backend, &mut s, name)?);
    }
    Ok(compose(&panels, 6))
}

common::lecture_example!("materials", picture);
