//! Texture sampling through the pipeline against hand-computed texels: filters, wrap modes,
//! mip level choice, texture transforms, texture-coordinate sets and perspective-correct
//! coordinates (also through near-plane clipping). Every quad is lit by a global ambient of 1
//! with m_a = 1, so that a pixel's linear colour is its texel (`ambient_from_base`).

mod common;

use common::textured::*;
use glam::{Vec2, Vec3};
use material::texture::{ColorSpace, Filter, Sampler, Textures, UvTransform, Wrap};
use material::{Camera, Mesh, ShadingMode};
use raster_cpu::{Renderer, render_reference};

const MODES: [ShadingMode; 3] = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong];
const UNIT: [Vec2; 2] = [Vec2::ZERO, Vec2::ONE];

/// Both renders (fast, reference) of `frame` with the draws given.
fn renders(mut frame: material::Frame, draws: Vec<material::Draw>) -> [material::Rendered; 2] {
    frame.draws = draws;
    [Renderer::new().render(&frame).unwrap(), render_reference(&frame).unwrap()]
}

/// A 4×4 texture of 16 distinct colours, texel (i, j) = (60·i, 60·j, 255 − 15·(4j + i)).
fn sixteen() -> Vec<[u8; 4]> {
    (0..16).map(|k| [60 * (k % 4) as u8, 60 * (k / 4) as u8, 255 - 15 * k as u8, 255]).collect()
}

#[test]
fn nearest_shows_each_texel_over_its_pixels() {
    let f = ambient_frame(40, 40);
    let texels = sixteen();
    let tex = texture(4, 4, &texels, ColorSpace::Srgb);
    for mode in MODES {
        let mesh = quad(&f, (0.0, 0.0), (32.0, 32.0), 0.5, UNIT);
        let d = textured(mesh, ambient_only(Vec3::ONE), mode, with_base(bound(tex.clone(), nearest(Wrap::Repeat))));
        for img in renders(f.clone(), vec![d]) {
            // 8×8 pixels per texel: pixel (x, y) shows texel (x / 8, y / 8).
            for y in 0..32 {
                for x in 0..32 {
                    let want = srgb(texels[(y / 8 * 4 + x / 8) as usize]);
                    close(at(&img, x, y), want, 1e-6, &format!("{} pixel ({x}, {y})", mode.name()));
                }
            }
            close(at(&img, 35, 35), f.output.background, 0.0, "outside the quad");
        }
    }
}

#[test]
fn linear_blends_the_two_nearest_texels() {
    let f = ambient_frame(40, 8);
    // Black and white: linear 0 and 1, so the blend is its own weight.
    let tex = texture(2, 1, &[[0, 0, 0, 255], [255, 255, 255, 255]], ColorSpace::Srgb);
    let s = Sampler { wrap_u: Wrap::ClampToEdge, wrap_v: Wrap::ClampToEdge, mipmap: None, ..Sampler::default() };
    let mesh = quad(&f, (0.0, 0.0), (32.0, 8.0), 0.5, UNIT);
    let d = textured(mesh, ambient_only(Vec3::ONE), ShadingMode::Phong, with_base(bound(tex, s)));
    for img in renders(f.clone(), vec![d]) {
        for x in 0..32 {
            // u = (x + ½)/32; between the texel centres ¼ and ¾ the weight of white is
            // u·2 − ½, clamped to the edge texels outside them.
            let want = ((x as f32 + 0.5) / 16.0 - 0.5).clamp(0.0, 1.0);
            close(at(&img, x, 3), Vec3::splat(want), 2e-6, &format!("pixel {x}"));
        }
    }
}

#[test]
fn wrap_modes_beyond_the_unit_square() {
    let f = ambient_frame(48, 8);
    let (a, b) = ([255, 0, 0, 255], [0, 0, 255, 255]);
    let tex = texture(2, 1, &[a, b], ColorSpace::Srgb);
    // u from −1 to 2 over 48 pixels: texel coordinate u·2 from −2 to 4, 8 pixels per unit:
    // cells i = −2..3 read these texels (0: red, 1: blue), by hand from each mode's rule.
    let cases = [
        (Wrap::Repeat, [0, 1, 0, 1, 0, 1]),
        (Wrap::ClampToEdge, [0, 0, 0, 1, 1, 1]),
        (Wrap::MirroredRepeat, [1, 0, 0, 1, 1, 0]),
    ];
    for (wrap, cells) in cases {
        let mesh = quad(&f, (0.0, 0.0), (48.0, 8.0), 0.5, [Vec2::new(-1.0, 0.0), Vec2::new(2.0, 1.0)]);
        let d =
            textured(mesh, ambient_only(Vec3::ONE), ShadingMode::Phong, with_base(bound(tex.clone(), nearest(wrap))));
        for img in renders(f.clone(), vec![d]) {
            for x in 0..48 {
                let want = if cells[x as usize / 8] == 0 { srgb(a) } else { srgb(b) };
                close(at(&img, x, 4), want, 0.0, &format!("{wrap:?} pixel {x}"));
            }
        }
    }
}

