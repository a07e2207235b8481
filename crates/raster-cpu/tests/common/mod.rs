//! Shared helpers of the integration tests: scenes, exact screen placement, image comparison.
#![allow(dead_code)]

use glam::{Mat4, Vec3, Vec4};
use lighting_math::{Attenuation, Cone, Light};
use material::shapes;
use material::{Camera, Draw, Frame, Material, Mesh, Output, Rendered, ShadingMode};
use std::path::PathBuf;
use std::sync::Arc;

pub mod textured;

/// A draw of `mesh` with `transform`, `material` and `mode`.
pub fn draw(mesh: Mesh, transform: Mat4, material: Material, mode: ShadingMode) -> Draw {
    Draw { mesh: Arc::new(mesh), transform, material, shading: mode, textures: material::Textures::NONE }
}

/// A shiny material.
pub fn shiny(diffuse: Vec3) -> Material {
    Material::new(diffuse * 0.2, diffuse, Vec3::splat(0.6), Vec3::ZERO, 40.0).unwrap()
}

/// The standard test scene: a sphere, a rotated cube and a floor, seen from above the front.
pub fn scene(width: u32, height: u32, mode: ShadingMode, lights: Vec<Light>) -> Frame {
    let camera = Camera {
        eye: Vec3::new(0.0, 2.2, 5.0),
        target: Vec3::new(0.0, 0.3, 0.0),
        fov_y_deg: 45.0,
        ..Camera::default()
    };
    let draws = vec![
        draw(
            shapes::uv_sphere(0.9, 32, 16),
            Mat4::from_translation(Vec3::new(-0.9, 0.9, 0.0)),
            shiny(Vec3::new(0.9, 0.3, 0.2)),
            mode,
        ),
        draw(
            shapes::cube(0.6),
            Mat4::from_translation(Vec3::new(1.1, 0.6, 0.3)) * Mat4::from_rotation_y(0.6),
            shiny(Vec3::new(0.2, 0.5, 0.9)),
            mode,
        ),
        draw(shapes::plane(6.0, 8), Mat4::IDENTITY, shiny(Vec3::splat(0.7)), mode),
    ];
    Frame {
        camera,
        output: Output {
            width,
            height,
            background: Vec3::new(0.05, 0.05, 0.08),
            extras: material::Extras::ALL,
            ..Output::default()
        },
        lights,
        draws,
        ..Frame::default()
    }
}

/// One light of each kind, by name, with the options that kind has.
pub fn light(kind: &str) -> Vec<Light> {
    match kind {
        "point" => vec![
            Light::point(Vec3::new(1.5, 2.5, 2.0), Vec3::new(1.0, 0.95, 0.9), 1.0)
                .with_attenuation(Attenuation::Classic { constant: 0.5, linear: 0.1, quadratic: 0.05 }),
        ],
        "spot" => vec![
            Light::spot(Vec3::new(0.0, 4.0, 1.0), Vec3::new(0.0, -1.0, -0.25), Vec3::ONE, 12.0)
                .with_attenuation(Attenuation::Range { range: 8.0 })
                .with_cone(Cone::Smooth { inner_deg: 20.0, outer_deg: 35.0 }),
        ],
        "spot_classic" => vec![
            Light::spot(Vec3::new(-1.0, 3.5, 2.0), Vec3::new(0.2, -1.0, -0.5), Vec3::ONE, 1.2)
                .with_cone(Cone::Classic { cutoff_deg: 30.0, exponent: 8.0 }),
        ],
        "directional" => vec![Light::directional(Vec3::new(-0.5, -1.0, -0.6), Vec3::ONE, 0.9)],
        "ambient" => vec![Light::ambient(Vec3::new(1.0, 0.9, 0.8), 0.8)],
        "range" => (0..6)
            .map(|i| {
                let a = i as f32 * 1.047;
                let c = [Vec3::new(1.0, 0.3, 0.3), Vec3::new(0.3, 1.0, 0.3), Vec3::new(0.3, 0.3, 1.0)][i % 3];
                Light::point(Vec3::new(2.0 * a.cos(), 0.6, 2.0 * a.sin()), c, 3.0)
                    .with_attenuation(Attenuation::Range { range: 1.8 })
            })
            .collect(),
        "mixed" => {
            let mut l = light("point");
            l.extend(light("spot"));
            l.extend(light("directional"));
            l.push(Light::ambient(Vec3::ONE, 0.15));
            l
        }
        other => panic!("no light kind {other}"),
    }
}

