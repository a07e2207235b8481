//! Triangle setup: clip, project, snap to fixed point, decide facing, cull, drop degenerate and
//! non-finite triangles, and build the edge functions, depth plane and attributes.

use crate::clip::{ClipVert, ClipVolume, Clipped, clip_triangle};
use crate::precision::{Precision, d, shade_point};
use crate::tri::{DepthPlane, Edge, SUBPIXEL, Tri};
use crate::vertex::{DrawVertices, Vertex};
use glam::{DVec3, DVec4, Vec3};
use lighting_math::{Lighting, Surface};
use material::ShadingMode;
use rayon::prelude::*;

/// Triangles per parallel setup job.
const CHUNK: usize = 512;

/// What setup needs to know about the frame.
pub(crate) struct SetupCtx<'a> {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Clip volume (near, far, guard band).
    pub volume: ClipVolume,
    /// Skip back faces.
    pub cull_back_faces: bool,
    /// The frame's lights (flat shading lights each triangle here).
    pub lighting: &'a Lighting,
    /// Shading precision.
    pub precision: Precision,
}

/// What setup needs to know about a draw.
#[derive(Clone, Copy, Debug)]
pub(crate) struct DrawInfo {
    /// Index in the frame's draws.
    pub index: u32,
    /// Material colours.
    pub surface: Surface,
    /// Shading mode.
    pub mode: ShadingMode,
    /// Negative determinant: screen winding is swapped.
    pub mirrored: bool,
    /// The mesh has vertex colours.
    pub has_tint: bool,
}

/// A vertex after the perspective divide and viewport transform.
#[derive(Clone, Copy, Debug)]
struct Projected {
    /// Screen position in pixels (y down), unsnapped.
    screen: [f64; 2],
    /// Snapped fixed-point position.
    fixed: [i64; 2],
    /// Depth z/w.
    z: f64,
    /// 1/w.
    inv_w: f64,
}

impl SetupCtx<'_> {
    fn project(&self, p: DVec4) -> Projected {
        let inv_w = 1.0 / p.w;
        let sx = (p.x * inv_w * 0.5 + 0.5) * self.width as f64;
        let sy = (0.5 - p.y * inv_w * 0.5) * self.height as f64;
        let s = SUBPIXEL as f64;
        Projected { screen: [sx, sy], fixed: [(sx * s).round() as i64, (sy * s).round() as i64], z: p.z * inv_w, inv_w }
    }
}

/// Sets up every triangle of a draw (in parallel, keeping the mesh's order) and appends them to `out`.
pub(crate) fn setup_draw(ctx: &SetupCtx, info: &DrawInfo, indices: &[u32], dv: &DrawVertices, out: &mut Vec<Tri>) {
    let parts: Vec<Vec<Tri>> = indices
        .par_chunks(3 * CHUNK)
        .map(|chunk| {
            let mut tris = Vec::with_capacity(chunk.len() / 3);
            for t in chunk.chunks_exact(3) {
                setup_triangle(ctx, info, dv, [t[0] as usize, t[1] as usize, t[2] as usize], &mut tris);
            }
            tris
        })
        .collect();
    for p in parts {
        out.extend(p);
    }
}

/// The original triangle, as the vertex stage left it.
struct Source<'a> {
    idx: [usize; 3],
    v: [&'a Vertex; 3],
    dv: &'a DrawVertices,
}

fn setup_triangle(ctx: &SetupCtx, info: &DrawInfo, dv: &DrawVertices, idx: [usize; 3], out: &mut Vec<Tri>) {
    let (Some(a), Some(b), Some(c)) = (dv.verts.get(idx[0]), dv.verts.get(idx[1]), dv.verts.get(idx[2])) else {
        return;
    };
    let src = Source { idx, v: [a, b, c], dv };
    if src.v.iter().any(|v| !(v.clip.is_finite() && v.world.is_finite() && v.tint.is_finite())) {
        return;
    }
    let clip = src.v.map(|v| v.clip.as_dvec4());
    match clip_triangle(clip, &ctx.volume) {
        Clipped::Outside => {}
        Clipped::Inside => {
            let verts = [0, 1, 2].map(|k| ClipVert { clip: clip[k], bary: DVec3::AXES[k] });
            let p = verts.map(|v| ctx.project(v.clip));
            let area = fixed_area(&p);
            if area == 0 {
                return;
            }
            let back_facing = (area < 0) == info.mirrored;
            if let Some(flat) = facing_checked(ctx, info, &src, back_facing) {
                out.extend(build(ctx, info, &src, verts, p, back_facing, flat));
            }
        }
        Clipped::Cut(poly) => {
            let verts = poly.verts();
            let p: Vec<Projected> = verts.iter().map(|v| ctx.project(v.clip)).collect();
            let area: f64 = (0..p.len())
                .map(|i| {
                    let (s, t) = (p[i].screen, p[(i + 1) % p.len()].screen);
                    s[0] * t[1] - t[0] * s[1]
                })
                .sum();
            if !area.is_finite() || area == 0.0 {
                return;
            }
            let back_facing = (area < 0.0) == info.mirrored;
            let Some(flat) = facing_checked(ctx, info, &src, back_facing) else { return };
            for k in 1..verts.len() - 1 {
                let fan = [0, k, k + 1];
                let pf = fan.map(|i| p[i]);
                let fa = fixed_area(&pf);
                // A fan piece whose snapped winding disagrees with the polygon's is a sliver: drop it.
                if fa == 0 || (fa < 0) != (area < 0.0) {
                    continue;
                }
                out.extend(build(ctx, info, &src, fan.map(|i| verts[i]), pf, back_facing, flat));
            }
        }
    }
}

