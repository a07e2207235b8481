//! What a backend renders.

use super::Encoding;

/// What a backend renders: 8-bit RGBA pixels plus the linear colour and the depth they came from.
///
/// `Rendered::default()` is an empty image, ready for a backend's `render_into` to fill.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Rendered {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// RGBA8, row-major from the top-left pixel, encoded as the frame's output asks.
    pub rgba8: Vec<u8>,
    /// Linear RGB colour per pixel (before clamping and encoding), row-major; empty unless
    /// [`Output::extras`](super::Output::extras) asks for it (a backend may fill it anyway).
    pub linear: Vec<[f32; 3]>,
    /// Depth per pixel in [0, 1] (1 where nothing was drawn), row-major; empty unless
    /// [`Output::extras`](super::Output::extras) asks for it (a backend may fill it anyway).
    pub depth: Vec<f32>,
}

impl Rendered {
    /// Encodes linear colours into RGBA8 (alpha 255).
    pub fn from_linear(
        width: u32,
        height: u32,
        linear: Vec<[f32; 3]>,
        depth: Vec<f32>,
        encoding: Encoding,
    ) -> Rendered {
        let mut rgba8 = vec![0; linear.len() * 4];
        crate::Encoder::new(encoding).row(&linear, &mut rgba8);
        Rendered { width, height, rgba8, linear, depth }
    }
}
