//! Shading a resolved tile: each visible pixel once, after the depth resolve.
//!
//! The fast path runs in two passes over the tile's block-major buffers ([`crate::tile`]):
//! 1. **Attributes**, lane group by lane group (16 pixels of a block row): for each triangle
//!    visible in the group, the perspective-correct barycentrics of all 16 lanes are computed
//!    from the triangle's edge functions, and the lanes it owns receive its interpolated
//!    attributes — the final colour for flat and Gouraud pixels; position, normal, tint and
//!    draw for per-pixel ones. Every attribute is one loop over the lanes. Triangles of textured
//!    draws take [`crate::texturing::lanes::interpolate`] instead (chosen per triangle): texture
//!    coordinates and their derivatives, the texels, and from them the final colour (flat,
//!    Gouraud) or the per-pixel modulations and normal (Phong).
//! 2. **Lighting**, block by block (16×16): the lights that may reach the block's per-pixel
//!    points are culled ([`crate::lights`]), and runs of block rows are lit in one
//!    [`Lighting::shade_batch`] call per material, straight from the buffers (no gather).
//!
//! The reference path lights each pixel in `f64`, one at a time (textured triangles through
//! [`crate::texturing::reference::reference_pixel`]).

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::attrs::{
    Lanes, NONE, PREP_CACHE, Prep, ShadeCtx, barycentrics, fits_i32, lerp_into, sel_const, sel_const_u8, vertex,
};
use crate::blend::merge_f32;
use crate::scratch::TileScratch;
use crate::simd::LANES;
use crate::texturing::{common as tex_common, lanes as tex_lanes, reference as tex_reference};
use crate::tile::{BLOCK, BLOCK_PX, BLOCKS, TILE_PX, TileRect, group_origin, kind, slot};
use crate::tri::split_id;
use glam::{DVec3, Vec3};
use lighting_math::{BatchInput, Lighting, SimdLevel};
use material::ShadingMode;

/// What shading a tile did.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TileCounts {
    /// Covered pixels.
    pub visible: usize,
    /// Covered pixels lit per pixel.
    pub lit: usize,
    /// Lanes the per-pixel lighting kernel evaluated (lit pixels plus the idle lanes of their
    /// batches).
    pub lanes: usize,
    /// Per-pixel light evaluations (lit pixels × lights left after culling).
    pub pixel_lights: usize,
}

impl TileCounts {
    /// The sums of two counts.
    pub fn add(self, o: TileCounts) -> TileCounts {
        TileCounts {
            visible: self.visible + o.visible,
            lit: self.lit + o.lit,
            lanes: self.lanes + o.lanes,
            pixel_lights: self.pixel_lights + o.pixel_lights,
        }
    }
}

fn prep<const TEXTURED: bool>(ctx: &ShadeCtx, id: u32) -> Prep {
    let tri = ctx.tri(id);
    let mut p = Prep {
        id,
        mode: tri.mode,
        draw: tri.draw,
        has_tint: ctx.infos[tri.draw as usize].has_tint,
        textured: TEXTURED && ctx.infos[tri.draw as usize].tex.shade,
        edges: tri.edges,
        fits32: fits_i32(tri),
        inv_w: tri.inv_w,
        flat: tri.flat,
        world: [Vec3::ZERO; 3],
        normal: [Vec3::ZERO; 3],
        tint: [Vec3::ONE; 3],
        color: [Vec3::ZERO; 3],
    };
    match tri.mode {
        ShadingMode::Flat => {}
        ShadingMode::Gouraud => {
            for k in 0..3 {
                let v = tri.verts[k] as usize;
                p.color[k] = if tri.clipped {
                    ctx.chunks[split_id(id).0].clip_verts[v].color
                } else {
                    ctx.verts.color(v, tri.back_facing)
                };
            }
        }
        ShadingMode::Phong => {
            // Two-sided back faces are lit with the flipped normal: flipped here, exactly as the
            // equation would flip it (negation commutes with interpolation and normalisation).
            let flip = tri.back_facing && ctx.lighting.options().two_sided;
            for k in 0..3 {
                let a = vertex(ctx, id, tri, k);
                p.world[k] = a.world;
                p.normal[k] = if flip { -a.normal } else { a.normal };
                p.tint[k] = a.tint;
            }
        }
    }
    p
}

