//! The vertex stage: every unique vertex of every draw is transformed once, 16 at a time, into
//! the frame's vertex buffers; then the vertices of Gouraud draws are lit through
//! [`Lighting::shade_batch`], in parallel chunks. Mesh data is read in place, never copied.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::clip::ClipVolume;
use crate::draw_info::DrawInfo;
use crate::lights::Culler;
use crate::precision::Precision;
use crate::simd::{LANES, multiversion};
use crate::split::{split_surfaces, split_terms};
use crate::tri::SUBPIXEL;
use glam::{DVec3, DVec4, Mat3, Mat4, Vec3};
use lighting_math::{BatchInput, Lighting, SimdLevel};
use material::{Draw, EyeSpace};
use rayon::prelude::*;

/// Vertices per parallel job.
const CHUNK: usize = 4096;
/// Vertices per lighting batch (the structure-of-arrays scratch lives on the stack).
const BATCH: usize = 256;

/// The frame's transformed vertices, all draws one after the other (draw `d`'s vertex `i` is
/// at `DrawInfo::base + i`). Reused from frame to frame.
#[derive(Debug, Default)]
pub(crate) struct Vertices {
    /// Clip-space positions.
    pub clip: Vec<[f32; 4]>,
    /// World-space positions.
    pub world: Vec<Vec3>,
    /// World-space unit normals (zero where the model normal is degenerate).
    pub normal: Vec<Vec3>,
    /// Gouraud draws: each vertex lit as a front face (other draws' entries are unused).
    pub front: Vec<Vec3>,
    /// Gouraud draws with two-sided lighting: lit as a back face.
    pub back: Vec<Vec3>,
    /// `front` of the `f64` reference.
    pub front64: Vec<DVec3>,
    /// `back` of the `f64` reference.
    pub back64: Vec<DVec3>,
    /// Textured Gouraud draws: the part of each vertex's front colour the base texture does
    /// not scale (`front` then holds the part it scales; see the `texturing` module).
    pub front_rest: Vec<Vec3>,
    /// `front_rest` of back faces.
    pub back_rest: Vec<Vec3>,
    /// `front_rest` of the reference.
    pub front_rest64: Vec<DVec3>,
    /// `back_rest` of the reference.
    pub back_rest64: Vec<DVec3>,
    /// Each vertex projected to the screen (and classified against the clip volume) once, for
    /// every triangle that uses it.
    pub proj: Vec<Projected>,
}

/// A vertex after the perspective divide and viewport transform.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Projected {
    /// Snapped fixed-point screen position ([`crate::tri::SUBPIXEL_BITS`] sub-pixel bits):
    /// within the guard band, so below 2²⁴ in magnitude.
    pub fixed: [i32; 2],
    /// Depth z/w.
    pub z: f64,
    /// 1/w, rounded to `f32` (the fast path's perspective weights).
    pub inv_w: f32,
    /// Outcode against the clip volume ([`ClipVolume::outcode`]); unprojected (and the fields
    /// above meaningless) unless 0.
    pub code: u8,
    /// The vertex's clip and world positions (and tint) are finite.
    pub finite: bool,
}

/// The viewport a vertex is projected into.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Viewport {
    /// Image width in pixels.
    pub width: f64,
    /// Image height in pixels.
    pub height: f64,
    /// The clip volume.
    pub volume: ClipVolume,
}

impl Viewport {
    /// `p` (clip space) after the perspective divide, in pixels (y down): unsnapped x, y, z/w and
    /// 1/w.
    #[inline(always)]
    pub fn screen(&self, p: DVec4) -> ([f64; 2], f64, f64) {
        let inv_w = 1.0 / p.w;
        let sx = (p.x * inv_w * 0.5 + 0.5) * self.width;
        let sy = (0.5 - p.y * inv_w * 0.5) * self.height;
        ([sx, sy], p.z * inv_w, inv_w)
    }

