//! The reference path's textured pixels: `f64` interpolation of everything, the texels
//! sampled (in `f32`, as the fast path) at the `f64` coordinates rounded once.

use super::common::{Bary64, Binding, perturb64, vertex_tex, world_tangent};
use crate::attrs::{ShadeCtx, vertex};
use crate::tri::split_id;
use glam::{DVec3, DVec4, Mat3, Vec3};
use material::ShadingMode;

/// The colour of pixel (px, py) of the textured triangle `id`.
pub(crate) fn reference_pixel(ctx: &ShadeCtx, id: u32, px: i64, py: i64) -> [f32; 3] {
    let tri = ctx.tri(id);
    let (c, l) = split_id(id);
    let d = tri.draw as usize;
    let (info, draw) = (&ctx.infos[d], &ctx.draws[d]);
    let inv_w = [0, 1, 2].map(|k| {
        let v = tri.verts[k] as usize;
        if tri.clipped { ctx.chunks[c].clip_verts[v].inv_w } else { 1.0 / ctx.verts.clip[v][3] as f64 }
    });
    let bary = Bary64::at(tri, inv_w, px, py);
    let lerp = |f: &dyn Fn(usize) -> DVec3| {
        let v0 = f(0);
        v0 + (f(1) - v0) * bary.b[1] + (f(2) - v0) * bary.b[2]
    };
    let tex = [0, 1, 2].map(|k| vertex_tex(ctx, id, tri, k));
    let (uv, dx, dy) = bary.uvs(&[[tex[0].0[0], tex[1].0[0], tex[2].0[0]], [tex[0].0[1], tex[1].0[1], tex[2].0[1]]]);
    let tx = Binding::of(&draw.textures, &info.tex).texels(&uv, &dx, &dy);
    let (base, emissive) = (tx.base.truncate(), tx.emissive.truncate());
    let terms = ctx.lighting.options().terms;
    if tri.mode != ShadingMode::Phong {
        let (scaled, rest) = match tri.mode {
            ShadingMode::Flat => {
                let rest = ctx.chunks[c].flat_rest.get(l).copied().unwrap_or([0.0; 3]);
                (Vec3::from_array(tri.flat).as_dvec3(), Vec3::from_array(rest).as_dvec3())
            }
            _ => {
                let at = |k: usize, rest: bool| {
                    let v = tri.verts[k] as usize;
                    match (tri.clipped, rest) {
                        (true, false) => ctx.chunks[c].clip_verts[v].color64,
                        (true, true) => ctx.chunks[c].clip_verts[v].rest64,
                        (false, false) => ctx.verts.color64(v, tri.back_facing),
                        (false, true) => ctx.verts.rest64(v, tri.back_facing),
                    }
                };
                (lerp(&|k| at(k, false)), lerp(&|k| at(k, true)))
            }
        };
        let e = if terms.emissive { (info.surface.emissive * emissive).as_dvec3() } else { DVec3::ZERO };
        return (scaled * base.as_dvec3() + rest + e).as_vec3().to_array();
    }
    let attrs = [0, 1, 2].map(|k| vertex(ctx, id, tri, k));
    let world = lerp(&|k| attrs[k].world.as_dvec3());
    let normal = lerp(&|k| attrs[k].normal.as_dvec3());
    let tint = if info.has_tint { lerp(&|k| attrs[k].tint.as_dvec3()).as_vec3() } else { Vec3::ONE };
    let mut surface = info.surface.tinted(tint * base);
    if info.tex.ambient {
        surface.ambient *= tint * base;
    }
    surface.emissive *= emissive;
    // The normal mapped, then flipped as the equation would flip it (see the module docs).
    let flip = tri.back_facing && ctx.lighting.options().two_sided;
    let normal = match tx.normal {
        Some((texel, scale)) => {
            let m = Mat3::from_mat4(draw.transform);
            let t = |k: usize| {
                let t = world_tangent(&m, tex[k].1);
                t.truncate().as_dvec3().extend(t.w as f64)
            };
            let t0 = t(0);
            let tangent: DVec4 = t0 + (t(1) - t0) * bary.b[1] + (t(2) - t0) * bary.b[2];
            perturb64(normal, tangent, texel, scale)
        }
        None => normal,
    };
    let normal = if flip { -normal } else { normal };
    let terms_at = ctx.lighting.shade_f64(world, normal, false, &surface);
    terms_at.sum_of(terms).as_vec3().to_array()
}
