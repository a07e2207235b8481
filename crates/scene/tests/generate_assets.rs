//! The self-made models under `assets/models/`: generated here, compared byte for byte with
//! the committed files. A missing or different file fails; `BLESS=1` writes them.

mod common;

use common::png;
use common::writer::{self, Buffer, Doc, Image, Indices, Node, Prim};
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

/// A tangent-space normal-map texel of a height field with slopes `dh_dx` (along the image's
/// rows, to the right) and `dh_dy` (down the image): n = normalize(−∂h/∂x, ∂h/∂y, 1), glTF's +Y
/// being up in the image, encoded as (n + 1)/2.
fn normal_texel(dh_dx: f32, dh_dy: f32) -> [u8; 3] {
    let n = glam::Vec3::new(-dh_dx, dh_dy, 1.0).normalize();
    (n * 0.5 + 0.5).to_array().map(|c| (c * 255.0).round() as u8)
}

/// `size`×`size` RGB texels of `f(x, y)`.
fn rgb(size: u32, f: impl Fn(u32, u32) -> [u8; 3]) -> Vec<u8> {
    (0..size).flat_map(|y| (0..size).map(move |x| (x, y))).flat_map(|(x, y)| f(x, y)).collect()
}

/// The normal-mapped cube: `material::shapes::cube` (each face maps the whole texture) without
/// tangents, so that the loader generates them with MikkTSpace; a 4×4 tiling of terracotta and
/// sand tiles with grout, and a normal map raising each tile into a pillow
/// h = k·cos(πs/2)·cos(πt/2) (s, t ∈ (−1, 1) across the tile). Both images beside the file.
fn bumpy_cube() -> (Doc, Vec<u8>, Vec<u8>) {
    let mesh = shapes::cube(0.5);
    let mut p = prim(mesh.clone(), false);
    p.uv0 = Some(mesh.uv0.unwrap().iter().map(|v| v.to_array()).collect());
    p.material = Some(0);
    let color = rgb(64, |x, y| {
        let (i, j) = (x % 16, y % 16);
        if i == 0 || i == 15 || j == 0 || j == 15 {
            [90, 90, 95]
        } else if (x / 16 + y / 16) % 2 == 0 {
            [200, 90, 60]
        } else {
            [225, 190, 130]
        }
    });
    let normal = rgb(64, |x, y| {
        let c = |i: u32| ((i % 16) as f32 + 0.5) / 8.0 - 1.0;
        let (s, t) = (c(x) * std::f32::consts::FRAC_PI_2, c(y) * std::f32::consts::FRAC_PI_2);
        // k·π/2 = 0.6: the steepest slope of a pillow, per unit of s.
        normal_texel(-0.6 * s.sin() * t.cos(), -0.6 * s.cos() * t.sin())
    });
    let doc = Doc {
        meshes: vec![vec![p]],
        nodes: vec![node("bumpy cube", Some(0))],
        roots: vec![0],
        materials: vec![r#"{"name":"bumpy tiles","pbrMetallicRoughness":{"baseColorTexture":{"index":0},"metallicFactor":0.0,"roughnessFactor":0.5},"normalTexture":{"index":1,"scale":1.0}}"#.into()],
        textures: vec![r#"{"source":0}"#.into(), r#"{"source":1}"#.into()],
        images: vec![Image::Uri("bumpy_cube_color.png".into()), Image::Uri("bumpy_cube_normal.png".into())],
        ..Doc::default()
    };
    (doc, png::encode(64, 64, 3, &color), png::encode(64, 64, 3, &normal))
}

/// A unit quad in XY facing +Z, centred at the origin, `uv0` = `scale`·(the whole texture,
/// v down) + `offset`, with tangents along +X.
fn quad(scale: f32, offset: f32, material: usize) -> Prim {
    let corners = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]];
    let uv: Vec<[f32; 2]> =
        corners.iter().map(|c| [scale * (c[0] + 0.5) + offset, scale * (0.5 - c[1]) + offset]).collect();
    Prim {
        positions: corners.iter().map(|c| [c[0], c[1], 0.0]).collect(),
        normals: Some(vec![[0.0, 0.0, 1.0]; 4]),
        uv0: Some(uv),
        tangents: Some(vec![[1.0, 0.0, 0.0, 1.0]; 4]),
        indices: Some(Indices::U16(vec![0, 1, 2, 0, 2, 3])),
        mode: 4,
        material: Some(material),
        ..Prim::default()
    }
}