    /// [`Viewport::screen`] snapped to fixed point.
    #[inline(always)]
    pub fn project(&self, p: DVec4) -> Projected {
        let ([sx, sy], z, inv_w) = self.screen(p);
        let s = SUBPIXEL as f64;
        Projected {
            fixed: [(sx * s).round() as i32, (sy * s).round() as i32],
            z,
            inv_w: inv_w as f32,
            code: 0,
            finite: true,
        }
    }
}

/// Projects and classifies every vertex of the valid draws (after [`transform_all`]).
pub(crate) fn project_all(level: SimdLevel, draws: &[Draw], infos: &[DrawInfo], vp: &Viewport, out: &mut Vertices) {
    resize(&mut out.proj, out.clip.len(), Projected::default());
    for info in infos.iter().filter(|i| i.valid) {
        let mesh = &*draws[info.index as usize].mesh;
        let range = info.base as usize..info.base as usize + mesh.positions.len();
        let tint = mesh.colors.as_deref();
        out.proj[range.clone()]
            .par_chunks_mut(CHUNK)
            .zip(out.clip[range.clone()].par_chunks(CHUNK))
            .zip(out.world[range].par_chunks(CHUNK))
            .enumerate()
            .for_each(|(c, ((proj, clip), world))| {
                let t = tint.map(|t| &t[c * CHUNK..c * CHUNK + proj.len()]);
                project_chunk(level, vp, clip, world, t, proj);
            });
    }
}

multiversion! {
    /// Projects a chunk of vertices.
    fn project_chunk(vp: &Viewport, clip: &[[f32; 4]], world: &[Vec3], tint: Option<&[Vec3]>, out: &mut [Projected]) => project_lanes
}

#[inline(always)]
fn project_lanes(
    _level: SimdLevel,
    vp: &Viewport,
    clip: &[[f32; 4]],
    world: &[Vec3],
    tint: Option<&[Vec3]>,
    out: &mut [Projected],
) {
    for (i, o) in out.iter_mut().enumerate() {
        let c = clip[i];
        let finite = c.iter().all(|v| v.is_finite())
            && world[i].is_finite()
            && tint.is_none_or(|t| t.get(i).is_some_and(|t| t.is_finite()));
        let p = DVec4::new(c[0] as f64, c[1] as f64, c[2] as f64, c[3] as f64);
        let code = vp.volume.outcode(p);
        *o = if finite && code == 0 { vp.project(p) } else { Projected { code, finite, ..Projected::default() } };
    }
}

impl Vertices {
    /// The Gouraud colour of vertex `v` for a triangle of the given facing.
    #[inline(always)]
    pub fn color(&self, v: usize, back_facing: bool) -> Vec3 {
        let side = if back_facing && !self.back.is_empty() { &self.back } else { &self.front };
        side.get(v).copied().unwrap_or(Vec3::ZERO)
    }

    /// [`Vertices::color`] of the reference.
    pub fn color64(&self, v: usize, back_facing: bool) -> DVec3 {
        let side = if back_facing && !self.back64.is_empty() { &self.back64 } else { &self.front64 };
        side.get(v).copied().unwrap_or(DVec3::ZERO)
    }

    /// The unscaled part of a textured Gouraud vertex's colour ([`Vertices::front_rest`]).
    #[inline(always)]
    pub fn rest(&self, v: usize, back_facing: bool) -> Vec3 {
        let side = if back_facing && !self.back_rest.is_empty() { &self.back_rest } else { &self.front_rest };
        side.get(v).copied().unwrap_or(Vec3::ZERO)
    }

    /// [`Vertices::rest`] of the reference.
    pub fn rest64(&self, v: usize, back_facing: bool) -> DVec3 {
        let side = if back_facing && !self.back_rest64.is_empty() { &self.back_rest64 } else { &self.front_rest64 };
        side.get(v).copied().unwrap_or(DVec3::ZERO)
    }
}

