//! One frame, stage by stage: vertices, setup, binning, then tiles in parallel (depth resolve,
//! attributes, lighting, output). Every buffer is kept from frame to frame: once they have grown
//! to a scene's size, drawing it again allocates nothing.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::attrs::{NONE, ShadeCtx};
use crate::clip::ClipVolume;
use crate::draw_info::{DrawInfo, TexFlags};
use crate::error::RasterError;
use crate::lights::Culler;
use crate::precision::Precision;
use crate::raster::resolve;
use crate::rows::TileImage;
use crate::scratch::TileScratch;
use crate::setup::{CHUNK_TRIS, Chunk, SetupCtx, setup_chunk};
use crate::shade::{self, TileCounts};
use crate::simd::{multiversion, prefetch};
use crate::stats::{RenderStats, StageTimes};
use crate::texturing::mask::resolve_masked;
use crate::tile::{BLOCK, Grid, Part, TileRect, kind, plan, slot};
use crate::tri::{LOCAL_BITS, split_id};
use crate::vertex::{self, Vertices, Viewport};
use lighting_math::{Light, Lighting, SimdLevel};
use material::{Camera, Encoder, EyeSpace, Frame, Output, Rendered, ShadingMode};
use rayon::prelude::*;
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Pixels of guard band beyond each side of the image: triangles reaching further are clipped.
pub(crate) const GUARD_BAND: f64 = 8192.0;

/// The most setup chunks a frame can have (triangle ids keep [`LOCAL_BITS`] bits per chunk).
const MAX_CHUNKS: usize = (1 << (32 - LOCAL_BITS)) - 1;

/// Buffers kept from frame to frame.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    /// Per frame draw.
    infos: Vec<DrawInfo>,
    /// The transformed vertices.
    verts: Vertices,
    /// Setup chunks (the first `n_chunks` are this frame's).
    chunks: Vec<Chunk>,
    n_chunks: usize,
    /// The frame's lights in eye space.
    eye_lights: Vec<Light>,
    /// The frame's lighting (in eye space).
    lighting: Lighting,
    /// Per draw: the lights that may reach it (flat and Gouraud draws), and whether to use them.
    draw_lighting: Vec<(Lighting, bool)>,
    culler: Culler,
    /// One tile scratch per thread.
    scratch: Vec<Mutex<TileScratch>>,
    /// Triangles binned per tile, and the jobs of the tile loop planned from them.
    loads: Vec<u32>,
    parts: Vec<Part>,
}

/// Checks the output size (kappa's limits, shared by every backend).
pub(crate) fn check_output(o: &Output) -> Result<(), RasterError> {
    Ok(o.validate()?)
}

