//! Every [`Limits`] bound: over it, loading is an [`ErrorKind::Limit`] error naming the file, the
//! place and the limit; at it, the same input loads.

use scene::{ErrorKind, Limits, LoadError, Scene, load_gltf_slice_with};
use std::path::{Path, PathBuf};

fn asset(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets").join(name)
}

fn limited(name: &str, value: u64) -> Limits {
    let mut l = Limits::default();
    l.set(name, value).unwrap();
    l
}

/// Loading `path` with `name` = `value` fails on that limit at `place`; with `name` = `ok` it loads.
fn bound(path: &Path, name: &str, value: u64, ok: u64, place: &str) {
    let e = Scene::load_with(path, &limited(name, value)).err().unwrap_or_else(|| panic!("{name}={value} loaded"));
    expect_limit(&e, name, place);
    assert!(e.file.ends_with(path.file_name().unwrap()) || e.file == path, "{e}");
    Scene::load_with(path, &limited(name, ok)).unwrap_or_else(|e| panic!("{name}={ok}: {e}"));
}

fn expect_limit(e: &LoadError, name: &str, place: &str) {
    assert_eq!(e.kind, ErrorKind::Limit, "{e}");
    assert_eq!(e.place, place, "{e}");
    assert!(e.reason.contains(&format!("over the limit `{name}` =")), "{e}");
}

/// A scratch folder holding one scene file.
fn scene_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kappa-limits-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn file_bytes_bounds_every_file_read() {
    let gltf = asset("models/cube.gltf");
    let size = std::fs::metadata(&gltf).unwrap().len();
    let bin = std::fs::metadata(asset("models/cube.bin")).unwrap().len();
    // The glTF file itself, before it is read.
    bound(&gltf, "file_bytes", size - 1, size.max(bin), "");
    // Its buffer file, from its declared length, before it is read: the same model with its
    // buffer padded to 4000 bytes, so that the buffer is the larger file.
    let text = std::fs::read_to_string(&gltf).unwrap();
    let declared = format!("\"byteLength\":{bin}");
    assert!(text.contains(&declared), "{text}");
    let padded = scene_file("cube.gltf", &text.replace(&declared, "\"byteLength\":4000"));
    let mut data = std::fs::read(asset("models/cube.bin")).unwrap();
    data.resize(4000, 0);
    std::fs::write(padded.with_file_name("cube.bin"), data).unwrap();
    bound(&padded, "file_bytes", 3999, 4000, "buffers[0]");
    // A scene file.
    let toml = asset("scenes/showcase.toml");
    let e = Scene::load_with(&toml, &limited("file_bytes", 10)).err().unwrap();
    expect_limit(&e, "file_bytes", "");
}

#[test]
fn buffer_bytes_bounds_the_declared_buffers() {
    let gltf = asset("models/sphere.gltf");
    let doc = gltf::Gltf::from_slice(&std::fs::read(&gltf).unwrap()).unwrap();
    let declared: u64 = doc.buffers().map(|b| b.length() as u64).sum();
    bound(&gltf, "buffer_bytes", declared - 1, declared, "buffers");
}

#[test]
fn triangles_bound_an_asset_and_a_whole_scene() {
    let gltf = asset("models/sphere.gltf");
    let n = scene::load_gltf(&gltf).unwrap().triangle_count() as u64;
    bound(&gltf, "triangles", n - 1, n, "meshes");
    // Two objects of the same model: the scene's total counts, instances included.
    let dir = asset("models").canonicalize().unwrap();
    let text = format!(
        "[[object]]\nmesh = \"{0}/sphere.gltf\"\n\n[[object]]\nmesh = \"{0}/sphere.gltf\"\ntranslation = [3, 0, 0]\n",
        dir.display()
    );
    let path = scene_file("two.toml", &text);
    bound(&path, "triangles", 2 * n - 1, 2 * n, "object[1]");
    let e = Scene::load_with(&path, &limited("triangles", n)).err().unwrap();
    assert_eq!(e.location.map(|l| (l.line, l.column)), Some((5, 8)), "{e}");
}

#[test]
fn lights_bound_scene_files_and_gltf() {
    let lamps: String = (0..5).map(|i| format!("[[light]]\ntype = \"point\"\nposition = [{i}, 1, 0]\n\n")).collect();
    let path = scene_file("lamps.toml", &lamps);
    bound(&path, "lights", 4, 5, "light");
    let gltf = asset("models/lights.gltf");
    let n = scene::load_gltf(&gltf).unwrap().lights().count() as u64;
    assert!(n >= 2, "the model has {n} lights");
    bound(&gltf, "lights", n - 1, n, "KHR_lights_punctual");
}

