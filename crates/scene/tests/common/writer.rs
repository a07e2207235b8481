//! A tiny glTF 2.0 writer for generated test assets: one buffer, one bufferView per accessor.
#![allow(dead_code)]

use std::fmt::Write;

pub enum Indices {
    U8(Vec<u8>),
    U16(Vec<u16>),
    U32(Vec<u32>),
}

#[derive(Default)]
pub struct Prim {
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    /// RGBA as floats, or as normalized u8 when `colors_u8`.
    pub colors: Option<Vec<[f32; 4]>>,
    pub colors_u8: bool,
    pub indices: Option<Indices>,
    /// glTF mode: 0 points, 1 lines, 4 triangles, 5 strip, 6 fan.
    pub mode: u32,
    pub material: Option<usize>,
    /// `TEXCOORD_0` and `TEXCOORD_1` (floats).
    pub uv0: Option<Vec<[f32; 2]>>,
    pub uv1: Option<Vec<[f32; 2]>>,
    /// `TANGENT` (floats, w = ±1).
    pub tangents: Option<Vec<[f32; 4]>>,
}

/// An image: a URI (a file beside the asset), or bytes in a bufferView with their MIME type.
pub enum Image {
    Uri(String),
    View { bytes: Vec<u8>, mime: &'static str },
}

#[derive(Default)]
pub struct Node {
    pub name: String,
    pub mesh: Option<usize>,
    pub translation: Option<[f32; 3]>,
    pub rotation: Option<[f32; 4]>,
    pub scale: Option<[f32; 3]>,
    pub matrix: Option<[f32; 16]>,
    pub light: Option<usize>,
    pub camera: Option<usize>,
    pub children: Vec<usize>,
}

#[derive(Default)]
pub struct Doc {
    pub meshes: Vec<Vec<Prim>>,
    pub nodes: Vec<Node>,
    pub roots: Vec<usize>,
    /// Raw JSON objects.
    pub materials: Vec<String>,
    pub lights: Vec<String>,
    pub cameras: Vec<String>,
    /// Raw JSON objects.
    pub textures: Vec<String>,
    pub samplers: Vec<String>,
    pub images: Vec<Image>,
    /// Extensions used besides KHR_lights_punctual (written when there are lights).
    pub extensions_used: Vec<String>,
}

pub enum Buffer<'a> {
    Embedded,
    External(&'a str),
    Glb,
}

struct Out {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

fn fmt_f(v: f32) -> String {
    let s = format!("{v}");
    if s.contains('.') || s.contains('e') { s } else { format!("{s}.0") }
}

fn arr(v: &[f32]) -> String {
    format!("[{}]", v.iter().map(|x| fmt_f(*x)).collect::<Vec<_>>().join(","))
}

impl Out {
    fn push(&mut self, bytes: &[u8], component: u32, ty: &str, count: usize, extra: &str) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.views.push(format!("{{\"buffer\":0,\"byteOffset\":{offset},\"byteLength\":{}}}", bytes.len()));
        let view = self.views.len() - 1;
        self.accessors.push(format!(
            "{{\"bufferView\":{view},\"componentType\":{component},\"count\":{count},\"type\":\"{ty}\"{extra}}}"
        ));
        self.accessors.len() - 1
    }

    /// A bufferView of `bytes` with no accessor (an image); its index.
    fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.views.push(format!("{{\"buffer\":0,\"byteOffset\":{offset},\"byteLength\":{}}}", bytes.len()));
        self.views.len() - 1
    }

    fn floats<const N: usize>(&mut self, v: &[[f32; N]], ty: &str) -> usize {
        let bytes: Vec<u8> = v.iter().flatten().flat_map(|f| f.to_le_bytes()).collect();
        self.push(&bytes, 5126, ty, v.len(), "")
    }

    fn vec3(&mut self, v: &[[f32; 3]], with_bounds: bool) -> usize {
        let bytes: Vec<u8> = v.iter().flatten().flat_map(|f| f.to_le_bytes()).collect();
        let extra = if with_bounds {
            let mut lo = [f32::INFINITY; 3];
            let mut hi = [f32::NEG_INFINITY; 3];
            for p in v {
                for i in 0..3 {
                    lo[i] = lo[i].min(p[i]);
                    hi[i] = hi[i].max(p[i]);
                }
            }
            format!(",\"min\":{},\"max\":{}", arr(&lo), arr(&hi))
        } else {
            String::new()
        };
        self.push(&bytes, 5126, "VEC3", v.len(), &extra)
    }
}

