//! Why a frame cannot be rendered.

/// Why a frame cannot be rendered. Malformed meshes are not errors: they are skipped and
/// counted in [`crate::stats::RenderStats::draws_skipped`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RasterError {
    /// The output size is empty or above kappa's limits ([`material::MAX_IMAGE_SIDE`],
    /// [`material::MAX_IMAGE_PIXELS`]).
    #[error(transparent)]
    Output(#[from] material::OutputError),
    /// The camera cannot build a projection.
    #[error("camera {field}: {reason}")]
    Camera {
        /// The camera field at fault (`near`, `far`, `fov_y_deg`, `eye`, …).
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
}