/// Transforms every vertex of the valid draws (their `DrawInfo::base` already assigned, `total`
/// vertices in all).
pub(crate) fn transform_all(
    level: SimdLevel,
    draws: &[Draw],
    infos: &[DrawInfo],
    (view_proj, space): (Mat4, EyeSpace),
    total: usize,
    out: &mut Vertices,
) {
    resize(&mut out.clip, total, [0.0; 4]);
    resize(&mut out.world, total, Vec3::ZERO);
    resize(&mut out.normal, total, Vec3::ZERO);
    for info in infos.iter().filter(|i| i.valid) {
        let draw = &draws[info.index as usize];
        let mesh = &*draw.mesh;
        let range = info.base as usize..info.base as usize + mesh.positions.len();
        let world = space.transform(draw.transform);
        let m = Mats { clip: view_proj * world, world, normal: draw.normal_matrix() };
        out.clip[range.clone()]
            .par_chunks_mut(CHUNK)
            .zip(out.world[range.clone()].par_chunks_mut(CHUNK))
            .zip(out.normal[range].par_chunks_mut(CHUNK))
            .enumerate()
            .for_each(|(c, ((clip, world), normal))| {
                let start = c * CHUNK;
                let end = start + clip.len();
                let o = Out { clip, world, normal };
                transform_chunk(level, &mesh.positions[start..end], &mesh.normals[start..end], &m, o);
            });
    }
}

/// A draw's transforms.
pub(crate) struct Mats {
    clip: Mat4,
    world: Mat4,
    normal: Mat3,
}

/// One chunk's outputs.
pub(crate) struct Out<'a> {
    clip: &'a mut [[f32; 4]],
    world: &'a mut [Vec3],
    normal: &'a mut [Vec3],
}

multiversion! {
    /// Transforms a chunk of vertices, [`LANES`] at a time.
    fn transform_chunk(p: &[Vec3], n: &[Vec3], m: &Mats, out: Out<'_>) => transform_lanes
}

#[inline(always)]
fn transform_lanes(_level: SimdLevel, p: &[Vec3], n: &[Vec3], m: &Mats, out: Out<'_>) {
    let c = m.clip.to_cols_array();
    let w = m.world.to_cols_array();
    let nm = m.normal.to_cols_array();
    let mut start = 0;
    while start < p.len() {
        let len = LANES.min(p.len() - start);
        let (mut x, mut y, mut z) = ([0.0f32; LANES], [0.0f32; LANES], [0.0f32; LANES]);
        let (mut nx, mut ny, mut nz) = ([0.0f32; LANES], [0.0f32; LANES], [0.0f32; LANES]);
        for k in 0..len {
            let (pv, nv) = (p[start + k], n[start + k]);
            (x[k], y[k], z[k]) = (pv.x, pv.y, pv.z);
            (nx[k], ny[k], nz[k]) = (nv.x, nv.y, nv.z);
        }
        let mut clip = [[0.0f32; LANES]; 4];
        let mut world = [[0.0f32; LANES]; 3];
        let mut normal = [[0.0f32; LANES]; 3];
        for k in 0..LANES {
            for r in 0..4 {
                clip[r][k] = c[r] * x[k] + c[4 + r] * y[k] + c[8 + r] * z[k] + c[12 + r];
            }
            for r in 0..3 {
                world[r][k] = w[r] * x[k] + w[4 + r] * y[k] + w[8 + r] * z[k] + w[12 + r];
                normal[r][k] = nm[r] * nx[k] + nm[3 + r] * ny[k] + nm[6 + r] * nz[k];
            }
            // glam's `normalize_or_zero`: zero where 1/length is not finite and positive. The
            // zero is selected, not multiplied in: a NaN or ∞ component times 0 would stay NaN
            // and poison every pixel interpolated from this vertex (render-wgpu selects too).
            let len2 = normal[0][k] * normal[0][k] + normal[1][k] * normal[1][k] + normal[2][k] * normal[2][k];
            let rcp = 1.0 / len2.sqrt();
            let ok = rcp.is_finite() && rcp > 0.0;
            for r in normal.iter_mut() {
                r[k] = if ok { r[k] * rcp } else { 0.0 };
            }
        }
        for k in 0..len {
            out.clip[start + k] = [clip[0][k], clip[1][k], clip[2][k], clip[3][k]];
            out.world[start + k] = Vec3::new(world[0][k], world[1][k], world[2][k]);
            out.normal[start + k] = Vec3::new(normal[0][k], normal[1][k], normal[2][k]);
        }
        start += len;
    }
}

/// The bounding box of a draw's finite world positions, or `None` when there is none.
pub(crate) fn world_bounds(world: &[Vec3]) -> Option<(Vec3, Vec3)> {
    let (lo, hi) = world
        .par_chunks(CHUNK)
        .map(|c| {
            c.iter()
                .filter(|v| v.is_finite())
                .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)))
        })
        .reduce(|| (Vec3::INFINITY, Vec3::NEG_INFINITY), |a, b| (a.0.min(b.0), a.1.max(b.1)));
    (lo.x <= hi.x).then_some((lo, hi))
}

