//! Why the GPU backend cannot render.

/// Why the GPU backend cannot render. Nothing in this crate panics on a frame; every failure of
/// wgpu (validation, out of memory, a lost device) is turned into one of these.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GpuError {
    /// No adapter (GPU, or software Vulkan such as lavapipe) could be found.
    #[error("no GPU adapter found: {0}")]
    NoAdapter(String),
    /// The adapter exists but a device could not be created from it, or it lacks a capability.
    #[error("cannot create a GPU device: {0}")]
    Device(String),
    /// The frame needs more than the device allows.
    #[error("GPU limit exceeded: {what} needs {needed}, the device allows at most {allowed}")]
    LimitExceeded {
        /// What exceeds the limit (for example "output width (pixels)").
        what: &'static str,
        /// What the frame needs.
        needed: u64,
        /// The device's limit.
        allowed: u64,
    },
    /// The device was lost (driver reset, device destroyed); a new [`crate::Renderer`] is needed.
    #[error("GPU device lost: {0}")]
    DeviceLost(String),
    /// The frame cannot be drawn (empty image, unusable camera).
    #[error("invalid frame: {0}")]
    Frame(String),
    /// wgpu reported an error (validation, out of memory, internal), or a read-back failed.
    #[error("GPU error: {0}")]
    Wgpu(String),
    /// The window surface cannot be used.
    #[error("window surface error: {0}")]
    Surface(String),
}
