//! The self-made models under `assets/models/`: generated here, compared byte for byte with
//! the committed files. A missing or different file fails; `BLESS=1` writes them.

mod common;

use common::writer::{self, Buffer, Doc, Indices, Node, Prim};
use material::shapes;
use std::path::{Path, PathBuf};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models")
}

/// A mesh of `material::shapes` (the shapes every crate uses) as a glTF primitive, with u16
/// indices when `wide` is false and u32 ones when it is.
fn prim(mesh: material::Mesh, wide: bool) -> Prim {
    let positions = mesh.positions.iter().map(|p| p.to_array()).collect();
    let normals = Some(mesh.normals.iter().map(|n| n.to_array()).collect());
    let indices = if wide {
        Indices::U32(mesh.indices)
    } else {
        Indices::U16(mesh.indices.iter().map(|&i| u16::try_from(i).expect("fewer than 65 536 vertices")).collect())
    };
    Prim { positions, normals, indices: Some(indices), mode: 4, ..Prim::default() }
}

fn sphere(rings: u32, segments: u32) -> Prim {
    prim(shapes::uv_sphere(1.0, segments, rings), false)
}

fn plane(n: u32) -> Prim {
    prim(shapes::plane(1.0, n), false)
}

fn torus(major: f32, minor: f32, seg: u32, sides: u32) -> Prim {
    prim(shapes::torus(major, minor, seg, sides), true)
}

/// A unit cube with 24 vertices (4 per face), no normals (the loader computes them), and a
/// vertex colour per face.
fn cube() -> Prim {
    type Face = ([f32; 3], [f32; 3], [f32; 3], [f32; 4]);
    let faces: [Face; 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [0.9, 0.2, 0.2, 1.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [0.2, 0.9, 0.9, 1.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.2, 0.9, 0.2, 1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.9, 0.2, 0.9, 1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.2, 0.2, 0.9, 1.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.9, 0.9, 0.2, 1.0]),
    ];
    let (mut positions, mut colors, mut idx) = (Vec::new(), Vec::new(), Vec::new());
    for (n, u, v, c) in faces {
        let base = positions.len() as u8;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            positions.push([
                0.5 * (n[0] + a * u[0] + b * v[0]),
                0.5 * (n[1] + a * u[1] + b * v[1]),
                0.5 * (n[2] + a * u[2] + b * v[2]),
            ]);
            colors.push(c);
        }
        idx.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    Prim {
        positions,
        colors: Some(colors),
        colors_u8: true,
        indices: Some(Indices::U8(idx)),
        mode: 4,
        ..Prim::default()
    }
}

fn node(name: &str, mesh: Option<usize>) -> Node {
    Node { name: name.into(), mesh, ..Node::default() }
}

fn single(prim: Prim, material: Option<&str>) -> Doc {
    let mut doc = Doc::default();
    let mut p = prim;
    if let Some(m) = material {
        p.material = Some(0);
        doc.materials.push(m.into());
    }
    doc.meshes.push(vec![p]);
    doc.nodes.push(node("mesh", Some(0)));
    doc.roots.push(0);
    doc
}

