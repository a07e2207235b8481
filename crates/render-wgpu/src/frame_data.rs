//! Per-frame GPU data: the frame uniform, the lights (uniform window and texels) and the per-draw
//! uniforms.

use crate::GpuError;
use crate::cull::TILE_STRIDE;
use crate::meshes::storage_limit;

/// The tile lists are written by the culling pass and read by the shading pass, and copied out
/// only by [`crate::Renderer::last_tile_lights`].
const TILES_USAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE.union(wgpu::BufferUsages::COPY_SRC);
use crate::layouts::{Layouts, PipelineKey};
use crate::light_texels::LightTexels;
use crate::meshes::{MeshCache, check_storage};
use crate::raw::{
    DrawRaw, FrameRaw, LIGHT_RAW_SIZE, LightRaw, OutputMode, ShadingRaw, TexturesRaw, UNIFORM_LIGHT_CAPACITY, to_raw,
    uses_normal_map,
};
use crate::targets::align_up;
use crate::texture_params::TextureParams;
use crate::textures::{TextureCache, Variant, drawable, variant};
use crate::variant::ShaderVariant;
use lighting_math::Light;
use material::{EyeSpace, Frame, ShadingMode};

/// One draw call of a frame.
#[derive(Debug)]
pub(crate) struct DrawCall {
    pub key: PipelineKey,
    pub mesh: std::sync::Arc<material::Mesh>,
    /// Which part of the mesh (see `meshes`): large meshes are drawn in several parts.
    pub part: usize,
    /// The dynamic offset of the draw's uniform.
    pub offset: u32,
    pub vertex_count: u32,
    /// Flat draws: the workgroups (x, y) of the pass that lights their triangles.
    pub flat_groups: (u32, u32),
    /// Textured draws: what their pipelines bind beyond the untextured ones.
    pub textured: Option<TexturedCall>,
}

/// The bindings of a textured draw call.
#[derive(Clone, Debug)]
pub(crate) struct TexturedCall {
    /// The dynamic offset of the draw's texture uniform.
    pub params_offset: u32,
    /// The draw's textures and samplers (group 3).
    pub material: wgpu::BindGroup,
}

/// The slots (of [`FLAT_BYTES`]) a flat triangle takes in the flat-colour buffer: its two
/// colours, or for a textured draw its three terms per face.
fn flat_slots(textured: bool) -> u64 {
    if textured { 3 } else { 1 }
}

/// What [`FrameData::write_draws`] collects before it writes the buffers.
#[derive(Default)]
struct DrawBytes {
    draws: Vec<u8>,
    textures: Vec<u8>,
    flat_slots: u64,
}

/// Bytes per triangle in the flat-colour buffer: front and back colour, a vec4 each.
const FLAT_BYTES: u64 = 32;
/// Threads per workgroup of `cs_flat`.
const FLAT_WORKGROUP: u64 = 64;

/// How a frame is drawn, as far as its uniform and its lights are concerned.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FrameSetup {
    /// How the fragment shaders write their colour.
    pub mode: OutputMode,
    /// The row length of the frame's tile light lists (0: none, every pixel loops every light).
    pub tiles_x: u32,
    /// Whether the frame's pipelines are specialised (else generic: they read the light texels).
    pub specialised: bool,
}

/// Buffers that are rewritten every frame and grown when a frame needs more room.
#[derive(Debug)]
pub(crate) struct FrameData {
    frame: wgpu::Buffer,
    /// The lights of frames that fit the uniform window ([`UNIFORM_LIGHT_CAPACITY`]).
    lights: wgpu::Buffer,
    /// Every light of the frames that do not fit it, and of the generic pipelines' frames.
    light_texels: LightTexels,
    /// The per-tile light lists of the culling pass (`u32`s), and how many tiles they hold.
    tiles: wgpu::Buffer,
    tile_capacity: u64,
    draws: wgpu::Buffer,
    draw_capacity: u64,
    draw_stride: u64,
    flat: wgpu::Buffer,
    flat_capacity: u64,
    /// Counts the replacements of the draw and flat buffers (which the textured group binds).
    generation: u64,
    /// The texture uniforms, once a frame has a textured draw.
    textures: Option<TextureParams>,
    pub frame_group: wgpu::BindGroup,
    pub draw_group: wgpu::BindGroup,
    /// The flat colours, bound for reading (render) and for writing (their compute pass).
    pub flat_read_group: wgpu::BindGroup,
    pub flat_write_group: wgpu::BindGroup,
}

