//! Screen tiles: their rectangles, the block-major layout of a tile's pixels, and the plan of a
//! frame's tile jobs.
//!
//! A tile's 64×64 pixels are stored block-major: sixteen 16×16 blocks one after the other, each
//! row-major, so that one row of a block (a *lane group*) is 16 consecutive slots (one AVX-512
//! register, two AVX2 ones) and a block is 256 consecutive slots (one batch of the lighting
//! kernel, with the lights culled for that block).

/// Tile side in pixels.
pub const TILE: usize = 64;
/// Side of a block (the lights are culled per block).
pub(crate) const BLOCK: usize = 16;
/// Pixels per tile.
pub(crate) const TILE_PX: usize = TILE * TILE;
/// Pixels per block.
pub(crate) const BLOCK_PX: usize = BLOCK * BLOCK;
/// Blocks per tile.
pub(crate) const BLOCKS: usize = TILE_PX / BLOCK_PX;

/// The slot of local pixel (lx, ly) in a tile's block-major buffers.
#[inline(always)]
pub(crate) fn slot(lx: usize, ly: usize) -> usize {
    ((ly / BLOCK) * (TILE / BLOCK) + lx / BLOCK) * BLOCK_PX + (ly % BLOCK) * BLOCK + lx % BLOCK
}

/// The local pixel of the first slot of lane group `g` (block row), as (lx, ly).
#[inline(always)]
pub(crate) fn group_origin(g: usize) -> (usize, usize) {
    let (b, r) = (g / BLOCK, g % BLOCK);
    ((b % (TILE / BLOCK)) * BLOCK, (b / (TILE / BLOCK)) * BLOCK + r)
}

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

/// One job of the frame's parallel tile loop: the triangles binned to tile `tile`, rendered over
/// `rect` (the whole tile, or a part of a heavy one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Part {
    /// The tile whose bins are read.
    pub tile: u32,
    /// The pixels this job owns (inside that tile).
    pub rect: TileRect,
}

impl Part {
    /// The part in its tile's coordinates, `[x0, y0, x1, y1]` inclusive, and whether it is the
    /// whole tile.
    pub fn local(&self, grid: &Grid) -> ([u8; 4], bool) {
        let t = grid.rect(self.tile as usize);
        let (x0, y0) = ((self.rect.x0 - t.x0) as u8, (self.rect.y0 - t.y0) as u8);
        ([x0, y0, x0 + (self.rect.w - 1) as u8, y0 + (self.rect.h - 1) as u8], self.rect == t)
    }
}

/// Tiles binned fewer triangles than this are never split.
const SPLIT_MIN: usize = 1024;

/// Plans the frame's tile jobs into `parts` (cleared first). `loads[i]` is the number of
/// triangles binned to tile `i`.
///
/// A tile whose load is above its share (a quarter of an even split of the frame's triangles
/// over the threads) would hold up the frame: it is split into parts of 32×32 pixels (16×16
/// with more than 4 threads), each a job that reads the tile's bins (rejecting the triangles
/// outside it by their bounds stored in the bins) and renders its part. Every pixel sees the
/// same triangles in the same order either way, so the image does not depend on the split.
pub(crate) fn plan(grid: &Grid, loads: &[u32], threads: usize, parts: &mut Vec<Part>) {
    parts.clear();
    let total: usize = loads.iter().map(|&l| l as usize).sum();
    let share = (total / (4 * threads.max(1))).max(SPLIT_MIN);
    let side = if threads > 4 { BLOCK as u32 } else { TILE as u32 / 2 };
    for i in 0..grid.len() {
        let rect = grid.rect(i);
        let tile = i as u32;
        if threads <= 1 || (loads.get(i).copied().unwrap_or(0) as usize) <= share {
            parts.push(Part { tile, rect });
            continue;
        }
        for y in (0..rect.h).step_by(side as usize) {
            for x in (0..rect.w).step_by(side as usize) {
                let r = TileRect { x0: rect.x0 + x, y0: rect.y0 + y, w: side.min(rect.w - x), h: side.min(rect.h - y) };
                parts.push(Part { tile, rect: r });
            }
        }
    }
}

/// What a tile slot holds after the attribute pass.
pub(crate) mod kind {
    /// No triangle: background.
    pub const EMPTY: u8 = 0;
    /// Final colour already in `color` (flat and Gouraud).
    pub const DONE: u8 = 1;
    /// Per-pixel: attributes in `pos`, `nrm`, `tint` (and `amb`, `emi` for textured draws),
    /// `draw`; to be lit.
    pub const LIT: u8 = 2;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pixels of the image each part covers, counted.
    fn coverage(grid: &Grid, parts: &[Part]) -> Vec<u32> {
        let mut n = vec![0u32; (grid.width * grid.height) as usize];
        for p in parts {
            let t = grid.rect(p.tile as usize);
            assert!(p.rect.x0 >= t.x0 && p.rect.x1() <= t.x1() && p.rect.y0 >= t.y0 && p.rect.y1() <= t.y1());
            for y in p.rect.y0..=p.rect.y1() {
                for x in p.rect.x0..=p.rect.x1() {
                    n[(y * grid.width + x) as usize] += 1;
                }
            }
        }
        n
    }

    #[test]
    fn a_heavy_tile_is_split_and_every_pixel_has_one_job() {
        let grid = Grid::new(200, 100); // 4×2 tiles, the last column 8 pixels wide
        let mut loads = vec![10u32; grid.len()];
        loads[1] = 100_000; // a full tile
        loads[7] = 100_000; // the bottom-right corner tile: 8×36 pixels
        let mut parts = Vec::new();
        for (threads, side) in [(2, 32), (16, 16)] {
            plan(&grid, &loads, threads, &mut parts);
            assert!(coverage(&grid, &parts).iter().all(|&c| c == 1));
            let of = |t: u32| parts.iter().filter(|p| p.tile == t).map(|p| p.rect).collect::<Vec<_>>();
            assert_eq!(of(1).len(), (64 / side) * (64 / side));
            assert!(of(1).iter().all(|r| r.w == side as u32 && r.h == side as u32));
            assert_eq!(of(7).len(), 36usize.div_ceil(side));
            assert_eq!(of(0), vec![grid.rect(0)]);
            let p = parts.iter().find(|p| p.tile == 1 && p.rect.x0 > 64).unwrap();
            assert_eq!(p.local(&grid), ([side as u8, 0, 2 * side as u8 - 1, side as u8 - 1], false));
        }
        // Even loads, a heavy tile below the minimum, or one thread: one job per tile.
        let mut light = vec![10u32; grid.len()];
        light[1] = 1000;
        for (loads, threads) in [(vec![100_000; grid.len()], 2), (light, 2), (loads, 1)] {
            plan(&grid, &loads, threads, &mut parts);
            assert_eq!(parts.len(), grid.len(), "loads {loads:?}, {threads} threads");
        }
        assert_eq!(grid.rect(1), Part { tile: 1, rect: grid.rect(1) }.rect);
        assert!(Part { tile: 1, rect: grid.rect(1) }.local(&grid).1);
    }

    #[test]
    fn slots_are_a_block_major_permutation() {
        let mut seen = vec![false; TILE_PX];
        for ly in 0..TILE {
            for lx in 0..TILE {
                let s = slot(lx, ly);
                assert!(!seen[s]);
                seen[s] = true;
            }
        }
        for g in 0..TILE_PX / BLOCK {
            let (lx, ly) = group_origin(g);
            assert_eq!(slot(lx, ly), g * BLOCK);
            assert_eq!(slot(lx + BLOCK - 1, ly), g * BLOCK + BLOCK - 1);
        }
    }
}
