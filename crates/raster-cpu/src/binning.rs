//! Binning: the triangles (in submission order) that may cover each tile.
//!
//! Each setup chunk bins its own triangles, in parallel with the others, right after setting
//! them up: a counting sort by tile over the range of tiles the chunk touches. A tile's list is
//! then the concatenation of its lists in every chunk, in chunk order, which is submission order.

use crate::tile::{Grid, TILE};
use crate::tri::{Tri, tri_id};

/// One chunk's triangle ids grouped by tile, reused from frame to frame.
#[derive(Debug, Default)]
pub(crate) struct ChunkBins {
    /// The first tile (row-major index) of the range the chunk touches.
    first: u32,
    /// `ids[start[t - first]..start[t - first + 1]]` are tile t's triangles.
    start: Vec<u32>,
    /// Triangle ids, grouped by tile, ascending within a tile.
    ids: Vec<u32>,
    /// Beside each id: the triangle's pixel bounds clipped to the tile, in the tile's own
    /// coordinates (x0, y0, x1, y1 in 0..64), so that a part of a heavy tile rejects the
    /// triangles outside it without reading their records.
    boxes: Vec<[u8; 4]>,
    /// Scratch: (tile, id, box) in triangle order.
    pairs: Vec<(u32, u32, [u8; 4])>,
}

/// `[x0, y0, x1, y1]` (inclusive pixels, inside tile (tx, ty)) in the tile's coordinates.
fn local(r: [i32; 4], tx: i32, ty: i32) -> [u8; 4] {
    let t = TILE as i32;
    [(r[0] - tx * t) as u8, (r[1] - ty * t) as u8, (r[2] - tx * t) as u8, (r[3] - ty * t) as u8]
}

impl ChunkBins {
    /// Bins `tris`, the triangles of chunk `chunk`, into the tiles of `grid`. A tile gets a
    /// triangle when the triangle's pixel bounds overlap it and no edge function is negative
    /// over the whole tile.
    pub fn fill(&mut self, chunk: usize, tris: &[Tri], grid: &Grid) {
        self.pairs.clear();
        let t = TILE as i32;
        let (mut lo, mut hi) = (u32::MAX, 0u32);
        for (l, tri) in tris.iter().enumerate() {
            let id = tri_id(chunk, l);
            let [x0, y0, x1, y1] = tri.bbox;
            let (tx0, ty0, tx1, ty1) = (x0 / t, y0 / t, x1 / t, y1 / t);
            lo = lo.min(ty0 as u32 * grid.tiles_x + tx0 as u32);
            hi = hi.max(ty1 as u32 * grid.tiles_x + tx1 as u32);
            if tx0 == tx1 && ty0 == ty1 {
                // Inside one tile: its pixel bounds already overlap it.
                self.pairs.push((ty0 as u32 * grid.tiles_x + tx0 as u32, id, local(tri.bbox, tx0, ty0)));
                continue;
            }
            for ty in ty0..=ty1 {
                for tx in tx0..=tx1 {
                    let rect = [(tx * t).max(x0), (ty * t).max(y0), (tx * t + t - 1).min(x1), (ty * t + t - 1).min(y1)];
                    if may_cover(tri, rect) {
                        self.pairs.push((ty as u32 * grid.tiles_x + tx as u32, id, local(rect, tx, ty)));
                    }
                }
            }
        }
        self.start.clear();
        self.ids.clear();
        self.boxes.clear();
        if self.pairs.is_empty() {
            self.first = 0;
            return;
        }
        self.first = lo;
        let span = (hi - lo + 1) as usize;
        self.start.resize(span + 1, 0);
        for &(tile, ..) in &self.pairs {
            self.start[(tile - lo) as usize + 1] += 1;
        }
        for i in 1..self.start.len() {
            self.start[i] += self.start[i - 1];
        }
        self.ids.resize(self.pairs.len(), 0);
        self.boxes.resize(self.pairs.len(), [0; 4]);
        // Scatter in triangle order: each tile's ids stay ascending. `start[k]` runs ahead as a
        // cursor, ending where tile k + 1 begins; shifted back below.
        for &(tile, id, b) in &self.pairs {
            let k = (tile - lo) as usize;
            self.ids[self.start[k] as usize] = id;
            self.boxes[self.start[k] as usize] = b;
            self.start[k] += 1;
        }
        for i in (1..self.start.len()).rev() {
            self.start[i] = self.start[i - 1];
        }
        self.start[0] = 0;
    }

    /// The chunk's triangles that may cover tile `tile`, ascending.
    #[inline(always)]
    pub fn tile(&self, tile: usize) -> &[u32] {
        &self.ids[self.range(tile)]
    }

    /// The triangles of [`ChunkBins::tile`] with their bounds in the tile ([`ChunkBins::boxes`]).
    #[inline(always)]
    pub fn tile_boxes(&self, tile: usize) -> (&[u32], &[[u8; 4]]) {
        let r = self.range(tile);
        (&self.ids[r.clone()], &self.boxes[r])
    }

    fn range(&self, tile: usize) -> core::ops::Range<usize> {
        let Some(k) = (tile as u32).checked_sub(self.first) else { return 0..0 };
        match (self.start.get(k as usize), self.start.get(k as usize + 1)) {
            (Some(&a), Some(&b)) => a as usize..b as usize,
            _ => 0..0,
        }
    }
}

/// False when some edge is outside over the whole pixel rectangle (the edge functions are
/// affine, so their maximum is at a corner).
fn may_cover(tri: &Tri, r: [i32; 4]) -> bool {
    tri.edges.iter().all(|e| {
        let x = if e.a > 0 { r[2] } else { r[0] } as i64;
        let y = if e.b > 0 { r[3] } else { r[1] } as i64;
        e.at(x, y) + e.bias >= 0
    })
}