fn flat_groups(device: &wgpu::Device, layouts: &Layouts, flat: &wgpu::Buffer) -> (wgpu::BindGroup, wgpu::BindGroup) {
    let group = |layout, binding| {
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kappa flat colours"),
            layout,
            entries: &[wgpu::BindGroupEntry { binding, resource: flat.as_entire_binding() }],
        })
    };
    (group(&layouts.flat_read, 1), group(&layouts.flat_write, 0))
}

/// Workgroups (x, y) covering `triangles` threads of 64, x at most `max` per dimension.
fn dispatch_size(triangles: u64, max: u64) -> Result<(u32, u32), GpuError> {
    let groups = triangles.div_ceil(FLAT_WORKGROUP).max(1);
    let x = groups.min(max.max(1));
    let y = groups.div_ceil(x);
    if y > max {
        let allowed = max * max * FLAT_WORKGROUP;
        return Err(GpuError::LimitExceeded { what: "triangles per flat draw", needed: triangles, allowed });
    }
    Ok((x as u32, y as u32))
}

/// A buffer of `size` bytes that the queue can write (`COPY_DST` added to `usage`).
pub(crate) fn buffer(device: &wgpu::Device, label: &str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

/// The capacity a growing buffer gets for `needed` items: the next power of two, but no more
/// than `max` (what one binding holds) unless `needed` itself is more.
pub(crate) fn grown(needed: u64, max: u64) -> u64 {
    needed.next_power_of_two().min(max).max(needed)
}

/// The lights' uniform window (binding 4 of the frame group): [`UNIFORM_LIGHT_CAPACITY`]
/// lights.
fn uniform_window(device: &wgpu::Device) -> wgpu::Buffer {
    buffer(device, "kappa lights", UNIFORM_LIGHT_CAPACITY * LIGHT_RAW_SIZE, wgpu::BufferUsages::UNIFORM)
}

fn frame_group(
    device: &wgpu::Device,
    layouts: &Layouts,
    frame: &wgpu::Buffer,
    (lights, texels): (&wgpu::Buffer, &LightTexels),
    tiles: &wgpu::Buffer,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kappa frame"),
        layout: &layouts.frame,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: frame.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(&texels.view) },
            wgpu::BindGroupEntry { binding: 2, resource: tiles.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 4, resource: lights.as_entire_binding() },
        ],
    })
}

fn draw_group(device: &wgpu::Device, layouts: &Layouts, draws: &wgpu::Buffer) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kappa draws"),
        layout: &layouts.draw,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: draws,
                offset: 0,
                size: wgpu::BufferSize::new(size_of::<DrawRaw>() as u64),
            }),
        }],
    })
}

impl FrameData {
    pub fn new(device: &wgpu::Device, layouts: &Layouts) -> FrameData {
        let draw_stride = align_up(
            size_of::<DrawRaw>() as u64,
            u64::from(device.limits().min_uniform_buffer_offset_alignment.max(1)),
        );
        let frame = buffer(device, "kappa frame", size_of::<FrameRaw>() as u64, wgpu::BufferUsages::UNIFORM);
        let lights = uniform_window(device);
        let light_texels = LightTexels::new(device);
        let draws = buffer(device, "kappa draws", draw_stride, wgpu::BufferUsages::UNIFORM);
        let tiles = buffer(device, "kappa light tiles", TILE_STRIDE * 4, TILES_USAGE);
        let flat = buffer(device, "kappa flat colours", FLAT_BYTES, wgpu::BufferUsages::STORAGE);
        let (flat_read_group, flat_write_group) = flat_groups(device, layouts, &flat);
        FrameData {
            flat,
            flat_capacity: 1,
            flat_read_group,
            flat_write_group,
            generation: 0,
            textures: None,
            frame_group: frame_group(device, layouts, &frame, (&lights, &light_texels), &tiles),
            draw_group: draw_group(device, layouts, &draws),
            frame,
            lights,
            light_texels,
            tiles,
            tile_capacity: 1,
            draws,
            draw_capacity: 1,
            draw_stride,
        }
    }

