//! What the last frame did: counts and the time of each stage.

/// Counts from the last frame a `Renderer` drew.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// Draws skipped because their mesh failed [`material::Mesh::validate`].
    pub draws_skipped: usize,
    /// Triangles submitted by the valid draws.
    pub triangles_in: usize,
    /// Triangles left after culling, clipping and dropping degenerate ones (clipped pieces count
    /// one each).
    pub triangles_rasterized: usize,
    /// Pixels covered by some triangle (each shaded once).
    pub pixels_visible: usize,
    /// Visible pixels lit per pixel (Phong).
    pub pixels_lit: usize,
    /// Lanes the per-pixel lighting kernel evaluated: [`RenderStats::pixels_lit`] plus the idle
    /// lanes of their batches (the shaded pixels per lit pixel are `lanes_shaded / pixels_lit`).
    pub lanes_shaded: usize,
    /// Light evaluations of the per-pixel (Phong) path: for each 16×16 block, its per-pixel
    /// lit pixels times the lights left after culling (by range, spot cone and facing).
    pub pixel_lights: usize,
    /// Jobs of the parallel tile loop: one per tile, plus the extra parts of heavy tiles split
    /// so that one tile does not hold up the frame (see the crate docs).
    pub tile_jobs: usize,
    /// Where the frame's time went.
    pub stages: StageTimes,
}

/// The time of each stage of the last frame, in milliseconds.
///
/// `vertices` and `setup` are wall-clock times of stages that run one after the other (each
/// parallel inside); `binning` runs inside `setup`. The tile stages (`depth`, `interpolation`, `shading`,
/// `encoding`) run interleaved on every thread, so they are CPU times summed over threads;
/// `tiles` is their wall-clock time.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageTimes {
    /// Vertex transform (and Gouraud lighting).
    pub vertices: f64,
    /// Triangle setup (clipping, snapping, edge functions; flat lighting).
    pub setup: f64,
    /// Binning triangles into tiles: done by each setup job right after its triangles, so it
    /// is CPU time summed over threads, within `setup`'s wall-clock time.
    pub binning: f64,
    /// Wall-clock time of the tile stages together.
    pub tiles: f64,
    /// Depth resolve (coverage and depth test), summed over threads.
    pub depth: f64,
    /// Interpolation of the visible pixels' attributes (flat and Gouraud pixels get their
    /// colour here), summed over threads.
    pub interpolation: f64,
    /// Per-pixel lighting (light culling and the lighting kernel), summed over threads.
    pub shading: f64,
    /// Encoding and writing the outputs, summed over threads.
    pub encoding: f64,
}

impl StageTimes {
    /// The stages as `(name, milliseconds)` pairs, in pipeline order.
    pub fn list(&self) -> [(&'static str, f64); 8] {
        [
            ("vertices", self.vertices),
            ("setup", self.setup),
            ("binning (cpu)", self.binning),
            ("tiles (wall)", self.tiles),
            ("depth (cpu)", self.depth),
            ("interpolation (cpu)", self.interpolation),
            ("shading (cpu)", self.shading),
            ("encoding (cpu)", self.encoding),
        ]
    }
}
