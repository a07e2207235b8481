//! Run-time dispatch of the hot loops to AVX-512 or AVX2 code, and the prefetch hint.
//!
//! The hot stages (the vertex transform, the tile renderer) are written once, as plain loops
//! over arrays of [`LANES`] values in `#[inline(always)]` functions, and instantiated by
//! [`multiversion!`] in three wrappers: one compiled with AVX-512F, one with AVX2 and FMA, one
//! for the baseline target. LLVM vectorizes the loops to the widest registers a wrapper
//! enables, so one source runs 16, 8 or 4 lanes per instruction.
// `unsafe` is needed for two things: calling a `#[target_feature]` wrapper, which is sound
// because every feature it enables was detected on this CPU at run time just before the call;
// and the prefetch hint, which reads nothing and cannot fault.
#![allow(unsafe_code)]

/// The lanes of the tile renderer's loops: 16 pixels of a block row.
pub(crate) const LANES: usize = 16;

/// True when this CPU has AVX-512F, AVX2 and FMA (the AVX-512 wrappers' features).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx512() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma")
}

/// True when this CPU has AVX2 and FMA (the AVX2 wrappers' features).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// Defines `fn $name(level: SimdLevel, args…)` that runs `$body(level, args…)` compiled for the best
/// of AVX-512F, AVX2+FMA and the baseline that `level` allows and the CPU has.
macro_rules! multiversion {
    ($(#[$meta:meta])* $vis:vis fn $name:ident($($arg:ident : $ty:ty),* $(,)?) $(-> $ret:ty)? => $body:path) => {
        $(#[$meta])*
        // The one `unsafe` of the dispatch: see this module's comment.
        #[allow(unsafe_code)]
        $vis fn $name(level: lighting_math::SimdLevel, $($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx2,fma")]
            fn avx512(level: lighting_math::SimdLevel, $($arg: $ty),*) $(-> $ret)? {
                $body(level, $($arg),*)
            }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            fn avx2(level: lighting_math::SimdLevel, $($arg: $ty),*) $(-> $ret)? {
                $body(level, $($arg),*)
            }
            match level {
                #[cfg(target_arch = "x86_64")]
                lighting_math::SimdLevel::Avx512 if $crate::simd::has_avx512() => {
                    // SAFETY: every feature `avx512` is compiled with was detected just above.
                    unsafe { avx512(level, $($arg),*) }
                }
                #[cfg(target_arch = "x86_64")]
                lighting_math::SimdLevel::Avx512 | lighting_math::SimdLevel::Avx2 if $crate::simd::has_avx2() => {
                    // SAFETY: every feature `avx2` is compiled with was detected just above.
                    unsafe { avx2(level, $($arg),*) }
                }
                _ => $body(level, $($arg),*),
            }
        }
    };
}
pub(crate) use multiversion;

/// Asks the CPU to bring `value`'s first cache line into the caches (a hint: no effect on what
/// the program computes).
#[inline(always)]
#[allow(unsafe_code)]
pub(crate) fn prefetch<T>(value: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch reads nothing architecturally and never faults, and `value` is a live
    // reference anyway; SSE is part of the x86-64 baseline.
    unsafe {
        core::arch::x86_64::_mm_prefetch::<{ core::arch::x86_64::_MM_HINT_T0 }>((value as *const T).cast::<i8>());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = value;
}