/// Levels 0..6 of a 64×64 texture, each painted apart.
const LEVELS: [[u8; 4]; 7] = [
    [255, 0, 0, 255],
    [0, 255, 0, 255],
    [0, 0, 255, 255],
    [255, 255, 255, 255],
    [0, 0, 0, 255],
    [255, 255, 0, 255],
    [0, 255, 255, 255],
];

/// The centre pixel of a `side`-pixel quad showing the painted 64×64 texture once (`scale` 1)
/// or `scale` times, with `mipmap` between levels (nearest within them).
fn minified(side: f64, scale: f32, mipmap: Option<Filter>) -> [Vec3; 2] {
    let f = ambient_frame(64, 64);
    let s = Sampler { min: Filter::Nearest, mag: Filter::Nearest, mipmap, ..Sampler::default() };
    let t = UvTransform { scale: Vec2::splat(scale), ..UvTransform::IDENTITY };
    let base = material::texture::TextureRef { transform: t, ..bound(painted_levels(&LEVELS), s) };
    let mesh = quad(&f, (0.0, 0.0), (side, side), 0.5, UNIT);
    let d = textured(mesh, ambient_only(Vec3::ONE), ShadingMode::Phong, with_base(base));
    let c = (side / 2.0) as u32;
    renders(f, vec![d]).map(|img| at(&img, c, c))
}

#[test]
fn the_level_of_detail_picks_the_painted_level() {
    let level = |i: usize| srgb(LEVELS[i]);
    for got in minified(64.0, 1.0, Some(Filter::Nearest)) {
        close(got, level(0), 0.0, "64 px for 64 texels: λ = 0, level 0");
    }
    for got in minified(16.0, 1.0, Some(Filter::Nearest)) {
        close(got, level(2), 0.0, "16 px: λ = 2, level 2");
    }
    // 24 px: λ = log2(64/24) = 1.415; nearest picks d = ⌈λ + ½⌉ − 1 = 1.
    for got in minified(24.0, 1.0, Some(Filter::Nearest)) {
        close(got, level(1), 0.0, "24 px, nearest mipmap");
    }
    for got in minified(24.0, 1.0, None) {
        close(got, level(0), 0.0, "24 px, no mipmaps: level 0");
    }
    // The transform's scale multiplies the derivatives: 4 copies on 64 px is λ = 2.
    for got in minified(64.0, 4.0, Some(Filter::Nearest)) {
        close(got, level(2), 0.0, "scaled ×4 by the transform");
    }
}

#[test]
fn trilinear_blends_the_two_levels_around_lambda() {
    let lambda = (64.0f32 / 24.0).log2();
    let frac = lambda - 1.0;
    let want = srgb(LEVELS[1]) * (1.0 - frac) + srgb(LEVELS[2]) * frac;
    for got in minified(24.0, 1.0, Some(Filter::Linear)) {
        close(got, want, 1e-4, "24 px: levels 1 and 2 blended by λ − 1");
    }
    for got in minified(16.0, 1.0, Some(Filter::Linear)) {
        close(got, srgb(LEVELS[2]), 1e-6, "λ = 2 exactly: level 2 alone");
    }
}

