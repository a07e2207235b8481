//! Scene files (TOML): the format, and its parser.
//!
#![doc = include_str!("../../docs/scene-format.md")]

mod fields;
mod parse;

mod textures;

pub use parse::{
    MAX_IMAGE_SIDE, ObjectDesc, SceneFile, TextureFile, TextureFiles, euler_deg, parse_scene, parse_scene_with,
};
pub(crate) use textures::{Context as TextureContext, ObjectTextures};
