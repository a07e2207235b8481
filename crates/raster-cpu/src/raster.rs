//! Coverage and depth: the tile's depth resolve, the one coverage test of every path.
//!
//! # Exact integer coverage
//! A pixel is covered when `E + bias ≥ 0` on all three edges ([`crate::tri::Edge`]): the edge
//! functions of the snapped vertices at the pixel centre, in fixed-point² units. They are exact
//! integers, and they are evaluated exactly on every path:
//! - **i32 lanes** (the common path): a lane group (16 pixels of a block row, two AVX2 or one
//!   AVX-512 register) evaluates `E + bias` incrementally, `E(x + j, y) = E(x, y) + a·j`, a row
//!   `+ b`, in wrapping 32-bit arithmetic. Wrapping arithmetic gives the true value whenever
//!   the true value is in i32's range, whatever the intermediate steps (the sum is taken
//!   modulo 2³²), so the lanes are exact when every value they produce is: a triangle takes
//!   this path over a box when `E + bias` at the four corners of the box's lane groups lies in
//!   `[-2³¹, 2³¹)` for each edge it tests there (an affine function's extremes over a box are
//!   at its corners). The bound holds for every triangle whose lane-group box is at most about
//!   16,000 pixels (`|E| ≤ 2·W·H·2¹⁶` over a W×H box that holds the triangle), which is every
//!   triangle of a dense mesh.
//! - **blocks** (larger triangles): the box is walked 16×16 block by block. A block where some
//!   edge is negative at every corner is skipped; an edge non-negative at every corner is not
//!   tested in the block at all (a block inside all three is a depth-only fill); the edges
//!   crossing it are tested in i32 lanes when the block's corners fit the bound above, which
//!   holds for any edge shorter than about 2,000 pixels (the values of a block an edge
//!   crosses stay within `15·(|a| + |b|)` of zero), and in `f64` lanes otherwise (exact: with
//!   8 sub-pixel bits, the 8,192-pixel guard band and sides of at most 16,384 pixels, a
//!   vertex lies within 2²³ sub-pixel units of any other, so the values stay below 2⁴⁸, far
//!   inside `f64`'s 53 bits).
//! - **tiny** triangles (a box of at most [`TINY`] pixels): pixel by pixel in i64.
//!
//! Every path computes the same predicate on the same integers, so they agree pixel for pixel
//! (the fill-rule and watertightness tests hold on each), and depth is the same arithmetic on
//! every path: the depth plane in `f64` at the lane group's first pixel, rounded to `f32`, then
//! stepped in `f32` across the group. It is not clamped here: at covered pixel centres the
//! plane is a convex combination of the (clipped, in [0, 1]) vertex depths, so it leaves
//! [0, 1] by rounding at most; the output is clamped when written.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::blend::{merge_f32, merge_u32};
use crate::tile::{BLOCK, TILE, TILE_PX, TileRect, slot};
use crate::tri::{DepthPlane, Edge, Tri};

/// Triangles whose pixel bounds (within the tile) hold at most this many pixels are tested pixel
/// by pixel rather than a lane group at a time.
const TINY: i64 = 4;

/// Boxes of more pixels than this are walked block by block (blocks outside skipped, blocks
/// inside filled without edge tests); smaller ones lane group by lane group.
const HIERARCHY_MIN: i64 = 2 * (BLOCK * BLOCK) as i64;

/// The lanes of a lane group.
const L: usize = BLOCK;

/// Lane indices as `i32`.
const LANE_I32: [i32; L] = {
    let mut v = [0; L];
    let mut j = 0;
    while j < L {
        v[j] = j as i32;
        j += 1;
    }
    v
};

/// An edge in i32 lanes over one box: `e` is `E + bias` at the box's first lane-group pixel,
/// `a` and `b` its steps per pixel (wrapped to 32 bits). An edge that holds over the whole box is
/// `e = a = b = 0` (never negative).
#[derive(Clone, Copy, Default)]
struct Lanes32 {
    e: i32,
    a: i32,
    b: i32,
}

