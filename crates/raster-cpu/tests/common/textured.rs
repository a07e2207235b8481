//! Helpers of the texture tests: textures from texel lists, screen-aligned textured quads,
//! frames lit only by a global ambient of 1 (so that a pixel shows m_a times its texel).

use super::{empty_frame, world_at};
use glam::{Vec2, Vec3, Vec4};
use material::texture::{ColorSpace, Filter, Level, Sampler, Texture, TextureRef, Textures, Wrap};
use material::{Draw, Frame, Material, Mesh, Rendered, ShadingMode};
use std::sync::Arc;

/// A texture of `w`×`h` texels given row by row (its mip chain made by `from_rgba8`).
pub fn texture(w: u32, h: u32, texels: &[[u8; 4]], space: ColorSpace) -> Arc<Texture> {
    Arc::new(Texture::from_rgba8(w, h, texels.concat(), space).unwrap())
}

/// A square texture of side `2^(n−1)` whose level `i` is painted `colors[i]` (n = colours).
pub fn painted_levels(colors: &[[u8; 4]]) -> Arc<Texture> {
    let side = 1u32 << (colors.len() - 1);
    let levels = colors
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let s = side >> i;
            Level { width: s, height: s, rgba8: c.repeat((s * s) as usize) }
        })
        .collect();
    Arc::new(Texture::from_levels(levels, ColorSpace::Srgb).unwrap())
}

/// Nearest filtering everywhere, level 0 only, with `wrap` on both axes.
pub fn nearest(wrap: Wrap) -> Sampler {
    Sampler { wrap_u: wrap, wrap_v: wrap, mag: Filter::Nearest, min: Filter::Nearest, mipmap: None }
}

/// `texture` read from set 0 with `sampler`, untransformed.
pub fn bound(texture: Arc<Texture>, sampler: Sampler) -> TextureRef {
    TextureRef { sampler, ..TextureRef::new(texture) }
}

/// Textures with a base colour texture only.
pub fn with_base(base: TextureRef) -> Textures {
    Textures { base: Some(base), ..Textures::NONE }
}

/// The quad of screen rectangle (x0, y0)–(x1, y1) (pixels) at NDC depth `z`: two front-facing
/// triangles, normal +Z, tangent +X, with `uv0` from `uv[0]` at the top-left corner to `uv[1]`
/// at the bottom-right one (u to the right, v down).
pub fn quad(frame: &Frame, (x0, y0): (f64, f64), (x1, y1): (f64, f64), z: f64, uv: [Vec2; 2]) -> Mesh {
    let corners = [(x0, y0), (x0, y1), (x1, y1), (x1, y0)];
    let uvs = [uv[0], Vec2::new(uv[0].x, uv[1].y), uv[1], Vec2::new(uv[1].x, uv[0].y)];
    Mesh {
        positions: corners.iter().map(|&(x, y)| world_at(frame, x, y, z)).collect(),
        normals: vec![Vec3::Z; 4],
        indices: vec![0, 1, 2, 0, 2, 3],
        uv0: Some(uvs.to_vec()),
        tangents: Some(vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4]),
        ..Mesh::default()
    }
}

/// A `w`×`h` frame (every extra output) lit by a global ambient of 1 only.
pub fn ambient_frame(w: u32, h: u32) -> Frame {
    let mut f = empty_frame(w, h);
    f.lighting.global_ambient = Vec3::ONE;
    f
}

/// m_a = `ambient`, nothing else.
pub fn ambient_only(ambient: Vec3) -> Material {
    Material::new(ambient, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0).unwrap()
}

/// A textured draw of `mesh` (identity transform).
pub fn textured(mesh: Mesh, material: Material, mode: ShadingMode, textures: Textures) -> Draw {
    Draw { textures, ..Draw::new(Arc::new(mesh), glam::Mat4::IDENTITY, material, mode) }
}

/// The linear colour of pixel (x, y).
pub fn at(img: &Rendered, x: u32, y: u32) -> Vec3 {
    Vec3::from_array(img.linear[(y * img.width + x) as usize])
}

/// The depth of pixel (x, y).
pub fn depth_at(img: &Rendered, x: u32, y: u32) -> f32 {
    img.depth[(y * img.width + x) as usize]
}

/// A texel's decoded linear colour (sRGB 0 and 255 decode to exactly 0 and 1).
pub fn srgb(c: [u8; 4]) -> Vec3 {
    Vec3::new(
        material::texture::srgb_to_linear(c[0] as f32 / 255.0),
        material::texture::srgb_to_linear(c[1] as f32 / 255.0),
        material::texture::srgb_to_linear(c[2] as f32 / 255.0),
    )
}

/// Asserts `a ≈ b` within `tol` per channel.
#[track_caller]
pub fn close(a: Vec3, b: Vec3, tol: f32, what: &str) {
    assert!((a - b).abs().max_element() <= tol, "{what}: {a} differs from {b} by more than {tol}");
}
