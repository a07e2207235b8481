//! Lane-wise merges of new values into a lane group of a tile buffer, without masked stores.
//!
//! `dst[j] = if m[j] { new[j] } else { dst[j] }` written as a choice is turned by LLVM into a
//! masked store on x86 (the lanes that keep their value are simply not written), and masked
//! stores are slow on some CPUs: on AMD Zen 2 and 3 an AVX2 masked store is many
//! micro-operations where a plain store is one, and they were the hottest instructions of the
//! tile loop there (docs/BENCHMARKS.md, issue 23). Here the group is
//! loaded whole, merged as integers, `old + ((new − old) & m)` (the new bits where `m` is all
//! ones, the old ones where it is zero, in wrapping arithmetic), and stored whole.

// Lane loops index several arrays in step (LLVM vectorizes them); iterators would hide that.
#![allow(clippy::needless_range_loop)]

use crate::simd::LANES;

/// `dst[j] = new[j]` where `m[j]` is all ones; unchanged where it is zero.
#[inline(always)]
pub(crate) fn merge_u32(dst: &mut [u32; LANES], new: &[u32; LANES], m: &[u32; LANES]) {
    let old = *dst;
    let mut out = [0u32; LANES];
    for j in 0..LANES {
        out[j] = old[j].wrapping_add(new[j].wrapping_sub(old[j]) & m[j]);
    }
    *dst = out;
}

/// [`merge_u32`] of `f32` values (bit for bit).
#[inline(always)]
pub(crate) fn merge_f32(dst: &mut [f32; LANES], new: &[f32; LANES], m: &[u32; LANES]) {
    let old = dst.map(f32::to_bits);
    let mut out = [0u32; LANES];
    for j in 0..LANES {
        out[j] = old[j].wrapping_add(new[j].to_bits().wrapping_sub(old[j]) & m[j]);
    }
    *dst = out.map(f32::from_bits);
}

/// [`merge_u32`] of one byte value into bytes (`m`'s low byte is the mask).
#[inline(always)]
pub(crate) fn merge_u8(dst: &mut [u8; LANES], v: u8, m: &[u32; LANES]) {
    let old = *dst;
    let mut out = [0u8; LANES];
    for j in 0..LANES {
        out[j] = old[j].wrapping_add(v.wrapping_sub(old[j]) & m[j] as u8);
    }
    *dst = out;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merges_exactly_the_masked_lanes() {
        let m: [u32; LANES] = core::array::from_fn(|j| if j % 3 == 0 { u32::MAX } else { 0 });
        let mut d: [u32; LANES] = core::array::from_fn(|j| j as u32 * 7 + 1);
        let new: [u32; LANES] = core::array::from_fn(|j| u32::MAX - j as u32);
        merge_u32(&mut d, &new, &m);
        for j in 0..LANES {
            assert_eq!(d[j], if j % 3 == 0 { u32::MAX - j as u32 } else { j as u32 * 7 + 1 });
        }
        let mut f: [f32; LANES] = core::array::from_fn(|j| -(j as f32));
        let nf: [f32; LANES] = core::array::from_fn(|j| if j == 3 { f32::NAN } else { 1e30 * j as f32 });
        merge_f32(&mut f, &nf, &m);
        for j in 0..LANES {
            let want = if j % 3 == 0 { nf[j] } else { -(j as f32) };
            assert_eq!(f[j].to_bits(), want.to_bits());
        }
        let mut b: [u8; LANES] = core::array::from_fn(|j| j as u8);
        merge_u8(&mut b, 200, &m);
        for j in 0..LANES {
            assert_eq!(b[j], if j % 3 == 0 { 200 } else { j as u8 });
        }
    }
}
