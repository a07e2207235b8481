//! Shading a resolved tile: each visible pixel once, after the depth resolve.
//!
//! Flat and Gouraud pixels are filled directly; per-pixel (Phong) pixels are gathered into
//! structure-of-arrays batches, grouped by draw and by 16×16 block of the tile, and each batch is
//! shaded through `Lighting::shade_batch` with only the lights that reach its points' bounding box.

use crate::lights;
use crate::precision::Precision;
use crate::setup::DrawInfo;
use crate::tile::{TILE, TileRect};
use crate::tri::{Tri, lerp3, lerp3_f64};
use glam::Vec3;
use lighting_math::{BatchInput, Lighting, SimdLevel};
use material::ShadingMode;

/// The triangle id of a pixel no triangle covers.
pub(crate) const NONE: u32 = u32::MAX;

/// Side of the blocks whose lights are culled together.
const CULL_BLOCK: usize = 16;
/// Blocks per tile.
const BLOCKS: usize = (TILE / CULL_BLOCK) * (TILE / CULL_BLOCK);

/// The sort key of a per-pixel-shaded pixel: draw, then cull block, then pixel index in the tile.
fn pixel_key(draw: u32, i: usize) -> u64 {
    let block = (i / TILE / CULL_BLOCK) * (TILE / CULL_BLOCK) + (i % TILE) / CULL_BLOCK;
    (draw as u64) << 32 | (block as u64) << 12 | i as u64
}

/// The pixel index of a key.
fn key_pixel(k: u64) -> usize {
    (k & 0xfff) as usize
}

/// The batch (draw and block) of a key.
fn key_batch(k: u64) -> u64 {
    k >> 12
}

/// What shading needs from the frame.
pub(crate) struct ShadeCtx<'a> {
    /// The frame's triangles.
    pub tris: &'a [Tri],
    /// The frame's (valid) draws, indexed by `Tri::draw`.
    pub draws: &'a [DrawInfo],
    /// Every light of the frame.
    pub lighting: &'a Lighting,
    /// Shading precision.
    pub precision: Precision,
    /// Colour of uncovered pixels.
    pub background: Vec3,
}

/// Reusable per-thread buffers of the per-pixel path.
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    /// [`pixel_key`]s, one per per-pixel-shaded pixel.
    keys: Vec<u64>,
    pos: [Vec<f32>; 3],
    nrm: [Vec<f32>; 3],
    tint: [Vec<f32>; 3],
    back: Vec<bool>,
    out: [Vec<f32>; 3],
    /// Room for regrouping `keys`.
    spare: Vec<u64>,
}

/// What shading a tile did.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TileCounts {
    /// Covered pixels.
    pub visible: usize,
    /// Per-pixel light evaluations (pixels × lights left after culling).
    pub pixel_lights: usize,
}

/// Shades the visible pixels of a tile (`ids` from the depth resolve) into its linear rows.
pub(crate) fn shade_tile(
    ctx: &ShadeCtx,
    rect: &TileRect,
    ids: &[u32],
    rows: &mut [&mut [[f32; 3]]],
    scratch: &mut Scratch,
) -> TileCounts {
    scratch.keys.clear();
    let bg = ctx.background.to_array();
    let mut visible = 0;
    for (ly, row) in rows.iter_mut().enumerate() {
        let py = (rect.y0 as usize + ly) as i64;
        for (lx, out) in row.iter_mut().enumerate() {
            let i = ly * TILE + lx;
            let id = ids[i];
            if id == NONE {
                *out = bg;
                continue;
            }
            visible += 1;
            let tri = &ctx.tris[id as usize];
            let px = (rect.x0 as usize + lx) as i64;
            *out = match (tri.mode, ctx.precision) {
                (ShadingMode::Flat, Precision::Fast(_)) => tri.flat_f32,
                (ShadingMode::Flat, Precision::Reference) => tri.flat.as_vec3().to_array(),
                (ShadingMode::Gouraud, p) => gouraud(p, tri, px, py),
                (ShadingMode::Phong, Precision::Reference) => phong_reference(ctx, tri, px, py),
                (ShadingMode::Phong, Precision::Fast(_)) => {
                    scratch.keys.push(pixel_key(tri.draw, i));
                    continue;
                }
            };
        }
    }
    let mut pixel_lights = 0;
    if let Precision::Fast(level) = ctx.precision
        && !scratch.keys.is_empty()
    {
        pixel_lights = phong_batched(ctx, level, rect, ids, rows, scratch);
    }
    TileCounts { visible, pixel_lights }
}