#[test]
fn offset_and_sets_choose_the_coordinates() {
    let f = ambient_frame(32, 8);
    let (red, blue, black) = ([255, 0, 0, 255], [0, 0, 255, 255], [0, 0, 0, 255]);
    let base_tex = texture(2, 1, &[red, black], ColorSpace::Srgb);
    let emissive_tex = texture(2, 1, &[black, blue], ColorSpace::Srgb);
    let mut mesh = quad(&f, (0.0, 0.0), (32.0, 8.0), 0.5, UNIT);
    let uv0 = mesh.uv0.clone().unwrap();
    // Set 1 mirrors u.
    mesh.uv1 = Some(uv0.iter().map(|p| Vec2::new(1.0 - p.x, p.y)).collect());
    let material = material::Material::new(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, Vec3::ONE, 1.0).unwrap();
    let base1 = material::texture::TextureRef { texcoord: 1, ..bound(base_tex.clone(), nearest(Wrap::Repeat)) };
    let textures = Textures {
        base: Some(base1.clone()),
        emissive: Some(bound(emissive_tex, nearest(Wrap::Repeat))),
        ..Textures::NONE
    };
    for mode in MODES {
        let d = textured(mesh.clone(), material, mode, textures.clone());
        for img in renders(f.clone(), vec![d]) {
            // Left half: base at 1 − u (black) plus emissive at u (black); right half: red + blue.
            close(at(&img, 5, 4), Vec3::ZERO, 0.0, "left half");
            close(at(&img, 25, 4), Vec3::new(1.0, 0.0, 1.0), 0.0, "right half");
        }
    }
    // An offset of ½ with repeat swaps the halves.
    let shifted = material::texture::TextureRef {
        transform: UvTransform { offset: Vec2::new(0.5, 0.0), ..UvTransform::IDENTITY },
        ..bound(base_tex, nearest(Wrap::Repeat))
    };
    let d = textured(mesh.clone(), ambient_only(Vec3::ONE), ShadingMode::Phong, with_base(shifted));
    for img in renders(f.clone(), vec![d]) {
        close(at(&img, 5, 4), Vec3::ZERO, 0.0, "offset: left half black");
        close(at(&img, 25, 4), Vec3::X, 0.0, "offset: right half red");
    }
    // A set the mesh lacks reads (0, 0): texel 0 everywhere.
    mesh.uv1 = None;
    let d = textured(mesh, ambient_only(Vec3::ONE), ShadingMode::Phong, with_base(base1));
    for img in renders(f, vec![d]) {
        close(at(&img, 25, 4), Vec3::X, 0.0, "missing set: texel (0, 0)");
    }
}

#[test]
fn coordinates_are_perspective_correct_through_clipping() {
    // A floor from −50 to 50 under a camera standing on it: both triangles cross the near
    // plane. u = x/4, v = z/4 (repeating) on an 8×8 texture of distinct texels.
    let mut f = ambient_frame(160, 120);
    f.camera = Camera { eye: Vec3::new(0.3, 1.0, 0.2), target: Vec3::new(0.0, 0.0, -3.0), ..Camera::default() };
    let texels: Vec<[u8; 4]> = (0..64).map(|k| [(k % 8 * 32) as u8, (k / 8 * 32) as u8, 128, 255]).collect();
    let tex = texture(8, 8, &texels, ColorSpace::Srgb);
    let corners = [(-50.0f32, -50.0f32), (-50.0, 50.0), (50.0, 50.0), (50.0, -50.0)];
    let mesh = Mesh {
        positions: corners.iter().map(|&(x, z)| Vec3::new(x, 0.0, z)).collect(),
        normals: vec![Vec3::Y; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        uv0: Some(corners.iter().map(|&(x, z)| Vec2::new(x / 4.0, z / 4.0)).collect()),
        ..Mesh::default()
    };
    let d = textured(mesh, ambient_only(Vec3::ONE), ShadingMode::Phong, with_base(bound(tex, nearest(Wrap::Repeat))));
    let frame = f.clone();
    for img in renders(f, vec![d]) {
        let (mut checked, mut wrong) = (0, 0);
        for y in 0..120 {
            for x in 0..160 {
                // The floor point seen through the pixel centre, from the camera ray.
                let (sx, sy) = (x as f64 + 0.5, y as f64 + 0.5);
                let (a, b) = (common::world_at(&frame, sx, sy, 0.0), common::world_at(&frame, sx, sy, 0.5));
                let t = a.y / (a.y - b.y);
                let p = a + (b - a) * t;
                if t.is_nan() || t <= 0.0 || p.distance(frame.camera.eye) > 12.0 {
                    continue;
                }
                let (tu, tv) = (p.x / 4.0 * 8.0, p.z / 4.0 * 8.0);
                // Skip pixels within 2 % of a texel edge (f32 rounding may pick either side).
                if (tu - tu.round()).abs() < 0.02 || (tv - tv.round()).abs() < 0.02 {
                    continue;
                }
                let (i, j) = (tu.floor().rem_euclid(8.0) as usize, tv.floor().rem_euclid(8.0) as usize);
                checked += 1;
                if (at(&img, x, y) - srgb(texels[j * 8 + i])).abs().max_element() > 1e-6 {
                    wrong += 1;
                }
            }
        }
        assert!(checked > 5000, "only {checked} pixels checked");
        assert!(wrong * 1000 <= checked, "{wrong} of {checked} pixels show another texel than the analytic uv's");
    }
}
