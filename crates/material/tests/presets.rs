//! The classic preset table: every name of the issue present, every preset valid, values as
//! published (every row checked against the table).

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
// The digits are the table's, cited verbatim (some exceed f32 precision).
#[allow(clippy::excessive_precision)]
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
    // The rest of the table, row by row as published.
    check("jade", [0.135, 0.2225, 0.1575], [0.54, 0.89, 0.63], [0.316228; 3], 0.1);
    check("obsidian", [0.05375, 0.05, 0.06625], [0.18275, 0.17, 0.22525], [0.332741, 0.328634, 0.346435], 0.3);
    check("ruby", [0.1745, 0.01175, 0.01175], [0.61424, 0.04136, 0.04136], [0.727811, 0.626959, 0.626959], 0.6);
    check("turquoise", [0.1, 0.18725, 0.1745], [0.396, 0.74151, 0.69102], [0.297254, 0.30829, 0.306678], 0.1);
    check("bronze", [0.2125, 0.1275, 0.054], [0.714, 0.4284, 0.18144], [0.393548, 0.271906, 0.166721], 0.2);
    check("copper", [0.19125, 0.0735, 0.0225], [0.7038, 0.27048, 0.0828], [0.256777, 0.137622, 0.086014], 0.1);
    check("silver", [0.19225; 3], [0.50754; 3], [0.508273; 3], 0.4);
    check("black_plastic", [0.0; 3], [0.01; 3], [0.5; 3], 0.25);
    check("cyan_plastic", [0.0, 0.1, 0.06], [0.0, 0.50980392, 0.50980392], [0.50196078; 3], 0.25);
    check("green_plastic", [0.0; 3], [0.1, 0.35, 0.1], [0.45, 0.55, 0.45], 0.25);
    check("white_plastic", [0.0; 3], [0.55; 3], [0.7; 3], 0.25);
    check("yellow_plastic", [0.0; 3], [0.5, 0.5, 0.0], [0.6, 0.6, 0.5], 0.25);
    check("black_rubber", [0.02; 3], [0.01; 3], [0.4; 3], 0.078125);
    check("cyan_rubber", [0.0, 0.05, 0.05], [0.4, 0.5, 0.5], [0.04, 0.7, 0.7], 0.078125);
    check("green_rubber", [0.0, 0.05, 0.0], [0.4, 0.5, 0.4], [0.04, 0.7, 0.04], 0.078125);
    check("red_rubber", [0.05, 0.0, 0.0], [0.5, 0.4, 0.4], [0.7, 0.04, 0.04], 0.078125);
    check("white_rubber", [0.05; 3], [0.5; 3], [0.7; 3], 0.078125);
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
