//! One frame, stage by stage: vertices, setup, binning, then tiles in parallel (depth resolve,
//! shading, encoding).

use crate::bin::Bins;
use crate::clip::ClipVolume;
use crate::precision::Precision;
use crate::raster::resolve;
use crate::setup::{DrawInfo, SetupCtx, setup_draw};
use crate::shade::{NONE, Scratch, ShadeCtx, TileCounts, shade_tile};
use crate::tile::{Grid, TILE, TileRect, split_rows};
use crate::tri::Tri;
use crate::vertex::transform_draw;
use crate::{MAX_PIXELS, MAX_SIDE, RasterError, RenderStats};
use lighting_math::Lighting;
use material::Encoder;
use material::{Camera, Frame, Output, Rendered};
use rayon::prelude::*;

/// Pixels of guard band beyond each side of the image: triangles reaching further are clipped.
pub(crate) const GUARD_BAND: f64 = 8192.0;

/// Buffers kept from frame to frame.
#[derive(Debug, Default)]
pub(crate) struct Buffers {
    /// The frame's triangles.
    pub tris: Vec<Tri>,
    /// The tiles' triangle lists.
    pub bins: Bins,
    /// The valid draws.
    pub draws: Vec<DrawInfo>,
}

/// Checks the output size.
pub(crate) fn check_output(o: &Output) -> Result<(), RasterError> {
    let (width, height) = (o.width, o.height);
    if width == 0 || height == 0 {
        return Err(RasterError::EmptyImage { width, height });
    }
    if width > MAX_SIDE || height > MAX_SIDE || width as u64 * height as u64 > MAX_PIXELS {
        return Err(RasterError::TooLarge { width, height, max_side: MAX_SIDE, max_pixels: MAX_PIXELS });
    }
    Ok(())
}

/// Checks that the camera builds a finite projection ([`Camera::validate`]).
pub(crate) fn check_camera(c: &Camera) -> Result<(), RasterError> {
    c.validate().map_err(|e| RasterError::Camera { field: e.field, reason: e.reason })
}

/// Runs the geometry stages: vertices and triangle setup for every valid draw.
pub(crate) fn geometry(frame: &Frame, precision: Precision, buf: &mut Buffers, stats: &mut RenderStats) -> Lighting {
    let (w, h) = (frame.output.width, frame.output.height);
    let lighting = Lighting::new(&frame.lights, frame.lighting, frame.camera.lighting_eye());
    let view_proj = frame.camera.view_projection(frame.output.aspect());
    let volume = ClipVolume { guard_x: 1.0 + 2.0 * GUARD_BAND / w as f64, guard_y: 1.0 + 2.0 * GUARD_BAND / h as f64 };
    let ctx = SetupCtx {
        width: w,
        height: h,
        volume,
        cull_back_faces: frame.cull_back_faces,
        lighting: &lighting,
        precision,
    };
    buf.tris.clear();
    // One entry per frame draw (those of skipped draws are never referenced).
    buf.draws = frame
        .draws
        .iter()
        .enumerate()
        .map(|(i, draw)| DrawInfo {
            index: i as u32,
            surface: *draw.material.surface(),
            mode: draw.shading,
            mirrored: draw.mirrored(),
            has_tint: draw.mesh.colors.is_some(),
        })
        .collect();
    let valid: Vec<bool> = frame.draws.iter().map(|d| d.mesh.validate().is_ok()).collect();
    stats.draws_skipped = valid.iter().filter(|v| !**v).count();
    stats.triangles_in =
        frame.draws.iter().zip(&valid).filter(|(_, v)| **v).map(|(d, _)| d.mesh.triangle_count()).sum();
    // Draws in parallel (and vertices and triangles within each), kept in submission order.
    let per_draw: Vec<Vec<Tri>> = frame
        .draws
        .par_iter()
        .zip(&buf.draws)
        .zip(&valid)
        .map(|((draw, info), ok)| {
            let mut tris = Vec::new();
            if *ok {
                let dv = transform_draw(draw, view_proj, &lighting, precision);
                setup_draw(&ctx, info, &draw.mesh.indices, &dv, &mut tris);
            }
            tris
        })
        .collect();
    for t in per_draw {
        buf.tris.extend(t);
    }
    stats.triangles_rasterized = buf.tris.len();
    lighting
}

