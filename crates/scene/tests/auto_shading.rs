//! `mode = "auto"` in the scene crate: the scene-file fields and their errors, the resolution in
//! the lighting system (the frame carries a concrete mode; the report says what was chosen),
//! and the estimate's response to each of its inputs. The images themselves are checked in the
//! kappa crate's `tests/auto_shading.rs`, through raster-cpu.

use glam::{Mat4, Quat, Vec3};
use lighting_math::{Light, LightingOptions, Specular, Viewer};
use material::{Camera, Material, Output, ShadingMode, shapes};
use scene::auto_shading::{DrawContext, estimate};
use scene::{
    Aabb, DEFAULT_MAX_ERROR, ErrorKind, FrameSettings, LightSource, MeshHandle, MeshStats, Name, Shading,
    ShadingChoice, Transform, build_frame_report, parse_scene,
};
use std::path::Path;

const FILE: &str = "/scenes/auto.toml";

fn parse(text: &str) -> scene::SceneFile {
    parse_scene(text, Path::new(FILE)).unwrap_or_else(|e| panic!("{e}"))
}

fn fails(text: &str, field: &str, reason: &str, line: usize) {
    let e = parse_scene(text, Path::new(FILE)).expect_err(text);
    assert_eq!((e.kind, e.place.as_str()), (ErrorKind::Field, field), "{e}");
    assert!(e.reason.contains(reason), "`{e}` lacks `{reason}`");
    assert_eq!(e.location.map(|l| l.line), Some(line), "{e}");
}

#[test]
fn scene_file_auto_fields_and_their_errors() {
    assert_eq!(parse("[shading]\nmode = \"auto\"").shading, ShadingChoice::Auto { max_error: 1.0 / 255.0 });
    let s = parse("[shading]\nmode = \"auto\"\nmax_error = 0.02");
    assert_eq!(s.shading, ShadingChoice::Auto { max_error: 0.02 });
    // The bound applies to the objects' `auto` too, whatever the frame's mode.
    let s = parse(
        "[shading]\nmode = \"flat\"\nmax_error = 0.01\n[[object]]\nmesh = \"a.glb\"\nshading = \"auto\"\n[[object]]\nmesh = \"b.glb\"\nshading = \"gouraud\"",
    );
    assert_eq!(s.shading, ShadingMode::Flat);
    assert_eq!(s.objects[0].shading, Some(ShadingChoice::Auto { max_error: 0.01 }));
    assert_eq!(s.objects[1].shading, Some(ShadingMode::Gouraud.into()));
    let s = parse("[[object]]\nmesh = \"a.glb\"\nshading = \"auto\"");
    assert_eq!(s.objects[0].shading, Some(ShadingChoice::AUTO));
    assert_eq!(s.shading, ShadingMode::Phong);

    fails("[shading]\nmode = \"automatic\"", "shading.mode", "\"phong\", \"auto\"", 2);
    fails("[shading]\nmode = \"auto\"\nmax_error = 0", "shading.max_error", "0 is not in (0, 1]", 3);
    fails("[shading]\nmax_error = -0.1", "shading.max_error", "is not in (0, 1]", 2);
    fails("[shading]\nmax_error = 2", "shading.max_error", "is not in (0, 1]", 2);
    fails("[shading]\nmax_error = \"1/255\"", "shading.max_error", "expected a number, found a string", 2);
    fails("[shading]\nmax_error = nan", "shading.max_error", "not a finite number", 2);
    fails("[[object]]\nmesh = \"a.glb\"\nshading = \"Auto\"", "object[0].shading", "is not one of", 3);
}

fn matte() -> Material {
    Material::new(Vec3::splat(0.2), Vec3::splat(0.7), Vec3::ZERO, Vec3::ZERO, 1.0).unwrap()
}

fn shiny(sigma: f32) -> Material {
    Material::new(Vec3::splat(0.1), Vec3::splat(0.5), Vec3::splat(0.8), Vec3::ZERO, sigma).unwrap()
}

#[test]
fn gather_resolves_auto_per_draw_and_reports_it() {
    let mut w = hecs::World::new();
    let cube = MeshHandle::new(shapes::cube(0.5));
    let coarse = MeshHandle::new(shapes::uv_sphere(0.5, 12, 6));
    w.spawn((cube.clone(), matte(), Transform::from_translation(Vec3::new(-1.0, 0.0, 0.0)), Name("cube".into())));
    w.spawn((coarse.clone(), shiny(150.0), Transform::from_translation(Vec3::new(1.0, 0.0, 0.0)), Name("ball".into())));
    // A fixed mode overrides the frame's auto.
    w.spawn((coarse, shiny(150.0), Shading::fixed(ShadingMode::Gouraud), Name("fixed".into())));
    w.spawn((LightSource(Light::directional(Vec3::new(-0.3, -1.0, -0.5), Vec3::ONE, 1.0)),));
    w.spawn((Camera { eye: Vec3::new(0.0, 0.0, 4.0), target: Vec3::ZERO, ..Camera::default() },));
    let settings = FrameSettings { shading: ShadingChoice::AUTO, ..Default::default() };
    let (frame, report) = build_frame_report(&mut w, &settings);
    let modes: Vec<ShadingMode> = frame.draws.iter().map(|d| d.shading).collect();
    assert_eq!(modes, [ShadingMode::Flat, ShadingMode::Phong, ShadingMode::Gouraud], "{report}");
    assert_eq!((report.shading.flat, report.shading.gouraud, report.shading.phong), (1, 1, 1));
    let names: Vec<(&str, ShadingMode)> = report.auto.iter().map(|a| (a.name.as_str(), a.mode)).collect();
    assert_eq!(names, [("cube", ShadingMode::Flat), ("ball", ShadingMode::Phong)]);
    let text = report.to_string();
    assert!(text.contains("shading: 1 flat, 1 gouraud, 1 phong"), "{text}");
    assert!(text.contains("ball: phong (estimated error flat"), "{text}");
    // A per-object auto under a fixed frame default; the mesh's measures are cached in the handle.
    let mut w = hecs::World::new();
    w.spawn((cube.clone(), matte(), Shading::auto(DEFAULT_MAX_ERROR)));
    w.spawn((LightSource(Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)),));
    w.spawn((Camera { eye: Vec3::new(1.0, 1.5, 4.0), target: Vec3::ZERO, ..Camera::default() },));
    let (frame, _) = build_frame_report(&mut w, &FrameSettings::default());
    assert_eq!(frame.draws[0].shading, ShadingMode::Flat);
    assert_eq!(*cube.stats(), MeshStats::of(&shapes::cube(0.5)));
}

