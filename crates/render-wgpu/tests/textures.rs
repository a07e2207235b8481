//! Textured draws on the GPU against hand-computed texels: filters, wrap modes, mip level
//! choice, texture-coordinate sets and transforms, alpha masks, normal maps, emissive textures,
//! and the Gouraud and flat split of the lighting (texture detail kept between vertices).
//!
//! Every scene is a quad exactly filling the image (common::textured), so pixel (x, y) reads
//! the coordinates of its centre, with constant derivatives; the expected texels come from
//! `material::texture::Sampler::sample` (the Vulkan rules) or straight from the texel array.

mod common;

use common::textured::*;
use glam::{Mat4, Vec2, Vec3, Vec4};
use lighting_math::{Light, Specular, TermSet, Viewer};
use material::texture::{ColorSpace, Filter, NormalMap, Sampler, Texture, TextureRef, Textures, UvTransform, Wrap};
use material::{Draw, Frame, Material, Rendered, ShadingMode};
use render_wgpu::{GpuError, Renderer};
use std::sync::Arc;

/// Linear colour tolerance of a single texel read: the GPU decodes sRGB and converts 8-bit
/// texels with its own arithmetic (within a fraction of an 8-bit step).
const TEXEL_TOLERANCE: f32 = 2e-3;
/// Linear colour tolerance of a filtered read (the GPU's filter weights have 8 fractional bits
/// at least).
const FILTER_TOLERANCE: f32 = 4e-3;

const MODES: [ShadingMode; 3] = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong];

fn render(gpu: &mut Renderer, frame: &Frame) -> Rendered {
    gpu.render(frame).unwrap_or_else(|e| panic!("render: {e}"))
}

/// One screen-filling quad of `w × h` pixels with coordinates `uv_min..uv_max`, textured with
/// `textures`, its m_a shown by an ambient light (so each pixel is m_a · base texel).
fn quad_frame(w: u32, h: u32, uv: (Vec2, Vec2), mode: ShadingMode, textures: Textures) -> Frame {
    let mesh = Arc::new(screen_quad(w, h, uv.0, uv.1));
    let draw = textured_draw(&mesh, Mat4::IDENTITY, ambient_only(Vec3::ONE), mode, textures);
    let mut f = screen_frame(w, h, vec![draw]);
    f.lights = vec![ambient_light()];
    f
}

/// Checks every pixel of a rendered quad against `expected(x, y)` within `tolerance`.
fn check_pixels(what: &str, r: &Rendered, tolerance: f32, expected: impl Fn(u32, u32) -> Vec3) {
    let mut worst = (0.0f32, 0, 0);
    for y in 0..r.height {
        for x in 0..r.width {
            let d = diff(r.linear[(y * r.width + x) as usize], expected(x, y));
            // NaN counts as the worst.
            if d.is_nan() || d > worst.0 {
                worst = (d, x, y);
            }
        }
    }
    let (d, x, y) = worst;
    let got = r.linear[(y * r.width + x) as usize];
    assert!(d <= tolerance, "{what}: pixel ({x}, {y}) is {got:?}, expected {} (off by {d})", expected(x, y));
}

/// The CPU model of the quad's pixel (x, y): the sampler at the pixel centre's coordinates.
fn model(t: &TextureRef, w: u32, h: u32, uv: (Vec2, Vec2)) -> impl Fn(u32, u32) -> Vec3 + '_ {
    let lod = quad_lod(w, h, uv.0, uv.1, t.size());
    move |x, y| {
        let p = t.transform.apply(pixel_uv(w, h, uv.0, uv.1, x, y));
        t.sampler.sample(&t.texture, p, lod).truncate()
    }
}

fn nearest() -> Sampler {
    Sampler { mag: Filter::Nearest, min: Filter::Nearest, mipmap: None, ..Sampler::default() }
}

#[test]
fn nearest_magnification_shows_each_texel() {
    let Some(mut gpu) = common::gpu("nearest") else { return };
    let tex = gradient(4, 4);
    let t = TextureRef { sampler: nearest(), ..TextureRef::new(tex.clone()) };
    let uv = (Vec2::ZERO, Vec2::ONE);
    for mode in MODES {
        let r = render(&mut gpu, &quad_frame(16, 16, uv, mode, base_only(t.clone())));
        // Four pixels per texel: pixel (x, y) shows texel (x/4, y/4), decoded from sRGB.
        check_pixels(&format!("{mode:?}"), &r, TEXEL_TOLERANCE, |x, y| tex.texel(0, x / 4, y / 4).truncate());
    }
}

