//! Behaviour of the GPU renderer: caching, limits, errors, read-back layout, render targets.

mod common;

use common::meshes::{cube, plane, sphere};
use glam::{Mat4, Vec3};
use lighting_math::Light;
use material::{Draw, Encoding, Extras, Frame, Material, Mesh, Output, Rendered, ShadingMode};
use render_wgpu::{GpuError, Renderer, wgpu};
use std::sync::Arc;

fn frame(width: u32, height: u32, lights: Vec<Light>, mesh: &Arc<Mesh>, shading: ShadingMode) -> Frame {
    Frame {
        output: Output {
            width,
            height,
            background: Vec3::new(0.1, 0.2, 0.3),
            encoding: Encoding::Srgb,
            extras: Extras::ALL,
        },
        lights,
        draws: vec![Draw {
            mesh: mesh.clone(),
            transform: Mat4::IDENTITY,
            material: Material::default(),
            shading,
            textures: material::Textures::NONE,
        }],
        ..Frame::default()
    }
}

fn ring_of_lights(n: usize) -> Vec<Light> {
    (0..n)
        .map(|i| {
            let a = i as f32 * 2.399;
            Light::point(Vec3::new(3.0 * a.cos(), 3.0 * a.sin(), 3.0), Vec3::ONE, 1.0 / n as f32)
        })
        .collect()
}

fn covered(r: &Rendered) -> usize {
    r.depth.iter().filter(|d| **d < 1.0).count()
}

#[test]
fn pipelines_are_built_once_whatever_the_light_count() {
    let Some(mut gpu) = common::gpu("pipelines") else { return };
    let mesh = Arc::new(sphere(1.0, 24, 12));
    let mut last = None;
    // Point lights alike but for their count: the variant (ShaderVariant) changes only where
    // the count crosses the uniform window (170 lights), once each way.
    let window = render_wgpu::raw::UNIFORM_LIGHT_CAPACITY as usize;
    for (n, built) in [(1usize, 2), (7, 2), (window, 2), (window + 1, 3), (5000, 3), (3, 3), (300, 3)] {
        let r = gpu.render(&frame(64, 48, ring_of_lights(n), &mesh, ShadingMode::Phong)).expect("render");
        // Phong: the shading pipeline(s) and one depth pre-pass.
        assert_eq!(gpu.pipelines_built(), built, "{n} lights built a pipeline");
        assert!(covered(&r) > 200);
        if let Some(prev) = last.replace(r.rgba8.clone()) {
            assert_ne!(prev, r.rgba8, "{n} lights rendered the same image as the previous count");
        }
    }
    // No light at all: a variant without light code, also built once.
    gpu.render(&frame(64, 48, Vec::new(), &mesh, ShadingMode::Phong)).expect("render");
    gpu.render(&frame(64, 48, Vec::new(), &mesh, ShadingMode::Phong)).expect("render");
    assert_eq!(gpu.pipelines_built(), 4);
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Flat] {
        gpu.render(&frame(64, 48, ring_of_lights(2), &mesh, mode)).expect("render");
    }
    // Flat: its render pipeline and the compute pipeline lighting its triangles.
    assert_eq!(gpu.pipelines_built(), 7, "one pipeline per shading mode");
    let mut culled = frame(64, 48, ring_of_lights(2), &mesh, ShadingMode::Flat);
    culled.cull_back_faces = true;
    gpu.render(&culled).expect("render");
    gpu.render(&culled).expect("render");
    assert_eq!(gpu.pipelines_built(), 8, "culling is a variant, built once");
}

/// A 16 × 16 linear frame filled by a plane of ambient colour 1 (and no other), lit by `lights`.
fn ambient_plane(lights: Vec<Light>) -> Frame {
    let mesh = Arc::new(plane(4.0, 1));
    let mut f = frame(16, 16, lights, &mesh, ShadingMode::Phong);
    f.draws[0].transform = Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2);
    f.output.encoding = Encoding::Linear;
    f.draws[0].material = Material::new(Vec3::ONE, Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 1.0).unwrap();
    f
}

#[test]
fn ten_thousand_lights_are_all_summed() {
    let Some(mut gpu) = common::gpu("many lights") else { return };
    // m_a = 1, and 10 000 ambient lights of 2⁻¹⁰ each: every partial sum is a multiple of 2⁻¹⁰
    // below 16, exact in f32 whatever the order, so the sum is exactly 10 000 · 2⁻¹⁰, and one
    // light missing (2⁻¹⁰ ≈ 0.001) shows.
    let step = 2f32.powi(-10);
    let mut f = ambient_plane(vec![Light::ambient(Vec3::ONE, step); 10_000]);
    let r = gpu.render(&f).expect("render");
    let centre = r.linear[8 * 16 + 8];
    assert_eq!(centre, [10_000.0 * step; 3], "sum of 10 000 lights");
    // And with the last light removed, exactly one step less.
    f.lights.pop();
    assert_eq!(gpu.render(&f).expect("render").linear[8 * 16 + 8], [9_999.0 * step; 3]);
}