/// World position whose projection is the screen point (sx, sy) (pixels, y down) at NDC depth z.
pub fn world_at(frame: &Frame, sx: f64, sy: f64, z: f64) -> Vec3 {
    let o = &frame.output;
    let vp = frame.camera.view_projection(o.aspect()).as_dmat4();
    let ndc = glam::DVec4::new(sx / o.width as f64 * 2.0 - 1.0, 1.0 - sy / o.height as f64 * 2.0, z, 1.0);
    let p = vp.inverse() * ndc;
    (p.truncate() / p.w).as_vec3()
}

/// A frame with the default camera, `width`×`height`, no lights, and the given draws.
pub fn empty_frame(width: u32, height: u32) -> Frame {
    Frame { output: Output { width, height, extras: material::Extras::ALL, ..Output::default() }, ..Frame::default() }
}

/// A mesh of triangles given by screen points (pixels) at NDC depth `z`, for `frame`'s camera.
pub fn screen_mesh(frame: &Frame, tris: &[[(f64, f64); 3]], z: f64) -> Mesh {
    let mut m = Mesh::default();
    for t in tris {
        for &(x, y) in t {
            m.indices.push(m.positions.len() as u32);
            m.positions.push(world_at(frame, x, y, z));
            m.normals.push(Vec3::Z);
        }
    }
    m
}

/// Projects a world point to the screen (pixels, y down) with `frame`'s camera.
pub fn project(frame: &Frame, p: Vec3) -> (f64, f64, f64) {
    let o = &frame.output;
    let c: Vec4 = frame.camera.view_projection(o.aspect()) * p.extend(1.0);
    let c = c.as_dvec4();
    ((c.x / c.w * 0.5 + 0.5) * o.width as f64, (0.5 - c.y / c.w * 0.5) * o.height as f64, c.z / c.w)
}

/// The golden reference directory.
pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

/// Compares `image` with `tests/golden/<name>.png`.
///
/// Tolerance: a pixel matches when every channel is within 2/255 of the reference; at most
/// 0.2 % of the pixels (edge pixels, where another triangle may win after a change of
/// rounding) may exceed it. `BLESS=1` (re)writes the reference; a missing reference fails.
/// On failure `<name>-actual.png` and `<name>-diff.png` are written next to it.
pub fn check_golden(name: &str, image: &Rendered) {
    let path = golden_dir().join(format!("{name}.png"));
    let (w, h) = (image.width, image.height);
    if std::env::var("BLESS").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(golden_dir()).unwrap();
        image::save_buffer(&path, &image.rgba8, w, h, image::ColorType::Rgba8).unwrap();
        return;
    }
    let reference = match image::open(&path) {
        Ok(img) => img.to_rgba8(),
        Err(e) => {
            save(&path, name, "actual", &image.rgba8, w, h);
            panic!("golden image {} is missing or unreadable ({e}); run with BLESS=1 to create it", path.display());
        }
    };
    assert_eq!((reference.width(), reference.height()), (w, h), "{name}: size differs from the golden image");
    let mut diff = vec![0u8; image.rgba8.len()];
    let mut bad = 0usize;
    let mut worst = 0u8;
    for (i, (a, b)) in image.rgba8.chunks_exact(4).zip(reference.as_raw().chunks_exact(4)).enumerate() {
        let d = (0..4).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0);
        worst = worst.max(d);
        if d > 2 {
            bad += 1;
        }
        let v = (d as u32 * 16).min(255) as u8;
        diff[4 * i..4 * i + 4].copy_from_slice(&[v, v, v, 255]);
    }
    let allowed = (w * h) as usize / 500;
    if bad > allowed {
        save(&path, name, "actual", &image.rgba8, w, h);
        save(&path, name, "diff", &diff, w, h);
        panic!(
            "{name}: {bad} pixels differ by more than 2/255 (allowed {allowed}, worst {worst}); see {name}-actual.png and {name}-diff.png"
        );
    }
}

fn save(path: &std::path::Path, name: &str, what: &str, data: &[u8], w: u32, h: u32) {
    let p = path.with_file_name(format!("{name}-{what}.png"));
    let _ = image::save_buffer(p, data, w, h, image::ColorType::Rgba8);
}
