//! One frame, stage by stage: vertices, setup, binning, then tiles in parallel (depth resolve,
//! shading, encoding).

use crate::bin::Bins;
use crate::clip::ClipVolume;
use crate::encode::Encoder;
use crate::precision::Precision;
use crate::raster::resolve;
use crate::setup::{DrawInfo, SetupCtx, setup_draw};
use crate::shade::{NONE, Scratch, ShadeCtx, shade_tile};
use crate::tile::{Grid, TILE, split_rows};
use crate::tri::Tri;
use crate::vertex::transform_draw;
use crate::{MAX_PIXELS, MAX_SIDE, RasterError, RenderStats};
use lighting_math::Lighting;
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

/// Checks that the camera builds a finite projection.
pub(crate) fn check_camera(c: &Camera) -> Result<(), RasterError> {
    let err = |field: &'static str, reason: String| Err(RasterError::Camera { field, reason });
    for (field, v) in [("eye", c.eye), ("target", c.target), ("up", c.up)] {
        if !v.is_finite() {
            return err(field, format!("{v} is not finite"));
        }
    }
    if !(c.near.is_finite() && c.near > 0.0) {
        return err("near", format!("{} must be finite and > 0", c.near));
    }
    if !(c.far.is_finite() && c.far > c.near) {
        return err("far", format!("{} must be finite and > near ({})", c.far, c.near));
    }
    if !(c.fov_y_deg.is_finite() && c.fov_y_deg > 0.0 && c.fov_y_deg < 180.0) {
        return err("fov_y_deg", format!("{} must be in (0, 180) degrees", c.fov_y_deg));
    }
    Ok(())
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
    buf.draws.clear();
    for draw in &frame.draws {
        if draw.mesh.validate().is_err() {
            stats.draws_skipped += 1;
            continue;
        }
        let info = DrawInfo {
            index: buf.draws.len() as u32,
            surface: *draw.material.surface(),
            mode: draw.shading,
            mirrored: draw.mirrored(),
            has_tint: draw.mesh.colors.is_some(),
        };
        stats.triangles_in += draw.mesh.triangle_count();
        let dv = transform_draw(draw, view_proj, &lighting, precision);
        setup_draw(&ctx, &info, &draw.mesh.indices, &dv, &mut buf.tris);
        buf.draws.push(info);
    }
    stats.triangles_rasterized = buf.tris.len();
    lighting
}

/// Renders `frame`.
pub(crate) fn render_frame(
    frame: &Frame,
    precision: Precision,
    buf: &mut Buffers,
) -> Result<(Rendered, RenderStats), RasterError> {
    check_output(&frame.output)?;
    check_camera(&frame.camera)?;
    let mut stats = RenderStats::default();
    let lighting = geometry(frame, precision, buf, &mut stats);
    let (w, h) = (frame.output.width, frame.output.height);
    let grid = Grid::new(w, h);
    buf.bins.fill(&buf.tris, &grid);
    let n = w as usize * h as usize;
    let mut linear = vec![[0.0f32; 3]; n];
    let mut depth = vec![1.0f32; n];
    let mut rgba8 = vec![0u8; 4 * n];
    let ctx = ShadeCtx {
        tris: &buf.tris,
        draws: &buf.draws,
        lighting: &lighting,
        precision,
        background: frame.output.background,
    };
    let encoder = Encoder::new(frame.output.encoding);
    let jobs: Vec<_> = split_rows(&mut linear, &grid, 1)
        .into_iter()
        .zip(split_rows(&mut depth, &grid, 1))
        .zip(split_rows(&mut rgba8, &grid, 4))
        .enumerate()
        .map(|(i, ((l, d), c))| (i, l, d, c))
        .collect();
    let bins = &buf.bins.bins;
    stats.pixels_visible = jobs
        .into_par_iter()
        .map_init(Scratch::default, |scratch, (i, mut lin, mut dep, mut rgba)| {
            let rect = grid.rect(i);
            let mut z = [1.0f32; TILE * TILE];
            let mut ids = [NONE; TILE * TILE];
            for &t in &bins[i] {
                resolve(&ctx.tris[t as usize], t, &rect, &mut z, &mut ids);
            }
            let visible = shade_tile(&ctx, &rect, &ids, &mut lin, scratch);
            for (ly, ((l, d), c)) in lin.iter().zip(dep.iter_mut()).zip(rgba.iter_mut()).enumerate() {
                d.copy_from_slice(&z[ly * TILE..ly * TILE + d.len()]);
                for (px, out) in l.iter().zip(c.chunks_exact_mut(4)) {
                    out.copy_from_slice(&encoder.pixel(*px));
                }
            }
            visible
        })
        .sum();
    Ok((Rendered { width: w, height: h, rgba8, linear, depth }, stats))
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
