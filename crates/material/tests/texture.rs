//! Texture sampling against hand-computed texels: wrap modes, nearest and linear filters,
//! sRGB decoding before filtering, the mip chain, level-of-detail and mip level choice, and
//! the texture-coordinate transform.

use glam::{Vec2, Vec4};
use material::texture::{
    ColorSpace, Filter, MAX_TEXTURE_SIDE, Sampler, Texture, TextureError, UvTransform, Wrap, level_of_detail,
    srgb_to_linear,
};

/// A texture of one row whose red channels are `reds` (linear storage: value/255).
fn row(reds: &[u8]) -> Texture {
    let px: Vec<u8> = reds.iter().flat_map(|&r| [r, 0, 0, 255]).collect();
    Texture::from_rgba8(reds.len() as u32, 1, px, ColorSpace::Linear).unwrap()
}

fn sampler(wrap: Wrap, filter: Filter) -> Sampler {
    Sampler { wrap_u: wrap, wrap_v: wrap, mag: filter, min: filter, mipmap: None }
}

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() < 1e-6
}

#[test]
fn wrap_modes_pick_the_texels_the_specification_gives() {
    // (mode, coordinate, size 4) → texel.
    let cases = [
        (Wrap::Repeat, -1, 3),
        (Wrap::Repeat, 4, 0),
        (Wrap::Repeat, -5, 3),
        (Wrap::ClampToEdge, -1, 0),
        (Wrap::ClampToEdge, 9, 3),
        (Wrap::MirroredRepeat, -1, 0),
        (Wrap::MirroredRepeat, -4, 3),
        (Wrap::MirroredRepeat, 4, 3),
        (Wrap::MirroredRepeat, 5, 2),
        (Wrap::MirroredRepeat, 8, 0),
        (Wrap::MirroredRepeat, 3, 3),
    ];
    for (mode, i, want) in cases {
        assert_eq!(mode.apply(i, 4), want, "{mode:?} of {i}");
    }
}

#[test]
fn nearest_reads_the_texel_the_coordinate_falls_in() {
    let t = row(&[10, 20, 30, 40]);
    let at = |wrap, u: f32| (sampler(wrap, Filter::Nearest).sample(&t, Vec2::new(u, 0.5), 0.0).x * 255.0).round();
    assert_eq!(at(Wrap::Repeat, 0.1), 10.0);
    assert_eq!(at(Wrap::Repeat, 0.26), 20.0);
    assert_eq!(at(Wrap::Repeat, 0.9999), 40.0);
    assert_eq!(at(Wrap::Repeat, -0.1), 40.0);
    assert_eq!(at(Wrap::Repeat, 1.3), 20.0);
    assert_eq!(at(Wrap::ClampToEdge, -0.1), 10.0);
    assert_eq!(at(Wrap::ClampToEdge, 7.0), 40.0);
    assert_eq!(at(Wrap::MirroredRepeat, -0.1), 10.0);
    assert_eq!(at(Wrap::MirroredRepeat, 1.1), 40.0);
    assert_eq!(at(Wrap::MirroredRepeat, 1.3), 30.0);
}

#[test]
fn linear_blends_the_texels_around_the_coordinate() {
    let t = row(&[0, 255]);
    let at = |wrap, u: f32| sampler(wrap, Filter::Linear).sample(&t, Vec2::new(u, 0.5), 0.0).x;
    // Texel centres at u = 0.25 and 0.75.
    assert!(close(at(Wrap::ClampToEdge, 0.25), 0.0));
    assert!(close(at(Wrap::ClampToEdge, 0.75), 1.0));
    assert!(close(at(Wrap::ClampToEdge, 0.5), 0.5));
    assert!(close(at(Wrap::ClampToEdge, 0.375), 0.25));
    // u·2 − ½ = −0.3: texels −1 and 0 with weights 0.3 and 0.7.
    assert!(close(at(Wrap::ClampToEdge, 0.1), 0.0));
    assert!(close(at(Wrap::Repeat, 0.1), 0.3), "{}", at(Wrap::Repeat, 0.1));
    assert!(close(at(Wrap::MirroredRepeat, 0.1), 0.0));
    // Bilinear in two dimensions: a 2×2 of 0, 255 / 255, 255 at its centre is ¾.
    let px = [0, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255];
    let sq = Texture::from_rgba8(2, 2, px.to_vec(), ColorSpace::Linear).unwrap();
    let s = sampler(Wrap::ClampToEdge, Filter::Linear);
    assert!(close(s.sample(&sq, Vec2::splat(0.5), 0.0).x, 0.75));
    // One eighth from the first texel's centre along both axes: 1 − (1 − ¼)·(1 − ¼) = 7/16.
    assert!(close(s.sample(&sq, Vec2::splat(0.375), 0.0).x, 7.0 / 16.0));
}

