//! Light culling per block (by range, spot cone and facing) leaves out only lights that
//! contribute exactly zero: with culling on and off, every pixel is bit-identical, while the
//! light evaluations drop.

mod common;

use common::{scene, shiny};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Cone, Light};
use material::shapes;
use material::{Draw, ShadingMode};
use raster_cpu::Renderer;
use std::sync::Arc;

fn lights() -> Vec<Light> {
    lights_n(24)
}

/// `n` lights of the four kinds below (and two directional ones).
fn lights_n(n: usize) -> Vec<Light> {
    let mut l = Vec::new();
    for i in 0..n {
        let a = i as f32 * 0.9;
        let p = Vec3::new(2.5 * a.cos(), 0.3 + (i % 4) as f32 * 0.7, 2.5 * a.sin());
        let c = Vec3::new(0.5 + 0.5 * a.cos(), 0.6, 0.5 + 0.5 * a.sin());
        l.push(match i % 4 {
            // Ranged point lights: culled by range.
            0 => Light::point(p, c, 2.0).with_attenuation(Attenuation::Range { range: 1.5 }),
            // Narrow spots pointing down: culled outside their cones.
            1 => Light::spot(p + Vec3::Y * 2.0, Vec3::NEG_Y, c, 3.0)
                .with_cone(Cone::Classic { cutoff_deg: 12.0, exponent: 4.0 }),
            2 => Light::spot(p + Vec3::Y * 2.0, Vec3::new(0.1, -1.0, 0.0), c, 3.0)
                .with_cone(Cone::Smooth { inner_deg: 5.0, outer_deg: 15.0 }),
            // Lights under the floor, with and without ambient: culled by facing where the
            // normals all point away (the ambient one never).
            _ if i % 8 == 3 => Light::point(Vec3::new(p.x, -1.5, p.z), c, 1.0),
            _ => Light { ambient: Vec3::splat(0.02), ..Light::point(Vec3::new(p.x, -1.5, p.z), c, 1.0) },
        });
    }
    l.push(Light::directional(Vec3::new(0.0, 1.0, 0.0), Vec3::ONE, 0.5)); // from below: culled by facing
    l.push(Light::directional(Vec3::new(-0.3, -1.0, -0.2), Vec3::ONE, 0.3));
    l
}

#[test]
fn culling_changes_no_pixel() {
    check_culling(lights());
}

/// With many lights they are culled per tile first, then per block from the tile's.
#[test]
fn culling_per_tile_then_block_changes_no_pixel() {
    check_culling(lights_n(120));
}

fn check_culling(lights: Vec<Light>) {
    for two_sided in [false, true] {
        let mut frame = scene(320, 240, ShadingMode::Phong, lights.clone());
        frame.lighting.two_sided = two_sided;
        frame.draws.push(Draw {
            mesh: Arc::new(shapes::uv_sphere(0.45, 20, 10)),
            transform: Mat4::from_translation(Vec3::new(0.0, 0.5, 1.2)),
            material: shiny(Vec3::new(0.3, 0.9, 0.4)),
            shading: ShadingMode::Phong,
            textures: material::Textures::NONE,
        });
        let mut on = Renderer::new();
        let mut off = Renderer::new();
        off.set_light_culling(false);
        let a = on.render(&frame).unwrap();
        let b = off.render(&frame).unwrap();
        let bits = |v: &[[f32; 3]]| v.iter().flat_map(|p| p.map(f32::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&a.linear), bits(&b.linear), "two_sided {two_sided}: culling changed a pixel");
        assert_eq!(a.rgba8, b.rgba8);
        let (s_on, s_off) = (on.last_stats(), off.last_stats());
        assert_eq!(s_on.pixels_lit, s_off.pixels_lit);
        assert_eq!(s_off.pixel_lights, s_off.pixels_lit * frame.lights.len(), "off: every light everywhere");
        assert!(
            s_on.pixel_lights * 3 < s_off.pixel_lights,
            "culling should leave out most lights here: {} of {}",
            s_on.pixel_lights,
            s_off.pixel_lights
        );
    }
}
