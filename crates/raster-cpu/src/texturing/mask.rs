//! The alpha mask (`alpha_cutoff`) in the depth resolve: a cut pixel writes neither depth nor
//! triangle id, so whatever lies behind it is drawn there.

use super::common::{Bary64, Binding, set_of, vertex_tex};
use crate::attrs::ShadeCtx;
use crate::raster::resolve;
use crate::tile::{BLOCK, TILE_PX, TileRect, slot};
use crate::tri::Tri;

/// [`resolve`] for a triangle of a masked draw: the same coverage test and depth arithmetic,
/// pixel by pixel, and a pixel that would win the depth test is kept only when
/// `base_alpha · base texel alpha` is not below the cutoff.
///
/// The texel is sampled as shading samples it (coordinates, derivatives and level of detail in
/// `f64` from the triangle's `f32` 1/w, then rounded), the same in both precisions.
pub(crate) fn resolve_masked(
    ctx: &ShadeCtx,
    tri: &Tri,
    id: u32,
    rect: &TileRect,
    depth: &mut [f32; TILE_PX],
    ids: &mut [u32; TILE_PX],
) {
    let textures = &ctx.draws[tri.draw as usize].textures;
    let (Some(base), Some(cutoff)) = (Binding::base_only(textures), textures.alpha_cutoff) else {
        return resolve(tri, id, rect, depth, ids);
    };
    let x0 = (tri.bbox[0] as i64).max(rect.x0 as i64);
    let x1 = (tri.bbox[2] as i64).min(rect.x1() as i64);
    let y0 = (tri.bbox[1] as i64).max(rect.y0 as i64);
    let y1 = (tri.bbox[3] as i64).min(rect.y1() as i64);
    let (rx, ry) = (rect.x0 as i64, rect.y0 as i64);
    let set = textures.base.as_ref().map_or(0, set_of);
    let tex = [0, 1, 2].map(|k| vertex_tex(ctx, id, tri, k).0[set]);
    let mut uv = [[glam::Vec2::ZERO; 3]; 2];
    uv[set] = tex;
    let inv_w = tri.inv_w.map(|v| v as f64);
    let p = tri.depth;
    for py in y0..=y1 {
        let zrow = p.z00 + p.dzdy * py as f64;
        for px in x0..=x1 {
            if !tri.edges.iter().all(|e| e.at(px, py) + e.bias >= 0) {
                continue;
            }
            // The lanes' depth arithmetic, from the start of the pixel's lane group.
            let px0 = rx + ((px - rx) as usize / BLOCK * BLOCK) as i64;
            let z = (zrow + p.dzdx * px0 as f64) as f32 + p.dzdx as f32 * (px - px0) as f32;
            let i = slot((px - rx) as usize, (py - ry) as usize);
            let nearer = z < depth[i];
            if !nearer {
                continue;
            }
            let (uv, dx, dy) = Bary64::at(tri, inv_w, px, py).uvs(&uv);
            let alpha = textures.base_alpha * base.read(&uv, &dx, &dy).w;
            let cut = alpha < cutoff;
            if !cut {
                depth[i] = z;
                ids[i] = id;
            }
        }
    }
}
