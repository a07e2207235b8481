//! The vertex stage: every unique vertex of a draw is transformed (and, for Gouraud, lit) once,
//! in parallel.

use crate::lights::Culler;
use crate::precision::{Precision, d, shade_point};
use glam::{DVec3, Mat3, Mat4, Vec3, Vec4};
use lighting_math::{Lighting, Surface};
use material::{Draw, ShadingMode};
use rayon::prelude::*;

/// Vertices per parallel job: small enough to spread, large enough to amortise.
const CHUNK: usize = 2048;

/// One transformed vertex.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Vertex {
    /// Clip-space position.
    pub clip: Vec4,
    /// World-space position.
    pub world: Vec3,
    /// World-space unit normal (zero when the model normal is degenerate).
    pub normal: Vec3,
    /// Diffuse tint (vertex colour, or 1).
    pub tint: Vec3,
}

/// The vertex stage's output for one draw.
#[derive(Debug, Default)]
pub(crate) struct DrawVertices {
    /// One per mesh vertex.
    pub verts: Vec<Vertex>,
    /// Gouraud draws: the colour of each vertex lit as a front face.
    pub front: Vec<DVec3>,
    /// Gouraud draws with two-sided lighting: the colour lit as a back face (else empty).
    pub back: Vec<DVec3>,
    /// The frame's lighting without the lights whose range misses the draw's bounding box
    /// (`None`: every light may reach it). Fast path only: the reference keeps every light.
    pub lighting: Option<Lighting>,
}

impl DrawVertices {
    /// The Gouraud colour of vertex `i` for a triangle of the given facing.
    pub fn color(&self, i: usize, back_facing: bool) -> DVec3 {
        let side = if back_facing && !self.back.is_empty() { &self.back } else { &self.front };
        side.get(i).copied().unwrap_or(DVec3::ZERO)
    }
}

/// Transforms every vertex of `draw` (whose mesh is valid) and lights it when Gouraud-shaded.
pub(crate) fn transform_draw(draw: &Draw, view_proj: Mat4, lighting: &Lighting, precision: Precision) -> DrawVertices {
    let mesh = &*draw.mesh;
    let model_to_clip = view_proj * draw.transform;
    let normal_matrix: Mat3 = draw.normal_matrix();
    let colors = mesh.colors.as_deref();
    let verts: Vec<Vertex> = (0..mesh.positions.len())
        .into_par_iter()
        .with_min_len(CHUNK)
        .map(|i| {
            let p = mesh.positions[i];
            Vertex {
                clip: model_to_clip * p.extend(1.0),
                world: draw.transform.transform_point3(p),
                normal: (normal_matrix * mesh.normals[i]).normalize_or_zero(),
                tint: colors.and_then(|c| c.get(i).copied()).unwrap_or(Vec3::ONE),
            }
        })
        .collect();
    let mut out = DrawVertices { verts, ..DrawVertices::default() };
    if let Precision::Fast(_) = precision
        && draw.shading != ShadingMode::Phong
    {
        out.lighting = cull_for_draw(&out.verts, lighting);
    }
    let lighting = out.lighting.as_ref().unwrap_or(lighting);
    if draw.shading == ShadingMode::Gouraud {
        let surface = *draw.material.surface();
        out.front = light_vertices(&out.verts, lighting, precision, &surface, false);
        if lighting.options().two_sided {
            out.back = light_vertices(&out.verts, lighting, precision, &surface, true);
        }
    }
    out
}

/// The lighting of the lights that may reach the vertices' bounding box, if some may not.
/// A light out of range contributes exactly zero, so every colour stays bit-identical.
fn cull_for_draw(verts: &[Vertex], lighting: &Lighting) -> Option<Lighting> {
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for v in verts.iter().filter(|v| v.world.is_finite()) {
        lo = lo.min(v.world);
        hi = hi.max(v.world);
    }
    if lo.x > hi.x {
        return None;
    }
    let mut culler = Culler::new(lighting);
    let culled = culler.for_box(lo, hi);
    (culled.lights().len() < lighting.lights().len()).then(|| culled.clone())
}

fn light_vertices(
    verts: &[Vertex],
    lighting: &Lighting,
    precision: Precision,
    surface: &Surface,
    back_facing: bool,
) -> Vec<DVec3> {
    verts
        .par_iter()
        .with_min_len(CHUNK / 4)
        .map(|v| shade_point(precision, lighting, d(v.world), d(v.normal), back_facing, &surface.tinted(v.tint)))
        .collect()
}