#[test]
fn linear_magnification_blends_neighbours() {
    let Some(mut gpu) = common::gpu("linear") else { return };
    let tex = gradient(4, 4);
    let sampler = Sampler { wrap_u: Wrap::ClampToEdge, wrap_v: Wrap::ClampToEdge, ..Sampler::default() };
    let t = TextureRef { sampler, ..TextureRef::new(tex.clone()) };
    let uv = (Vec2::ZERO, Vec2::ONE);
    let r = render(&mut gpu, &quad_frame(16, 16, uv, ShadingMode::Phong, base_only(t.clone())));
    check_pixels("linear", &r, FILTER_TOLERANCE, model(&t, 16, 16, uv));
    // By hand: pixel (6, 1) is at texel coordinates (6.5/4 − ½, 1.5/4 − ½) = (1.125, −0.125):
    // 7/8 of column 1 and 1/8 of column 2, on row 0 (clamped above).
    let by_hand = tex.texel(0, 1, 0) * 0.875 + tex.texel(0, 2, 0) * 0.125;
    assert!(diff(r.linear[16 + 6], by_hand.truncate()) <= FILTER_TOLERANCE, "{:?} vs {by_hand}", r.linear[16 + 6]);
}

#[test]
fn wrap_modes_repeat_clamp_and_mirror() {
    let Some(mut gpu) = common::gpu("wrap") else { return };
    let tex = gradient(4, 4);
    // Coordinates from −1 to 2: three copies of the texture along each axis, 4 pixels a texel.
    let uv = (Vec2::splat(-1.0), Vec2::splat(2.0));
    for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
        let sampler = Sampler { wrap_u: wrap, wrap_v: Wrap::Repeat, ..nearest() };
        let t = TextureRef { sampler, ..TextureRef::new(tex.clone()) };
        let r = render(&mut gpu, &quad_frame(48, 48, uv, ShadingMode::Phong, base_only(t)));
        // Pixel x reads texel column i = x/4 − 4 before wrapping (u · 4 = −4 + (x + ½)/4).
        check_pixels(&format!("{wrap:?}"), &r, TEXEL_TOLERANCE, |x, y| {
            let i = (x / 4) as i64 - 4;
            let j = (y / 4) as i64 - 4;
            tex.texel(0, wrap.apply(i, 4), Wrap::Repeat.apply(j, 4)).truncate()
        });
        // And the three modes differ where they should: column −1 reads 3, 0 and 0.
        let left = Vec3::from_array(r.linear[(20 * 48 + 13) as usize]);
        let column = match wrap {
            Wrap::Repeat => 3,
            Wrap::ClampToEdge | Wrap::MirroredRepeat => 0,
        };
        assert!(diff(left.to_array(), tex.texel(0, column, 1).truncate()) <= TEXEL_TOLERANCE, "{wrap:?}: {left}");
    }
}

#[test]
fn linear_filtering_wraps_across_the_edge() {
    let Some(mut gpu) = common::gpu("linear wrap") else { return };
    let tex = gradient(4, 4);
    let uv = (Vec2::splat(-0.5), Vec2::splat(1.5));
    for wrap in [Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat] {
        let sampler = Sampler { wrap_u: wrap, wrap_v: wrap, ..Sampler::default() };
        let t = TextureRef { sampler, ..TextureRef::new(tex.clone()) };
        let r = render(&mut gpu, &quad_frame(32, 32, uv, ShadingMode::Gouraud, base_only(t.clone())));
        check_pixels(&format!("{wrap:?}"), &r, FILTER_TOLERANCE, model(&t, 32, 32, uv));
    }
}

/// A 64×64 linear texture whose level 0 is a checkerboard of red and black texels and whose
/// levels 1 to 6 are painted one colour each, so that the colour tells the level read.
fn painted_levels() -> Arc<Texture> {
    let colours: [[u8; 3]; 7] =
        [[255, 0, 0], [0, 255, 0], [0, 0, 255], [255, 255, 0], [0, 255, 255], [255, 0, 255], [255, 255, 255]];
    let levels = (0..7)
        .map(|k| {
            let side = 64 >> k;
            let mut rgba8 = Vec::with_capacity(4 * side * side);
            for y in 0..side {
                for x in 0..side {
                    let c = if k == 0 && (x + y) % 2 == 1 { [0; 3] } else { colours[k] };
                    rgba8.extend([c[0], c[1], c[2], 255]);
                }
            }
            material::texture::Level { width: side as u32, height: side as u32, rgba8 }
        })
        .collect();
    Arc::new(Texture::from_levels(levels, ColorSpace::Linear).expect("levels"))
}