#[test]
fn srgb_texels_are_decoded_before_they_are_filtered() {
    let px = [0, 0, 0, 0, 255, 255, 255, 255];
    let t = Texture::from_rgba8(2, 1, px.to_vec(), ColorSpace::Srgb).unwrap();
    let s = sampler(Wrap::ClampToEdge, Filter::Linear);
    let mid = s.sample(&t, Vec2::new(0.5, 0.5), 0.0);
    assert!(close(mid.x, 0.5), "the linear average, not the decoded average of codes: {}", mid.x);
    // Alpha is never decoded.
    assert!(close(mid.w, 0.5));
    let grey = Texture::solid([128, 128, 128, 255], ColorSpace::Srgb);
    assert!(close(grey.texel(0, 0, 0).x, srgb_to_linear(128.0 / 255.0)));
    assert!((grey.texel(0, 0, 0).x - 0.215_860_5).abs() < 1e-6);
    let lin = Texture::solid([128, 128, 128, 128], ColorSpace::Linear);
    assert_eq!(lin.texel(0, 0, 0), Vec4::splat(128.0 / 255.0));
}

/// A 4×4 one-texel checker of black and white (sRGB).
fn checker() -> Texture {
    let mut px = Vec::new();
    for y in 0..4 {
        for x in 0..4 {
            let v = if (x + y) % 2 == 0 { 255 } else { 0 };
            px.extend([v, v, v, 255]);
        }
    }
    Texture::from_rgba8(4, 4, px, ColorSpace::Srgb).unwrap()
}

#[test]
fn the_mip_chain_halves_each_level_and_averages_in_linear_space() {
    let t = checker();
    let sizes: Vec<_> = t.levels().iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, [(4, 4), (2, 2), (1, 1)]);
    // Each level-1 texel averages two white and two black: linear 0.5, encoded sRGB 188.
    let want = (material::frame::linear_to_srgb(0.5) * 255.0 + 0.5) as u8;
    assert_eq!(want, 188);
    assert!(t.levels()[1].rgba8.chunks(4).all(|p| p == [188, 188, 188, 255]));
    assert_eq!(t.levels()[2].rgba8, [188, 188, 188, 255]);
    // Odd and unequal sides: 5×2 → 2×1 → 1×1.
    let t = Texture::from_rgba8(5, 2, vec![255; 40], ColorSpace::Linear).unwrap();
    let sizes: Vec<_> = t.levels().iter().map(|l| (l.width, l.height)).collect();
    assert_eq!(sizes, [(5, 2), (2, 1), (1, 1)]);
    assert_eq!(t.level_count(), 3);
    assert_eq!(t.byte_size(), 4 * (10 + 2 + 1));
}

#[test]
fn the_level_of_detail_is_log2_of_the_larger_footprint() {
    let size = Vec2::splat(256.0);
    assert!(close(level_of_detail(Vec2::new(1.0 / 64.0, 0.0), Vec2::new(0.0, 1.0 / 128.0), size), 2.0));
    assert!(close(level_of_detail(Vec2::new(0.0, 1.0 / 256.0), Vec2::new(1.0 / 256.0, 0.0), size), 0.0));
    // A diagonal footprint: |(3, 4)| texels = 5.
    let l = level_of_detail(Vec2::new(3.0 / 256.0, 4.0 / 256.0), Vec2::ZERO, size);
    assert!(close(l, 5f32.log2()));
    // Non-finite derivatives read as zero: magnification.
    assert_eq!(level_of_detail(Vec2::NAN, Vec2::ZERO, size), f32::NEG_INFINITY);
}

