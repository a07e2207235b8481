//! A tiled, SIMD software rasterizer: the default backend of kappa.
//!
//! It draws a backend-neutral [`material::Frame`] (camera, lights, draws of indexed triangle
//! meshes with a material and a [`material::ShadingMode`] each) into a [`material::Rendered`]
//! image: RGBA8 encoded as the frame asks, plus the linear colour and the depth buffer when
//! [`material::Output::extras`] asks for them.
//!
//! # Pipeline
//! Every stage reuses the renderer's buffers: once they have grown to a scene's size, a frame
//! drawn with [`Renderer::render_into`] allocates nothing. Mesh data is read in place.
//! 1. **Vertices**, once per unique vertex, 16 at a time and in parallel: clip-space and
//!    world-space positions, unit world normals, the projection to fixed-point screen positions
//!    and the clip-volume outcode; for Gouraud draws the lit colour, through
//!    [`lighting_math::Lighting::shade_batch`] (8 or 16 lanes) with the lights that may reach
//!    the draw (a textured draw lit twice: the part of the colour its base texture scales, and
//!    the rest; see *Textures* below).
//! 2. **Setup**, in parallel chunks of 2048 triangles: homogeneous clipping (only of triangles
//!    whose vertices leave the near/far planes or the guard band), snapping to fixed point with
//!    [`SUBPIXEL_BITS`] sub-pixel bits, facing from the screen winding (counter-clockwise is
//!    front; swapped for mirrored transforms), optional back-face culling, degenerate and
//!    non-finite triangles dropped; flat triangles lit in one batch per chunk (two for a
//!    textured draw). A triangle refers to its vertices by index (nothing is copied); the new
//!    vertices of clipped ones carry every attribute (texture coordinates and tangents too).
//! 3. **Binning**: each chunk sorts its triangles into [`TILE`]×[`TILE`] tiles right after
//!    setting them up; a tile's list is its lists in every chunk, in submission order.
//! 4. **Tiles**, in parallel (rayon), each in block-major buffers (16×16 blocks, 16-pixel
//!    lane groups) of the thread's scratch. A tile binned more than a quarter of a thread's
//!    even share of the triangles (and at least 1024) is split into 32×32 parts (16×16 with
//!    more than 4 threads), each its own job, so that one heavy tile does not hold up the
//!    frame; every pixel sees the same triangles in the same order, so the image is the same.
//!    - *depth*: coverage (exact edge functions, the top-left fill rule, pixel centres at
//!      half-integers) and the depth test (less), 16 pixels at a time, into a visibility
//!      buffer of triangle ids: the edge functions in exact i32 lanes wherever their values
//!      fit, large triangles 16×16 block by block (blocks outside skipped, blocks inside
//!      filled without edge tests), `f64` lanes for the blocks whose values leave i32 (the
//!      bounds are in the `raster` module's source documentation); triangles of alpha-masked
//!      draws pixel by pixel, each pixel that would win kept only where its base texel's alpha
//!      passes the cutoff;
//!    - *interpolation*: per lane group and visible triangle, perspective-correct barycentrics
//!      from the edge functions and every attribute the mode needs, 16 lanes at a time; for a
//!      textured triangle also the texture coordinates, their screen derivatives and the
//!      texels, lane by lane;
//!    - *shading*: per 16×16 block, the lights that may reach it are culled (by range, spot
//!      cone and facing; see `lights.rs`) into a list of their indices, and runs of rows are lit
//!      in one [`lighting_math::Lighting::shade_batch_subset`] call per material (or
//!      [`lighting_math::Lighting::shade_batch`] where every light may reach), straight from
//!      the buffers, no light copied;
//!    - *encoding*: RGBA8 (and the extras asked for) written straight from the tile.
//!
//! The stages' times and counts of the last frame are in [`Renderer::last_stats`].
//!
//! # Textures
//! A draw's [`material::Textures`] are drawn as their documentation says, in both precisions:
//! - texture coordinates interpolated perspective-correctly, the set each texture names (uv
//!   (0, 0) where the mesh lacks it), then `KHR_texture_transform`;
//! - the level of detail per pixel from the analytic screen-space derivatives of those
//!   coordinates, `∂u/∂x = (∂U/∂x − u·∂Q/∂x) / Q` for `u = U/Q` (U, Q the perspective planes),
//!   mapped by the transform's linear part, through [`material::texture::level_of_detail`] and
//!   [`material::texture::Sampler::sample`] (a GPU's 2×2-quad differences approximate it);
//! - Phong: the base texel multiplies m_d (after the vertex colour) and m_a when
//!   `ambient_from_base`, the emissive texel m_e, and a normal map replaces N (with the mesh's
//!   tangents; without them it is ignored);
//! - Gouraud and flat: the untextured lighting split into the part the base texture scales
//!   (diffuse, and ambient when `ambient_from_base`) and the rest (specular, and ambient
//!   otherwise), both interpolated; per pixel `scaled · base + rest + m_e · emissive`. Normal
//!   maps are ignored;
//! - alpha masks cut in the depth resolve (no colour, no depth), so what is behind shows.
//!
//! Every choice is made per draw or per triangle: an untextured draw runs the same code as
//! before textures existed. The conventions in full are in the `texturing` module's source
//! documentation.
//!
//! [`render_reference`] runs the same rasterization with `f64` interpolation and
//! [`lighting_math::Lighting::shade_f64`]: the yardstick of the accuracy tests.
//!
//! # Example
//! ```
//! use glam::{Mat4, Vec3};
//! use lighting_math::Light;
//! use material::{Draw, Frame, Material, Output, ShadingMode};
//! use std::sync::Arc;
//!
//! let extras = material::Extras { depth: true, ..Default::default() };
//! let mut frame = Frame { output: Output { width: 64, height: 48, extras, ..Output::default() }, ..Frame::default() };
//! frame.lights.push(Light::directional(Vec3::new(-1.0, -1.0, -1.0), Vec3::ONE, 1.0));
//! let sphere = Arc::new(material::shapes::uv_sphere(1.0, 24, 12));
//! frame.draws.push(Draw::new(sphere, Mat4::IDENTITY, Material::default(), ShadingMode::Phong));
//! let mut renderer = raster_cpu::Renderer::new();
//! let image = renderer.render(&frame).unwrap();
//! assert_eq!(image.rgba8.len(), 64 * 48 * 4);
//! let centre = (24 * 64 + 32) as usize;
//! assert!(image.depth[centre] < 1.0, "the sphere covers the centre");
//! assert_eq!(image.depth[0], 1.0, "but not the corner");
//! ```

