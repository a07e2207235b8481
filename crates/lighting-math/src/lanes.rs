//! SIMD lanes: 8 or 16 `f32` values processed by one instruction.
//!
//! The lane types are plain arrays with element-wise operations; inlined into a function
//! compiled with `#[target_feature(enable = "avx2,fma")]` (8 lanes) or `"avx512f"` (16 lanes),
//! LLVM's SLP vectoriser turns the operations into vector instructions (masks are `bool`
//! arrays, which it keeps in mask registers; arrays are built with plain loops, not `core::array::from_fn`).
//! It does not always use the full width (parts of the AVX-512 kernel stay 4- or 8-wide): the
//! speed-ups are measured in `benches/shade.rs`. `exp` and `ln_1p` are polynomial
//! approximations (Cephes `expf`/`logf`, relative error below 2·10⁻⁷) so that they vectorise too.

use crate::real::{FromScalar, Mask, Real};
use core::ops::{Add, Div, Mul, Neg, Sub};

/// An array built lane by lane with a plain loop: inlined into the `#[target_feature]`
/// kernels, LLVM vectorises it to full width (`core::array::from_fn` may stay an out-of-line
/// call, compiled without the kernel's features).
#[inline(always)]
fn build<T: Copy + Default, const N: usize>(f: impl Fn(usize) -> T) -> [T; N] {
    let mut r = [T::default(); N];
    for (i, v) in r.iter_mut().enumerate() {
        *v = f(i);
    }
    r
}

