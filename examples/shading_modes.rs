//! Why shading, and what each mode interpolates. On a coarse sphere (12×6 segments) and a fine
//! one (96×48), with one sharp highlight (Blinn, σ = 200):
//!
//! - **one colour**: every pixel the material's diffuse colour (no lighting): a flat disc, no
//!   shape at all;
//! - **flat**: lit once per triangle (face normal at the centroid): facets;
//! - **Gouraud**: lit per vertex, colours interpolated: smooth, but the highlight between
//!   vertices is missed or smeared into a star;
//! - **Phong**: normals interpolated, lit per pixel: the highlight where it belongs;
//! - **|Gouraud − Phong| × 4**: what Gouraud loses. On the fine mesh it almost vanishes.
//!
//! `cargo run --release --example shading_modes [-- --window]` writes
//! `target/examples/shading_modes.png`.

mod common;

use kappa::prelude::*;
use kappa::sheet::{Panel, compose, difference};

fn sphere_scene(segments: u32, mode: ShadingMode, unlit: bool) -> Scene {
    let mut s = common::scene(160, 160, Vec3::new(0.0, 0.0, 3.6), Vec3::ZERO);
    s.settings.shading = mode.into();
    let diffuse = Vec3::new(0.2, 0.35, 0.8);
    let m = common::material(diffuse * 0.3, diffuse, Vec3::splat(0.9), 200.0);
    // Unlit: the diffuse colour as emission, and only the emissive term summed.
    let m = if unlit { m.with_emissive(diffuse).unwrap_or(m) } else { m };
    if unlit {
        s.settings.lighting.terms = TermSet::EMISSIVE;
    }
    common::object(&mut s, shapes::uv_sphere(1.0, segments, segments / 2), Vec3::ZERO, m);
    common::light(&mut s, Light::point(Vec3::new(1.2, 1.0, 3.0), Vec3::ONE, 1.0));
    common::light(&mut s, Light::ambient(Vec3::ONE, 0.3));
    s
}

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let mut panels = Vec::new();
    for (segments, name) in [(12, "coarse"), (96, "fine")] {
        let mut render = |mode, unlit, label: String| -> Result<Panel, Error> {
            common::panel(backend, &mut sphere_scene(segments, mode, unlit), label)
        };
        panels.push(render(ShadingMode::Phong, true, format!("{name}: one colour"))?);
        panels.push(render(ShadingMode::Flat, false, format!("{name}: flat"))?);
        let gouraud = render(ShadingMode::Gouraud, false, format!("{name}: Gouraud"))?;
        let phong = render(ShadingMode::Phong, false, format!("{name}: Phong"))?;
        let diff = difference(&gouraud.image, &phong.image, 4.0).unwrap_or_default();
        panels.extend([gouraud, phong, Panel::new("|Gouraud-Phong|x4", diff)]);
    }
    Ok(compose(&panels, 5))
}

common::lecture_example!("shading_modes", picture);

#[cfg(test)]
mod tests {
    use super::*;

    /// The lesson itself: on the coarse mesh Gouraud misses the highlight that Phong keeps;
    /// on the fine mesh the two agree closely.
    #[test]
    fn gouraud_loses_the_highlight_on_the_coarse_mesh_only() {
        let mut cpu = select_backend(BackendChoice::Cpu).unwrap().backend;
        // Per mesh: the largest channel difference between Gouraud and Phong, and the sum.
        let mut difference_of = |segments| {
            let g = cpu.render(&sphere_scene(segments, ShadingMode::Gouraud, false).frame()).unwrap();
            let p = cpu.render(&sphere_scene(segments, ShadingMode::Phong, false).frame()).unwrap();
            let d = difference(&g, &p, 1.0).unwrap();
            let channels = || d.rgba8.chunks_exact(4).flat_map(|c| [c[0], c[1], c[2]]);
            (channels().max().unwrap_or(0), channels().map(u64::from).sum::<u64>())
        };
        let (coarse_max, coarse_sum) = difference_of(12);
        let (fine_max, fine_sum) = difference_of(96);
        assert!(coarse_max >= 100, "Gouraud keeps the coarse highlight: at most {coarse_max}/255 off");
        assert!(fine_max * 3 <= coarse_max, "fine: {fine_max}/255 off, coarse: {coarse_max}/255");
        assert!(fine_sum * 10 < coarse_sum, "difference: fine {fine_sum}, coarse {coarse_sum}");
    }
}
