//! Why a frame cannot be rendered.

/// Why a frame cannot be rendered. Malformed meshes are not errors: they are skipped and
/// counted in [`crate::RenderStats::draws_skipped`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RasterError {
    /// The output image has no pixels.
    #[error("output size {width}x{height} is empty: width and height must be at least 1")]
    EmptyImage {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
    },
    /// The output image is larger than the rasterizer supports.
    #[error(
        "output size {width}x{height} is too large: at most {max_side} pixels per side and {max_pixels} pixels in all"
    )]
    TooLarge {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The largest supported side ([`crate::MAX_SIDE`]).
        max_side: u32,
        /// The largest supported pixel count ([`crate::MAX_PIXELS`]).
        max_pixels: u64,
    },
    /// The camera cannot build a projection.
    #[error("camera {field}: {reason}")]
    Camera {
        /// The camera field at fault (`near`, `far`, `fov_y_deg`, `eye`, …).
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
}
