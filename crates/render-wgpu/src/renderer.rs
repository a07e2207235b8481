//! The renderer: headless renders with read-back, and renders into a caller's texture view.

use crate::GpuError;
use crate::compute::ShadePass;
use crate::context::{Gpu, instance};
use crate::cull::{CullPass, CullPlan};
use crate::frame_data::{DrawCall, FrameData, FrameSetup};
use crate::layouts::{Layouts, PipelineKey, Pipelines};
use crate::meshes::MeshCache;
use crate::raw::OutputMode;
use crate::targets::{Depth, LINEAR_FORMAT, Offscreen, RGBA8_FORMAT, RGBA8_SRGB_FORMAT, ReadBack};
use crate::textures::TextureCache;
use crate::variant::ShaderVariant;
use glam::Vec3;
use material::frame::linear_to_srgb;
use material::{Encoding, Frame, Rendered, ShadingMode};

/// The wgpu renderer: one device, its pipelines (built once per variant), and the buffers and
/// targets reused from frame to frame.
#[derive(Debug)]
pub struct Renderer {
    pub(crate) gpu: Gpu,
    pub(crate) layouts: Layouts,
    pipelines: Pipelines,
    meshes: MeshCache,
    textures: TextureCache,
    pub(crate) data: FrameData,
    offscreen: Option<Offscreen>,
    view_depth: Option<Depth>,
    pub(crate) shade_pass: Option<ShadePass>,
    last_read_back: u64,
    /// Light culling per tile (on by default) and its pass, built on first use.
    cull_lights: bool,
    cull_pass: Option<CullPass>,
    /// The tiles of the last frame's culling pass (`None`: it ran none).
    last_cull_tiles: Option<(u32, u32)>,
    /// Pipelines specialised to what each frame uses (on by default), or generic.
    specialise: bool,
    last_variants: Vec<ShaderVariant>,
}

/// What [`Renderer::prepare`] leaves for [`Renderer::encode`].
struct Prepared {
    calls: Vec<DrawCall>,
    /// The tiles of the light-culling pass, when this frame culls.
    cull_tiles: Option<(u32, u32)>,
}

impl Renderer {
    /// A headless renderer on the best adapter found (Vulkan, Metal, DX12 or GL; lavapipe on a
    /// machine without a GPU). Fails with [`GpuError::NoAdapter`] when there is none.
    pub fn new() -> Result<Renderer, GpuError> {
        Renderer::from_gpu(Gpu::new(instance(), None, None)?)
    }

    /// A headless renderer whose device has exactly `limits` (which must not exceed the
    /// adapter's), for example `wgpu::Limits::default()` to check a frame against WebGPU's
    /// guaranteed limits.
    pub fn with_limits(limits: wgpu::Limits) -> Result<Renderer, GpuError> {
        Renderer::from_gpu(Gpu::new(instance(), None, Some(limits))?)
    }

    /// A renderer whose adapter can present to `surface`, which must come from `instance`.
    pub fn for_surface(instance: wgpu::Instance, surface: &wgpu::Surface<'_>) -> Result<Renderer, GpuError> {
        Renderer::from_gpu(Gpu::new(instance, Some(surface), None)?)
    }

    /// The instance the renderer's headless constructor uses (create window surfaces from it
    /// and pass both to [`Renderer::for_surface`]).
    pub fn default_instance() -> wgpu::Instance {
        instance()
    }

    fn from_gpu(gpu: Gpu) -> Result<Renderer, GpuError> {
        let layouts = Layouts::new(&gpu.device);
        let pipelines = Pipelines::new(&gpu.device);
        let data = FrameData::new(&gpu.device, &layouts);
        gpu.take_errors()?;
        Ok(Renderer {
            gpu,
            layouts,
            pipelines,
            meshes: MeshCache::default(),
            textures: TextureCache::default(),
            data,
            offscreen: None,
            view_depth: None,
            shade_pass: None,
            last_read_back: 0,
            cull_lights: true,
            cull_pass: None,
            last_cull_tiles: None,
            specialise: true,
            last_variants: Vec::new(),
        })
    }

    /// The adapter's name and backend.
    pub fn adapter_name(&self) -> String {
        self.gpu.adapter_name()
    }

