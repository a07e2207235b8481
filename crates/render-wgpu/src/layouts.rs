//! Bind group layouts and the render pipeline cache.

use crate::raw::{DrawRaw, FrameRaw, LIGHT_RAW_SIZE, TexturesRaw, UNIFORM_LIGHT_CAPACITY};
use crate::variant::ShaderVariant;
use material::ShadingMode;
use std::collections::HashMap;
use std::num::NonZeroU64;

fn entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    ty: wgpu::BufferBindingType,
    dynamic: bool,
    min: u64,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: dynamic, min_binding_size: NonZeroU64::new(min) },
        count: None,
    }
}

/// The lights' uniform window (lighting.wgsl's `lights_u`).
pub(crate) fn uniform_lights(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    entry(binding, visibility, wgpu::BufferBindingType::Uniform, false, UNIFORM_LIGHT_CAPACITY * LIGHT_RAW_SIZE)
}

/// The light texels (lighting.wgsl's `light_texels`, `crate::light_texels`).
pub(crate) fn light_texels(binding: u32, visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: false },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

const READ_ONLY: wgpu::BufferBindingType = wgpu::BufferBindingType::Storage { read_only: true };

/// The bind group layouts of the render pipelines.
#[derive(Debug)]
pub(crate) struct Layouts {
    /// Group 0: the frame uniform, the lights, the per-tile light lists and the lights' uniform
    /// window.
    pub frame: wgpu::BindGroupLayout,
    /// Group 1: the per-draw uniform (dynamic offset).
    pub draw: wgpu::BindGroupLayout,
    /// Group 2: a mesh's vertices and indices.
    pub mesh: wgpu::BindGroupLayout,
    /// Group 3 of the render pipelines: the flat colours, read.
    pub flat_read: wgpu::BindGroupLayout,
    /// Group 3 of the flat-colour compute pipeline: the flat colours, written.
    pub flat_write: wgpu::BindGroupLayout,
    /// Group 1 of the textured render pipelines: the per-draw uniform and texture uniform
    /// (dynamic offsets) and the flat terms, read.
    pub draw_textured: wgpu::BindGroupLayout,
    /// Group 2 of the textured render pipelines: a mesh's vertices, indices, texture
    /// coordinates and tangents.
    pub mesh_textured: wgpu::BindGroupLayout,
    /// Group 3 of the textured render pipelines: the base, emissive and normal textures, each
    /// followed by its sampler.
    pub material: wgpu::BindGroupLayout,
    /// The layout of every untextured render pipeline.
    pub pipeline: wgpu::PipelineLayout,
    /// The layout of every textured render pipeline.
    pub textured_pipeline: wgpu::PipelineLayout,
    /// The layout of the flat-colour compute pipeline.
    pub flat_pipeline: wgpu::PipelineLayout,
}

impl Layouts {
    pub fn new(device: &wgpu::Device) -> Layouts {
        let vf = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT | wgpu::ShaderStages::COMPUTE;
        let frame = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa frame"),
            entries: &[
                entry(0, vf, wgpu::BufferBindingType::Uniform, false, size_of::<FrameRaw>() as u64),
                light_texels(1, vf),
                entry(2, vf, READ_ONLY, false, 4),
                uniform_lights(4, vf),
            ],
        });
        let draw = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa draw"),
            entries: &[entry(0, vf, wgpu::BufferBindingType::Uniform, true, size_of::<DrawRaw>() as u64)],
        });
        let v = wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::COMPUTE;
        let mesh = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa mesh"),
            entries: &[entry(0, v, READ_ONLY, false, 0), entry(1, v, READ_ONLY, false, 0)],
        });
        let flat_read = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa flat colours (read)"),
            entries: &[entry(1, wgpu::ShaderStages::VERTEX, READ_ONLY, false, 0)],
        });
        let flat_write = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa flat colours (write)"),
            entries: &[entry(
                0,
                wgpu::ShaderStages::COMPUTE,
                wgpu::BufferBindingType::Storage { read_only: false },
                false,
                0,
            )],
        });
        let pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kappa render"),
            bind_group_layouts: &[Some(&frame), Some(&draw), Some(&mesh), Some(&flat_read)],
            immediate_size: 0,
        });
        let (draw_textured, mesh_textured, material) = textured_layouts(device);
        let textured_pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kappa render textured"),
            bind_group_layouts: &[Some(&frame), Some(&draw_textured), Some(&mesh_textured), Some(&material)],
            immediate_size: 0,
        });
        let flat_pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kappa flat colours"),
            bind_group_layouts: &[Some(&frame), Some(&draw), Some(&mesh), Some(&flat_write)],
            immediate_size: 0,
        });
        Layouts {
            frame,
            draw,
            mesh,
            flat_read,
            flat_write,
            draw_textured,
            mesh_textured,
            material,
            pipeline,
            textured_pipeline,
            flat_pipeline,
        }
    }
}

