//! Coverage and depth: the rows of pixels a triangle covers, and the tile's depth resolve.

use crate::tile::{TILE, TileRect};
use crate::tri::Tri;

/// Calls `span(py, x0, x1)` for every row of `rect` where `tri` covers pixels `x0..=x1`.
///
/// Each edge's row interval comes from exact integer division of its edge function, so a pixel
/// is inside exactly when `E + bias ≥ 0` on all three edges (the top-left fill rule).
#[inline(always)]
pub(crate) fn for_each_span(tri: &Tri, rect: &TileRect, mut span: impl FnMut(i64, i64, i64)) {
    let x0 = (tri.bbox[0] as i64).max(rect.x0 as i64);
    let x1 = (tri.bbox[2] as i64).min(rect.x1() as i64);
    let y0 = (tri.bbox[1] as i64).max(rect.y0 as i64);
    let y1 = (tri.bbox[3] as i64).min(rect.y1() as i64);
    if x0 > x1 {
        return;
    }
    for py in y0..=y1 {
        let (mut lo, mut hi) = (x0, x1);
        for e in &tri.edges {
            // Need v + a·i ≥ 0 for i = px − x0.
            let v = e.at(x0, py) + e.bias;
            if e.a > 0 {
                lo = lo.max(x0 - v.div_euclid(e.a));
            } else if e.a < 0 {
                hi = hi.min(x0 + v.div_euclid(-e.a));
            } else if v < 0 {
                hi = lo - 1;
            }
        }
        if lo <= hi {
            span(py, lo, hi);
        }
    }
}

/// Depth-tests `tri` (index `id`) into the tile's depth and triangle-id buffers (test: less).
pub(crate) fn resolve(tri: &Tri, id: u32, rect: &TileRect, depth: &mut [f32], ids: &mut [u32]) {
    let p = tri.depth;
    let dz = p.dzdx as f32;
    for_each_span(tri, rect, |py, lo, hi| {
        let z0 = (p.z00 + p.dzdy * py as f64 + p.dzdx * lo as f64) as f32;
        let row = (py - rect.y0 as i64) as usize * TILE;
        let start = row + (lo - rect.x0 as i64) as usize;
        let n = (hi - lo + 1) as usize;
        let (d, t) = (&mut depth[start..start + n], &mut ids[start..start + n]);
        for (k, (d, t)) in d.iter_mut().zip(t.iter_mut()).enumerate() {
            let z = (z0 + dz * k as f32).clamp(0.0, 1.0);
            if z < *d {
                *d = z;
                *t = id;
            }
        }
    });
}
