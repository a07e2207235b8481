//! Textures in the lighting equation: the base colour texture gives m_d (and m_a) per pixel,
//! whatever the shading mode: Gouraud lights the vertices, interpolates the light and multiplies
//! the texture per pixel, so the texture keeps its detail between vertices. Then what a sampler
//! does at a grazing angle (nearest against trilinear mipmaps), a normal map (it changes exactly
//! the N of the equation), an emissive texture and an alpha mask.
//!
//! Every texture is made here, procedurally; `cargo run --release --example textures
//! [-- --window]` writes `target/examples/textures.png`.

mod common;

use kappa::prelude::*;
use kappa::sheet::compose;
use std::sync::Arc;

/// A `size`×`size` checker of `cells`×`cells` squares of colours `a` and `b` (sRGB bytes).
fn checker(size: u32, cells: u32, a: [u8; 3], b: [u8; 3]) -> Arc<Texture> {
    let mut px = Vec::with_capacity((4 * size * size) as usize);
    for y in 0..size {
        for x in 0..size {
            let c = if (x * cells / size + y * cells / size).is_multiple_of(2) { a } else { b };
            px.extend([c[0], c[1], c[2], 255]);
        }
    }
    Arc::new(Texture::from_rgba8(size, size, px, ColorSpace::Srgb).expect("a valid size"))
}

/// A tangent-space normal map of round bumps: the normals of a height field whose slopes are
/// 0.35·cos 2πk·u · sin 2πk·v along u and 0.35·sin 2πk·u · cos 2πk·v along v, encoded as
/// (n + 1)/2.
fn bumps(size: u32, k: f32) -> Arc<Texture> {
    let tau = std::f32::consts::TAU;
    let mut px = Vec::with_capacity((4 * size * size) as usize);
    for y in 0..size {
        for x in 0..size {
            let (u, v) = ((x as f32 + 0.5) / size as f32, (y as f32 + 0.5) / size as f32);
            let (dhdu, dhdv) =
                (0.35 * (tau * k * u).cos() * (tau * k * v).sin(), 0.35 * (tau * k * u).sin() * (tau * k * v).cos());
            // +x along u, +y up in the image (against v), +z out of the surface.
            let n = Vec3::new(-dhdu, dhdv, 1.0).normalize();
            let enc = |c: f32| ((c * 0.5 + 0.5) * 255.0 + 0.5) as u8;
            px.extend([enc(n.x), enc(n.y), enc(n.z), 255]);
        }
    }
    Arc::new(Texture::from_rgba8(size, size, px, ColorSpace::Linear).expect("a valid size"))
}

/// Spawns `mesh` at the origin with `material` and `textures`.
fn textured_object(scene: &mut Scene, mesh: Mesh, material: Material, textures: Textures) -> Entity {
    scene.world.spawn((MeshHandle::new(mesh), Transform::default(), material, textures))
}

fn textured(base: Option<Arc<Texture>>) -> Textures {
    Textures { base: base.map(TextureRef::new), ..Textures::NONE }
}

fn cube_panel(
    backend: &mut dyn Backend,
    label: &str,
    mode: ShadingMode,
    textures: Textures,
) -> Result<kappa::sheet::Panel, Error> {
    let mut s = common::scene(160, 140, Vec3::new(2.2, 1.9, 2.9), Vec3::ZERO);
    s.settings.shading = mode.into();
    let m = common::material(Vec3::splat(0.25), Vec3::ONE, Vec3::splat(0.5), 40.0);
    textured_object(&mut s, shapes::cube(0.9), m, textures);
    common::light(&mut s, Light::point(Vec3::new(2.5, 3.0, 2.0), Vec3::ONE, 1.0));
    common::light(&mut s, Light::ambient(Vec3::ONE, 0.3));
    common::panel(backend, &mut s, label)
}

