//! Golden images: every shading mode under every light kind, and the options that change
//! what a mode computes. Tolerance: see `common::check_golden` (2/255 per channel, 0.2 % of
//! pixels exempt). Regenerate with `BLESS=1 cargo test -p raster-cpu --test golden`.

mod common;

use common::{check_golden, draw, light, scene, shiny};
use glam::{Mat4, Vec3};
use lighting_math::{Light, Specular, TermSet, Viewer};
use material::shapes;
use material::{Encoding, ShadingMode};
use raster_cpu::Renderer;

const W: u32 = 160;
const H: u32 = 120;
const MODES: [ShadingMode; 3] = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong];

#[test]
fn modes_by_light_kind() {
    let mut r = Renderer::new();
    for kind in ["point", "spot", "spot_classic", "directional", "ambient", "range"] {
        for mode in MODES {
            let frame = scene(W, H, mode, light(kind));
            check_golden(&format!("{}-{kind}", mode.name()), &r.render(&frame).unwrap());
        }
    }
}

#[test]
fn lighting_options() {
    let mut r = Renderer::new();
    for mode in MODES {
        let mut frame = scene(W, H, mode, light("mixed"));
        frame.lighting.specular = Specular::Phong;
        frame.lighting.viewer = Viewer::Infinite;
        frame.lighting.global_ambient = Vec3::new(0.1, 0.1, 0.2);
        check_golden(&format!("{}-phong-infinite", mode.name()), &r.render(&frame).unwrap());

        let mut frame = scene(W, H, mode, light("mixed"));
        frame.lighting.terms = TermSet::SPECULAR;
        frame.output.encoding = Encoding::Linear;
        check_golden(&format!("{}-specular-linear", mode.name()), &r.render(&frame).unwrap());
    }
}

/// An open bowl (half sphere, cut off by the near plane of its bottom) seen from inside and
/// outside: with two-sided lighting the inside is lit, without it is dark; culling removes it.
#[test]
fn two_sided_and_culling() {
    let mut r = Renderer::new();
    for mode in MODES {
        for (two_sided, cull) in [(false, false), (true, false), (true, true)] {
            let mut frame = scene(W, H, mode, light("mixed"));
            let mut bowl = shapes::uv_sphere(0.9, 32, 16);
            // Keep the lower half only: an open mesh whose inside faces the camera.
            let keep: Vec<u32> = bowl
                .indices
                .chunks_exact(3)
                .filter(|t| t.iter().all(|&i| bowl.positions[i as usize].y <= 1e-3))
                .flatten()
                .copied()
                .collect();
            bowl.indices = keep;
            frame.draws[0] = draw(
                bowl,
                Mat4::from_translation(Vec3::new(-0.9, 0.9, 0.0)) * Mat4::from_rotation_x(1.0),
                shiny(Vec3::new(0.9, 0.8, 0.2)),
                mode,
            );
            frame.lighting.two_sided = two_sided;
            frame.cull_back_faces = cull;
            let name = format!(
                "{}-bowl{}{}",
                mode.name(),
                if two_sided { "-two-sided" } else { "" },
                if cull { "-culled" } else { "" }
            );
            check_golden(&name, &r.render(&frame).unwrap());
        }
    }
}

/// Vertex colours tint the diffuse; a mirrored transform keeps its front faces (culling on).
#[test]
fn vertex_colors_and_mirroring() {
    let mut r = Renderer::new();
    for mode in MODES {
        let mut frame = scene(W, H, mode, light("mixed"));
        let mut sphere = shapes::uv_sphere(0.9, 32, 16);
        sphere.colors = Some(sphere.positions.iter().map(|p| (*p / 0.9 + Vec3::ONE) * 0.5).collect());
        frame.draws[0] = draw(sphere, Mat4::from_translation(Vec3::new(-0.9, 0.9, 0.0)), shiny(Vec3::ONE), mode);
        let mirror = Mat4::from_translation(Vec3::new(1.1, 0.6, 0.3))
            * Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0))
            * Mat4::from_rotation_y(0.6);
        frame.draws[1].transform = mirror;
        frame.cull_back_faces = true;
        frame.lights.push(Light::point(Vec3::new(-2.0, 1.0, 2.5), Vec3::new(0.4, 0.4, 1.0), 1.0));
        check_golden(&format!("{}-colors-mirrored", mode.name()), &r.render(&frame).unwrap());
    }
}