/// The colour of painted level `k` (levels 1 to 6).
fn level_colour(tex: &Texture, k: usize) -> Vec3 {
    tex.texel(k, 0, 0).truncate()
}

#[test]
fn minification_reads_the_mip_level_of_the_pixel_footprint() {
    let Some(mut gpu) = common::gpu("mip levels") else { return };
    let tex = painted_levels();
    let uv = (Vec2::ZERO, Vec2::ONE);
    for mipmap in [Filter::Nearest, Filter::Linear] {
        let t = TextureRef {
            sampler: Sampler { mipmap: Some(mipmap), ..Sampler::default() },
            ..TextureRef::new(tex.clone())
        };
        // 64 texels over 64 >> k pixels: λ = k exactly, level k whatever the mip filter.
        for k in 1..=3usize {
            let side = 64 >> k;
            let r = render(&mut gpu, &quad_frame(side, side, uv, ShadingMode::Phong, base_only(t.clone())));
            check_pixels(&format!("{mipmap:?} λ = {k}"), &r, TEXEL_TOLERANCE, |_, _| level_colour(&tex, k));
        }
    }
    // λ = log2(64/24) ≈ 1.415: the nearest level is 1 (d = ⌈λ + ½⌉ − 1), trilinear blends levels
    // 1 and 2 by 0.415; λ = log2(64/21) ≈ 1.608 rounds to level 2.
    let lambda = |side: u32| (64.0f32 / side as f32).log2();
    let nearest_mip = TextureRef {
        sampler: Sampler { mipmap: Some(Filter::Nearest), ..Sampler::default() },
        ..TextureRef::new(tex.clone())
    };
    for (side, level) in [(24, 1), (21, 2)] {
        let r = render(&mut gpu, &quad_frame(side, side, uv, ShadingMode::Phong, base_only(nearest_mip.clone())));
        check_pixels(&format!("nearest mip, λ = {}", lambda(side)), &r, TEXEL_TOLERANCE, |_, _| {
            level_colour(&tex, level)
        });
    }
    // Trilinear at λ ≈ 1.415: levels 1 and 2 only (green and blue), blended by λ's fraction. Vulkan
    // lets a device approximate λ (llvmpipe reads 0.388 for 0.415), so the weight is checked
    // to 0.05; the level choice exactly.
    let trilinear = TextureRef::new(tex.clone());
    let r = render(&mut gpu, &quad_frame(24, 24, uv, ShadingMode::Phong, base_only(trilinear.clone())));
    let f = lambda(24) - 1.0;
    for (i, p) in r.linear.iter().enumerate() {
        let weight = p[2] / (p[1] + p[2]);
        assert!(p[0] <= TEXEL_TOLERANCE && (p[1] + p[2] - 1.0).abs() <= FILTER_TOLERANCE, "pixel {i}: {p:?}");
        assert!((weight - f).abs() < 0.05, "pixel {i}: {p:?}, level 2 weighs {weight}, λ − 1 = {f}");
    }
}

#[test]
fn without_mipmaps_minification_reads_level_0_with_the_min_filter() {
    let Some(mut gpu) = common::gpu("no mipmaps") else { return };
    let tex = painted_levels();
    let uv = (Vec2::ZERO, Vec2::ONE);
    // λ = 2: minified. Pixel x reads u · 64 = 4x + 2, the centre of an even texel column.
    let min_nearest = Sampler { mag: Filter::Linear, min: Filter::Nearest, mipmap: None, ..Sampler::default() };
    let t = TextureRef { sampler: min_nearest, ..TextureRef::new(tex.clone()) };
    let r = render(&mut gpu, &quad_frame(16, 16, uv, ShadingMode::Phong, base_only(t.clone())));
    // Texel (4x + 2, 4y + 2): x + y even, red (the mag filter would blend it with black).
    check_pixels("min nearest", &r, TEXEL_TOLERANCE, |x, y| tex.texel(0, 4 * x + 2, 4 * y + 2).truncate());
    check_pixels("min nearest is red", &r, TEXEL_TOLERANCE, |_, _| Vec3::X);
    let min_linear = Sampler { mag: Filter::Nearest, min: Filter::Linear, mipmap: None, ..Sampler::default() };
    let t = TextureRef { sampler: min_linear, ..TextureRef::new(tex.clone()) };
    let r = render(&mut gpu, &quad_frame(16, 16, uv, ShadingMode::Phong, base_only(t.clone())));
    // Bilinear at a texel corner of level 0: two red and two black texels.
    check_pixels("min linear", &r, FILTER_TOLERANCE, |_, _| Vec3::new(0.5, 0.0, 0.0));
    check_pixels("min linear (model)", &r, FILTER_TOLERANCE, model(&t, 16, 16, uv));
}