/// The attribute pass of the fast path over every lane group of the tile (`TEXTURED`: the
/// frame has textured draws, whose triangles take [`tex_lanes::interpolate`]).
#[inline(always)]
pub(crate) fn attributes<const TEXTURED: bool>(ctx: &ShadeCtx, rect: &TileRect, s: &mut TileScratch) -> usize {
    // Triangles prepared in this tile, direct-mapped by id (a triangle usually spans several
    // lane groups, and a lane group usually shows few triangles).
    // The tags are the cached ids (`NONE`: empty); the entries live in the scratch.
    let mut tags = [NONE; PREP_CACHE];
    let mut visible = 0;
    for g in 0..TILE_PX / LANES {
        let slot0 = g * LANES;
        let ids: &[u32; LANES] = s.ids[slot0..slot0 + LANES].try_into().unwrap_or(&[NONE; LANES]);
        let mut rem = 0u32;
        for (j, id) in ids.iter().enumerate() {
            rem |= ((*id != NONE) as u32) << j;
        }
        if rem == 0 {
            continue;
        }
        visible += rem.count_ones() as usize;
        let (lx, ly) = group_origin(g);
        let (px0, py) = ((rect.x0 as usize + lx) as i64, (rect.y0 as usize + ly) as i64);
        let ids = *ids;
        while rem != 0 {
            let t = ids[rem.trailing_zeros() as usize];
            let mut eq = 0u32;
            for (j, id) in ids.iter().enumerate() {
                eq |= ((*id == t) as u32) << j;
            }
            rem &= !eq;
            let c = t as usize % PREP_CACHE;
            if tags[c] != t {
                tags[c] = t;
                s.prep[c] = prep::<TEXTURED>(ctx, t);
                if TEXTURED && s.prep[c].textured {
                    s.tex_prep[c] = tex_common::prep(ctx, t, ctx.tri(t));
                }
            }
            if TEXTURED && s.prep[c].textured {
                let (p, tp) = (s.prep[c], s.tex_prep[c]);
                tex_lanes::interpolate(ctx, &p, &tp, px0, py, &ids, slot0, s);
            } else {
                interpolate(c, px0, py, &Lanes::from_bits(eq), slot0, s);
            }
        }
    }
    visible
}

/// Writes the attributes of the triangle in cache entry `c` (`p`) into its lanes `m` (those whose id is `p.id`) of the lane
/// group at `slot0`, whose first pixel is (px0, py). Every write is a merge of whole lane groups
/// (see `crate::blend`), a plain store where the triangle owns every lane.
#[inline(always)]
fn interpolate(c: usize, px0: i64, py: i64, m: &Lanes, slot0: usize, s: &mut TileScratch) {
    // Read in place (a copy of the record per lane group would be a 200-byte memcpy).
    let p = &s.prep[c];
    let r = slot0..slot0 + LANES;
    if p.mode == ShadingMode::Flat {
        for c in 0..3 {
            sel_const(&mut s.color[c][r.clone()], m, p.flat[c]);
        }
        sel_const_u8(&mut s.kind[r], m, kind::DONE);
        return;
    }
    let b = barycentrics(p, px0, py);
    if p.mode == ShadingMode::Gouraud {
        for c in 0..3 {
            lerp_into(&mut s.color[c][r.clone()], m, &b, [p.color[0][c], p.color[1][c], p.color[2][c]]);
        }
        sel_const_u8(&mut s.kind[r], m, kind::DONE);
        return;
    }
    for c in 0..3 {
        lerp_into(&mut s.pos[c][r.clone()], m, &b, [p.world[0][c], p.world[1][c], p.world[2][c]]);
        lerp_into(&mut s.nrm[c][r.clone()], m, &b, [p.normal[0][c], p.normal[1][c], p.normal[2][c]]);
        if p.has_tint {
            lerp_into(&mut s.tint[c][r.clone()], m, &b, [p.tint[0][c], p.tint[1][c], p.tint[2][c]]);
        }
    }
    if let Ok(d) = <&mut [u32; LANES]>::try_from(&mut s.draw[r.clone()]) {
        m.write_u32(d, &[p.draw; LANES]);
    }
    sel_const_u8(&mut s.kind[r], m, kind::LIT);
}

