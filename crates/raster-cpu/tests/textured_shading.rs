//! Textures in the lighting equation, for every shading mode, against hand-computed values:
//! Gouraud and flat keep the texture's detail between vertices, emissive textures and
//! `ambient_from_base`, alpha masks reveal what lies behind, normal maps tilt N exactly as
//! the equation says (and only where they apply).

mod common;

use common::textured::*;
use glam::{Vec2, Vec3, Vec4};
use lighting_math::{Light, TermSet, Viewer};
use material::texture::{ColorSpace, NormalMap, Textures, Wrap};
use material::{Material, ShadingMode};
use raster_cpu::{Renderer, render_reference};

const MODES: [ShadingMode; 3] = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong];
const UNIT: [Vec2; 2] = [Vec2::ZERO, Vec2::ONE];
const WHITE: [u8; 4] = [255, 255, 255, 255];
const BLACK: [u8; 4] = [0, 0, 0, 255];

fn renders(mut frame: material::Frame, draws: Vec<material::Draw>) -> [material::Rendered; 2] {
    frame.draws = draws;
    [Renderer::new().render(&frame).unwrap(), render_reference(&frame).unwrap()]
}

/// An 8×8 black and white checker.
fn checker() -> Vec<[u8; 4]> {
    (0..64).map(|k| if (k % 8 + k / 8) % 2 == 0 { WHITE } else { BLACK }).collect()
}

#[test]
fn gouraud_and_flat_keep_the_texture_between_vertices() {
    // A light and a viewer along the quad's normal: at every vertex N·L = N·H = 1, so the
    // lighting is m_d (scaled by the texel) plus m_s (not scaled).
    let mut f = ambient_frame(64, 64);
    f.lighting.global_ambient = Vec3::ZERO;
    f.lighting.viewer = Viewer::Infinite;
    f.lights = vec![Light::directional(-Vec3::Z, Vec3::ONE, 1.0)];
    let (md, ms) = (Vec3::new(0.6, 0.5, 0.4), Vec3::splat(0.3));
    let material = Material::new(Vec3::ZERO, md, ms, Vec3::ZERO, 10.0).unwrap();
    let texels = checker();
    let tex = texture(8, 8, &texels, ColorSpace::Srgb);
    for mode in MODES {
        let mesh = quad(&f, (0.0, 0.0), (64.0, 64.0), 0.5, UNIT);
        let d = textured(mesh, material, mode, with_base(bound(tex.clone(), nearest(Wrap::Repeat))));
        for img in renders(f.clone(), vec![d]) {
            for y in 0..64 {
                for x in 0..64 {
                    let want = md * srgb(texels[(y / 8 * 8 + x / 8) as usize]) + ms;
                    close(at(&img, x, y), want, 2e-6, &format!("{} pixel ({x}, {y})", mode.name()));
                }
            }
        }
    }
}

#[test]
fn emissive_texture_scales_m_e_in_every_mode() {
    let mut f = ambient_frame(16, 16);
    f.lighting.global_ambient = Vec3::ZERO;
    let me = Vec3::new(1.0, 0.5, 0.25);
    let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, me, 1.0).unwrap();
    let texels = [[255, 128, 0, 255], [0, 255, 255, 255], [255, 255, 255, 255], [60, 0, 200, 255]];
    let tex = texture(2, 2, &texels, ColorSpace::Srgb);
    let textures = Textures { emissive: Some(bound(tex, nearest(Wrap::Repeat))), ..Textures::NONE };
    for mode in MODES {
        let mesh = quad(&f, (0.0, 0.0), (16.0, 16.0), 0.5, UNIT);
        let d = textured(mesh, material, mode, textures.clone());
        for img in renders(f.clone(), vec![d.clone()]) {
            for (k, (x, y)) in [(3, 3), (12, 3), (3, 12), (12, 12)].into_iter().enumerate() {
                close(at(&img, x, y), me * srgb(texels[k]), 1e-6, &format!("{} texel {k}", mode.name()));
            }
        }
        // Without the emissive term in the frame's terms, the texture shows nothing.
        let mut g = f.clone();
        g.lighting.terms = TermSet { emissive: false, ..TermSet::ALL };
        for img in renders(g, vec![d]) {
            close(at(&img, 12, 12), Vec3::ZERO, 0.0, &format!("{} without the emissive term", mode.name()));
        }
    }
}