fn floor_panel(backend: &mut dyn Backend, label: &str, sampler: Sampler) -> Result<kappa::sheet::Panel, Error> {
    let mut s = common::scene(160, 140, Vec3::new(0.0, 0.35, 3.0), Vec3::new(0.0, 0.0, -2.0));
    let m = common::material(Vec3::ONE, Vec3::ONE, Vec3::ZERO, 1.0);
    let mut base = TextureRef::new(checker(256, 32, [240, 240, 240], [20, 20, 20]));
    base.sampler = sampler;
    textured_object(&mut s, shapes::plane(12.0, 1), m, Textures { base: Some(base), ..Textures::NONE });
    common::light(&mut s, Light::directional(Vec3::new(0.0, -1.0, -0.3), Vec3::ONE, 0.9));
    common::panel(backend, &mut s, label)
}

fn plate_panel(backend: &mut dyn Backend, label: &str, textures: Textures) -> Result<kappa::sheet::Panel, Error> {
    let mut s = common::scene(160, 140, Vec3::new(0.0, 2.2, 1.6), Vec3::ZERO);
    // m_e = 1 where an emissive texture says how much of it glows.
    let glow = if textures.emissive.is_some() { Vec3::ONE } else { Vec3::ZERO };
    let m = Material::new(Vec3::splat(0.2), Vec3::splat(0.8), Vec3::splat(0.6), glow, 60.0).unwrap_or_default();
    textured_object(&mut s, shapes::plane(2.4, 4), m, textures);
    // Behind the plate: what an alpha mask lets through.
    let behind = common::material(Vec3::new(0.1, 0.02, 0.0), Vec3::new(0.9, 0.3, 0.1), Vec3::ZERO, 1.0);
    common::object(&mut s, shapes::plane(3.0, 1), Vec3::new(0.0, -0.6, 0.0), behind);
    common::light(&mut s, Light::point(Vec3::new(-1.0, 1.8, 0.8), Vec3::ONE, 0.6));
    common::panel(backend, &mut s, label)
}

fn picture(backend: &mut dyn Backend) -> Result<Rendered, Error> {
    let tex = checker(64, 8, [230, 180, 60], [40, 90, 200]);
    let none = Textures::NONE;
    let mut panels = vec![
        cube_panel(backend, "untextured", ShadingMode::Phong, none.clone())?,
        cube_panel(backend, "texture, flat", ShadingMode::Flat, textured(Some(tex.clone())))?,
        cube_panel(backend, "texture, Gouraud", ShadingMode::Gouraud, textured(Some(tex.clone())))?,
        cube_panel(backend, "texture, Phong", ShadingMode::Phong, textured(Some(tex.clone())))?,
    ];
    let nearest = Sampler { mag: Filter::Nearest, min: Filter::Nearest, mipmap: None, ..Sampler::default() };
    panels.push(floor_panel(backend, "nearest, no mipmaps", nearest)?);
    panels.push(floor_panel(backend, "trilinear mipmaps", Sampler::default())?);
    let map = NormalMap { texture: TextureRef::new(bumps(128, 4.0)), scale: 1.0 };
    panels.push(plate_panel(backend, "no normal map", none.clone())?);
    panels.push(plate_panel(backend, "normal map", Textures { normal: Some(map), ..Textures::NONE })?);
    let glow = TextureRef::new(checker(32, 4, [255, 200, 80], [0, 0, 0]));
    panels.push(plate_panel(backend, "emissive texture", Textures { emissive: Some(glow), ..Textures::NONE })?);
    let holes = TextureRef::new(holes(64, 4));
    let mask = Textures { base: Some(holes), alpha_cutoff: Some(0.5), ..Textures::NONE };
    panels.push(plate_panel(backend, "alpha mask", mask)?);
    Ok(compose(&panels, 4))
}

/// A white texture with round holes (alpha 0) on a `cells`×`cells` grid.
fn holes(size: u32, cells: u32) -> Arc<Texture> {
    let mut px = Vec::with_capacity((4 * size * size) as usize);
    let cell = size as f32 / cells as f32;
    for y in 0..size {
        for x in 0..size {
            let (cx, cy) = ((x as f32 + 0.5) % cell - cell / 2.0, (y as f32 + 0.5) % cell - cell / 2.0);
            let a = if cx * cx + cy * cy < (0.3 * cell).powi(2) { 0 } else { 255 };
            px.extend([235, 235, 235, a]);
        }
    }
    Arc::new(Texture::from_rgba8(size, size, px, ColorSpace::Srgb).expect("a valid size"))
}

common::lecture_example!("textures", picture);
