//! The batch entry point: many points per call, structure of arrays, 8 or 16 per instruction.
//!
//! The SIMD level is chosen at run time ([`SimdLevel::detect`]): AVX-512 (16 lanes), AVX2+FMA
//! (8 lanes), or the scalar `f32` path, so one binary runs on every x86-64 (and elsewhere).
// `unsafe` is needed for one thing only: calling a `#[target_feature]` function, which is sound
// because the feature was detected at run time (`is_x86_feature_detected!`) before the call.
// These kernels are also the only places that create the lane types `F32x8` and `F32x16`, whose
// intrinsics rely on exactly that detection (see `lanes::simd`, "Soundness").
#![allow(unsafe_code)]

use crate::Surface;
use crate::equation::{EyeT, Prepared, SurfaceT, TermsT, shade_point};
use crate::lanes::Lanes;
#[cfg(target_arch = "x86_64")]
use crate::lanes::{F32x8, F32x16};
use crate::options::{LightingOptions, TermSet};
use crate::real::{FromScalar, V3};

/// The instruction set a batch runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimdLevel {
    /// One point at a time, plain `f32`.
    Scalar,
    /// 8 points per instruction (AVX2 and FMA).
    Avx2,
    /// 16 points per instruction (AVX-512F).
    Avx512,
}

impl SimdLevel {
    /// The best level this CPU supports. `KAPPA_SIMD=scalar|avx2|avx512` lowers it (never
    /// above what the CPU has).
    pub fn detect() -> SimdLevel {
        let best = Self::best_available();
        match std::env::var("KAPPA_SIMD").ok().as_deref().and_then(SimdLevel::parse) {
            Some(wanted) if wanted.rank() <= best.rank() => wanted,
            _ => best,
        }
    }

    /// The best level this CPU supports, ignoring the environment.
    pub fn best_available() -> SimdLevel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return SimdLevel::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return SimdLevel::Avx2;
            }
        }
        SimdLevel::Scalar
    }

    /// Parses `scalar`, `avx2` or `avx512`.
    pub fn parse(s: &str) -> Option<SimdLevel> {
        match s {
            "scalar" => Some(SimdLevel::Scalar),
            "avx2" => Some(SimdLevel::Avx2),
            "avx512" => Some(SimdLevel::Avx512),
            _ => None,
        }
    }

    /// The level's name, as printed in logs and benchmark output.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Scalar => "scalar",
            SimdLevel::Avx2 => "avx2",
            SimdLevel::Avx512 => "avx512",
        }
    }

    /// Points shaded per instruction.
    pub fn lanes(self) -> usize {
        match self {
            SimdLevel::Scalar => 1,
            SimdLevel::Avx2 => 8,
            SimdLevel::Avx512 => 16,
        }
    }

    fn rank(self) -> u8 {
        match self {
            SimdLevel::Scalar => 0,
            SimdLevel::Avx2 => 1,
            SimdLevel::Avx512 => 2,
        }
    }
}

/// Points to shade, as a structure of arrays. Every slice has the same length (`len()`).
#[derive(Clone, Copy, Debug)]
pub struct BatchInput<'a> {
    /// World-space positions: x, y and z arrays.
    pub position: [&'a [f32]; 3],
    /// Normals (any length; normalised in the equation): x, y and z arrays.
    pub normal: [&'a [f32]; 3],
    /// Per point: the point lies on a back face. Empty means all front faces.
    pub back_facing: &'a [bool],
    /// Per point diffuse modulation (vertex colours times a base colour texture), or `None`.
    pub tint: Option<[&'a [f32]; 3]>,
    /// Per point ambient modulation (a base colour texture that m_a follows), or `None`.
    pub ambient_tint: Option<[&'a [f32]; 3]>,
    /// Per point emissive modulation (an emissive texture), or `None`.
    pub emissive_tint: Option<[&'a [f32]; 3]>,
}

impl BatchInput<'_> {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.position[0].len()
    }
    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A mismatch between the lengths of a batch's arrays.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BatchLengthError {
    /// The length of `position[0]`.
    pub expected: usize,
    /// The array whose length differs.
    pub array: &'static str,
    /// Its length.
    pub found: usize,
}

impl core::fmt::Display for BatchLengthError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "batch array {} has {} elements, expected {}", self.array, self.found, self.expected)
    }
}

impl std::error::Error for BatchLengthError {}

fn check_lengths(input: &BatchInput, out: &[&mut [f32]; 3]) -> Result<(), BatchLengthError> {
    let n = input.len();
    // Optional arrays absent from the input are given the expected length (no allocation).
    let back = if input.back_facing.is_empty() { n } else { input.back_facing.len() };
    let lens = |t: Option<[&[f32]; 3]>| t.map_or([n; 3], |t| [t[0].len(), t[1].len(), t[2].len()]);
    let (tint, amb, emi) = (lens(input.tint), lens(input.ambient_tint), lens(input.emissive_tint));
    let arrays = [
        ("position.y", input.position[1].len()),
        ("position.z", input.position[2].len()),
        ("normal.x", input.normal[0].len()),
        ("normal.y", input.normal[1].len()),
        ("normal.z", input.normal[2].len()),
        ("out.r", out[0].len()),
        ("out.g", out[1].len()),
        ("out.b", out[2].len()),
        ("back_facing", back),
        ("tint.r", tint[0]),
        ("tint.g", tint[1]),
        ("tint.b", tint[2]),
        ("ambient_tint.r", amb[0]),
        ("ambient_tint.g", amb[1]),
        ("ambient_tint.b", amb[2]),
        ("emissive_tint.r", emi[0]),
        ("emissive_tint.g", emi[1]),
        ("emissive_tint.b", emi[2]),
    ];
    match arrays.into_iter().find(|(_, len)| *len != n) {
        Some((array, found)) => Err(BatchLengthError { expected: n, array, found }),
        None => Ok(()),
    }
}

