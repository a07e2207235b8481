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
}

/// Shades the visible pixels of a tile (`ids` from the depth resolve) into its linear rows.
pub(crate) fn shade_tile(
    ctx: &ShadeCtx,
    rect: &TileRect,
    ids: &[u32],
    rows: &mut [&mut [[f32; 3]]],
    scratch: &mut Scratch,
) -> usize {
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
                (ShadingMode::Flat, _) => tri.flat.as_vec3().to_array(),
                (ShadingMode::Gouraud, p) => gouraud(p, tri, px, py),
                (ShadingMode::Phong, Precision::Reference) => phong_reference(ctx, tri, px, py),
                (ShadingMode::Phong, Precision::Fast(_)) => {
                    scratch.keys.push((tri.draw as u64) << 32 | i as u64);
                    continue;
                }
            };
        }
    }
    if let Precision::Fast(level) = ctx.precision {
        if !scratch.keys.is_empty() {
            phong_batched(ctx, level, rect, ids, rows, scratch);
        }
    }
    visible
}

/// Gouraud: the vertex colours, interpolated perspective-correctly.
fn gouraud(precision: Precision, tri: &Tri, px: i64, py: i64) -> [f32; 3] {
    match precision {
        Precision::Fast(_) => lerp3(&tri.color.map(|c| c.as_vec3()), tri.bary_f32(px, py)).to_array(),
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

/// The per-pixel path: gather, cull lights for the tile, shade in SIMD batches per draw, scatter.
fn phong_batched(
    ctx: &ShadeCtx,
    level: SimdLevel,
    rect: &TileRect,
    ids: &[u32],
    rows: &mut [&mut [[f32; 3]]],
    s: &mut Scratch,
) {
    let Scratch { keys, pos, nrm, tint, back, out } = s;
    if !keys.is_sorted() {
        keys.sort_unstable();
    }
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
        let res = lighting.shade_batch(level, &input, &info.surface, [
            &mut o0[r.clone()],
            &mut o1[r.clone()],
            &mut o2[r.clone()],
        ]);
        // Every array above has the run's length, so the batch cannot reject it.
        debug_assert!(res.is_ok(), "{res:?}");
        start = end;
    }
    for (j, key) in keys.iter().enumerate() {
        let i = (key & 0xffff_ffff) as usize;
        rows[i / TILE][i % TILE] = [out[0][j], out[1][j], out[2][j]];
    }
}

/// The range `r` of three arrays.
fn sl<'a>(a: &'a [Vec<f32>; 3], r: &core::ops::Range<usize>) -> [&'a [f32]; 3] {
    [&a[0][r.clone()], &a[1][r.clone()], &a[2][r.clone()]]
}