/// A glTF text of `n` nodes: a chain `depth` deep from the first, the rest children of the root.
fn node_tree(n: usize, depth: usize) -> String {
    let text = std::fs::read_to_string(asset("models/khronos/Triangle.gltf")).unwrap();
    let nodes: Vec<String> = (0..n)
        .map(|i| match i {
            0 => {
                let kids: Vec<String> = std::iter::once(1).chain(depth..n).map(|k| k.to_string()).collect();
                format!("{{\"children\":[{}]}}", kids.join(","))
            }
            i if i + 1 < depth => format!("{{\"children\":[{}]}}", i + 1),
            _ => "{\"mesh\":0}".to_string(),
        })
        .collect();
    let start = text.find("\n  \"nodes\" : [").unwrap() + 1;
    let end = start + text[start..].find(']').unwrap() + 1;
    format!("{}\"nodes\" : [{}]{}", &text[..start], nodes.join(","), &text[end..])
}

#[test]
fn nodes_and_node_depth_bound_the_hierarchy() {
    let path = asset("models/khronos/tree.gltf");
    let text = node_tree(1000, 300);
    let load = |l: &Limits| load_gltf_slice_with(text.as_bytes(), &path, l);
    let deep = load(&limited("node_depth", 299)).unwrap_err();
    expect_limit(&deep, "node_depth", "nodes[299]");
    let wide = load(&limited("nodes", 999)).unwrap_err();
    expect_limit(&wide, "nodes", &wide.place.clone());
    assert!(wide.place.starts_with("nodes["), "{wide}");
    let asset = load(&Limits { node_depth: 300, nodes: 1000, ..Default::default() }).unwrap();
    assert_eq!(asset.nodes.len(), 1000);
}

#[test]
fn image_side_and_pixels_bound_the_output() {
    let path = scene_file("big.toml", "[output]\nwidth = 2000\nheight = 1000\n\n[[light]]\ntype = \"ambient\"\n");
    let side = Scene::load_with(&path, &limited("image_side", 1999)).err().unwrap();
    assert_eq!((side.kind, side.place.as_str()), (ErrorKind::Field, "output.width"), "{side}");
    assert!(side.reason.contains("not in 0..=1999"), "{side}");
    bound(&path, "image_pixels", 1_999_999, 2_000_000, "output.height");
    // The backends' own maxima cannot be raised.
    assert!(Limits::default().set("image_side", u64::MAX).is_err());
    assert!(Limits::default().set("no_such_limit", 1).unwrap_err().contains("known: file_bytes"));
}

#[test]
fn images_are_checked_from_their_headers_and_unreadable_ones_only_noted() {
    // The embedded PNG of the corpus claims 100 000 × 100 000 pixels: refused from its header.
    let huge = asset("broken/huge_image.gltf");
    let e = Scene::load(&huge).err().unwrap();
    expect_limit(&e, "image_pixels", "images[0]");
    // Even at the highest limit allowed (the backends' own maximum, 2²⁶ pixels) it is refused.
    let mut l = Limits::default();
    assert!(l.set("image_pixels", material::MAX_IMAGE_PIXELS + 1).is_err());
    l.image_pixels = material::MAX_IMAGE_PIXELS;
    expect_limit(&Scene::load_with(&huge, &l).err().unwrap(), "image_pixels", "images[0]");
    // A texture file that is missing, or whose URI would leave the folder, is noted, not fatal.
    let text = std::fs::read_to_string(asset("broken/valid_triangle.gltf")).unwrap();
    for uri in ["missing.png", "../../../etc/passwd"] {
        let with = text.replacen(
            "\"buffers\"",
            &format!("\"images\": [{{\"uri\": \"{uri}\"}}], \"textures\": [{{\"source\": 0}}], \"buffers\""),
            1,
        );
        let path = scene_file("texture.gltf", &with);
        let asset = scene::load_gltf(&path).unwrap_or_else(|e| panic!("{uri}: {e}"));
        assert!(asset.report.ignored.iter().any(|s| s.starts_with("images[0]: ")), "{:?}", asset.report.ignored);
    }
}
