//! Textures: decoded images with their mip chains, samplers, texture-coordinate transforms, and
//! the textures a draw binds.
//!
//! # Conventions
//! - Texture coordinates follow glTF: (0, 0) is the top-left corner of the image's first texel,
//!   u grows to the right and v downwards; texel (i, j) covers `[i, i+1) / width ×
//!   [j, j+1) / height`, its centre at half-integers.
//! - Colour textures ([`ColorSpace::Srgb`]) store sRGB-encoded 8-bit texels; every texel is
//!   decoded to linear before it is filtered, as GPUs sample `*UnormSrgb` formats. Alpha and
//!   [`ColorSpace::Linear`] textures (normal maps) are read as `value / 255`.
//! - Mip levels are made once, when the texture is built: each level halves the previous one
//!   (rounding down, at least 1), every texel the box average of the 2×2 (at an odd edge, 1×2,
//!   2×1 or 1×1) texels under it, averaged in linear space and rounded back to 8 bits. Both
//!   backends use these same levels.
//! - Sampling ([`Sampler::sample`]) follows the Vulkan specification's rules (wrap, nearest and
//!   linear filters, mip level selection from the level of detail λ), so that the CPU
//!   backend agrees with a GPU's texture unit.
//!
//! ```
//! use material::texture::{ColorSpace, Filter, Sampler, Texture, Wrap};
//! use glam::Vec2;
//! // A 2×2 texture: black, white / white, black.
//! let px = [0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255];
//! let tex = Texture::from_rgba8(2, 2, px.to_vec(), ColorSpace::Srgb).unwrap();
//! assert_eq!(tex.level_count(), 2);
//! let nearest = Sampler { mag: Filter::Nearest, ..Sampler::default() };
//! assert_eq!(nearest.sample(&tex, Vec2::new(0.75, 0.25), 0.0).x, 1.0);
//! // Linear filtering at the centre averages the four texels (in linear space).
//! let linear = Sampler { wrap_u: Wrap::ClampToEdge, wrap_v: Wrap::ClampToEdge, ..Sampler::default() };
//! assert_eq!(linear.sample(&tex, Vec2::splat(0.5), 0.0).x, 0.5);
//! ```

mod binding;
mod image;
mod sampler;
mod transform;

pub use binding::{NormalMap, TextureRef, Textures};
pub use image::{ColorSpace, Level, MAX_TEXTURE_SIDE, Texture, TextureError, srgb_to_linear};
pub use sampler::{Filter, Sampler, Wrap, level_of_detail};
pub use transform::UvTransform;
