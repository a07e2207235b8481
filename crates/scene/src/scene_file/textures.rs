//! `[object.material]`'s texture files, applied to the model an object draws: the files are
//! decoded once per colour space for the whole scene ([`crate::gltf::images::decode`], within
//! the limits), and every primitive of the object that has `TEXCOORD_0` gets them (set 0,
//! default sampler), with MikkTSpace tangents where a normal map meets a mesh without tangents.
//! Primitives without `TEXCOORD_0` are left without them (noted); a model none of whose
//! primitives has it is an error.

use material::texture::{ColorSpace, NormalMap, Texture, TextureRef};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::parse::{TextureFile, TextureFiles};
use crate::components::MeshHandle;
use crate::error::{ErrorKind, LoadError};
use crate::gltf::{AssetPrimitive, GltfAsset, images};
use crate::limits::Limits;

/// The texture files of a scene and the meshes given tangents for them, shared between objects.
#[derive(Default)]
pub(crate) struct ObjectTextures {
    textures: HashMap<(PathBuf, ColorSpace), Arc<Texture>>,
    /// Meshes with generated tangents, by the address of the mesh they were made from.
    tangents: HashMap<usize, MeshHandle>,
}

/// The scene file, the object's index and the limits, for errors and reading.
pub(crate) struct Context<'a> {
    /// The scene file.
    pub scene: &'a Path,
    /// The object's index in `[[object]]`.
    pub object: usize,
    /// The model the object draws.
    pub model: &'a Path,
    /// The limits of the load.
    pub limits: &'a Limits,
}

impl Context<'_> {
    fn error(&self, key: &str, file: &TextureFile, kind: ErrorKind, reason: String) -> LoadError {
        let place = format!("object[{}].material.{key}", self.object);
        LoadError::new(self.scene, kind, place, reason).at(file.at)
    }
}

/// A loaded texture file: its field, where it is given, and the texture.
type Loaded = Option<(&'static str, TextureFile, Arc<Texture>)>;

/// The three texture files of an object, loaded.
struct Files {
    base: Loaded,
    emissive: Loaded,
    normal: Loaded,
    ambient_set: bool,
}

impl Files {
    /// The first file given (for errors about them all).
    fn first(&self) -> Option<(&'static str, &TextureFile)> {
        [&self.base, &self.emissive, &self.normal].into_iter().flatten().next().map(|(k, f, _)| (*k, f))
    }
}

impl ObjectTextures {
    /// `asset` with the texture files applied to every primitive that can read them (`None`
    /// when there are none to apply); what was left out goes to `notes`.
    pub(crate) fn apply(
        &mut self,
        asset: &GltfAsset,
        files: &TextureFiles,
        cx: &Context,
        notes: &mut Vec<String>,
    ) -> Result<Option<GltfAsset>, LoadError> {
        if files.is_empty() {
            return Ok(None);
        }
        let mut load = |key: &'static str, file: &Option<TextureFile>, space| match file {
            Some(f) => self.load(key, f, space, cx).map(|t| Some((key, f.clone(), t))),
            None => Ok(None),
        };
        let loaded = Files {
            base: load("diffuse_texture", &files.diffuse, ColorSpace::Srgb)?,
            emissive: load("emissive_texture", &files.emissive, ColorSpace::Srgb)?,
            normal: load("normal_texture", &files.normal, ColorSpace::Linear)?,
            ambient_set: files.ambient_set,
        };
        let mut prims = asset.nodes.iter().flat_map(|n| &n.primitives).peekable();
        if let Some((key, file)) = loaded.first()
            && prims.peek().is_some()
            && prims.all(|p| p.mesh.mesh().uv0.is_none())
        {
            let reason = format!("`{}` has no texture coordinates (TEXCOORD_0) to read it with", cx.model.display());
            return Err(cx.error(key, file, ErrorKind::Field, reason));
        }
        let mut out = asset.clone();
        for p in out.nodes.iter_mut().flat_map(|n| n.primitives.iter_mut()) {
            self.texture(p, &loaded, cx, notes)?;
        }
        Ok(Some(out))
    }

    /// Gives primitive `p` the files (the ambient choice only, noted, when it has no
    /// `TEXCOORD_0`), and tangents for a normal map.
    fn texture(
        &mut self,
        p: &mut AssetPrimitive,
        files: &Files,
        cx: &Context,
        notes: &mut Vec<String>,
    ) -> Result<(), LoadError> {
        if files.ambient_set {
            p.textures.ambient_from_base = false;
        }
        if let Some((key, _)) = files.first()
            && p.mesh.mesh().uv0.is_none()
        {
            let ((m, i), o) = (p.index, cx.object);
            notes.push(format!("object[{o}]: meshes[{m}].primitives[{i}] has no TEXCOORD_0: {key} not applied"));
            return Ok(());
        }
        let t = &mut p.textures;
        if let Some((.., tex)) = &files.base {
            t.base = Some(TextureRef::new(tex.clone()));
        }
        if let Some((.., tex)) = &files.emissive {
            t.emissive = Some(TextureRef::new(tex.clone()));
        }
        if let Some((key, file, tex)) = &files.normal {
            t.normal = Some(NormalMap { texture: TextureRef::new(tex.clone()), scale: 1.0 });
            if p.mesh.mesh().tangents.is_none() {
                p.mesh = self.with_tangents(&p.mesh).map_err(|r| cx.error(key, file, ErrorKind::Field, r))?;
            }
        }
        Ok(())
    }

    fn with_tangents(&mut self, mesh: &MeshHandle) -> Result<MeshHandle, String> {
        let key = Arc::as_ptr(mesh.mesh()) as usize;
        if let Some(m) = self.tangents.get(&key) {
            return Ok(m.clone());
        }
        let m = MeshHandle::new(crate::tangents::generate(mesh.mesh(), 0)?);
        self.tangents.insert(key, m.clone());
        Ok(m)
    }

    /// The texture `file` (field `key`) decoded in `space`, once per scene.
    fn load(
        &mut self,
        key: &str,
        file: &TextureFile,
        space: ColorSpace,
        cx: &Context,
    ) -> Result<Arc<Texture>, LoadError> {
        if let Some(t) = self.textures.get(&(file.path.clone(), space)) {
            return Ok(t.clone());
        }
        let shown = file.path.display();
        if !file.path.is_file() {
            return Err(cx.error(key, file, ErrorKind::Field, format!("cannot read `{shown}`: no such file")));
        }
        let bytes =
            cx.limits.read(&file.path).map_err(|e| cx.error(key, file, e.kind, format!("`{shown}`: {}", e.reason)))?;
        let texture = images::decode(&bytes, None, space, cx.limits).map_err(|(kind, r)| {
            let kind = if kind == ErrorKind::Limit { kind } else { ErrorKind::Field };
            cx.error(key, file, kind, format!("`{shown}`: {r}"))
        })?;
        let texture = Arc::new(texture);
        self.textures.insert((file.path.clone(), space), texture.clone());
        Ok(texture)
    }
}
