//! render-wgpu: the wgpu (version 30) backend. It draws the very same backend-neutral
//! [`material::Frame`] as raster-cpu, headless (render to a texture, read back) or into a window
//! surface, and agrees with it pixel for pixel within a small tolerance.
//!
//! # Design
//! - WGSL lives in `shaders/*.wgsl`: `lighting.wgsl` mirrors lighting-math's `shade_point`
//!   (every hard case of the f32 path) and is concatenated in front of both `render.wgsl` (the
//!   flat, Gouraud and Phong pipelines) and `shade.wgsl` (a compute pass used to check the WGSL
//!   lighting against lighting-math's f64 reference, see [`Renderer::shade_points`]).
//! - Lights are [`LightRaw`]s read in a loop, from one of two places: a uniform array of
//!   [`raw::UNIFORM_LIGHT_CAPACITY`] (170) lights for the frames of specialised pipelines that
//!   have no more, else a texture of six `Rgba32Float` texels a light, 256 lights a row (any
//!   number of lights up to 256 × the device's largest texture side). Both are places that
//!   lavapipe reads at an index that differs between pixels with gathers, where it loads a
//!   storage buffer lane by lane with a branch per lane: 8 point lights per pixel at 1080p went
//!   from 365 to 242 ms a frame with the uniform array, 1,000 lights from storage to texels
//!   took 0.88 times as long.
//! - Pipelines are specialised to what a frame uses ([`ShaderVariant`], override constants of
//!   `lighting.wgsl`): code for light kinds, falloffs, cones, terms and options that no light of
//!   the frame, or no colour of the draw's material, uses is not compiled in, so a frame of
//!   directional lights runs no attenuation or cone code and a material without specular colour
//!   no specular code; the fragment shaders contain only the output encoding of their target
//!   (clamp, encode or decode: [`raw::OutputMode`]). On a CPU driver such as lavapipe every branch costs both of its sides
//!   (the lanes of a pixel group are masked, not skipped), so code that is not there is the
//!   only code that costs nothing. The variants give the pixels of the generic pipeline
//!   ([`Renderer::set_specialisation`]`(false)`), bit for bit. Pipelines are cached per (shading
//!   mode, culling, mirroring, depth pre-pass, textured, target format, variant) and built once;
//!   light counts and positions never pick another variant (the count only through whether it
//!   fits the uniform window).
//! - Each mesh is uploaded once and kept while it lives: one buffer of its vertices, read as
//!   vertex attributes by indexed (Gouraud, Phong) draws and from storage by flat draws, which
//!   read whole triangles.
//!   Flat triangles are lit once each, by a compute pass (`cs_flat`) before the render pass, as
//!   raster-cpu lights them: the face normal `cross(p1 − p0, p2 − p0)` in the mesh's winding
//!   (negated for mirrored draws) at the centroid, with the mean vertex colour; no provoking
//!   vertex is involved. Gouraud and Phong draws are indexed, so each vertex is shaded about once.
//! - Phong pixels are shaded once: a depth pre-pass of the Phong draws (`@invariant` positions),
//!   then shading with the depth test "equal", like raster-cpu's resolve-then-shade tiles. With
//!   light culling the pre-pass is a render pass of its own, and the culling pass between it and
//!   the shading pass cuts each tile's light list to the depths the pre-pass left there.
//! - Phong fragments take the draw's material colours and shininess from `flat` inputs the
//!   vertex shader copies from the draw's uniform, not from the uniform itself: lavapipe
//!   (Mesa 22.3) loads each float of a uniform a fragment shader reads lane by lane, eight loads
//!   a float even at a constant offset, while a flat input is broadcast from the triangle's
//!   setup. The same words, so the same pixels.
//! - Headless renders of an RGBA8 image alone go to an 8-bit target (`Rgba8UnormSrgb` for sRGB
//!   encoding) read back as the image, 4 bytes a pixel. When the frame's `extras` ask for the
//!   linear colour, they go to an `Rgba32Float` target instead, read back and encoded on the
//!   CPU by `material::Encoding` (raster-cpu's encoder); the `Depth32Float` depth buffer is read
//!   back only when `extras` ask for it (rows padded to [`wgpu::COPY_BYTES_PER_ROW_ALIGNMENT`]).
//! - Conventions are raster-cpu's (and the GPU's): pixel centres at half-integers, top-left fill
//!   rule, depth 0..1 with a less test, counter-clockwise front faces (clockwise for mirrored
//!   transforms, which so keep their front faces).
//! - Non-finite vertices are left to the GPU's clipper (raster-cpu drops such triangles).
//! - Textures ([`material::Textures`], whose doc is the semantics): a textured draw uses
//!   pipeline variants of its own, built from `textured.wgsl` (a module compiled when a frame
//!   first has a textured draw), so untextured draws run the very shaders, bindings and uniforms
//!   they did before textures existed. Each `Texture` is uploaded once with every mip level of
//!   material's chain (`Rgba8UnormSrgb` for sRGB colour, `Rgba8Unorm` for linear data), kept
//!   while its `Arc` lives; samplers are cached by value, `mipmap: None` as mipmap filter
//!   nearest with `lod_max_clamp` 0.25 (Vulkan's non-mipmapped minification: level 0, min
//!   filter). A draw's texture uniform holds each texture's set and `KHR_texture_transform` as a
//!   2×3 affine map; a mesh's texture coordinates (and tangents, for normal maps) are uploaded
//!   when a textured draw first needs them. Phong pixels scale m_d (after the vertex colour), m_a
//!   and m_e by their texels and take the normal map's N; Gouraud vertices and flat faces keep
//!   the part of the lighting the base texture scales apart from the rest, and each pixel is
//!   `scaled · base + rest + m_e · emissive`. An alpha mask discards in the depth pre-pass as in
//!   the shading passes, so what lies behind a cut pixel shows. Textures are sampled with
//!   `textureSample` (λ from the 2×2 quad's derivatives, where raster-cpu's are analytic; both
//!   within the parity tolerance).
//! - Nothing panics on a frame: wgpu's errors go to an uncaptured-error handler and come back as
//!   [`GpuError`], as does a lost device; limits are checked before they are hit.
//!
//! # Example
//! ```
//! use glam::Vec3;
//! use lighting_math::Light;
//! use material::{Draw, Frame, Material, Mesh, Output, ShadingMode};
//! use std::sync::Arc;
//!
//! let mesh = Mesh {
//!     positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
//!     normals: vec![Vec3::Z; 3],
//!     indices: vec![0, 1, 2],
//!     ..Mesh::default()
//! };
//! let frame = Frame {
//!     output: Output { width: 32, height: 32, ..Output::default() },
//!     lights: vec![Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)],
//!     draws: vec![Draw::new(Arc::new(mesh), glam::Mat4::IDENTITY, Material::default(), ShadingMode::Phong)],
//!     ..Frame::default()
//! };
//! match render_wgpu::Renderer::new() {
//!     Ok(mut gpu) => {
//!         let image = gpu.render(&frame).expect("render");
//!         let centre = ((16 * 32 + 16) * 4) as usize;
//!         assert!(image.rgba8[centre] > 200); // lit head-on: 0.8 diffuse
//!         assert_eq!(image.rgba8[0], 0); // background
//!     }
//!     Err(e) if std::env::var("KAPPA_REQUIRE_GPU").as_deref() == Ok("1") => panic!("no GPU: {e}"),
//!     Err(e) => println!("skipped, no GPU adapter: {e}"),
//! }
//! ```

mod compute;
mod context;
mod cull;
mod error;
mod frame_data;
mod layouts;
mod light_texels;
mod meshes;
pub mod raw;
mod renderer;
pub mod shaders;
mod surface;
mod targets;
mod texture_params;
mod textures;
mod variant;

pub use compute::ShadeInput;
pub use cull::TileLights;
pub use error::GpuError;
pub use raw::{LightRaw, to_raw};
pub use renderer::Renderer;
pub use surface::{Presented, WindowSurface};
pub use variant::ShaderVariant;
pub use wgpu;

/// The renderer can move to (and be shared with) other threads, e.g. inside a backend enum.
const _: fn() = || {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<Renderer>();
};
