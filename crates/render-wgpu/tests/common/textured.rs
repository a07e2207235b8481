//! Textured test scenes: a quad exactly filling the image, so that every pixel centre reads a
//! known texture coordinate, and small hand-painted textures.

use glam::{Mat4, Vec2, Vec3, Vec4};
use lighting_math::{Light, LightingOptions};
use material::texture::{ColorSpace, Texture, TextureRef, Textures};
use material::{Camera, Draw, Encoding, Extras, Frame, Material, Mesh, Output, ShadingMode};
use std::sync::Arc;

/// A quad filling a `width × height` image seen by [`screen_frame`]'s camera: texture
/// coordinates `uv_min` at the image's top-left corner and `uv_max` at its bottom-right one (set
/// 0; set 1 is set 0 mirrored, `1 − uv`), normal +Z, tangent +X (w = 1). Screen-aligned, so the
/// coordinates are affine in the pixel position and their derivatives constant.
pub fn screen_quad(width: u32, height: u32, uv_min: Vec2, uv_max: Vec2) -> Mesh {
    let a = width as f32 / height as f32;
    let positions =
        vec![Vec3::new(-a, 1.0, 0.0), Vec3::new(a, 1.0, 0.0), Vec3::new(a, -1.0, 0.0), Vec3::new(-a, -1.0, 0.0)];
    let uv0 = vec![uv_min, Vec2::new(uv_max.x, uv_min.y), uv_max, Vec2::new(uv_min.x, uv_max.y)];
    let uv1 = uv0.iter().map(|&uv| Vec2::ONE - uv).collect();
    Mesh {
        positions,
        normals: vec![Vec3::Z; 4],
        indices: vec![0, 3, 2, 0, 2, 1],
        uv0: Some(uv0),
        uv1: Some(uv1),
        tangents: Some(vec![Vec4::new(1.0, 0.0, 0.0, 1.0); 4]),
        ..Mesh::default()
    }
}

/// The set-0 coordinates [`screen_quad`] gives pixel (x, y)'s centre.
pub fn pixel_uv(width: u32, height: u32, uv_min: Vec2, uv_max: Vec2, x: u32, y: u32) -> Vec2 {
    let f = Vec2::new((x as f32 + 0.5) / width as f32, (y as f32 + 0.5) / height as f32);
    uv_min + (uv_max - uv_min) * f
}

/// The level of detail of a texture of `size` texels on [`screen_quad`].
pub fn quad_lod(width: u32, height: u32, uv_min: Vec2, uv_max: Vec2, size: Vec2) -> f32 {
    let d = uv_max - uv_min;
    material::texture::level_of_detail(Vec2::new(d.x / width as f32, 0.0), Vec2::new(0.0, d.y / height as f32), size)
}

/// A frame of `draws` looking down −Z from (0, 0, 1) with a 90° vertical field of view (the
/// plane z = 0 spans y ∈ [−1, 1]), linear encoding, linear colour and depth read back, no light.
pub fn screen_frame(width: u32, height: u32, draws: Vec<Draw>) -> Frame {
    Frame {
        camera: Camera { eye: Vec3::Z, target: Vec3::ZERO, fov_y_deg: 90.0, near: 0.1, far: 10.0, ..Camera::default() },
        output: Output { width, height, background: Vec3::ZERO, encoding: Encoding::Linear, extras: Extras::ALL },
        lighting: LightingOptions::default(),
        lights: Vec::new(),
        draws,
        ..Frame::default()
    }
}

/// A material whose colour is its ambient colour m_a (no diffuse, specular or emissive).
pub fn ambient_only(m_a: Vec3) -> Material {
    Material::new(m_a, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0).expect("material")
}

/// A textured draw of `mesh` at `transform`.
pub fn textured_draw(mesh: &Arc<Mesh>, transform: Mat4, material: Material, mode: ShadingMode, t: Textures) -> Draw {
    Draw { mesh: mesh.clone(), transform, material, shading: mode, textures: t }
}

/// Textures with only a base colour texture.
pub fn base_only(base: TextureRef) -> Textures {
    Textures { base: Some(base), ..Textures::NONE }
}

/// A `width × height` texture whose texel (x, y) is `texel(x, y)` (RGBA8).
pub fn painted(width: u32, height: u32, space: ColorSpace, texel: impl Fn(u32, u32) -> [u8; 4]) -> Arc<Texture> {
    let mut rgba8 = Vec::with_capacity((4 * width * height) as usize);
    for y in 0..height {
        for x in 0..width {
            rgba8.extend(texel(x, y));
        }
    }
    Arc::new(Texture::from_rgba8(width, height, rgba8, space).expect("texture"))
}

/// A texture of distinct texels: red grows with x, green with y, blue alternates.
pub fn gradient(width: u32, height: u32) -> Arc<Texture> {
    painted(width, height, ColorSpace::Srgb, |x, y| {
        let r = (255 * (x + 1) / width) as u8;
        let g = (255 * (y + 1) / height) as u8;
        [r, g, if (x + y) % 2 == 0 { 40 } else { 200 }, 255]
    })
}

/// The largest per-channel difference between a pixel's linear colour and `expected`.
pub fn diff(pixel: [f32; 3], expected: Vec3) -> f32 {
    (Vec3::from_array(pixel) - expected).abs().max_element()
}

/// The ambient light that makes an [`ambient_only`] material show m_a times its base texel.
pub fn ambient_light() -> Light {
    Light::ambient(Vec3::ONE, 1.0)
}
