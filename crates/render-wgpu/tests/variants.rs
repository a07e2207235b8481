//! Specialised pipelines (`ShaderVariant`): each frame's draws get the variant of what its
//! lights and their material use, which renders exactly the pixels of the generic pipeline, and
//! a variant is built once: light counts and positions never pick another.

mod common;

use common::meshes::{plane, sphere};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Cone, Light, LightingOptions, Specular, Viewer};
use material::{Camera, Draw, Encoding, Extras, Frame, Material, Output, ShadingMode};
use render_wgpu::{Renderer, ShaderVariant};
use std::sync::Arc;

fn shiny() -> Material {
    Material::new(Vec3::splat(0.2), Vec3::new(0.8, 0.6, 0.5), Vec3::splat(0.6), Vec3::ZERO, 40.0).expect("material")
}

/// A floor and three spheres (Phong, Gouraud, flat) lit by `lights`.
fn frame(lights: Vec<Light>, material: Material) -> Frame {
    let floor = Arc::new(plane(12.0, 8));
    let ball = Arc::new(sphere(1.0, 32, 16));
    let draw = |mesh: &Arc<material::Mesh>, at: Vec3, shading| Draw {
        mesh: mesh.clone(),
        transform: Mat4::from_translation(at),
        material,
        shading,
        textures: material::Textures::NONE,
    };
    Frame {
        camera: Camera { eye: Vec3::new(0.0, 4.0, 8.0), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() },
        output: Output {
            width: 96,
            height: 72,
            background: Vec3::new(0.05, 0.05, 0.1),
            encoding: Encoding::Srgb,
            extras: Extras::ALL,
        },
        lights,
        draws: vec![
            draw(&floor, Vec3::ZERO, ShadingMode::Phong),
            draw(&ball, Vec3::new(-2.2, 1.0, 0.0), ShadingMode::Phong),
            draw(&ball, Vec3::new(0.0, 1.0, -1.0), ShadingMode::Gouraud),
            draw(&ball, Vec3::new(2.2, 1.0, 0.0), ShadingMode::Flat),
        ],
        ..Frame::default()
    }
}

fn sun() -> Light {
    Light::directional(Vec3::new(-0.4, -1.0, -0.3), Vec3::new(1.0, 0.9, 0.8), 0.8)
}

fn lamp(at: Vec3) -> Light {
    Light::point(at, Vec3::new(0.6, 0.7, 1.0), 1.0).with_attenuation(Attenuation::Classic {
        constant: 1.0,
        linear: 0.1,
        quadratic: 0.05,
    })
}

fn torch() -> Light {
    Light::spot(Vec3::new(1.0, 4.0, 2.0), Vec3::new(-0.2, -1.0, -0.4), Vec3::new(1.0, 0.6, 0.3), 1.5)
        .with_cone(Cone::Classic { cutoff_deg: 35.0, exponent: 6.0 })
}

fn soft_spot() -> Light {
    Light::spot(Vec3::new(-2.0, 3.0, 1.0), Vec3::new(0.3, -1.0, -0.2), Vec3::ONE, 4.0)
        .with_cone(Cone::Smooth { inner_deg: 15.0, outer_deg: 40.0 })
        .with_attenuation(Attenuation::Range { range: 9.0 })
}