    /// Writes the lights (where the frame's pipelines read them: the uniform window for
    /// specialised pipelines whose variant says `uniform_lights`, else the texels) and the frame
    /// uniform. Returns the shader variant of what the frame's lights and options use.
    pub fn write_frame(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        frame: &Frame,
        how: FrameSetup,
    ) -> Result<ShaderVariant, GpuError> {
        let FrameSetup { mode, tiles_x, specialised } = how;
        // In eye space, as every position the shaders see (material::EyeSpace).
        let space = EyeSpace::of(&frame.camera);
        let eye_lights: Vec<Light> = frame.lights.iter().map(|l| space.light(l)).collect();
        let lights: Vec<LightRaw> = to_raw(&eye_lights);
        let count = u32::try_from(lights.len()).map_err(|_| GpuError::LimitExceeded {
            what: "lights",
            needed: lights.len() as u64,
            allowed: u32::MAX.into(),
        })?;
        let variant = ShaderVariant::of_frame(&lights, &frame.lighting, tiles_x != 0).writing(mode);
        self.write_lights(device, queue, layouts, &lights, specialised && variant.uniform_lights)?;
        let shading = ShadingRaw::new(&frame.lighting, &space.camera(&frame.camera).lighting_eye(), count);
        let raw = FrameRaw { shading, output_mode: mode as u32, tiles_x, pad: [0; 2] };
        queue.write_buffer(&self.frame, 0, bytemuck::bytes_of(&raw));
        Ok(variant)
    }

    /// Writes `lights` where the frame's shaders read them, and only there: the uniform window
    /// when they read it (`window`: the pipelines' variant says `uniform_lights`, so the lights
    /// fit it), else the light texels, grown (and the bind group rebuilt) when they are too
    /// small.
    pub fn write_lights(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        lights: &[LightRaw],
        window: bool,
    ) -> Result<(), GpuError> {
        if window {
            debug_assert!(lights.len() as u64 <= UNIFORM_LIGHT_CAPACITY, "the variant's uniform_lights");
            if !lights.is_empty() {
                queue.write_buffer(&self.lights, 0, bytemuck::cast_slice(lights));
            }
            return Ok(());
        }
        if self.light_texels.reserve(device, lights.len() as u64)? {
            self.frame_group =
                frame_group(device, layouts, &self.frame, (&self.lights, &self.light_texels), &self.tiles);
        }
        self.light_texels.write(queue, lights);
        Ok(())
    }

    /// Grows the tile-list buffer to hold `tiles` tiles (the caller checked the limits) and
    /// returns it, for the culling pass to write.
    pub fn ensure_tiles(&mut self, device: &wgpu::Device, layouts: &Layouts, tiles: u64) -> &wgpu::Buffer {
        let needed = tiles.max(1);
        if needed > self.tile_capacity {
            let capacity = grown(needed, storage_limit(device) / (TILE_STRIDE * 4));
            self.tiles = buffer(device, "kappa light tiles", capacity * TILE_STRIDE * 4, TILES_USAGE);
            self.tile_capacity = capacity;
            self.frame_group =
                frame_group(device, layouts, &self.frame, (&self.lights, &self.light_texels), &self.tiles);
        }
        &self.tiles
    }

    /// The tile light lists (written by the culling pass).
    pub fn tiles(&self) -> &wgpu::Buffer {
        &self.tiles
    }

    /// The lights' uniform window and texels (shared with the compute pass).
    pub fn lights(&self) -> (&wgpu::Buffer, &wgpu::TextureView) {
        (&self.lights, &self.light_texels.view)
    }

