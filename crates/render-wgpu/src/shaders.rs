//! The WGSL sources: one lighting function, included into the render and the compute shader.

/// The lighting equation (lighting-math's `shade_point`) and the lights' layouts (uniform window and texels).
pub const LIGHTING_WGSL: &str = include_str!("../shaders/lighting.wgsl");
/// The render pipelines' entry points (flat, Gouraud and Phong), without the lighting function.
pub const RENDER_WGSL: &str = include_str!("../shaders/render.wgsl");
/// The textured draws' entry points, without the lighting function and render.wgsl.
pub const TEXTURED_WGSL: &str = include_str!("../shaders/textured.wgsl");
/// The compute entry point that shades arbitrary points, without the lighting function.
pub const SHADE_WGSL: &str = include_str!("../shaders/shade.wgsl");

/// The light-culling compute pass (per-tile light lists), on its own.
pub const CULL_WGSL: &str = include_str!("../shaders/cull.wgsl");

/// The full render shader: lighting.wgsl followed by render.wgsl.
pub fn render_source() -> String {
    format!("{LIGHTING_WGSL}\n{RENDER_WGSL}")
}

/// The textured draws' shader: lighting.wgsl, render.wgsl and textured.wgsl (a module of its
/// own, so that the untextured pipelines are built from [`render_source`] alone).
pub fn textured_source() -> String {
    format!("{LIGHTING_WGSL}\n{RENDER_WGSL}\n{TEXTURED_WGSL}")
}

/// The full compute shader: lighting.wgsl followed by shade.wgsl.
pub fn shade_source() -> String {
    format!("{LIGHTING_WGSL}\n{SHADE_WGSL}")
}

/// Every shader module the crate builds, by name, with the `.wgsl` files it is made of.
pub fn modules() -> Vec<(&'static str, Vec<&'static str>, String)> {
    vec![
        ("render", vec!["lighting.wgsl", "render.wgsl"], render_source()),
        ("textured", vec!["lighting.wgsl", "render.wgsl", "textured.wgsl"], textured_source()),
        ("shade", vec!["lighting.wgsl", "shade.wgsl"], shade_source()),
        ("cull", vec!["cull.wgsl"], CULL_WGSL.to_string()),
    ]
}

pub(crate) fn module(device: &wgpu::Device, label: &str, source: String) -> wgpu::ShaderModule {
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(label),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}