/// The frames of the comparison, each leaving different code unused.
fn cases() -> Vec<(&'static str, Frame)> {
    let matte = shiny().with_specular(Vec3::ZERO).expect("material");
    let ambient = Light::ambient(Vec3::new(0.1, 0.08, 0.06), 1.0);
    let coloured = sun().with_colors(Vec3::splat(0.05), Vec3::splat(0.6), Vec3::ZERO);
    let mut cases = vec![
        ("directional only", frame(vec![sun(), Light::directional(Vec3::X, Vec3::splat(0.3), 1.0)], shiny())),
        ("classic point lights", frame(vec![lamp(Vec3::new(0.0, 3.0, 2.0)), lamp(Vec3::new(3.0, 1.0, 1.0))], shiny())),
        ("classic spot", frame(vec![torch()], shiny())),
        ("ranged smooth spot (culled per tile)", frame(vec![soft_spot(), sun()], shiny())),
        ("ambient only", frame(vec![ambient], shiny())),
        ("no specular material", frame(vec![sun(), lamp(Vec3::new(0.0, 3.0, 2.0))], matte)),
        ("lights without specular, with ambient", frame(vec![coloured], shiny())),
        ("every kind", frame(vec![ambient, sun(), lamp(Vec3::new(0.0, 3.0, 2.0)), torch(), soft_spot()], shiny())),
    ];
    let options = |specular, viewer, two_sided| LightingOptions { specular, viewer, two_sided, ..Default::default() };
    for (name, o) in [
        ("Phong specular, infinite viewer", options(Specular::Phong, Viewer::Infinite, false)),
        ("two-sided", options(Specular::Blinn, Viewer::Local, true)),
    ] {
        let mut f = frame(vec![sun(), torch()], shiny());
        f.lighting = o;
        f.cull_back_faces = false;
        cases.push((name, f));
    }
    cases
}

fn render(gpu: &mut Renderer, frame: &Frame, specialise: bool) -> material::Rendered {
    gpu.set_specialisation(specialise);
    gpu.render(frame).expect("render")
}

#[test]
fn specialised_pipelines_render_the_generic_pixels() {
    let Some(mut gpu) = common::gpu("specialised_pipelines_render_the_generic_pixels") else { return };
    for (name, f) in cases() {
        let generic = render(&mut gpu, &f, false);
        assert!(gpu.last_variants().iter().all(|v| *v == ShaderVariant::GENERIC), "{name}: generic");
        let special = render(&mut gpu, &f, true);
        assert!(gpu.last_variants().iter().all(|v| *v != ShaderVariant::GENERIC), "{name}: not specialised");
        let lit = special.rgba8.chunks_exact(4).filter(|p| p[0] > 30 || p[1] > 30 || p[2] > 30).count();
        assert!(lit * 4 > special.rgba8.len() / 4, "{name}: too dark to compare ({lit} lit)");
        let differ = |a: &[f32], b: &[f32]| a.iter().zip(b).filter(|(x, y)| x.to_bits() != y.to_bits()).count();
        let linear: Vec<f32> = special.linear.iter().flatten().copied().collect();
        let linear_generic: Vec<f32> = generic.linear.iter().flatten().copied().collect();
        assert_eq!(linear.len(), linear_generic.len(), "{name}: sizes");
        let n = differ(&linear, &linear_generic);
        assert_eq!(n, 0, "{name}: a specialised pipeline changed {n} linear channels");
        let n = special.rgba8.iter().zip(&generic.rgba8).filter(|(a, b)| a != b).count();
        assert_eq!(n, 0, "{name}: a specialised pipeline changed {n} RGBA8 channels");
        assert_eq!(differ(&special.depth, &generic.depth), 0, "{name}: depth");
    }
}

#[test]
fn each_frame_gets_the_variant_of_what_it_uses() {
    let Some(mut gpu) = common::gpu("each_frame_gets_the_variant_of_what_it_uses") else { return };
    let f = frame(vec![sun()], shiny());
    gpu.render(&f).expect("render");
    let v = gpu.last_variants()[0];
    assert!(v.directional && !v.point && !v.spot && !v.ambient_kind, "{v:?}");
    assert!(!v.classic_falloff && !v.range_falloff && !v.no_falloff && !v.classic_cone && !v.smooth_cone, "{v:?}");
    assert!(v.specular && v.diffuse && !v.light_ambient && !v.tiled, "{v:?}");
    assert_eq!((v.specular_model, v.viewer, v.two_sided), (Some(Specular::Blinn), Some(Viewer::Local), false));
    // A draw without specular colour gets a variant without specular code, beside one with.
    let mut mixed = frame(vec![sun()], shiny());
    mixed.draws[1].material = shiny().with_specular(Vec3::ZERO).expect("material");
    gpu.render(&mixed).expect("render");
    let vs = gpu.last_variants();
    assert!(vs[0].specular && !vs[1].specular && vs[2].specular, "{vs:?}");
    // Ranged lights are culled per tile: the Phong path reads the lists.
    gpu.render(&frame(vec![soft_spot()], shiny())).expect("render");
    let v = gpu.last_variants()[0];
    assert!(v.tiled && v.spot && v.smooth_cone && v.range_falloff && !v.classic_cone && !v.point, "{v:?}");
}