pub fn base64(data: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in data.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= c.len() {
                s.push(T[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn prim_json(p: &Prim, out: &mut Out) -> String {
    let mut attrs = format!("\"POSITION\":{}", out.vec3(&p.positions, true));
    if let Some(n) = &p.normals {
        write!(attrs, ",\"NORMAL\":{}", out.vec3(n, false)).unwrap();
    }
    if let Some(c) = &p.colors {
        let a = if p.colors_u8 {
            let bytes: Vec<u8> = c.iter().flatten().map(|f| (f * 255.0).round() as u8).collect();
            out.push(&bytes, 5121, "VEC4", c.len(), ",\"normalized\":true")
        } else {
            let bytes: Vec<u8> = c.iter().flatten().flat_map(|f| f.to_le_bytes()).collect();
            out.push(&bytes, 5126, "VEC4", c.len(), "")
        };
        write!(attrs, ",\"COLOR_0\":{a}").unwrap();
    }
    for (name, uv) in [("TEXCOORD_0", &p.uv0), ("TEXCOORD_1", &p.uv1)] {
        if let Some(uv) = uv {
            write!(attrs, ",\"{name}\":{}", out.floats(uv, "VEC2")).unwrap();
        }
    }
    if let Some(t) = &p.tangents {
        write!(attrs, ",\"TANGENT\":{}", out.floats(t, "VEC4")).unwrap();
    }
    let mut s = format!("{{\"attributes\":{{{attrs}}},\"mode\":{}", p.mode);
    if let Some(ix) = &p.indices {
        let a = match ix {
            Indices::U8(v) => out.push(v, 5121, "SCALAR", v.len(), ""),
            Indices::U16(v) => {
                out.push(&v.iter().flat_map(|i| i.to_le_bytes()).collect::<Vec<_>>(), 5123, "SCALAR", v.len(), "")
            }
            Indices::U32(v) => {
                out.push(&v.iter().flat_map(|i| i.to_le_bytes()).collect::<Vec<_>>(), 5125, "SCALAR", v.len(), "")
            }
        };
        write!(s, ",\"indices\":{a}").unwrap();
    }
    if let Some(m) = p.material {
        write!(s, ",\"material\":{m}").unwrap();
    }
    s.push('}');
    s
}

fn node_json(n: &Node) -> String {
    let mut f = vec![format!("\"name\":\"{}\"", n.name)];
    if let Some(m) = n.mesh {
        f.push(format!("\"mesh\":{m}"));
    }
    if let Some(t) = n.translation {
        f.push(format!("\"translation\":{}", arr(&t)));
    }
    if let Some(r) = n.rotation {
        f.push(format!("\"rotation\":{}", arr(&r)));
    }
    if let Some(s) = n.scale {
        f.push(format!("\"scale\":{}", arr(&s)));
    }
    if let Some(m) = n.matrix {
        f.push(format!("\"matrix\":{}", arr(&m)));
    }
    if let Some(c) = n.camera {
        f.push(format!("\"camera\":{c}"));
    }
    if let Some(l) = n.light {
        f.push(format!("\"extensions\":{{\"KHR_lights_punctual\":{{\"light\":{l}}}}}"));
    }
    if !n.children.is_empty() {
        f.push(format!("\"children\":{:?}", n.children));
    }
    format!("{{{}}}", f.join(","))
}

/// The JSON text and the binary buffer.
pub fn write(doc: &Doc, buffer: Buffer) -> (String, Vec<u8>) {
    let mut out = Out { bin: Vec::new(), views: Vec::new(), accessors: Vec::new() };
    let meshes: Vec<String> = doc
        .meshes
        .iter()
        .map(|prims| {
            let p: Vec<String> = prims.iter().map(|p| prim_json(p, &mut out)).collect();
            format!("{{\"primitives\":[{}]}}", p.join(","))
        })
        .collect();
    let images: Vec<String> = doc
        .images
        .iter()
        .map(|i| match i {
            Image::Uri(u) => format!("{{\"uri\":\"{u}\"}}"),
            Image::View { bytes, mime } => format!("{{\"bufferView\":{},\"mimeType\":\"{mime}\"}}", out.view(bytes)),
        })
        .collect();
    while !out.bin.len().is_multiple_of(4) {
        out.bin.push(0);
    }
    let uri = match buffer {
        Buffer::Embedded => format!(",\"uri\":\"data:application/octet-stream;base64,{}\"", base64(&out.bin)),
        Buffer::External(name) => format!(",\"uri\":\"{name}\""),
        Buffer::Glb => String::new(),
    };
    let nodes: Vec<String> = doc.nodes.iter().map(node_json).collect();
    let mut json = String::from("{\"asset\":{\"version\":\"2.0\",\"generator\":\"kappa test-asset generator\"}");
    let lights = if doc.lights.is_empty() { None } else { Some("KHR_lights_punctual".to_string()) };
    let used: Vec<String> = lights.into_iter().chain(doc.extensions_used.iter().cloned()).collect();
    if !used.is_empty() {
        write!(json, ",\"extensionsUsed\":{used:?}").unwrap();
    }
    if !doc.lights.is_empty() {
        write!(json, ",\"extensions\":{{\"KHR_lights_punctual\":{{\"lights\":[{}]}}}}", doc.lights.join(",")).unwrap();
    }
    write!(json, ",\"scene\":0,\"scenes\":[{{\"nodes\":{:?}}}]", doc.roots).unwrap();
    write!(json, ",\"nodes\":[{}]", nodes.join(",")).unwrap();
    write!(json, ",\"meshes\":[{}]", meshes.join(",")).unwrap();
    if !doc.materials.is_empty() {
        write!(json, ",\"materials\":[{}]", doc.materials.join(",")).unwrap();
    }
    if !doc.cameras.is_empty() {
        write!(json, ",\"cameras\":[{}]", doc.cameras.join(",")).unwrap();
    }
    for (key, list) in [("textures", &doc.textures), ("samplers", &doc.samplers), ("images", &images)] {
        if !list.is_empty() {
            write!(json, ",\"{key}\":[{}]", list.join(",")).unwrap();
        }
    }
    write!(json, ",\"accessors\":[{}]", out.accessors.join(",")).unwrap();
    write!(json, ",\"bufferViews\":[{}]", out.views.join(",")).unwrap();
    write!(json, ",\"buffers\":[{{\"byteLength\":{}{uri}}}]}}", out.bin.len()).unwrap();
    (json, out.bin)
}

/// A GLB container of `json` and `bin`.
pub fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b);
    out
}