#[test]
fn every_light_past_the_uniform_window_is_read_once() {
    let Some(mut gpu) = common::gpu("light texels") else { return };
    // 600 ambient lights (three rows of light texels, 256 lights a row), light i of red
    // (i + 1)·2⁻²⁰: every partial sum is exact in f32, so a light read twice, or one read in
    // place of another, or one missing, changes the sum.
    let step = 2f32.powi(-20);
    let n = 600u32;
    let f = ambient_plane((0..n).map(|i| Light::ambient(Vec3::new((i + 1) as f32 * step, 0.0, 0.0), 1.0)).collect());
    let expected = (n * (n + 1) / 2) as f32 * step;
    for specialise in [true, false] {
        gpu.set_specialisation(specialise);
        let r = gpu.render(&f).expect("render");
        assert_eq!(r.linear[8 * 16 + 8], [expected, 0.0, 0.0], "600 lights, specialised: {specialise}");
    }
}

#[test]
fn limits_and_bad_frames_are_errors() {
    let Some(mut gpu) = common::gpu("limits") else { return };
    let mesh = Arc::new(cube(0.5));
    let max = gpu.device().limits().max_texture_dimension_2d;
    // The device's limit where it is below kappa's own (the same for every backend) …
    match gpu.render(&frame(max + 1, 4, Vec::new(), &mesh, ShadingMode::Flat)) {
        Err(GpuError::LimitExceeded { needed, allowed, .. }) if max < material::MAX_IMAGE_SIDE => {
            assert_eq!((needed, allowed), (u64::from(max) + 1, u64::from(max)))
        }
        Err(GpuError::Frame(m)) if max >= material::MAX_IMAGE_SIDE => assert!(m.contains("too large"), "{m}"),
        other => panic!("expected the device's or kappa's size limit (device max {max}), got {other:?}"),
    }
    // … and kappa's limit in any case.
    let err = gpu.render(&frame(material::MAX_IMAGE_SIDE + 1, 4, Vec::new(), &mesh, ShadingMode::Flat)).unwrap_err();
    assert!(err.to_string().contains(&material::MAX_IMAGE_SIDE.to_string()), "{err}");
    assert!(matches!(gpu.render(&frame(0, 4, Vec::new(), &mesh, ShadingMode::Flat)), Err(GpuError::Frame(_))));
    let mut f = frame(8, 8, Vec::new(), &mesh, ShadingMode::Flat);
    f.camera.near = 0.0;
    let err = gpu.render(&f).unwrap_err();
    assert!(err.to_string().contains("near"), "{err}");
    // The renderer is still usable afterwards.
    assert!(covered(&gpu.render(&frame(8, 8, Vec::new(), &mesh, ShadingMode::Flat)).expect("render")) > 0);
}

#[test]
fn malformed_meshes_are_skipped() {
    let Some(mut gpu) = common::gpu("malformed") else { return };
    let bad = Arc::new(Mesh {
        positions: vec![Vec3::ZERO; 3],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 7],
        ..Default::default()
    });
    let good = Arc::new(cube(0.5));
    let mut f = frame(16, 16, Vec::new(), &bad, ShadingMode::Phong);
    let r = gpu.render(&f).expect("render");
    assert_eq!(covered(&r), 0);
    assert!(r.linear.iter().all(|c| *c == [0.1, 0.2, 0.3]), "background in the linear buffer");
    f.draws.push(Draw { mesh: good, ..f.draws[0].clone() });
    assert!(covered(&gpu.render(&f).expect("render")) > 0);
}

#[test]
fn odd_sizes_read_back_unpadded_rows() {
    let Some(mut gpu) = common::gpu("odd sizes") else { return };
    let mesh = Arc::new(sphere(1.0, 16, 8));
    let mut cpu = raster_cpu::Renderer::new();
    for (w, h) in [(1, 1), (37, 23), (65, 3), (257, 11)] {
        let f = frame(
            w,
            h,
            vec![Light::directional(Vec3::new(-1.0, -1.0, -1.0), Vec3::ONE, 1.0)],
            &mesh,
            ShadingMode::Flat,
        );
        let g = gpu.render(&f).expect("render");
        let c = cpu.render(&f).expect("cpu");
        assert_eq!(
            (g.rgba8.len(), g.linear.len(), g.depth.len()),
            ((w * h * 4) as usize, (w * h) as usize, (w * h) as usize)
        );
        let close = g
            .rgba8
            .chunks(4)
            .zip(c.rgba8.chunks(4))
            .filter(|(a, b)| a.iter().zip(*b).all(|(x, y)| x.abs_diff(*y) <= 2))
            .count();
        assert!(close as f64 >= 0.99 * (w * h) as f64, "{w}x{h}: {close} of {} pixels match the CPU", w * h);
        // Where both cover a pixel their depths agree; only a few edge pixels (at most 1 %) may
        // be covered by one backend alone.
        let mut one_only = 0;
        for (dg, dc) in g.depth.iter().zip(&c.depth) {
            assert!((0.0..=1.0).contains(dg));
            match (*dg < 1.0, *dc < 1.0) {
                (true, true) => assert!((dg - dc).abs() < 1e-3, "{w}x{h}: depth {dg} vs {dc}"),
                (false, false) => {}
                _ => one_only += 1,
            }
        }
        let allowed = ((w * h) as f64 * 0.01).ceil() as usize;
        assert!(one_only <= allowed, "{w}x{h}: {one_only} pixels covered by one backend only (allowed {allowed})");
    }
}

