//! glTF loading: each feature on a real sample or a generated model.

use glam::Vec3;
use lighting_math::{Attenuation, Cone, LightKind};
use scene::{GltfAsset, Scene, load_gltf};
use std::path::{Path, PathBuf};

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models").join(name)
}

fn load(name: &str) -> GltfAsset {
    load_gltf(&model(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Every primitive's world-space positions (node transforms applied), in node order.
fn world_positions(asset: &GltfAsset) -> Vec<Vec<Vec3>> {
    let globals = asset.global_matrices().into_iter().map(|g| g.as_mat4());
    let mut out = Vec::new();
    for (n, g) in asset.nodes.iter().zip(globals) {
        for p in &n.primitives {
            out.push(p.mesh.mesh().positions.iter().map(|v| g.transform_point3(*v)).collect());
        }
    }
    out
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-4
}

#[test]
fn triangle_samples_load_with_u16_and_without_indices() {
    let a = load("khronos/Triangle.gltf");
    assert_eq!(a.triangle_count(), 1);
    let m = a.nodes[0].primitives[0].mesh.mesh();
    assert_eq!(m.indices, [0, 1, 2]);
    let b = load("khronos/TriangleWithoutIndices.gltf");
    assert_eq!(b.nodes[0].primitives[0].mesh.mesh().indices, [0, 1, 2]);
    // No NORMAL: computed, facing +Z (the triangle is counter-clockwise in XY).
    assert!(b.nodes[0].primitives[0].mesh.mesh().normals.iter().all(|n| close(*n, Vec3::Z)));
}

#[test]
fn instancing_shares_the_mesh_and_applies_translation_with_scene_0_fallback() {
    // SimpleMeshes has no top-level `scene`: scene 0 is used.
    let a = load("khronos/SimpleMeshes.gltf");
    assert_eq!(a.nodes.len(), 2);
    let (p0, p1) = (&a.nodes[0].primitives[0].mesh, &a.nodes[1].primitives[0].mesh);
    assert!(std::sync::Arc::ptr_eq(p0.mesh(), p1.mesh()), "one mesh, two nodes: one Arc");
    let w = world_positions(&a);
    assert!(close(w[1][0], w[0][0] + Vec3::X));
}

#[test]
fn the_default_scene_is_used() {
    // MultipleScenes: scene 1 (the square, 2 triangles) is the default.
    assert_eq!(load("khronos/MultipleScenes.gltf").triangle_count(), 2);
}

#[test]
fn matrix_nodes_and_hierarchies_compose() {
    // Box: the root's matrix turns Z-up into Y-up: model +Z becomes world +Y, +Y becomes −Z.
    let a = load("khronos/Box.gltf");
    assert_eq!(a.nodes[1].parent, Some(0));
    let g = a.global_matrices()[1].as_mat4();
    assert!(close(g.transform_vector3(Vec3::Z), Vec3::Y) && close(g.transform_vector3(Vec3::Y), Vec3::NEG_Z));
    // The generated primitives file: root matrix = translate (10, 0, 0) · scale 2; child
    // "strip and fan" translated by (0, 1, 0) in root space.
    let p = load("primitives.gltf");
    let w = world_positions(&p);
    assert!(close(w[0][0], Vec3::new(10.0, 2.0, 0.0)), "{:?}", w[0][0]);
    // Child b rotates 90° about Z: model +X → world +Y (times 2), from the root origin.
    assert!(close(w[2][1], Vec3::new(10.0, 2.0, 0.0)), "{:?}", w[2][1]);
    // OrientationTest mixes TRS and matrix nodes, u8 and u16 indices.
    assert_eq!(load("khronos/OrientationTest.gltf").triangle_count(), 524);
}

#[test]
fn strips_fans_points_and_lines() {
    let a = load("primitives.gltf");
    let strip = a.nodes[1].primitives[0].mesh.mesh();
    assert_eq!(strip.indices, [0, 1, 2, 1, 3, 2], "u8 strip → list, winding kept");
    let fan = a.nodes[1].primitives[1].mesh.mesh();
    assert_eq!(fan.indices, [1, 2, 0, 2, 3, 0, 3, 4, 0], "non-indexed fan → list");
    let list = a.nodes[2].primitives[0].mesh.mesh();
    assert_eq!(list.indices, [0, 1, 2, 2, 1, 3], "u32 indices");
    assert_eq!(a.nodes[2].primitives.len(), 1, "points and lines are not drawn");
    let skipped = &a.report.skipped_primitives;
    assert_eq!(skipped.len(), 2);
    assert!(skipped[0].contains("Points") && skipped[1].contains("Lines"), "{skipped:?}");
    // Every triangle faces +Z (counter-clockwise): computed normals agree.
    for m in [strip, fan, list] {
        assert!(m.normals.iter().all(|n| close(*n, Vec3::Z)), "{:?}", m.normals);
    }
}

#[test]
fn missing_normals_are_computed_per_face_on_a_cube_with_u8_indices_and_an_external_buffer() {
    let a = load("cube.gltf");
    let m = a.nodes[0].primitives[0].mesh.mesh();
    assert_eq!(m.triangle_count(), 12);
    for t in m.indices.chunks(3) {
        let [p0, p1, p2] = [0, 1, 2].map(|i| m.positions[t[i] as usize]);
        let face = (p1 - p0).cross(p2 - p0).normalize();
        assert!(face.dot(p0) > 0.0, "outward winding");
        for &i in t {
            assert!(close(m.normals[i as usize], face));
        }
    }
}

#[test]
fn vertex_colours_load_from_float_and_normalized_u8() {
    let a = load("khronos/BoxVertexColors.gltf");
    let node = a.nodes.iter().find(|n| !n.primitives.is_empty()).unwrap();
    let colors = node.primitives[0].mesh.mesh().colors.as_ref().expect("COLOR_0");
    assert_eq!(colors.len(), 24);
    let c = load("cube.gltf");
    let colors = c.nodes[0].primitives[0].mesh.mesh().colors.clone().unwrap();
    // First face: (0.9, 0.2, 0.2) stored as u8 230, 51, 51.
    assert!(close(colors[0], Vec3::new(230.0, 51.0, 51.0) / 255.0), "{:?}", colors[0]);
}

#[test]
fn sparse_accessors_replace_the_listed_values() {
    let a = load("khronos/SimpleSparseAccessor.gltf");
    let p = &a.nodes[0].primitives[0].mesh.mesh().positions;
    assert_eq!(p.len(), 14);
    assert_eq!(p[8], Vec3::new(1.0, 2.0, 0.0));
    assert_eq!(p[10], Vec3::new(3.0, 3.0, 0.0));
    assert_eq!(p[12], Vec3::new(5.0, 4.0, 0.0));
    assert_eq!(p[9], Vec3::new(2.0, 1.0, 0.0), "unlisted values stay");
}

#[test]
fn metallic_roughness_materials_map_through_the_material_crate() {
    let a = load("khronos/Box.gltf");
    let m = a.nodes[1].primitives[0].material;
    // baseColorFactor (0.8, 0, 0), metallic 1 by default, roughness 1.
    let expected = material::Material::from_metallic_roughness(&material::MetallicRoughness {
        base_color: Vec3::new(0.8, 0.0, 0.0),
        ..Default::default()
    })
    .unwrap();
    assert_eq!(m, expected);
    // A primitive without material: kappa's default.
    assert_eq!(load("khronos/Triangle.gltf").nodes[0].primitives[0].material, material::Material::default());
    let gold = load("lights.gltf").nodes[1].primitives[0].material;
    assert_eq!(gold.diffuse(), Vec3::ZERO, "metallic 1: no diffuse");
    assert!(close(gold.specular(), Vec3::new(1.0, 0.766, 0.336)));
}

#[test]
fn glb_files_load() {
    let a = load("torus.glb");
    assert_eq!(a.triangle_count(), 64 * 24 * 2);
    assert!(a.nodes[0].primitives[0].mesh.mesh().indices.iter().any(|&i| i > 255), "u32 indices in use");
}

#[test]
fn perspective_cameras_load_and_orthographic_ones_are_reported() {
    let a = load("khronos/Cameras.gltf");
    let cam = a.nodes.iter().find_map(|n| n.camera).unwrap();
    assert!((cam.fov_y_deg - 0.7f32.to_degrees()).abs() < 1e-4);
    assert_eq!((cam.near, cam.far), (0.01, 100.0));
    assert!(a.report.ignored.iter().any(|s| s.contains("orthographic")));
    let mut scene = Scene::load(&model("khronos/Cameras.gltf")).unwrap();
    assert_eq!(scene.report.camera, scene::CameraSource::Gltf);
    let cam = scene.frame().world_camera();
    assert!(close(cam.eye, Vec3::new(0.5, 0.5, 3.0)));
    assert!(close((cam.target - cam.eye).normalize(), Vec3::NEG_Z));
}

#[test]
fn khr_lights_map_kind_colour_range_and_cone() {
    let a = load("lights.gltf");
    let lights: Vec<_> = a.lights().copied().collect();
    assert_eq!(lights.len(), 4);
    let LightKind::Point { attenuation, .. } = lights[0].kind else { panic!() };
    assert_eq!(attenuation, Attenuation::Range { range: 8.0 });
    assert!(close(lights[0].diffuse, Vec3::new(3.0, 2.7, 2.4)) && lights[0].ambient == Vec3::ZERO);
    let LightKind::Point { attenuation, .. } = lights[1].kind else { panic!() };
    assert_eq!(attenuation, Attenuation::Classic { constant: 0.0, linear: 0.0, quadratic: 1.0 }, "no range: 1/d²");
    let LightKind::Spot { cone, .. } = lights[2].kind else { panic!() };
    let Cone::Smooth { inner_deg, outer_deg } = cone else { panic!() };
    assert!((inner_deg - 0.2f32.to_degrees()).abs() < 1e-4 && (outer_deg - 0.5f32.to_degrees()).abs() < 1e-4);
    assert!(matches!(lights[3].kind, LightKind::Directional { .. }));
}

#[test]
fn khr_lights_are_placed_in_world_space_by_their_nodes() {
    let mut scene = Scene::load(&model("lights.gltf")).unwrap();
    assert!(!scene.report.default_lights_added);
    let (frame, report) = scene.frame_report();
    assert_eq!(report.lights.total(), 4, "{report}");
    // The frame is in eye space: its points are world points less the eye.
    let pos: Vec<_> = frame.lights.iter().map(|l| l.position().map(|p| frame.world_point(p))).collect();
    assert!(close(pos[0].unwrap(), Vec3::new(2.0, 3.0, 2.0)));
    let LightKind::Spot { position, direction, .. } = frame.lights[2].kind else { panic!() };
    assert!(
        close(frame.world_point(position), Vec3::new(0.0, 4.0, 0.0)) && close(direction, Vec3::NEG_Y),
        "{direction}"
    );
    let LightKind::Directional { direction } = frame.lights[3].kind else { panic!() };
    let s = 0.5f32.sqrt();
    assert!(close(direction, Vec3::new(0.0, -s, -s)), "{direction}");
}

#[test]
fn a_model_without_lights_gets_default_lights_and_a_framing_camera() {
    let mut scene = Scene::load(&model("sphere.gltf")).unwrap();
    assert!(scene.report.default_lights_added);
    assert_eq!(scene.report.camera, scene::CameraSource::Framed);
    let (frame, report) = scene.frame_report();
    assert_eq!((report.draws, report.culled_draws.len()), (1, 0));
    assert_eq!((report.lights.directional, report.lights.ambient), (3, 1));
    // The whole unit sphere is inside the view: every corner of its box projects inside NDC.
    let vp = frame.world_camera().view_projection(frame.output.aspect());
    for c in (scene::Aabb { min: Vec3::splat(-1.0), max: Vec3::ONE }).corners() {
        let p = vp.project_point3(c);
        assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0 && (0.0..=1.0).contains(&p.z), "{c} → {p}");
    }
    // A tall image re-frames farther away: the narrow horizontal field of view limits it.
    let before = frame.world_camera().eye.length();
    scene.set_size(400, 1600);
    let tall = scene.frame().world_camera();
    assert!(tall.eye.length() > 1.5 * before, "{} vs {before}", tall.eye.length());
}

#[test]
fn every_khronos_sample_copied_loads() {
    let dir = model("khronos");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "gltf") {
            let mut s = Scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
            let (_, report) = s.frame_report();
            assert!(report.draws > 0 && report.invalid.is_empty(), "{}: {report}", p.display());
            n += 1;
        }
    }
    assert!(n >= 10);
}

