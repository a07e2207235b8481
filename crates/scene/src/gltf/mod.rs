//! glTF 2.0 loading (`.gltf` with external or embedded buffers, `.glb`).
//!
//! The file is parsed and validated by the `gltf` crate from a byte slice; buffers and images
//! are resolved here ([`uri`]): `data:` URIs, the GLB binary chunk (and buffer views, for
//! images), and files inside the asset's folder only (no `..`, no absolute paths, no schemes
//! such as `http:`). Every accessor is checked against its buffer before it is read
//! ([`accessor`]), and every image's size against the limits before it is decoded
//! ([`images`]), so malformed files are errors, never panics or large allocations.
//!
//! What is loaded: every mesh node of the default scene (scene 0 when none is named), with its
//! node transform (TRS or matrix) and hierarchy; triangle lists, strips and fans (strips and
//! fans become lists; points and lines are skipped and reported); u8, u16 and u32 indices and
//! non-indexed primitives; sparse accessors; normals (computed, area-weighted, when missing);
//! `COLOR_0` vertex colours, which multiply the diffuse colour; `TEXCOORD_0` and `TEXCOORD_1`
//! (float, or normalized unsigned byte or short); `TANGENT` (ignored, as the specification
//! says, when `NORMAL` is missing); metallic-roughness factors through
//! [`material::Material::from_metallic_roughness`] (a primitive without a material gets
//! kappa's default material, 0.8 grey, rather than glTF's default fully-metallic one, which
//! maps to no diffuse at all), the emissive factor times `KHR_materials_emissive_strength`;
//! the base colour, emissive and normal textures with their samplers, `KHR_texture_transform`
//! and `alphaMode` `MASK` ([`textures`] documents the mapping), PNG and JPEG images decoded
//! once per colour space and shared; MikkTSpace tangents ([`crate::tangents`]) for
//! normal-mapped primitives without `TANGENT`; `KHR_lights_punctual` lights ([`light`]
//! documents the mapping); perspective cameras. A file may require only those three
//! extensions. Metallic-roughness and occlusion textures, `BLEND` (drawn opaque), skins, morph
//! targets, animations and orthographic cameras are ignored and reported.

pub mod accessor;
pub mod images;
pub mod light;
pub mod primitive;
pub mod textures;
pub mod uri;

use glam::{DMat4, Mat4, Quat, Vec3};
use gltf::Document;
use lighting_math::Light;
use material::texture::Textures;
use material::{Camera, Material, MetallicRoughness};
use std::collections::HashMap;
use std::path::Path;

use crate::bounds::Aabb;
use crate::components::{MeshHandle, Transform};
use crate::error::{ErrorKind, LoadError, Location};
use crate::limits::Limits;
use primitive::PrimitiveOut;
use textures::{KindFail, Loader};

/// The far plane of a glTF perspective camera without `zfar` (an infinite projection), or
/// 10 × `znear` when that is farther.
pub const DEFAULT_ZFAR: f32 = 1000.0;

/// One drawable primitive.
#[derive(Clone, Debug)]
pub struct AssetPrimitive {
    /// The mesh, shared between the nodes that instance it.
    pub mesh: MeshHandle,
    /// Its material.
    pub material: Material,
    /// Its material's textures ([`Textures::NONE`] for none), fitted to the mesh
    /// ([`textures::fit`]).
    pub textures: Textures,
    /// Where it is in the file: `meshes[.0].primitives[.1]`.
    pub index: (usize, usize),
}

/// One node of the default scene.
#[derive(Clone, Debug)]
pub struct AssetNode {
    /// The node's name, or `nodes[i]`.
    pub name: String,
    /// The parent, an index into [`GltfAsset::nodes`] (parents come before their children).
    pub parent: Option<usize>,
    /// The local transform.
    pub transform: Transform,
    /// The primitives of the node's mesh.
    pub primitives: Vec<AssetPrimitive>,
    /// A `KHR_lights_punctual` light, in node space.
    pub light: Option<Light>,
    /// A perspective camera, in node space (eye at the origin, looking down −Z).
    pub camera: Option<Camera>,
}

/// What the loader left out.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GltfReport {
    /// Primitives not drawn (points, lines), with the reason.
    pub skipped_primitives: Vec<String>,
    /// Features present in the file that kappa ignores (skins, animations, occlusion
    /// textures, …), images no drawn material uses that cannot be read, and textures left out
    /// of a primitive.
    pub ignored: Vec<String>,
}

