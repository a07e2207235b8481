//! Rasterizing arbitrary triangles (any f32, NaN and ∞ included, any indices) under arbitrary
//! lights and cameras: an error or an image of the asked size, never a panic; with lights that
//! validate, no pixel of the linear buffer is NaN and every depth is in [0, 1].
#![no_main]

use arbitrary::{Arbitrary, Unstructured};
use glam::{Mat4, Vec3};
use libfuzzer_sys::fuzz_target;
use lighting_math::{Attenuation, Cone, Light, LightKind, LightingOptions, Specular, Viewer};
use material::{Camera, Draw, Extras, Frame, Material, Mesh, Output, ShadingMode};
use std::sync::Arc;

fn v3(u: &mut Unstructured) -> arbitrary::Result<Vec3> {
    Ok(Vec3::new(f32::arbitrary(u)?, f32::arbitrary(u)?, f32::arbitrary(u)?))
}

/// Mostly small values (to reach the screen), sometimes any f32.
fn coord(u: &mut Unstructured) -> arbitrary::Result<Vec3> {
    if u.ratio(1, 8)? {
        return v3(u);
    }
    Ok(Vec3::new(
        u.int_in_range(-40..=40)? as f32 / 10.0,
        u.int_in_range(-40..=40)? as f32 / 10.0,
        u.int_in_range(-40..=40)? as f32 / 10.0,
    ))
}

fn light(u: &mut Unstructured) -> arbitrary::Result<Light> {
    let attenuation = match u.int_in_range(0..=2)? {
        0 => Attenuation::None,
        1 => Attenuation::Classic {
            constant: f32::arbitrary(u)?,
            linear: f32::arbitrary(u)?,
            quadratic: f32::arbitrary(u)?,
        },
        _ => Attenuation::Range { range: f32::arbitrary(u)? },
    };
    let cone = if bool::arbitrary(u)? {
        Cone::Classic { cutoff_deg: f32::arbitrary(u)?, exponent: f32::arbitrary(u)? }
    } else {
        Cone::Smooth { inner_deg: f32::arbitrary(u)?, outer_deg: f32::arbitrary(u)? }
    };
    let kind = match u.int_in_range(0..=3)? {
        0 => LightKind::Point { position: coord(u)?, attenuation },
        1 => LightKind::Spot { position: coord(u)?, direction: coord(u)?, attenuation, cone },
        2 => LightKind::Directional { direction: coord(u)? },
        _ => LightKind::Ambient,
    };
    Ok(Light { kind, ambient: coord(u)?.abs(), diffuse: coord(u)?.abs(), specular: coord(u)?.abs() })
}

fn frame(u: &mut Unstructured) -> arbitrary::Result<Frame> {
    let n = u.int_in_range(0..=24)?;
    let mut mesh = Mesh::default();
    for _ in 0..n {
        mesh.positions.push(coord(u)?);
        mesh.normals.push(coord(u)?);
    }
    if bool::arbitrary(u)? {
        mesh.colors = Some((0..n).map(|_| coord(u).map(Vec3::abs)).collect::<Result<_, _>>()?);
    }
    let t = u.int_in_range(0..=30)?;
    for _ in 0..3 * t {
        // Mostly valid indices, sometimes any.
        mesh.indices.push(if u.ratio(1, 16)? { u32::arbitrary(u)? } else { u.int_in_range(0..=n.max(1) as u32 - 1)? });
    }
    let material =
        Material::new(coord(u)?.abs(), coord(u)?.abs(), coord(u)?.abs(), coord(u)?.abs(), f32::arbitrary(u)?.abs())
            .unwrap_or_default();
    let shading = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong][u.int_in_range(0..=2)?];
    let transform = if u.ratio(1, 4)? {
        Mat4::from_cols_array(&std::array::from_fn(|i| if i % 5 == 0 { 1.0 } else { 0.0 }))
            * Mat4::from_scale(coord(u)?)
    } else {
        Mat4::IDENTITY
    };
    let lights = (0..u.int_in_range(0..=6)?).map(|_| light(u)).collect::<Result<Vec<_>, _>>()?;
    let camera = Camera {
        eye: coord(u)? + Vec3::new(0.0, 0.0, 5.0),
        target: coord(u)?,
        up: if u.ratio(1, 8)? { coord(u)? } else { Vec3::Y },
        fov_y_deg: if u.ratio(1, 8)? { f32::arbitrary(u)? } else { 45.0 },
        near: if u.ratio(1, 8)? { f32::arbitrary(u)? } else { 0.1 },
        far: if u.ratio(1, 8)? { f32::arbitrary(u)? } else { 100.0 },
    };
    let lighting = LightingOptions {
        specular: if bool::arbitrary(u)? { Specular::Phong } else { Specular::Blinn },
        viewer: if bool::arbitrary(u)? { Viewer::Local } else { Viewer::Infinite },
        two_sided: bool::arbitrary(u)?,
        ..LightingOptions::default()
    };
    Ok(Frame {
        camera,
        output: Output {
            width: u.int_in_range(1..=48)?,
            height: u.int_in_range(1..=40)?,
            extras: Extras::ALL,
            ..Output::default()
        },
        lighting,
        cull_back_faces: bool::arbitrary(u)?,
        lights,
        draws: vec![Draw::new(Arc::new(mesh), transform, material, shading)],
        origin: Default::default(),
    })
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok(mut f) = frame(&mut u) else { return };
    // What the scene's gather does: lights that do not validate are left out.
    f.lights.retain(|l| l.validate().is_ok());
    let mut r = raster_cpu::Renderer::new();
    if let Ok(image) = r.render(&f) {
        let n = (f.output.width * f.output.height) as usize;
        assert_eq!((image.rgba8.len(), image.linear.len(), image.depth.len()), (4 * n, n, n));
        // No pixel is NaN-derived. (+∞ is not excluded: colours near f32::MAX, which validate,
        // overflow f32 in their products and saturate, 255 in RGBA8.)
        assert!(image.linear.iter().flatten().all(|c| !c.is_nan()), "a NaN pixel: {f:#?}");
        assert!(image.depth.iter().all(|d| (0.0..=1.0).contains(d)));
    }
});
