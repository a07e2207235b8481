//! Triangle setup: clip, project, snap to fixed point, decide facing, cull, drop degenerate and
//! non-finite triangles, and build the edge functions and depth plane. Flat-shaded triangles are
//! lit here, in SIMD batches. Setup runs in parallel chunks of a draw's triangles; each chunk
//! keeps its triangles (and the new vertices of clipped ones) in buffers reused every frame.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::binning::ChunkBins;
use crate::clip::{ClipVert, Clipped, clip_coded};
use crate::draw_info::DrawInfo;
use crate::precision::Precision;
use crate::simd::multiversion;
use crate::split::{split_surfaces, split_terms};
use crate::tile::Grid;
use crate::tri::{DepthPlane, Edge, SUBPIXEL, Tri};
use crate::vertex::{Projected, Vertices, Viewport};
use glam::{DVec3, DVec4, Vec2, Vec3, Vec4};
use lighting_math::{BatchInput, Lighting, Surface};
use material::{Draw, ShadingMode};

/// Source triangles per setup chunk (a clipped triangle yields at most 7 pieces, so a chunk
/// holds fewer than 2¹⁴ triangles: see [`crate::tri::LOCAL_BITS`]).
pub(crate) const CHUNK_TRIS: usize = 2048;

/// What setup needs to know about the frame.
pub(crate) struct SetupCtx<'a> {
    /// The viewport and clip volume.
    pub viewport: Viewport,
    /// Skip back faces.
    pub cull_back_faces: bool,
    /// Shading precision.
    pub precision: Precision,
    /// The transformed vertices.
    pub verts: &'a Vertices,
    /// The tile grid (each chunk bins its triangles).
    pub grid: Grid,
    /// Time spent binning, nanoseconds summed over threads.
    pub binning_ns: std::sync::atomic::AtomicU64,
}

/// A vertex made by clipping: the original triangle's attributes at its barycentric position.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClipVertex {
    /// World-space position.
    pub world: Vec3,
    /// World-space normal (not renormalised).
    pub normal: Vec3,
    /// Vertex colour (diffuse tint).
    pub tint: Vec3,
    /// Gouraud colour, for the triangle's facing (of a textured draw: the part the base
    /// texture scales).
    pub color: Vec3,
    /// `color` of the reference.
    pub color64: DVec3,
    /// Textured Gouraud draws: the part of the colour the base texture does not scale.
    pub rest: Vec3,
    /// `rest` of the reference.
    pub rest64: DVec3,
    /// Textured draws: texture coordinates of both sets (zero for a set the mesh lacks).
    pub uv: [Vec2; 2],
    /// Normal-mapped draws: the model-space tangent and handedness.
    pub tangent: Vec4,
    /// 1/w, in `f64` (the reference's).
    pub inv_w: f64,
}

/// The flat-shaded triangles of a chunk, gathered for one batch of lighting.
#[derive(Debug, Default)]
struct FlatBatch {
    pos: [Vec<f32>; 3],
    nrm: [Vec<f32>; 3],
    tint: [Vec<f32>; 3],
    back: Vec<bool>,
    out: [Vec<f32>; 3],
    /// Per triangle of the chunk: its batch slot.
    slot: Vec<u32>,
}

/// One setup job's triangles, kept from frame to frame.
#[derive(Debug, Default)]
pub(crate) struct Chunk {
    /// The draw (index into the frame's draws).
    pub draw: u32,
    /// First source triangle of the draw.
    pub first: u32,
    /// Source triangles.
    pub count: u32,
    /// The triangles set up.
    pub tris: Vec<Tri>,
    /// New vertices of clipped triangles (indexed by their `Tri::verts`).
    pub clip_verts: Vec<ClipVertex>,
    /// The triangles by tile.
    pub bins: ChunkBins,
    /// Flat textured draws: per triangle, the part of its colour the base texture does not
    /// scale (`Tri::flat` holds the part it scales).
    pub flat_rest: Vec<[f32; 3]>,
    flat: FlatBatch,
}

/// The source triangle being set up.
struct Source<'a> {
    /// Global vertex indices.
    g: [usize; 3],
    draw: &'a Draw,
    info: &'a DrawInfo,
    /// The lighting of the draw's flat colours.
    lighting: &'a Lighting,
}

multiversion! {
    /// Sets up the chunk's triangles of `draw` (lit with `lighting` where flat-shaded) and bins
    /// them; `index` is the chunk's index in the frame.
    pub(crate) fn setup_chunk(
        ctx: &SetupCtx<'_>,
        draw: &Draw,
        info: &DrawInfo,
        lighting: &Lighting,
        index: usize,
        chunk: &mut Chunk,
    ) => setup_chunk_impl
}