#[test]
fn ambient_follows_the_base_texture_only_when_asked() {
    let f = ambient_frame(16, 16);
    let ma = Vec3::new(0.5, 0.4, 0.3);
    let c = [255, 128, 30, 255];
    let tex = texture(1, 1, &[c], ColorSpace::Srgb);
    for mode in MODES {
        for from_base in [true, false] {
            let textures =
                Textures { ambient_from_base: from_base, ..with_base(bound(tex.clone(), nearest(Wrap::Repeat))) };
            let mesh = quad(&f, (0.0, 0.0), (16.0, 16.0), 0.5, UNIT);
            let d = textured(mesh, ambient_only(ma), mode, textures.clone());
            let want = if from_base { ma * srgb(c) } else { ma };
            for img in renders(f.clone(), vec![d]) {
                close(at(&img, 8, 8), want, 1e-6, &format!("{} ambient_from_base = {from_base}", mode.name()));
            }
            // The vertex colour scales the base colour, so m_a too where m_a follows it.
            let vc = Vec3::new(0.25, 1.0, 0.5);
            let mut mesh = quad(&f, (0.0, 0.0), (16.0, 16.0), 0.5, UNIT);
            mesh.colors = Some(vec![vc; mesh.positions.len()]);
            let d = textured(mesh, ambient_only(ma), mode, textures);
            let want = if from_base { ma * vc * srgb(c) } else { ma };
            for img in renders(f.clone(), vec![d]) {
                close(
                    at(&img, 8, 8),
                    want,
                    1e-6,
                    &format!("{} vertex colour, ambient_from_base = {from_base}", mode.name()),
                );
            }
        }
    }
}

#[test]
fn alpha_mask_cuts_colour_and_depth() {
    let f = ambient_frame(32, 8);
    // The front quad's texture: transparent left half, opaque right half (alpha 0.8).
    let tex = texture(2, 1, &[[255, 255, 255, 0], [0, 255, 0, 204]], ColorSpace::Srgb);
    let textures = Textures { alpha_cutoff: Some(0.5), ..with_base(bound(tex, nearest(Wrap::Repeat))) };
    let red = Vec3::new(1.0, 0.0, 0.0);
    for mode in MODES {
        let front =
            textured(quad(&f, (0.0, 0.0), (32.0, 8.0), 0.2, UNIT), ambient_only(Vec3::ONE), mode, textures.clone());
        let back = textured(quad(&f, (0.0, 0.0), (32.0, 8.0), 0.6, UNIT), ambient_only(red), mode, Textures::NONE);
        // Either order: a cut pixel writes no depth, so the quad behind is drawn after it too.
        for draws in [vec![front.clone(), back.clone()], vec![back.clone(), front.clone()]] {
            for img in renders(f.clone(), draws) {
                close(at(&img, 5, 4), red, 0.0, &format!("{}: cut half shows the quad behind", mode.name()));
                close(at(&img, 25, 4), Vec3::Y, 0.0, &format!("{}: kept half", mode.name()));
                assert!((depth_at(&img, 5, 4) - 0.6).abs() < 1e-5, "{}: depth of the quad behind", mode.name());
                assert!((depth_at(&img, 25, 4) - 0.2).abs() < 1e-5, "{}: depth of the front quad", mode.name());
            }
        }
        // base_alpha multiplies the texel's: 0.8 · 0.5 is below the cutoff, so nothing is kept.
        let faint = Textures { base_alpha: 0.5, ..textures.clone() };
        let d = textured(quad(&f, (0.0, 0.0), (32.0, 8.0), 0.2, UNIT), ambient_only(Vec3::ONE), mode, faint);
        for img in renders(f.clone(), vec![d, back.clone()]) {
            close(at(&img, 25, 4), red, 0.0, &format!("{}: base_alpha cuts the opaque half too", mode.name()));
        }
        // Without a base texture the draw is kept or cut whole, by base_alpha alone.
        for (alpha, want) in [(0.7, Vec3::ONE), (0.3, red)] {
            let t = Textures { alpha_cutoff: Some(0.5), base_alpha: alpha, ..Textures::NONE };
            let d = textured(quad(&f, (0.0, 0.0), (32.0, 8.0), 0.2, UNIT), ambient_only(Vec3::ONE), mode, t);
            for img in renders(f.clone(), vec![d, back.clone()]) {
                close(at(&img, 5, 4), want, 0.0, &format!("{}: untextured mask, base_alpha {alpha}", mode.name()));
            }
        }
    }
}

