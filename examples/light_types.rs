//! The four kinds of light, a panel each, on the same sphere and floor:
//!
//! - **point**: at a position, L = normalize(p_light − p); classic attenuation
//!   1/(k_c + k_l·d + k_q·d²);
//! - **spot**: a point light with a cone; here the classic (cos θ)^exponent inside a cutoff;
//! - **directional**: L = −direction everywhere (the sun): no position, no attenuation;
//! - **ambient**: l_a⊗m_a only, the same at every point: no shape at all.
//!
//! `cargo run --release --example light_types [-- --window]` writes
//! `target/examples/light_types.png`.

mod common;

use kappa::prelude::*;
use kappa::sheet::compose;

fn with_light(light: Light) -> Scene {
    let mut s = common::scene(200, 150, Vec3::new(0.0, 2.2, 5.0), Vec3::new(0.0, 0.4, 0.0));
    let ivory = common::material(Vec3::splat(0.8), Vec3::splat(0.8), Vec3::splat(0.5), 30.0);
    common::object(&mut s, shapes::uv_sphere(0.8, 64, 32), Vec3::new(0.0, 0.8, 0.0), ivory);
    common::object(
        &mut s,
        shapes::plane(8.0, 8),
        Vec3::ZERO,
        common::material(Vec3::splat(0.5), Vec3::splat(0.6), Vec3::ZERO, 1.0),
    );
    common::light(&mut s, light);
    s
}

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let warm = Vec3::new(1.0, 0.9, 0.75);
    let classic = Attenuation::Classic { constant: 1.0, linear: 0.1, quadratic: 0.05 };
    let lights = [
        ("point k = 1, .1, .05", Light::point(Vec3::new(1.5, 2.0, 1.5), warm, 1.6).with_attenuation(classic)),
        (
            "spot cutoff 25 exp 10",
            Light::spot(Vec3::new(0.0, 4.0, 1.0), Vec3::new(0.0, -1.0, -0.25), warm, 1.8)
                .with_attenuation(classic)
                .with_cone(Cone::Classic { cutoff_deg: 25.0, exponent: 10.0 }),
        ),
        ("directional (-1,-2,-1)", Light::directional(Vec3::new(-1.0, -2.0, -1.0), warm, 1.0)),
        ("ambient 0.6", Light::ambient(warm, 0.6)),
    ];
    let mut panels = Vec::new();
    for (label, light) in lights {
        panels.push(common::panel(backend, &mut with_light(light), label)?);
    }
    Ok(compose(&panels, 4))
}

common::lecture_example!("light_types", picture);
