//! The scene-file format: every field, default and error.

use glam::{Quat, Vec3};
use lighting_math::{Attenuation, Cone, LightKind, LightingOptions, Specular, TermSet, Viewer};
use material::{Camera, Encoding, Material, Output, ShadingMode};
use scene::{ErrorKind, Scene, SceneFile, parse_scene};
use std::path::{Path, PathBuf};

const FILE: &str = "/scenes/test.toml";

fn parse(text: &str) -> SceneFile {
    parse_scene(text, Path::new(FILE)).unwrap_or_else(|e| panic!("{e}"))
}

/// Asserts that `text` fails on `field` with a reason containing `reason`, naming the file.
fn fails(text: &str, field: &str, reason: &str) {
    let e = parse_scene(text, Path::new(FILE)).expect_err(text);
    assert_eq!(e.kind, ErrorKind::Field, "{e}");
    assert_eq!(e.place, field, "{e}");
    assert!(e.reason.contains(reason), "`{e}` lacks `{reason}`");
    assert!(e.to_string().starts_with(FILE), "{e}");
    // Every field error also names its line and column.
    assert!(e.location.is_some(), "{e} has no line and column");
}

/// `(line, column)` of a field error in `text`.
fn location_of(text: &str) -> (usize, usize) {
    let e = parse_scene(text, Path::new(FILE)).expect_err(text);
    let at = e.location.unwrap_or_else(|| panic!("{e} has no location"));
    assert!(e.to_string().starts_with(&format!("{FILE}:{}:{}: ", at.line, at.column)), "{e}");
    (at.line, at.column)
}

