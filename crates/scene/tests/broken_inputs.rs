//! Every file of `assets/broken/` is an error naming the file, the element and the reason;
//! none panics.

use scene::{ErrorKind, Scene};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    // Found by fuzzing (the gltf crate's Image::source unwrapped a missing uri and panicked).
    ("image_without_source.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "is not a multiple of 3", ""),
    ("non_utf8.toml", ErrorKind::Syntax, "", "not UTF-8 text (invalid byte 0xe9 at byte 32)", "3:6"),
    ("non_utf8.gltf", ErrorKind::Syntax, "", "invalid unicode code point", "3:38"),
    ("padded.gltf", ErrorKind::Syntax, "", "trailing characters", "73:1"),
    ("padded.glb", ErrorKind::Syntax, "GLB header", "the declared length 528 is not the file's 552 bytes", ""),
    ("nan_normal.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "NORMAL: element 1 is not finite", ""),
    ("inf_color.gltf", ErrorKind::Gltf, "meshes[0].primitives[0]", "COLOR_0: element 1 is not finite", ""),
    ("uri_https.gltf", ErrorKind::Gltf, "buffers[0]", "has a scheme", ""),
    ("uri_file_scheme.gltf", ErrorKind::Gltf, "buffers[0]", "`file:///etc/passwd` has a scheme", ""),
    ("uri_unc.gltf", ErrorKind::Gltf, "buffers[0]", "is an absolute path", ""),
    ("uri_backslash.gltf", ErrorKind::Gltf, "buffers[0]", "leaves the asset's folder", ""),
    ("uri_percent_dotdot.gltf", ErrorKind::Gltf, "buffers[0]", "leaves the asset's folder", ""),
    (
        "huge_image.gltf",
        ErrorKind::Limit,
        "images[0]",
        "10000000000 pixels (100000×100000): over the limit `image_pixels`",
        "",
    ),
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
    (
        "texture_index_out_of_range.gltf",
        ErrorKind::Gltf,
        "materials[0].pbrMetallicRoughness.baseColorTexture.index",
        "Index out of bounds",
        "",
    ),
    (
        "texture_undecodable.gltf",
        ErrorKind::Gltf,
        "materials[0].pbrMetallicRoughness.baseColorTexture",
        "textures[0]: images[0]: cannot decode the PNG image",
        "",
    ),
    (
        "texture_unsupported_mime.gltf",
        ErrorKind::Gltf,
        "materials[0].pbrMetallicRoughness.baseColorTexture",
        "images[0]: MIME type `image/webp` is not supported (PNG and JPEG only)",
        "",
    ),
    (
        "texture_image_missing.gltf",
        ErrorKind::Gltf,
        "materials[0].pbrMetallicRoughness.baseColorTexture",
        "images[0]: cannot read",
        "",
    ),
    (
        "texture_uri_parent_dir.gltf",
        ErrorKind::Gltf,
        "materials[0].pbrMetallicRoughness.baseColorTexture",
        "images[0]: URI `../models/bumpy_cube_color.png` leaves the asset's folder",
        "",
    ),
    (
        "texture_too_wide.gltf",
        ErrorKind::Gltf,
        "materials[0].pbrMetallicRoughness.baseColorTexture",
        "images[0]: the PNG image is 9000×2: each side must be at most 8192",
        "",
    ),
    (
        "texture_garbage_emissive.gltf",
        ErrorKind::Gltf,
        "materials[0].emissiveTexture",
        "textures[0]: images[0]: the PNG header cannot be read",
        "",
    ),
    (
        "texture_missing.toml",
        ErrorKind::Field,
        "object[0].material.diffuse_texture",
        "no_such_texture.png`: no such file",
        "4:19",
    ),
    (
        "texture_not_an_image.toml",
        ErrorKind::Field,
        "object[0].material.normal_texture",
        "README.md`: not a PNG or JPEG image",
        "5:18",
    ),
    (
        "texture_without_uvs.toml",
        ErrorKind::Field,
        "object[0].material.emissive_texture",
        "valid_triangle.gltf` has no texture coordinates (TEXCOORD_0)",
        "5:20",
    ),
];

/// Hostile files that are valid: each loads, within the same time and memory bounds.
const VALID: &[&str] = &[
    "wide_nodes.gltf",
    "valid_triangle.gltf",
    "broken_mesh.toml",
    "image_sources_missing.gltf",
    "textured_triangle.gltf",
];

/// The bound on loading any corpus file, stated in `assets/broken/README.md`: one second, and a
/// peak of heap memory of 256 KiB, plus 64 bytes per byte of the file, plus 4 KiB per node.
const SECONDS: f64 = 1.0;
fn memory_bound(file_bytes: u64, nodes: u64) -> u64 {
    256 * 1024 + 64 * file_bytes + 4096 * nodes
}

/// The number of nodes a `.gltf` file declares (0 for other files, or when it does not parse;
/// GLB files are not given to the gltf crate unchecked: see `glb_length_short.glb`).
fn nodes_of(path: &Path) -> u64 {
    if path.extension().is_none_or(|e| e != "gltf") {
        return 0;
    }
    let bytes = std::fs::read(path).unwrap_or_default();
    gltf::Gltf::from_slice_without_validation(&bytes).map_or(0, |g| g.document.nodes().count() as u64)
}

/// Counts the heap bytes in use, and their peak, per thread (tests run on several threads).
struct Peak;
thread_local! {
    static IN_USE: Cell<u64> = const { Cell::new(0) };
    static PEAK: Cell<u64> = const { Cell::new(0) };
}
fn track(delta: i64) {
    let _ = IN_USE.try_with(|u| {
        let now = u.get().saturating_add_signed(delta);
        u.set(now);
        let _ = PEAK.try_with(|p| p.set(p.get().max(now)));
    });
}
// SAFETY: forwards to the system allocator unchanged; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        track(layout.size() as i64);
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        track(-(layout.size() as i64));
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        track(new_size as i64 - layout.size() as i64);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}
#[global_allocator]
static GLOBAL: Peak = Peak;

