//! The classic preset table: every name of the issue present, every preset valid, values as
//! published (spot checks against the table).

use glam::Vec3;
use material::{Material, preset_names};

const REQUIRED: [&str; 24] = [
    "brass",
    "bronze",
    "chrome",
    "copper",
    "gold",
    "silver",
    "emerald",
    "jade",
    "obsidian",
    "pearl",
    "ruby",
    "turquoise",
    "black_plastic",
    "cyan_plastic",
    "green_plastic",
    "red_plastic",
    "white_plastic",
    "yellow_plastic",
    "black_rubber",
    "cyan_rubber",
    "green_rubber",
    "red_rubber",
    "white_rubber",
    "yellow_rubber",
];

#[test]
fn every_required_preset_exists_and_is_valid() {
    let names: Vec<&str> = preset_names().collect();
    for n in REQUIRED {
        assert!(names.contains(&n), "missing preset {n}");
    }
    assert_eq!(names.len(), REQUIRED.len(), "{names:?}");
    for n in names {
        let m = Material::preset(n).unwrap_or_else(|| panic!("{n} listed but not found"));
        // Re-validating the preset's colours through the public constructor must succeed.
        let again = Material::from_surface(*m.surface()).unwrap_or_else(|e| panic!("{n}: {e}"));
        assert_eq!(again, m);
        assert_eq!(m.emissive(), Vec3::ZERO, "{n}");
        assert!(m.shininess() > 0.0 && m.shininess() <= 128.0, "{n}: {}", m.shininess());
        for c in [m.ambient(), m.diffuse(), m.specular()] {
            assert!(c.max_element() <= 1.0, "{n}: {c}");
        }
    }
}

#[test]
fn values_match_the_published_table() {
    let check = |name: &str, a: [f32; 3], d: [f32; 3], s: [f32; 3], frac: f32| {
        let m = Material::preset(name).expect("preset");
        assert_eq!(m.ambient(), Vec3::from(a), "{name} ambient");
        assert_eq!(m.diffuse(), Vec3::from(d), "{name} diffuse");
        assert_eq!(m.specular(), Vec3::from(s), "{name} specular");
        assert_eq!(m.shininess(), frac * 128.0, "{name} shininess");
    };
    check(
        "brass",
        [0.329412, 0.223529, 0.027451],
        [0.780392, 0.568627, 0.113725],
        [0.992157, 0.941176, 0.807843],
        0.21794872,
    );
    check("gold", [0.24725, 0.1995, 0.0745], [0.75164, 0.60648, 0.22648], [0.628281, 0.555802, 0.366065], 0.4);
    check("chrome", [0.25; 3], [0.4; 3], [0.774597; 3], 0.6);
    check("emerald", [0.0215, 0.1745, 0.0215], [0.07568, 0.61424, 0.07568], [0.633, 0.727811, 0.633], 0.6);
    check("pearl", [0.25, 0.20725, 0.20725], [1.0, 0.829, 0.829], [0.296648; 3], 0.088);
    check("red_plastic", [0.0; 3], [0.5, 0.0, 0.0], [0.7, 0.6, 0.6], 0.25);
    check("yellow_rubber", [0.05, 0.05, 0.0], [0.5, 0.5, 0.4], [0.7, 0.7, 0.04], 0.078125);
}

#[test]
fn lookup_is_forgiving_about_case_and_separators() {
    let a = Material::preset("red_plastic").expect("preset");
    for n in ["Red Plastic", "red-plastic", " RED_PLASTIC "] {
        assert_eq!(Material::preset(n), Some(a), "{n}");
    }
    assert_eq!(Material::preset("unobtainium"), None);
    assert_eq!(Material::preset(""), None);
}