/// Renders `frame` into `out`, reusing its allocations (every pixel is overwritten).
pub(crate) fn render_frame(
    frame: &Frame,
    precision: Precision,
    buf: &mut Buffers,
    out: &mut Rendered,
) -> Result<RenderStats, RasterError> {
    check_output(&frame.output)?;
    check_camera(&frame.camera)?;
    let mut stats = RenderStats::default();
    let lighting = geometry(frame, precision, buf, &mut stats);
    let (w, h) = (frame.output.width, frame.output.height);
    let grid = Grid::new(w, h);
    buf.bins.fill(&buf.tris, &grid);
    let n = w as usize * h as usize;
    out.width = w;
    out.height = h;
    // Tiles overwrite every pixel: a buffer of the right size is reused as is, another one is
    // (re)allocated and initialised in parallel (the first touch of 40 MB of fresh pages at
    // 1080p would otherwise be a serial part of the frame).
    if out.linear.len() != n {
        (0..n).into_par_iter().map(|_| [0.0; 3]).collect_into_vec(&mut out.linear);
    }
    if out.depth.len() != n {
        (0..n).into_par_iter().map(|_| 1.0).collect_into_vec(&mut out.depth);
    }
    if out.rgba8.len() != 4 * n {
        (0..4 * n).into_par_iter().map(|_| 0).collect_into_vec(&mut out.rgba8);
    }
    let Rendered { linear, depth, rgba8, .. } = out;
    let ctx = ShadeCtx {
        tris: &buf.tris,
        draws: &buf.draws,
        lighting: &lighting,
        precision,
        background: frame.output.background,
    };
    let encoder = Encoder::new(frame.output.encoding);
    let jobs: Vec<_> = split_rows(linear, &grid, 1)
        .into_iter()
        .zip(split_rows(depth, &grid, 1))
        .zip(split_rows(rgba8, &grid, 4))
        .enumerate()
        .map(|(i, ((l, d), c))| (i, l, d, c))
        .collect();
    let bins = &buf.bins.bins;
    let counts = jobs
        .into_par_iter()
        .map_init(Scratch::default, |scratch, (i, mut lin, mut dep, mut rgba)| {
            let out = TileOut { linear: &mut lin, depth: &mut dep, rgba8: &mut rgba };
            render_tile(&ctx, &encoder, &bins[i], &grid.rect(i), out, scratch)
        })
        .reduce(TileCounts::default, |a, b| TileCounts {
            visible: a.visible + b.visible,
            pixel_lights: a.pixel_lights + b.pixel_lights,
        });
    stats.pixels_visible = counts.visible;
    stats.pixel_lights = counts.pixel_lights;
    Ok(stats)
}

/// A tile's rows in the output image.
struct TileOut<'a, 'b> {
    linear: &'a mut [&'b mut [[f32; 3]]],
    depth: &'a mut [&'b mut [f32]],
    rgba8: &'a mut [&'b mut [u8]],
}

/// One tile: depth resolve of its binned triangles into a visibility buffer, then shading of
/// the surviving pixels, then depth and encoded colour out. Tiles without triangles are filled.
fn render_tile(
    ctx: &ShadeCtx,
    encoder: &Encoder,
    bin: &[u32],
    rect: &TileRect,
    out: TileOut,
    scratch: &mut Scratch,
) -> TileCounts {
    if bin.is_empty() {
        let bg = ctx.background.to_array();
        let px = encoder.pixel(bg);
        for ((l, d), c) in out.linear.iter_mut().zip(out.depth.iter_mut()).zip(out.rgba8.iter_mut()) {
            l.fill(bg);
            d.fill(1.0);
            for o in c.chunks_exact_mut(4) {
                o.copy_from_slice(&px);
            }
        }
        return TileCounts::default();
    }
    let mut z = [1.0f32; TILE * TILE];
    let mut ids = [NONE; TILE * TILE];
    for &t in bin {
        resolve(&ctx.tris[t as usize], t, rect, &mut z, &mut ids);
    }
    let counts = shade_tile(ctx, rect, &ids, out.linear, scratch);
    for (ly, ((l, d), c)) in out.linear.iter().zip(out.depth.iter_mut()).zip(out.rgba8.iter_mut()).enumerate() {
        for (d, z) in d.iter_mut().zip(&z[ly * TILE..]) {
            *d = z.clamp(0.0, 1.0);
        }
        encoder.row(l, c);
    }
    counts
}

/// Counts, per pixel, the triangles covering its centre (no depth test), through the same
/// setup, binning and coverage as [`render_frame`].
pub(crate) fn coverage(frame: &Frame) -> Result<Vec<u32>, RasterError> {
    check_output(&frame.output)?;
    check_camera(&frame.camera)?;
    let mut buf = Buffers::default();
    let mut stats = RenderStats::default();
    geometry(frame, Precision::Fast(lighting_math::SimdLevel::Scalar), &mut buf, &mut stats);
    let (w, h) = (frame.output.width, frame.output.height);
    let grid = Grid::new(w, h);
    buf.bins.fill(&buf.tris, &grid);
    let mut counts = vec![0u32; w as usize * h as usize];
    for (i, bin) in buf.bins.bins.iter().enumerate() {
        let rect = grid.rect(i);
        for &t in bin {
            crate::raster::for_each_span(&buf.tris[t as usize], &rect, |py, lo, hi| {
                let row = py as usize * w as usize;
                for c in &mut counts[row + lo as usize..=row + hi as usize] {
                    *c += 1;
                }
            });
        }
    }
    Ok(counts)
}
