//! The two precisions the pipeline runs in: the fast `f32`/SIMD path and the `f64` reference.

use glam::{DVec3, Vec3};
use lighting_math::{Lighting, SimdLevel, Surface};

/// How shading is computed. Rasterization (snapping, coverage, depth) is the same in both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Precision {
    /// `f32` interpolation, `Lighting::shade` per vertex/triangle, `shade_batch` per pixel.
    Fast(SimdLevel),
    /// `f64` interpolation and `Lighting::shade_f64` everywhere.
    Reference,
}

/// Lights one point with the precision's scalar entry point; returns the sum of the frame's terms.
pub(crate) fn shade_point(
    precision: Precision,
    lighting: &Lighting,
    position: DVec3,
    normal: DVec3,
    back_facing: bool,
    surface: &Surface,
) -> DVec3 {
    let terms = lighting.options().terms;
    match precision {
        Precision::Fast(_) => {
            let t = lighting.shade(position.as_vec3(), normal.as_vec3(), back_facing, surface);
            t.sum_of(terms).as_dvec3()
        }
        Precision::Reference => lighting.shade_f64(position, normal, back_facing, surface).sum_of(terms),
    }
}

/// `Vec3` to `DVec3`, exactly.
pub(crate) fn d(v: Vec3) -> DVec3 {
    v.as_dvec3()
}