/// From this many lights on, lights are culled against the whole tile before its blocks, so
/// that each block tests the tile's few instead of all of them (1,000 lights: 510 tile tests
/// and a few dozen per block, instead of 16 × 1,000 per tile at 1080p).
const TILE_CULL_MIN: usize = 32;

/// The lighting pass of the fast path: every block with per-pixel slots.
#[inline(always)]
pub(crate) fn light_blocks(ctx: &ShadeCtx, level: SimdLevel, s: &mut TileScratch, counts: &mut TileCounts) {
    // A tile of flat and Gouraud pixels only has nothing to light: one pass over the kinds,
    // instead of the bounds of every block.
    let mut lit = 0u8;
    for k in s.kind.iter() {
        lit |= (*k == kind::LIT) as u8;
    }
    if lit == 0 {
        return;
    }
    let mut bounds = [Bounds::EMPTY; BLOCKS];
    for (b, out) in bounds.iter_mut().enumerate() {
        *out = block_bounds(&s.kind, &s.pos, &s.nrm, b);
    }
    let tile_culled = ctx.cull_lights && ctx.lighting.lights().len() >= TILE_CULL_MIN && cull_tile(ctx, &bounds, s);
    for (b, bounds) in bounds.iter().enumerate() {
        light_block(ctx, level, b, s, counts, tile_culled, bounds);
    }
}

/// Component-wise bounds of a block's per-pixel positions and normals (`lo > hi`: none lit).
#[derive(Clone, Copy)]
struct Bounds {
    lo: [f32; 3],
    hi: [f32; 3],
    nlo: [f32; 3],
    nhi: [f32; 3],
}

impl Bounds {
    const EMPTY: Bounds = Bounds {
        lo: [f32::INFINITY; 3],
        hi: [f32::NEG_INFINITY; 3],
        nlo: [f32::INFINITY; 3],
        nhi: [f32::NEG_INFINITY; 3],
    };

    /// Whether no point is in the bounds (NaN positions are never kept by the minima).
    fn is_empty(&self) -> bool {
        self.lo[0] > self.hi[0]
    }
}

/// The bounds of block `b`'s per-pixel (lit) slots: per lane first (vertical minima and
/// maxima, which vectorize), then across the lanes.
#[inline(always)]
fn block_bounds(kinds: &[u8; TILE_PX], pos: &[[f32; TILE_PX]; 3], nrm: &[[f32; TILE_PX]; 3], b: usize) -> Bounds {
    let base = b * BLOCK_PX;
    let mut out = Bounds::EMPTY;
    for c in 0..3 {
        let (mut l, mut h) = ([f32::INFINITY; BLOCK], [f32::NEG_INFINITY; BLOCK]);
        let (mut nl, mut nh) = ([f32::INFINITY; BLOCK], [f32::NEG_INFINITY; BLOCK]);
        for r in 0..BLOCK {
            let row = base + r * BLOCK;
            let (k, p, n) = (&kinds[row..row + BLOCK], &pos[c][row..row + BLOCK], &nrm[c][row..row + BLOCK]);
            for j in 0..BLOCK {
                // Off lanes take ±∞, which no minimum or maximum keeps.
                let on = ((k[j] == kind::LIT) as u32).wrapping_neg();
                let pick = |v: f32, off: f32| f32::from_bits((v.to_bits() & on) | (off.to_bits() & !on));
                let (plo, phi) = (pick(p[j], f32::INFINITY), pick(p[j], f32::NEG_INFINITY));
                let (nlo_, nhi_) = (pick(n[j], f32::INFINITY), pick(n[j], f32::NEG_INFINITY));
                l[j] = if plo < l[j] { plo } else { l[j] };
                h[j] = if phi > h[j] { phi } else { h[j] };
                nl[j] = if nlo_ < nl[j] { nlo_ } else { nl[j] };
                nh[j] = if nhi_ > nh[j] { nhi_ } else { nh[j] };
            }
        }
        for j in 0..BLOCK {
            out.lo[c] = out.lo[c].min(l[j]);
            out.hi[c] = out.hi[c].max(h[j]);
            out.nlo[c] = out.nlo[c].min(nl[j]);
            out.nhi[c] = out.nhi[c].max(nh[j]);
        }
    }
    out
}