    /// The wgpu adapter.
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.gpu.adapter
    }

    /// The wgpu device.
    pub fn device(&self) -> &wgpu::Device {
        &self.gpu.device
    }

    /// The wgpu queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.gpu.queue
    }

    /// The wgpu instance.
    pub fn instance(&self) -> &wgpu::Instance {
        &self.gpu.instance
    }

    /// Turns the culling of lights per 16×16-pixel tile on (the default) or off, as raster-cpu's
    /// `Renderer::set_light_culling`. Culling leaves out of a tile only ranged lights that
    /// contribute exactly zero to its pixels, so it changes no pixel: off, every Phong pixel
    /// loops every light (a test's way to check exactly that). Flat and Gouraud lighting always
    /// loop every light.
    pub fn set_light_culling(&mut self, on: bool) {
        self.cull_lights = on;
    }

    /// Turns the specialisation of pipelines on (the default) or off. On, each draw's pipeline
    /// is built for what its frame's lights and its material use ([`ShaderVariant::of_frame`],
    /// [`ShaderVariant::for_draw`]): code for light kinds, falloffs, cones and terms that nothing
    /// uses is not compiled in. Off, every draw uses [`ShaderVariant::GENERIC`], which reads all
    /// of it at run time. Both give the same pixels; a variant is built once and kept, and only
    /// a change of light kinds, falloffs, cones, zero colours or options picks another (never a
    /// change of light position, nor of light count except across the uniform window's
    /// [`crate::raw::UNIFORM_LIGHT_CAPACITY`]).
    pub fn set_specialisation(&mut self, on: bool) {
        self.specialise = on;
    }

    /// The shader variants of the last frame's draw calls, in draw order (depth pre-passes
    /// left out).
    pub fn last_variants(&self) -> &[ShaderVariant] {
        &self.last_variants
    }

    /// How many render pipelines have been built so far (each variant once).
    pub fn pipelines_built(&self) -> usize {
        self.pipelines.built()
    }

    /// How many meshes are uploaded.
    pub fn meshes_cached(&self) -> usize {
        self.meshes.len()
    }

    /// How many textures are uploaded (each once, with all its mip levels, while it lives).
    pub fn textures_cached(&self) -> usize {
        self.textures.len()
    }

    /// How many samplers exist (one per distinct `material::texture::Sampler`).
    pub fn samplers_cached(&self) -> usize {
        self.textures.samplers()
    }

    /// Renders `frame` headless and reads back the linear colour and the depth; the 8-bit image
    /// is encoded on the CPU with `material::Encoding`, as raster-cpu does.
    pub fn render(&mut self, frame: &Frame) -> Result<Rendered, GpuError> {
        let mut out = Rendered::default();
        self.render_into(frame, &mut out)?;
        Ok(out)
    }

    /// [`Renderer::render`] into `out`, reusing its buffers (a frame loop's way to render
    /// without allocating new images).
    pub fn render_into(&mut self, frame: &Frame, out: &mut Rendered) -> Result<(), GpuError> {
        self.gpu.check_lost()?;
        self.check_frame(frame)?;
        let (width, height) = (frame.output.width, frame.output.height);
        if self.offscreen.as_ref().is_none_or(|o| o.size != (width, height)) {
            self.offscreen = None;
            self.offscreen = Some(Offscreen::new(&self.gpu.device, width, height));
        }
        let what = read_back(&frame.output);
        let mode = output_mode(what.format, frame.output.encoding);
        let prepared = self.prepare(frame, what.format, mode)?;
        let Some(target) = self.offscreen.as_mut() else {
            return Err(GpuError::Wgpu("no offscreen target".into()));
        };
        target.prepare(&self.gpu.device, what)?;
        let Some(target) = self.offscreen.as_ref() else {
            return Err(GpuError::Wgpu("no offscreen target".into()));
        };
        let Some(view) = target.colour_view(what.format) else {
            return Err(GpuError::Wgpu("no offscreen colour target".into()));
        };
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        let background = clear_color(frame.output.background, mode);
        self.encode(&mut encoder, &prepared, view, &target.depth.view, background);
        target.copy(&mut encoder, what);
        self.gpu.queue.submit([encoder.finish()]);
        self.last_read_back = target.read_into(&self.gpu, what, out)?;
        self.prune();
        (out.width, out.height) = (width, height);
        if what.format == LINEAR_FORMAT {
            out.rgba8.resize(out.linear.len() * 4, 0);
            material::Encoder::new(frame.output.encoding).row(&out.linear, &mut out.rgba8);
        }
        Ok(())
    }

    /// The bytes the last headless render read back from the device (4 a pixel for an
    /// RGBA8-only frame, plus 16 for the linear colour and 4 for the depth when the frame's
    /// `extras` ask for them).
    pub fn last_read_back(&self) -> u64 {
        self.last_read_back
    }

    /// The light lists the last rendered frame's culling pass built, read back from the device
    /// (a diagnostic: it waits for the device); `None` when that frame ran no culling pass
    /// (culling off, no Phong draw, or no light it could leave out).
    pub fn last_tile_lights(&self) -> Result<Option<crate::TileLights>, GpuError> {
        let Some(tiles) = self.last_cull_tiles else { return Ok(None) };
        let counts = crate::cull::read_counts(&self.gpu, self.data.tiles(), tiles)?;
        Ok(Some(crate::TileLights { tiles, counts }))
    }

    /// Renders `frame` into `view` (for example a window surface's texture) of `format`,
    /// `frame.output.width × height` pixels, encoding as `frame.output.encoding` asks (in the
    /// shader for unorm targets, by the hardware for sRGB targets). Submits the work; does not
    /// wait for it.
    pub fn render_to_view(
        &mut self,
        frame: &Frame,
        view: &wgpu::TextureView,
        format: wgpu::TextureFormat,
    ) -> Result<(), GpuError> {
        self.gpu.check_lost()?;
        self.check_frame(frame)?;
        let mode = output_mode(format, frame.output.encoding);
        let size = (frame.output.width, frame.output.height);
        if self.view_depth.as_ref().is_none_or(|d| d.size != size) {
            self.view_depth = Some(Depth::new(&self.gpu.device, size.0, size.1, false));
        }
        let prepared = self.prepare(frame, format, mode)?;
        let Some(depth) = self.view_depth.as_ref() else {
            return Err(GpuError::Wgpu("no depth target".into()));
        };
        let mut encoder = self.gpu.device.create_command_encoder(&Default::default());
        self.encode(&mut encoder, &prepared, view, &depth.view, clear_color(frame.output.background, mode));
        self.gpu.queue.submit([encoder.finish()]);
        self.prune();
        self.gpu.take_errors()
    }

    /// Drops the device copies of meshes and textures that no longer exist.
    fn prune(&mut self) {
        self.meshes.prune();
        self.textures.prune();
    }

    fn check_frame(&self, frame: &Frame) -> Result<(), GpuError> {
        let (w, h) = (frame.output.width, frame.output.height);
        // kappa's limits first (the same for every backend), then the device's.
        frame.output.validate().map_err(|e| GpuError::Frame(e.to_string()))?;
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        for (what, v) in [("output width (pixels)", w), ("output height (pixels)", h)] {
            if v > max {
                return Err(GpuError::LimitExceeded { what, needed: v.into(), allowed: max.into() });
            }
        }
        check_camera(&frame.camera)
    }

    /// Uploads everything `frame` needs and builds missing pipelines.
    fn prepare(&mut self, frame: &Frame, format: wgpu::TextureFormat, mode: OutputMode) -> Result<Prepared, GpuError> {
        let (device, queue) = (&self.gpu.device, &self.gpu.queue);
        // Only frames with Phong draws shade per pixel, the only path that reads tile lists.
        let per_pixel = frame.draws.iter().any(|d| d.shading == ShadingMode::Phong);
        let plan: Option<CullPlan> =
            if self.cull_lights && per_pixel { crate::cull::plan(frame, &device.limits(), &self.meshes) } else { None };
        let tiles_x = plan.as_ref().map_or(0, |p| p.tiles.0);
        let how = FrameSetup { mode, tiles_x, specialised: self.specialise };
        let used = self.data.write_frame(device, queue, &self.layouts, frame, how)?;
        let lighting = self.specialise.then_some(used);
        if let Some(plan) = &plan {
            self.data.ensure_tiles(device, &self.layouts, plan.tile_count());
            self.cull_pass.get_or_insert_with(|| CullPass::new(device)).write(device, queue, plan)?;
        }
        let calls = self.data.write_draws(
            device,
            queue,
            &self.layouts,
            &mut self.meshes,
            &mut self.textures,
            frame,
            format,
            lighting,
        )?;
        for call in &calls {
            self.pipelines.ensure(device, &self.layouts, call.key);
            match call.key.mode {
                ShadingMode::Phong => self.pipelines.ensure(device, &self.layouts, depth_key(call.key)),
                ShadingMode::Flat => {
                    self.pipelines.ensure_flat(device, &self.layouts, call.key.textured, call.key.variant)
                }
                ShadingMode::Gouraud => {}
            }
        }
        self.gpu.take_errors()?;
        self.last_variants.clear();
        self.last_variants.extend(calls.iter().map(|c| c.key.variant));
        self.last_cull_tiles = plan.as_ref().map(|p| p.tiles);
        Ok(Prepared { calls, cull_tiles: plan.map(|p| p.tiles) })
    }

    fn encode(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        prepared: &Prepared,
        color: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        background: wgpu::Color,
    ) {
        let calls = &prepared.calls;
        self.light_flat_triangles(encoder, calls);
        let clear = (
            wgpu::Operations { load: wgpu::LoadOp::Clear(background), store: wgpu::StoreOp::Store },
            wgpu::Operations { load: wgpu::LoadOp::Clear(1.0), store: wgpu::StoreOp::Store },
        );
        let mut pass = self.begin_pass(encoder, color, depth, clear);
        // Depth of the Phong draws first, so that their pixels are shaded once. It pays on
        // lavapipe even for one convex mesh and one light (phong-sphere-3k-1pt: 85 ms a frame
        // with it, 123 ms without; phong-bunny-70k-8pt: 850 against 990 ms).
        let mut plain_group_3 = true;
        for call in calls.iter().filter(|c| c.key.mode == ShadingMode::Phong) {
            self.draw_call(&mut pass, call, depth_key(call.key), &mut plain_group_3);
        }
        // With light culling, the pre-pass is a render pass of its own: the culling pass then
        // cuts each tile's list to the depths it left, and a second render pass shades.
        if let Some((tiles, cull)) = prepared.cull_tiles.zip(self.cull_pass.as_ref()) {
            drop(pass);
            cull.encode(&self.gpu.device, encoder, tiles, self.data.tiles(), depth);
            let load = (
                wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
                wgpu::Operations { load: wgpu::LoadOp::Load, store: wgpu::StoreOp::Store },
            );
            pass = self.begin_pass(encoder, color, depth, load);
            plain_group_3 = true;
        }
        for call in calls {
            self.draw_call(&mut pass, call, call.key, &mut plain_group_3);
        }
    }

    /// A render pass into `color` and `depth` with the frame's bind groups set.
    fn begin_pass<'e>(
        &self,
        encoder: &'e mut wgpu::CommandEncoder,
        color: &wgpu::TextureView,
        depth: &wgpu::TextureView,
        (colour_ops, depth_ops): (wgpu::Operations<wgpu::Color>, wgpu::Operations<f32>),
    ) -> wgpu::RenderPass<'e> {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("kappa frame"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: color,
                depth_slice: None,
                resolve_target: None,
                ops: colour_ops,
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: depth,
                depth_ops: Some(depth_ops),
                stencil_ops: None,
            }),
            ..Default::default()
        });
        pass.set_bind_group(0, &self.data.frame_group, &[]);
        pass.set_bind_group(3, &self.data.flat_read_group, &[]);
        pass
    }

    /// The compute pass that lights every flat triangle once, before the render pass.
    /// Textured flat triangles keep their terms apart (`cs_flat_tex`); both pipelines share a
    /// layout.
    fn light_flat_triangles(&self, encoder: &mut wgpu::CommandEncoder, calls: &[DrawCall]) {
        let mut flat = calls.iter().filter(|c| c.key.mode == ShadingMode::Flat).peekable();
        if flat.peek().is_none() {
            return;
        }
        let mut pass = encoder
            .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("kappa flat"), timestamp_writes: None });
        pass.set_bind_group(0, &self.data.frame_group, &[]);
        pass.set_bind_group(3, &self.data.flat_write_group, &[]);
        let mut bound = None;
        for call in flat {
            let Some(mesh) = self.meshes.get(&call.mesh).and_then(|m| m.parts.get(call.part)) else { continue };
            let Some(pipeline) = self.pipelines.flat(call.key.textured, call.key.variant) else { continue };
            if bound != Some((call.key.textured, call.key.variant)) {
                pass.set_pipeline(pipeline);
                bound = Some((call.key.textured, call.key.variant));
            }
            pass.set_bind_group(1, &self.data.draw_group, &[call.offset]);
            pass.set_bind_group(2, &mesh.bind_group, &[]);
            pass.dispatch_workgroups(call.flat_groups.0, call.flat_groups.1, 1);
        }
    }

    /// Draws one call with the pipeline of `key`. `plain_group_3` tracks whether group 3 holds
    /// the untextured pipelines' flat colours (textured calls bind their textures there).
    fn draw_call(&self, pass: &mut wgpu::RenderPass<'_>, call: &DrawCall, key: PipelineKey, plain_group_3: &mut bool) {
        let mesh = self.meshes.get(&call.mesh).and_then(|m| m.parts.get(call.part));
        let (Some(pipeline), Some(mesh)) = (self.pipelines.get(&key), mesh) else {
            return;
        };
        match &call.textured {
            Some(t) => {
                let (Some(draws), Some(textured_mesh)) = (self.data.textured_group(), mesh.textured.as_ref()) else {
                    return;
                };
                pass.set_pipeline(pipeline);
                pass.set_bind_group(1, draws, &[call.offset, t.params_offset]);
                pass.set_bind_group(2, &textured_mesh.bind_group, &[]);
                pass.set_bind_group(3, &t.material, &[]);
                *plain_group_3 = false;
            }
            None => {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(1, &self.data.draw_group, &[call.offset]);
                pass.set_bind_group(2, &mesh.bind_group, &[]);
                if !*plain_group_3 {
                    pass.set_bind_group(3, &self.data.flat_read_group, &[]);
                    *plain_group_3 = true;
                }
            }
        }
        if key.mode == ShadingMode::Flat {
            pass.draw(0..call.vertex_count, 0..1);
        } else {
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_index_buffer(mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..call.vertex_count, 0, 0..1);
        }
    }
}