#[test]
fn mip_levels_are_chosen_and_blended_as_the_specification_says() {
    let t = checker();
    let white_texel = Vec2::new(0.125, 0.125); // texel (0, 0) is white
    let grey = srgb_to_linear(188.0 / 255.0);
    let nearest = Sampler { mipmap: Some(Filter::Nearest), min: Filter::Nearest, ..Sampler::default() };
    let at = |s: &Sampler, lod: f32| s.sample(&t, white_texel, lod).x;
    // d = ⌈λ + ½⌉ − 1: λ = 0.5 still level 0, λ = 0.6 level 1.
    assert!(close(at(&nearest, 0.5), 1.0));
    assert!(close(at(&nearest, 0.6), grey));
    assert!(close(at(&nearest, 7.0), grey), "clamped to the last level");
    // Trilinear: λ = 0.25 is ¾ of level 0 and ¼ of level 1.
    let tri = Sampler { min: Filter::Nearest, mipmap: Some(Filter::Linear), ..Sampler::default() };
    assert!(close(at(&tri, 0.25), 0.75 + 0.25 * grey));
    assert!(close(at(&tri, 1.0), grey));
    // No mipmaps: level 0 whatever the λ.
    let none = Sampler { min: Filter::Nearest, mipmap: None, ..Sampler::default() };
    assert!(close(at(&none, 5.0), 1.0));
    // λ ≤ 0 magnifies with the magnification filter (here nearest, whatever min is).
    let mag = Sampler { mag: Filter::Nearest, min: Filter::Linear, ..Sampler::default() };
    assert!(close(mag.sample(&t, Vec2::new(0.2, 0.2), -1.0).x, 1.0));
    let lin = Sampler { mag: Filter::Linear, ..mag };
    assert!(lin.sample(&t, Vec2::new(0.2, 0.2), -1.0).x < 1.0);
    // A NaN λ is 0, a NaN coordinate reads 0.
    assert!(close(at(&nearest, f32::NAN), 1.0));
    assert!(close(nearest.sample(&t, Vec2::new(f32::NAN, 0.1), 0.4).x, 1.0));
}

#[test]
fn the_texture_transform_is_offset_rotation_scale() {
    let t = UvTransform { offset: Vec2::new(0.5, 0.25), rotation: 0.0, scale: Vec2::new(2.0, 3.0) };
    assert_eq!(t.apply(Vec2::new(1.0, 1.0)), Vec2::new(2.5, 3.25));
    assert_eq!(t.apply_vector(Vec2::new(1.0, 1.0)), Vec2::new(2.0, 3.0));
    // A quarter turn: u' = u cos r + v sin r, v' = v cos r − u sin r.
    let r = UvTransform { rotation: std::f32::consts::FRAC_PI_2, ..UvTransform::IDENTITY };
    let p = r.apply(Vec2::new(1.0, 0.0));
    assert!(close(p.x, 0.0) && close(p.y, -1.0), "{p}");
    let p = r.apply(Vec2::new(0.0, 1.0));
    assert!(close(p.x, 1.0) && close(p.y, 0.0), "{p}");
    assert!(UvTransform::default().is_identity());
}

#[test]
fn bad_textures_are_refused_with_the_reason() {
    assert_eq!(Texture::from_rgba8(0, 4, vec![], ColorSpace::Srgb), Err(TextureError::Size { width: 0, height: 4 }));
    assert!(matches!(
        Texture::from_rgba8(MAX_TEXTURE_SIDE + 1, 1, vec![0; 4 * (MAX_TEXTURE_SIDE as usize + 1)], ColorSpace::Srgb),
        Err(TextureError::Size { .. })
    ));
    let err = Texture::from_rgba8(2, 2, vec![0; 15], ColorSpace::Srgb).unwrap_err();
    assert_eq!(err, TextureError::Length { width: 2, height: 2, found: 15 });
    assert_eq!(err.to_string(), "texture of 2×2 texels needs 16 bytes of RGBA8, found 15");
}
