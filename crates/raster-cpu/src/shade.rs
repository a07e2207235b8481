//! Shading a resolved tile: each visible pixel once, after the depth resolve.
//!
//! Flat and Gouraud pixels are filled directly; per-pixel (Phong) pixels are gathered into
//! structure-of-arrays batches, grouped by draw, and shaded through `Lighting::shade_batch` with
//! the lights that reach the tile's visible points.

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
    /// `draw << 32 | pixel index in the tile`, one per per-pixel-shaded pixel.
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
                    scratch.keys.push((tri.draw as u64) << 32 | i as u64);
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

/// The per-pixel path: gather, cull lights for the tile, shade in SIMD batches per draw,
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
    group_by_draw(keys, spare);
    let n = keys.len();
    for v in pos.iter_mut().chain(nrm.iter_mut()).chain(tint.iter_mut()).chain(out.iter_mut()) {
        v.resize(n, 0.0);
    }
    back.resize(n, false);
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for (j, key) in keys.iter().enumerate() {
        let i = (key & 0xffff_ffff) as usize;
        let tri = &ctx.tris[ids[i] as usize];
        let b = tri.bary_f32((rect.x0 as usize + i % TILE) as i64, (rect.y0 as usize + i / TILE) as i64);
        let p = lerp3(&tri.world, b);
        let nv = lerp3(&tri.normal, b);
        let t = lerp3(&tri.tint, b);
        for c in 0..3 {
            pos[c][j] = p[c];
            nrm[c][j] = nv[c];
            tint[c][j] = t[c];
        }
        back[j] = tri.back_facing;
        lo = lo.min(p);
        hi = hi.max(p);
    }
    let culled = lights::for_box(ctx.lighting, lo, hi);
    let lighting = culled.as_ref().unwrap_or(ctx.lighting);
    let mut start = 0;
    while start < n {
        let draw = keys[start] >> 32;
        let end = keys[start..].iter().position(|k| k >> 32 != draw).map_or(n, |p| start + p);
        let info = &ctx.draws[draw as usize];
        let r = start..end;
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
        start = end;
    }
    for (j, key) in keys.iter().enumerate() {
        let i = (key & 0xffff_ffff) as usize;
        rows[i / TILE][i % TILE] = [out[0][j], out[1][j], out[2][j]];
    }
    n * lighting.lights().len()
}

/// Orders `keys` by draw, keeping pixel order within a draw: a counting sort over the few
/// draws of a tile (a comparison sort when they span more than 256 indices).
fn group_by_draw(keys: &mut Vec<u64>, spare: &mut Vec<u64>) {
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
    let mut start = [0usize; 257];
    for k in keys.iter() {
        start[draw(k) - lo + 1] += 1;
    }
    for i in 1..257 {
        start[i] += start[i - 1];
    }
    spare.clear();
    spare.resize(keys.len(), 0);
    for k in keys.iter() {
        let slot = &mut start[draw(k) - lo];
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
    use super::group_by_draw;

    #[test]
    fn groups_keys_by_draw_in_pixel_order() {
        let key = |draw: u64, px: u64| draw << 32 | px;
        let mut keys = vec![key(7, 0), key(3, 1), key(7, 2), key(5, 3), key(3, 4)];
        let mut spare = Vec::new();
        group_by_draw(&mut keys, &mut spare);
        assert_eq!(keys, vec![key(3, 1), key(3, 4), key(5, 3), key(7, 0), key(7, 2)]);
        let mut wide = vec![key(1000, 0), key(2, 1), key(1000, 2)];
        group_by_draw(&mut wide, &mut spare);
        assert_eq!(wide, vec![key(2, 1), key(1000, 0), key(1000, 2)]);
    }
}