/// A small room: a floor, a sphere and a cube, lit by one of each KHR light type, with a
/// perspective camera. Lights sit on rotated and translated nodes, to test world-space mapping.
fn lights_doc() -> Doc {
    let mut floor = plane(8);
    floor.material = Some(0);
    let mut ball = sphere(16, 32);
    ball.material = Some(1);
    let mut doc = Doc { meshes: vec![vec![floor], vec![ball]], ..Doc::default() };
    doc.materials.push(r#"{"name":"floor","pbrMetallicRoughness":{"baseColorFactor":[0.8,0.8,0.8,1.0],"metallicFactor":0.0,"roughnessFactor":0.9}}"#.into());
    doc.materials.push(r#"{"name":"gold","pbrMetallicRoughness":{"baseColorFactor":[1.0,0.766,0.336,1.0],"metallicFactor":1.0,"roughnessFactor":0.3}}"#.into());
    doc.lights = vec![
        r#"{"name":"key","type":"point","color":[1.0,0.9,0.8],"intensity":3.0,"range":8.0}"#.into(),
        r#"{"name":"fill","type":"point","color":[0.3,0.4,1.0],"intensity":1.0}"#.into(),
        r#"{"name":"spot","type":"spot","color":[1.0,1.0,1.0],"intensity":4.0,"spot":{"innerConeAngle":0.2,"outerConeAngle":0.5}}"#.into(),
        r#"{"name":"sun","type":"directional","color":[1.0,1.0,0.9],"intensity":0.3}"#.into(),
    ];
    doc.cameras.push(
        r#"{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1,"zfar":50.0,"aspectRatio":1.333}}"#.into(),
    );
    let mut floor_n = node("floor", Some(0));
    floor_n.scale = Some([6.0, 1.0, 6.0]);
    let mut ball_n = node("ball", Some(1));
    ball_n.translation = Some([0.0, 1.0, 0.0]);
    let mut key = node("key light", None);
    key.translation = Some([2.0, 3.0, 2.0]);
    key.light = Some(0);
    let mut fill = node("fill light", None);
    fill.translation = Some([-3.0, 2.0, 1.0]);
    fill.light = Some(1);
    // The spot hangs at (0, 4, 0) and points straight down: −Z rotated −90° about X.
    let mut spot = node("spot light", None);
    spot.translation = Some([0.0, 4.0, 0.0]);
    spot.rotation = Some([-(0.5f32).sqrt(), 0.0, 0.0, (0.5f32).sqrt()]);
    spot.light = Some(2);
    let mut sun = node("sun", None);
    sun.rotation = Some([-0.3826834, 0.0, 0.0, 0.9238795]); // −45° about X: light travels down and forward
    sun.light = Some(3);
    let mut cam = node("camera", None);
    cam.translation = Some([0.0, 2.0, 6.0]);
    cam.rotation = Some([-0.0998334, 0.0, 0.0, 0.9950042]); // tilted down by ~11.5°
    cam.camera = Some(0);
    doc.nodes = vec![floor_n, ball_n, key, fill, spot, sun, cam];
    doc.roots = (0..7).collect();
    doc
}

/// Every primitive mode and index type: a strip (u8 indices), a fan (non-indexed), a triangle
/// list (u32 indices, no normals), points and lines (skipped), under a node hierarchy whose
/// root uses a matrix.
fn primitives_doc() -> Doc {
    let quad = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]];
    let strip = Prim {
        positions: quad.clone(),
        normals: Some(vec![[0.0, 0.0, 1.0]; 4]),
        indices: Some(Indices::U8(vec![0, 1, 2, 3])),
        mode: 5,
        ..Prim::default()
    };
    let fan_pos = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [-1.0, 1.0, 0.0]];
    let fan = Prim { positions: fan_pos, mode: 6, ..Prim::default() };
    let list = Prim {
        positions: quad.clone(),
        indices: Some(Indices::U32(vec![0, 1, 2, 2, 1, 3])),
        mode: 4,
        ..Prim::default()
    };
    let points = Prim { positions: quad.clone(), mode: 0, ..Prim::default() };
    let lines = Prim { positions: quad, mode: 1, ..Prim::default() };
    let mut doc = Doc { meshes: vec![vec![strip, fan], vec![list, points, lines]], ..Doc::default() };
    let mut root = node("root", None);
    // Translate by (10, 0, 0) and scale by 2, as a column-major matrix.
    root.matrix = Some([2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.0, 10.0, 0.0, 0.0, 1.0]);
    root.children = vec![1, 2];
    let mut a = node("strip and fan", Some(0));
    a.translation = Some([0.0, 1.0, 0.0]);
    let mut b = node("list, points, lines", Some(1));
    b.rotation = Some([0.0, 0.0, (0.5f32).sqrt(), (0.5f32).sqrt()]); // 90° about Z
    doc.nodes = vec![root, a, b];
    doc.roots = vec![0];
    doc
}

fn expected_files() -> Vec<(&'static str, Vec<u8>)> {
    let metal = |c: &str, m: f32, r: f32| {
        format!(
            r#"{{"pbrMetallicRoughness":{{"baseColorFactor":{c},"metallicFactor":{m:?},"roughnessFactor":{r:?}}}}}"#
        )
    };
    let mut files = Vec::new();
    let (j, _) = writer::write(&single(sphere(24, 48), Some(&metal("[0.8,0.8,0.8,1.0]", 0.0, 0.5))), Buffer::Embedded);
    files.push(("sphere.gltf", j.into_bytes()));
    let (j, _) = writer::write(&single(plane(16), None), Buffer::Embedded);
    files.push(("plane.gltf", j.into_bytes()));
    let (j, b) =
        writer::write(&single(torus(1.0, 0.35, 64, 24), Some(&metal("[0.9,0.6,0.2,1.0]", 0.0, 0.4))), Buffer::Glb);
    files.push(("torus.glb", writer::glb(&j, &b)));
    let (j, b) = writer::write(&single(cube(), None), Buffer::External("cube.bin"));
    files.push(("cube.gltf", j.into_bytes()));
    files.push(("cube.bin", b));
    let (j, _) = writer::write(&lights_doc(), Buffer::Embedded);
    files.push(("lights.gltf", j.into_bytes()));
    let (j, _) = writer::write(&primitives_doc(), Buffer::Embedded);
    files.push(("primitives.gltf", j.into_bytes()));
    files
}

#[test]
fn generated_models_match_the_committed_files() {
    let dir = models_dir();
    let bless = std::env::var_os("BLESS").is_some_and(|v| v == "1");
    let mut stale = Vec::new();
    for (name, bytes) in expected_files() {
        let path = dir.join(name);
        if bless {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &bytes).unwrap();
        } else if std::fs::read(&path).ok().as_deref() != Some(&bytes[..]) {
            stale.push(path.display().to_string());
        }
    }
    assert!(stale.is_empty(), "missing or different (regenerate with BLESS=1): {stale:?}");
}