#[test]
fn texture_coordinate_sets_and_transforms() {
    let Some(mut gpu) = common::gpu("sets") else { return };
    let tex = gradient(4, 4);
    let uv = (Vec2::ZERO, Vec2::ONE);
    let (w, h) = (16, 16);
    // Set 1 of the quad is 1 − uv: the texture upside down and mirrored.
    let set1 = TextureRef { sampler: nearest(), texcoord: 1, ..TextureRef::new(tex.clone()) };
    let r = render(&mut gpu, &quad_frame(w, h, uv, ShadingMode::Gouraud, base_only(set1)));
    check_pixels("set 1", &r, TEXEL_TOLERANCE, |x, y| tex.texel(0, 3 - x / 4, 3 - y / 4).truncate());
    // KHR_texture_transform: scale, rotate, offset (u' = T·R·S·uv), repeating.
    let transform =
        UvTransform { offset: Vec2::new(0.25, 0.5), rotation: std::f32::consts::FRAC_PI_2, scale: Vec2::new(2.0, 1.0) };
    let moved = TextureRef { sampler: nearest(), transform, ..TextureRef::new(tex.clone()) };
    let r = render(&mut gpu, &quad_frame(w, h, uv, ShadingMode::Phong, base_only(moved.clone())));
    check_pixels("transform (model)", &r, TEXEL_TOLERANCE, model(&moved, w, h, uv));
    // By hand at pixel (1, 2), uv = (0.09375, 0.15625): u' = sin·1·v + 0.25 = 0.40625,
    // v' = −sin·2·u + 0.5 = 0.3125: texel (1, 1).
    assert!(diff(r.linear[2 * 16 + 1], tex.texel(0, 1, 1).truncate()) <= TEXEL_TOLERANCE, "{:?}", r.linear[33]);
    // A mesh without texture coordinates reads (0, 0) everywhere: texel (0, 0).
    let mut bare = screen_quad(w, h, uv.0, uv.1);
    (bare.uv0, bare.uv1) = (None, None);
    let t = TextureRef { sampler: nearest(), ..TextureRef::new(tex.clone()) };
    let draw =
        textured_draw(&Arc::new(bare), Mat4::IDENTITY, ambient_only(Vec3::ONE), ShadingMode::Phong, base_only(t));
    let mut f = screen_frame(w, h, vec![draw]);
    f.lights = vec![ambient_light()];
    check_pixels("no coordinates", &render(&mut gpu, &f), TEXEL_TOLERANCE, |_, _| tex.texel(0, 0, 0).truncate());
}

/// A front quad at z = 0 whose base texture's columns have alpha 0, 255, 200 and 255, red, over
/// a green quad at z = −0.5 drawn after it.
fn masked_scene(front: ShadingMode, back: ShadingMode, base_alpha: f32, with_texture: bool) -> Frame {
    let (w, h) = (16, 16);
    let alpha = [0u8, 255, 200, 255];
    let tex = painted(4, 1, ColorSpace::Srgb, |x, _| [255, 255, 255, alpha[x as usize]]);
    let base = TextureRef { sampler: nearest(), ..TextureRef::new(tex) };
    let textures =
        Textures { base: with_texture.then_some(base), alpha_cutoff: Some(0.5), base_alpha, ..Textures::NONE };
    let quad = Arc::new(screen_quad(w, h, Vec2::ZERO, Vec2::ONE));
    let front = textured_draw(&quad, Mat4::IDENTITY, ambient_only(Vec3::X), front, textures);
    let behind = Mat4::from_translation(Vec3::new(0.0, 0.0, -0.5)) * Mat4::from_scale(Vec3::splat(1.5));
    let back = textured_draw(&quad, behind, ambient_only(Vec3::Y), back, Textures::NONE);
    let mut f = screen_frame(w, h, vec![front, back]);
    f.lights = vec![ambient_light()];
    f
}

