//! Samplers: wrap modes, filters and mip level selection, as the Vulkan specification defines
//! them (chapter "Image Operations", texel filtering and LOD selection).

use super::Texture;
use glam::{Vec2, Vec4};

/// What a coordinate outside [0, 1) reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// The texture tiles: texel `i mod size` (glTF's default).
    #[default]
    Repeat,
    /// The edge texel repeats: `clamp(i, 0, size − 1)`.
    ClampToEdge,
    /// Every other copy is mirrored: `m = i mod 2·size`, then `m` or `2·size − 1 − m`.
    MirroredRepeat,
}

impl Wrap {
    /// The texel index that integer coordinate `i` reads in a level of `size` texels.
    #[inline]
    pub fn apply(self, i: i64, size: u32) -> u32 {
        let n = size as i64;
        if (0..n).contains(&i) {
            return i as u32; // every mode reads a texel inside the level as it is
        }
        if size.is_power_of_two() && self != Wrap::ClampToEdge {
            // `rem_euclid` by a power of two is a mask (two's complement), without a division.
            let m = i & (2 * n - 1);
            let mirrored = if m < n { m } else { 2 * n - 1 - m };
            return if self == Wrap::Repeat { m & (n - 1) } else { mirrored } as u32;
        }
        let t = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::ClampToEdge => i.clamp(0, n - 1),
            Wrap::MirroredRepeat => {
                let m = i.rem_euclid(2 * n);
                if m < n { m } else { 2 * n - 1 - m }
            }
        };
        t as u32
    }
}

/// A texel filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The texel the coordinate falls in: `⌊u · size⌋`.
    Nearest,
    /// The bilinear blend of the four texels around `u · size − ½`.
    #[default]
    Linear,
}

/// How a texture is read: wrap per axis, the magnification and minification filters, and the
/// filter between mip levels (`None`: level 0 only).
///
/// The default is what kappa uses where a glTF file leaves filters undefined: repeat, linear,
/// and trilinear (linear between mip levels).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampler {
    /// Wrap along u.
    pub wrap_u: Wrap,
    /// Wrap along v.
    pub wrap_v: Wrap,
    /// The filter when the texture is magnified (λ ≤ 0).
    pub mag: Filter,
    /// The filter when it is minified (λ > 0).
    pub min: Filter,
    /// The filter between mip levels when minified; `None` reads level 0 only.
    pub mipmap: Option<Filter>,
}

impl Default for Sampler {
    fn default() -> Self {
        Sampler {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmap: Some(Filter::Linear),
        }
    }
}

/// The level of detail λ = log2 ρ of a sample whose texture coordinates change by `duv_dx` and
/// `duv_dy` per pixel, for a texture of level-0 size `size` (texels):
/// ρ = max(|∂(u,v)/∂x ⊙ size|, |∂(u,v)/∂y ⊙ size|) (the Vulkan specification's isotropic
/// scale factor). Returns `−∞` for ρ = 0 and `+∞` for non-finite derivatives are read as 0.
#[inline]
pub fn level_of_detail(duv_dx: Vec2, duv_dy: Vec2, size: Vec2) -> f32 {
    let fin = |v: Vec2| if v.is_finite() { v } else { Vec2::ZERO };
    let rho = (fin(duv_dx) * size).length().max((fin(duv_dy) * size).length());
    rho.log2()
}

impl Sampler {
    /// Samples `tex` at `uv` with level of detail `lod` ([`level_of_detail`]): linear RGB
    /// (decoded per texel before filtering) and alpha. Non-finite coordinates read as 0, and
    /// a NaN `lod` as 0.
    pub fn sample(&self, tex: &Texture, uv: Vec2, lod: f32) -> Vec4 {
        let uv = Vec2::new(if uv.x.is_finite() { uv.x } else { 0.0 }, if uv.y.is_finite() { uv.y } else { 0.0 });
        let lod = if lod.is_nan() { 0.0 } else { lod };
        let last = (tex.level_count() - 1) as f32;
        if lod <= 0.0 {
            return self.filter(tex, 0, uv, self.mag);
        }
        match self.mipmap {
            None => self.filter(tex, 0, uv, self.min),
            Some(Filter::Nearest) => {
                // d = ⌈λ + ½⌉ − 1, clamped to the chain.
                let d = ((lod + 0.5).ceil() - 1.0).clamp(0.0, last);
                self.filter(tex, d as usize, uv, self.min)
            }
            Some(Filter::Linear) => {
                let l = lod.min(last);
                let d = l.floor();
                let (lo, frac) = (d as usize, l - d);
                let a = self.filter(tex, lo, uv, self.min);
                if frac == 0.0 {
                    return a;
                }
                let b = self.filter(tex, lo + 1, uv, self.min);
                a + (b - a) * frac
            }
        }
    }

    /// One level, filtered.
    #[inline]
    fn filter(&self, tex: &Texture, level: usize, uv: Vec2, filter: Filter) -> Vec4 {
        let l = &tex.levels()[level];
        let (w, h) = (l.width, l.height);
        let (u, v) = (uv.x as f64 * w as f64, uv.y as f64 * h as f64);
        match filter {
            Filter::Nearest => {
                let x = self.wrap_u.apply(u.floor() as i64, w);
                let y = self.wrap_v.apply(v.floor() as i64, h);
                tex.texel(level, x, y)
            }
            Filter::Linear => {
                let (u, v) = (u - 0.5, v - 0.5);
                let (i0, j0) = (u.floor(), v.floor());
                let (a, b) = ((u - i0) as f32, (v - j0) as f32);
                let (i0, j0) = (i0 as i64, j0 as i64);
                let (x0, x1) = (self.wrap_u.apply(i0, w), self.wrap_u.apply(i0 + 1, w));
                let (y0, y1) = (self.wrap_v.apply(j0, h), self.wrap_v.apply(j0 + 1, h));
                let top = tex.texel(level, x0, y0).lerp(tex.texel(level, x1, y0), a);
                let bottom = tex.texel(level, x0, y1).lerp(tex.texel(level, x1, y1), a);
                top.lerp(bottom, b)
            }
        }
    }
}
