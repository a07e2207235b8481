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
use material::{Draw, Frame, Material, Mesh, Rendered, ShadingMode};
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
            if !(d <= worst.0) {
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