#[test]
fn field_errors_give_the_line_and_column_of_the_value() {
    let two_lights = "[[light]]\ntype = \"point\"\nposition = [0, 1, 0]\n\n[[light]]\ntype = \"point\"\n";
    // A wrong value: at the value, in the second element of an array of tables.
    assert_eq!(location_of(&format!("{two_lights}position = [0, \"x\", 0]\n")), (7, 12));
    // An unknown field: at its key.
    assert_eq!(location_of(&format!("{two_lights}position = [0, 1, 0]\n  glow = 2\n")), (8, 3));
    // A missing required field: at the table that lacks it.
    let e = parse_scene(two_lights, Path::new(FILE)).unwrap_err();
    assert_eq!((e.place.as_str(), e.location.map(|l| (l.line, l.column))), ("light[1].position", Some((5, 1))));
    // Nested tables, and columns counted in characters (not bytes).
    let nested = "[[object]]\nmesh = \"a.gltf\" # é\n[object.material]\nname = \"é\"; shininess = -1\n";
    assert!(parse_scene(nested, Path::new(FILE)).is_err());
    assert_eq!(location_of("[[object]]\nmesh = \"a.gltf\"\n[object.material]\n\"é\" = 1\n"), (4, 1));
    assert_eq!(location_of("[output]\nbackground = [\"é\", 1, 2]\n"), (2, 14));
    assert_eq!(location_of("[output]\nwidth = 1\n  height = -3 # é\n"), (3, 12));
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

#[test]
fn an_empty_file_has_every_default() {
    let s = parse("");
    assert_eq!(s.camera, None);
    assert_eq!(
        s.output,
        Output {
            width: 640,
            height: 480,
            background: Vec3::ZERO,
            encoding: Encoding::Srgb,
            extras: Default::default()
        }
    );
    assert_eq!(s.lighting, LightingOptions::default());
    assert_eq!(s.lighting.specular, Specular::Blinn);
    assert_eq!(s.lighting.viewer, Viewer::Local);
    assert!(!s.lighting.two_sided && !s.cull_back_faces);
    assert_eq!(s.shading, ShadingMode::Phong);
    assert!(s.lights.is_empty() && s.objects.is_empty());
}

#[test]
fn camera_fields_and_defaults() {
    let s = parse("[camera]\neye = [1, 2, 3]");
    assert_eq!(s.camera, Some(Camera { eye: Vec3::new(1.0, 2.0, 3.0), ..Camera::default() }));
    let s =
        parse("[camera]\neye = [1, 2, 3]\ntarget = [0, 1, 0]\nup = [0, 0, 1]\nfov_y_deg = 60.5\nnear = 0.5\nfar = 20");
    let c = s.camera.unwrap();
    assert_eq!((c.target, c.up, c.fov_y_deg, c.near, c.far), (Vec3::Y, Vec3::Z, 60.5, 0.5, 20.0));
    fails("[camera]\ntarget = [0, 0, 0]", "camera.eye", "required");
    fails("[camera]\neye = [0, 0, 0]", "camera.target", "equals eye");
    fails("[camera]\neye = [0, 0, 5]\nfov_y_deg = 0", "camera.fov_y_deg", "not in (0, 180)");
    fails("[camera]\neye = [0, 0, 5]\nfov_y_deg = 180", "camera.fov_y_deg", "not in (0, 180)");
    fails("[camera]\neye = [0, 0, 5]\nnear = 0", "camera.near", "> 0");
    fails("[camera]\neye = [0, 0, 5]\nnear = 2\nfar = 1", "camera.far", "greater than near");
    fails("[camera]\neye = [0, 0, 5]\nup = [0, 0, 0]", "camera.up", "zero");
    fails("[camera]\neye = [0, 0]", "camera.eye", "found 2 elements");
    fails("[camera]\neye = [0, 0, \"x\"]", "camera.eye", "expected a number, found a string");
    fails("[camera]\neye = [0, 0, nan]", "camera.eye", "not a finite number");
    fails("[camera]\neye = [0, 0, 1e300]", "camera.eye", "not a finite number");
    fails("[camera]\neye = [0, 0, 5]\nfov = 3", "camera.fov", "unknown field");
    fails("camera = 3", "camera", "expected a table, found an integer");
}

#[test]
fn output_fields() {
    let s = parse("[output]\nwidth = 320\nheight = 200\nbackground = [0.1, 0.2, 0.3]\nencoding = \"linear\"");
    assert_eq!(
        s.output,
        Output {
            width: 320,
            height: 200,
            background: Vec3::new(0.1, 0.2, 0.3),
            encoding: Encoding::Linear,
            extras: Default::default()
        }
    );
    fails("[output]\nwidth = 0", "output.width", "at least 1");
    fails("[output]\nheight = -4", "output.height", "not in 0..=16384");
    fails("[output]\nwidth = 100000", "output.width", "not in 0..=16384");
    fails("[output]\nwidth = 320.0", "output.width", "expected an integer, found a float");
    fails("[output]\nencoding = \"gamma\"", "output.encoding", "\"srgb\", \"linear\"");
    fails("[output]\nbackground = [0, -1, 0]", "output.background", "negative");
}

#[test]
fn shading_fields() {
    let s = parse(
        "[shading]\nmode = \"gouraud\"\nspecular = \"phong\"\nviewer = \"infinite\"\ntwo_sided = true\ncull_back_faces = true\nglobal_ambient = [0.1, 0.1, 0.2]",
    );
    assert_eq!(s.shading, ShadingMode::Gouraud);
    assert_eq!(
        (s.lighting.specular, s.lighting.viewer, s.lighting.two_sided),
        (Specular::Phong, Viewer::Infinite, true)
    );
    assert!(s.cull_back_faces);
    assert_eq!(s.lighting.global_ambient, Vec3::new(0.1, 0.1, 0.2));
    assert_eq!(parse("[shading]\nmode = \"flat\"").shading, ShadingMode::Flat);
    fails("[shading]\nmode = \"toon\"", "shading.mode", "is not one of");
    fails("[shading]\ntwo_sided = 1", "shading.two_sided", "expected true or false");
    fails("[shading]\nviewer = \"near\"", "shading.viewer", "\"local\", \"infinite\"");
    assert_eq!(s.lighting.terms, TermSet::ALL, "every term by default");
    let t = parse("[shading]\nterms = [\"specular\", \"ambient\"]").lighting.terms;
    assert_eq!(t, TermSet { ambient: true, diffuse: false, specular: true, emissive: false });
    assert_eq!(parse("[shading]\nterms = []").lighting.terms, TermSet::NONE);
    fails("[shading]\nterms = [\"glow\"]", "shading.terms", "\"glow\" is not one of \"ambient\", \"diffuse\"");
    fails("[shading]\nterms = \"diffuse\"", "shading.terms", "expected an array of strings, found a string");
    fails("[shading]\nterms = [1]", "shading.terms", "expected an array of strings, found an integer in it");
}

#[test]
fn light_shorthand_and_separate_colours() {
    let s = parse("[[light]]\ntype = \"point\"\nposition = [1, 2, 3]\ncolor = [1, 0.5, 0]\nintensity = 2");
    let l = s.lights[0];
    assert_eq!((l.ambient, l.diffuse, l.specular), (Vec3::ZERO, Vec3::new(2.0, 1.0, 0.0), Vec3::new(2.0, 1.0, 0.0)));
    assert_eq!(
        l.kind,
        LightKind::Point {
            position: Vec3::new(1.0, 2.0, 3.0),
            attenuation: Attenuation::Classic { constant: 1.0, linear: 0.0, quadratic: 0.0 }
        }
    );
    let s = parse("[[light]]\ntype = \"ambient\"\ncolor = [0.5, 0.5, 0.5]\nintensity = 0.5");
    assert_eq!((s.lights[0].ambient, s.lights[0].diffuse), (Vec3::splat(0.25), Vec3::ZERO));
    let s = parse("[[light]]\ntype = \"directional\"\nspecular = [0.1, 0.2, 0.3]\nambient = [0.01, 0, 0]");
    let l = s.lights[0];
    assert_eq!(l.kind, LightKind::Directional { direction: Vec3::NEG_Y });
    assert_eq!((l.ambient, l.diffuse, l.specular), (Vec3::new(0.01, 0.0, 0.0), Vec3::ONE, Vec3::new(0.1, 0.2, 0.3)));
    let s = parse("[[light]]\ntype = \"directional\"\ndirection = [0, 0, -2]\ndiffuse = [0, 1, 0]");
    assert_eq!(s.lights[0].kind, LightKind::Directional { direction: Vec3::NEG_Z });
    assert_eq!(s.lights[0].diffuse, Vec3::Y);
}

#[test]
fn light_attenuation_and_range() {
    let s = parse("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [0, 0.5, 0.25]");
    assert!(matches!(
        s.lights[0].kind,
        LightKind::Point { attenuation: Attenuation::Classic { constant: 0.0, linear: 0.5, quadratic: 0.25 }, .. }
    ));
    let s = parse("[[light]]\ntype = \"spot\"\nposition = [0, 0, 0]\nrange = 7.5");
    assert_eq!(s.lights[0].range(), Some(7.5));
    fails("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nrange = 0", "light[0].range", "> 0");
    fails(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [0, 0, 0]",
        "light[0].attenuation",
        "all three",
    );
    fails("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nattenuation = [1, -1, 0]", "light[0].attenuation", "≥ 0");
    fails(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nrange = 3\nattenuation = [1, 0, 0]",
        "light[0].range",
        "exclusive",
    );
    fails("[[light]]\ntype = \"directional\"\nrange = 3", "light[0].range", "does not apply to directional");
    fails("[[light]]\ntype = \"ambient\"\nposition = [0, 0, 0]", "light[0].position", "does not apply to ambient");
    fails(
        "[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\ndirection = [0, -1, 0]",
        "light[0].direction",
        "does not apply to point",
    );
}

#[test]
fn spot_cones() {
    let spot =
        |extra: &str| parse(&format!("[[light]]\ntype = \"spot\"\nposition = [0, 5, 0]\n{extra}")).lights[0].kind;
    let LightKind::Spot { direction, cone, .. } = spot("") else { panic!() };
    assert_eq!((direction, cone), (Vec3::NEG_Y, Cone::Classic { cutoff_deg: 45.0, exponent: 0.0 }));
    let LightKind::Spot { cone, .. } = spot("cutoff_deg = 30\nexponent = 4") else { panic!() };
    assert_eq!(cone, Cone::Classic { cutoff_deg: 30.0, exponent: 4.0 });
    let LightKind::Spot { cone, .. } = spot("inner_deg = 10\nouter_deg = 20") else { panic!() };
    assert_eq!(cone, Cone::Smooth { inner_deg: 10.0, outer_deg: 20.0 });
    let LightKind::Spot { cone, .. } = spot("outer_deg = 30") else { panic!() };
    assert_eq!(cone, Cone::Smooth { inner_deg: 0.0, outer_deg: 30.0 });
    let base = "[[light]]\ntype = \"spot\"\nposition = [0, 5, 0]\n";
    fails(&format!("{base}cutoff_deg = 91"), "light[0].cutoff_deg", "[0, 90]");
    fails(&format!("{base}exponent = -1"), "light[0].exponent", "≥ 0");
    fails(&format!("{base}inner_deg = 30\nouter_deg = 20"), "light[0].inner_deg", "greater than outer_deg");
    fails(&format!("{base}exponent = 2\ninner_deg = 5"), "light[0].inner_deg", "cannot be mixed");
    fails(&format!("{base}direction = [0, 0, 0]"), "light[0].direction", "zero vector");
    fails(
        "[[light]]\ntype = \"point\"\ncutoff_deg = 30\nposition = [0, 0, 0]",
        "light[0].cutoff_deg",
        "does not apply to point",
    );
}

#[test]
fn light_errors() {
    fails("[[light]]\nposition = [0, 0, 0]", "light[0].type", "required");
    fails("[[light]]\ntype = \"area\"", "light[0].type", "is not one of");
    fails("[[light]]\ntype = \"point\"", "light[0].position", "required");
    fails("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nintensity = -1", "light[0].intensity", "≥ 0");
    fails("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\ncolor = [1, -0.5, 0]", "light[0].color", "negative");
    fails("[[light]]\ntype = \"point\"\nposition = [0, 0, 0]\nshadow = true", "light[0].shadow", "unknown field");
    fails("[[light]]\ntype = \"ambient\"\n[[light]]\ntype = \"point\"", "light[1].position", "required");
    fails("light = 3", "light", "expected an array of tables");
}

#[test]
fn object_transform_fields() {
    let s = parse("[[object]]\nmesh = \"../models/a.gltf\"");
    let o = &s.objects[0];
    assert_eq!(o.mesh, PathBuf::from("/scenes/../models/a.gltf"), "relative to the scene file");
    assert_eq!(
        (o.transform.translation, o.transform.rotation, o.transform.scale),
        (glam::DVec3::ZERO, Quat::IDENTITY, Vec3::ONE)
    );
    assert_eq!((o.shading, o.material), (None, None));
    let s = parse("[[object]]\nmesh = \"a.glb\"\ntranslation = [1, 2, 3]\nscale = 2\nshading = \"flat\"");
    let o = &s.objects[0];
    assert_eq!(
        (o.transform.translation, o.transform.scale, o.shading),
        (glam::DVec3::new(1.0, 2.0, 3.0), Vec3::splat(2.0), Some(ShadingMode::Flat.into()))
    );
    // Translations are kept in f64: far from the origin, a fraction of a unit survives.
    let s = parse("[[object]]\nmesh = \"a.glb\"\ntranslation = [10000000.25, 0, -10000000.5]");
    assert_eq!(s.objects[0].transform.translation, glam::DVec3::new(10_000_000.25, 0.0, -10_000_000.5));
    let s = parse("[[object]]\nmesh = \"a.glb\"\nscale = [1, -2, 3]\nrotation = [0, 0, 0.7071068, 0.7071068]");
    assert_eq!(s.objects[0].transform.scale, Vec3::new(1.0, -2.0, 3.0));
    assert!(close(s.objects[0].transform.rotation * Vec3::X, Vec3::Y));
    fails("[[object]]\ntranslation = [0, 0, 0]", "object[0].mesh", "required");
    fails("[[object]]\nmesh = \"a.gltf\"\nscale = [1, 0, 1]", "object[0].scale", "zero");
    fails("[[object]]\nmesh = \"a.gltf\"\nscale = \"big\"", "object[0].scale", "expected a number");
    fails("[[object]]\nmesh = \"a.gltf\"\nrotation = [0, 0, 0, 2]", "object[0].rotation", "not a unit quaternion");
    fails("[[object]]\nmesh = \"a.gltf\"\nrotation = [0, 0, 1]", "object[0].rotation", "4 numbers");
    fails(
        "[[object]]\nmesh = \"a.gltf\"\nrotation = [0, 0, 0, 1]\nrotation_deg = [0, 0, 0]",
        "object[0].rotation_deg",
        "exclusive",
    );
    fails("[[object]]\nmesh = \"a.gltf\"\nshading = \"smooth\"", "object[0].shading", "is not one of");
    fails("[[object]]\nmesh = 3", "object[0].mesh", "expected a string");
}

#[test]
fn rotation_deg_applies_x_then_y_then_z() {
    let r = |x: f32, y: f32, z: f32| {
        parse(&format!("[[object]]\nmesh = \"a.gltf\"\nrotation_deg = [{x}, {y}, {z}]")).objects[0].transform.rotation
    };
    assert!(close(r(90.0, 0.0, 0.0) * Vec3::Y, Vec3::Z));
    assert!(close(r(0.0, 90.0, 0.0) * Vec3::Z, Vec3::X));
    assert!(close(r(0.0, 0.0, 90.0) * Vec3::X, Vec3::Y));
    // X first (Y → Z), then Y (Z → X): R = Ry·Rx maps Y to X.
    assert!(close(r(90.0, 90.0, 0.0) * Vec3::Y, Vec3::X));
    // X first (Y → Z), then Z leaves Z alone; then Y → ... : check against the product directly.
    let q = r(30.0, 40.0, 50.0);
    let expected = Quat::from_rotation_z(50f32.to_radians())
        * Quat::from_rotation_y(40f32.to_radians())
        * Quat::from_rotation_x(30f32.to_radians());
    assert!(q.abs_diff_eq(expected, 1e-6) || q.abs_diff_eq(-expected, 1e-6));
}

#[test]
fn object_materials_with_presets_and_overrides() {
    let m =
        |t: &str| parse(&format!("[[object]]\nmesh = \"a.gltf\"\n[object.material]\n{t}")).objects[0].material.unwrap();
    let d = m("");
    assert_eq!(d, Material::default());
    assert_eq!(
        (d.diffuse(), d.ambient(), d.specular(), d.emissive(), d.shininess()),
        (Vec3::splat(0.8), Vec3::splat(0.8), Vec3::ZERO, Vec3::ZERO, 32.0)
    );
    let c = m("diffuse = [0.1, 0.2, 0.3]");
    assert_eq!(c.ambient(), Vec3::new(0.1, 0.2, 0.3), "ambient follows diffuse");
    let brass = Material::preset("brass").unwrap();
    assert_eq!(m("preset = \"brass\""), brass);
    let b = m("preset = \"brass\"\nshininess = 100\ndiffuse = [1, 0, 0]");
    assert_eq!(
        (b.shininess(), b.diffuse(), b.ambient(), b.specular()),
        (100.0, Vec3::X, brass.ambient(), brass.specular())
    );
    let e = m("emissive = [0.5, 0, 0]\nspecular = [1, 1, 1]\nambient = [0, 0, 0]\nshininess = 1000");
    assert_eq!(
        (e.emissive(), e.specular(), e.ambient(), e.shininess()),
        (Vec3::new(0.5, 0.0, 0.0), Vec3::ONE, Vec3::ZERO, 1000.0)
    );
    let base = "[[object]]\nmesh = \"a.gltf\"\n[object.material]\n";
    fails(&format!("{base}preset = \"mithril\""), "object[0].material.preset", "known: emerald");
    fails(&format!("{base}shininess = -1"), "object[0].material.shininess", "≥ 0");
    fails(&format!("{base}diffuse = [2, -1, 0]"), "object[0].material.diffuse", "negative");
    fails(&format!("{base}roughness = 0.5"), "object[0].material.roughness", "unknown field");
}

#[test]
fn unknown_top_level_sections_and_syntax_errors() {
    fails("[lighting]\nmode = 1", "lighting", "unknown field");
    let e = parse_scene("[camera\n", Path::new(FILE)).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Syntax);
    assert_eq!(e.location.map(|l| (l.line, l.column)), Some((1, 8)), "{e}");
    assert!(e.to_string().starts_with(&format!("{FILE}:1:8: invalid TOML")), "{e}");
}

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

