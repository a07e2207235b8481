//! How linear colours become 8-bit pixel values.

/// How the linear result is stored in 8-bit pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Encoding {
    /// Clamped to [0, 1] and sRGB-encoded.
    #[default]
    Srgb,
    /// Clamped to [0, 1] and stored as is (as fixed-function OpenGL does).
    Linear,
}

impl Encoding {
    /// Encodes one linear channel value into 8 bits (NaN encodes as 0).
    pub fn encode(self, linear: f32) -> u8 {
        let c = if linear.is_nan() { 0.0 } else { linear.clamp(0.0, 1.0) };
        let v = match self {
            Encoding::Linear => c,
            Encoding::Srgb => linear_to_srgb(c),
        };
        (v * 255.0 + 0.5) as u8
    }
}

/// The sRGB transfer function (IEC 61966-2-1) of a value in [0, 1].
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.003_130_8 { 12.92 * c } else { 1.055 * c.powf(1.0 / 2.4) - 0.055 }
}
