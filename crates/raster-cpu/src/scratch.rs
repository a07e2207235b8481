//! The per-thread scratch buffers a tile is rendered in (block-major, see [`crate::tile`]).

use crate::attrs::{PREP_CACHE, Prep};
use crate::lights::Culler;
use crate::texturing::common::TexPrep;
use crate::tile::{BLOCK_PX, TILE_PX, kind};
use lighting_math::Lighting;

/// One thread's buffers for rendering a tile (block-major, see the module docs), allocated
/// once and reused for every tile and frame.
pub(crate) struct TileScratch {
    /// Depth.
    pub z: Box<[f32; TILE_PX]>,
    /// Visible triangle id, or [`crate::attrs::NONE`].
    pub ids: Box<[u32; TILE_PX]>,
    /// What the slot holds ([`kind`]).
    pub kind: Box<[u8; TILE_PX]>,
    /// Draw of a per-pixel slot.
    pub draw: Box<[u32; TILE_PX]>,
    /// World position of a per-pixel slot (x, y, z arrays).
    pub pos: Box<[[f32; TILE_PX]; 3]>,
    /// Normal of a per-pixel slot (flipped for two-sided back faces, not normalised).
    pub nrm: Box<[[f32; TILE_PX]; 3]>,
    /// Diffuse modulation of a per-pixel slot: vertex colour times base texel.
    pub tint: Box<[[f32; TILE_PX]; 3]>,
    /// Ambient modulation of a per-pixel slot of a textured draw (base texel).
    pub amb: Box<[[f32; TILE_PX]; 3]>,
    /// Emissive modulation of a per-pixel slot of a textured draw (emissive texel).
    pub emi: Box<[[f32; TILE_PX]; 3]>,
    /// Linear colour.
    pub color: Box<[[f32; TILE_PX]; 3]>,
    /// Output of one lighting batch.
    pub out: Box<[[f32; BLOCK_PX]; 3]>,
    /// The attribute pass's cache of prepared triangles (direct-mapped by id; its tags live on
    /// the pass's stack).
    pub prep: Box<[Prep; PREP_CACHE]>,
    /// Texture data of the textured triangles in the attribute pass's cache (same slots).
    pub tex_prep: Box<[TexPrep; PREP_CACHE]>,
    /// Culls the tile's lights per block (into indices: no light is copied).
    pub culler: Culler,
    /// The lights of the tile being shaded, when the frame has many (see `shade::light_blocks`).
    pub tile_lighting: Lighting,
    /// Culls the frame's lights per tile.
    pub tile_culler: Culler,
}

impl core::fmt::Debug for TileScratch {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("TileScratch").finish_non_exhaustive()
    }
}

impl Default for TileScratch {
    fn default() -> Self {
        TileScratch {
            z: Box::new([1.0; TILE_PX]),
            ids: Box::new([u32::MAX; TILE_PX]),
            kind: Box::new([kind::EMPTY; TILE_PX]),
            draw: Box::new([0; TILE_PX]),
            pos: Box::new([[0.0; TILE_PX]; 3]),
            nrm: Box::new([[0.0; TILE_PX]; 3]),
            tint: Box::new([[1.0; TILE_PX]; 3]),
            color: Box::new([[0.0; TILE_PX]; 3]),
            out: Box::new([[0.0; BLOCK_PX]; 3]),
            // The textured draws' buffers last, so that the others keep their places in memory
            // (and their cache behaviour) whether or not a frame has textures.
            amb: Box::new([[1.0; TILE_PX]; 3]),
            emi: Box::new([[1.0; TILE_PX]; 3]),
            prep: Box::new([Prep::default(); PREP_CACHE]),
            tex_prep: Box::new([TexPrep::default(); PREP_CACHE]),
            culler: Culler::default(),
            tile_lighting: Lighting::default(),
            tile_culler: Culler::default(),
        }
    }
}