/// The group 1, 2 and 3 layouts of the textured render pipelines (textured.wgsl).
fn textured_layouts(device: &wgpu::Device) -> (wgpu::BindGroupLayout, wgpu::BindGroupLayout, wgpu::BindGroupLayout) {
    let (v, f) = (wgpu::ShaderStages::VERTEX, wgpu::ShaderStages::FRAGMENT);
    let uniform = wgpu::BufferBindingType::Uniform;
    let draw = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("kappa draw textured"),
        entries: &[
            entry(0, v | f, uniform, true, size_of::<DrawRaw>() as u64),
            entry(1, v | f, uniform, true, size_of::<TexturesRaw>() as u64),
            entry(2, v, READ_ONLY, false, 0),
        ],
    });
    let mesh = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("kappa mesh textured"),
        entries: &[
            entry(0, v, READ_ONLY, false, 0),
            entry(1, v, READ_ONLY, false, 0),
            entry(2, v, READ_ONLY, false, 0),
            entry(3, v, READ_ONLY, false, 0),
        ],
    });
    let texture = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: f,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    };
    let sampler = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: f,
        ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
        count: None,
    };
    let material = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("kappa material textures"),
        entries: &[texture(2), sampler(3), texture(4), sampler(5), texture(6), sampler(7)],
    });
    (draw, mesh, material)
}

/// What distinguishes one render pipeline from another.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct PipelineKey {
    pub mode: ShadingMode,
    pub cull: bool,
    /// The draw's transform mirrors: front faces are clockwise on screen.
    pub mirrored: bool,
    /// Phong draws only: the depth pre-pass pipeline (no colour, depth "less") rather than the
    /// shading pipeline (depth "equal", no depth writes).
    pub depth_only: bool,
    /// The textured variant (textured.wgsl's entry points and layout); untextured draws use
    /// the pipelines of render.wgsl alone.
    pub textured: bool,
    pub format: wgpu::TextureFormat,
    /// What the lighting code of the pipeline contains (lighting.wgsl's override constants);
    /// [`ShaderVariant::GENERIC`] for the depth pre-pass, which does not light.
    pub variant: ShaderVariant,
}

/// The render pipelines, each built once on first use.
#[derive(Debug)]
pub(crate) struct Pipelines {
    module: wgpu::ShaderModule,
    /// The textured variants' module, compiled when a frame first has a textured draw.
    textured_module: Option<wgpu::ShaderModule>,
    cache: HashMap<PipelineKey, wgpu::RenderPipeline>,
    /// The compute pipelines lighting flat triangles, by texturing and variant.
    flat: HashMap<(bool, ShaderVariant), wgpu::ComputePipeline>,
    built: usize,
}