/// A box of pixels in absolute coordinates, inclusive, within one tile.
#[derive(Clone, Copy)]
struct PxBox {
    x0: i64,
    x1: i64,
    y0: i64,
    y1: i64,
}

/// Where the tile's buffers start, in absolute pixels.
#[derive(Clone, Copy)]
struct Origin {
    rx: i64,
    ry: i64,
}

impl Origin {
    /// The first pixel of the lane group holding absolute column `x`.
    #[inline(always)]
    fn group_start(&self, x: i64) -> i64 {
        self.rx + (x - self.rx).div_euclid(L as i64) * L as i64
    }
}

/// `E + bias` of `e` at (x, y), in i64 (exact: below 2⁴⁸ in magnitude).
#[inline(always)]
fn value(e: &Edge, x: i64, y: i64) -> i64 {
    e.at(x, y) + e.bias
}

/// The least and greatest `E + bias` of `e` over the box of lane groups `[gx0, gx1] × [y0, y1]`.
#[inline(always)]
fn extremes(e: &Edge, gx0: i64, gx1: i64, y0: i64, y1: i64) -> (i64, i64) {
    let (xlo, xhi) = if e.a >= 0 { (gx0, gx1) } else { (gx1, gx0) };
    let (ylo, yhi) = if e.b >= 0 { (y0, y1) } else { (y1, y0) };
    (value(e, xlo, ylo), value(e, xhi, yhi))
}

/// True when `v` is an i32.
#[inline(always)]
fn fits(v: i64) -> bool {
    v >= i32::MIN as i64 && v <= i32::MAX as i64
}

/// Depth-tests `tri` (index `id`) into the tile's block-major depth and triangle-id buffers
/// (test: less). See the module documentation for the paths it takes.
#[inline(always)]
pub(crate) fn resolve(tri: &Tri, id: u32, rect: &TileRect, depth: &mut [f32; TILE_PX], ids: &mut [u32; TILE_PX]) {
    let b = PxBox {
        x0: (tri.bbox[0] as i64).max(rect.x0 as i64),
        x1: (tri.bbox[2] as i64).min(rect.x1() as i64),
        y0: (tri.bbox[1] as i64).max(rect.y0 as i64),
        y1: (tri.bbox[3] as i64).min(rect.y1() as i64),
    };
    if b.x0 > b.x1 || b.y0 > b.y1 {
        return;
    }
    let o = Origin { rx: rect.x0 as i64, ry: rect.y0 as i64 };
    let area = (b.x1 - b.x0 + 1) * (b.y1 - b.y0 + 1);
    if area <= TINY {
        return tiny(tri, id, b, o, depth, ids);
    }
    if area > HIERARCHY_MIN {
        return blocks(tri, id, b, o, depth, ids);
    }
    let (gx0, gx1) = (o.group_start(b.x0), o.group_start(b.x1) + L as i64 - 1);
    let mut lanes = [Lanes32::default(); 3];
    for (k, e) in tri.edges.iter().enumerate() {
        let (lo, hi) = extremes(e, gx0, gx1, b.y0, b.y1);
        if !(fits(lo) && fits(hi)) {
            return blocks(tri, id, b, o, depth, ids);
        }
        lanes[k] = Lanes32 { e: value(e, gx0, b.y0) as i32, a: e.a as i32, b: e.b as i32 };
    }
    lanes32(&lanes, &tri.depth, id, b, o, depth, ids);
}