/// `KHR_materials_emissive_strength` multiplies the emissive factor, and may be required.
#[test]
fn emissive_strength_scales_the_emissive_factor() {
    let text = std::fs::read_to_string(model("khronos/Triangle.gltf")).unwrap();
    let with = |material: &str, required: &str| {
        let t = text.replacen("\"indices\" : 0", "\"indices\" : 0, \"material\" : 0", 1).replacen(
            "\"scene\" : 0,",
            &format!("\"scene\" : 0, \"materials\" : [{material}], {required}"),
            1,
        );
        scene::load_gltf_slice(t.as_bytes(), &model("khronos/emissive.gltf")).unwrap_or_else(|e| panic!("{e}"))
    };
    let emissive = |a: &GltfAsset| a.nodes[0].primitives[0].material.emissive();
    let plain = with(r#"{ "emissiveFactor": [0.5, 0.25, 0.125] }"#, "");
    assert_eq!(emissive(&plain), Vec3::new(0.5, 0.25, 0.125));
    let strong = with(
        r#"{ "emissiveFactor": [0.5, 0.25, 0.125], "extensions": { "KHR_materials_emissive_strength": { "emissiveStrength": 4.0 } } }"#,
        r#""extensionsUsed": ["KHR_materials_emissive_strength"], "extensionsRequired": ["KHR_materials_emissive_strength"],"#,
    );
    assert_eq!(emissive(&strong), Vec3::new(2.0, 1.0, 0.5));
}

/// A valid file whose node tree is a chain 100 000 deep, the mesh at the end: loading,
/// spawning and gathering are linear in the file (this once took two minutes, quadratic in the
/// depth). The bound is a guard against that blow-up, far above the linear time.
#[test]
fn a_node_chain_100_000_deep_loads_and_gathers_in_linear_time() {
    let text = std::fs::read_to_string(model("khronos/Triangle.gltf")).unwrap();
    let n = 100_000;
    let mut nodes: Vec<String> =
        (1..n).map(|i| format!("{{\"children\":[{i}],\"translation\":[0,0,0.00001]}}")).collect();
    nodes.push("{\"mesh\":0}".into());
    // The top-level `nodes` (the scene's own list is indented deeper): `[ { "mesh" : 0 } ]`.
    let start = text.find("\n  \"nodes\" : [").unwrap() + 1;
    let end = start + text[start..].find(']').unwrap() + 1;
    let t = format!("{}\"nodes\" : [{}]{}", &text[..start], nodes.join(","), &text[end..]);
    let t0 = std::time::Instant::now();
    let asset = scene::load_gltf_slice(t.as_bytes(), &model("khronos/chain.gltf")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((asset.nodes.len(), asset.triangle_count()), (n, 1));
    let mut s = Scene::new();
    scene::spawn_asset(&mut s.world, &asset, Default::default(), "chain", Default::default());
    s.set_size(16, 16);
    let (frame, report) = s.frame_report();
    assert_eq!(report.draws, 1);
    // 99 999 translations of 10⁻⁵ along z.
    let z = frame.world_point(frame.draws[0].transform.w_axis.truncate()).z;
    assert!((z - 0.99999).abs() < 1e-3, "{z}");
    assert!(t0.elapsed().as_secs() < 30, "took {:?}", t0.elapsed());
}

/// The default look: the framing camera shows the top and two sides of a box, and the default
/// lights give those three faces clearly different shades (Lambert sums of the rig).
#[test]
fn the_default_look_shows_three_faces_of_a_box_in_three_shades() {
    let mut scene = Scene::load(&model("cube.gltf")).unwrap();
    let frame = scene.frame();
    let cam = frame.world_camera();
    let center = Vec3::ZERO;
    let to_eye = (cam.eye - center).normalize();
    let faces = [Vec3::X, Vec3::Y, Vec3::Z, Vec3::NEG_X, Vec3::NEG_Y, Vec3::NEG_Z];
    let visible: Vec<Vec3> = faces.into_iter().filter(|n| n.dot(to_eye) > 0.2).collect();
    assert_eq!(visible, [Vec3::X, Vec3::Y, Vec3::Z], "the top and two sides show (eye {})", cam.eye);
    let shade = |n: Vec3| -> f32 {
        frame
            .lights
            .iter()
            .map(|l| match l.kind {
                LightKind::Directional { direction } => l.diffuse.x * n.dot(-direction).max(0.0),
                LightKind::Ambient => l.ambient.x,
                _ => 0.0,
            })
            .sum()
    };
    let s: Vec<f32> = visible.iter().map(|&n| shade(n)).collect();
    for (i, j) in [(0, 1), (1, 2), (0, 2)] {
        assert!((s[i] - s[j]).abs() > 0.15, "faces {} and {} shade {} and {}", visible[i], visible[j], s[i], s[j]);
    }
    assert!(s.iter().all(|&x| (0.25..=1.0).contains(&x)), "{s:?}");
}
