//! Upper bounds on what loading may produce, so that hostile or mistaken input is an error
//! ([`crate::ErrorKind::Limit`]) rather than an out-of-memory abort or a
//! frame that never ends.

use material::{MAX_IMAGE_PIXELS, MAX_IMAGE_SIDE};

use crate::error::{ErrorKind, LoadError};

/// Upper bounds on a load. Every bound is checked before the memory it guards is allocated
/// (files before they are read, buffers before they are decoded, hierarchies before they are
/// walked), except `triangles` and `lights`, which are counted as the asset is built (its memory
/// is already bounded by `buffer_bytes`).
///
/// [`Limits::default`] admits every real model the project knows of with room to spare; a game
/// that loads player-made files may lower them.
///
/// ```
/// let tight = scene::Limits { triangles: 1_000, ..Default::default() };
/// let big = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models/sphere.gltf");
/// let e = scene::Scene::load_with(&big, &tight).err().unwrap();
/// assert_eq!(e.kind, scene::ErrorKind::Limit);
/// assert!(e.reason.contains("over the limit `triangles` = 1000"), "{e}");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Bytes of any one file read: a scene file, a glTF or GLB file, a buffer or image file
    /// beside it, or a texture file of a scene file.
    pub file_bytes: u64,
    /// Bytes of all the buffers of one glTF asset, as declared (`byteLength`), summed.
    pub buffer_bytes: u64,
    /// Triangles drawn by one asset or scene (instances counted each time they are drawn).
    pub triangles: u64,
    /// Lights of one scene (scene-file lights and glTF `KHR_lights_punctual` lights).
    pub lights: u64,
    /// Nodes of one glTF file's default scene.
    pub nodes: u64,
    /// Depth of a glTF node hierarchy (a root alone is depth 1).
    pub node_depth: u64,
    /// The output image's width and height, each (at most [`MAX_IMAGE_SIDE`]); also the width
    /// and height of each texture image decoded (which are further bounded by
    /// [`material::texture::MAX_TEXTURE_SIDE`]).
    pub image_side: u32,
    /// The output image's pixels, width × height (at most [`MAX_IMAGE_PIXELS`]); also the
    /// pixels of each image of a glTF file (checked from its header before it is decoded) and
    /// of each texture file of a scene file. A decoded texture holds about 5.3 bytes per pixel
    /// (RGBA8 and its mip chain: 4 · 4/3).
    pub image_pixels: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            file_bytes: 2 << 30,
            buffer_bytes: 2 << 30,
            triangles: 100_000_000,
            lights: 100_000,
            nodes: 10_000_000,
            node_depth: 1_000_000,
            image_side: MAX_IMAGE_SIDE,
            image_pixels: MAX_IMAGE_PIXELS,
        }
    }
}

impl Limits {
    /// The names [`Limits::set`] takes, in declaration order.
    pub const NAMES: [&'static str; 8] =
        ["file_bytes", "buffer_bytes", "triangles", "lights", "nodes", "node_depth", "image_side", "image_pixels"];

    /// Sets the limit called `name` (one of [`Limits::NAMES`]) to `value`. The image limits
    /// cannot be raised above the backends' own ([`MAX_IMAGE_SIDE`], [`MAX_IMAGE_PIXELS`]).
    pub fn set(&mut self, name: &str, value: u64) -> Result<(), String> {
        let image = |v: u64, max: u64| {
            if v > max { Err(format!("`{name}` cannot exceed {max}")) } else { Ok(v) }
        };
        match name {
            "file_bytes" => self.file_bytes = value,
            "buffer_bytes" => self.buffer_bytes = value,
            "triangles" => self.triangles = value,
            "lights" => self.lights = value,
            "nodes" => self.nodes = value,
            "node_depth" => self.node_depth = value,
            "image_side" => self.image_side = image(value, MAX_IMAGE_SIDE as u64)? as u32,
            "image_pixels" => self.image_pixels = image(value, MAX_IMAGE_PIXELS)?,
            _ => return Err(format!("unknown limit `{name}`; known: {}", Limits::NAMES.join(", "))),
        }
        Ok(())
    }

    /// The reason of an error: `value` `what` is over the limit `name` = `max`.
    pub(crate) fn exceeded(name: &str, what: &str, value: u64, max: u64) -> String {
        format!("{value} {what}: over the limit `{name}` = {max} (scene::Limits)")
    }

    /// `Err(reason)` when `value` is over `max`.
    pub(crate) fn check(name: &str, what: &str, value: u64, max: u64) -> Result<(), String> {
        if value > max { Err(Limits::exceeded(name, what, value, max)) } else { Ok(()) }
    }

    /// Reads the file at `path`, refused over [`Limits::file_bytes`] before it is read (and
    /// never reading more than the limit, should it grow meanwhile).
    pub(crate) fn read(&self, path: &std::path::Path) -> Result<Vec<u8>, LoadError> {
        use std::io::Read;
        let io = |e: std::io::Error| LoadError::new(path, ErrorKind::Io, "", format!("cannot read: {e}"));
        let file = std::fs::File::open(path).map_err(io)?;
        let size = file.metadata().map_err(io)?.len();
        let over = |size| {
            LoadError::new(path, ErrorKind::Limit, "", Limits::exceeded("file_bytes", "bytes", size, self.file_bytes))
        };
        if size > self.file_bytes {
            return Err(over(size));
        }
        let mut bytes = Vec::with_capacity(size as usize);
        file.take(self.file_bytes + 1).read_to_end(&mut bytes).map_err(io)?;
        if bytes.len() as u64 > self.file_bytes {
            return Err(over(bytes.len() as u64));
        }
        Ok(bytes)
    }
}
