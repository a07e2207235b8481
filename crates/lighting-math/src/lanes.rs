//! SIMD lanes: 8 or 16 `f32` values processed by one instruction.
//!
//! On x86-64 the lane types wrap AVX registers and call `core::arch` intrinsics directly
//! (`F32x8`: `__m256`, for the AVX2+FMA kernel; `F32x16`: `__m512`, for the AVX-512F kernel),
//! so every operation of the equation is one full-width vector instruction (or a fixed few:
//! `max`/`min` keep [`Real::max`]'s NaN rule with a compare and a blend). Masks are vector masks
//! (`__m256` of all-ones lanes, `__mmask16`), and `select` is a blend, so the equation stays
//! branch-free. Both widths come from one source: a macro in `simd` writes every operation
//! once over a table of intrinsics per width.
//!
//! The lane types are crate-private: their operations are sound only on a CPU that has the
//! features they were written for, and the crate creates them only inside the batch kernels,
//! which are entered after run-time detection (see `simd`, section "Soundness").
//!
//! `exp` and `ln_1p` are polynomial approximations (Cephes `expf`/`logf`, relative error below
//! 2·10⁻⁷, evaluated with fused multiply-adds), written once here over the lanes' bit
//! operations (the lane types implement a private `Bits` trait); float→int steps use the
//! 1.5·2²³ magic-number rounding, so nothing leaves the vector registers.

use crate::real::Real;

#[cfg(target_arch = "x86_64")]
mod simd;

#[cfg(target_arch = "x86_64")]
pub(crate) use simd::{F32x8, F32x16};

/// Lane types that load from and store to slices (the SoA batch entry point's I/O).
pub(crate) trait Lanes: Real {
    /// Number of lanes.
    const N: usize;
    /// Loads up to `N` values; lanes past the slice's end get `fill`.
    fn load(s: &[f32], fill: f32) -> Self;
    /// Stores up to `N` values.
    fn store(self, s: &mut [f32]);
    /// A mask from booleans; lanes past the slice's end are false.
    fn mask_from(s: &[bool]) -> Self::Mask;
}

impl Lanes for f32 {
    const N: usize = 1;
    #[inline(always)]
    fn load(s: &[f32], fill: f32) -> Self {
        s.first().copied().unwrap_or(fill)
    }
    #[inline(always)]
    fn store(self, s: &mut [f32]) {
        if let Some(d) = s.first_mut() {
            *d = self;
        }
    }
    #[inline(always)]
    fn mask_from(s: &[bool]) -> bool {
        s.first().copied().unwrap_or(false)
    }
}

/// Integer operations on the lanes' bit patterns (`exp`, `ln`, `pow2_scale` are written once
/// over them). `I` holds one `i32` per lane.
// Only the x86-64 lane types implement it (elsewhere the batch runs the scalar path).
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
trait Bits: Real {
    /// One `i32` per lane.
    type I: Copy;
    /// The bits of each lane, as `i32`.
    fn bits(self) -> Self::I;
    /// Lanes from their bits.
    fn from_bits(i: Self::I) -> Self;
    /// `v` in every lane.
    fn isplat(v: i32) -> Self::I;
    /// Wrapping sum.
    fn iadd(a: Self::I, b: Self::I) -> Self::I;
    /// Wrapping difference.
    fn isub(a: Self::I, b: Self::I) -> Self::I;
    /// Bitwise and.
    fn iand(a: Self::I, b: Self::I) -> Self::I;
    /// Bitwise or.
    fn ior(a: Self::I, b: Self::I) -> Self::I;
    /// Signed maximum.
    fn imax(a: Self::I, b: Self::I) -> Self::I;
    /// Signed minimum.
    fn imin(a: Self::I, b: Self::I) -> Self::I;
    /// Logical shift right by 23 (the exponent field to the bottom).
    fn shr23(a: Self::I) -> Self::I;
    /// Shift left by 23 (to the exponent field).
    fn shl23(a: Self::I) -> Self::I;
    /// Conversion to `f32` (exact for the small integers used here).
    fn to_float(a: Self::I) -> Self;
    /// `self·a + b`, rounded once (fused multiply-add).
    fn mul_add(self, a: Self, b: Self) -> Self;
}

/// [`Real::pow2_scale`]: `2^(max(254 − e, 1) − 127)` from the biased exponent `e`.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
#[inline(always)]
fn pow2_scale<T: Bits>(x: T) -> T {
    let e = T::iand(T::shr23(x.bits()), T::isplat(0xff));
    T::from_bits(T::shl23(T::imax(T::isub(T::isplat(254), e), T::isplat(1))))
}