/// Fills `lighting` with the lights of `all` that may reach the box of `world`, and says whether
/// it differs from `all` (then `lighting` is to be used, else `all`). A light that cannot reach
/// contributes exactly zero, so every colour stays bit-identical.
pub(crate) fn cull_for_draw(world: &[Vec3], all: &Lighting, lighting: &mut Lighting, culler: &mut Culler) -> bool {
    let Some((lo, hi)) = world_bounds(world) else { return false };
    culler.cull_box(all, lo, hi, lighting)
}

/// Lights the vertices of a Gouraud draw (range `base..base + n` of the buffers). A textured
/// draw's vertices are lit twice, with the two parts of [`split_surfaces`]: into
/// `front`/`back` the part the base texture scales, into `front_rest`/`back_rest` the rest.
pub(crate) fn light_draw(precision: Precision, draw: &Draw, info: &DrawInfo, lighting: &Lighting, v: &mut Vertices) {
    let (base, n) = (info.base as usize, draw.mesh.positions.len());
    let range = base..base + n;
    let two_sided = lighting.options().two_sided;
    let tint = draw.mesh.colors.as_deref();
    let textured = info.tex.shade;
    let (surface, rest) = match textured {
        true => {
            let (scaled, rest) = split_surfaces(&info.surface, info.tex.ambient);
            (scaled, Some(rest))
        }
        false => (info.surface, None),
    };
    match precision {
        Precision::Fast(level) => {
            let Vertices { world, normal, front, back, front_rest, back_rest, .. } = v;
            let (world, normal) = (&world[range.clone()], &normal[range.clone()]);
            let job = Job { level, lighting, world, normal, tint };
            // The vertex colour scales the base colour, so m_a too where m_a follows it.
            let tint_ambient = textured && info.tex.ambient;
            job.run(&surface, tint_ambient, &mut front[range.clone()], two_sided.then(|| &mut back[range.clone()]));
            if let Some(rest) = rest {
                let (f, b) = (&mut front_rest[range.clone()], two_sided.then(|| &mut back_rest[range.clone()]));
                job.run(&rest, false, f, b);
            }
        }
        Precision::Reference => {
            let set = lighting.options().terms;
            for i in 0..n {
                let mut s = if let Some(t) = tint { info.surface.tinted(t[i]) } else { info.surface };
                if let Some(t) = tint
                    && textured
                    && info.tex.ambient
                {
                    s.ambient *= t[i];
                }
                let (p, nv) = (v.world[base + i].as_dvec3(), v.normal[base + i].as_dvec3());
                for back in [false, true] {
                    if back && !two_sided {
                        continue;
                    }
                    let terms = lighting.shade_f64(p, nv, back, &s);
                    let (c, r) = match textured {
                        true => split_terms(&terms, set, info.tex.ambient),
                        false => (terms.sum_of(set), DVec3::ZERO),
                    };
                    let (dst, dst_rest) =
                        if back { (&mut v.back64, &mut v.back_rest64) } else { (&mut v.front64, &mut v.front_rest64) };
                    dst[base + i] = c;
                    if textured {
                        dst_rest[base + i] = r;
                    }
                }
            }
        }
    }
}