/// Culls the frame's lights against the tile's position bounds (the union of its blocks')
/// into `s.tile_lighting`; false when every light may reach the tile (or nothing in it is
/// lit). A light left out contributes exactly zero to every point of the tile, so to every
/// block: the blocks' culling from the tile's lights keeps the very lights it keeps from the
/// frame's.
fn cull_tile(ctx: &ShadeCtx, blocks: &[Bounds; BLOCKS], s: &mut TileScratch) -> bool {
    // The block culler's memory refers to the lighting it culled from, which changes here.
    s.culler.forget();
    let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for b in blocks.iter().filter(|b| !b.is_empty()) {
        for c in 0..3 {
            lo[c] = lo[c].min(b.lo[c]);
            hi[c] = hi[c].max(b.hi[c]);
        }
    }
    if lo[0] > hi[0] {
        return false;
    }
    s.tile_culler.cull_box(ctx.lighting, Vec3::from_array(lo), Vec3::from_array(hi), &mut s.tile_lighting)
}

/// The per-pixel lanes of each row of block `b`, as bits.
#[inline(always)]
fn lit_rows(kinds: &[u8; TILE_PX], b: usize) -> [u32; BLOCK] {
    let mut rows = [0u32; BLOCK];
    for (r, bits) in rows.iter_mut().enumerate() {
        let k = &kinds[b * BLOCK_PX + r * BLOCK..][..BLOCK];
        for (j, v) in k.iter().enumerate() {
            *bits |= ((*v == kind::LIT) as u32) << j;
        }
    }
    rows
}

#[inline(always)]
fn light_block(
    ctx: &ShadeCtx,
    level: SimdLevel,
    b: usize,
    s: &mut TileScratch,
    counts: &mut TileCounts,
    tile_culled: bool,
    bounds: &Bounds,
) {
    let rows = lit_rows(&s.kind, b);
    if rows.iter().all(|r| *r == 0) {
        return;
    }
    let base = b * BLOCK_PX;
    let TileScratch { kind: kinds, draw, pos, nrm, tint, amb, emi, color, out, culler, tile_lighting, .. } = s;
    let all: &Lighting = if tile_culled { tile_lighting } else { ctx.lighting };
    let normals = (Vec3::from_array(bounds.nlo), Vec3::from_array(bounds.nhi));
    let (lo, hi) = (Vec3::from_array(bounds.lo), Vec3::from_array(bounds.hi));
    // The block's lights, as indices into `all` (nothing copied); `None`: every light.
    let keep = if ctx.cull_lights { culler.keep(all, lo, hi, Some(normals)) } else { None };
    let lighting = Lights { all, keep };
    let n_lights = keep.map_or(all.lights().len(), <[u32]>::len);
    let mut r = 0;
    while r < BLOCK {
        if rows[r] == 0 {
            r += 1;
            continue;
        }
        let row = base + r * BLOCK;
        let first = draw[row + rows[r].trailing_zeros() as usize];
        if uniform(&draw[row..row + BLOCK], rows[r], first) {
            // A run of rows whose per-pixel lanes all belong to one draw: one batch.
            let mut end = r + 1;
            while end < BLOCK && rows[end] != 0 && uniform(&draw[base + end * BLOCK..][..BLOCK], rows[end], first) {
                end += 1;
            }
            let range = row..base + end * BLOCK;
            let lit: u32 = rows[r..end].iter().map(|b| b.count_ones()).sum();
            shade_run(ctx, level, lighting, first, &range, [pos, nrm, tint, amb, emi], out);
            copy_out(color, out, &range, kinds, draw, first);
            counts.lanes += range.len();
            counts.lit += lit as usize;
            counts.pixel_lights += lit as usize * n_lights;
            r = end;
        } else {
            // Several draws share the row: one batch per draw, each keeping its own lanes.
            let range = row..row + BLOCK;
            let mut left = rows[r];
            while left != 0 {
                let d = draw[row + left.trailing_zeros() as usize];
                for j in 0..BLOCK {
                    if draw[row + j] == d {
                        left &= !(1 << j);
                    }
                }
                shade_run(ctx, level, lighting, d, &range, [pos, nrm, tint, amb, emi], out);
                copy_out(color, out, &range, kinds, draw, d);
                counts.lanes += BLOCK;
            }
            let lit = rows[r].count_ones() as usize;
            counts.lit += lit;
            counts.pixel_lights += lit * n_lights;
            r += 1;
        }
    }
}