/// Checks that the camera builds a finite projection ([`Camera::validate`]).
pub(crate) fn check_camera(c: &Camera) -> Result<(), RasterError> {
    c.validate().map_err(|e| RasterError::Camera { field: e.field, reason: e.reason })
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Runs the geometry stages: vertices (and Gouraud lighting), then triangle setup (and flat
/// lighting) for every valid draw.
fn geometry(frame: &Frame, precision: Precision, buf: &mut Buffers, stats: &mut RenderStats) {
    let t0 = Instant::now();
    let (w, h) = (frame.output.width, frame.output.height);
    // Everything from here on is in eye space (see material::EyeSpace): far from the world
    // origin the picture stays the one at the origin.
    let space = EyeSpace::of(&frame.camera);
    let camera = space.camera(&frame.camera);
    buf.eye_lights.clear();
    buf.eye_lights.extend(frame.lights.iter().map(|l| space.light(l)));
    buf.lighting.set(&buf.eye_lights, frame.lighting, camera.lighting_eye());
    let view_proj = camera.view_projection(frame.output.aspect());
    // Draw infos, validity and vertex bases.
    buf.infos.clear();
    let mut total = 0usize;
    for (i, draw) in frame.draws.iter().enumerate() {
        let valid = valid_mesh(&draw.mesh) && total + draw.mesh.positions.len() <= u32::MAX as usize;
        buf.infos.push(DrawInfo {
            index: i as u32,
            surface: *draw.material.surface(),
            mode: draw.shading,
            mirrored: draw.mirrored(),
            has_tint: draw.mesh.colors.is_some(),
            valid,
            base: total as u32,
            tex: TexFlags::of(draw),
        });
        if valid {
            total += draw.mesh.positions.len();
        }
    }
    let level = precision.simd_level();
    vertex::transform_all(level, &frame.draws, &buf.infos, (view_proj, space), total, &mut buf.verts);
    let volume = ClipVolume { guard_x: 1.0 + 2.0 * GUARD_BAND / w as f64, guard_y: 1.0 + 2.0 * GUARD_BAND / h as f64 };
    let viewport = Viewport { width: w as f64, height: h as f64, volume };
    vertex::project_all(level, &frame.draws, &buf.infos, &viewport, &mut buf.verts);
    light_vertices(frame, precision, buf, total);
    stats.stages.vertices = ms_since(t0);

    // Setup, in chunks of a draw's triangles.
    let t1 = Instant::now();
    buf.n_chunks = 0;
    let mut triangles_in = 0;
    for info in buf.infos.iter_mut() {
        let n = frame.draws[info.index as usize].mesh.triangle_count();
        let chunks = n.div_ceil(CHUNK_TRIS);
        if !info.valid || buf.n_chunks + chunks > MAX_CHUNKS {
            info.valid = false;
            continue;
        }
        triangles_in += n;
        if info.tex.cut {
            // Alpha-masked below its cutoff everywhere (no base texture): nothing to draw.
            continue;
        }
        for c in 0..chunks {
            if buf.chunks.len() <= buf.n_chunks {
                buf.chunks.push(Chunk::default());
            }
            let chunk = &mut buf.chunks[buf.n_chunks];
            chunk.draw = info.index;
            chunk.first = (c * CHUNK_TRIS) as u32;
            chunk.count = CHUNK_TRIS.min(n - c * CHUNK_TRIS) as u32;
            buf.n_chunks += 1;
        }
    }
    stats.draws_skipped = buf.infos.iter().filter(|i| !i.valid).count();
    stats.triangles_in = triangles_in;
    let ctx = SetupCtx {
        viewport,
        cull_back_faces: frame.cull_back_faces,
        precision,
        verts: &buf.verts,
        grid: Grid::new(w, h),
        binning_ns: AtomicU64::new(0),
    };
    let (infos, draw_lighting, frame_lighting) = (&buf.infos, &buf.draw_lighting, &buf.lighting);
    buf.chunks[..buf.n_chunks].par_iter_mut().enumerate().for_each(|(i, chunk)| {
        let d = chunk.draw as usize;
        let lighting = match draw_lighting.get(d) {
            Some((l, true)) => l,
            _ => frame_lighting,
        };
        setup_chunk(level, &ctx, &frame.draws[d], &infos[d], lighting, i, chunk);
    });
    stats.triangles_rasterized = buf.chunks[..buf.n_chunks].iter().map(|c| c.tris.len()).sum();
    stats.stages.setup = ms_since(t1);
    stats.stages.binning = ctx.binning_ns.load(Ordering::Relaxed) as f64 * 1e-6;
}

/// True when the mesh satisfies [`material::Mesh::validate`] (indices checked in parallel).
fn valid_mesh(mesh: &material::Mesh) -> bool {
    let n = mesh.positions.len();
    mesh.normals.len() == n
        && mesh.colors.as_ref().is_none_or(|c| c.len() == n)
        && mesh.uv0.as_ref().is_none_or(|c| c.len() == n)
        && mesh.uv1.as_ref().is_none_or(|c| c.len() == n)
        && mesh.tangents.as_ref().is_none_or(|c| c.len() == n)
        && mesh.indices.len().is_multiple_of(3)
        && mesh.indices.par_chunks(1 << 16).all(|c| c.iter().all(|i| (*i as usize) < n))
}

/// Culls the lights per flat or Gouraud draw, and lights the Gouraud draws' vertices.
fn light_vertices(frame: &Frame, precision: Precision, buf: &mut Buffers, total: usize) {
    let Buffers { infos, verts, lighting, draw_lighting, culler, .. } = buf;
    draw_lighting.resize_with(frame.draws.len().max(draw_lighting.len()), || (Lighting::default(), false));
    let gouraud = infos.iter().any(|i| i.valid && i.mode == ShadingMode::Gouraud);
    let textured = infos.iter().any(|i| i.valid && i.mode == ShadingMode::Gouraud && i.tex.shade);
    let two_sided = frame.lighting.two_sided;
    let fast = matches!(precision, Precision::Fast(_));
    let sized = |on: bool| if on { total } else { 0 };
    if gouraud {
        if fast {
            vertex::resize(&mut verts.front, total, glam::Vec3::ZERO);
            vertex::resize(&mut verts.back, sized(two_sided), glam::Vec3::ZERO);
        } else {
            vertex::resize(&mut verts.front64, total, glam::DVec3::ZERO);
            vertex::resize(&mut verts.back64, sized(two_sided), glam::DVec3::ZERO);
        }
    }
    // The unscaled parts of textured Gouraud draws (empty when there is none).
    vertex::resize(&mut verts.front_rest, sized(fast && textured), glam::Vec3::ZERO);
    vertex::resize(&mut verts.back_rest, sized(fast && textured && two_sided), glam::Vec3::ZERO);
    vertex::resize(&mut verts.front_rest64, sized(!fast && textured), glam::DVec3::ZERO);
    vertex::resize(&mut verts.back_rest64, sized(!fast && textured && two_sided), glam::DVec3::ZERO);
    for info in infos.iter().filter(|i| i.valid) {
        let d = info.index as usize;
        let draw = &frame.draws[d];
        let slot = &mut draw_lighting[d];
        slot.1 = false;
        if info.mode == ShadingMode::Phong {
            continue;
        }
        if fast {
            culler.reset(lighting.lights().len());
            slot.0.reserve_lights(lighting.lights().len());
            let range = info.base as usize..info.base as usize + draw.mesh.positions.len();
            slot.1 = vertex::cull_for_draw(&verts.world[range], lighting, &mut slot.0, culler);
        }
        if info.mode == ShadingMode::Gouraud {
            let l = if slot.1 { &slot.0 } else { &*lighting };
            vertex::light_draw(precision, draw, info, l, verts);
        }
    }
}

/// Renders `frame` into `out`, reusing its allocations (every pixel is overwritten).
pub(crate) fn render_frame(
    frame: &Frame,
    precision: Precision,
    cull_lights: bool,
    buf: &mut Buffers,
    out: &mut Rendered,
) -> Result<RenderStats, RasterError> {
    check_output(&frame.output)?;
    check_camera(&frame.camera)?;
    let mut stats = RenderStats::default();
    geometry(frame, precision, buf, &mut stats);
    let (w, h) = (frame.output.width, frame.output.height);
    let grid = Grid::new(w, h);

    let t = Instant::now();
    let n = w as usize * h as usize;
    out.width = w;
    out.height = h;
    let extras = match precision {
        Precision::Reference => material::Extras::ALL,
        Precision::Fast(_) => frame.output.extras,
    };
    vertex::resize(&mut out.rgba8, 4 * n, 0);
    if extras.linear {
        vertex::resize(&mut out.linear, n, [0.0; 3]);
    } else {
        out.linear.clear();
    }
    if extras.depth {
        vertex::resize(&mut out.depth, n, 1.0);
    } else {
        out.depth.clear();
    }
    let threads = rayon::current_num_threads().max(1);
    if buf.scratch.len() < threads {
        buf.scratch.resize_with(threads, || Mutex::new(TileScratch::default()));
    }
    // Every thread's culled lights are forgotten (they were the last frame's), with room to cull
    // every light of this one (a thread may meet its first tile in any frame). Within the frame
    // they stay valid from tile to tile.
    for s in &mut buf.scratch {
        let TileScratch { culler, tile_culler, tile_lighting, .. } = s.get_mut().unwrap_or_else(|e| e.into_inner());
        culler.reset(frame.lights.len());
        tile_culler.reset(frame.lights.len());
        tile_lighting.reserve_lights(frame.lights.len());
    }
    let Rendered { linear, depth, rgba8, .. } = out;
    let outs = Outs {
        rgba8: TileImage::new(rgba8, w as usize, 4),
        linear: extras.linear.then(|| TileImage::new(linear, w as usize, 1)),
        depth: extras.depth.then(|| TileImage::new(depth, w as usize, 1)),
    };
    let ctx = ShadeCtx {
        chunks: &buf.chunks[..buf.n_chunks],
        infos: &buf.infos,
        draws: &frame.draws,
        verts: &buf.verts,
        lighting: &buf.lighting,
        precision,
        background: frame.output.background,
        cull_lights,
        textured: buf.infos.iter().any(|i| i.valid && i.tex.shade),
        masked: buf.infos.iter().any(|i| i.valid && i.tex.mask),
    };
    let job = TileJob {
        encoder: Encoder::new(frame.output.encoding),
        grid,
        timers: [AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0), AtomicU64::new(0)],
    };
    let chunks = &buf.chunks[..buf.n_chunks];
    buf.loads.clear();
    buf.loads.extend((0..grid.len()).map(|i| chunks.iter().map(|c| c.bins.tile(i).len() as u32).sum::<u32>()));
    plan(&grid, &buf.loads, threads, &mut buf.parts);
    let (parts, scratch) = (&buf.parts, &buf.scratch);
    let level = precision.simd_level();
    let counts = parts
        .par_iter()
        .map(|&part| {
            let idx = rayon::current_thread_index().unwrap_or(0) % scratch.len();
            let mut s = scratch[idx].lock().unwrap_or_else(|e| e.into_inner());
            render_tile(level, &ctx, &job, chunks, part, &outs, &mut s)
        })
        .reduce(TileCounts::default, TileCounts::add);
    let ns = |k: usize| job.timers[k].load(Ordering::Relaxed) as f64 * 1e-6;
    stats.stages = StageTimes {
        tiles: ms_since(t),
        depth: ns(0),
        interpolation: ns(1),
        shading: ns(2),
        encoding: ns(3),
        ..stats.stages
    };
    stats.pixels_visible = counts.visible;
    stats.pixels_lit = counts.lit;
    stats.lanes_shaded = counts.lanes;
    stats.pixel_lights = counts.pixel_lights;
    stats.tile_jobs = buf.parts.len();
    Ok(stats)
}

/// The frame's outputs, shared by the tile jobs.
struct Outs<'a> {
    rgba8: TileImage<'a, u8>,
    linear: Option<TileImage<'a, [f32; 3]>>,
    depth: Option<TileImage<'a, f32>>,
}

