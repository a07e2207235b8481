//! A compute pass that evaluates the WGSL lighting function at arbitrary points: the same code
//! as the render pipelines, checked against lighting-math's `f64` reference.

use crate::GpuError;
use crate::Renderer;
use crate::meshes::check_storage;
use crate::raw::{ComputeRaw, PointRaw, ShadingRaw, TermsRaw, to_raw};
use crate::targets::read_rows;
use glam::Vec3;
use lighting_math::{Eye, Light, LightingOptions, Surface, Terms};
use std::num::NonZeroU64;
use wgpu::util::DeviceExt;

/// Threads per workgroup of `cs_shade` (shade.wgsl).
const WORKGROUP: u32 = 64;

/// One point to shade on the GPU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadeInput {
    /// World-space position.
    pub position: Vec3,
    /// Normal (any length; zero or non-finite normals get ambient and emissive only).
    pub normal: Vec3,
    /// Whether the point is on a back face (flips the normal with two-sided lighting).
    pub back_facing: bool,
    /// Material colours.
    pub surface: Surface,
}

/// The compute pipeline and its layout, built on first use.
#[derive(Debug)]
pub(crate) struct ShadePass {
    layout: wgpu::BindGroupLayout,
    pipeline: wgpu::ComputePipeline,
}

fn entry(binding: u32, ty: wgpu::BufferBindingType, min: u64) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: NonZeroU64::new(min) },
        count: None,
    }
}

impl ShadePass {
    fn new(device: &wgpu::Device) -> ShadePass {
        let storage = |read_only| wgpu::BufferBindingType::Storage { read_only };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa shade"),
            entries: &[
                entry(0, wgpu::BufferBindingType::Uniform, size_of::<ComputeRaw>() as u64),
                crate::layouts::light_texels(1, wgpu::ShaderStages::COMPUTE),
                entry(2, storage(true), 0),
                entry(3, storage(false), 0),
                crate::layouts::uniform_lights(4, wgpu::ShaderStages::COMPUTE),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kappa shade"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = crate::shaders::module(device, "kappa shade", crate::shaders::shade_source());
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("kappa shade"),
            layout: Some(&pipeline_layout),
            module: &module,
            entry_point: Some("cs_shade"),
            compilation_options: Default::default(),
            cache: None,
        });
        ShadePass { layout, pipeline }
    }
}

fn point_raw(p: &ShadeInput) -> PointRaw {
    let s = &p.surface;
    PointRaw {
        position: p.position.to_array(),
        back_facing: u32::from(p.back_facing),
        normal: p.normal.to_array(),
        shininess: s.shininess.max(0.0),
        ambient: s.ambient.to_array(),
        diffuse: s.diffuse.to_array(),
        specular: s.specular.to_array(),
        emissive: s.emissive.to_array(),
        ..PointRaw::default()
    }
}

impl Renderer {
    /// Shades every point with `lights` and `options` seen from `eye`, on the GPU, with the very
    /// WGSL lighting function the render pipelines use. Returns the four terms per point.
    pub fn shade_points(
        &mut self,
        lights: &[Light],
        options: &LightingOptions,
        eye: &Eye,
        points: &[ShadeInput],
    ) -> Result<Vec<Terms>, GpuError> {
        self.gpu.check_lost()?;
        if points.is_empty() {
            return Ok(Vec::new());
        }
        let device = &self.gpu.device;
        let groups = points.len().div_ceil(WORKGROUP as usize) as u64;
        let max_groups = u64::from(device.limits().max_compute_workgroups_per_dimension);
        if groups > max_groups {
            let allowed = max_groups * u64::from(WORKGROUP);
            return Err(GpuError::LimitExceeded {
                what: "points per shade_points call",
                needed: points.len() as u64,
                allowed,
            });
        }
        let result_bytes = points.len() as u64 * size_of::<TermsRaw>() as u64;
        check_storage(device, "shade_points input (bytes)", points.len() as u64 * size_of::<PointRaw>() as u64)?;
        check_storage(device, "shade_points output (bytes)", result_bytes)?;
        // The compute pipeline is the generic one: it reads the light texels.
        self.data.write_lights(device, &self.gpu.queue, &self.layouts, &to_raw(lights), false)?;
        let pass = self.shade_pass.get_or_insert_with(|| ShadePass::new(device));
        let count = points.len() as u32;
        let uniform = ComputeRaw { shading: ShadingRaw::new(options, eye, lights.len() as u32), count, pad: [0; 3] };
        let init = |label, contents: &[u8], usage| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor { label: Some(label), contents, usage })
        };
        let params = init("kappa shade params", bytemuck::bytes_of(&uniform), wgpu::BufferUsages::UNIFORM);
        let raw: Vec<PointRaw> = points.iter().map(point_raw).collect();
        let input = init("kappa shade points", bytemuck::cast_slice(&raw), wgpu::BufferUsages::STORAGE);
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: result_bytes,
                usage,
                mapped_at_creation: false,
            })
        };
        let output = buffer("kappa shade results", wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC);
        let readback = buffer("kappa shade read-back", wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST);
        let (window, texels) = self.data.lights();
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kappa shade"),
            layout: &pass.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(texels) },
                wgpu::BindGroupEntry { binding: 2, resource: input.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: output.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 4, resource: window.as_entire_binding() },
            ],
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut cpass = encoder.begin_compute_pass(&Default::default());
            cpass.set_pipeline(&pass.pipeline);
            cpass.set_bind_group(0, &group, &[]);
            cpass.dispatch_workgroups(groups as u32, 1, 1);
        }
        encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, result_bytes);
        self.gpu.take_errors()?;
        self.gpu.queue.submit([encoder.finish()]);
        let mut bytes = Vec::new();
        read_rows(&self.gpu, &readback, result_bytes as usize, result_bytes as usize, 1, |r| {
            bytes.extend_from_slice(r)
        })?;
        let v = |c: [f32; 4]| Vec3::new(c[0], c[1], c[2]);
        Ok(bytemuck::pod_collect_to_vec::<u8, TermsRaw>(&bytes)
            .into_iter()
            .map(|t| Terms {
                ambient: v(t.ambient),
                diffuse: v(t.diffuse),
                specular: v(t.specular),
                emissive: v(t.emissive),
            })
            .collect())
    }
}