/// The quad lit by one directional light arriving from `to_light` (m_d = 1 only), with a
/// normal map of one texel `texel` (or none), tangent handedness `w`, in `mode`.
fn lit(mode: ShadingMode, to_light: Vec3, map: Option<([u8; 4], f32)>, w: f32, tangents: bool) -> [Vec3; 2] {
    let mut f = ambient_frame(16, 16);
    f.lighting.global_ambient = Vec3::ZERO;
    f.lights = vec![Light::directional(-to_light, Vec3::ONE, 1.0)];
    let mut mesh = quad(&f, (0.0, 0.0), (16.0, 16.0), 0.5, UNIT);
    mesh.tangents = tangents.then(|| vec![Vec4::new(1.0, 0.0, 0.0, w); 4]);
    let normal = map.map(|(t, scale)| NormalMap {
        texture: bound(texture(1, 1, &[t], ColorSpace::Linear), nearest(Wrap::Repeat)),
        scale,
    });
    let material = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0).unwrap();
    let d = textured(mesh, material, mode, Textures { normal, ..Textures::NONE });
    renders(f, vec![d]).map(|img| at(&img, 8, 8))
}

/// 2·texel − 1 of an 8-bit linear texel.
fn decode(t: [u8; 4]) -> Vec3 {
    Vec3::new(t[0] as f32, t[1] as f32, t[2] as f32) / 255.0 * 2.0 - Vec3::ONE
}

#[test]
fn a_normal_map_tilts_n_as_the_equation_says() {
    let l = Vec3::new(1.0, 0.0, 1.0).normalize();
    let plain = lit(ShadingMode::Phong, l, None, 1.0, true);
    for got in plain {
        close(got, Vec3::splat(l.z), 1e-6, "no map: N·L with N = +Z");
    }
    // A flat map (0, 0, 1) in 8 bits is (128, 128, 255): x and y are 1/255, nearly nothing.
    for (got, want) in lit(ShadingMode::Phong, l, Some(([128, 128, 255, 255], 1.0)), 1.0, true).iter().zip(plain) {
        close(*got, want, 0.006, "flat map");
    }
    // Scale 0 keeps z only: exactly the normal.
    for (got, want) in lit(ShadingMode::Phong, l, Some(([200, 40, 255, 255], 0.0)), 1.0, true).iter().zip(plain) {
        close(*got, want, 1e-6, "scale 0");
    }
    // Tilted 45° towards +u: T = +X, B = N × T = +Y, N = +Z, so N' = normalize(x, y, z).
    let tilt = [218, 128, 218, 255];
    let want = decode(tilt).normalize().dot(l);
    for got in lit(ShadingMode::Phong, l, Some((tilt, 1.0)), 1.0, true) {
        close(got, Vec3::splat(want), 1e-5, "tilted towards the light");
    }
    assert!(want > 0.99 && l.z < 0.71, "the tilt must change the result: {want} against {}", l.z);
    // The scale multiplies x and y.
    let m = decode(tilt);
    let want = Vec3::new(m.x * 0.5, m.y * 0.5, m.z).normalize().dot(l);
    for got in lit(ShadingMode::Phong, l, Some((tilt, 0.5)), 1.0, true) {
        close(got, Vec3::splat(want), 1e-5, "scale ½");
    }
    // Tilted towards +v: B's handedness w decides whether it leans to +Y or −Y.
    let (up, tilt_v) = (Vec3::new(0.0, 1.0, 1.0).normalize(), [128, 218, 218, 255]);
    let m = decode(tilt_v);
    for (w, b) in [(1.0, 1.0), (-1.0, -1.0)] {
        let want = Vec3::new(m.x, b * m.y, m.z).normalize().dot(up);
        for got in lit(ShadingMode::Phong, up, Some((tilt_v, 1.0)), w, true) {
            close(got, Vec3::splat(want), 1e-5, &format!("handedness {w}"));
        }
    }
}

#[test]
fn a_normal_map_needs_tangents_and_per_pixel_shading() {
    let l = Vec3::new(1.0, 0.0, 1.0).normalize();
    let tilt = Some(([218, 128, 218, 255], 1.0));
    for (got, want) in
        lit(ShadingMode::Phong, l, tilt, 1.0, false).iter().zip(lit(ShadingMode::Phong, l, None, 1.0, false))
    {
        close(*got, want, 0.0, "no tangents: the map is ignored");
    }
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud] {
        for (got, want) in lit(mode, l, tilt, 1.0, true).iter().zip(lit(mode, l, None, 1.0, true)) {
            close(*got, want, 0.0, &format!("{}: the map is ignored", mode.name()));
        }
    }
}
