//! The generated meshes of the benchmark scenes (`assets/bench/*.toml`): UV spheres of
//! 3 000, 65 024, 100 000 and 1 000 000 triangles as binary glTF files, in `assets/bench/generated/`
//! (git-ignored). `cargo run --release --example bench_meshes` writes them; `kappa report`
//! writes the missing ones itself, so that it runs on a fresh checkout.
//!
//! The files are deterministic: the same bytes on every run and machine. Each holds one mesh
//! node with POSITION, NORMAL (the exact sphere normals) and `u32` indices; the front faces are
//! counter-clockwise seen from outside, as glTF has them.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// One generated mesh: file name, rings (from pole to pole) and segments (around the axis).
/// A sphere of `rings × segments` has `2 · segments · (rings − 1)` triangles (the pole rows are
/// fans).
pub const SPHERES: [(&str, u32, u32); 4] = [
    ("sphere-3k.glb", 31, 50),
    ("sphere-65k.glb", 128, 256),
    ("sphere-100k.glb", 101, 500),
    ("sphere-1m.glb", 501, 1000),
];

/// A unit UV sphere: positions (= normals) and triangle indices.
pub fn sphere(rings: u32, segments: u32) -> (Vec<[f32; 3]>, Vec<u32>) {
    let mut pos = Vec::with_capacity(((rings + 1) * (segments + 1)) as usize);
    for r in 0..=rings {
        let theta = f64::from(r) / f64::from(rings) * PI;
        for s in 0..=segments {
            let phi = f64::from(s) / f64::from(segments) * 2.0 * PI;
            pos.push([(theta.sin() * phi.cos()) as f32, theta.cos() as f32, (-theta.sin() * phi.sin()) as f32]);
        }
    }
    let w = segments + 1;
    let mut idx = Vec::with_capacity((6 * segments * rings) as usize);
    for r in 0..rings {
        for s in 0..segments {
            let (a, b) = (r * w + s, (r + 1) * w + s);
            // Row 0 starts at the north pole and the last row ends at the south pole: there, one
            // triangle of each quad has two vertices on the pole and no area; leave it out.
            if r > 0 {
                idx.extend_from_slice(&[a, b, a + 1]);
            }
            if r + 1 < rings {
                idx.extend_from_slice(&[a + 1, b, b + 1]);
            }
        }
    }
    (pos, idx)
}

/// A binary glTF 2.0 file with one node, one mesh and one triangle-list primitive whose normals
/// equal its positions (a unit sphere).
pub fn glb(name: &str, pos: &[[f32; 3]], idx: &[u32]) -> Vec<u8> {
    let mut bin = Vec::with_capacity(pos.len() * 24 + idx.len() * 4);
    for _attribute in 0..2 {
        for p in pos {
            for c in p {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    for i in idx {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    let (n, v) = (pos.len(), pos.len() * 12);
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for p in pos {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let json = format!(
        concat!(
            r#"{{"asset":{{"version":"2.0","generator":"kappa examples/bench_meshes.rs"}},"#,
            r#""scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0,"name":"{name}"}}],"#,
            r#""meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1}},"indices":2,"mode":4}}]}}],"#,
            r#""buffers":[{{"byteLength":{len}}}],"bufferViews":["#,
            r#"{{"buffer":0,"byteOffset":0,"byteLength":{v},"target":34962}},"#,
            r#"{{"buffer":0,"byteOffset":{v},"byteLength":{v},"target":34962}},"#,
            r#"{{"buffer":0,"byteOffset":{v2},"byteLength":{ib},"target":34963}}],"accessors":["#,
            r#"{{"bufferView":0,"componentType":5126,"count":{n},"type":"VEC3","min":{lo:?},"max":{hi:?}}},"#,
            r#"{{"bufferView":1,"componentType":5126,"count":{n},"type":"VEC3"}},"#,
            r#"{{"bufferView":2,"componentType":5125,"count":{ni},"type":"SCALAR"}}]}}"#
        ),
        name = name,
        len = bin.len(),
        v = v,
        v2 = 2 * v,
        ib = idx.len() * 4,
        n = n,
        ni = idx.len(),
        lo = lo,
        hi = hi,
    );
    let mut j = json.into_bytes();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    // The binary chunk is a multiple of 4 already (f32 and u32 elements only).
    let total = 12 + 8 + j.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// Writes every mesh into `dir` (created if needed); returns each file with its vertex and
/// triangle counts.
pub fn write_all(dir: &Path) -> std::io::Result<Vec<(PathBuf, usize, usize)>> {
    std::fs::create_dir_all(dir)?;
    let mut out = Vec::new();
    for (file, rings, segments) in SPHERES {
        let (pos, idx) = sphere(rings, segments);
        let path = dir.join(file);
        std::fs::write(&path, glb(file.trim_end_matches(".glb"), &pos, &idx))?;
        out.push((path, pos.len(), idx.len() / 3));
    }
    Ok(out)
}

/// Writes the meshes into `dir` unless every one is there already.
pub fn ensure(dir: &Path) -> std::io::Result<()> {
    if SPHERES.iter().all(|(f, ..)| dir.join(f).is_file()) {
        return Ok(());
    }
    write_all(dir).map(|_| ())
}
