//! Material validation: every invalid value is an error naming its field and the reason.

use glam::Vec3;
use lighting_math::Surface;
use material::{Material, MaterialError, MetallicRoughness};

fn err(r: Result<Material, MaterialError>) -> MaterialError {
    r.expect_err("invalid input must be rejected")
}

#[test]
fn each_colour_field_is_named() {
    let ok = Vec3::splat(0.5);
    let bad = [Vec3::new(-0.1, 0.0, 0.0), Vec3::new(0.0, f32::NAN, 0.0), Vec3::new(0.0, 0.0, f32::INFINITY)];
    for (i, b) in bad.iter().enumerate() {
        let reason = if i == 0 { "negative" } else { "not finite" };
        let cases = [
            ("ambient", Material::new(*b, ok, ok, ok, 8.0)),
            ("diffuse", Material::new(ok, *b, ok, ok, 8.0)),
            ("specular", Material::new(ok, ok, *b, ok, 8.0)),
            ("emissive", Material::new(ok, ok, ok, *b, 8.0)),
        ];
        for (field, r) in cases {
            let e = err(r);
            assert_eq!(e.field, field);
            assert!(e.reason.contains(reason), "{e}");
            let msg = e.to_string();
            assert!(msg.contains(field) && msg.contains(reason), "{msg}");
        }
    }
}

#[test]
fn shininess_is_finite_and_non_negative() {
    let m = Material::default();
    for s in [-1.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let e = err(m.with_shininess(s));
        assert_eq!(e.field, "shininess", "{s}");
        assert!(e.to_string().contains("finite and ≥ 0"), "{e}");
    }
    // Any finite σ ≥ 0 is valid, not only OpenGL's 0..128.
    for s in [0.0, 1e-3, 128.0, 1e6, f32::MAX] {
        assert_eq!(m.with_shininess(s).expect("valid").shininess(), s);
    }
}

#[test]
fn with_methods_validate_and_replace_one_field() {
    let m = Material::default();
    let c = Vec3::new(0.1, 0.2, 0.3);
    assert_eq!(m.with_ambient(c).expect("valid").ambient(), c);
    assert_eq!(m.with_diffuse(c).expect("valid").diffuse(), c);
    assert_eq!(m.with_specular(c).expect("valid").specular(), c);
    assert_eq!(m.with_emissive(c).expect("valid").emissive(), c);
    let d = m.with_diffuse(c).expect("valid");
    assert_eq!((d.ambient(), d.specular(), d.shininess()), (m.ambient(), m.specular(), m.shininess()));
    assert_eq!(err(m.with_emissive(-c)).field, "emissive");
    assert_eq!(err(m.with_specular(Vec3::splat(f32::NAN))).field, "specular");
    // The default is the scene-file default.
    assert_eq!(*m.surface(), Surface::default());
    assert_eq!(
        (m.diffuse(), m.ambient(), m.specular(), m.shininess()),
        (Vec3::splat(0.8), Vec3::splat(0.8), Vec3::ZERO, 32.0)
    );
}

#[test]
fn the_first_invalid_field_is_reported() {
    let s =
        Surface { ambient: Vec3::splat(-1.0), diffuse: Vec3::splat(f32::NAN), shininess: -2.0, ..Surface::default() };
    assert_eq!(err(Material::from_surface(s)).field, "ambient");
    let s = Surface { diffuse: Vec3::splat(f32::NAN), shininess: -2.0, ..Surface::default() };
    assert_eq!(err(Material::from_surface(s)).field, "diffuse");
}

#[test]
fn metallic_roughness_errors_name_the_gltf_field() {
    let ok = MetallicRoughness::default();
    let cases = [
        (MetallicRoughness { base_color: Vec3::new(1.5, 0.0, 0.0), ..ok }, "baseColorFactor"),
        (MetallicRoughness { base_color: Vec3::new(0.0, -0.1, 0.0), ..ok }, "baseColorFactor"),
        (MetallicRoughness { base_color: Vec3::new(0.0, 0.0, f32::NAN), ..ok }, "baseColorFactor"),
        (MetallicRoughness { metallic: 1.1, ..ok }, "metallicFactor"),
        (MetallicRoughness { metallic: f32::NAN, ..ok }, "metallicFactor"),
        (MetallicRoughness { roughness: -0.5, ..ok }, "roughnessFactor"),
        (MetallicRoughness { roughness: f32::INFINITY, ..ok }, "roughnessFactor"),
        (MetallicRoughness { emissive: Vec3::new(-1.0, 0.0, 0.0), ..ok }, "emissiveFactor"),
        (MetallicRoughness { emissive: Vec3::new(f32::INFINITY, 0.0, 0.0), ..ok }, "emissiveFactor"),
    ];
    for (mr, field) in cases {
        let e = err(Material::from_metallic_roughness(&mr));
        assert_eq!(e.field, field, "{mr:?}");
        assert!(e.to_string().contains(field));
    }
    // Emission above 1 (KHR_materials_emissive_strength) is fine.
    assert!(Material::from_metallic_roughness(&MetallicRoughness { emissive: Vec3::splat(5.0), ..ok }).is_ok());
}
