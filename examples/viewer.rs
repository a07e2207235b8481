//! Placeholder: the interactive wgpu viewer (filled in by the render-wgpu work).
fn main() {}