/// Shades every point of `input` and writes the sum of `options.terms` to `out` (linear RGB).
#[allow(clippy::too_many_arguments)]
pub(crate) fn shade_batch(
    lights: &[Prepared<f32>],
    keep: Option<&[u32]>,
    options: &LightingOptions,
    eye: &EyeT<f32>,
    level: SimdLevel,
    input: &BatchInput,
    surface: &Surface,
    out: [&mut [f32]; 3],
) -> Result<(), BatchLengthError> {
    let mut out = out;
    check_lengths(input, &out)?;
    let level = if level.rank() > SimdLevel::best_available().rank() { SimdLevel::best_available() } else { level };
    match level {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `best_available` detected AVX-512F on this CPU.
        SimdLevel::Avx512 => unsafe { kernel_avx512(lights, keep, options, eye, input, surface, &mut out) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `best_available` detected AVX2 and FMA on this CPU.
        SimdLevel::Avx2 => unsafe { kernel_avx2(lights, keep, options, eye, input, surface, &mut out) },
        _ => kernel::<f32>(lights, keep, options, eye, input, surface, &mut out),
    }
    Ok(())
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn kernel_avx512(
    lights: &[Prepared<f32>],
    keep: Option<&[u32]>,
    options: &LightingOptions,
    eye: &EyeT<f32>,
    input: &BatchInput,
    surface: &Surface,
    out: &mut [&mut [f32]; 3],
) {
    kernel::<F32x16>(lights, keep, options, eye, input, surface, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn kernel_avx2(
    lights: &[Prepared<f32>],
    keep: Option<&[u32]>,
    options: &LightingOptions,
    eye: &EyeT<f32>,
    input: &BatchInput,
    surface: &Surface,
    out: &mut [&mut [f32]; 3],
) {
    kernel::<F32x8>(lights, keep, options, eye, input, surface, out)
}

#[inline(always)]
fn kernel<L: Lanes + FromScalar<f32>>(
    lights: &[Prepared<f32>],
    keep: Option<&[u32]>,
    options: &LightingOptions,
    eye: &EyeT<f32>,
    input: &BatchInput,
    surface: &Surface,
    out: &mut [&mut [f32]; 3],
) {
    let eye_t = eye.lift::<L>();
    let base = SurfaceT::<L>::splat(surface);
    let n = input.len();
    let mut start = 0;
    while start < n {
        let end = (start + L::N).min(n);
        let p = load3::<L>(input.position, start..end, [0.0, 0.0, 0.0]);
        let nrm = load3::<L>(input.normal, start..end, [0.0, 0.0, 1.0]);
        let back =
            if input.back_facing.is_empty() { L::mask_from(&[]) } else { L::mask_from(&input.back_facing[start..end]) };
        let mut surf = base;
        if let Some(t) = input.tint {
            surf.diffuse = surf.diffuse.mul(load3::<L>(t, start..end, [1.0; 3]));
        }
        if let Some(t) = input.ambient_tint {
            surf.ambient = surf.ambient.mul(load3::<L>(t, start..end, [1.0; 3]));
        }
        if let Some(t) = input.emissive_tint {
            surf.emissive = surf.emissive.mul(load3::<L>(t, start..end, [1.0; 3]));
        }
        let terms = match keep {
            None => shade_point(lights, options, &eye_t, p, nrm, back, &surf),
            Some(keep) => {
                let kept = keep.iter().filter_map(|&i| lights.get(i as usize));
                shade_point(kept, options, &eye_t, p, nrm, back, &surf)
            }
        };
        let c = sum_terms(&terms, options.terms);
        let m = L::splat(f32::MAX as f64);
        let c = V3::new(c.x.min(m), c.y.min(m), c.z.min(m));
        c.x.store(&mut out[0][start..end]);
        c.y.store(&mut out[1][start..end]);
        c.z.store(&mut out[2][start..end]);
        start = end;
    }
}

/// The lanes `range` of three arrays; lanes past their end get `fill`.
// A function, not a closure: a closure may stay out of line, compiled without the kernel's
// target features, and would then call the lane intrinsics out of line too.
#[inline(always)]
fn load3<L: Lanes>(s: [&[f32]; 3], range: core::ops::Range<usize>, fill: [f32; 3]) -> V3<L> {
    let (a, b) = (range.start, range.end);
    V3::new(L::load(&s[0][a..b], fill[0]), L::load(&s[1][a..b], fill[1]), L::load(&s[2][a..b], fill[2]))
}

#[inline(always)]
pub(crate) fn sum_terms<L: crate::real::Real>(t: &TermsT<L>, set: TermSet) -> V3<L> {
    let mut c = V3::zero();
    if set.ambient {
        c = c.add(t.ambient);
    }
    if set.diffuse {
        c = c.add(t.diffuse);
    }
    if set.specular {
        c = c.add(t.specular);
    }
    if set.emissive {
        c = c.add(t.emissive);
    }
    c
}
