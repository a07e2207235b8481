//! Shared helpers of the GPU tests: the adapter policy and procedural scenes.

#![allow(dead_code)]

pub mod meshes;
pub mod textured;

use render_wgpu::{GpuError, Renderer};
use std::io::Write;

/// Prints past the test harness's output capture, so that a skip is always visible.
pub fn say(message: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{message}");
}

/// The renderer, or `None` (with the reason printed) when this machine has no adapter.
/// With `KAPPA_REQUIRE_GPU=1` a missing adapter is a failure instead of a skip.
pub fn gpu(test: &str) -> Option<Renderer> {
    match Renderer::new() {
        Ok(r) => {
            say(&format!("{test}: running on {}", r.adapter_name()));
            Some(r)
        }
        Err(e) => {
            let required = std::env::var("KAPPA_REQUIRE_GPU").is_ok_and(|v| v == "1");
            if required {
                panic!("{test}: KAPPA_REQUIRE_GPU=1 but no GPU renderer: {e}");
            }
            match e {
                GpuError::NoAdapter(_) | GpuError::Device(_) => {
                    say(&format!("{test}: SKIPPED, no GPU adapter (set KAPPA_REQUIRE_GPU=1 to fail instead): {e}"));
                    None
                }
                other => panic!("{test}: renderer creation failed: {other}"),
            }
        }
    }
}