    /// Writes the per-draw uniforms (and texture uniforms) of every drawable draw (valid mesh
    /// with triangles, not cut whole by its alpha mask), uploads their meshes and textures, and
    /// returns the draw calls in order, each with the pipeline variant of `lighting` (the
    /// frame's) for its material, or the generic one where `lighting` is `None`.
    #[allow(clippy::too_many_arguments)]
    pub fn write_draws(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        meshes: &mut MeshCache,
        textures: &mut TextureCache,
        frame: &Frame,
        format: wgpu::TextureFormat,
        lighting: Option<ShaderVariant>,
    ) -> Result<Vec<DrawCall>, GpuError> {
        let space = EyeSpace::of(&frame.camera);
        let view_proj = space.camera(&frame.camera).view_projection(frame.output.aspect());
        let mut bytes = DrawBytes::default();
        let mut calls = Vec::new();
        let max_groups = u64::from(device.limits().max_compute_workgroups_per_dimension);
        let too_many = |what, needed| GpuError::LimitExceeded { what, needed, allowed: u32::MAX.into() };
        let params_stride = TextureParams::stride(device);
        for draw in &frame.draws {
            let variant = variant(draw);
            if !drawable(&draw.mesh) || variant == Variant::Cut {
                continue;
            }
            meshes.ensure(device, &layouts.mesh, &draw.mesh)?;
            let textured = match variant {
                Variant::Textured => {
                    meshes.ensure_textured(device, &layouts.mesh_textured, &draw.mesh, uses_normal_map(draw));
                    let material = textures.bind_group(device, queue, &layouts.material, draw)?;
                    let offset = bytes.textures.len() as u64;
                    bytes.textures.extend_from_slice(bytemuck::bytes_of(&TexturesRaw::new(draw)));
                    bytes.textures.resize(align_up(bytes.textures.len() as u64, params_stride) as usize, 0);
                    let params_offset =
                        u32::try_from(offset).map_err(|_| too_many("texture uniforms (bytes)", offset))?;
                    Some(TexturedCall { params_offset, material })
                }
                _ => None,
            };
            let Some(buffers) = meshes.get(&draw.mesh) else { continue };
            let key = PipelineKey {
                mode: draw.shading,
                cull: frame.cull_back_faces,
                mirrored: draw.mirrored(),
                depth_only: false,
                textured: textured.is_some(),
                format,
                variant: lighting.map_or(ShaderVariant::GENERIC, |v| v.for_draw(draw)),
            };
            let model = space.transform(draw.transform);
            for (part, piece) in buffers.parts.iter().enumerate() {
                let offset = bytes.draws.len() as u64;
                let mut call = DrawCall {
                    key,
                    mesh: draw.mesh.clone(),
                    part,
                    offset: u32::try_from(offset).map_err(|_| too_many("draw uniforms (bytes)", offset))?,
                    vertex_count: piece.vertex_count,
                    flat_groups: (0, 0),
                    textured: textured.clone(),
                };
                let mut raw = DrawRaw::new(draw, model, view_proj);
                raw.triangle_count = call.vertex_count / 3;
                if draw.shading == ShadingMode::Flat {
                    let triangles = u64::from(raw.triangle_count);
                    let slots = triangles * flat_slots(key.textured);
                    raw.flat_base = u32::try_from(bytes.flat_slots)
                        .map_err(|_| too_many("flat triangles per frame", bytes.flat_slots + slots))?;
                    bytes.flat_slots += slots;
                    call.flat_groups = dispatch_size(triangles, max_groups)?;
                }
                bytes.draws.extend_from_slice(bytemuck::bytes_of(&raw));
                bytes.draws.resize(align_up(bytes.draws.len() as u64, self.draw_stride) as usize, 0);
                calls.push(call);
            }
        }
        self.write_draw_bytes(device, queue, layouts, &bytes)?;
        Ok(calls)
    }

    /// Writes the draw and texture uniforms, growing their buffers and the flat colours'.
    fn write_draw_bytes(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        layouts: &Layouts,
        bytes: &DrawBytes,
    ) -> Result<(), GpuError> {
        let needed = (bytes.draws.len() as u64).max(self.draw_stride);
        let max = device.limits().max_buffer_size;
        if needed > max {
            return Err(GpuError::LimitExceeded { what: "draw uniforms (bytes)", needed, allowed: max });
        }
        if needed > self.draw_capacity * self.draw_stride {
            let capacity = (needed / self.draw_stride).next_power_of_two();
            let size = (capacity * self.draw_stride).min(max / self.draw_stride * self.draw_stride).max(needed);
            self.draws = buffer(device, "kappa draws", size, wgpu::BufferUsages::UNIFORM);
            self.draw_capacity = size / self.draw_stride;
            self.draw_group = draw_group(device, layouts, &self.draws);
            self.generation += 1;
        }
        if !bytes.draws.is_empty() {
            queue.write_buffer(&self.draws, 0, &bytes.draws);
        }
        self.ensure_flat(device, layouts, bytes.flat_slots)?;
        if !bytes.textures.is_empty() {
            let params = self.textures.get_or_insert_with(|| TextureParams::new(device));
            params.write(device, queue, layouts, &bytes.textures, (&self.draws, &self.flat, self.generation))?;
        }
        Ok(())
    }

    /// Group 1 of the textured pipelines (the draw and texture uniforms and the flat terms),
    /// once a frame with textured draws was written.
    pub fn textured_group(&self) -> Option<&wgpu::BindGroup> {
        self.textures.as_ref().and_then(TextureParams::group)
    }

    /// Grows the flat-colour buffer to hold `slots` slots (a slot per untextured triangle).
    fn ensure_flat(&mut self, device: &wgpu::Device, layouts: &Layouts, slots: u64) -> Result<(), GpuError> {
        let needed = slots.max(1);
        check_storage(device, "flat colours (bytes)", needed * FLAT_BYTES)?;
        if needed > self.flat_capacity {
            let capacity = grown(needed, storage_limit(device) / FLAT_BYTES);
            self.flat = buffer(device, "kappa flat colours", capacity * FLAT_BYTES, wgpu::BufferUsages::STORAGE);
            self.flat_capacity = capacity;
            (self.flat_read_group, self.flat_write_group) = flat_groups(device, layouts, &self.flat);
            self.generation += 1;
        }
        Ok(())
    }
}