/// Lane types that load from and store to slices (the SoA batch entry point's I/O).
pub trait Lanes: Real {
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

macro_rules! lanes {
    ($name:ident, $mask:ident, $n:literal) => {
        #[doc = concat!($n, " `f32` lanes.")]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[repr(C, align(64))]
        pub struct $name(pub [f32; $n]);

        #[doc = concat!("A mask of ", $n, " lanes: true where the condition holds.")]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[repr(C, align(64))]
        pub struct $mask(pub [bool; $n]);

        impl $name {
            /// Number of lanes.
            pub const LANES: usize = $n;
            #[inline(always)]
            fn map(self, f: impl Fn(f32) -> f32) -> Self {
                $name(build(|i| f(self.0[i])))
            }
            #[inline(always)]
            fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
                $name(build(|i| f(self.0[i], o.0[i])))
            }
            #[inline(always)]
            fn cmp(self, o: Self, f: impl Fn(f32, f32) -> bool) -> $mask {
                $mask(build(|i| f(self.0[i], o.0[i])))
            }
            #[inline(always)]
            fn bits(self) -> [u32; $n] {
                build(|i| self.0[i].to_bits())
            }
            #[inline(always)]
            fn from_bits(b: [u32; $n]) -> Self {
                $name(build(|i| f32::from_bits(b[i])))
            }
            /// Loads lanes from a slice; missing lanes are filled with `fill`.
            #[inline(always)]
            pub fn load(s: &[f32], fill: f32) -> Self {
                match s.first_chunk::<$n>() {
                    Some(full) => $name(*full),
                    None => $name(build(|i| s.get(i).copied().unwrap_or(fill))),
                }
            }
            /// Stores the first `min(LANES, s.len())` lanes into a slice.
            #[inline(always)]
            pub fn store(self, s: &mut [f32]) {
                match s.first_chunk_mut::<$n>() {
                    Some(full) => *full = self.0,
                    None => {
                        for (d, v) in s.iter_mut().zip(self.0) {
                            *d = v;
                        }
                    }
                }
            }
        }

        impl Lanes for $name {
            const N: usize = $n;
            #[inline(always)]
            fn load(s: &[f32], fill: f32) -> Self {
                $name::load(s, fill)
            }
            #[inline(always)]
            fn store(self, s: &mut [f32]) {
                $name::store(self, s)
            }
            #[inline(always)]
            fn mask_from(s: &[bool]) -> $mask {
                match s.first_chunk::<$n>() {
                    Some(full) => $mask(*full),
                    None => $mask(build(|i| s.get(i).copied().unwrap_or(false))),
                }
            }
        }

        impl FromScalar<f32> for $name {
            #[inline(always)]
            fn lift(s: f32) -> Self {
                $name([s; $n])
            }
        }

        impl Mask for $mask {
            #[inline(always)]
            fn and(self, o: Self) -> Self {
                $mask(build(|i| self.0[i] & o.0[i]))
            }
            #[inline(always)]
            fn or(self, o: Self) -> Self {
                $mask(build(|i| self.0[i] | o.0[i]))
            }
            #[inline(always)]
            fn not(self) -> Self {
                $mask(build(|i| !self.0[i]))
            }
        }

        impl Add for $name {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                self.zip(o, |a, b| a + b)
            }
        }
        impl Sub for $name {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                self.zip(o, |a, b| a - b)
            }
        }
        impl Mul for $name {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                self.zip(o, |a, b| a * b)
            }
        }
        impl Div for $name {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                self.zip(o, |a, b| a / b)
            }
        }
        impl Neg for $name {
            type Output = Self;
            #[inline(always)]
            fn neg(self) -> Self {
                self.map(|a| -a)
            }
        }

        impl Real for $name {
            type Mask = $mask;
            #[inline(always)]
            fn splat(v: f64) -> Self {
                $name([v as f32; $n])
            }
            #[inline(always)]
            fn from_f32(v: f32) -> Self {
                $name([v; $n])
            }
            #[inline(always)]
            fn max(self, o: Self) -> Self {
                // `f32::max` (LLVM's maxnum: NaN falls to the other operand) vectorises.
                self.zip(o, f32::max)
            }
            #[inline(always)]
            fn min(self, o: Self) -> Self {
                self.zip(o, f32::min)
            }
            #[inline(always)]
            fn abs(self) -> Self {
                self.map(f32::abs)
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                self.map(f32::sqrt)
            }
            #[inline(always)]
            fn exp(self) -> Self {
                exp_lanes(self)
            }
            #[inline(always)]
            fn ln_1p(self) -> Self {
                // Goldberg's trick: ln(1+x) = ln(u)·x/(u−1) with u = 1+x rounded, exact to a few ulp.
                let one = Self::splat(1.0);
                let u = self + one;
                let d = u - one;
                let l = ln_lanes(u);
                let safe_d = Self::select(d.eq(Self::splat(0.0)), one, d);
                let r = l * (self / safe_d);
                let r = Self::select(d.eq(Self::splat(0.0)), self, r);
                Self::select(u.eq(Self::splat(0.0)), Self::splat(f64::NEG_INFINITY), r)
            }
            #[inline(always)]
            fn gt(self, o: Self) -> $mask {
                self.cmp(o, |a, b| a > b)
            }
            #[inline(always)]
            fn ge(self, o: Self) -> $mask {
                self.cmp(o, |a, b| a >= b)
            }
            #[inline(always)]
            fn lt(self, o: Self) -> $mask {
                self.cmp(o, |a, b| a < b)
            }
            #[inline(always)]
            fn eq(self, o: Self) -> $mask {
                self.cmp(o, |a, b| a == b)
            }
            #[inline(always)]
            fn is_finite(self) -> $mask {
                $mask(build(|i| self.0[i].is_finite()))
            }
            #[inline(always)]
            fn pow2_scale(self) -> Self {
                let b = self.bits();
                Self::from_bits(build(|i| 254u32.saturating_sub((b[i] >> 23) & 0xff).max(1) << 23))
            }
            #[inline(always)]
            fn select(m: $mask, a: Self, b: Self) -> Self {
                $name(build(|i| if m.0[i] { a.0[i] } else { b.0[i] }))
            }
        }

        impl $name {
            /// Round to nearest for |v| < 2²²: adding 1.5·2²³ leaves the integer in the low
            /// mantissa bits (pure float and integer lane operations, no saturating casts).
            #[inline(always)]
            fn round_to_int(self) -> [i32; $n] {
                const MAGIC: f32 = 12_582_912.0;
                let t = self + $name([MAGIC; $n]);
                let b = t.bits();
                build(|i| (b[i] as i32).wrapping_sub(MAGIC.to_bits() as i32))
            }
        }

        #[inline(always)]
        fn exp_lanes(x: $name) -> $name {
            const LOG2E: f32 = core::f32::consts::LOG2_E;
            const LN2_HI: f32 = 0.693_359_4;
            const LN2_LO: f32 = -2.121_944_4e-4;
            let below = x.lt($name::splat(-87.336_55));
            let xc = x.min($name::splat(88.376_26)).max($name::splat(-87.336_55));
            let k = (xc * $name::splat(LOG2E as f64)).round_to_int();
            let kf = $name(build(|i| k[i] as f32));
            let r = xc - kf * $name::splat(LN2_HI as f64) - kf * $name::splat(LN2_LO as f64);
            let r2 = r * r;
            let mut p = $name::splat(1.987_569_1e-4);
            p = p * r + $name::splat(1.398_2e-3);
            p = p * r + $name::splat(8.333_452e-3);
            p = p * r + $name::splat(4.166_579_6e-2);
            p = p * r + $name::splat(1.666_666_5e-1);
            p = p * r + $name::splat(5.000_000_1e-1);
            let e = p * r2 + r + $name::splat(1.0);
            // 2^k assembled from bits; k is in [-126, 127] here, so the product is a normal
            // number or (near the bottom of the range) flushed to zero by `below`.
            let scale = $name::from_bits(build(|i| ((k[i] + 127).clamp(1, 254) as u32) << 23));
            let r = e * scale;
            $name::select(below, $name::splat(0.0), r)
        }

        #[inline(always)]
        fn ln_lanes(u: $name) -> $name {
            // u is a positive normal number here (1 + x for x in [-1, 0], or larger).
            let bits = u.bits();
            let e: [i32; $n] = build(|i| ((bits[i] >> 23) & 0xff) as i32 - 126);
            let mut m = $name::from_bits(build(|i| (bits[i] & 0x007f_ffff) | 0x3f00_0000));
            // m in [0.5, 1): move to [sqrt(1/2), sqrt(2)).
            let small = m.lt($name::splat(core::f32::consts::FRAC_1_SQRT_2 as f64));
            let e: [i32; $n] = build(|i| e[i] - small.0[i] as i32);
            m = $name::select(small, m + m, m) - $name::splat(1.0);
            let z = m * m;
            let mut y = $name::splat(7.037_683_6e-2);
            y = y * m + $name::splat(-1.151_461e-1);
            y = y * m + $name::splat(1.167_699_9e-1);
            y = y * m + $name::splat(-1.242_014_1e-1);
            y = y * m + $name::splat(1.424_932_3e-1);
            y = y * m + $name::splat(-1.666_805_8e-1);
            y = y * m + $name::splat(2.000_071_4e-1);
            y = y * m + $name::splat(-2.499_999_4e-1);
            y = y * m + $name::splat(3.333_333e-1);
            y = y * m * z;
            let ef = $name(build(|i| e[i] as f32));
            y = y + ef * $name::splat(-2.121_944_4e-4);
            y = y - z * $name::splat(0.5);
            let r = m + y + ef * $name::splat(0.693_359_4);
            $name::select(u.gt($name::splat(0.0)), r, $name::splat(f64::NEG_INFINITY))
        }
    };
}

