//! 8 `f32` lanes in one AVX register, for the AVX2+FMA batch kernel.
//!
//! # Soundness
//! Every operation calls an AVX/AVX2 intrinsic, which is undefined behaviour on a CPU without
//! those features. [`F32x8`] and [`M32x8`] are therefore crate-private, and the crate creates
//! them in two places only: `batch::kernel_avx2`, which `batch::shade_batch` calls only after
//! `SimdLevel::best_available` detected AVX2 and FMA at run time, and unit tests that check
//! `is_x86_feature_detected!` first. So wherever a value of these types exists, the CPU has
//! AVX2 and FMA: that is the invariant each `unsafe` block below relies on.
//!
//! The methods are `#[inline(always)]` without `#[target_feature]` of their own: inlined into
//! the `#[target_feature(enable = "avx2,fma")]` kernel, the intrinsics inline too and become
//! single instructions.
// The intrinsics are `#[target_feature]` functions, callable only in `unsafe` from here.
#![allow(unsafe_code)]

use super::{Bits, Lanes};
use crate::real::{FromScalar, Mask, Real};
use core::arch::x86_64::*;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// One intrinsic call.
macro_rules! avx {
    ($e:expr) => {
        // SAFETY: a value of `F32x8`/`M32x8` exists, so the CPU has AVX2 and FMA (module docs).
        unsafe { $e }
    };
}

/// 8 `f32` lanes.
#[derive(Clone, Copy)]
pub(crate) struct F32x8(__m256);

/// A mask of 8 lanes: all bits set where the condition holds.
#[derive(Clone, Copy)]
pub(crate) struct M32x8(__m256);

impl F32x8 {
    /// The lanes as an array.
    #[cfg(test)]
    pub(crate) fn to_array(self) -> [f32; 8] {
        let mut a = [0.0f32; 8];
        // SAFETY: `a` has room for 8 `f32`s (unaligned store); the CPU has AVX (module docs).
        unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }

    /// All bits set in the lanes below `n` (for the partial chunk at a slice's end).
    #[inline(always)]
    fn first(n: usize) -> __m256i {
        avx!(_mm256_cmpgt_epi32(_mm256_set1_epi32(n as i32), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)))
    }

    #[inline(always)]
    fn from_array(a: &[f32; 8]) -> F32x8 {
        // SAFETY: `a` holds 8 `f32`s (unaligned load); the CPU has AVX (module docs).
        F32x8(unsafe { _mm256_loadu_ps(a.as_ptr()) })
    }
}

#[cfg(test)]
impl M32x8 {
    /// True where every lane holds.
    pub(crate) fn all(self) -> bool {
        avx!(_mm256_movemask_ps(self.0)) == 0xff
    }
}

impl Lanes for F32x8 {
    const N: usize = 8;
    #[inline(always)]
    fn load(s: &[f32], fill: f32) -> Self {
        match s.first_chunk::<8>() {
            Some(full) => F32x8::from_array(full),
            None => {
                let m = F32x8::first(s.len());
                // SAFETY: `m` selects the first `s.len()` lanes, which lie inside `s`; masked-off
                // lanes are not accessed (they do not fault). The CPU has AVX2 (module docs).
                let v = unsafe { _mm256_maskload_ps(s.as_ptr(), m) };
                F32x8(avx!(_mm256_blendv_ps(_mm256_set1_ps(fill), v, _mm256_castsi256_ps(m))))
            }
        }
    }
    #[inline(always)]
    fn store(self, s: &mut [f32]) {
        match s.first_chunk_mut::<8>() {
            // SAFETY: `full` has room for 8 `f32`s (unaligned store); the CPU has AVX.
            Some(full) => unsafe { _mm256_storeu_ps(full.as_mut_ptr(), self.0) },
            // SAFETY: `m` selects the first `s.len()` lanes, which lie inside `s`; masked-off
            // lanes are not accessed. The CPU has AVX2 (module docs).
            None => unsafe { _mm256_maskstore_ps(s.as_mut_ptr(), F32x8::first(s.len()), self.0) },
        }
    }
    #[inline(always)]
    fn mask_from(s: &[bool]) -> M32x8 {
        let mut a = [0i32; 8];
        for (m, b) in a.iter_mut().zip(s) {
            *m = -i32::from(*b);
        }
        // SAFETY: `a` holds 8 `i32`s (unaligned load); the CPU has AVX.
        let bits = unsafe { _mm256_loadu_si256(a.as_ptr().cast()) };
        M32x8(avx!(_mm256_castsi256_ps(bits)))
    }
}

impl FromScalar<f32> for F32x8 {
    #[inline(always)]
    fn lift(s: f32) -> Self {
        F32x8(avx!(_mm256_set1_ps(s)))
    }
}