/// What every tile job shares.
struct TileJob {
    encoder: Encoder,
    grid: Grid,
    /// Nanoseconds spent in depth, interpolation, shading and output, over all threads.
    timers: [AtomicU64; 4],
}

impl TileJob {
    fn add(&self, k: usize, since: Instant) -> Instant {
        let now = Instant::now();
        self.timers[k].fetch_add((now - since).as_nanos() as u64, Ordering::Relaxed);
        now
    }
}

multiversion! {
    /// Renders one part of a tile (usually all of it): depth resolve of the tile's binned
    /// triangles over the part's pixels, then shading, then its pixels out.
    fn render_tile(
        ctx: &ShadeCtx<'_>,
        job: &TileJob,
        chunks: &[Chunk],
        part: Part,
        outs: &Outs<'_>,
        s: &mut TileScratch,
    ) -> TileCounts => render_tile_impl
}

#[allow(unsafe_code)]
#[inline(always)]
fn render_tile_impl(
    level: SimdLevel,
    ctx: &ShadeCtx,
    job: &TileJob,
    chunks: &[Chunk],
    part: Part,
    outs: &Outs,
    s: &mut TileScratch,
) -> TileCounts {
    let (i, rect) = (part.tile as usize, part.rect);
    let (local, whole) = part.local(&job.grid);
    let t = Instant::now();
    let mut counts = TileCounts::default();
    if chunks.iter().any(|c| !c.bins.tile(i).is_empty()) {
        s.z.fill(1.0);
        s.ids.fill(NONE);
        s.kind.fill(kind::EMPTY);
        match ctx.masked {
            true => resolve_masked_tile(level, ctx, chunks, (i, &rect), (local, whole), s),
            false => resolve_tile::<false>(ctx, chunks, (i, &rect), (local, whole), s),
        }
        let t = job.add(0, t);
        let t = match ctx.precision {
            Precision::Fast(_) => {
                counts.visible = match ctx.textured {
                    true => textured_attributes(level, ctx, &rect, s),
                    false => shade::attributes::<false>(ctx, &rect, s),
                };
                let t = job.add(1, t);
                shade::light_blocks(ctx, level, s, &mut counts);
                job.add(2, t)
            }
            Precision::Reference => {
                counts.visible = shade::reference(ctx, &rect, s);
                job.add(2, t)
            }
        };
        // SAFETY: `part` is one job of the frame's plan, whose parts never overlap (`plan`;
        // tested by `a_heavy_tile_is_split_and_every_pixel_has_one_job`).
        unsafe { write_out(ctx, &job.encoder, &rect, outs, s) };
        job.add(3, t);
    } else {
        // SAFETY: as above.
        unsafe { write_background(ctx, &job.encoder, &rect, outs) };
        job.add(3, t);
    }
    counts
}