/// The depth buffer's format.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Pipelines {
        let module = crate::shaders::module(device, "kappa render", crate::shaders::render_source());
        Pipelines { module, textured_module: None, cache: HashMap::new(), flat: HashMap::new(), built: 0 }
    }

    /// The module of the textured or untextured variants.
    fn module(&mut self, device: &wgpu::Device, textured: bool) -> &wgpu::ShaderModule {
        if !textured {
            return &self.module;
        }
        self.textured_module.get_or_insert_with(|| {
            crate::shaders::module(device, "kappa render textured", crate::shaders::textured_source())
        })
    }

    /// The compute pipeline that lights flat triangles (of textured draws: keeping their terms
    /// apart) with the lighting code of `variant`, built on first use.
    pub fn ensure_flat(&mut self, device: &wgpu::Device, layouts: &Layouts, textured: bool, variant: ShaderVariant) {
        if self.flat.contains_key(&(textured, variant)) {
            return;
        }
        let entry_point = if textured { "cs_flat_tex" } else { "cs_flat" };
        let constants = variant.constants();
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry_point),
            layout: Some(&layouts.flat_pipeline),
            module: self.module(device, textured),
            entry_point: Some(entry_point),
            compilation_options: options(&constants),
            cache: None,
        });
        self.flat.insert((textured, variant), pipeline);
        self.built += 1;
    }

    pub fn flat(&self, textured: bool, variant: ShaderVariant) -> Option<&wgpu::ComputePipeline> {
        self.flat.get(&(textured, variant))
    }

    /// How many pipelines were built so far.
    pub fn built(&self) -> usize {
        self.built
    }

    /// Builds the pipeline of `key` unless it exists.
    pub fn ensure(&mut self, device: &wgpu::Device, layouts: &Layouts, key: PipelineKey) {
        if self.cache.contains_key(&key) {
            return;
        }
        let pipeline = build(device, layouts, self.module(device, key.textured), key);
        self.cache.insert(key, pipeline);
        self.built += 1;
    }

    pub fn get(&self, key: &PipelineKey) -> Option<&wgpu::RenderPipeline> {
        self.cache.get(key)
    }
}

fn build(
    device: &wgpu::Device,
    layouts: &Layouts,
    module: &wgpu::ShaderModule,
    key: PipelineKey,
) -> wgpu::RenderPipeline {
    let (vs, fs) = match (key.mode, key.textured) {
        (_, false) if key.depth_only => ("vs_depth", "fs_depth"),
        (ShadingMode::Flat, false) => ("vs_flat", "fs_flat"),
        (ShadingMode::Gouraud, false) => ("vs_gouraud", "fs_gouraud"),
        (ShadingMode::Phong, false) => ("vs_phong", "fs_phong"),
        (_, true) if key.depth_only => ("vs_depth_tex", "fs_depth_tex"),
        (ShadingMode::Flat, true) => ("vs_flat_tex", "fs_flat_tex"),
        (ShadingMode::Gouraud, true) => ("vs_gouraud_tex", "fs_gouraud_tex"),
        (ShadingMode::Phong, true) => ("vs_phong_tex", "fs_phong_tex"),
    };
    let layout = if key.textured { &layouts.textured_pipeline } else { &layouts.pipeline };
    let constants = key.variant.constants();
    // Phong pixels are shaded only where the pre-pass left their own depth.
    let shade_visible_only = key.mode == ShadingMode::Phong && !key.depth_only;
    let (depth_write, compare) =
        if shade_visible_only { (false, wgpu::CompareFunction::Equal) } else { (true, wgpu::CompareFunction::Less) };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(vs),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: options(&constants),
            // Flat draws are not indexed: their vertex shader reads its triangle's colours and
            // corners from storage; the others read attributes.
            buffers: if key.mode == ShadingMode::Flat { &[] } else { &[Some(crate::meshes::VERTEX_LAYOUT)] },
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            strip_index_format: None,
            front_face: if key.mirrored { wgpu::FrontFace::Cw } else { wgpu::FrontFace::Ccw },
            cull_mode: key.cull.then_some(wgpu::Face::Back),
            unclipped_depth: false,
            polygon_mode: wgpu::PolygonMode::Fill,
            conservative: false,
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(depth_write),
            depth_compare: Some(compare),
            stencil: wgpu::StencilState::default(),
            bias: wgpu::DepthBiasState::default(),
        }),
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(fs),
            compilation_options: options(&constants),
            targets: &[Some(wgpu::ColorTargetState {
                format: key.format,
                blend: None,
                write_mask: if key.depth_only { wgpu::ColorWrites::empty() } else { wgpu::ColorWrites::ALL },
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// The compilation options that set lighting.wgsl's override constants.
fn options<'a>(constants: &'a [(&'a str, f64)]) -> wgpu::PipelineCompilationOptions<'a> {
    wgpu::PipelineCompilationOptions { constants, ..Default::default() }
}