/// A loaded glTF file: the nodes of its default scene.
#[derive(Clone, Debug, Default)]
pub struct GltfAsset {
    /// Nodes in depth-first order.
    pub nodes: Vec<AssetNode>,
    /// What was left out.
    pub report: GltfReport,
}

impl GltfAsset {
    /// The model-to-asset matrix of every node (the product of the transforms up to the root).
    pub fn global_matrices(&self) -> Vec<DMat4> {
        let mut out: Vec<DMat4> = Vec::with_capacity(self.nodes.len());
        for n in &self.nodes {
            let parent = n.parent.and_then(|p| out.get(p).copied()).unwrap_or(DMat4::IDENTITY);
            out.push(parent * n.transform.matrix());
        }
        out
    }

    /// The bounding box of every primitive under `root · node transforms`.
    pub fn bounds(&self, root: Mat4) -> Option<Aabb> {
        let globals = self.global_matrices();
        self.nodes
            .iter()
            .zip(globals)
            .flat_map(|(n, g)| {
                n.primitives.iter().filter_map(move |p| p.mesh.bounds()?.transformed(root * g.as_mat4()))
            })
            .reduce(Aabb::union)
    }

    /// The number of triangles drawn (over every node, instancing included).
    pub fn triangle_count(&self) -> usize {
        self.nodes.iter().flat_map(|n| &n.primitives).map(|p| p.mesh.mesh().triangle_count()).sum()
    }

    /// The lights, in node space.
    pub fn lights(&self) -> impl Iterator<Item = &Light> {
        self.nodes.iter().filter_map(|n| n.light.as_ref())
    }
}

/// Loads a `.gltf` or `.glb` file; buffers are resolved relative to its folder. Within the
/// default [`Limits`].
pub fn load_gltf(path: &Path) -> Result<GltfAsset, LoadError> {
    load_gltf_with(path, &Limits::default())
}

/// [`load_gltf`] within `limits`.
pub fn load_gltf_with(path: &Path, limits: &Limits) -> Result<GltfAsset, LoadError> {
    let bytes = limits.read(path)?;
    load_gltf_slice_with(&bytes, path, limits)
}

/// Loads glTF or GLB bytes; `path` names the file in errors, and its folder is where relative
/// buffer URIs are looked up. Within the default [`Limits`].
pub fn load_gltf_slice(bytes: &[u8], path: &Path) -> Result<GltfAsset, LoadError> {
    load_gltf_slice_with(bytes, path, &Limits::default())
}