#[test]
fn alpha_mask_cuts_colour_and_depth() {
    let Some(mut gpu) = common::gpu("mask") else { return };
    let pairs = [
        (ShadingMode::Flat, ShadingMode::Flat),
        (ShadingMode::Gouraud, ShadingMode::Gouraud),
        (ShadingMode::Phong, ShadingMode::Phong),
        (ShadingMode::Phong, ShadingMode::Gouraud),
        (ShadingMode::Gouraud, ShadingMode::Phong),
    ];
    for (front, back) in pairs {
        let r = render(&mut gpu, &masked_scene(front, back, 0.6, true));
        // 0.6 · alpha < 0.5 for alpha 0 and 200/255: columns 0 and 2 are cut, and show the quad
        // behind, at its depth.
        let cut = |x: u32| (x / 4).is_multiple_of(2);
        check_pixels(
            &format!("{front:?} over {back:?}"),
            &r,
            TEXEL_TOLERANCE,
            |x, _| if cut(x) { Vec3::Y } else { Vec3::X },
        );
        let (near, far) = (r.depth[16 * 8 + 5], r.depth[16 * 8 + 9]);
        assert!(near < far && far < 1.0, "{front:?}: depth {near} (kept) vs {far} (cut)");
        for y in 0..16 {
            for x in 0..16 {
                let d = r.depth[(y * 16 + x) as usize];
                assert_eq!(d, if cut(x) { far } else { near }, "{front:?}: depth at ({x}, {y})");
            }
        }
    }
    // Without a base texture the factor alone decides: all cut, or all kept.
    for mode in MODES {
        let r = render(&mut gpu, &masked_scene(mode, mode, 0.3, false));
        check_pixels(&format!("{mode:?}: 0.3 < 0.5, cut"), &r, TEXEL_TOLERANCE, |_, _| Vec3::Y);
        let r = render(&mut gpu, &masked_scene(mode, mode, 0.7, false));
        check_pixels(&format!("{mode:?}: 0.7 ≥ 0.5, kept"), &r, TEXEL_TOLERANCE, |_, _| Vec3::X);
    }
}

/// The diffuse colour of a quad facing +Z (tangent `tangent`, rotated by `transform`), lit
/// head-on by a white directional light from `to_light`, with a constant normal map `texel`.
fn normal_mapped(
    gpu: &mut Renderer,
    mode: ShadingMode,
    texel: [u8; 3],
    scale: f32,
    (transform, tangent): (Mat4, Option<Vec4>),
    to_light: Vec3,
) -> Vec3 {
    let map = Arc::new(Texture::solid([texel[0], texel[1], texel[2], 255], ColorSpace::Linear));
    let mut quad = screen_quad(8, 8, Vec2::ZERO, Vec2::ONE);
    quad.tangents = tangent.map(|t| vec![t; 4]);
    let textures = Textures { normal: Some(NormalMap { texture: TextureRef::new(map), scale }), ..Textures::NONE };
    let white = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, Vec3::ZERO, 1.0).expect("material");
    let draw = textured_draw(&Arc::new(quad), transform, white, mode, textures);
    let mut f = screen_frame(8, 8, vec![draw]);
    f.lights = vec![Light::directional(-to_light, Vec3::ONE, 1.0)];
    Vec3::from_array(render(gpu, &f).linear[4 * 8 + 4])
}

/// N·L of the mapped normal normalize(T·x·s + B·y·s + N·z), by hand.
fn mapped_lambert(t: Vec3, b: Vec3, n: Vec3, texel: [u8; 3], scale: f32, l: Vec3) -> f32 {
    let m = Vec3::from_array(texel.map(|c| c as f32 / 255.0)) * 2.0 - Vec3::ONE;
    (t * m.x * scale + b * m.y * scale + n * m.z).normalize().dot(l).max(0.0)
}