/// Culls back faces; otherwise returns the flat colour (zero unless the draw is flat-shaded).
fn facing_checked(ctx: &SetupCtx, info: &DrawInfo, src: &Source, back_facing: bool) -> Option<DVec3> {
    if back_facing && ctx.cull_back_faces {
        return None;
    }
    Some(if info.mode == ShadingMode::Flat { flat_color(ctx, info, src, back_facing) } else { DVec3::ZERO })
}

/// Twice the signed area of the snapped triangle (negative: counter-clockwise on screen).
fn fixed_area(p: &[Projected; 3]) -> i64 {
    let [a, b, c] = p.map(|p| p.fixed);
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// The flat colour: lit once with the face normal (following the winding, swapped when
/// mirrored) at the centroid, with the centroid's tint.
fn flat_color(ctx: &SetupCtx, info: &DrawInfo, src: &Source, back_facing: bool) -> DVec3 {
    let w = src.v.map(|v| d(v.world));
    let n = (w[1] - w[0]).cross(w[2] - w[0]);
    let n = if info.mirrored { -n } else { n };
    let centroid = (w[0] + w[1] + w[2]) / 3.0;
    let tint = (src.v[0].tint + src.v[1].tint + src.v[2].tint) / 3.0;
    let lighting = src.dv.lighting.as_ref().unwrap_or(ctx.lighting);
    shade_point(ctx.precision, lighting, centroid, n, back_facing, &info.surface.tinted(tint))
}

/// Builds the rasterizable triangle from three (possibly clipped) vertices.
fn build(
    ctx: &SetupCtx,
    info: &DrawInfo,
    src: &Source,
    mut verts: [ClipVert; 3],
    mut p: [Projected; 3],
    back_facing: bool,
    flat: DVec3,
) -> Option<Tri> {
    if fixed_area(&p) < 0 {
        verts.swap(1, 2);
        p.swap(1, 2);
    }
    let f = p.map(|p| p.fixed);
    let edges = [Edge::new(f[1], f[2]), Edge::new(f[2], f[0]), Edge::new(f[0], f[1])];
    let bbox = pixel_bounds(&f, ctx.width, ctx.height)?;
    let area = edges[0].at(0, 0) + edges[1].at(0, 0) + edges[2].at(0, 0);
    if area <= 0 {
        return None;
    }
    let z = p.map(|p| p.z);
    let plane = |sel: fn(&Edge) -> i64| (0..3).map(|k| z[k] * sel(&edges[k]) as f64).sum::<f64>() / area as f64;
    let depth = DepthPlane { z00: plane(|e| e.c), dzdx: plane(|e| e.a), dzdy: plane(|e| e.b) };
    let attr = |get: &dyn Fn(&Vertex) -> Vec3| verts.map(|v| lerp_src(src, v.bary, get).as_vec3());
    let color = if info.mode == ShadingMode::Gouraud {
        verts.map(|v| (0..3).map(|j| src.dv.color(src.idx[j], back_facing) * v.bary[j]).sum())
    } else {
        [DVec3::ZERO; 3]
    };
    Some(Tri {
        edges,
        bbox,
        depth,
        inv_w: p.map(|p| p.inv_w),
        inv_w_f32: p.map(|p| p.inv_w as f32),
        color_f32: color.map(|c| c.as_vec3()),
        flat_f32: flat.as_vec3().to_array(),
        world: attr(&|v| v.world),
        normal: attr(&|v| v.normal),
        tint: attr(&|v| v.tint),
        color,
        flat,
        draw: info.index,
        mode: info.mode,
        back_facing,
    })
}

/// An attribute of the original triangle at barycentric coordinates `bary` (exact when `bary`
/// is a unit vector: unclipped vertices keep their values).
fn lerp_src(src: &Source, bary: DVec3, get: &dyn Fn(&Vertex) -> Vec3) -> DVec3 {
    (0..3).filter(|&j| bary[j] != 0.0).map(|j| d(get(src.v[j])) * bary[j]).sum()
}

/// The pixels whose centres may be covered: inclusive bounds clipped to the image, or `None`.
fn pixel_bounds(f: &[[i64; 2]; 3], width: u32, height: u32) -> Option<[i32; 4]> {
    let lo = |i: usize| f.iter().map(|p| p[i]).min().unwrap_or(0);
    let hi = |i: usize| f.iter().map(|p| p[i]).max().unwrap_or(0);
    let half = SUBPIXEL / 2;
    // Pixel px's centre is at 256·px + 128: the first centre ≥ lo and the last ≤ hi.
    let first = |v: i64| (v - half + SUBPIXEL - 1).div_euclid(SUBPIXEL);
    let last = |v: i64| (v - half).div_euclid(SUBPIXEL);
    let x0 = first(lo(0)).max(0);
    let y0 = first(lo(1)).max(0);
    let x1 = last(hi(0)).min(width as i64 - 1);
    let y1 = last(hi(1)).min(height as i64 - 1);
    (x0 <= x1 && y0 <= y1).then_some([x0 as i32, y0 as i32, x1 as i32, y1 as i32])
}