/// Four quads in a row, one texture feature each, every image a PNG in a bufferView of the GLB:
/// a 4×4 checker (coloured corners) clamped and nearest-sampled over uv [−0.25, 1.25]; the same
/// image mirrored along u, trilinear, through a KHR_texture_transform; an alpha-masked cutout
/// (cutoff 0.4) with an emissive texture on TEXCOORD_1 (the first set turned by 90°); a wave
/// normal map with TANGENTs, read through KHR_texture_transform's texCoord override (set 1,
/// equal to set 0) and scale 3.
fn texture_modes() -> Doc {
    let checker = rgb(4, |x, y| match (x, y) {
        (0, 0) => [220, 40, 40],
        (3, 0) => [40, 200, 60],
        (0, 3) => [40, 80, 220],
        (3, 3) => [230, 210, 40],
        _ if (x + y) % 2 == 0 => [240, 240, 240],
        _ => [30, 30, 30],
    });
    let cutout: Vec<u8> = (0..32u32 * 32)
        .flat_map(|i| {
            let (x, y) = ((i % 32) as f32 + 0.5, (i / 32) as f32 + 0.5);
            let (dx, dy) = (x % 8.0 - 4.0, y % 8.0 - 4.0);
            [230, 120, 40, if dx * dx + dy * dy < 9.0 { 0 } else { 255 }]
        })
        .collect();
    let stripes = rgb(16, |_, y| if (y / 2) % 2 == 0 { [255, 255, 255] } else { [0, 0, 0] });
    let waves = rgb(32, |x, _| {
        let a = std::f32::consts::TAU * (x as f32 + 0.5) / 32.0;
        normal_texel(0.7 * a.cos(), 0.0)
    });
    let view = |bytes: Vec<u8>| Image::View { bytes, mime: "image/png" };
    let mut mask = quad(1.0, 0.0, 2);
    mask.uv1 = mask.uv0.as_ref().map(|uv| uv.iter().map(|t| [t[1], 1.0 - t[0]]).collect());
    let mut waves_quad = quad(1.0, 0.0, 3);
    waves_quad.uv1 = waves_quad.uv0.clone();
    let names = ["clamp nearest", "mirrored transformed", "mask emissive", "waves"];
    let mut nodes = Vec::new();
    for (i, name) in names.iter().enumerate() {
        let mut n = node(name, Some(i));
        n.translation = Some([1.1 * i as f32 - 1.65, 0.0, 0.0]);
        nodes.push(n);
    }
    Doc {
        meshes: vec![vec![quad(1.5, -0.25, 0)], vec![quad(1.0, 0.0, 1)], vec![mask], vec![waves_quad]],
        nodes,
        roots: vec![0, 1, 2, 3],
        materials: vec![
            r#"{"name":"clamp nearest","pbrMetallicRoughness":{"baseColorTexture":{"index":0},"metallicFactor":0.0,"roughnessFactor":0.6}}"#.into(),
            r#"{"name":"mirrored transformed","pbrMetallicRoughness":{"baseColorTexture":{"index":1,"extensions":{"KHR_texture_transform":{"offset":[0.5,0.0],"rotation":0.3,"scale":[2.0,2.0]}}},"metallicFactor":0.0,"roughnessFactor":0.6}}"#.into(),
            r#"{"name":"mask emissive","alphaMode":"MASK","alphaCutoff":0.4,"doubleSided":true,"pbrMetallicRoughness":{"baseColorTexture":{"index":2},"metallicFactor":0.0,"roughnessFactor":0.6},"emissiveTexture":{"index":3,"texCoord":1},"emissiveFactor":[1.0,0.6,0.2]}"#.into(),
            r#"{"name":"waves","pbrMetallicRoughness":{"baseColorFactor":[0.6,0.7,0.9,1.0],"metallicFactor":0.0,"roughnessFactor":0.4},"normalTexture":{"index":4,"scale":0.8,"extensions":{"KHR_texture_transform":{"scale":[3.0,3.0],"texCoord":1}}}}"#.into(),
        ],
        textures: vec![
            r#"{"sampler":0,"source":0}"#.into(),
            r#"{"sampler":1,"source":0}"#.into(),
            r#"{"source":1}"#.into(),
            r#"{"source":2}"#.into(),
            r#"{"sampler":2,"source":3}"#.into(),
        ],
        samplers: vec![
            r#"{"magFilter":9728,"minFilter":9728,"wrapS":33071,"wrapT":33071}"#.into(),
            r#"{"magFilter":9729,"minFilter":9987,"wrapS":33648,"wrapT":10497}"#.into(),
            r#"{"magFilter":9729,"minFilter":9985}"#.into(),
        ],
        images: vec![
            view(png::encode(4, 4, 3, &checker)),
            view(png::encode(32, 32, 4, &cutout)),
            view(png::encode(16, 16, 3, &stripes)),
            view(png::encode(32, 32, 3, &waves)),
        ],
        extensions_used: vec!["KHR_texture_transform".into()],
        ..Doc::default()
    }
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
    let (doc, color, normal) = bumpy_cube();
    let (j, _) = writer::write(&doc, Buffer::Embedded);
    files.push(("bumpy_cube.gltf", j.into_bytes()));
    files.push(("bumpy_cube_color.png", color));
    files.push(("bumpy_cube_normal.png", normal));
    let (j, b) = writer::write(&texture_modes(), Buffer::Glb);
    files.push(("texture_modes.glb", writer::glb(&j, &b)));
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