/// True when every lane in `bits` of `draws` is `d`.
#[inline(always)]
fn uniform(draws: &[u32], bits: u32, d: u32) -> bool {
    let mut same = true;
    for (j, v) in draws.iter().enumerate() {
        same &= (bits >> j) & 1 == 0 || *v == d;
    }
    same
}

/// A block's lights: `all`, or the lights of `all` that `keep` lists.
#[derive(Clone, Copy)]
struct Lights<'a> {
    all: &'a Lighting,
    keep: Option<&'a [u32]>,
}

/// The per-pixel inputs: position, normal, tint (m_d), ambient and emissive modulations.
type Attrs<'a> = [&'a Box<[[f32; TILE_PX]; 3]>; 5];

/// Lights the slots `range` with draw `d`'s material into `out[..range.len()]`.
#[inline(always)]
fn shade_run(
    ctx: &ShadeCtx,
    level: SimdLevel,
    lighting: Lights,
    d: u32,
    range: &core::ops::Range<usize>,
    [pos, nrm, tint, amb, emi]: Attrs,
    out: &mut [[f32; BLOCK_PX]; 3],
) {
    let info = &ctx.infos[d as usize];
    fn sl<'a>(a: &'a [[f32; TILE_PX]; 3], r: &core::ops::Range<usize>) -> [&'a [f32]; 3] {
        [&a[0][r.clone()], &a[1][r.clone()], &a[2][r.clone()]]
    }
    let input = BatchInput {
        position: sl(pos, range),
        normal: sl(nrm, range),
        back_facing: &[],
        tint: (info.has_tint || info.tex.base).then(|| sl(tint, range)),
        ambient_tint: info.tex.ambient.then(|| sl(amb, range)),
        emissive_tint: info.tex.emissive.then(|| sl(emi, range)),
    };
    let n = range.len();
    let [o0, o1, o2] = out;
    let out = [&mut o0[..n], &mut o1[..n], &mut o2[..n]];
    let res = match lighting.keep {
        None => lighting.all.shade_batch(level, &input, &info.surface, out),
        Some(keep) => lighting.all.shade_batch_subset(level, keep, &input, &info.surface, out),
    };
    // Every array above has the range's length, so the batch cannot reject it.
    debug_assert!(res.is_ok(), "{res:?}");
}