#[test]
fn light_counts_and_positions_build_no_new_pipeline() {
    let Some(mut gpu) = common::gpu("light_counts_and_positions_build_no_new_pipeline") else { return };
    gpu.render(&frame(vec![lamp(Vec3::new(0.0, 3.0, 2.0))], shiny())).expect("render");
    let built = gpu.pipelines_built();
    for n in [2usize, 5, 17, 64] {
        let lamps = (0..n).map(|i| lamp(Vec3::new(i as f32 * 0.3 - 3.0, 2.0 + (i % 3) as f32, 2.0))).collect();
        gpu.render(&frame(lamps, shiny())).expect("render");
        assert_eq!(gpu.pipelines_built(), built, "{n} lamps built a pipeline");
    }
    // A new light kind does build one (then never again).
    gpu.render(&frame(vec![lamp(Vec3::Y), torch()], shiny())).expect("render");
    let with_spot = gpu.pipelines_built();
    assert!(with_spot > built);
    gpu.render(&frame(vec![lamp(Vec3::X), torch(), torch()], shiny())).expect("render");
    assert_eq!(gpu.pipelines_built(), with_spot);
}

#[test]
fn each_output_mode_compiles_only_its_encoding_and_keeps_the_pixels() {
    use render_wgpu::raw::OutputMode;
    use render_wgpu::wgpu::TextureFormat;
    let Some(mut gpu) = common::gpu("each_output_mode_compiles_only_its_encoding_and_keeps_the_pixels") else {
        return;
    };
    // Overbright lights, so that clamping matters.
    let lights = vec![lamp(Vec3::new(0.0, 3.0, 2.0)), sun(), sun()];
    let mut f = frame(lights, shiny());
    // The float read-back target: raw colours, encoded on the CPU.
    let generic = render(&mut gpu, &f, false);
    assert!(gpu.last_variants().iter().all(|v| v.output.is_none()), "generic reads the frame's mode");
    let special = render(&mut gpu, &f, true);
    assert!(gpu.last_variants().iter().all(|v| v.output == Some(OutputMode::Raw)), "{:?}", gpu.last_variants());
    assert_eq!(special.rgba8, generic.rgba8, "raw output");
    // Caller-owned 8-bit targets (as a window's): each pairing of encoding and format.
    f.output.extras = Extras::NONE;
    for (encoding, format, mode) in [
        (Encoding::Srgb, TextureFormat::Rgba8Unorm, OutputMode::Srgb),
        (Encoding::Srgb, TextureFormat::Rgba8UnormSrgb, OutputMode::Clamp),
        (Encoding::Linear, TextureFormat::Rgba8Unorm, OutputMode::Clamp),
        (Encoding::Linear, TextureFormat::Rgba8UnormSrgb, OutputMode::ClampDecode),
    ] {
        f.output.encoding = encoding;
        gpu.set_specialisation(false);
        let generic = common::render_into(&mut gpu, &f, format);
        assert!(gpu.last_variants().iter().all(|v| v.output.is_none()), "{mode:?}: generic");
        gpu.set_specialisation(true);
        let special = common::render_into(&mut gpu, &f, format);
        assert!(gpu.last_variants().iter().all(|v| v.output == Some(mode)), "{mode:?}: {:?}", gpu.last_variants());
        let n = special.iter().zip(&generic).filter(|(a, b)| a != b).count();
        assert_eq!(n, 0, "{mode:?}: the specialised output changed {n} channels");
        let saturated = special.iter().filter(|&&c| c == 255).count();
        assert!(saturated > 100, "{mode:?}: only {saturated} saturated channels: clamping is not exercised");
    }
}
