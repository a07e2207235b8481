//! Every file of `assets/broken/` is an error naming the file, the element and the reason;
//! none panics.

use scene::{ErrorKind, Scene};
use std::path::{Path, PathBuf};

fn broken(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/broken").join(name)
}

/// (file, kind, place, reason contains, `LINE:COLUMN` in the text or "" for none)
const CASES: &[(&str, ErrorKind, &str, &str, &str)] = &[
    ("malformed_json.gltf", ErrorKind::Syntax, "", "not a glTF", "1:53"),
    ("wrong_type.gltf", ErrorKind::Syntax, "", "not a glTF", "34:19"),
    ("accessor_past_view.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "needs 48 bytes", ""),
    ("huge_count.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "bufferView 0 has 36", ""),
    ("huge_sparse_count.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "exceeds the", ""),
    ("view_past_buffer.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "ends at byte 636", ""),
    (
        "index_out_of_range.gltf",
        ErrorKind::Gltf,
        "meshes[0].primitives[0]",
        "index 7 at position 2 is out of range",
        "",
    ),
    ("node_cycle.gltf", ErrorKind::Gltf, "nodes[0]", "cycle", ""),
    ("node_self_cycle.gltf", ErrorKind::Gltf, "nodes[0]", "cycle", ""),
    ("uri_parent_dir.gltf", ErrorKind::Gltf, "buffers[0]", "leaves the asset's folder", ""),
    ("uri_absolute.gltf", ErrorKind::Gltf, "buffers[0]", "absolute path", ""),
    ("uri_http.gltf", ErrorKind::Gltf, "buffers[0]", "has a scheme", ""),
    ("uri_missing_file.gltf", ErrorKind::Gltf, "buffers[0]", "cannot read", ""),
    ("bad_base64.gltf", ErrorKind::Gltf, "buffers[0]", "invalid base64", ""),
    ("buffer_too_short.gltf", ErrorKind::Gltf, "buffers[0]", "byteLength is 400", ""),
    // Found by fuzzing (the gltf crate's validator indexed past the accessors and panicked).
    (
        "position_accessor_missing.gltf",
        ErrorKind::Gltf,
        "meshes[0].primitives[0].attributes[\"POSITION\"]",
        "accessor 7 does not exist (the file has 2)",
        "",
    ),
    // Found by fuzzing (the gltf crate's length arithmetic overflowed and panicked).
    (
        "glb_length_short.glb",
        ErrorKind::Syntax,
        "GLB header",
        "the declared length 4 is shorter than the 12-byte header",
        "",
    ),
    (
        "position_vec2.gltf",
        ErrorKind::Gltf,
        "meshes[0].primitives[0].attributes[\"POSITION\"].min",
        "Invalid value",
        "",
    ),
    ("normal_vec2.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "NORMAL (accessor 2): type Vec2", ""),
    ("stride_too_small.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "POSITION (accessor 0): byteStride 4", ""),
    ("nan_position.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "POSITION: element 1 is not finite", ""),
    (
        "required_extension.gltf",
        ErrorKind::Gltf,
        "extensionsRequired[0]",
        "KHR_draco_mesh_compression\": Unsupported extension",
        "",
    ),
    ("spot_cone_too_wide.gltf", ErrorKind::Gltf, "KHR_lights_punctual.lights[0]", "outer_deg", ""),
    ("camera_fov_too_wide.gltf", ErrorKind::Gltf, "cameras[0]", "yfov 4 is not in (0, π)", ""),
    ("no_scene.gltf", ErrorKind::Gltf, "scenes", "no scene", ""),
    ("bad_node_index.gltf", ErrorKind::Gltf, "scenes[0].nodes[0]", "Index out of bounds", ""),
    ("triangles_not_multiple_of_3.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "not a multiple of 3", ""),
    ("truncated.glb", ErrorKind::Syntax, "GLB Json chunk", "not a glTF or GLB", ""),
    ("not_a_glb.glb", ErrorKind::Syntax, "GLB header", "not a glTF or GLB", ""),
    ("malformed.toml", ErrorKind::Syntax, "", "invalid TOML", "1:8"),
    ("empty.toml", ErrorKind::Syntax, "", "the file is empty", ""),
    ("unknown_field.toml", ErrorKind::Field, "camera.zoom", "unknown field", "3:1"),
    ("wrong_type.toml", ErrorKind::Field, "camera.eye", "expected an array of 3 numbers, found a string", "2:7"),
    ("non_finite.toml", ErrorKind::Field, "light[0].position", "not a finite number", "3:12"),
    ("out_of_range.toml", ErrorKind::Field, "camera.fov_y_deg", "200 is not in (0, 180)", "3:13"),
    ("range_and_attenuation.toml", ErrorKind::Field, "light[0].range", "exclusive", "4:9"),
    ("mixed_cone.toml", ErrorKind::Field, "light[0].outer_deg", "cannot be mixed", "5:13"),
    ("missing_mesh.toml", ErrorKind::Field, "object[0].mesh", "no such file", "2:8"),
    ("both_rotations.toml", ErrorKind::Field, "object[0].rotation_deg", "exclusive", "4:16"),
    ("unknown_preset.toml", ErrorKind::Field, "object[0].material.preset", "\"unobtainium\" is not a preset", "4:10"),
];

#[test]
fn every_broken_file_is_a_clear_error() {
    let mut failures = Vec::new();
    for &(file, kind, place, reason, at) in CASES {
        let path = broken(file);
        match Scene::load(&path) {
            Ok(_) => failures.push(format!("{file}: loaded without error")),
            Err(e) => {
                let shown = e.to_string();
                // Every case names its real place and location, exactly.
                let location = e.location.map(|l| l.to_string()).unwrap_or_default();
                let ok = e.kind == kind
                    && e.place == place
                    && location == at
                    && e.reason.contains(reason)
                    && shown.contains(&format!("{file}{}{at}", if at.is_empty() { "" } else { ":" }));
                if !ok {
                    failures.push(format!("{file}: got {:?} `{shown}`", e.kind));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_corpus_has_no_untested_file() {
    let dir = broken("");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "README.md" && n != "valid_triangle.gltf" && n != "broken_mesh.toml")
        .collect();
    names.sort();
    let tested: Vec<&str> = CASES.iter().map(|c| c.0).collect();
    let untested: Vec<&String> = names.iter().filter(|n| !tested.contains(&n.as_str())).collect();
    assert!(untested.is_empty(), "untested corpus files: {untested:?}");
}

#[test]
fn the_valid_control_file_loads() {
    let scene = Scene::load(&broken("valid_triangle.gltf")).unwrap();
    assert_eq!(scene.world.query::<&scene::MeshHandle>().iter().count(), 1);
}

#[test]
fn a_broken_mesh_referenced_by_a_scene_file_names_the_gltf_file() {
    let e = Scene::load(&broken("broken_mesh.toml")).err().unwrap();
    assert!(e.file.ends_with("index_out_of_range.gltf"), "{e}");
    assert!(e.reason.contains("out of range"), "{e}");
}

#[test]
fn truncations_of_a_valid_glb_never_panic() {
    let bytes = std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models/torus.glb")).unwrap();
    let path = broken("cut.glb");
    for len in (0..bytes.len()).step_by(97).chain([bytes.len() - 1]) {
        assert!(scene::load_gltf_slice(&bytes[..len], &path).is_err(), "a GLB cut at {len} bytes loaded");
    }
    let mut flipped = bytes.clone();
    for i in (20..flipped.len()).step_by(331) {
        flipped[i] ^= 0x5a;
        let _ = scene::load_gltf_slice(&flipped, &path); // errors or not; never panics
    }
}