impl Mask for M32x8 {
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        M32x8(avx!(_mm256_and_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        M32x8(avx!(_mm256_or_ps(self.0, o.0)))
    }
    #[inline(always)]
    fn not(self) -> Self {
        M32x8(avx!(_mm256_xor_ps(self.0, _mm256_castsi256_ps(_mm256_set1_epi32(-1)))))
    }
}

/// The element-wise arithmetic operators, one intrinsic each.
macro_rules! binop {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for F32x8 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                F32x8(avx!($intr(self.0, o.0)))
            }
        }
    };
}
binop!(Add, add, _mm256_add_ps);
binop!(Sub, sub, _mm256_sub_ps);
binop!(Mul, mul, _mm256_mul_ps);
binop!(Div, div, _mm256_div_ps);

impl Neg for F32x8 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F32x8(avx!(_mm256_xor_ps(self.0, _mm256_set1_ps(-0.0))))
    }
}

impl F32x8 {
    #[inline(always)]
    fn cmp<const P: i32>(self, o: Self) -> M32x8 {
        M32x8(avx!(_mm256_cmp_ps::<P>(self.0, o.0)))
    }
}

impl Real for F32x8 {
    type Mask = M32x8;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F32x8::lift(v as f32)
    }
    #[inline(always)]
    fn from_f32(v: f32) -> Self {
        F32x8::lift(v)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // `vmaxps` returns its second operand where either is NaN: fix the lanes where `o` is.
        let m = avx!(_mm256_max_ps(self.0, o.0));
        F32x8(avx!(_mm256_blendv_ps(m, self.0, _mm256_cmp_ps::<_CMP_UNORD_Q>(o.0, o.0))))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        let m = avx!(_mm256_min_ps(self.0, o.0));
        F32x8(avx!(_mm256_blendv_ps(m, self.0, _mm256_cmp_ps::<_CMP_UNORD_Q>(o.0, o.0))))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F32x8(avx!(_mm256_andnot_ps(_mm256_set1_ps(-0.0), self.0)))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F32x8(avx!(_mm256_sqrt_ps(self.0)))
    }
    #[inline(always)]
    fn exp(self) -> Self {
        super::exp(self)
    }
    #[inline(always)]
    fn ln_1p(self) -> Self {
        super::ln_1p(self)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> M32x8 {
        self.cmp::<_CMP_GT_OQ>(o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M32x8 {
        self.cmp::<_CMP_GE_OQ>(o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M32x8 {
        self.cmp::<_CMP_LT_OQ>(o)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M32x8 {
        self.cmp::<_CMP_EQ_OQ>(o)
    }
    #[inline(always)]
    fn is_finite(self) -> M32x8 {
        self.abs().lt(F32x8::lift(f32::INFINITY))
    }
    #[inline(always)]
    fn select(m: M32x8, a: Self, b: Self) -> Self {
        F32x8(avx!(_mm256_blendv_ps(b.0, a.0, m.0)))
    }
    #[inline(always)]
    fn pow2_scale(self) -> Self {
        super::pow2_scale(self)
    }
}

impl Bits for F32x8 {
    type I = __m256i;
    #[inline(always)]
    fn bits(self) -> __m256i {
        avx!(_mm256_castps_si256(self.0))
    }
    #[inline(always)]
    fn from_bits(i: __m256i) -> Self {
        F32x8(avx!(_mm256_castsi256_ps(i)))
    }
    #[inline(always)]
    fn isplat(v: i32) -> __m256i {
        avx!(_mm256_set1_epi32(v))
    }
    #[inline(always)]
    fn iadd(a: __m256i, b: __m256i) -> __m256i {
        avx!(_mm256_add_epi32(a, b))
    }
    #[inline(always)]
    fn isub(a: __m256i, b: __m256i) -> __m256i {
        avx!(_mm256_sub_epi32(a, b))
    }
    #[inline(always)]
    fn iand(a: __m256i, b: __m256i) -> __m256i {
        avx!(_mm256_and_si256(a, b))
    }
    #[inline(always)]
    fn ior(a: __m256i, b: __m256i) -> __m256i {
        avx!(_mm256_or_si256(a, b))
    }
    #[inline(always)]
    fn imax(a: __m256i, b: __m256i) -> __m256i {
        avx!(_mm256_max_epi32(a, b))
    }
    #[inline(always)]
    fn imin(a: __m256i, b: __m256i) -> __m256i {
        avx!(_mm256_min_epi32(a, b))
    }
    #[inline(always)]
    fn shr23(a: __m256i) -> __m256i {
        avx!(_mm256_srli_epi32::<23>(a))
    }
    #[inline(always)]
    fn shl23(a: __m256i) -> __m256i {
        avx!(_mm256_slli_epi32::<23>(a))
    }
    #[inline(always)]
    fn to_float(a: __m256i) -> Self {
        F32x8(avx!(_mm256_cvtepi32_ps(a)))
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        F32x8(avx!(_mm256_fmadd_ps(self.0, a.0, b.0)))
    }
}