/// Lanes of 8.
pub mod x8 {
    use super::*;
    lanes!(F32x8, M32x8, 8);
}
/// Lanes of 16.
pub mod x16 {
    use super::*;
    lanes!(F32x16, M32x16, 16);
}
pub use x8::{F32x8, M32x8};
pub use x16::{F32x16, M32x16};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_matches_std() {
        let mut worst = 0.0f64;
        for i in -8800..8800 {
            let x = i as f32 * 0.01;
            let v = F32x8::splat(x as f64).exp().0[0] as f64;
            let r = (x as f64).exp();
            if r < f32::MIN_POSITIVE as f64 {
                continue;
            }
            worst = worst.max(((v - r) / r).abs());
        }
        assert!(worst < 4e-7, "worst relative error {worst}");
        assert_eq!(F32x8::splat(-1000.0).exp().0[0], 0.0);
        assert_eq!(F32x8::splat(f64::NEG_INFINITY).exp().0[0], 0.0);
    }

    #[test]
    fn ln_1p_matches_std() {
        let mut worst = 0.0f64;
        let mut x = -0.999_999f64;
        while x < 4.0 {
            let v = F32x16::splat(x).ln_1p().0[3] as f64;
            let r = (x as f32 as f64).ln_1p();
            worst = worst.max(((v - r) / r.abs().max(1e-30)).abs());
            x += 1.37e-3;
        }
        for t in [1e-30f64, 1e-12, 1e-7, -1e-7, -1e-3] {
            let v = F32x8::splat(t).ln_1p().0[0] as f64;
            let r = (t as f32 as f64).ln_1p();
            worst = worst.max(((v - r) / r.abs()).abs());
        }
        assert!(worst < 1e-6, "worst relative error {worst}");
        assert_eq!(F32x8::splat(-1.0).ln_1p().0[0], f32::NEG_INFINITY);
    }

    #[test]
    fn select_and_masks() {
        let a = F32x8::load(&[1.0, 2.0, 3.0], -1.0);
        let m = a.gt(F32x8::splat(1.5));
        let s = F32x8::select(m, a, F32x8::splat(0.0));
        assert_eq!(s.0[..4], [0.0, 2.0, 3.0, 0.0]);
        assert!(!F32x8::splat(f64::NAN).is_finite().0[0]);
        assert_eq!(F32x8::splat(-3.0).abs().0[7], 3.0);
    }
}