#[test]
fn normal_maps_change_n_per_pixel() {
    let Some(mut gpu) = common::gpu("normal map") else { return };
    let l = Vec3::new(0.36, 0.48, 0.8);
    let texel = [200, 220, 190];
    let flat = Vec3::splat(l.z);
    let (x, y, z) = (Vec3::X, Vec3::Y, Vec3::Z);
    let plain = (Mat4::IDENTITY, Some(Vec4::new(1.0, 0.0, 0.0, 1.0)));
    // T = +X, N = +Z, B = w · (N × T) = +Y for w = 1, −Y for w = −1.
    for (w, b) in [(1.0, y), (-1.0, -y)] {
        for scale in [1.0, 0.5] {
            let got = normal_mapped(
                &mut gpu,
                ShadingMode::Phong,
                texel,
                scale,
                (Mat4::IDENTITY, Some(Vec4::new(1.0, 0.0, 0.0, w))),
                l,
            );
            let want = mapped_lambert(x, b, z, texel, scale, l);
            assert!(
                diff(got.to_array(), Vec3::splat(want)) <= TEXEL_TOLERANCE,
                "w {w}, scale {scale}: {got} vs {want}"
            );
            assert!((want - l.z).abs() > 0.05, "the map must visibly change N·L");
        }
    }
    // The tangent turns with the draw: rotated 90° about Z, T = +Y and B = N × T = −X.
    let turned = (Mat4::from_rotation_z(std::f32::consts::FRAC_PI_2), Some(Vec4::new(1.0, 0.0, 0.0, 1.0)));
    let got = normal_mapped(&mut gpu, ShadingMode::Phong, texel, 1.0, turned, l);
    let want = mapped_lambert(y, -x, z, texel, 1.0, l);
    assert!(diff(got.to_array(), Vec3::splat(want)) <= TEXEL_TOLERANCE, "rotated: {got} vs {want}");
    // Scale 0 keeps N; no tangents, or per-vertex shading, ignore the map.
    let got = normal_mapped(&mut gpu, ShadingMode::Phong, texel, 0.0, plain, l);
    assert!(diff(got.to_array(), Vec3::splat(mapped_lambert(x, y, z, texel, 0.0, l))) <= TEXEL_TOLERANCE, "{got}");
    let got = normal_mapped(&mut gpu, ShadingMode::Phong, texel, 1.0, (Mat4::IDENTITY, None), l);
    assert!(diff(got.to_array(), flat) <= TEXEL_TOLERANCE, "no tangents: {got}");
    for mode in [ShadingMode::Gouraud, ShadingMode::Flat] {
        let got = normal_mapped(&mut gpu, mode, texel, 1.0, plain, l);
        assert!(diff(got.to_array(), flat) <= TEXEL_TOLERANCE, "{mode:?}: {got}");
    }
}

/// An 8×8 checkerboard of sRGB 255 and 60 texels on a two-triangle quad, lit head-on (N·L =
/// N·H = 1 with an infinite viewer), with vertex colours `tint`.
fn split_frame(mode: ShadingMode, ambient_from_base: bool, tint: Vec3) -> (Frame, Arc<Texture>) {
    let tex = painted(8, 8, ColorSpace::Srgb, |x, y| if (x + y) % 2 == 0 { [255; 4] } else { [60, 60, 60, 255] });
    let base = TextureRef { sampler: nearest(), ..TextureRef::new(tex.clone()) };
    let textures = Textures { ambient_from_base, ..base_only(base) };
    let mut quad = screen_quad(32, 32, Vec2::ZERO, Vec2::ONE);
    quad.colors = Some(vec![tint; 4]);
    let m = Material::new(Vec3::splat(0.4), Vec3::splat(0.5), Vec3::splat(0.2), Vec3::ZERO, 10.0).expect("material");
    let draw = textured_draw(&Arc::new(quad), Mat4::IDENTITY, m, mode, textures);
    let mut f = screen_frame(32, 32, vec![draw]);
    f.lights = vec![Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0), Light::ambient(Vec3::ONE, 0.5)];
    f.lighting.viewer = Viewer::Infinite;
    f.lighting.specular = Specular::Blinn;
    (f, tex)
}

#[test]
fn the_texture_scales_diffuse_and_ambient_per_pixel_in_every_mode() {
    let Some(mut gpu) = common::gpu("split") else { return };
    let tint = Vec3::new(1.0, 0.5, 0.25);
    for mode in MODES {
        for ambient_from_base in [true, false] {
            let (f, tex) = split_frame(mode, ambient_from_base, tint);
            let r = render(&mut gpu, &f);
            // Ambient 0.5 · 0.4, diffuse 0.5 · tint, specular 0.2; per pixel the texel scales the
            // diffuse (and the ambient when m_a follows the base colour, which the vertex colour
            // scales too), never the specular.
            let (ambient, diffuse, specular) = (Vec3::splat(0.2), tint * 0.5, Vec3::splat(0.2));
            check_pixels(&format!("{mode:?}, ambient from base {ambient_from_base}"), &r, TEXEL_TOLERANCE, |x, y| {
                let texel = tex.texel(0, x / 4, y / 4).truncate();
                match ambient_from_base {
                    true => (ambient * tint + diffuse) * texel + specular,
                    false => diffuse * texel + ambient + specular,
                }
            });
        }
    }
    // Only the terms asked for: the diffuse term alone, scaled.
    let (mut f, tex) = split_frame(ShadingMode::Gouraud, true, Vec3::ONE);
    f.lighting.terms = TermSet::DIFFUSE;
    let r = render(&mut gpu, &f);
    check_pixels("diffuse only", &r, TEXEL_TOLERANCE, |x, y| tex.texel(0, x / 4, y / 4).truncate() * 0.5);
}