mod attrs;
mod binning;
mod blend;
mod clip;
mod draw_info;
mod error;
mod lights;
mod pipeline;
mod precision;
mod raster;
mod rows;
mod scratch;
mod setup;
mod shade;
mod simd;
mod split;
mod stats;
#[doc(hidden)]
pub mod testing;
mod texturing;
mod tile;
mod tri;
mod vertex;

pub use error::RasterError;
pub use stats::{RenderStats, StageTimes};
pub use tile::TILE;
pub use tri::SUBPIXEL_BITS;

use lighting_math::SimdLevel;
use material::{Frame, Rendered};
use pipeline::Buffers;
use precision::Precision;

/// The largest image, in pixels (kappa's limit, shared by every backend).
pub use material::MAX_IMAGE_PIXELS as MAX_PIXELS;
/// The largest image side, in pixels (kappa's limit, shared by every backend).
pub use material::MAX_IMAGE_SIDE as MAX_SIDE;

/// The software rasterizer. Holds the SIMD level and the buffers reused from frame to frame;
/// work runs on the current rayon thread pool (the global one unless called inside
/// `ThreadPool::install`).
pub struct Renderer {
    level: SimdLevel,
    buffers: Buffers,
    stats: RenderStats,
    cull_lights: bool,
}

impl core::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Renderer").field("level", &self.level).field("last_stats", &self.stats).finish_non_exhaustive()
    }
}

impl Default for Renderer {
    fn default() -> Self {
        Renderer::new()
    }
}

impl Renderer {
    /// A renderer on the best SIMD level of this CPU ([`SimdLevel::detect`], which honours
    /// `KAPPA_SIMD`).
    pub fn new() -> Renderer {
        Renderer::with_simd(SimdLevel::detect())
    }

    /// A renderer on `level` (lowered to what the CPU supports when shading).
    pub fn with_simd(level: SimdLevel) -> Renderer {
        let level =
            if level.lanes() > SimdLevel::best_available().lanes() { SimdLevel::best_available() } else { level };
        Renderer { level, buffers: Buffers::default(), stats: RenderStats::default(), cull_lights: true }
    }

    /// The SIMD level the per-pixel path runs on.
    pub fn simd_level(&self) -> SimdLevel {
        self.level
    }

    /// Turns the culling of lights per 16×16 block on (the default) or off. Culling leaves out
    /// only lights that contribute exactly zero, so it changes no pixel: off, a frame costs
    /// every light at every pixel (a test's way to check exactly that).
    pub fn set_light_culling(&mut self, on: bool) {
        self.cull_lights = on;
    }

    /// Renders `frame`. Fails only on an unusable output size or camera; malformed meshes are
    /// skipped (see [`RenderStats::draws_skipped`]).
    pub fn render(&mut self, frame: &Frame) -> Result<Rendered, RasterError> {
        let mut image = empty_image();
        self.render_into(frame, &mut image)?;
        Ok(image)
    }

    /// Renders `frame` into `image`, reusing its buffers: once the renderer's and the image's
    /// buffers have grown to a scene's size, drawing it again allocates nothing (an animation
    /// loop's way to skip allocating and clearing tens of megabytes per 1080p frame). Every
    /// field of `image` is overwritten; `linear` and `depth` are filled only when
    /// [`material::Output::extras`] asks for them, and emptied otherwise.
    pub fn render_into(&mut self, frame: &Frame, image: &mut Rendered) -> Result<(), RasterError> {
        let precision = Precision::Fast(self.level);
        self.stats = pipeline::render_frame(frame, precision, self.cull_lights, &mut self.buffers, image)?;
        Ok(())
    }

    /// Counts from the last successful [`Renderer::render`].
    pub fn last_stats(&self) -> RenderStats {
        self.stats
    }
}

/// Renders `frame` with the same rasterization as [`Renderer::render`] but `f64` interpolation
/// and [`lighting_math::Lighting::shade_f64`] everywhere (no light culling), and always fills
/// `linear` and `depth`: the reference the fast path is measured against.
pub fn render_reference(frame: &Frame) -> Result<Rendered, RasterError> {
    let mut image = empty_image();
    pipeline::render_frame(frame, Precision::Reference, false, &mut Buffers::default(), &mut image)?;
    Ok(image)
}

fn empty_image() -> Rendered {
    Rendered { width: 0, height: 0, rgba8: Vec::new(), linear: Vec::new(), depth: Vec::new() }
}