#[test]
fn objects_are_placed_after_node_transforms_and_gltf_lights_join_the_scene() {
    let dir = std::env::temp_dir().join(format!("kappa-scene-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let models = assets().join("models");
    let text = format!(
        "[camera]\neye = [0, 0, 30]\n[[light]]\ntype = \"ambient\"\n\
         [[object]]\nmesh = \"{m}/primitives.gltf\"\ntranslation = [0, 0, -1]\nrotation_deg = [0, 0, 90]\nscale = 0.5\nshading = \"flat\"\n\
         [object.material]\npreset = \"jade\"\n\
         [[object]]\nmesh = \"{m}/lights.gltf\"\ntranslation = [100, 0, 0]\n",
        m = models.display()
    );
    let path = dir.join("t.toml");
    std::fs::write(&path, text).unwrap();
    let mut s = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.report.camera, scene::CameraSource::SceneFile);
    let (frame, report) = s.frame_report();
    // primitives.gltf's first vertex is at (10, 2, 0) in the asset; the object's R·S maps it to
    // (−1, 5, 0)·… : Rz(90°)·0.5·(10, 2, 0) = (−1, 5, 0), then T.
    let d = &frame.draws[0];
    // (The frame is in eye space: world_point adds the eye back.)
    assert!(close(frame.world_point(d.transform.transform_point3(d.mesh.positions[0])), Vec3::new(-1.0, 5.0, -1.0)));
    assert_eq!((d.material, d.shading), (Material::preset("jade").unwrap(), ShadingMode::Flat));
    // lights.gltf's four lights join the scene's one, moved by the object's transform; the
    // second object (at x = 100) is out of view, so its draws are culled and its ranged key
    // light, which reaches only them, is dropped.
    assert_eq!(report.culled_draws.len(), 2);
    assert_eq!(report.dropped_lights.len(), 1);
    assert!(report.dropped_lights[0].name.ends_with("key light"));
    assert_eq!(report.lights.total(), 4, "{report}");
    let fill = frame.lights.iter().find(|l| matches!(l.kind, LightKind::Point { .. })).unwrap();
    let at = frame.world_point(fill.position().unwrap());
    assert!(close(at, Vec3::new(97.0, 2.0, 1.0)), "{at}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_shipped_scenes_load() {
    for e in std::fs::read_dir(assets().join("scenes")).unwrap() {
        let p = e.unwrap().path();
        let mut s = Scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
        let (_, report) = s.frame_report();
        assert!(report.draws > 0 && report.invalid.is_empty(), "{}: {report}", p.display());
    }
}