#[test]
fn gouraud_keeps_texture_detail_between_vertices() {
    let Some(mut gpu) = common::gpu("detail") else { return };
    // A point light close to the quad: the per-vertex lighting varies, and each pixel is the
    // interpolated lighting times its own texel, so the checkerboard stays sharp inside the two
    // triangles: neighbours across a cell border differ by the texel ratio.
    let (mut f, tex) = split_frame(ShadingMode::Gouraud, true, Vec3::ONE);
    f.lights = vec![Light::point(Vec3::new(0.3, 0.2, 1.5), Vec3::ONE, 1.0)];
    f.draws[0].material = Material::new(Vec3::ZERO, Vec3::splat(0.8), Vec3::ZERO, Vec3::ZERO, 1.0).expect("material");
    let r = render(&mut gpu, &f);
    let ratio = tex.texel(0, 1, 0).x / tex.texel(0, 0, 0).x;
    let lum = |x: u32, y: u32| r.linear[(y * 32 + x) as usize][0];
    for (y, x) in [(1, 3), (10, 11), (20, 19), (30, 27)] {
        // Pixels x and x + 1 straddle a cell border; the lighting barely changes over a pixel.
        let (a, b) = (lum(x, y), lum(x + 1, y));
        let (bright, dark) = if a > b { (a, b) } else { (b, a) };
        assert!(dark > 0.0 && (dark / bright - ratio).abs() < 0.02, "({x}, {y}): {a} and {b}, texel ratio {ratio}");
    }
}

#[test]
fn emissive_textures_scale_m_e() {
    let Some(mut gpu) = common::gpu("emissive") else { return };
    let tex = gradient(4, 4);
    let m_e = Vec3::new(1.0, 0.5, 0.25);
    let glow = Material::new(Vec3::ZERO, Vec3::ONE, Vec3::ZERO, m_e, 1.0).expect("material");
    let emissive = TextureRef { sampler: nearest(), ..TextureRef::new(tex.clone()) };
    // A base texture too: it scales m_d, never m_e.
    let base = TextureRef::new(Arc::new(Texture::solid([0, 0, 0, 255], ColorSpace::Srgb)));
    let textures = Textures { emissive: Some(emissive), base: Some(base), ..Textures::NONE };
    let quad = Arc::new(screen_quad(16, 16, Vec2::ZERO, Vec2::ONE));
    for mode in MODES {
        let draw = textured_draw(&quad, Mat4::IDENTITY, glow, mode, textures.clone());
        let mut f = screen_frame(16, 16, vec![draw]);
        f.lights = vec![Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)];
        let r = render(&mut gpu, &f);
        check_pixels(&format!("{mode:?}"), &r, TEXEL_TOLERANCE, |x, y| m_e * tex.texel(0, x / 4, y / 4).truncate());
        f.lighting.terms = TermSet { emissive: false, ..TermSet::ALL };
        check_pixels(&format!("{mode:?} without the emissive term"), &render(&mut gpu, &f), TEXEL_TOLERANCE, |_, _| {
            Vec3::ZERO
        });
    }
}

