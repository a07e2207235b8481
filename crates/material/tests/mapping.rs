//! The glTF metallic-roughness mapping, field by field.

use glam::Vec3;
use material::{Material, MetallicRoughness, blinn_shininess_from_roughness};

fn map(base_color: Vec3, metallic: f32, roughness: f32, emissive: Vec3) -> Material {
    Material::from_metallic_roughness(&MetallicRoughness { base_color, metallic, roughness, emissive }).expect("valid")
}

#[test]
fn dielectric_metal_and_between() {
    let c = Vec3::new(0.9, 0.5, 0.1);
    let d = map(c, 0.0, 0.5, Vec3::ZERO);
    assert_eq!((d.diffuse(), d.ambient(), d.specular()), (c, c, Vec3::splat(0.04)));
    let m = map(c, 1.0, 0.5, Vec3::ZERO);
    // A metal: no diffuse, and ambient light shows its colour.
    assert_eq!((m.diffuse(), m.ambient(), m.specular()), (Vec3::ZERO, c, c));
    let h = map(c, 0.25, 0.5, Vec3::ZERO);
    assert!((h.diffuse() - c * 0.75).abs().max_element() < 1e-7);
    assert!((h.specular() - (Vec3::splat(0.04 * 0.75) + c * 0.25)).abs().max_element() < 1e-7);
    assert_eq!(h.ambient(), c);
    for mat in [d, m, h] {
        assert_eq!(mat.shininess(), blinn_shininess_from_roughness(0.5));
    }
}

#[test]
fn emissive_passes_through_and_roughness_sets_shininess() {
    let e = Vec3::new(2.0, 1.0, 0.0);
    assert_eq!(map(Vec3::ONE, 0.0, 1.0, e).emissive(), e);
    let smooth = map(Vec3::ONE, 0.0, 0.1, Vec3::ZERO).shininess();
    let rough = map(Vec3::ONE, 0.0, 0.6, Vec3::ZERO).shininess();
    assert!(smooth > 100.0 * rough, "{smooth} vs {rough}");
    // The glTF defaults: white, fully metallic, fully rough.
    let def = Material::from_metallic_roughness(&MetallicRoughness::default()).expect("valid");
    assert_eq!((def.diffuse(), def.specular(), def.shininess()), (Vec3::ZERO, Vec3::ONE, 0.0));
}
