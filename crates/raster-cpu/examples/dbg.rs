#[path = "../tests/common/mod.rs"]
mod common;
use material::ShadingMode;
use raster_cpu::{Renderer, render_reference};
fn main() {
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        let frame = common::scene(320, 240, mode, common::light("mixed"));
        let a = Renderer::new().render(&frame).unwrap();
        let b = render_reference(&frame).unwrap();
        let m = a.linear.iter().zip(&b.linear).map(|(x, y)| (0..3).map(|c| (x[c] - y[c]).abs()).fold(0.0f32, f32::max)).fold(0.0, f32::max);
        let nz = a.linear.iter().zip(&b.linear).filter(|(x, y)| x != y).count();
        println!("{mode:?}: max diff {m:e}, {nz} pixels differ");
    }
}