#[inline(always)]
fn setup_chunk_impl(
    _level: lighting_math::SimdLevel,
    ctx: &SetupCtx,
    draw: &Draw,
    info: &DrawInfo,
    lighting: &Lighting,
    index: usize,
    chunk: &mut Chunk,
) {
    chunk.tris.clear();
    chunk.clip_verts.clear();
    chunk.flat_rest.clear();
    let f = &mut chunk.flat;
    f.slot.clear();
    for v in f.pos.iter_mut().chain(f.nrm.iter_mut()).chain(f.tint.iter_mut()) {
        v.clear();
    }
    f.back.clear();
    let base = info.base as usize;
    let (first, count) = (chunk.first as usize, chunk.count as usize);
    for t in draw.mesh.indices[3 * first..3 * (first + count)].chunks_exact(3) {
        let src =
            Source { g: [base + t[0] as usize, base + t[1] as usize, base + t[2] as usize], draw, info, lighting };
        setup_triangle(ctx, &src, chunk);
    }
    if info.mode == ShadingMode::Flat
        && let Precision::Fast(level) = ctx.precision
    {
        if info.tex.shade {
            let (scaled, rest) = split_surfaces(&info.surface, info.tex.ambient);
            shade_flat(level, lighting, &rest, (info.has_tint, false), chunk);
            let Chunk { tris, flat_rest, .. } = chunk;
            flat_rest.extend(tris.iter().map(|t| t.flat));
            // The vertex colour scales the base colour, so m_a too where m_a follows it.
            shade_flat(level, lighting, &scaled, (info.has_tint, info.tex.ambient), chunk);
        } else {
            shade_flat(level, lighting, &info.surface, (info.has_tint, false), chunk);
        }
    }
    let t = std::time::Instant::now();
    let Chunk { bins, tris, .. } = chunk;
    bins.fill(index, tris, &ctx.grid);
    ctx.binning_ns.fetch_add(t.elapsed().as_nanos() as u64, std::sync::atomic::Ordering::Relaxed);
}

/// Lights the chunk's flat triangles in one batch and stores their colours; `(tinted,
/// tint_ambient)`: the triangles' vertex colours scale m_d, and m_a too.
fn shade_flat(
    level: lighting_math::SimdLevel,
    lighting: &Lighting,
    surface: &Surface,
    (tinted, tint_ambient): (bool, bool),
    chunk: &mut Chunk,
) {
    let f = &mut chunk.flat;
    let n = f.back.len();
    for o in f.out.iter_mut() {
        o.resize(n, 0.0);
    }
    let input = BatchInput {
        position: [&f.pos[0], &f.pos[1], &f.pos[2]],
        normal: [&f.nrm[0], &f.nrm[1], &f.nrm[2]],
        back_facing: &f.back,
        tint: tinted.then_some([&f.tint[0][..], &f.tint[1][..], &f.tint[2][..]]),
        ambient_tint: (tinted && tint_ambient).then_some([&f.tint[0][..], &f.tint[1][..], &f.tint[2][..]]),
        emissive_tint: None,
    };
    let [o0, o1, o2] = &mut f.out;
    let res = lighting.shade_batch(level, &input, surface, [&mut o0[..], &mut o1[..], &mut o2[..]]);
    // Every array above has one entry per flat source triangle, so the batch cannot reject it.
    debug_assert!(res.is_ok(), "{res:?}");
    for (tri, &s) in chunk.tris.iter_mut().zip(&f.slot) {
        let s = s as usize;
        tri.flat = [f.out[0][s], f.out[1][s], f.out[2][s]];
    }
}