/// One Gouraud draw's vertices, to be lit in parallel batches.
struct Job<'a> {
    level: SimdLevel,
    lighting: &'a Lighting,
    world: &'a [Vec3],
    normal: &'a [Vec3],
    tint: Option<&'a [Vec3]>,
}

impl Job<'_> {
    /// Lights every vertex with `surface` into `front` (and `back` when given); the vertex
    /// colours scale m_d, and m_a too when `tint_ambient`.
    fn run(&self, surface: &lighting_math::Surface, tint_ambient: bool, front: &mut [Vec3], back: Option<&mut [Vec3]>) {
        let job = |c: usize, front: &mut [Vec3], back: Option<&mut [Vec3]>| {
            let s = c * BATCH;
            let t = self.tint.map(|t| &t[s..s + front.len()]);
            let (w, nm) = (&self.world[s..s + front.len()], &self.normal[s..s + front.len()]);
            light_batch(self.level, self.lighting, (surface, tint_ambient), w, nm, t, front, back);
        };
        match back {
            Some(back) => front
                .par_chunks_mut(BATCH)
                .zip(back.par_chunks_mut(BATCH))
                .enumerate()
                .for_each(|(c, (f, b))| job(c, f, Some(b))),
            None => front.par_chunks_mut(BATCH).enumerate().for_each(|(c, f)| job(c, f, None)),
        }
    }
}

/// Lights up to [`BATCH`] vertices through the SIMD batch (front faces, and back faces when
/// `back` is given); the vertex colours `tint` scale m_d, and m_a too when `tint_ambient`.
#[allow(clippy::too_many_arguments)]
fn light_batch(
    level: SimdLevel,
    lighting: &Lighting,
    (surface, tint_ambient): (&lighting_math::Surface, bool),
    world: &[Vec3],
    normal: &[Vec3],
    tint: Option<&[Vec3]>,
    front: &mut [Vec3],
    back: Option<&mut [Vec3]>,
) {
    let n = world.len();
    let mut pos = [[0.0f32; BATCH]; 3];
    let mut nrm = [[0.0f32; BATCH]; 3];
    let mut tnt = [[0.0f32; BATCH]; 3];
    for i in 0..n {
        for c in 0..3 {
            pos[c][i] = world[i][c];
            nrm[c][i] = normal[i][c];
        }
    }
    if let Some(t) = tint {
        for i in 0..n {
            for c in 0..3 {
                tnt[c][i] = t[i][c];
            }
        }
    }
    const TRUE: [bool; BATCH] = [true; BATCH];
    let mut out = [[0.0f32; BATCH]; 3];
    for (side, dst) in [(false, Some(front)), (true, back)] {
        let Some(dst) = dst else { continue };
        let input = BatchInput {
            position: [&pos[0][..n], &pos[1][..n], &pos[2][..n]],
            normal: [&nrm[0][..n], &nrm[1][..n], &nrm[2][..n]],
            back_facing: if side { &TRUE[..n] } else { &[] },
            tint: tint.map(|_| [&tnt[0][..n], &tnt[1][..n], &tnt[2][..n]]),
            ambient_tint: tint.filter(|_| tint_ambient).map(|_| [&tnt[0][..n], &tnt[1][..n], &tnt[2][..n]]),
            emissive_tint: None,
        };
        let [o0, o1, o2] = &mut out;
        let res = lighting.shade_batch(level, &input, surface, [&mut o0[..n], &mut o1[..n], &mut o2[..n]]);
        // Every array above has length n, so the batch cannot reject it.
        debug_assert!(res.is_ok(), "{res:?}");
        for (i, d) in dst.iter_mut().enumerate() {
            *d = Vec3::new(out[0][i], out[1][i], out[2][i]);
        }
    }
}

/// Sets `v`'s length to `n` (growing it with `fill`), keeping its allocation.
pub(crate) fn resize<T: Copy>(v: &mut Vec<T>, n: usize, fill: T) {
    if v.len() > n {
        v.truncate(n);
    } else {
        v.resize(n, fill);
    }
}
