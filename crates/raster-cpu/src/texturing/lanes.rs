//! The fast path's attribute pass for textured triangles: barycentrics and their derivatives
//! 16 lanes at a time, then each owned lane sampled one by one.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use super::common::{Binding, TexPrep, Texels, perturb};
use crate::attrs::{Lanes, Prep, ShadeCtx, lerp_into, sel_const_u8};
use crate::scratch::TileScratch;
use crate::simd::LANES;
use crate::tile::kind;
use glam::{Vec2, Vec3, Vec4};
use material::ShadingMode;

/// Perspective-correct barycentrics of a lane group and their x and y derivatives per pixel.
struct Bary {
    b: [[f32; LANES]; 3],
    dx: [[f32; LANES]; 3],
    dy: [[f32; LANES]; 3],
}

impl Bary {
    /// The lanes of the group whose first pixel is (px0, py); arithmetic of the untextured
    /// path's barycentrics, plus `∂b_k = (∂w_k − b_k · ∂Q) / Q`.
    #[inline(always)]
    fn of(p: &Prep, t: &TexPrep, px0: i64, py: i64) -> Bary {
        let mut r = Bary { b: [[0.0; LANES]; 3], dx: [[0.0; LANES]; 3], dy: [[0.0; LANES]; 3] };
        let e0 = [0, 1, 2].map(|k| p.edges[k].at(px0, py) as f64);
        let a = [0, 1, 2].map(|k| p.edges[k].a as f64);
        let qx = t.dw[0][0] + t.dw[0][1] + t.dw[0][2];
        let qy = t.dw[1][0] + t.dw[1][1] + t.dw[1][2];
        for j in 0..LANES {
            let w = [0, 1, 2].map(|k| ((e0[k] + a[k] * j as f64) as f32) * p.inv_w[k]);
            let inv = 1.0 / (w[0] + w[1] + w[2]);
            for k in 0..3 {
                let b = w[k] * inv;
                r.b[k][j] = b;
                r.dx[k][j] = (t.dw[0][k] - b * qx) * inv;
                r.dy[k][j] = (t.dw[1][k] - b * qy) * inv;
            }
        }
        r
    }

    /// Lane `j`'s coordinates of both sets and their derivatives.
    #[inline(always)]
    fn uvs(&self, t: &TexPrep, j: usize) -> ([Vec2; 2], [Vec2; 2], [Vec2; 2]) {
        let f = |s: usize, w: &[[f32; LANES]; 3], base: bool| {
            let v = &t.uv[s];
            let (d1, d2) = (v[1] - v[0], v[2] - v[0]);
            let o = if base { v[0] } else { Vec2::ZERO };
            o + d1 * w[1][j] + d2 * w[2][j]
        };
        (
            [f(0, &self.b, true), f(1, &self.b, true)],
            [f(0, &self.dx, false), f(1, &self.dx, false)],
            [f(0, &self.dy, false), f(1, &self.dy, false)],
        )
    }

    /// Lane `j`'s blend of three vectors (difference form).
    #[inline(always)]
    fn lerp<V>(&self, v: [V; 3], j: usize) -> V
    where
        V: Copy + core::ops::Add<Output = V> + core::ops::Sub<Output = V> + core::ops::Mul<f32, Output = V>,
    {
        v[0] + (v[1] - v[0]) * self.b[1][j] + (v[2] - v[0]) * self.b[2][j]
    }
}

/// The textured counterpart of the attribute pass's `interpolate`: writes triangle `p`'s
/// attributes (and texels) into its lanes of the lane group at `slot0`, first pixel (px0, py).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn interpolate(
    ctx: &ShadeCtx,
    p: &Prep,
    t: &TexPrep,
    px0: i64,
    py: i64,
    ids: &[u32; LANES],
    slot0: usize,
    s: &mut TileScratch,
) {
    let m = &Lanes::of(ids, p.id);
    let d = p.draw as usize;
    let (info, draw) = (&ctx.infos[d], &ctx.draws[d]);
    let binding = Binding::of(&draw.textures, &info.tex);
    let bary = Bary::of(p, t, px0, py);
    let r = slot0..slot0 + LANES;
    let emissive = if ctx.lighting.options().terms.emissive { info.surface.emissive } else { Vec3::ZERO };
    if p.mode != ShadingMode::Phong {
        for j in 0..LANES {
            if m.0[j] == 0 {
                continue;
            }
            let (uv, dx, dy) = bary.uvs(t, j);
            let tx = binding.texels(&uv, &dx, &dy);
            let (scaled, rest) = match p.mode {
                ShadingMode::Flat => (Vec3::from_array(p.flat), t.rest[0]),
                _ => (bary.lerp(p.color, j), bary.lerp(t.rest, j)),
            };
            let c = scaled * tx.base.truncate() + rest + emissive * tx.emissive.truncate();
            for k in 0..3 {
                s.color[k][slot0 + j] = c[k];
            }
        }
        sel_const_u8(&mut s.kind[r], m, kind::DONE);
        return;
    }
    for c in 0..3 {
        lerp_into(&mut s.pos[c][r.clone()], m, &bary.b, [p.world[0][c], p.world[1][c], p.world[2][c]]);
        lerp_into(&mut s.nrm[c][r.clone()], m, &bary.b, [p.normal[0][c], p.normal[1][c], p.normal[2][c]]);
    }
    for j in 0..LANES {
        if m.0[j] == 0 {
            continue;
        }
        let (uv, dx, dy) = bary.uvs(t, j);
        let tx = binding.texels(&uv, &dx, &dy);
        write_lit(s, slot0 + j, p, t, &bary, j, &tx);
        s.draw[slot0 + j] = p.draw;
    }
    sel_const_u8(&mut s.kind[r], m, kind::LIT);
}

/// A per-pixel lane's modulations (and normal-mapped normal) from its texels.
#[inline(always)]
fn write_lit(s: &mut TileScratch, i: usize, p: &Prep, t: &TexPrep, bary: &Bary, j: usize, tx: &Texels) {
    let base = tx.base.truncate();
    // The vertex colour scales the base colour: m_d, and m_a where it follows the base colour.
    let tint = if p.has_tint { bary.lerp(p.tint, j) } else { Vec3::ONE } * base;
    let emissive = tx.emissive.truncate();
    for k in 0..3 {
        s.tint[k][i] = tint[k];
        s.amb[k][i] = tint[k];
        s.emi[k][i] = emissive[k];
    }
    if let Some((texel, scale)) = tx.normal {
        let n = Vec3::new(s.nrm[0][i], s.nrm[1][i], s.nrm[2][i]);
        let tangent: Vec4 = bary.lerp(t.tangent, j);
        // A two-sided back face's normal came flipped: mapped as the front's, then flipped.
        let n = if t.flip { -perturb(-n, tangent, texel, scale) } else { perturb(n, tangent, texel, scale) };
        for k in 0..3 {
            s.nrm[k][i] = n[k];
        }
    }
}