/// A tiny triangle (most of a dense mesh's): its few pixels one by one, with the same exact test
/// and the same depth arithmetic as the lanes.
#[inline(always)]
fn tiny(tri: &Tri, id: u32, b: PxBox, o: Origin, depth: &mut [f32; TILE_PX], ids: &mut [u32; TILE_PX]) {
    let p = tri.depth;
    for py in b.y0..=b.y1 {
        let zrow = p.z00 + p.dzdy * py as f64;
        for px in b.x0..=b.x1 {
            if tri.edges.iter().all(|e| value(e, px, py) >= 0) {
                let px0 = o.group_start(px);
                let z = (zrow + p.dzdx * px0 as f64) as f32 + p.dzdx as f32 * (px - px0) as f32;
                let i = slot((px - o.rx) as usize, (py - o.ry) as usize);
                if z < depth[i] {
                    depth[i] = z;
                    ids[i] = id;
                }
            }
        }
    }
}

/// The box block by block (16×16 blocks of the tile): blocks outside an edge skipped, edges that
/// hold over a block left untested there, the rest in i32 lanes where the block's values fit
/// and in `f64` lanes where they do not.
#[inline(always)]
fn blocks(tri: &Tri, id: u32, b: PxBox, o: Origin, depth: &mut [f32; TILE_PX], ids: &mut [u32; TILE_PX]) {
    let bl = BLOCK as i64;
    let (bx0, bx1) = ((b.x0 - o.rx) / bl, (b.x1 - o.rx) / bl);
    let (by0, by1) = ((b.y0 - o.ry) / bl, (b.y1 - o.ry) / bl);
    for by in by0..=by1 {
        let y0 = b.y0.max(o.ry + by * bl);
        let y1 = b.y1.min(o.ry + by * bl + bl - 1);
        for bx in bx0..=bx1 {
            let gx0 = o.rx + bx * bl;
            let sub = PxBox { x0: b.x0.max(gx0), x1: b.x1.min(gx0 + bl - 1), y0, y1 };
            let mut lanes = [Lanes32::default(); 3];
            let (mut outside, mut wide) = (false, false);
            for (k, e) in tri.edges.iter().enumerate() {
                let (lo, hi) = extremes(e, gx0, gx0 + bl - 1, y0, y1);
                outside |= hi < 0;
                if lo < 0 {
                    // The edge crosses the block: tested per pixel.
                    wide |= !(fits(lo) && fits(hi));
                    lanes[k] = Lanes32 { e: value(e, gx0, y0) as i32, a: e.a as i32, b: e.b as i32 };
                }
            }
            if outside {
                continue;
            }
            if wide {
                lanes64(tri, id, sub, o, depth, ids);
            } else {
                lanes32(&lanes, &tri.depth, id, sub, o, depth, ids);
            }
        }
    }
}

/// The lane groups of box `b` in exact i32 lanes (`lanes`: the edges at `b`'s first lane-group
/// pixel, see [`Lanes32`]).
#[inline(always)]
fn lanes32(
    lanes: &[Lanes32; 3],
    p: &DepthPlane,
    id: u32,
    b: PxBox,
    o: Origin,
    depth: &mut [f32; TILE_PX],
    ids: &mut [u32; TILE_PX],
) {
    let (gx0, gx1) = (o.group_start(b.x0), o.group_start(b.x1));
    // Each edge's lane offsets a·j, wrapped (exact once added: see the module docs).
    let mut step = [[0i32; L]; 3];
    for k in 0..3 {
        for j in 0..L {
            step[k][j] = lanes[k].a.wrapping_mul(j as i32);
        }
    }
    let group = [0, 1, 2].map(|k| lanes[k].a.wrapping_mul(L as i32));
    let dz = p.dzdx as f32;
    let mut row = [lanes[0].e, lanes[1].e, lanes[2].e];
    for py in b.y0..=b.y1 {
        let ly = (py - o.ry) as usize;
        let zrow = p.z00 + p.dzdy * py as f64;
        let mut e = row;
        let mut px0 = gx0;
        while px0 <= gx1 {
            // Lanes from x0 to x1 only: beyond them lie pixels outside the tile or the part.
            let (lo, hi) = ((b.x0 - px0) as i32, (b.x1 - px0) as i32);
            let mut inside = [0i32; L];
            let (s0, s1, s2) = (&step[0], &step[1], &step[2]);
            let (e0, e1, e2) = (e[0], e[1], e[2]);
            for j in 0..L {
                let v = e0.wrapping_add(s0[j]) | e1.wrapping_add(s1[j]) | e2.wrapping_add(s2[j]);
                // All-ones where covered: no sign bit in the OR of the three values and of the
                // lane's distances into [lo, hi] (sign arithmetic: comparisons would be narrowed
                // to bytes and widened again).
                inside[j] = !((v | (LANE_I32[j] - lo) | (hi - LANE_I32[j])) >> 31);
            }
            let mut any = 0i32;
            for j in 0..L {
                any |= inside[j];
            }
            if any != 0 {
                let zg = (zrow + p.dzdx * px0 as f64) as f32;
                depth_test(&inside, zg, dz, id, slot((px0 - o.rx) as usize, ly), depth, ids);
            }
            for k in 0..3 {
                e[k] = e[k].wrapping_add(group[k]);
            }
            px0 += L as i64;
        }
        for k in 0..3 {
            row[k] = row[k].wrapping_add(lanes[k].b);
        }
    }
}