#[test]
fn back_faces_are_culled_and_mirrors_keep_their_front_faces() {
    let Some(mut gpu) = common::gpu("culling") else { return };
    let mesh = Arc::new(plane(2.0, 1));
    // Facing away from the camera (its normal is −Z after the rotation).
    let away = Mat4::from_rotation_x(-std::f32::consts::FRAC_PI_2);
    let mut f = frame(32, 32, vec![Light::ambient(Vec3::ONE, 1.0)], &mesh, ShadingMode::Flat);
    f.draws[0].transform = away;
    assert!(covered(&gpu.render(&f).expect("render")) > 100, "drawn without culling");
    f.cull_back_faces = true;
    assert_eq!(covered(&gpu.render(&f).expect("render")), 0, "culled");
    // Mirrored: a closed cube keeps its front faces, so culling leaves it whole.
    let cube = Arc::new(cube(0.7));
    let mut f = frame(32, 32, vec![Light::ambient(Vec3::ONE, 1.0)], &cube, ShadingMode::Flat);
    f.cull_back_faces = true;
    f.draws[0].transform = Mat4::from_rotation_y(0.5);
    let plain = covered(&gpu.render(&f).expect("render"));
    f.draws[0].transform = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0)) * Mat4::from_rotation_y(-0.5);
    let mirrored = covered(&gpu.render(&f).expect("render"));
    assert!(plain > 100 && plain.abs_diff(mirrored) <= 4, "plain {plain} vs mirrored {mirrored}");
}

#[test]
fn meshes_are_uploaded_once_and_dropped_with_the_mesh() {
    let Some(mut gpu) = common::gpu("mesh cache") else { return };
    let mesh = Arc::new(cube(0.5));
    let f = frame(8, 8, Vec::new(), &mesh, ShadingMode::Gouraud);
    gpu.render(&f).expect("render");
    gpu.render(&f).expect("render");
    assert_eq!(gpu.meshes_cached(), 1);
    let other = Arc::new(sphere(0.5, 8, 4));
    let f2 = frame(8, 8, Vec::new(), &other, ShadingMode::Gouraud);
    gpu.render(&f2).expect("render");
    assert_eq!(gpu.meshes_cached(), 2);
    drop(f);
    drop(mesh);
    gpu.render(&f2).expect("render");
    assert_eq!(gpu.meshes_cached(), 1, "the dropped mesh's buffers are released");
}

#[test]
fn render_to_view_encodes_like_the_read_back() {
    let Some(mut gpu) = common::gpu("render_to_view") else { return };
    let mesh = Arc::new(sphere(1.0, 24, 12));
    for encoding in [Encoding::Srgb, Encoding::Linear] {
        let mut f =
            frame(48, 40, vec![Light::point(Vec3::new(2.0, 2.0, 3.0), Vec3::ONE, 1.0)], &mesh, ShadingMode::Phong);
        f.output.encoding = encoding;
        let reference = gpu.render(&f).expect("render").rgba8;
        for format in [wgpu::TextureFormat::Rgba8Unorm, wgpu::TextureFormat::Rgba8UnormSrgb] {
            let got = common::render_into(&mut gpu, &f, format);
            let worst = got.iter().zip(&reference).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
            assert!(worst <= 1, "{encoding:?} into {format:?}: worst difference {worst}");
        }
    }
}

#[test]
fn a_lost_device_is_an_error_not_a_panic() {
    let Some(mut gpu) = common::gpu("device lost") else { return };
    let mesh = Arc::new(cube(0.5));
    let f = frame(8, 8, Vec::new(), &mesh, ShadingMode::Flat);
    gpu.render(&f).expect("render");
    gpu.device().destroy();
    let _ = gpu.device().poll(wgpu::PollType::Poll);
    match gpu.render(&f) {
        Err(GpuError::DeviceLost(reason)) => assert!(reason.contains("Destroyed"), "{reason}"),
        other => panic!("expected DeviceLost, got {other:?}"),
    }
}

