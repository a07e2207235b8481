//! The facade's error.

use std::path::PathBuf;

/// Everything that can go wrong between a scene file and a PNG.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scene or model could not be loaded.
    #[error(transparent)]
    Load(#[from] scene::LoadError),
    /// The CPU backend refused the frame.
    #[cfg(feature = "cpu")]
    #[error("cpu backend: {0}")]
    Cpu(#[from] raster_cpu::RasterError),
    /// The wgpu backend failed.
    #[cfg(feature = "wgpu")]
    #[error("wgpu backend: {0}")]
    Gpu(#[from] render_wgpu::GpuError),
    /// The requested backend is not available (not compiled in, or no adapter).
    #[error("{0}")]
    Backend(String),
    /// The window could not be opened or drawn into.
    #[cfg(feature = "window")]
    #[error("window: {0}")]
    Window(String),
    /// The image could not be written.
    #[error("cannot write `{}`: {reason}", path.display())]
    Write {
        /// The output path.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}
