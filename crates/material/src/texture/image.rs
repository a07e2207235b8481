//! A decoded texture and its mip chain.

use glam::Vec4;
use std::sync::LazyLock;

/// The largest texture side kappa takes (wgpu's default `max_texture_dimension_2d`).
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// How a texture's colour channels are stored.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// sRGB-encoded colour (base colour and emissive textures): decoded to linear per texel.
    #[default]
    Srgb,
    /// Plain values in [0, 1] (normal maps).
    Linear,
}

/// Why a texture cannot be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TextureError {
    /// A side is 0 or above [`MAX_TEXTURE_SIDE`].
    #[error("texture is {width}×{height} texels: each side must be 1 to {MAX_TEXTURE_SIDE}")]
    Size {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
    },
    /// The texel data's length is not `4 · width · height`.
    #[error("texture of {width}×{height} texels needs {} bytes of RGBA8, found {found}", 4 * *width as u64 * *height as u64)]
    Length {
        /// Width in texels.
        width: u32,
        /// Height in texels.
        height: u32,
        /// Bytes given.
        found: usize,
    },
    /// An explicit mip level ([`Texture::from_levels`]) is not the halving of the one before
    /// it (each side `max(1, ⌊side / 2⌋)`), or holds the wrong number of bytes.
    #[error(
        "mip level {level} is {width}×{height} texels with {found} bytes: expected {expected_width}×{expected_height} texels of RGBA8"
    )]
    Level {
        /// The level at fault (0 is the image).
        level: usize,
        /// Its width in texels.
        width: u32,
        /// Its height in texels.
        height: u32,
        /// Its bytes.
        found: usize,
        /// The width it must have.
        expected_width: u32,
        /// The height it must have.
        expected_height: u32,
    },
    /// Explicit mip levels that stop before the 1×1 level, or go on after it.
    #[error("texture of {width}×{height} texels needs {expected} mip levels, found {found}")]
    LevelCount {
        /// Level 0's width.
        width: u32,
        /// Level 0's height.
        height: u32,
        /// The levels of a full chain (`1 + ⌊log2(max(width, height))⌋`).
        expected: usize,
        /// The levels given.
        found: usize,
    },
}

/// One mip level: RGBA8 texels, row by row from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Level {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `4 · width · height` bytes: R, G, B, A per texel.
    pub rgba8: Vec<u8>,
}

/// A texture: RGBA8 texels in a colour space, with its full mip chain (level 0 the image).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Texture {
    color_space: ColorSpace,
    levels: Vec<Level>,
}

static SRGB_TO_LINEAR: LazyLock<[f32; 256]> = LazyLock::new(|| {
    let mut t = [0.0; 256];
    for (i, v) in t.iter_mut().enumerate() {
        *v = srgb_to_linear(i as f32 / 255.0);
    }
    t
});

/// The sRGB decoding function (IEC 61966-2-1) of a value in [0, 1].
pub fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.040_45 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

