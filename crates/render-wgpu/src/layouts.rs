//! Bind group layouts and the render pipeline cache.

use crate::raw::{DrawRaw, FrameRaw};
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

const READ_ONLY: wgpu::BufferBindingType = wgpu::BufferBindingType::Storage { read_only: true };

/// The bind group layouts of the render pipelines.
#[derive(Debug)]
pub(crate) struct Layouts {
    /// Group 0: the frame uniform, the lights and the per-tile light lists.
    pub frame: wgpu::BindGroupLayout,
    /// Group 1: the per-draw uniform (dynamic offset).
    pub draw: wgpu::BindGroupLayout,
    /// Group 2: a mesh's vertices and indices.
    pub mesh: wgpu::BindGroupLayout,
    /// Group 3 of the render pipelines: the flat colours, read.
    pub flat_read: wgpu::BindGroupLayout,
    /// Group 3 of the flat-colour compute pipeline: the flat colours, written.
    pub flat_write: wgpu::BindGroupLayout,
    /// The layout of every render pipeline.
    pub pipeline: wgpu::PipelineLayout,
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
                entry(1, vf, READ_ONLY, false, 0),
                entry(2, vf, READ_ONLY, false, 4),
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
        let flat_pipeline = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kappa flat colours"),
            bind_group_layouts: &[Some(&frame), Some(&draw), Some(&mesh), Some(&flat_write)],
            immediate_size: 0,
        });
        Layouts { frame, draw, mesh, flat_read, flat_write, pipeline, flat_pipeline }
    }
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
    pub format: wgpu::TextureFormat,
}

/// The render pipelines, each built once on first use.
#[derive(Debug)]
pub(crate) struct Pipelines {
    module: wgpu::ShaderModule,
    cache: HashMap<PipelineKey, wgpu::RenderPipeline>,
    flat: Option<wgpu::ComputePipeline>,
    built: usize,
}

/// The depth buffer's format.
pub(crate) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

impl Pipelines {
    pub fn new(device: &wgpu::Device) -> Pipelines {
        let module = crate::shaders::module(device, "kappa render", crate::shaders::render_source());
        Pipelines { module, cache: HashMap::new(), flat: None, built: 0 }
    }

    /// The compute pipeline that lights flat triangles, built on first use.
    pub fn ensure_flat(&mut self, device: &wgpu::Device, layouts: &Layouts) {
        if self.flat.is_none() {
            self.flat = Some(device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some("cs_flat"),
                layout: Some(&layouts.flat_pipeline),
                module: &self.module,
                entry_point: Some("cs_flat"),
                compilation_options: Default::default(),
                cache: None,
            }));
            self.built += 1;
        }
    }

    pub fn flat(&self) -> Option<&wgpu::ComputePipeline> {
        self.flat.as_ref()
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
        let pipeline = build(device, layouts, &self.module, key);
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
    let (vs, fs) = match key.mode {
        _ if key.depth_only => ("vs_depth", "fs_depth"),
        ShadingMode::Flat => ("vs_flat", "fs_flat"),
        ShadingMode::Gouraud => ("vs_gouraud", "fs_gouraud"),
        ShadingMode::Phong => ("vs_phong", "fs_phong"),
    };
    // Phong pixels are shaded only where the pre-pass left their own depth.
    let shade_visible_only = key.mode == ShadingMode::Phong && !key.depth_only;
    let (depth_write, compare) =
        if shade_visible_only { (false, wgpu::CompareFunction::Equal) } else { (true, wgpu::CompareFunction::Less) };
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(vs),
        layout: Some(&layouts.pipeline),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
            compilation_options: Default::default(),
            buffers: &[],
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
            compilation_options: Default::default(),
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
