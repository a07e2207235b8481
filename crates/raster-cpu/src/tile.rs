//! Screen tiles: their rectangles, and the split of row-major images into per-tile row slices.

/// Tile side in pixels.
pub const TILE: usize = 64;

/// A tile's pixel rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct TileRect {
    /// Left pixel.
    pub x0: u32,
    /// Top pixel.
    pub y0: u32,
    /// Width (≤ TILE).
    pub w: u32,
    /// Height (≤ TILE).
    pub h: u32,
}

impl TileRect {
    /// Rightmost pixel (inclusive).
    pub fn x1(&self) -> u32 {
        self.x0 + self.w - 1
    }
    /// Bottom pixel (inclusive).
    pub fn y1(&self) -> u32 {
        self.y0 + self.h - 1
    }
}

/// The tile grid of an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Grid {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Tiles per row.
    pub tiles_x: u32,
    /// Tiles per column.
    pub tiles_y: u32,
}

impl Grid {
    /// The grid covering a `width`×`height` image.
    pub fn new(width: u32, height: u32) -> Grid {
        let t = TILE as u32;
        Grid { width, height, tiles_x: width.div_ceil(t), tiles_y: height.div_ceil(t) }
    }
    /// Number of tiles.
    pub fn len(&self) -> usize {
        (self.tiles_x * self.tiles_y) as usize
    }
    /// The rectangle of tile `i` (row-major).
    pub fn rect(&self, i: usize) -> TileRect {
        let t = TILE as u32;
        let (tx, ty) = (i as u32 % self.tiles_x, i as u32 / self.tiles_x);
        let (x0, y0) = (tx * t, ty * t);
        TileRect { x0, y0, w: t.min(self.width - x0), h: t.min(self.height - y0) }
    }
}

/// Splits a row-major image of `per_px` elements per pixel into each tile's row slices.
pub(crate) fn split_rows<'a, T>(buf: &'a mut [T], grid: &Grid, per_px: usize) -> Vec<Vec<&'a mut [T]>> {
    let mut tiles: Vec<Vec<&'a mut [T]>> = (0..grid.len()).map(|_| Vec::with_capacity(TILE)).collect();
    let row_len = grid.width as usize * per_px;
    for (y, row) in buf.chunks_mut(row_len).enumerate() {
        let base = (y / TILE) * grid.tiles_x as usize;
        for (tx, seg) in row.chunks_mut(TILE * per_px).enumerate() {
            tiles[base + tx].push(seg);
        }
    }
    tiles
}