#[test]
fn the_light_texels_respect_the_texture_size_limit() {
    // Skips like the other GPU tests; the limits below are lowered from the adapter's.
    let Some(probe) = common::gpu("light limit") else { return };
    let mut limits = probe.device().limits();
    drop(probe);
    // Lights beyond the uniform window are texels, six a light and 256 lights a row: a device
    // must hold a row (1,536 texels), and holds as many rows as its largest texture side.
    limits.max_texture_dimension_2d = 1535;
    match Renderer::with_limits(limits.clone()) {
        Err(GpuError::LimitExceeded { what, needed, allowed }) => {
            assert!(what.contains("light texels"), "{what}");
            assert_eq!((needed, allowed), (1536, 1535));
        }
        other => panic!("expected LimitExceeded, got {:?}", other.map(|_| ())),
    }
    limits.max_texture_dimension_2d = 1536;
    let capacity = 1536 * 256u64;
    let mut gpu = Renderer::with_limits(limits).expect("a device with lower limits");
    let tri = Arc::new(Mesh {
        positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 2],
        ..Default::default()
    });
    let ok = frame(8, 8, ring_of_lights(capacity as usize), &tri, ShadingMode::Phong);
    let before = gpu.render(&ok).expect("as many lights as the limit allows");
    match gpu.render(&frame(8, 8, ring_of_lights(capacity as usize + 1), &tri, ShadingMode::Phong)) {
        Err(GpuError::LimitExceeded { what, needed, allowed }) => {
            assert!(what.contains("light"), "{what}");
            assert_eq!((needed, allowed), (capacity + 1, capacity));
        }
        other => panic!("expected LimitExceeded, got {other:?}"),
    }
    assert_eq!(gpu.render(&ok).expect("still usable"), before);
}

#[test]
fn render_into_reuses_the_image_and_draws_what_render_draws() {
    let Some(mut gpu) = common::gpu("render_into") else { return };
    let mesh = Arc::new(sphere(1.0, 16, 8));
    let f = frame(40, 30, ring_of_lights(3), &mesh, ShadingMode::Phong);
    let fresh = gpu.render(&f).expect("render");
    let mut image = Rendered::default();
    gpu.render_into(&f, &mut image).expect("render_into");
    assert_eq!(image, fresh);
    let buffers = |r: &Rendered| (r.rgba8.as_ptr(), r.linear.as_ptr(), r.depth.as_ptr());
    let before = buffers(&image);
    let mut other = frame(40, 30, ring_of_lights(5), &mesh, ShadingMode::Flat);
    other.output.background = Vec3::ONE;
    gpu.render_into(&other, &mut image).expect("render_into");
    assert_eq!(buffers(&image), before, "the same size reuses the same buffers");
    assert_eq!(image, gpu.render(&other).expect("render"));
}

#[test]
fn rgba8_only_frames_read_back_only_rgba8_and_match_the_full_path() {
    let Some(mut gpu) = common::gpu("rgba8 only") else { return };
    let mesh = Arc::new(sphere(1.0, 24, 12));
    let (w, h) = (64u32, 48u32);
    for encoding in [Encoding::Srgb, Encoding::Linear] {
        for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
            let mut full = frame(w, h, ring_of_lights(3), &mesh, mode);
            full.output.encoding = encoding;
            let all = gpu.render(&full).expect("render");
            assert_eq!(gpu.last_read_back(), u64::from(w * h) * (16 + 4));
            let mut lean = full.clone();
            lean.output.extras = Extras::NONE;
            let only = gpu.render(&lean).expect("render");
            assert_eq!(gpu.last_read_back(), u64::from(w * h) * 4, "{encoding:?} {mode:?}: read back more than RGBA8");
            assert!(only.linear.is_empty() && only.depth.is_empty(), "{encoding:?} {mode:?}: extras filled");
            assert_eq!((only.width, only.height, only.rgba8.len()), (w, h, all.rgba8.len()));
            // The 8-bit target encodes in the hardware (sRGB) or rounds (linear) where the full
            // path encodes on the CPU: at most one code apart.
            let worst = all.rgba8.iter().zip(&only.rgba8).map(|(a, b)| a.abs_diff(*b)).max().unwrap_or(0);
            assert!(worst <= 1, "{encoding:?} {mode:?}: RGBA8 differs by {worst} codes from the full path");
            let mut depth_only = full.clone();
            depth_only.output.extras = Extras { linear: false, depth: true };
            let d = gpu.render(&depth_only).expect("render");
            assert_eq!(gpu.last_read_back(), u64::from(w * h) * (4 + 4));
            assert!(d.linear.is_empty());
            assert_eq!((d.depth, d.rgba8), (all.depth.clone(), only.rgba8.clone()));
        }
    }
}