#[test]
fn textures_are_uploaded_once_and_dropped_with_their_last_draw() {
    let Some(mut gpu) = common::gpu("texture cache") else { return };
    let quad = Arc::new(screen_quad(8, 8, Vec2::ZERO, Vec2::ONE));
    // Untextured frames build no textured pipeline and upload no texture.
    let plain =
        screen_frame(8, 8, vec![Draw::new(quad.clone(), Mat4::IDENTITY, ambient_only(Vec3::ONE), ShadingMode::Phong)]);
    render(&mut gpu, &plain);
    assert_eq!((gpu.pipelines_built(), gpu.textures_cached(), gpu.samplers_cached()), (2, 0, 0));
    let tex = gradient(4, 4);
    let draw = |sampler| {
        let t = TextureRef { sampler, ..TextureRef::new(tex.clone()) };
        textured_draw(&quad, Mat4::IDENTITY, ambient_only(Vec3::ONE), ShadingMode::Phong, base_only(t))
    };
    let textured = screen_frame(8, 8, vec![draw(nearest()), draw(Sampler::default()), draw(nearest())]);
    for _ in 0..3 {
        render(&mut gpu, &textured);
        // One texture, two samplers, and the textured Phong pipeline with its depth pre-pass.
        assert_eq!((gpu.textures_cached(), gpu.samplers_cached(), gpu.pipelines_built()), (1, 2, 4));
    }
    drop(textured);
    assert_eq!(Arc::strong_count(&tex), 1);
    drop(tex);
    render(&mut gpu, &plain);
    assert_eq!(gpu.textures_cached(), 0, "the texture is gone, so is its copy");
}

#[test]
fn textures_beyond_the_device_limits_are_errors() {
    // 2,048 texels a side (WebGL 2's downlevel limit; the renderer needs 1,536 for its light
    // texels).
    let limits = render_wgpu::wgpu::Limits { max_texture_dimension_2d: 2048, ..render_wgpu::wgpu::Limits::default() };
    let mut gpu = match Renderer::with_limits(limits) {
        Ok(g) => g,
        Err(e) if std::env::var("KAPPA_REQUIRE_GPU").as_deref() == Ok("1") => panic!("no GPU: {e}"),
        Err(e) => return common::say(&format!("texture limits: SKIPPED, no GPU adapter: {e}")),
    };
    let wide = painted(4096, 2, ColorSpace::Srgb, |_, _| [9; 4]);
    let f = quad_frame(16, 16, (Vec2::ZERO, Vec2::ONE), ShadingMode::Phong, base_only(TextureRef::new(wide)));
    match gpu.render(&f) {
        Err(GpuError::LimitExceeded { what, needed: 4096, allowed: 2048 }) => {
            assert!(what.contains("texture width"), "{what}")
        }
        other => panic!("expected the texture size limit, got {other:?}"),
    }
    // The renderer is still usable, with a texture that fits.
    let t = TextureRef { sampler: nearest(), ..TextureRef::new(gradient(4, 4)) };
    let r = render(&mut gpu, &quad_frame(16, 16, (Vec2::ZERO, Vec2::ONE), ShadingMode::Phong, base_only(t.clone())));
    check_pixels("after the error", &r, TEXEL_TOLERANCE, model(&t, 16, 16, (Vec2::ZERO, Vec2::ONE)));
}

#[test]
fn split_meshes_keep_their_texture_coordinates_and_tangents() {
    let Some(mut gpu) = common::gpu("split textured") else { return };
    // Storage bindings of 4 KiB: the plane's 289 vertices (36 bytes each) go in three parts,
    // each with its own coordinates and tangents; the image must not change.
    let mut limits = gpu.adapter().limits();
    limits.max_storage_buffer_binding_size = 4096;
    let mut small = Renderer::with_limits(limits).expect("a device with 4 KiB storage bindings");
    let plane = Arc::new(material::shapes::plane(2.0, 16));
    let bumps = painted(8, 8, ColorSpace::Linear, |x, y| [128 + 12 * x as u8, 200 - 10 * y as u8, 220, 255]);
    let textures = Textures {
        normal: Some(NormalMap { texture: TextureRef::new(bumps), scale: 1.0 }),
        ..base_only(TextureRef::new(gradient(8, 8)))
    };
    let lit = Material::new(Vec3::splat(0.1), Vec3::splat(0.8), Vec3::splat(0.3), Vec3::ZERO, 20.0).expect("material");
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong] {
        let facing = Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2);
        let mut f = screen_frame(32, 32, vec![textured_draw(&plane, facing, lit, mode, textures.clone())]);
        f.lights = vec![Light::point(Vec3::new(0.4, 0.6, 1.5), Vec3::ONE, 1.0), ambient_light()];
        let (whole, parts) = (render(&mut gpu, &f), render(&mut small, &f));
        assert!(whole.depth.iter().all(|d| *d < 1.0), "{mode:?}: the plane fills the image");
        assert_eq!(whole.linear, parts.linear, "{mode:?}: a split mesh renders as the whole one");
    }
}