/// The lane groups of box `b` with the edge values in `f64` lanes (exact below 2⁵³): the path of
/// blocks whose values leave i32's range.
#[inline(always)]
fn lanes64(tri: &Tri, id: u32, b: PxBox, o: Origin, depth: &mut [f32; TILE_PX], ids: &mut [u32; TILE_PX]) {
    let p = tri.depth;
    let (gx0, gx1) = (o.group_start(b.x0), o.group_start(b.x1));
    let a = tri.edges.map(|e| e.a as f64);
    for py in b.y0..=b.y1 {
        let ly = (py - o.ry) as usize;
        let zrow = p.z00 + p.dzdy * py as f64;
        let mut px0 = gx0;
        while px0 <= gx1 {
            let (lo, hi) = (b.x0 - px0, b.x1 - px0);
            let e0 = tri.edges.map(|e| value(&e, px0, py) as f64);
            let mut inside = [0i32; L];
            for j in 0..L {
                let jf = j as f64;
                inside[j] = (((j as i64 >= lo)
                    & (j as i64 <= hi)
                    & (e0[0] + a[0] * jf >= 0.0)
                    & (e0[1] + a[1] * jf >= 0.0)
                    & (e0[2] + a[2] * jf >= 0.0)) as i32)
                    .wrapping_neg();
            }
            let zg = (zrow + p.dzdx * px0 as f64) as f32;
            depth_test(&inside, zg, p.dzdx as f32, id, slot((px0 - o.rx) as usize, ly), depth, ids);
            px0 += L as i64;
        }
    }
}

/// The depth test of one lane group: where `inside` (all-ones or zero bits per lane) and `z = zg + dz·j` is
/// nearer than the stored depth, the lane takes `z` and `id`.
#[inline(always)]
fn depth_test(
    inside: &[i32; L],
    zg: f32,
    dz: f32,
    id: u32,
    start: usize,
    depth: &mut [f32; TILE_PX],
    ids: &mut [u32; TILE_PX],
) {
    let (Ok(d), Ok(t)): (Result<&mut [f32; L], _>, Result<&mut [u32; L], _>) =
        ((&mut depth[start..start + L]).try_into(), (&mut ids[start..start + L]).try_into())
    else {
        return;
    };
    // Merged without masked stores (see `crate::blend`).
    let mut z = [0f32; L];
    let mut win = [0u32; L];
    for j in 0..L {
        z[j] = zg + dz * j as f32;
        win[j] = (inside[j] as u32) & ((z[j] < d[j]) as u32).wrapping_neg();
    }
    merge_f32(d, &z, &win);
    merge_u32(t, &[id; L], &win);
}

