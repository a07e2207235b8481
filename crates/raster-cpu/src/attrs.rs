//! What the attribute pass's writers share (the untextured one in `shade`, the textured one in
//! `texturing::lanes`), and the reference path: the frame as shading sees it, the triangles
//! prepared once per tile, perspective-correct barycentrics, and the lane-wise writes of
//! attributes into a lane group.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::blend::{merge_f32, merge_u8, merge_u32};
use crate::draw_info::DrawInfo;
use crate::precision::Precision;
use crate::setup::{Chunk, ClipVertex};
use crate::simd::LANES;
use crate::tri::{Tri, split_id};
use crate::vertex::Vertices;
use glam::Vec3;
use lighting_math::Lighting;
use material::{Draw, ShadingMode};

/// The triangle id of a pixel no triangle covers.
pub(crate) const NONE: u32 = u32::MAX;

/// What shading needs from the frame.
pub(crate) struct ShadeCtx<'a> {
    /// The frame's triangles, by setup chunk.
    pub chunks: &'a [Chunk],
    /// What the pipeline knows about each of the frame's draws.
    pub infos: &'a [DrawInfo],
    /// The frame's draws (for their meshes' vertex colours).
    pub draws: &'a [Draw],
    /// The transformed vertices.
    pub verts: &'a Vertices,
    /// Every light of the frame.
    pub lighting: &'a Lighting,
    /// Shading precision.
    pub precision: Precision,
    /// Colour of uncovered pixels.
    pub background: Vec3,
    /// Cull lights per block (off only to test that culling changes nothing).
    pub cull_lights: bool,
    /// Some draw of the frame is textured (else the attribute pass is compiled without the
    /// textured branch: an untextured frame runs exactly the untextured code).
    pub textured: bool,
    /// Some draw of the frame is alpha-masked (likewise for the depth resolve).
    pub masked: bool,
}

impl ShadeCtx<'_> {
    /// The triangle of an id.
    #[inline(always)]
    pub fn tri(&self, id: u32) -> &Tri {
        let (c, l) = split_id(id);
        &self.chunks[c].tris[l]
    }
}

/// Entries of the attribute pass's cache of prepared triangles.
pub(crate) const PREP_CACHE: usize = 64;

/// A triangle's data for the attribute pass, gathered once per triangle and tile.
#[derive(Clone, Copy, Default)]
pub(crate) struct Prep {
    pub id: u32,
    pub mode: ShadingMode,
    pub draw: u32,
    pub has_tint: bool,
    /// The draw is textured: its texture data is in the scratch's `tex_prep` at the same slot.
    pub textured: bool,
    pub edges: [crate::tri::Edge; 3],
    /// The edge values of every lane group the triangle's bounds touch are i32s (see
    /// [`fits_i32`]): its barycentrics take the i32 lanes.
    pub fits32: bool,
    pub inv_w: [f32; 3],
    pub flat: [f32; 3],
    pub world: [Vec3; 3],
    pub normal: [Vec3; 3],
    pub tint: [Vec3; 3],
    pub color: [Vec3; 3],
}

/// A vertex's attributes: from the frame's buffers, or a clipped triangle's own.
pub(crate) struct VertexAttr {
    pub world: Vec3,
    pub normal: Vec3,
    pub tint: Vec3,
}

/// The attributes of vertex `k` of triangle `id`.
pub(crate) fn vertex(ctx: &ShadeCtx, id: u32, tri: &Tri, k: usize) -> VertexAttr {
    let v = tri.verts[k] as usize;
    if tri.clipped {
        let cv: &ClipVertex = &ctx.chunks[split_id(id).0].clip_verts[v];
        return VertexAttr { world: cv.world, normal: cv.normal, tint: cv.tint };
    }
    let info = &ctx.infos[tri.draw as usize];
    let tint = match &ctx.draws[tri.draw as usize].mesh.colors {
        Some(c) => c.get(v - info.base as usize).copied().unwrap_or(Vec3::ONE),
        None => Vec3::ONE,
    };
    VertexAttr { world: ctx.verts.world[v], normal: ctx.verts.normal[v], tint }
}

/// True when the edge values (without bias) at every lane of every lane group that `tri`'s
/// pixel bounds touch are i32s: checked at the corners of that box, where an affine function
/// has its extremes.
pub(crate) fn fits_i32(tri: &Tri) -> bool {
    let l = LANES as i64;
    let [x0, y0, x1, y1] = tri.bbox.map(|v| v as i64);
    let (gx0, gx1) = (x0.div_euclid(l) * l, x1.div_euclid(l) * l + l - 1);
    let fit = |v: i64| v >= i32::MIN as i64 && v <= i32::MAX as i64;
    tri.edges.iter().all(|e| fit(e.at(gx0, y0)) && fit(e.at(gx0, y1)) && fit(e.at(gx1, y0)) && fit(e.at(gx1, y1)))
}