/// What a headless render of `output` renders into and reads back: the float target only when
/// the linear colour is asked for (the image is then encoded from it on the CPU, as raster-cpu
/// encodes), else an 8-bit target the shader or the hardware encodes into, read back as the
/// image itself; the depth only when asked for.
fn read_back(output: &material::Output) -> ReadBack {
    let format = match (output.extras.linear, output.encoding) {
        (true, _) => LINEAR_FORMAT,
        (false, Encoding::Srgb) => RGBA8_SRGB_FORMAT,
        (false, Encoding::Linear) => RGBA8_FORMAT,
    };
    ReadBack { format, depth: output.extras.depth }
}

/// The depth pre-pass variant of a Phong pipeline key.
fn depth_key(key: PipelineKey) -> PipelineKey {
    PipelineKey { depth_only: true, variant: ShaderVariant::GENERIC, ..key }
}

/// The camera must give a finite projection.
fn check_camera(c: &material::Camera) -> Result<(), GpuError> {
    c.validate().map_err(|e| GpuError::Frame(e.to_string()))
}

/// How the shader must write colours into a target of `format` for `encoding`.
pub(crate) fn output_mode(format: wgpu::TextureFormat, encoding: Encoding) -> OutputMode {
    match (format.is_srgb(), encoding) {
        (_, _) if format == LINEAR_FORMAT => OutputMode::Raw,
        (true, Encoding::Srgb) => OutputMode::Clamp,
        (true, Encoding::Linear) => OutputMode::ClampDecode,
        (false, Encoding::Srgb) => OutputMode::Srgb,
        (false, Encoding::Linear) => OutputMode::Clamp,
    }
}