/// [`Real::pow2_unscale`]: `2^(255 − max(254 − e, 1) − 127) · 2⁻¹`, both factors exact.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
#[inline(always)]
fn pow2_unscale<T: Bits>(x: T) -> T {
    let e = T::iand(T::shr23(x.bits()), T::isplat(0xff));
    let scale_e = T::imax(T::isub(T::isplat(254), e), T::isplat(1));
    T::from_bits(T::shl23(T::isub(T::isplat(255), scale_e))) * T::splat(0.5)
}

/// [`Real::exp`] (Cephes `expf`): e^x = 2^k·e^r, k = round(x·log₂e), |r| ≤ ln2/2.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
#[inline(always)]
fn exp<T: Bits>(x: T) -> T {
    const LOG2E: f32 = core::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // 1.5·2²³: adding it to |v| < 2²² leaves round(v) in the low mantissa bits.
    const MAGIC: f32 = 12_582_912.0;
    let below = x.lt(T::splat(-87.336_55));
    let xc = x.min(T::splat(88.376_26)).max(T::splat(-87.336_55));
    let magic = T::from_f32(MAGIC);
    let t = xc * T::from_f32(LOG2E) + magic;
    let k = T::isub(t.bits(), magic.bits());
    let kf = T::to_float(k);
    let r = xc - kf * T::from_f32(LN2_HI) - kf * T::from_f32(LN2_LO);
    let r2 = r * r;
    let mut p = T::splat(1.987_569_1e-4);
    p = p.mul_add(r, T::splat(1.398_2e-3));
    p = p.mul_add(r, T::splat(8.333_452e-3));
    p = p.mul_add(r, T::splat(4.166_579_6e-2));
    p = p.mul_add(r, T::splat(1.666_666_5e-1));
    p = p.mul_add(r, T::splat(5.000_000_1e-1));
    let e = p * r2 + r + T::splat(1.0);
    // 2^k assembled from bits; k is in [-126, 127] here, so the product is a normal number or
    // (near the bottom of the range) flushed to zero by `below`.
    let biased = T::imin(T::imax(T::iadd(k, T::isplat(127)), T::isplat(1)), T::isplat(254));
    T::select(below, T::splat(0.0), e * T::from_bits(T::shl23(biased)))
}

/// ln(u) (Cephes `logf`) for u a positive normal number (1 + x for x in [-1, 0], or larger);
/// −∞ where u ≤ 0.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
#[inline(always)]
fn ln<T: Bits>(u: T) -> T {
    let bits = u.bits();
    let e = T::isub(T::iand(T::shr23(bits), T::isplat(0xff)), T::isplat(126));
    let m = T::from_bits(T::ior(T::iand(bits, T::isplat(0x007f_ffff)), T::isplat(0x3f00_0000)));
    // m in [0.5, 1): move to [sqrt(1/2), sqrt(2)).
    let small = m.lt(T::from_f32(core::f32::consts::FRAC_1_SQRT_2));
    let one = T::splat(1.0);
    let ef = T::to_float(e);
    let ef = T::select(small, ef - one, ef);
    let m = T::select(small, m + m, m) - one;
    let z = m * m;
    let mut y = T::splat(7.037_683_6e-2);
    y = y.mul_add(m, T::splat(-1.151_461e-1));
    y = y.mul_add(m, T::splat(1.167_699_9e-1));
    y = y.mul_add(m, T::splat(-1.242_014_1e-1));
    y = y.mul_add(m, T::splat(1.424_932_3e-1));
    y = y.mul_add(m, T::splat(-1.666_805_8e-1));
    y = y.mul_add(m, T::splat(2.000_071_4e-1));
    y = y.mul_add(m, T::splat(-2.499_999_4e-1));
    y = y.mul_add(m, T::splat(3.333_333e-1));
    y = y * m * z;
    y = y + ef * T::splat(-2.121_944_4e-4);
    y = y - z * T::splat(0.5);
    let r = m + y + ef * T::splat(0.693_359_4);
    T::select(u.gt(T::splat(0.0)), r, T::splat(f64::NEG_INFINITY))
}