#[inline(always)]
fn setup_triangle(ctx: &SetupCtx, src: &Source, chunk: &mut Chunk) {
    let v = ctx.verts;
    let [g0, g1, g2] = src.g;
    let pv = [v.proj[g0], v.proj[g1], v.proj[g2]];
    if !(pv[0].finite && pv[1].finite && pv[2].finite) {
        return;
    }
    let codes = [pv[0].code, pv[1].code, pv[2].code];
    if codes == [0; 3] {
        // Inside the clip volume: the vertices were projected once, for all their triangles.
        let area = fixed_area(&pv);
        if area == 0 {
            return;
        }
        let back_facing = (area < 0) == src.info.mirrored;
        if back_facing && ctx.cull_back_faces {
            return;
        }
        let before = chunk.tris.len();
        chunk.tris.extend(build(ctx, src, [g0 as u32, g1 as u32, g2 as u32], pv, back_facing, false));
        if src.info.mode == ShadingMode::Flat {
            finish_flat(ctx, src, back_facing, before, chunk);
        }
        return;
    }
    let clip = map3(src.g, |g| {
        let c = v.clip[g];
        DVec4::new(c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64)
    });
    match clip_coded(clip, codes, &ctx.viewport.volume) {
        Clipped::Outside | Clipped::Inside => {}
        Clipped::Cut(poly) => {
            let verts = poly.verts();
            let mut p = [Projected::default(); 9];
            let mut screen = [[0.0f64; 2]; 9];
            let mut inv_w = [0.0f64; 9];
            for (k, cv) in verts.iter().enumerate() {
                p[k] = ctx.viewport.project(cv.clip);
                (screen[k], _, inv_w[k]) = ctx.viewport.screen(cv.clip);
            }
            let (p, screen) = (&p[..verts.len()], &screen[..verts.len()]);
            let area: f64 = (0..p.len())
                .map(|i| {
                    let (s, t) = (screen[i], screen[(i + 1) % p.len()]);
                    s[0] * t[1] - t[0] * s[1]
                })
                .sum();
            if !area.is_finite() || area == 0.0 {
                return;
            }
            let back_facing = (area < 0.0) == src.info.mirrored;
            if back_facing && ctx.cull_back_faces {
                return;
            }
            let before = chunk.tris.len();
            let first = chunk.clip_verts.len() as u32;
            for (cv, w) in verts.iter().zip(inv_w) {
                chunk.clip_verts.push(clip_vertex(ctx, src, cv, w, back_facing));
            }
            for k in 1..verts.len() - 1 {
                let fan = [0, k, k + 1];
                let pf = fan.map(|i| p[i]);
                let fa = fixed_area(&pf);
                // A fan piece whose snapped winding disagrees with the polygon's is a sliver: drop it.
                if fa == 0 || (fa < 0) != (area < 0.0) {
                    continue;
                }
                chunk.tris.extend(build(ctx, src, fan.map(|i| first + i as u32), pf, back_facing, true));
            }
            finish_flat(ctx, src, back_facing, before, chunk);
        }
    }
}

/// The original triangle's attributes at a clipped vertex.
fn clip_vertex(ctx: &SetupCtx, src: &Source, cv: &ClipVert, inv_w: f64, back_facing: bool) -> ClipVertex {
    let v = ctx.verts;
    let lerp = |get: &dyn Fn(usize) -> DVec3| -> DVec3 {
        (0..3).filter(|&j| cv.bary[j] != 0.0).map(|j| get(src.g[j]) * cv.bary[j]).sum()
    };
    let tint = |g: usize| match &src.draw.mesh.colors {
        Some(c) => c[g - src.info.base as usize].as_dvec3(),
        None => DVec3::ONE,
    };
    let gouraud = src.info.mode == ShadingMode::Gouraud;
    let reference = ctx.precision == Precision::Reference;
    let (tex, rest) = (src.info.tex.shade || src.info.tex.mask, gouraud && src.info.tex.shade);
    let mesh = &*src.draw.mesh;
    let local = |g: usize| g - src.info.base as usize;
    let uv = |set: u32| match mesh.uv(set) {
        Some(uv) if tex => lerp(&|g| uv[local(g)].as_dvec2().extend(0.0)).truncate().as_vec2(),
        _ => Vec2::ZERO,
    };
    let tangent = match &mesh.tangents {
        Some(t) if src.info.tex.normal => {
            let w: DVec4 =
                (0..3).filter(|&j| cv.bary[j] != 0.0).map(|j| t[local(src.g[j])].as_dvec4() * cv.bary[j]).sum();
            w.as_vec4()
        }
        _ => Vec4::ZERO,
    };
    ClipVertex {
        world: lerp(&|g| v.world[g].as_dvec3()).as_vec3(),
        normal: lerp(&|g| v.normal[g].as_dvec3()).as_vec3(),
        tint: lerp(&tint).as_vec3(),
        color: if gouraud { lerp(&|g| v.color(g, back_facing).as_dvec3()).as_vec3() } else { Vec3::ZERO },
        color64: if gouraud && reference { lerp(&|g| v.color64(g, back_facing)) } else { DVec3::ZERO },
        rest: if rest { lerp(&|g| v.rest(g, back_facing).as_dvec3()).as_vec3() } else { Vec3::ZERO },
        rest64: if rest && reference { lerp(&|g| v.rest64(g, back_facing)) } else { DVec3::ZERO },
        uv: [uv(0), uv(1)],
        tangent,
        inv_w,
    }
}

