//! 16 `f32` lanes in one AVX-512 register, for the AVX-512F batch kernel.
//!
//! # Soundness
//! Every operation calls an AVX-512F intrinsic, which is undefined behaviour on a CPU without
//! that feature. [`F32x16`] and [`M32x16`] are therefore crate-private, and the crate creates
//! them in two places only: `batch::kernel_avx512`, which `batch::shade_batch` calls only after
//! `SimdLevel::best_available` detected AVX-512F at run time, and unit tests that check
//! `is_x86_feature_detected!` first. So wherever a value of these types exists, the CPU has
//! AVX-512F: that is the invariant each `unsafe` block below relies on. Only AVX-512F
//! instructions are used (no DQ: bitwise float operations go through the integer unit).
//!
//! The methods are `#[inline(always)]` without `#[target_feature]` of their own: inlined into
//! the `#[target_feature(enable = "avx512f")]` kernel, the intrinsics inline too and become
//! single instructions. Masks are `__mmask16` bit masks (one bit per lane), so `and`, `or` and
//! `not` are plain integer operations.
// The intrinsics are `#[target_feature]` functions, callable only in `unsafe` from here.
#![allow(unsafe_code)]

use super::{Bits, Lanes};
use crate::real::{FromScalar, Mask, Real};
use core::arch::x86_64::*;
use core::ops::{Add, Div, Mul, Neg, Sub};

/// One intrinsic call.
macro_rules! avx512 {
    ($e:expr) => {
        // SAFETY: a value of `F32x16` exists, so the CPU has AVX-512F (module docs).
        unsafe { $e }
    };
}

/// 16 `f32` lanes.
#[derive(Clone, Copy)]
pub(crate) struct F32x16(__m512);

/// A mask of 16 lanes: bit `i` is set where the condition holds in lane `i`.
#[derive(Clone, Copy)]
pub(crate) struct M32x16(__mmask16);

impl F32x16 {
    /// The lanes as an array.
    #[cfg(test)]
    pub(crate) fn to_array(self) -> [f32; 16] {
        let mut a = [0.0f32; 16];
        // SAFETY: `a` has room for 16 `f32`s (unaligned store); the CPU has AVX-512F (module docs).
        unsafe { _mm512_storeu_ps(a.as_mut_ptr(), self.0) };
        a
    }

    /// The bits of the lanes below `n < 16` (for the partial chunk at a slice's end).
    #[inline(always)]
    fn first(n: usize) -> __mmask16 {
        (1u16 << (n & 15)) - 1
    }

    #[inline(always)]
    fn from_array(a: &[f32; 16]) -> F32x16 {
        // SAFETY: `a` holds 16 `f32`s (unaligned load); the CPU has AVX-512F (module docs).
        F32x16(unsafe { _mm512_loadu_ps(a.as_ptr()) })
    }

    #[inline(always)]
    fn cmp<const P: i32>(self, o: Self) -> M32x16 {
        M32x16(avx512!(_mm512_cmp_ps_mask::<P>(self.0, o.0)))
    }
}

#[cfg(test)]
impl M32x16 {
    /// True where every lane holds.
    pub(crate) fn all(self) -> bool {
        self.0 == 0xffff
    }
}

impl Lanes for F32x16 {
    const N: usize = 16;
    #[inline(always)]
    fn load(s: &[f32], fill: f32) -> Self {
        match s.first_chunk::<16>() {
            Some(full) => F32x16::from_array(full),
            None => {
                let fill = F32x16::lift(fill).0;
                // SAFETY: the mask selects the first `s.len()` lanes, which lie inside `s`;
                // masked-off lanes are not accessed (they do not fault). The CPU has AVX-512F.
                F32x16(unsafe { _mm512_mask_loadu_ps(fill, F32x16::first(s.len()), s.as_ptr()) })
            }
        }
    }
    #[inline(always)]
    fn store(self, s: &mut [f32]) {
        match s.first_chunk_mut::<16>() {
            // SAFETY: `full` has room for 16 `f32`s (unaligned store); the CPU has AVX-512F.
            Some(full) => unsafe { _mm512_storeu_ps(full.as_mut_ptr(), self.0) },
            // SAFETY: the mask selects the first `s.len()` lanes, which lie inside `s`;
            // masked-off lanes are not accessed. The CPU has AVX-512F (module docs).
            None => unsafe { _mm512_mask_storeu_ps(s.as_mut_ptr(), F32x16::first(s.len()), self.0) },
        }
    }
    #[inline(always)]
    fn mask_from(s: &[bool]) -> M32x16 {
        let mut m: u16 = 0;
        for (i, b) in s.iter().take(16).enumerate() {
            m |= u16::from(*b) << i;
        }
        M32x16(m)
    }
}

impl FromScalar<f32> for F32x16 {
    #[inline(always)]
    fn lift(s: f32) -> Self {
        F32x16(avx512!(_mm512_set1_ps(s)))
    }
}