/// Gouraud: the vertex colours, interpolated perspective-correctly.
fn gouraud(precision: Precision, tri: &Tri, px: i64, py: i64) -> [f32; 3] {
    match precision {
        Precision::Fast(_) => lerp3(&tri.color_f32, tri.bary_f32(px, py)).to_array(),
        Precision::Reference => {
            let b = tri.bary_f64(px, py);
            (tri.color[0] * b[0] + tri.color[1] * b[1] + tri.color[2] * b[2]).as_vec3().to_array()
        }
    }
}

/// The `f64` reference of the per-pixel path: interpolation and lighting in `f64`, every light.
fn phong_reference(ctx: &ShadeCtx, tri: &Tri, px: i64, py: i64) -> [f32; 3] {
    let b = tri.bary_f64(px, py);
    let info = &ctx.draws[tri.draw as usize];
    let surface = if info.has_tint { info.surface.tinted(lerp3_f64(&tri.tint, b).as_vec3()) } else { info.surface };
    let terms = ctx.lighting.shade_f64(lerp3_f64(&tri.world, b), lerp3_f64(&tri.normal, b), tri.back_facing, &surface);
    terms.sum_of(ctx.lighting.options().terms).as_vec3().to_array()
}

/// The per-pixel path: gather, cull lights per batch (draw and block), shade in SIMD batches,
/// scatter. Returns the number of pixel-light evaluations.
fn phong_batched(
    ctx: &ShadeCtx,
    level: SimdLevel,
    rect: &TileRect,
    ids: &[u32],
    rows: &mut [&mut [[f32; 3]]],
    s: &mut Scratch,
) -> usize {
    let Scratch { keys, pos, nrm, tint, back, out, spare } = s;
    group_by_batch(keys, spare);
    let n = keys.len();
    for v in pos.iter_mut().chain(nrm.iter_mut()).chain(tint.iter_mut()).chain(out.iter_mut()) {
        v.resize(n, 0.0);
    }
    back.resize(n, false);
    // Pass 1: unnormalised perspective weights (in `out`, free until shading).
    {
        let [w0, w1, w2] = out;
        for (j, key) in keys.iter().enumerate() {
            let i = key_pixel(*key);
            let tri = &ctx.tris[ids[i] as usize];
            let w = tri.perspective_weights((rect.x0 as usize + i % TILE) as i64, (rect.y0 as usize + i / TILE) as i64);
            (w0[j], w1[j], w2[j]) = (w[0], w[1], w[2]);
        }
        // Pass 2: normalise, a division per pixel in vector registers.
        for ((a, b), c) in w0.iter_mut().zip(w1.iter_mut()).zip(w2.iter_mut()) {
            let s = 1.0 / (*a + *b + *c);
            (*a, *b, *c) = (*a * s, *b * s, *c * s);
        }
    }
    // Pass 3: interpolate the attributes, and bound each batch's positions (for light culling).
    let mut batches: Vec<(usize, Vec3, Vec3)> = Vec::new();
    for (j, key) in keys.iter().enumerate() {
        let i = key_pixel(*key);
        let tri = &ctx.tris[ids[i] as usize];
        let b = [out[0][j], out[1][j], out[2][j]];
        let p = lerp3(&tri.world, b);
        let nv = lerp3(&tri.normal, b);
        let t = lerp3(&tri.tint, b);
        for c in 0..3 {
            pos[c][j] = p[c];
            nrm[c][j] = nv[c];
            tint[c][j] = t[c];
        }
        back[j] = tri.back_facing;
        match batches.last_mut() {
            Some((start, lo, hi)) if key_batch(keys[*start]) == key_batch(*key) => {
                *lo = lo.min(p);
                *hi = hi.max(p);
            }
            _ => batches.push((j, p, p)),
        }
    }
    let mut pixel_lights = 0;
    let mut culler = lights::Culler::new(ctx.lighting);
    for (k, &(start, lo, hi)) in batches.iter().enumerate() {
        let end = batches.get(k + 1).map_or(n, |b| b.0);
        let r = start..end;
        let lighting = culler.for_box(lo, hi);
        let info = &ctx.draws[(keys[start] >> 32) as usize];
        let input = BatchInput {
            position: sl(pos, &r),
            normal: sl(nrm, &r),
            back_facing: &back[r.clone()],
            tint: info.has_tint.then(|| sl(tint, &r)),
        };
        let [o0, o1, o2] = out;
        let res = lighting.shade_batch(
            level,
            &input,
            &info.surface,
            [&mut o0[r.clone()], &mut o1[r.clone()], &mut o2[r.clone()]],
        );
        // Every array above has the run's length, so the batch cannot reject it.
        debug_assert!(res.is_ok(), "{res:?}");
        pixel_lights += r.len() * lighting.lights().len();
    }
    for (j, key) in keys.iter().enumerate() {
        let i = key_pixel(*key);
        rows[i / TILE][i % TILE] = [out[0][j], out[1][j], out[2][j]];
    }
    pixel_lights
}