/// Copies the lit colours of draw `d`'s per-pixel slots in `range` from `out`.
#[inline(always)]
fn copy_out(
    color: &mut [[f32; TILE_PX]; 3],
    out: &[[f32; BLOCK_PX]; 3],
    range: &core::ops::Range<usize>,
    kinds: &[u8; TILE_PX],
    draw: &[u32; TILE_PX],
    d: u32,
) {
    // A run is whole block rows: whole lane groups.
    for g in (0..range.len()).step_by(LANES) {
        let at = range.start + g;
        let (Ok(k), Ok(dr)) =
            (<&[u8; LANES]>::try_from(&kinds[at..at + LANES]), <&[u32; LANES]>::try_from(&draw[at..at + LANES]))
        else {
            continue;
        };
        let mut on = [0u32; LANES];
        for j in 0..LANES {
            on[j] = (((k[j] == kind::LIT) & (dr[j] == d)) as u32).wrapping_neg();
        }
        for c in 0..3 {
            if let (Ok(dst), Ok(src)) = (
                <&mut [f32; LANES]>::try_from(&mut color[c][at..at + LANES]),
                <&[f32; LANES]>::try_from(&out[c][g..g + LANES]),
            ) {
                merge_f32(dst, src, &on);
            }
        }
    }
}

/// The reference path: every covered pixel lit in `f64`, one at a time, into `color`.
pub(crate) fn reference(ctx: &ShadeCtx, rect: &TileRect, s: &mut TileScratch) -> usize {
    let mut visible = 0;
    for ly in 0..rect.h as usize {
        for lx in 0..rect.w as usize {
            let i = slot(lx, ly);
            let id = s.ids[i];
            if id == NONE {
                continue;
            }
            visible += 1;
            let (px, py) = ((rect.x0 as usize + lx) as i64, (rect.y0 as usize + ly) as i64);
            let c = reference_pixel(ctx, id, px, py);
            for k in 0..3 {
                s.color[k][i] = c[k];
            }
            s.kind[i] = kind::DONE;
        }
    }
    visible
}

fn reference_pixel(ctx: &ShadeCtx, id: u32, px: i64, py: i64) -> [f32; 3] {
    let tri = ctx.tri(id);
    if ctx.infos[tri.draw as usize].tex.shade {
        return tex_reference::reference_pixel(ctx, id, px, py);
    }
    if tri.mode == ShadingMode::Flat {
        return tri.flat;
    }
    let inv_w = [0, 1, 2].map(|k| {
        let v = tri.verts[k] as usize;
        if tri.clipped { ctx.chunks[split_id(id).0].clip_verts[v].inv_w } else { 1.0 / ctx.verts.clip[v][3] as f64 }
    });
    let e = tri.weights(px, py);
    let w = [0, 1, 2].map(|k| e[k] as f64 * inv_w[k]);
    let sum = 1.0 / (w[0] + w[1] + w[2]);
    let b = w.map(|v| v * sum);
    // The difference form, as the fast path's `lerp_into`: constant attributes stay exact.
    let lerp = |f: &dyn Fn(usize) -> DVec3| {
        let v0 = f(0);
        v0 + (f(1) - v0) * b[1] + (f(2) - v0) * b[2]
    };
    if tri.mode == ShadingMode::Gouraud {
        let c = lerp(&|k| {
            let v = tri.verts[k] as usize;
            if tri.clipped {
                ctx.chunks[split_id(id).0].clip_verts[v].color64
            } else {
                ctx.verts.color64(v, tri.back_facing)
            }
        });
        return c.as_vec3().to_array();
    }
    let attrs = [0, 1, 2].map(|k| vertex(ctx, id, tri, k));
    let info = &ctx.infos[tri.draw as usize];
    let world = lerp(&|k| attrs[k].world.as_dvec3());
    let normal = lerp(&|k| attrs[k].normal.as_dvec3());
    let surface =
        if info.has_tint { info.surface.tinted(lerp(&|k| attrs[k].tint.as_dvec3()).as_vec3()) } else { info.surface };
    let terms = ctx.lighting.shade_f64(world, normal, tri.back_facing, &surface);
    terms.sum_of(ctx.lighting.options().terms).as_vec3().to_array()
}