impl Mask for M32x16 {
    #[inline(always)]
    fn and(self, o: Self) -> Self {
        M32x16(self.0 & o.0)
    }
    #[inline(always)]
    fn or(self, o: Self) -> Self {
        M32x16(self.0 | o.0)
    }
    #[inline(always)]
    fn not(self) -> Self {
        M32x16(!self.0)
    }
}

/// The element-wise arithmetic operators, one intrinsic each.
macro_rules! binop {
    ($tr:ident, $f:ident, $intr:ident) => {
        impl $tr for F32x16 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                F32x16(avx512!($intr(self.0, o.0)))
            }
        }
    };
}
binop!(Add, add, _mm512_add_ps);
binop!(Sub, sub, _mm512_sub_ps);
binop!(Mul, mul, _mm512_mul_ps);
binop!(Div, div, _mm512_div_ps);

impl Neg for F32x16 {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        F32x16::from_bits(avx512!(_mm512_xor_si512(self.bits(), F32x16::lift(-0.0).bits())))
    }
}

impl Real for F32x16 {
    type Mask = M32x16;
    #[inline(always)]
    fn splat(v: f64) -> Self {
        F32x16::lift(v as f32)
    }
    #[inline(always)]
    fn from_f32(v: f32) -> Self {
        F32x16::lift(v)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        // `vmaxps` returns its second operand where either is NaN: fix the lanes where `o` is.
        let m = avx512!(_mm512_max_ps(self.0, o.0));
        F32x16(avx512!(_mm512_mask_mov_ps(m, o.cmp::<_CMP_UNORD_Q>(o).0, self.0)))
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        let m = avx512!(_mm512_min_ps(self.0, o.0));
        F32x16(avx512!(_mm512_mask_mov_ps(m, o.cmp::<_CMP_UNORD_Q>(o).0, self.0)))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F32x16(avx512!(_mm512_abs_ps(self.0)))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F32x16(avx512!(_mm512_sqrt_ps(self.0)))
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
    fn gt(self, o: Self) -> M32x16 {
        self.cmp::<_CMP_GT_OQ>(o)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> M32x16 {
        self.cmp::<_CMP_GE_OQ>(o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> M32x16 {
        self.cmp::<_CMP_LT_OQ>(o)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> M32x16 {
        self.cmp::<_CMP_EQ_OQ>(o)
    }
    #[inline(always)]
    fn is_finite(self) -> M32x16 {
        self.abs().lt(F32x16::lift(f32::INFINITY))
    }
    #[inline(always)]
    fn select(m: M32x16, a: Self, b: Self) -> Self {
        F32x16(avx512!(_mm512_mask_blend_ps(m.0, b.0, a.0)))
    }
    #[inline(always)]
    fn pow2_scale(self) -> Self {
        super::pow2_scale(self)
    }
}

impl Bits for F32x16 {
    type I = __m512i;
    #[inline(always)]
    fn bits(self) -> __m512i {
        avx512!(_mm512_castps_si512(self.0))
    }
    #[inline(always)]
    fn from_bits(i: __m512i) -> Self {
        F32x16(avx512!(_mm512_castsi512_ps(i)))
    }
    #[inline(always)]
    fn isplat(v: i32) -> __m512i {
        avx512!(_mm512_set1_epi32(v))
    }
    #[inline(always)]
    fn iadd(a: __m512i, b: __m512i) -> __m512i {
        avx512!(_mm512_add_epi32(a, b))
    }
    #[inline(always)]
    fn isub(a: __m512i, b: __m512i) -> __m512i {
        avx512!(_mm512_sub_epi32(a, b))
    }
    #[inline(always)]
    fn iand(a: __m512i, b: __m512i) -> __m512i {
        avx512!(_mm512_and_si512(a, b))
    }
    #[inline(always)]
    fn ior(a: __m512i, b: __m512i) -> __m512i {
        avx512!(_mm512_or_si512(a, b))
    }
    #[inline(always)]
    fn imax(a: __m512i, b: __m512i) -> __m512i {
        avx512!(_mm512_max_epi32(a, b))
    }
    #[inline(always)]
    fn imin(a: __m512i, b: __m512i) -> __m512i {
        avx512!(_mm512_min_epi32(a, b))
    }
    #[inline(always)]
    fn shr23(a: __m512i) -> __m512i {
        avx512!(_mm512_srli_epi32::<23>(a))
    }
    #[inline(always)]
    fn shl23(a: __m512i) -> __m512i {
        avx512!(_mm512_slli_epi32::<23>(a))
    }
    #[inline(always)]
    fn to_float(a: __m512i) -> Self {
        F32x16(avx512!(_mm512_cvtepi32_ps(a)))
    }
    #[inline(always)]
    fn mul_add(self, a: Self, b: Self) -> Self {
        F32x16(avx512!(_mm512_fmadd_ps(self.0, a.0, b.0)))
    }
}