/// Orders `keys` by batch (draw, then block), keeping pixel order within a batch: a counting
/// sort over the few draws of a tile (a comparison sort when they span more than 256 indices).
fn group_by_batch(keys: &mut Vec<u64>, spare: &mut Vec<u64>) {
    if keys.is_sorted() {
        return;
    }
    let draw = |k: &u64| (k >> 32) as usize;
    let lo = keys.iter().map(draw).min().unwrap_or(0);
    let hi = keys.iter().map(draw).max().unwrap_or(0);
    if hi - lo >= 256 {
        keys.sort_unstable();
        return;
    }
    let group = |k: &u64| (draw(k) - lo) * BLOCKS + (key_batch(*k) as usize & (BLOCKS - 1));
    let mut start = vec![0usize; (hi - lo + 1) * BLOCKS + 1];
    for k in keys.iter() {
        start[group(k) + 1] += 1;
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    spare.clear();
    spare.resize(keys.len(), 0);
    for k in keys.iter() {
        let slot = &mut start[group(k)];
        spare[*slot] = *k;
        *slot += 1;
    }
    core::mem::swap(keys, spare);
}

/// The range `r` of three arrays.
fn sl<'a>(a: &'a [Vec<f32>; 3], r: &core::ops::Range<usize>) -> [&'a [f32]; 3] {
    [&a[0][r.clone()], &a[1][r.clone()], &a[2][r.clone()]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn groups_keys_by_draw_and_block_in_pixel_order() {
        let (a, b) = (TILE * 3 + 2, TILE * 40 + 50);
        let mut keys = vec![pixel_key(7, a), pixel_key(3, b), pixel_key(7, b), pixel_key(3, a), pixel_key(5, 1)];
        let mut spare = Vec::new();
        group_by_batch(&mut keys, &mut spare);
        let expect = vec![pixel_key(3, a), pixel_key(3, b), pixel_key(5, 1), pixel_key(7, a), pixel_key(7, b)];
        assert_eq!(keys, expect);
        assert!(keys.iter().all(|k| [a, b, 1].contains(&key_pixel(*k))));
        assert_ne!(key_batch(pixel_key(3, a)), key_batch(pixel_key(3, b)));
        let mut wide = vec![pixel_key(1000, 0), pixel_key(2, 1), pixel_key(1000, 2)];
        group_by_batch(&mut wide, &mut spare);
        assert_eq!(wide, vec![pixel_key(2, 1), pixel_key(1000, 0), pixel_key(1000, 2)]);
    }
}