/// Gives the triangles pushed since `before` (the pieces of one source triangle) their flat
/// colour, or its batch slot: lit once with the face normal (following the winding, swapped
/// when mirrored) at the centroid, with the centroid's tint. Only flat draws, and only source
/// triangles that left a piece to rasterize, are lit.
fn finish_flat(ctx: &SetupCtx, src: &Source, back_facing: bool, before: usize, chunk: &mut Chunk) {
    let pieces = chunk.tris.len() - before;
    if src.info.mode != ShadingMode::Flat || pieces == 0 {
        return;
    }
    let v = ctx.verts;
    let w = map3(src.g, |g| v.world[g].as_dvec3());
    let n = (w[1] - w[0]).cross(w[2] - w[0]);
    let n = if src.info.mirrored { -n } else { n };
    let centroid = (w[0] + w[1] + w[2]) / 3.0;
    let tint = match &src.draw.mesh.colors {
        Some(c) => src.g.map(|g| c[g - src.info.base as usize]).into_iter().sum::<Vec3>() / 3.0,
        None => Vec3::ONE,
    };
    match ctx.precision {
        Precision::Fast(_) => {
            let f = &mut chunk.flat;
            let slot = f.back.len() as u32;
            let (c, nf) = (centroid.as_vec3(), n.as_vec3());
            for k in 0..3 {
                f.pos[k].push(c[k]);
                f.nrm[k].push(nf[k]);
                f.tint[k].push(tint[k]);
            }
            f.back.push(back_facing);
            f.slot.extend(core::iter::repeat_n(slot, pieces));
        }
        Precision::Reference => {
            let mut s = src.info.surface.tinted(tint);
            if src.info.tex.shade && src.info.tex.ambient {
                s.ambient *= tint;
            }
            let terms = src.lighting.shade_f64(centroid, n, back_facing, &s);
            let set = src.lighting.options().terms;
            let (c, rest) = match src.info.tex.shade {
                true => split_terms(&terms, set, src.info.tex.ambient),
                false => (terms.sum_of(set), DVec3::ZERO),
            };
            for t in &mut chunk.tris[before..] {
                t.flat = c.as_vec3().to_array();
                if src.info.tex.shade {
                    chunk.flat_rest.push(rest.as_vec3().to_array());
                }
            }
        }
    }
}

/// Twice the signed area of the snapped triangle (negative: counter-clockwise on screen).
#[inline(always)]
fn fixed_area(p: &[Projected; 3]) -> i64 {
    let [a, b, c] = [wide(p[0].fixed), wide(p[1].fixed), wide(p[2].fixed)];
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// Builds the rasterizable triangle from three (possibly clipped) vertices.
#[inline(always)]
fn build(
    ctx: &SetupCtx,
    src: &Source,
    mut verts: [u32; 3],
    mut p: [Projected; 3],
    back_facing: bool,
    clipped: bool,
) -> Option<Tri> {
    if fixed_area(&p) < 0 {
        verts.swap(1, 2);
        p.swap(1, 2);
    }
    let f = [wide(p[0].fixed), wide(p[1].fixed), wide(p[2].fixed)];
    // Bounds first: most triangles of a dense mesh cover no pixel centre, and end here.
    let bbox = pixel_bounds(&f, ctx.grid.width, ctx.grid.height)?;
    let edges = [Edge::new(f[1], f[2]), Edge::new(f[2], f[0]), Edge::new(f[0], f[1])];
    let area = edges[0].at(0, 0) + edges[1].at(0, 0) + edges[2].at(0, 0);
    if area <= 0 {
        return None;
    }
    let z = [p[0].z, p[1].z, p[2].z];
    let inv_area = 1.0 / area as f64;
    let plane = |v: [i64; 3]| (z[0] * v[0] as f64 + z[1] * v[1] as f64 + z[2] * v[2] as f64) * inv_area;
    let depth = DepthPlane {
        z00: plane([edges[0].c, edges[1].c, edges[2].c]),
        dzdx: plane([edges[0].a, edges[1].a, edges[2].a]),
        dzdy: plane([edges[0].b, edges[1].b, edges[2].b]),
    };
    Some(Tri {
        edges,
        depth,
        bbox,
        inv_w: [p[0].inv_w, p[1].inv_w, p[2].inv_w],
        verts,
        flat: [0.0; 3],
        draw: src.info.index,
        mode: src.info.mode,
        back_facing,
        clipped,
        masked: src.info.tex.mask,
    })
}

/// The pixels whose centres may be covered: inclusive bounds clipped to the image, or `None`.
#[inline(always)]
fn pixel_bounds(f: &[[i64; 2]; 3], width: u32, height: u32) -> Option<[i32; 4]> {
    let lo = |i: usize| f[0][i].min(f[1][i]).min(f[2][i]);
    let hi = |i: usize| f[0][i].max(f[1][i]).max(f[2][i]);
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

/// A fixed-point position in 64 bits, for the exact edge products.
#[inline(always)]
fn wide(f: [i32; 2]) -> [i64; 2] {
    [f[0] as i64, f[1] as i64]
}

/// `[f(a[0]), f(a[1]), f(a[2])]`, inlined (the array's `map` may stay a call).
#[inline(always)]
fn map3<T: Copy, U>(a: [T; 3], mut f: impl FnMut(T) -> U) -> [U; 3] {
    [f(a[0]), f(a[1]), f(a[2])]
}
