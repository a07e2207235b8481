//! The output image: size, background, encoding, the extra buffers, and the size limits every
//! backend, the scene-file parser and the command line share.

use super::Encoding;
use glam::Vec3;

/// The largest image side, in pixels, that kappa renders (every backend, the scene file and
/// the command line).
pub const MAX_IMAGE_SIDE: u32 = 16384;
/// The largest image, in pixels (2²⁶: 8192×8192), that kappa renders.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 26;

/// Why an output size cannot be rendered.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OutputError {
    /// A side is zero.
    #[error("output size {width}x{height} is empty")]
    Empty {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// A side or the pixel count is above the limits.
    #[error(
        "output size {width}x{height} is too large: at most {MAX_IMAGE_SIDE} pixels per side and {MAX_IMAGE_PIXELS} pixels in all"
    )]
    TooLarge {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
}

/// The buffers a backend fills besides RGBA8 (which it always fills). Each costs memory
/// traffic on every frame, so none is produced unless asked for.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Extras {
    /// Fill [`Rendered::linear`](super::Rendered::linear) (the linear colour before clamping and encoding).
    pub linear: bool,
    /// Fill [`Rendered::depth`](super::Rendered::depth).
    pub depth: bool,
}

impl Extras {
    /// No extra buffer: RGBA8 only.
    pub const NONE: Extras = Extras { linear: false, depth: false };
    /// Linear colour and depth.
    pub const ALL: Extras = Extras { linear: true, depth: true };
}

/// The output image's size, background and encoding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// Width in pixels (≥ 1).
    pub width: u32,
    /// Height in pixels (≥ 1).
    pub height: u32,
    /// Linear colour of pixels no triangle covers.
    pub background: Vec3,
    /// How linear colours become 8-bit values.
    pub encoding: Encoding,
    /// The buffers filled besides RGBA8 (none by default).
    pub extras: Extras,
}

impl Default for Output {
    /// The scene-file defaults: 640×480, black, sRGB, RGBA8 only.
    fn default() -> Self {
        Output { width: 640, height: 480, background: Vec3::ZERO, encoding: Encoding::Srgb, extras: Extras::NONE }
    }
}

impl Output {
    /// Checks the size against [`MAX_IMAGE_SIDE`] and [`MAX_IMAGE_PIXELS`].
    pub fn validate(&self) -> Result<(), OutputError> {
        let (width, height) = (self.width, self.height);
        if width == 0 || height == 0 {
            return Err(OutputError::Empty { width, height });
        }
        if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE || width as u64 * height as u64 > MAX_IMAGE_PIXELS {
            return Err(OutputError::TooLarge { width, height });
        }
        Ok(())
    }

    /// width / height.
    pub fn aspect(&self) -> f32 {
        self.width.max(1) as f32 / self.height.max(1) as f32
    }
}