/// [`Real::ln_1p`]. Goldberg's trick: ln(1+x) = ln(u)·x/(u−1) with u = 1+x rounded, exact to a
/// few ulp.
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
#[inline(always)]
fn ln_1p<T: Bits>(x: T) -> T {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let u = x + one;
    let d = u - one;
    let l = ln(u);
    let d_zero = d.eq(zero);
    let r = l * (x / T::select(d_zero, one, d));
    let r = T::select(d_zero, x, r);
    T::select(u.eq(zero), T::splat(f64::NEG_INFINITY), r)
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::real::Mask;

    /// Whether this CPU runs `level`; when it does not, fails if `KAPPA_REQUIRE_SIMD` (`avx2`
    /// or `avx512`, as CI sets it for its CPU) asks for that level or a higher one.
    fn runs(level: crate::SimdLevel) -> bool {
        let has = match level {
            crate::SimdLevel::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            crate::SimdLevel::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
            }
            crate::SimdLevel::Scalar => true,
        };
        if let Ok(v) = std::env::var("KAPPA_REQUIRE_SIMD") {
            let want = crate::SimdLevel::parse(&v)
                .unwrap_or_else(|| panic!("KAPPA_REQUIRE_SIMD={v}: expected avx2 or avx512"));
            assert!(has || want.lanes() < level.lanes(), "KAPPA_REQUIRE_SIMD={v}, but this CPU lacks {}", level.name());
        }
        has
    }

    fn has_avx2() -> bool {
        runs(crate::SimdLevel::Avx2)
    }

    fn has_avx512() -> bool {
        runs(crate::SimdLevel::Avx512)
    }

    /// Lane 0 of `f` applied to `x` in 8 lanes and (where available) in 16 lanes; `None` where
    /// the CPU has neither (the lane types must not be created there).
    fn both(x: f64, f: impl Fn(f64, bool) -> f32) -> Vec<f32> {
        let mut r = Vec::new();
        if has_avx2() {
            r.push(f(x, false));
        }
        if has_avx512() {
            r.push(f(x, true));
        }
        r
    }

    fn exp_lane(x: f64, wide: bool) -> f32 {
        if wide { F32x16::splat(x).exp().to_array()[5] } else { F32x8::splat(x).exp().to_array()[3] }
    }

    fn ln_1p_lane(x: f64, wide: bool) -> f32 {
        if wide { F32x16::splat(x).ln_1p().to_array()[15] } else { F32x8::splat(x).ln_1p().to_array()[7] }
    }

    #[test]
    fn exp_matches_std() {
        if !has_avx2() {
            println!("skipped: this CPU has no AVX2+FMA");
            return;
        }
        let mut worst = 0.0f64;
        for i in -8800..8800 {
            let x = i as f32 * 0.01;
            let r = (x as f64).exp();
            if r < f32::MIN_POSITIVE as f64 {
                continue;
            }
            for v in both(x as f64, exp_lane) {
                worst = worst.max(((v as f64 - r) / r).abs());
            }
        }
        assert!(worst < 4e-7, "worst relative error {worst}");
        for x in [-1000.0, f64::NEG_INFINITY, -87.5] {
            assert_eq!(both(x, exp_lane).iter().filter(|v| **v != 0.0).count(), 0, "exp({x})");
        }
    }

    #[test]
    fn ln_1p_matches_std() {
        if !has_avx2() {
            println!("skipped: this CPU has no AVX2+FMA");
            return;
        }
        let mut worst = 0.0f64;
        let mut x = -0.999_999f64;
        let mut points = vec![1e-30f64, 1e-12, 1e-7, -1e-7, -1e-3];
        while x < 4.0 {
            points.push(x);
            x += 1.37e-3;
        }
        for t in points {
            let r = (t as f32 as f64).ln_1p();
            for v in both(t, ln_1p_lane) {
                worst = worst.max(((v as f64 - r) / r.abs().max(1e-30)).abs());
            }
        }
        assert!(worst < 1e-6, "worst relative error {worst}");
        assert!(both(-1.0, ln_1p_lane).iter().all(|v| *v == f32::NEG_INFINITY));
        assert_eq!(both(0.0, ln_1p_lane).iter().filter(|v| **v != 0.0).count(), 0);
    }

    #[test]
    fn select_masks_and_io() {
        if !has_avx2() {
            println!("skipped: this CPU has no AVX2+FMA");
            return;
        }
        let a = F32x8::load(&[1.0, 2.0, 3.0], -1.0);
        assert_eq!(a.to_array(), [1.0, 2.0, 3.0, -1.0, -1.0, -1.0, -1.0, -1.0]);
        let m = a.gt(F32x8::splat(1.5));
        let s = F32x8::select(m, a, F32x8::splat(0.0));
        assert_eq!(s.to_array()[..4], [0.0, 2.0, 3.0, 0.0]);
        let s = F32x8::select(m.not().and(a.lt(F32x8::splat(0.0))).or(a.eq(F32x8::splat(3.0))), a, F32x8::splat(9.0));
        assert_eq!(s.to_array()[..4], [9.0, 9.0, 3.0, -1.0]);
        assert_eq!(F32x8::select(F32x8::mask_from(&[true, false, true]), a, s).to_array()[..4], [1.0, 9.0, 3.0, -1.0]);
        let nan = F32x8::splat(f64::NAN);
        assert!(nan.is_finite().not().and(F32x8::splat(f64::INFINITY).is_finite().not()).and(a.is_finite()).all());
        assert_eq!(F32x8::splat(-3.0).abs().to_array()[7], 3.0);
        assert_eq!((-F32x8::splat(2.0)).to_array()[1], -2.0);
        // max/min: a NaN operand gives the other one, on either side.
        assert_eq!(nan.max(a).to_array(), a.to_array());
        assert_eq!(a.min(nan).to_array(), a.to_array());
        let mut out = [7.0f32; 10];
        a.store(&mut out[..2]);
        (a + a).store(&mut out[2..]);
        assert_eq!(out, [1.0, 2.0, 2.0, 4.0, 6.0, -2.0, -2.0, -2.0, -2.0, -2.0]);
        assert_eq!(F32x8::splat(6.0).pow2_scale().to_array()[0], 0.25);
    }

    #[test]
    fn select_masks_and_io_16() {
        if !has_avx512() {
            println!("skipped: this CPU has no AVX-512F");
            return;
        }
        let src: Vec<f32> = (0..20).map(|i| i as f32).collect();
        let a = F32x16::load(&src[..5], -1.0);
        let m = a.ge(F32x16::splat(2.0)).and(a.is_finite()).or(F32x16::mask_from(&[true]));
        let s = F32x16::select(m.not(), F32x16::splat(0.0), a * F32x16::splat(2.0));
        assert_eq!(s.to_array()[..6], [0.0, 0.0, 4.0, 6.0, 8.0, 0.0]);
        let nan = F32x16::splat(f64::NAN);
        assert!(nan.is_finite().not().all());
        assert_eq!(a.max(nan).to_array(), a.to_array());
        assert_eq!(nan.min(a).to_array(), a.to_array());
        assert_eq!((-a).abs().to_array(), a.abs().to_array());
        assert_eq!((-a).to_array()[15], 1.0);
        let mut out = [0.0f32; 20];
        F32x16::load(&src, 0.0).sqrt().store(&mut out);
        assert_eq!(out[9], 3.0);
        assert_eq!(out[16], 0.0);
        F32x16::splat(-5.0).store(&mut out[1..4]);
        assert_eq!(out[..6], [0.0, -5.0, -5.0, -5.0, 2.0, 5.0f32.sqrt()]);
        assert_eq!(F32x16::splat(1e-40).pow2_scale().to_array()[0], 2.0f32.powi(127));
    }

    /// `pow2_unscale` is the exact inverse of `pow2_scale`, on scalars and on both lane widths,
    /// over normal, denormal, tiny and huge values.
    #[test]
    fn pow2_unscale_inverts_pow2_scale_exactly() {
        let largest_denormal = f32::from_bits(0x007f_ffff);
        let values =
            [1e-45f32, 1e-40, largest_denormal, f32::MIN_POSITIVE, 1e-30, 0.3, 1.0, 3.9, 4.0, 6.0, 1e20, 3.4e38];
        for v in values {
            assert_eq!(v.pow2_scale() * v.pow2_unscale(), 1.0, "f32 {v:e}");
            let d = v as f64;
            assert_eq!(d.pow2_scale() * d.pow2_unscale(), 1.0, "f64 {d:e}");
            assert_eq!((1e-310f64).pow2_scale() * (1e-310f64).pow2_unscale(), 1.0);
            if has_avx2() {
                let x = F32x8::from_f32(v);
                assert_eq!((x.pow2_scale() * x.pow2_unscale()).to_array(), [1.0; 8], "x8 {v:e}");
                assert_eq!(x.pow2_unscale().to_array()[0], v.pow2_unscale(), "x8 {v:e}");
            }
            if has_avx512() {
                let x = F32x16::from_f32(v);
                assert_eq!((x.pow2_scale() * x.pow2_unscale()).to_array(), [1.0; 16], "x16 {v:e}");
                assert_eq!(x.pow2_unscale().to_array()[0], v.pow2_unscale(), "x16 {v:e}");
            }
        }
    }
}
