//! Shared helpers of the GPU tests: the adapter policy and procedural scenes.

#![allow(dead_code)]

pub mod meshes;
pub mod textured;

use render_wgpu::{GpuError, Renderer, wgpu};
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

/// Renders into caller-owned 8-bit textures (as into a window surface) and reads them back.
pub fn render_into(gpu: &mut Renderer, f: &material::Frame, format: wgpu::TextureFormat) -> Vec<u8> {
    let device = gpu.device().clone();
    let (w, h) = (f.output.width, f.output.height);
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: None,
        size: wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let view = texture.create_view(&Default::default());
    gpu.render_to_view(f, &view, format).expect("render_to_view");
    let row = (w * 4).div_ceil(256) * 256;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * h),
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut enc = device.create_command_encoder(&Default::default());
    enc.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: None },
        },
        wgpu::Extent3d { width: w, height: h, depth_or_array_layers: 1 },
    );
    gpu.queue().submit([enc.finish()]);
    buffer.map_async(wgpu::MapMode::Read, .., |r| r.expect("map"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("poll");
    let data = buffer.get_mapped_range(..).expect("mapped");
    data.chunks(row as usize).flat_map(|r| r[..(w * 4) as usize].to_vec()).collect()
}