/// The estimate for `mesh` with `material` at distance `z` in front of the eye, under `lights`
/// (in eye space), scaled by `scale`.
fn est(
    mesh: &material::Mesh,
    material: &Material,
    z: f32,
    scale: Vec3,
    lights: &[Light],
    specular: Specular,
) -> scene::Estimate {
    let stats = MeshStats::of(mesh);
    let transform = Mat4::from_scale_rotation_translation(scale, Quat::IDENTITY, Vec3::new(0.0, 0.0, -z));
    let bounds = Aabb::of_points(&mesh.positions).unwrap().transformed(transform).unwrap();
    let lighting = LightingOptions { specular, viewer: Viewer::Local, ..Default::default() };
    let camera = Camera { eye: Vec3::ZERO, target: Vec3::NEG_Z, ..Camera::default() };
    let output = Output::default();
    let ctx = DrawContext {
        stats: &stats,
        transform,
        bounds,
        material,
        lights,
        lighting: &lighting,
        camera: &camera,
        output: &output,
    };
    estimate(&ctx)
}

#[test]
fn the_estimate_follows_each_of_its_inputs() {
    let sun = [Light::directional(Vec3::new(0.3, -0.5, -1.0), Vec3::ONE, 1.0)];
    let near = [Light::point(Vec3::new(1.0, 1.0, -2.0), Vec3::ONE, 1.0)];
    let cube = shapes::cube(1.0);
    let e = |m: &material::Mesh, mat: &Material, lights: &[Light]| est(m, mat, 5.0, Vec3::ONE, lights, Specular::Blinn);
    // Faceted, matte, directional: flat is exact.
    assert_eq!(e(&cube, &matte(), &sun).flat, 0.0);
    // A point light close by: L turns across a face, flat is no longer exact.
    assert!(e(&cube, &matte(), &near).flat > DEFAULT_MAX_ERROR);
    // A specular colour with a local viewer: E turns across a face.
    assert!(e(&cube, &shiny(30.0), &sun).flat > DEFAULT_MAX_ERROR);
    // A smooth sphere: flat errs by the normals' deviation; Gouraud's error falls with the
    // square of the tessellation.
    let coarse = shapes::uv_sphere(1.0, 32, 16);
    let fine = shapes::uv_sphere(1.0, 128, 64);
    let (c, f) = (e(&coarse, &matte(), &sun), e(&fine, &matte(), &sun));
    assert!(c.flat > DEFAULT_MAX_ERROR && f.flat > DEFAULT_MAX_ERROR && f.flat < c.flat, "{c:?} {f:?}");
    let ratio = c.gouraud / f.gouraud;
    assert!((12.0..20.0).contains(&ratio), "Gouraud's error ∝ span²: {ratio}");
    assert!(f.gouraud < DEFAULT_MAX_ERROR && f.choose(DEFAULT_MAX_ERROR) == ShadingMode::Gouraud, "{f:?}");
    // The sharper the highlight, the larger Gouraud's error and the fewer triangles per half-width.
    let (soft, sharp) = (e(&fine, &shiny(5.0), &sun), e(&fine, &shiny(200.0), &sun));
    assert!(sharp.gouraud > soft.gouraud, "{soft:?} {sharp:?}");
    assert!(sharp.highlight_triangles.unwrap() < soft.highlight_triangles.unwrap());
    assert_eq!(f.highlight_triangles, None, "matte: no highlight");
    assert_eq!(e(&coarse, &shiny(150.0), &sun).choose(DEFAULT_MAX_ERROR), ShadingMode::Phong);
    // Phong's R·E turns twice as fast as Blinn's N·H.
    let blinn = e(&fine, &shiny(60.0), &sun);
    let phong = est(&fine, &shiny(60.0), 5.0, Vec3::ONE, &sun, Specular::Phong);
    assert!(phong.gouraud > blinn.gouraud);
    // A non-uniform scale bends the normals: the spans grow.
    let squashed = est(&fine, &matte(), 5.0, Vec3::new(1.0, 0.25, 1.0), &sun, Specular::Blinn);
    assert!(squashed.gouraud > 2.0 * f.gouraud, "{squashed:?} {f:?}");
    // Farther away, triangles are fewer pixels.
    let far = est(&fine, &matte(), 20.0, Vec3::ONE, &sun, Specular::Blinn);
    assert!(far.triangle_px < f.triangle_px / 3.0);
    // No light but the emissive colour and ambient: everything is constant, flat is exact.
    assert_eq!(e(&coarse, &shiny(150.0), &[Light::ambient(Vec3::ONE, 0.5)]).flat, 0.0);
}