/// The clear value that, written through `mode`, stores the background as the shader would.
fn clear_color(bg: Vec3, mode: OutputMode) -> wgpu::Color {
    let clamp = |c: f32| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    let f = |c: f32| -> f64 {
        match mode {
            OutputMode::Raw => c as f64,
            OutputMode::Clamp => clamp(c) as f64,
            OutputMode::Srgb => linear_to_srgb(clamp(c)) as f64,
            OutputMode::ClampDecode => srgb_to_linear(clamp(c)) as f64,
        }
    };
    wgpu::Color { r: f(bg.x), g: f(bg.y), b: f(bg.z), a: 1.0 }
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_modes() {
        use wgpu::TextureFormat as F;
        assert_eq!(output_mode(F::Rgba32Float, Encoding::Srgb), OutputMode::Raw);
        assert_eq!(output_mode(F::Bgra8UnormSrgb, Encoding::Srgb), OutputMode::Clamp);
        assert_eq!(output_mode(F::Bgra8Unorm, Encoding::Srgb), OutputMode::Srgb);
        assert_eq!(output_mode(F::Bgra8Unorm, Encoding::Linear), OutputMode::Clamp);
        assert_eq!(output_mode(F::Rgba8UnormSrgb, Encoding::Linear), OutputMode::ClampDecode);
    }

    #[test]
    fn srgb_round_trip() {
        for c in [0.0, 0.001, 0.2, 0.5, 1.0] {
            assert!((srgb_to_linear(linear_to_srgb(c)) - c).abs() < 1e-5);
        }
    }
}
