//! The three terms of the lighting equation, κ = c_a + I_d·c_d + I_s·c_s, one panel each and
//! their sum: the ambient term (l_a⊗m_a, here with the global ambient), the Lambert diffuse term
//! max(N·L, 0)·l_d⊗m_d, the specular term s^σ·l_s⊗m_s (Blinn: s = N·H), and κ.
//!
//! `cargo run --release --example phong_terms [-- --window]` writes
//! `target/examples/phong_terms.png`.

mod common;

use kappa::prelude::*;
use kappa::sheet::compose;

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let terms = [
        ("ambient  c_a", TermSet::AMBIENT),
        ("diffuse  I_d c_d", TermSet::DIFFUSE),
        ("specular I_s c_s", TermSet::SPECULAR),
        ("sum      kappa", TermSet::ALL),
    ];
    let mut panels = Vec::new();
    for (label, set) in terms {
        let mut s = common::scene(200, 160, Vec3::new(0.0, 0.0, 4.0), Vec3::ZERO);
        s.settings.lighting.global_ambient = Vec3::splat(0.1);
        s.settings.lighting.terms = set;
        let m = common::material(Vec3::new(0.6, 0.2, 0.2), Vec3::new(0.8, 0.25, 0.2), Vec3::splat(0.8), 40.0);
        common::object(&mut s, shapes::uv_sphere(1.0, 64, 32), Vec3::ZERO, m);
        let lamp =
            Light::point(Vec3::new(2.0, 2.0, 3.0), Vec3::ONE, 1.0).with_colors(Vec3::splat(0.25), Vec3::ONE, Vec3::ONE);
        common::light(&mut s, lamp);
        panels.push(common::panel(backend, &mut s, label)?);
    }
    Ok(compose(&panels, 4))
}

common::lecture_example!("phong_terms", picture);