/// [`load_gltf_slice`] within `limits`.
pub fn load_gltf_slice_with(bytes: &[u8], path: &Path, limits: &Limits) -> Result<GltfAsset, LoadError> {
    let err = |kind, place: &str, reason: String| LoadError::new(path, kind, place, reason);
    let syntax = |e: gltf::Error| match &e {
        gltf::Error::Deserialize(json) => {
            let at = Location { line: json.line(), column: json.column() };
            err(ErrorKind::Syntax, "", format!("not a glTF or GLB file: {e}")).at(Some(at))
        }
        gltf::Error::Binary(b) => {
            use gltf::binary::Error as B;
            let place = match b {
                B::ChunkLength { ty, .. } | B::ChunkType(ty) => format!("GLB {ty:?} chunk"),
                B::UnknownChunkType(_) => "GLB chunk".to_string(),
                B::Io(_) | B::Version(_) | B::Magic(_) | B::Length { .. } => "GLB header".to_string(),
            };
            err(ErrorKind::Syntax, &place, format!("not a glTF or GLB file: {e}"))
        }
        _ => err(ErrorKind::Syntax, "", format!("not a glTF or GLB file: {e}")),
    };
    // The gltf crate subtracts the 12-byte header from the declared length unchecked (an
    // overflow, a panic in builds with overflow checks): refused here first.
    if bytes.len() >= 12 && bytes.starts_with(b"glTF") {
        let length = u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]);
        if length < 12 {
            let reason =
                format!("not a glTF or GLB file: the declared length {length} is shorter than the 12-byte header");
            return Err(err(ErrorKind::Syntax, "GLB header", reason));
        }
        // The spec's length is the whole file's: bytes past it (or missing) mean a damaged file.
        if length as usize != bytes.len() && length as usize <= bytes.len() {
            let reason = format!("the declared length {length} is not the file's {} bytes", bytes.len());
            return Err(err(ErrorKind::Syntax, "GLB header", reason));
        }
    }
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes).map_err(syntax)?;
    // The gltf crate's validator indexes the POSITION accessor without a bounds check (it
    // panics on an index past the accessors): checked here first.
    check_position_accessors(unchecked.document.as_json()).map_err(|(p, r)| err(ErrorKind::Gltf, &p, r))?;
    let blob = unchecked.blob;
    let document = gltf::Document::from_json(unchecked.document.into_json()).map_err(|e| match &e {
        // The first invalid element's JSON path is the place; the message lists every one.
        gltf::Error::Validation(list) => {
            // A path may carry the value (`extensionsRequired[0] = "…"`): the place is the path.
            let place = list.first().map(|(p, _)| p.to_string()).unwrap_or_default();
            let place = place.split(" = ").next().unwrap_or_default();
            err(ErrorKind::Gltf, place, e.to_string())
        }
        _ => syntax(e),
    })?;
    let gltf = gltf::Gltf { document, blob };
    for ext in gltf.document.extensions_required() {
        if !SUPPORTED_EXTENSIONS.contains(&ext) {
            return Err(err(ErrorKind::Gltf, "extensionsRequired", format!("extension `{ext}` is not supported")));
        }
    }
    let limit = |(p, r): Fail| err(ErrorKind::Limit, &p, r);
    check_sizes(&gltf.document, limits).map_err(limit)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let buffers = load_buffers(&gltf.document, gltf.blob.as_deref(), dir, limits)
        .map_err(|(p, r)| err(ErrorKind::Gltf, &p, r))?;
    let mut unreadable = Vec::new();
    images::check(&gltf.document, &buffers, dir, limits, &mut unreadable).map_err(|(k, p, r)| err(k, &p, r))?;
    let mut loader = Loader::new(&gltf.document, &buffers, dir, limits);
    let mut asset = build_asset(&gltf.document, &buffers, &mut loader).map_err(|(k, p, r)| err(k, &p, r))?;
    asset.report.ignored.extend(unreadable);
    let triangles = asset.triangle_count() as u64;
    Limits::check("triangles", "triangles", triangles, limits.triangles).map_err(|r| limit(("meshes".into(), r)))?;
    let lights = asset.lights().count() as u64;
    Limits::check("lights", "lights", lights, limits.lights).map_err(|r| limit(("KHR_lights_punctual".into(), r)))?;
    Ok(asset)
}

/// The declared buffer bytes, and the node count and depth of the default scene, against
/// `limits` (before any buffer is read or node visited for the asset). Cycles are left to
/// [`build_asset`], which names them.
fn check_sizes(doc: &Document, limits: &Limits) -> Result<(), Fail> {
    for b in doc.buffers() {
        if let gltf::buffer::Source::Uri(uri) = b.source()
            && !uri.starts_with("data:")
        {
            Limits::check("file_bytes", "bytes declared for the file", b.length() as u64, limits.file_bytes)
                .map_err(|r| (format!("buffers[{}]", b.index()), r))?;
        }
    }
    let declared: u64 = doc.buffers().map(|b| b.length() as u64).sum();
    Limits::check("buffer_bytes", "buffer bytes declared", declared, limits.buffer_bytes)
        .map_err(|r| ("buffers".to_string(), r))?;
    let Some(scene) = doc.default_scene().or_else(|| doc.scenes().next()) else { return Ok(()) };
    let mut seen = vec![false; doc.nodes().count()];
    let mut stack: Vec<(gltf::Node, u64)> = scene.nodes().map(|n| (n, 1)).collect();
    let mut nodes = 0u64;
    while let Some((node, depth)) = stack.pop() {
        match seen.get_mut(node.index()) {
            Some(s) if !*s => *s = true,
            _ => continue,
        }
        nodes += 1;
        let place = || format!("nodes[{}]", node.index());
        Limits::check("node_depth", "levels of nodes", depth, limits.node_depth).map_err(|r| (place(), r))?;
        Limits::check("nodes", "nodes", nodes, limits.nodes).map_err(|r| (place(), r))?;
        stack.extend(node.children().map(|c| (c, depth + 1)));
    }
    Ok(())
}

/// Every primitive's POSITION accessor index names an accessor of the file.
fn check_position_accessors(root: &gltf::json::Root) -> Result<(), Fail> {
    use gltf::json::mesh::Semantic;
    use gltf::json::validation::Checked;
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(a) = prim.attributes.get(&Checked::Valid(Semantic::Positions))
                && a.value() >= root.accessors.len()
            {
                return Err((
                    format!("meshes[{m}].primitives[{p}].attributes[\"POSITION\"]"),
                    format!("accessor {} does not exist (the file has {})", a.value(), root.accessors.len()),
                ));
            }
        }
    }
    Ok(())
}

