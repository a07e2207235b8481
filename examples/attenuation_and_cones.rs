//! How light falls off with distance and at the edge of a spot, on a floor seen from above.
//!
//! - row 1, a point light 1 unit above the floor: no attenuation; classic 1/(k_c + k_l·d +
//!   k_q·d²) with k = (1, 0.5, 0) and (1, 0, 0.5); the windowed inverse square of glTF,
//!   clamp(1 − (d/r)⁴, 0, 1)/d², with r = 4 (the light reaches nothing beyond r);
//! - row 2, a spot light pointing straight down: the classic cone, cutoff 30° with exponent 0
//!   (a hard edge) and 20 (a soft centre, still a hard edge), against the smooth inner/outer
//!   cone of glTF, 20°/30° and 5°/30° (t = (cos θ − cos outer)/(cos inner − cos outer), t²).
//!
//! `cargo run --release --example attenuation_and_cones [-- --window]` writes
//! `target/examples/attenuation_and_cones.png`.

mod common;

use kappa::prelude::*;
use kappa::sheet::compose;

fn floor_with(light: Light) -> Scene {
    let mut s = common::scene(180, 180, Vec3::new(0.0, 7.0, 0.01), Vec3::ZERO);
    let m = common::material(Vec3::ZERO, Vec3::splat(0.8), Vec3::ZERO, 1.0);
    common::object(&mut s, shapes::plane(5.0, 50), Vec3::ZERO, m);
    common::light(&mut s, light);
    s
}

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let at = Vec3::new(0.0, 1.0, 0.0);
    let point = |a| Light::point(at, Vec3::ONE, 1.0).with_attenuation(a);
    let classic = |constant, linear, quadratic| Attenuation::Classic { constant, linear, quadratic };
    let spot = |cone| Light::spot(Vec3::new(0.0, 2.0, 0.0), Vec3::NEG_Y, Vec3::ONE, 1.0).with_cone(cone);
    let panels = [
        ("none", point(Attenuation::None)),
        ("k = 1, .5, 0", point(classic(1.0, 0.5, 0.0))),
        ("k = 1, 0, .5", point(classic(1.0, 0.0, 0.5))),
        ("range 4", point(Attenuation::Range { range: 4.0 })),
        ("cutoff 30 exp 0", spot(Cone::Classic { cutoff_deg: 30.0, exponent: 0.0 })),
        ("cutoff 30 exp 20", spot(Cone::Classic { cutoff_deg: 30.0, exponent: 20.0 })),
        ("inner 20 outer 30", spot(Cone::Smooth { inner_deg: 20.0, outer_deg: 30.0 })),
        ("inner 5 outer 30", spot(Cone::Smooth { inner_deg: 5.0, outer_deg: 30.0 })),
    ];
    let mut out = Vec::new();
    for (label, light) in panels {
        out.push(common::panel(backend, &mut floor_with(light), label)?);
    }
    Ok(compose(&out, 4))
}

common::lecture_example!("attenuation_and_cones", picture);