/// Perspective-correct barycentrics of the lane group whose first pixel is (px0, py): the exact
/// edge values rounded to `f32`, times 1/w, normalised — the same arithmetic per pixel as a
/// scalar evaluation. The edge values are exact either way: in i32 lanes where they fit
/// ([`Prep::fits32`]; an i32 rounds to `f32` exactly as the same integer in `f64` does), else in
/// `f64` (exact below 2⁵³).
#[inline(always)]
pub(crate) fn barycentrics(p: &Prep, px0: i64, py: i64) -> [[f32; LANES]; 3] {
    let mut e = [[0.0f32; LANES]; 3];
    if p.fits32 {
        for k in 0..3 {
            let (e0, a) = (p.edges[k].at(px0, py) as i32, p.edges[k].a as i32);
            for j in 0..LANES {
                e[k][j] = e0.wrapping_add(a.wrapping_mul(j as i32)) as f32;
            }
        }
    } else {
        for k in 0..3 {
            let (e0, a) = (p.edges[k].at(px0, py) as f64, p.edges[k].a as f64);
            for j in 0..LANES {
                e[k][j] = (e0 + a * j as f64) as f32;
            }
        }
    }
    let mut b = [[0.0f32; LANES]; 3];
    for j in 0..LANES {
        let w0 = e[0][j] * p.inv_w[0];
        let w1 = e[1][j] * p.inv_w[1];
        let w2 = e[2][j] * p.inv_w[2];
        let inv = 1.0 / (w0 + w1 + w2);
        b[0][j] = w0 * inv;
        b[1][j] = w1 * inv;
        b[2][j] = w2 * inv;
    }
    b
}

/// The lanes of a lane group that one triangle owns: all-ones bits in its lanes, zero elsewhere;
/// and whether it owns all of them (then its writes are plain stores, no merge).
pub(crate) struct Lanes(pub [u32; LANES], pub bool);

impl Lanes {
    #[inline(always)]
    pub(crate) fn of(ids: &[u32; LANES], id: u32) -> Lanes {
        let mut m = [0u32; LANES];
        let mut all = u32::MAX;
        for j in 0..LANES {
            m[j] = ((ids[j] == id) as u32).wrapping_neg();
            all &= m[j];
        }
        Lanes(m, all != 0)
    }

    /// The lanes of bit mask `bits` (bit j: lane j), as [`Lanes::of`] gives them.
    #[inline(always)]
    pub(crate) fn from_bits(bits: u32) -> Lanes {
        let mut m = [0u32; LANES];
        for j in 0..LANES {
            m[j] = ((bits >> j) & 1).wrapping_neg();
        }
        Lanes(m, bits == (1 << LANES) - 1)
    }

    /// `dst[j] = new[j]` in these lanes.
    #[inline(always)]
    pub(crate) fn write_f32(&self, dst: &mut [f32; LANES], new: &[f32; LANES]) {
        if self.1 { *dst = *new } else { merge_f32(dst, new, &self.0) }
    }

    /// `dst[j] = new[j]` in these lanes.
    #[inline(always)]
    pub(crate) fn write_u32(&self, dst: &mut [u32; LANES], new: &[u32; LANES]) {
        if self.1 { *dst = *new } else { merge_u32(dst, new, &self.0) }
    }

    /// `dst[j] = v` in these lanes.
    #[inline(always)]
    pub(crate) fn write_u8(&self, dst: &mut [u8; LANES], v: u8) {
        if self.1 { *dst = [v; LANES] } else { merge_u8(dst, v, &self.0) }
    }
}

/// `dst[j] = v0 + b1[j]·(v1 − v0) + b2[j]·(v2 − v0)` in the lanes `m`: the barycentric blend in
/// its difference form, which keeps an attribute equal at the three vertices exactly (a plane's
/// coordinate, a constant colour), where `v0·b0 + v1·b1 + v2·b2` is off by the rounding of
/// `b0 + b1 + b2` (an ulp that decides the sign of N·L for a light in the surface's plane).
#[inline(always)]
pub(crate) fn lerp_into(dst: &mut [f32], m: &Lanes, b: &[[f32; LANES]; 3], v: [f32; 3]) {
    let Ok(dst) = <&mut [f32; LANES]>::try_from(dst) else { return };
    let (d1, d2) = (v[1] - v[0], v[2] - v[0]);
    let mut x = [0.0f32; LANES];
    for j in 0..LANES {
        x[j] = v[0] + b[1][j] * d1 + b[2][j] * d2;
    }
    m.write_f32(dst, &x);
}

#[inline(always)]
pub(crate) fn sel_const(dst: &mut [f32], m: &Lanes, v: f32) {
    let Ok(dst) = <&mut [f32; LANES]>::try_from(dst) else { return };
    m.write_f32(dst, &[v; LANES]);
}

#[inline(always)]
pub(crate) fn sel_const_u8(dst: &mut [u8], m: &Lanes, v: u8) {
    let Ok(dst) = <&mut [u8; LANES]>::try_from(dst) else { return };
    m.write_u8(dst, v);
}