impl Texture {
    /// A texture from RGBA8 texels (row by row from the top); its mip chain is made here.
    pub fn from_rgba8(
        width: u32,
        height: u32,
        rgba8: Vec<u8>,
        color_space: ColorSpace,
    ) -> Result<Texture, TextureError> {
        if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
            return Err(TextureError::Size { width, height });
        }
        if rgba8.len() as u64 != 4 * width as u64 * height as u64 {
            return Err(TextureError::Length { width, height, found: rgba8.len() });
        }
        let mut levels = vec![Level { width, height, rgba8 }];
        while let Some(last) = levels.last()
            && (last.width > 1 || last.height > 1)
        {
            let next = downsample(last, color_space);
            levels.push(next);
        }
        Ok(Texture { color_space, levels })
    }

    /// A texture from explicit mip levels, level 0 first (for example a chain made by another
    /// tool, or levels painted apart to test mip selection). Each level must be the halving of
    /// the one before it (each side `max(1, ⌊side / 2⌋)`) with `4 · width · height` bytes, and
    /// the chain must be full, down to 1×1.
    ///
    /// ```
    /// use material::texture::{ColorSpace, Level, Texture, TextureError};
    /// let level = |w: u32, h: u32, v: u8| Level { width: w, height: h, rgba8: vec![v; (4 * w * h) as usize] };
    /// let t = Texture::from_levels(vec![level(4, 2, 0), level(2, 1, 100), level(1, 1, 200)], ColorSpace::Linear).unwrap();
    /// assert_eq!(t.levels()[1].rgba8[0], 100);
    /// let short = Texture::from_levels(vec![level(4, 2, 0), level(2, 1, 100)], ColorSpace::Linear);
    /// assert!(matches!(short, Err(TextureError::LevelCount { expected: 3, found: 2, .. })));
    /// ```
    pub fn from_levels(levels: Vec<Level>, color_space: ColorSpace) -> Result<Texture, TextureError> {
        let Some(first) = levels.first() else { return Err(TextureError::Size { width: 0, height: 0 }) };
        let (width, height) = (first.width, first.height);
        if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
            return Err(TextureError::Size { width, height });
        }
        let expected = 1 + width.max(height).ilog2() as usize;
        if levels.len() != expected {
            return Err(TextureError::LevelCount { width, height, expected, found: levels.len() });
        }
        let (mut w, mut h) = (width, height);
        for (i, l) in levels.iter().enumerate() {
            if l.width != w || l.height != h || l.rgba8.len() as u64 != 4 * w as u64 * h as u64 {
                return Err(TextureError::Level {
                    level: i,
                    width: l.width,
                    height: l.height,
                    found: l.rgba8.len(),
                    expected_width: w,
                    expected_height: h,
                });
            }
            (w, h) = ((w / 2).max(1), (h / 2).max(1));
        }
        Ok(Texture { color_space, levels })
    }

    /// A 1×1 texture of one colour.
    pub fn solid(rgba8: [u8; 4], color_space: ColorSpace) -> Texture {
        Texture { color_space, levels: vec![Level { width: 1, height: 1, rgba8: rgba8.to_vec() }] }
    }

    /// Level 0's width in texels.
    pub fn width(&self) -> u32 {
        self.levels[0].width
    }
    /// Level 0's height in texels.
    pub fn height(&self) -> u32 {
        self.levels[0].height
    }
    /// How the colour channels are stored.
    pub fn color_space(&self) -> ColorSpace {
        self.color_space
    }
    /// The number of mip levels (`1 + ⌊log2(max(width, height))⌋`).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }
    /// The mip levels, level 0 first.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }
    /// The bytes held (every level).
    pub fn byte_size(&self) -> usize {
        self.levels.iter().map(|l| l.rgba8.len()).sum()
    }

    /// Texel (x, y) of `level`, decoded: linear RGB and alpha. `x`, `y` and `level` must be in
    /// range (the sampler wraps them first).
    #[inline]
    pub fn texel(&self, level: usize, x: u32, y: u32) -> Vec4 {
        self.levels[level].texel(self.color_space, x, y)
    }
}

impl Level {
    /// Texel (x, y), decoded from `space`: linear RGB and alpha (in range, or this panics).
    #[inline]
    fn texel(&self, space: ColorSpace, x: u32, y: u32) -> Vec4 {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        let p = &self.rgba8[i..i + 4];
        let a = p[3] as f32 / 255.0;
        match space {
            ColorSpace::Srgb => {
                let t = &*SRGB_TO_LINEAR;
                Vec4::new(t[p[0] as usize], t[p[1] as usize], t[p[2] as usize], a)
            }
            ColorSpace::Linear => Vec4::new(p[0] as f32 / 255.0, p[1] as f32 / 255.0, p[2] as f32 / 255.0, a),
        }
    }
}

/// The next mip level: each texel the linear-space box average of the (up to) 2×2 under it.
fn downsample(src: &Level, space: ColorSpace) -> Level {
    let (w, h) = ((src.width / 2).max(1), (src.height / 2).max(1));
    let mut rgba8 = Vec::with_capacity(4 * w as usize * h as usize);
    for y in 0..h {
        for x in 0..w {
            let (x0, y0) = (2 * x, 2 * y);
            let xs = [x0, (x0 + 1).min(src.width - 1)];
            let ys = [y0, (y0 + 1).min(src.height - 1)];
            let mut sum = Vec4::ZERO;
            let mut n = 0.0;
            for (j, &sy) in ys.iter().enumerate() {
                for (i, &sx) in xs.iter().enumerate() {
                    if (i == 1 && xs[1] == xs[0]) || (j == 1 && ys[1] == ys[0]) {
                        continue;
                    }
                    sum += src.texel(space, sx, sy);
                    n += 1.0;
                }
            }
            let avg = sum / n;
            let enc = |c: f32| match space {
                ColorSpace::Srgb => to_u8(crate::frame::linear_to_srgb(c.clamp(0.0, 1.0))),
                ColorSpace::Linear => to_u8(c),
            };
            rgba8.extend([enc(avg.x), enc(avg.y), enc(avg.z), to_u8(avg.w)]);
        }
    }
    Level { width: w, height: h, rgba8 }
}