multiversion! {
    /// [`shade::attributes`] of a frame with textured draws, out of line (and compiled for
    /// each SIMD level on its own): inlined into [`render_tile`], it would change the code of
    /// the untextured frames' tile loop.
    #[inline(never)]
    fn textured_attributes(ctx: &ShadeCtx<'_>, rect: &TileRect, s: &mut TileScratch) -> usize => textured_attributes_impl
}

#[inline(always)]
fn textured_attributes_impl(_level: SimdLevel, ctx: &ShadeCtx, rect: &TileRect, s: &mut TileScratch) -> usize {
    shade::attributes::<true>(ctx, rect, s)
}

multiversion! {
    /// [`resolve_tile`] of a frame with alpha-masked draws, out of line (as
    /// [`textured_attributes`]).
    #[inline(never)]
    fn resolve_masked_tile(
        ctx: &ShadeCtx<'_>,
        chunks: &[Chunk],
        tile: (usize, &TileRect),
        part: ([u8; 4], bool),
        s: &mut TileScratch,
    ) => resolve_masked_tile_impl
}

#[inline(always)]
fn resolve_masked_tile_impl(
    _level: SimdLevel,
    ctx: &ShadeCtx,
    chunks: &[Chunk],
    tile: (usize, &TileRect),
    part: ([u8; 4], bool),
    s: &mut TileScratch,
) {
    resolve_tile::<true>(ctx, chunks, tile, part, s)
}

/// How many triangles ahead the depth resolve asks for a triangle's record.
const PREFETCH_AHEAD: usize = 4;

/// The depth resolve of tile `i`'s binned triangles over `rect` (`local` in the tile's
/// coordinates, `whole` when it is the whole tile). `MASKED`: the frame has alpha-masked draws,
/// whose triangles take [`texturing::resolve_masked`].
#[inline(always)]
fn resolve_tile<const MASKED: bool>(
    ctx: &ShadeCtx,
    chunks: &[Chunk],
    (i, rect): (usize, &TileRect),
    (local, whole): ([u8; 4], bool),
    s: &mut TileScratch,
) {
    for c in chunks {
        let (ids, boxes) = c.bins.tile_boxes(i);
        for (k, (&id, b)) in ids.iter().zip(boxes).enumerate() {
            // The records of a dense mesh's triangles miss the caches: the one a few ahead is
            // asked for now, so that it is there when its turn comes.
            if let Some(&next) = ids.get(k + PREFETCH_AHEAD) {
                prefetch(&c.tris[split_id(next).1]);
            }
            // A part of a heavy tile: the triangles outside it are skipped by their bounds.
            let outside = b[0] > local[2] || b[2] < local[0] || b[1] > local[3] || b[3] < local[1];
            if whole || !outside {
                let tri = ctx.tri(id);
                if MASKED && tri.masked {
                    resolve_masked(ctx, tri, id, rect, &mut s.z, &mut s.ids);
                } else {
                    resolve(tri, id, rect, &mut s.z, &mut s.ids);
                }
            }
        }
    }
}

/// Fills a tile (or part) no triangle may cover with the background.
///
/// # Safety
/// No other job of the frame writes `rect` while this runs: `rect` is one part of the frame's
/// plan ([`plan`]), whose parts cover every pixel exactly once, and each part is one job.
#[allow(unsafe_code)]
#[inline(always)]
unsafe fn write_background(ctx: &ShadeCtx, encoder: &Encoder, rect: &TileRect, outs: &Outs) {
    let bg = ctx.background.to_array();
    let px = encoder.pixel(bg);
    let (w, x0) = (rect.w as usize, rect.x0 as usize);
    for y in rect.y0 as usize..rect.y0 as usize + rect.h as usize {
        // SAFETY (every segment): a row of `rect`, which only this job writes (the function's
        // contract), each dropped before the next is made.
        for o in unsafe { outs.rgba8.segment(y, x0, w) }.chunks_exact_mut(4) {
            o.copy_from_slice(&px);
        }
        if let Some(l) = &outs.linear {
            unsafe { l.segment(y, x0, w) }.fill(bg);
        }
        if let Some(d) = &outs.depth {
            unsafe { d.segment(y, x0, w) }.fill(1.0);
        }
    }
}

/// Writes the tile's pixels: RGBA8 always, linear colour and depth when asked for. Each block
/// row (16 pixels, consecutive in the tile's buffers) is encoded as one lane group.
///
/// # Safety
/// As [`write_background`]: no other job writes `rect` while this runs.
#[allow(unsafe_code)]
#[inline(always)]
unsafe fn write_out(ctx: &ShadeCtx, encoder: &Encoder, rect: &TileRect, outs: &Outs, s: &TileScratch) {
    let bg = ctx.background.to_array();
    let (w, x0) = (rect.w as usize, rect.x0 as usize);
    for ly in 0..rect.h as usize {
        let y = rect.y0 as usize + ly;
        // SAFETY (the three segments): rows of `rect`, which only this job writes (the
        // function's contract); they lie in three different images.
        let rgba = unsafe { outs.rgba8.segment(y, x0, w) };
        let mut lin = outs.linear.as_ref().map(|l| unsafe { l.segment(y, x0, w) });
        let mut dep = outs.depth.as_ref().map(|d| unsafe { d.segment(y, x0, w) });
        for lx in (0..w).step_by(BLOCK) {
            let n = BLOCK.min(w - lx);
            let i = slot(lx, ly);
            let mut c = [[0.0f32; BLOCK]; 3];
            let mut empty = [0u32; BLOCK];
            for (e, k) in empty.iter_mut().zip(&s.kind[i..i + BLOCK]) {
                *e = ((*k == kind::EMPTY) as u32).wrapping_neg();
            }
            for (ch, out) in c.iter_mut().enumerate() {
                // Loaded whole, then blended bitwise: no branch per lane.
                let src: [f32; BLOCK] = s.color[ch][i..i + BLOCK].try_into().unwrap_or([0.0; BLOCK]);
                for j in 0..BLOCK {
                    out[j] = f32::from_bits((bg[ch].to_bits() & empty[j]) | (src[j].to_bits() & !empty[j]));
                }
            }
            let mut px = [0u8; 4 * BLOCK];
            encoder.lanes16(&c[0], &c[1], &c[2], &mut px);
            match <&mut [u8; 4 * BLOCK]>::try_from(&mut rgba[4 * lx..4 * (lx + n)]) {
                // A whole lane group: a fixed-size copy (inlined), not a call.
                Ok(dst) => *dst = px,
                Err(_) => rgba[4 * lx..4 * (lx + n)].copy_from_slice(&px[..4 * n]),
            }
            if let Some(lin) = lin.as_mut() {
                for (j, o) in lin[lx..lx + n].iter_mut().enumerate() {
                    *o = [c[0][j], c[1][j], c[2][j]];
                }
            }
            if let Some(dep) = dep.as_mut() {
                for (o, z) in dep[lx..lx + n].iter_mut().zip(&s.z[i..i + n]) {
                    *o = z.clamp(0.0, 1.0);
                }
            }
        }
    }
}

/// Counts, per pixel, the triangles covering its centre (no depth test), through the same
/// setup, binning and coverage test as [`render_frame`].
pub(crate) fn coverage(frame: &Frame) -> Result<Vec<u32>, RasterError> {
    check_output(&frame.output)?;
    check_camera(&frame.camera)?;
    let mut buf = Buffers::default();
    let mut stats = RenderStats::default();
    geometry(frame, Precision::Fast(SimdLevel::Scalar), &mut buf, &mut stats);
    let (w, h) = (frame.output.width, frame.output.height);
    let grid = Grid::new(w, h);
    let mut counts = vec![0u32; w as usize * h as usize];
    let chunks = &buf.chunks[..buf.n_chunks];
    // Each triangle alone through the render's own coverage test (`resolve`), into buffers
    // where any depth wins.
    let mut s = TileScratch::default();
    for i in 0..grid.len() {
        let rect = grid.rect(i);
        for &id in chunks.iter().flat_map(|c| c.bins.tile(i)) {
            s.z.fill(f32::INFINITY);
            s.ids.fill(NONE);
            let (c, l) = crate::tri::split_id(id);
            resolve(&chunks[c].tris[l], id, &rect, &mut s.z, &mut s.ids);
            for ly in 0..rect.h as usize {
                for lx in 0..rect.w as usize {
                    if s.ids[slot(lx, ly)] == id {
                        counts[(rect.y0 as usize + ly) * w as usize + rect.x0 as usize + lx] += 1;
                    }
                }
            }
        }
    }
    Ok(counts)
}