// The lane groups of a tile row are whole: a tile is a whole number of lane groups wide.
const _: () = assert!(TILE.is_multiple_of(L));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tri::DepthPlane;

    /// A triangle with the given fixed-point vertices (counter-clockwise inside ≥ 0), its
    /// bounds the pixels whose centres its hull may hold, clipped to `size`.
    fn tri(p: [[i64; 2]; 3], size: i64) -> Tri {
        let edges = [Edge::new(p[1], p[2]), Edge::new(p[2], p[0]), Edge::new(p[0], p[1])];
        let first = |v: i64| (v - 128 + 255).div_euclid(256);
        let last = |v: i64| (v - 128).div_euclid(256);
        let lo = |i: usize| p.iter().map(|v| v[i]).min().unwrap_or(0);
        let hi = |i: usize| p.iter().map(|v| v[i]).max().unwrap_or(0);
        let bbox = [
            first(lo(0)).max(0) as i32,
            first(lo(1)).max(0) as i32,
            last(hi(0)).min(size - 1) as i32,
            last(hi(1)).min(size - 1) as i32,
        ];
        Tri {
            edges,
            depth: DepthPlane { z00: 0.5, dzdx: 1e-4, dzdy: -1e-4 },
            bbox,
            inv_w: [1.0; 3],
            verts: [0; 3],
            flat: [0.0; 3],
            draw: 0,
            mode: material::ShadingMode::Flat,
            back_facing: false,
            clipped: false,
            masked: false,
        }
    }

    /// The covered pixels of `t` over `rect` by the plain definition, one i64 test per pixel.
    fn by_definition(t: &Tri, rect: &TileRect) -> Vec<bool> {
        let mut out = vec![false; TILE_PX];
        for ly in 0..rect.h as i64 {
            for lx in 0..rect.w as i64 {
                let (px, py) = (rect.x0 as i64 + lx, rect.y0 as i64 + ly);
                let inb = px >= t.bbox[0] as i64
                    && px <= t.bbox[2] as i64
                    && py >= t.bbox[1] as i64
                    && py <= t.bbox[3] as i64;
                out[slot(lx as usize, ly as usize)] = inb && t.edges.iter().all(|e| value(e, px, py) >= 0);
            }
        }
        out
    }

    fn resolved(t: &Tri, rect: &TileRect) -> Vec<bool> {
        let mut depth = Box::new([1.0f32; TILE_PX]);
        let mut ids = Box::new([u32::MAX; TILE_PX]);
        resolve(t, 7, rect, &mut depth, &mut ids);
        ids.iter().map(|&i| i == 7).collect()
    }

    /// A small deterministic generator (xorshift), for vertices over a range.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self, lo: i64, hi: i64) -> i64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            lo + (self.0 % (hi - lo + 1) as u64) as i64
        }
    }

    /// Every path (tiny, i32 lanes, blocks in i32 and in f64) covers exactly the pixels the
    /// definition does, for triangles from a few pixels to far past the guard band's size, and
    /// over whole tiles, an image's last partial tile and a part of a heavy tile.
    #[test]
    fn every_path_covers_what_the_definition_covers() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let rects = [
            TileRect { x0: 128, y0: 64, w: 64, h: 64 },
            TileRect { x0: 1920 - 64, y0: 1080 - 56, w: 56, h: 40 },
            TileRect { x0: 160, y0: 96, w: 32, h: 32 },
        ];
        // Vertex spreads in pixels around the tile: tiny, small, medium, large, guard band.
        for spread in [2i64, 12, 60, 400, 3000, 9000] {
            for _ in 0..600 {
                let rect = rects[rng.next(0, 2) as usize];
                let (cx, cy) = (rect.x0 as i64 * 256 + 8192, rect.y0 as i64 * 256 + 8192);
                let mut p = [[0i64; 2]; 3];
                // Every other triangle has its vertices at pixel centres, so that its edges run
                // through pixel centres (where the fill rule decides) in every block they cross.
                let centred = rng.next(0, 1) == 1;
                for v in &mut p {
                    *v = [cx + rng.next(-spread * 256, spread * 256), cy + rng.next(-spread * 256, spread * 256)];
                    if centred {
                        *v = v.map(|c| c.div_euclid(256) * 256 + 128);
                    }
                }
                let area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
                if area == 0 {
                    continue;
                }
                if area < 0 {
                    p.swap(1, 2);
                }
                let t = tri(p, 4096);
                assert_eq!(resolved(&t, &rect), by_definition(&t, &rect), "{p:?} over {rect:?}");
            }
        }
    }

    /// Huge triangles (the blocks' `f64` lanes) whose long edges run through pixel centres of
    /// the tile: horizontal, vertical and diagonal, on either side of the triangle (top-left and
    /// other edges), where only the exact test and the fill rule decide.
    #[test]
    fn huge_triangles_follow_the_fill_rule_on_their_edges() {
        let rect = TileRect { x0: 128, y0: 64, w: 64, h: 64 };
        let c = |x: i64, y: i64| [x * 256 + 128, y * 256 + 128];
        let cases = [
            [c(-8000, 100), c(9000, 100), c(150, 9000)],  // top edge at row 100 (kept)
            [c(150, -9000), c(9000, 100), c(-8000, 100)], // bottom edge at row 100 (dropped)
            [c(150, -9000), c(150, 9000), c(9000, 90)],   // left edge at column 150 (kept)
            [c(150, 9000), c(150, -9000), c(-9000, 90)],  // right edge at column 150 (dropped)
            [c(-6000, -6064), c(7000, 6936), c(-6000, 6936)], // diagonals through centres
            [c(7000, 6936), c(-6000, -6064), c(7000, -6064)],
        ];
        // Each case in its three rotations, so that each of the three edges is the long one.
        for mut p in cases.iter().flat_map(|&p| [p, [p[1], p[2], p[0]], [p[2], p[0], p[1]]]) {
            let area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
            if area < 0 {
                p.swap(1, 2);
            }
            let t = tri(p, 4096);
            assert!(t.edges.iter().any(|e| 15 * (e.a.abs() + e.b.abs()) > i32::MAX as i64), "{p:?}: not huge");
            let want = by_definition(&t, &rect);
            assert!(want.iter().any(|&v| v) && !want.iter().all(|&v| v), "{p:?}: the edge misses the tile");
            assert_eq!(resolved(&t, &rect), want, "{p:?}");
        }
    }

    /// The depth of every covered lane is the group arithmetic, and a nearer triangle wins.
    #[test]
    fn depth_is_the_group_arithmetic() {
        let rect = TileRect { x0: 64, y0: 0, w: 64, h: 64 };
        let t = tri([[64 * 256, 0], [200 * 256, 0], [64 * 256, 200 * 256]], 4096);
        let mut depth = Box::new([1.0f32; TILE_PX]);
        let mut ids = Box::new([u32::MAX; TILE_PX]);
        resolve(&t, 3, &rect, &mut depth, &mut ids);
        let (lx, ly) = (21usize, 5usize);
        let (px, py) = (64 + lx as i64, ly as i64);
        let px0 = 64 + 16;
        let p = t.depth;
        let z = (p.z00 + p.dzdy * py as f64 + p.dzdx * px0 as f64) as f32 + p.dzdx as f32 * (px - px0) as f32;
        assert_eq!(depth[slot(lx, ly)], z);
        assert_eq!(ids[slot(lx, ly)], 3);
        // The same triangle, farther: it loses everywhere.
        let far = Tri { depth: DepthPlane { z00: 0.9, ..p }, ..t };
        resolve(&far, 4, &rect, &mut depth, &mut ids);
        assert!(ids.iter().all(|&i| i != 4));
    }
}