/// The extensions a file may require: every other one is refused.
const SUPPORTED_EXTENSIONS: [&str; 3] =
    ["KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_texture_transform"];

type Fail = (String, String);

fn load_buffers(doc: &Document, blob: Option<&[u8]>, dir: &Path, limits: &Limits) -> Result<Vec<Vec<u8>>, Fail> {
    let mut out = Vec::new();
    for b in doc.buffers() {
        let place = format!("buffers[{}]", b.index());
        let mut data = match b.source() {
            gltf::buffer::Source::Bin => {
                blob.ok_or((place.clone(), "refers to a GLB binary chunk the file lacks".into()))?.to_vec()
            }
            gltf::buffer::Source::Uri(uri) => {
                // A file is read up to its declared length (one byte more shows it is longer).
                let most = (b.length() as u64 + 1).min(limits.file_bytes);
                uri::resolve(uri, dir, most).map_err(|r| (place.clone(), r))?
            }
        };
        if data.len() < b.length() {
            return Err((place, format!("byteLength is {} but the data has {} bytes", b.length(), data.len())));
        }
        data.truncate(b.length());
        out.push(data);
    }
    Ok(out)
}

fn node_transform(node: &gltf::Node) -> Result<Transform, String> {
    let t = match node.transform() {
        gltf::scene::Transform::Decomposed { translation, rotation, scale } => Transform {
            translation: Vec3::from(translation).as_dvec3(),
            rotation: Quat::from_array(rotation).normalize(),
            scale: Vec3::from(scale),
        },
        gltf::scene::Transform::Matrix { matrix } => {
            let m = Mat4::from_cols_array_2d(&matrix);
            if !m.is_finite() {
                return Err("matrix has non-finite values".into());
            }
            if m.determinant().abs() < 1e-20 {
                Transform { translation: m.w_axis.truncate().as_dvec3(), rotation: Quat::IDENTITY, scale: Vec3::ZERO }
            } else {
                let (scale, rotation, translation) = m.to_scale_rotation_translation();
                let t = Transform { translation: translation.as_dvec3(), rotation, scale };
                if !t
                    .matrix()
                    .as_mat4()
                    .abs_diff_eq(m, 1e-3 * m.abs().to_cols_array().iter().fold(1.0f32, |a, b| a.max(*b)))
                {
                    return Err("matrix is not a translation·rotation·scale (glTF forbids shear)".into());
                }
                t
            }
        }
    };
    if !(t.translation.is_finite() && t.rotation.is_finite() && t.scale.is_finite()) {
        return Err("transform has non-finite values".into());
    }
    Ok(t)
}

fn material_of(prim: &gltf::Primitive) -> Result<Material, Fail> {
    let m = prim.material();
    let Some(index) = m.index() else { return Ok(Material::default()) };
    let pbr = m.pbr_metallic_roughness();
    let c = pbr.base_color_factor();
    let mr = MetallicRoughness {
        base_color: Vec3::new(c[0], c[1], c[2]),
        metallic: pbr.metallic_factor(),
        roughness: pbr.roughness_factor(),
        // KHR_materials_emissive_strength scales the emissive factor (HDR emission).
        emissive: Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0),
    };
    Material::from_metallic_roughness(&mr).map_err(|e| (format!("materials[{index}]"), e.to_string()))
}

fn camera_of(node: &gltf::Node, report: &mut GltfReport) -> Result<Option<Camera>, Fail> {
    let Some(cam) = node.camera() else { return Ok(None) };
    let place = format!("cameras[{}]", cam.index());
    match cam.projection() {
        gltf::camera::Projection::Perspective(p) => {
            let (yfov, near) = (p.yfov(), p.znear());
            let far = p.zfar().unwrap_or(DEFAULT_ZFAR.max(near * 10.0));
            if !(yfov > 0.0 && yfov < std::f32::consts::PI) {
                return Err((place, format!("yfov {yfov} is not in (0, π)")));
            }
            if !(near > 0.0 && far > near && far.is_finite()) {
                return Err((place, format!("znear {near} and zfar {far} must satisfy 0 < znear < zfar")));
            }
            let fov_y_deg = yfov.to_degrees();
            Ok(Some(Camera { eye: Vec3::ZERO, target: Vec3::NEG_Z, up: Vec3::Y, fov_y_deg, near, far }))
        }
        gltf::camera::Projection::Orthographic(_) => {
            report.ignored.push(format!("{place}: orthographic cameras are not supported"));
            Ok(None)
        }
    }
}

type PrimCache = HashMap<(usize, usize), Option<AssetPrimitive>>;