/// Loads `path`, with the seconds it took and the peak heap bytes above those in use before.
fn measured_load(path: &Path) -> (Result<Scene, scene::LoadError>, f64, u64) {
    let base = IN_USE.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let t0 = Instant::now();
    let r = Scene::load(path);
    let secs = t0.elapsed().as_secs_f64();
    (r, secs, PEAK.with(Cell::get) - base)
}

fn within_bounds(file: &str, secs: f64, peak: u64, failures: &mut Vec<String>) {
    let size = std::fs::metadata(broken(file)).map(|m| m.len()).unwrap_or(0);
    let bound = memory_bound(size, nodes_of(&broken(file)));
    if secs > SECONDS || peak > bound {
        failures.push(format!("{file}: {secs:.3} s, {peak} bytes at peak (bound {bound})"));
    }
}

#[test]
fn hostile_valid_files_load_within_the_bounds() {
    let mut failures = Vec::new();
    for file in VALID {
        let (r, secs, peak) = measured_load(&broken(file));
        match r {
            Ok(_) => within_bounds(file, secs, peak, &mut failures),
            // A valid scene file naming a broken model: its error is checked below.
            Err(_) if *file == "broken_mesh.toml" => within_bounds(file, secs, peak, &mut failures),
            Err(e) => failures.push(format!("{file}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_broken_file_is_a_clear_error() {
    let mut failures = Vec::new();
    for &(file, kind, place, reason, at) in CASES {
        let path = broken(file);
        let (r, secs, peak) = measured_load(&path);
        within_bounds(file, secs, peak, &mut failures);
        match r {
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
        .filter(|n| n != "README.md")
        .collect();
    names.sort();
    let tested: Vec<&str> = CASES.iter().map(|c| c.0).chain(VALID.iter().copied()).collect();
    let untested: Vec<&String> = names.iter().filter(|n| !tested.contains(&n.as_str())).collect();
    assert!(untested.is_empty(), "untested corpus files: {untested:?}");
}

#[test]
fn images_without_a_source_are_noted_not_fatal() {
    let a = scene::load_gltf(&broken("image_sources_missing.gltf")).unwrap_or_else(|e| panic!("{e}"));
    let notes = &a.report.ignored;
    assert!(notes.iter().any(|n| n == "images[0]: has neither a uri nor a bufferView"), "{notes:?}");
    assert!(notes.iter().any(|n| n.starts_with("images[1]: not a PNG or JPEG")), "{notes:?}");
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