fn primitives_of(
    node: &gltf::Node,
    (buffers, loader): (&[Vec<u8>], &mut Loader),
    cache: &mut PrimCache,
    report: &mut GltfReport,
) -> Result<Vec<AssetPrimitive>, KindFail> {
    let Some(mesh) = node.mesh() else { return Ok(Vec::new()) };
    let mut out = Vec::new();
    for prim in mesh.primitives() {
        let key = (mesh.index(), prim.index());
        let entry = match cache.entry(key) {
            std::collections::hash_map::Entry::Occupied(o) => o.into_mut(),
            std::collections::hash_map::Entry::Vacant(v) => {
                v.insert(primitive_of(&prim, key, buffers, loader, report)?)
            }
        };
        if let Some(p) = entry {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Reads primitive `key` = (mesh, primitive) with its material and textures; `None` when it
/// is not drawn (points, lines: reported).
fn primitive_of(
    prim: &gltf::Primitive,
    key: (usize, usize),
    buffers: &[Vec<u8>],
    loader: &mut Loader,
    report: &mut GltfReport,
) -> Result<Option<AssetPrimitive>, KindFail> {
    let place = format!("meshes[{}].primitives[{}]", key.0, key.1);
    let gltf_err = |(p, r): Fail| (ErrorKind::Gltf, p, r);
    let mesh = match primitive::read(prim, buffers, &place).map_err(|r| (ErrorKind::Gltf, place.clone(), r))? {
        PrimitiveOut::Mesh(m) => m,
        PrimitiveOut::Skipped(why) => {
            report.skipped_primitives.push(why);
            return Ok(None);
        }
    };
    let material = material_of(prim).map_err(gltf_err)?;
    let textures = loader.material(&prim.material(), &mut report.ignored)?;
    let (mesh, textures) =
        textures::fit(mesh, textures, &place, &mut report.ignored).map_err(|r| (ErrorKind::Gltf, place.clone(), r))?;
    Ok(Some(AssetPrimitive { mesh: MeshHandle::new(mesh), material, textures, index: key }))
}

fn note_ignored(doc: &Document, report: &mut GltfReport) {
    let counts = [("skins", doc.skins().count()), ("animations", doc.animations().count())];
    for (what, n) in counts {
        if n > 0 {
            report.ignored.push(format!("{n} {what} (not supported)"));
        }
    }
    if doc.meshes().any(|m| m.primitives().any(|p| p.morph_targets().next().is_some())) {
        report.ignored.push("morph targets (not supported)".into());
    }
}

fn build_asset(doc: &Document, buffers: &[Vec<u8>], loader: &mut Loader) -> Result<GltfAsset, KindFail> {
    let gltf_err = |(p, r): Fail| (ErrorKind::Gltf, p, r);
    let scene = doc.default_scene().or_else(|| doc.scenes().next()).ok_or((
        ErrorKind::Gltf,
        "scenes".to_string(),
        "the file has no scene".to_string(),
    ))?;
    let mut asset = GltfAsset::default();
    note_ignored(doc, &mut asset.report);
    let mut seen = vec![false; doc.nodes().count()];
    let mut cache = PrimCache::new();
    let mut stack: Vec<(gltf::Node, Option<usize>)> = scene.nodes().map(|n| (n, None)).collect();
    stack.reverse();
    while let Some((node, parent)) = stack.pop() {
        let i = node.index();
        let place = format!("nodes[{i}]");
        match seen.get_mut(i) {
            Some(s) if !*s => *s = true,
            _ => {
                return Err((
                    ErrorKind::Gltf,
                    place,
                    "is reached twice: the node hierarchy has a cycle or a node with two parents".into(),
                ));
            }
        }
        let transform = node_transform(&node).map_err(|r| (ErrorKind::Gltf, place.clone(), r))?;
        let light = match node.light() {
            Some(l) => Some(
                light::map(&l)
                    .map_err(|r| (ErrorKind::Gltf, format!("KHR_lights_punctual.lights[{}]", l.index()), r))?,
            ),
            None => None,
        };
        let camera = camera_of(&node, &mut asset.report).map_err(gltf_err)?;
        let primitives = primitives_of(&node, (buffers, loader), &mut cache, &mut asset.report)?;
        let name = node.name().map_or_else(|| place.clone(), str::to_string);
        let me = asset.nodes.len();
        asset.nodes.push(AssetNode { name, parent, transform, primitives, light, camera });
        let children: Vec<_> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|c| (c, Some(me))));
    }
    Ok(asset)
}
