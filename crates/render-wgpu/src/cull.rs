//! Light culling per screen tile: the compute pass (`cull.wgsl`) that writes, between the depth
//! pre-pass and the shading pass, each 16×16-pixel tile's list of the lights that may reach it,
//! so that a Phong pixel sums only its tile's lights (raster-cpu culls per block the same way).
//!
//! Only ranged point and spot lights (`Attenuation::Range`, whose contribution is exactly zero
//! beyond the range) are ever left out; they are tested as view-space spheres, widened by a
//! margin, against each tile's sub-frustum cut to the view distances of the depths the pre-pass
//! left in the tile (widened by [`depth_to_distance`]'s margin; a tile without a Phong pixel gets
//! an empty list): its four side planes, its near and far distances, and the view-space box
//! around it (the planes alone keep the spheres that pass only near the sub-frustum's corners,
//! which a narrow tile has many of). The lights are tested in two dispatches: first against each
//! coarse tile of [`COARSE`] × [`COARSE`] tiles (its pixels and depths, with the same tests),
//! then each tile against its coarse tile's list only (1,000 lights: a few dozen tests per tile
//! instead of 1,000; a coarse tile with more than 1,024 lights has its tiles test every light).
//! A frame whose cullable lights all reach the whole box of its Phong vertices
//! gets no culling pass at all. Ambient, directional and unranged lights, and any
//! light with a non-finite position, range or colour, are in every tile's list. The lists keep
//! the lights' order, so a pixel sums the same non-zero terms in the same order as with the full
//! list, and culling changes no pixel. A tile with more than [`TILE_MAX`] lights falls back to
//! the full list, as does a frame whose lists would not fit in a storage buffer.

use crate::GpuError;
use crate::frame_data::{buffer, grown};
use crate::meshes::{MeshCache, storage_limit};
use bytemuck::{Pod, Zeroable};
use glam::DVec3;
use lighting_math::Light;
use material::{EyeSpace, Frame};
use std::num::NonZeroU64;

/// The light lists of a frame's culling pass ([`crate::Renderer::last_tile_lights`]): how many
/// lights each 16×16-pixel tile's Phong pixels loop.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TileLights {
    /// Tiles across and down.
    pub tiles: (u32, u32),
    /// Per tile, row by row from the top left: the length of its list, or `None` where the
    /// list overflowed [`TileLights::MAX`] and its pixels loop every light of the frame.
    pub counts: Vec<Option<u32>>,
}

impl TileLights {
    /// The most lights a tile's list holds.
    pub const MAX: u32 = TILE_MAX;

    /// The mean list length over the tiles whose lists did not overflow (0 for none).
    pub fn mean(&self) -> f64 {
        let (sum, n) = self.counts.iter().flatten().fold((0.0, 0usize), |(s, n), &c| (s + f64::from(c), n + 1));
        if n == 0 { 0.0 } else { sum / n as f64 }
    }
}

/// Reads the counts of the `tiles` lists in `lists` back from the device.
pub(crate) fn read_counts(
    gpu: &crate::context::Gpu,
    lists: &wgpu::Buffer,
    tiles: (u32, u32),
) -> Result<Vec<Option<u32>>, GpuError> {
    let n = tiles.0 as u64 * tiles.1 as u64;
    let bytes = n * TILE_STRIDE * 4;
    if bytes > lists.size() {
        return Err(GpuError::Wgpu(format!("{n} tile lists do not fit the {}-byte list buffer", lists.size())));
    }
    let staging = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("kappa light tiles read-back"),
        size: bytes.max(4),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(lists, 0, &staging, 0, bytes);
    gpu.queue.submit([encoder.finish()]);
    let mut counts = Vec::with_capacity(n as usize);
    crate::targets::read_rows(gpu, &staging, TILE_STRIDE as usize * 4, 4, n as usize, |row| {
        if let Some(&[a, b, c, d]) = row.get(..4).and_then(|r| <&[u8; 4]>::try_from(r).ok()) {
            let count = u32::from_le_bytes([a, b, c, d]);
            counts.push((count != TILE_OVERFLOW).then_some(count));
        }
    })?;
    Ok(counts)
}

/// Pixels per tile side (`TILE_SIZE` in cull.wgsl and render.wgsl).
pub(crate) const TILE_SIZE: u32 = 16;
/// Light indices per tile list (`TILE_MAX`).
pub(crate) const TILE_MAX: u32 = 256;
/// The count of a tile whose lights overflowed its list (`TILE_OVERFLOW`).
pub(crate) const TILE_OVERFLOW: u32 = u32::MAX;
/// Tiles per side of a coarse tile, culled first (`COARSE`).
pub(crate) const COARSE: u32 = 4;
/// `u32`s per coarse tile: the count, then up to 1,024 indices (`COARSE_STRIDE`).
pub(crate) const COARSE_STRIDE: u64 = 1025;
/// `u32`s per tile: the count, then the indices (`TILE_STRIDE`).
pub(crate) const TILE_STRIDE: u64 = TILE_MAX as u64 + 1;

/// Relative widening of a light's range (the shader's `1/range` is rounded to `f32`, and the
/// positions it compares with are interpolated in `f32`).
const RANGE_MARGIN: f64 = 1e-3;
/// Widening relative to the light's distance from the eye (rounding of eye-space positions).
const DISTANCE_MARGIN: f64 = 1e-5;

/// The uniform of cull.wgsl (`CullU`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub(crate) struct CullRaw {
    tiles_x: u32,
    tiles_y: u32,
    light_count: u32,
    depth_margin: f32,
    size: [f32; 2],
    p00: f32,
    p11: f32,
    near: f32,
    far: f32,
    depth_a: f32,
    depth_b: f32,
    coarse_x: u32,
    coarse_y: u32,
}

/// What one frame's culling pass needs.
#[derive(Debug)]
pub(crate) struct CullPlan {
    pub tiles: (u32, u32),
    /// Coarse tiles (of [`COARSE`] × [`COARSE`] tiles) across and down.
    coarse: (u32, u32),
    raw: CullRaw,
    spheres: Vec<[f32; 4]>,
}

impl CullPlan {
    /// How many tiles.
    pub fn tile_count(&self) -> u64 {
        u64::from(self.tiles.0) * u64::from(self.tiles.1)
    }
}

/// The view-space sphere of `light` (already in eye space) when it can be culled, else a
/// negative radius (kept in every tile).
fn sphere(light: &Light, view: &glam::DMat4) -> [f32; 4] {
    let always = [0.0, 0.0, 0.0, -1.0];
    let (Some(range), Some(p)) = (light.range(), light.position()) else { return always };
    let finite = light.ambient.is_finite() && light.diffuse.is_finite() && light.specular.is_finite();
    if !(finite && p.is_finite() && range.is_finite() && range > 0.0) {
        return always;
    }
    let c: DVec3 = view.transform_point3(p.as_dvec3());
    let r = f64::from(range) * (1.0 + RANGE_MARGIN) + DISTANCE_MARGIN * c.length();
    if !(c.is_finite() && r.is_finite() && r < f32::MAX as f64) {
        return always;
    }
    [c.x as f32, c.y as f32, c.z as f32, r as f32]
}

/// The world-space box around every vertex of the frame's Phong draws (the only ones whose
/// pixels read the tile lists), from each mesh's box (kept by `meshes` for an uploaded mesh);
/// `None` when there is no such vertex or a corner is not finite.
fn phong_bounds(frame: &Frame, meshes: &MeshCache) -> Option<(DVec3, DVec3)> {
    let (mut lo, mut hi) = (DVec3::INFINITY, DVec3::NEG_INFINITY);
    for d in frame.draws.iter().filter(|d| d.shading == material::ShadingMode::Phong) {
        let Some((mlo, mhi)) = meshes.bounds(&d.mesh) else { continue };
        let m = d.transform.as_dmat4();
        for c in corners(mlo.as_dvec3(), mhi.as_dvec3()) {
            let w = m.transform_point3(c);
            lo = lo.min(w);
            hi = hi.max(w);
        }
    }
    (lo.is_finite() && hi.is_finite() && lo.cmple(hi).all()).then_some((lo, hi))
}

/// Whether every light that culling could leave out reaches all of `[lo, hi]` (each corner of
/// the box within its range, and so the whole box): then every tile with a Phong pixel would
/// keep every light, and culling would only cost.
fn culling_keeps_every_light(frame: &Frame, (lo, hi): (DVec3, DVec3)) -> bool {
    frame.lights.iter().all(|l| {
        let (Some(range), Some(p)) = (l.range(), l.position()) else { return true };
        let (p, r) = (p.as_dvec3(), f64::from(range));
        corners(lo, hi).iter().all(|c| c.distance(p) < r)
    })
}

/// The eight corners of the box `[lo, hi]`.
fn corners(lo: DVec3, hi: DVec3) -> [DVec3; 8] {
    core::array::from_fn(|k| {
        DVec3::new(
            if k & 1 == 0 { lo.x } else { hi.x },
            if k & 2 == 0 { lo.y } else { hi.y },
            if k & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// The culling pass `frame` needs: none when it has no light to cull, when every light it
/// could cull reaches every Phong vertex's box, or when its tile lists would not fit in one
/// storage buffer binding (every pixel then loops the full list).
pub(crate) fn plan(frame: &Frame, limits: &wgpu::Limits, meshes: &MeshCache) -> Option<CullPlan> {
    if !frame.lights.iter().any(|l| l.range().is_some()) {
        return None;
    }
    if phong_bounds(frame, meshes).is_none_or(|b| culling_keeps_every_light(frame, b)) {
        return None;
    }
    let space = EyeSpace::of(&frame.camera);
    let camera = space.camera(&frame.camera);
    // The eye is at the origin: the view matrix is the camera's rotation.
    let view = camera.view().as_dmat4();
    let spheres: Vec<[f32; 4]> = frame.lights.iter().map(|l| sphere(&space.light(l), &view)).collect();
    if spheres.iter().all(|s| s[3] < 0.0) {
        return None;
    }
    let light_count = u32::try_from(spheres.len()).ok()?;
    let (w, h) = (frame.output.width, frame.output.height);
    let tiles = (w.div_ceil(TILE_SIZE), h.div_ceil(TILE_SIZE));
    let max_groups = limits.max_compute_workgroups_per_dimension;
    let coarse = (tiles.0.div_ceil(COARSE), tiles.1.div_ceil(COARSE));
    let bytes = u64::from(tiles.0) * u64::from(tiles.1) * TILE_STRIDE * 4;
    let coarse_bytes = u64::from(coarse.0) * u64::from(coarse.1) * COARSE_STRIDE * 4;
    let max_bytes = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    if tiles.0 == 0 || tiles.1 == 0 || tiles.0 > max_groups || tiles.1 > max_groups {
        return None;
    }
    if bytes > max_bytes || coarse_bytes > max_bytes {
        return None;
    }
    if spheres.len() as u64 * 16 > max_bytes {
        return None;
    }
    let proj = camera.projection(frame.output.aspect());
    let (depth_a, depth_b, depth_margin) = depth_to_distance(camera.near, camera.far);
    let raw = CullRaw {
        tiles_x: tiles.0,
        tiles_y: tiles.1,
        light_count,
        size: [w as f32, h as f32],
        p00: proj.x_axis.x,
        p11: proj.y_axis.y,
        near: camera.near,
        far: camera.far,
        depth_a,
        depth_b,
        depth_margin,
        coarse_x: coarse.0,
        coarse_y: coarse.1,
    };
    Some(CullPlan { tiles, coarse, raw, spheres })
}

/// How cull.wgsl turns a depth d of glam's `perspective_rh` (0 at `near`, 1 at `far`) back into
/// a view distance, t = b / (d + a), and the relative margin that keeps the result
/// conservative: d is stored and the formula evaluated in f32, where d + a loses up to a few
/// ulps of |a| ≈ 1 against |d + a| ≥ near/(far − near), so the distance is off by up to a few
/// 2⁻²⁴·far/near: the margin allows 16 of them, plus 10⁻³ for the pixel's own rounding. Where
/// that would exceed a quarter, the margin is −1: no depth bounds, the near and far planes
/// instead.
fn depth_to_distance(near: f32, far: f32) -> (f32, f32, f32) {
    let (n, f) = (f64::from(near), f64::from(far));
    let a = f / (n - f);
    let b = n * f / (n - f);
    let margin = 1e-3 + 16.0 * f64::from(f32::EPSILON) * 0.5 * (f / n);
    let usable = n > 0.0 && f > n && a.is_finite() && b.is_finite() && margin < 0.25;
    if usable { (a as f32, b as f32, margin as f32) } else { (0.0, 0.0, -1.0) }
}

/// The culling pipelines (coarse, then per tile) and their buffers, built on the first frame
/// that culls.
#[derive(Debug)]
pub(crate) struct CullPass {
    layout: wgpu::BindGroupLayout,
    coarse_pipeline: wgpu::ComputePipeline,
    pipeline: wgpu::ComputePipeline,
    params: wgpu::Buffer,
    spheres: wgpu::Buffer,
    sphere_capacity: u64,
    /// The coarse lists, and how many coarse tiles they hold.
    coarse: wgpu::Buffer,
    coarse_capacity: u64,
    /// The coarse tiles of the last [`CullPass::write`].
    coarse_tiles: (u32, u32),
}

fn entry(binding: u32, ty: wgpu::BufferBindingType, min: u64) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: NonZeroU64::new(min) },
        count: None,
    }
}

impl CullPass {
    pub fn new(device: &wgpu::Device) -> CullPass {
        let storage = |read_only| wgpu::BufferBindingType::Storage { read_only };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("kappa light culling"),
            entries: &[
                entry(0, wgpu::BufferBindingType::Uniform, size_of::<CullRaw>() as u64),
                entry(1, storage(true), 16),
                entry(2, storage(false), 4),
                wgpu::BindGroupLayoutEntry {
                    binding: 3,
                    visibility: wgpu::ShaderStages::COMPUTE,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                entry(4, storage(false), 4),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("kappa light culling"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let module = crate::shaders::module(device, "kappa light culling", crate::shaders::CULL_WGSL.to_string());
        let pipeline_of = |entry: &str| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let (coarse_pipeline, pipeline) = (pipeline_of("cs_coarse"), pipeline_of("cs_cull"));
        let params = buffer(device, "kappa light culling", size_of::<CullRaw>() as u64, wgpu::BufferUsages::UNIFORM);
        let spheres = buffer(device, "kappa light spheres", 16, wgpu::BufferUsages::STORAGE);
        let coarse = buffer(device, "kappa coarse light tiles", COARSE_STRIDE * 4, wgpu::BufferUsages::STORAGE);
        CullPass {
            layout,
            coarse_pipeline,
            pipeline,
            params,
            spheres,
            sphere_capacity: 1,
            coarse,
            coarse_capacity: 1,
            coarse_tiles: (0, 0),
        }
    }

    /// Uploads `plan`.
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, plan: &CullPlan) -> Result<(), GpuError> {
        let needed = plan.spheres.len().max(1) as u64;
        if needed > self.sphere_capacity {
            let capacity = grown(needed, storage_limit(device) / 16);
            self.spheres = buffer(device, "kappa light spheres", capacity * 16, wgpu::BufferUsages::STORAGE);
            self.sphere_capacity = capacity;
        }
        let coarse = u64::from(plan.coarse.0) * u64::from(plan.coarse.1);
        if coarse > self.coarse_capacity {
            // `plan` checked that the lists fit one binding.
            let capacity = grown(coarse, storage_limit(device) / (COARSE_STRIDE * 4));
            self.coarse =
                buffer(device, "kappa coarse light tiles", capacity * COARSE_STRIDE * 4, wgpu::BufferUsages::STORAGE);
            self.coarse_capacity = capacity;
        }
        self.coarse_tiles = plan.coarse;
        queue.write_buffer(&self.params, 0, bytemuck::bytes_of(&plan.raw));
        queue.write_buffer(&self.spheres, 0, bytemuck::cast_slice(&plan.spheres));
        Ok(())
    }

    /// Records the pass that builds the tile lists of the last [`CullPass::write`] into
    /// `lists` (at least its tiles long), cut to the depths of `depth` (the depth pre-pass's,
    /// written before this pass and not while it runs).
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        tiles: (u32, u32),
        lists: &wgpu::Buffer,
        depth: &wgpu::TextureView,
    ) {
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kappa light culling"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: self.params.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: self.spheres.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: lists.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(depth) },
                wgpu::BindGroupEntry { binding: 4, resource: self.coarse.as_entire_binding() },
            ],
        });
        // Two passes: the coarse lists are complete before any tile reads them.
        for (label, pipeline, (x, y)) in [
            ("kappa coarse light culling", &self.coarse_pipeline, self.coarse_tiles),
            ("kappa light culling", &self.pipeline, tiles),
        ] {
            let mut pass =
                encoder.begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some(label), timestamp_writes: None });
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.dispatch_workgroups(x, y, 1);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec3};
    use lighting_math::Attenuation;
    use material::{Camera, Draw, Material, ShadingMode};
    use std::sync::Arc;

    /// A 10 × 10 floor (Phong) under `lights`.
    fn frame(lights: Vec<Light>) -> Frame {
        let floor = material::shapes::plane(10.0, 4);
        Frame {
            camera: Camera { eye: Vec3::new(0.0, 6.0, 8.0), target: Vec3::ZERO, ..Camera::default() },
            lights,
            draws: vec![Draw::new(Arc::new(floor), Mat4::IDENTITY, Material::default(), ShadingMode::Phong)],
            ..Frame::default()
        }
    }

    fn lamp(at: Vec3, range: f32) -> Light {
        Light::point(at, Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range })
    }

    #[test]
    fn depths_give_back_their_view_distance_within_the_margin() {
        // As the GPU stores it: d = clip.z / clip.w in f32, from glam's projection, then
        // t = b / (d + a) in f32. Every distance must come back within the margin.
        for (near, far) in [(0.1f32, 100.0f32), (0.01, 1000.0), (0.5, 20.0), (0.1, 5000.0)] {
            let (a, b, m) = depth_to_distance(near, far);
            assert!(m > 0.0, "{near}..{far}: no margin");
            let proj = glam::Mat4::perspective_rh(0.8, 1.5, near, far);
            let mut worst = 0.0f64;
            for k in 0..2000 {
                let t = near * (far / near).powf(k as f32 / 1999.0);
                let clip = proj * glam::Vec4::new(0.1, -0.2, -t, 1.0);
                let d = clip.z / clip.w;
                if d.is_nan() || d >= 1.0 {
                    continue;
                }
                let back = b / (d + a);
                worst = worst.max((f64::from(back) / f64::from(t) - 1.0).abs());
            }
            assert!(worst < f64::from(m) * 0.5, "{near}..{far}: off by {worst}, margin {m}");
        }
        // Too deep a range for f32 depths: no depth bounds.
        assert!(depth_to_distance(0.001, 1e6).2 < 0.0);
    }

    #[test]
    fn frames_whose_lights_reach_every_phong_vertex_are_not_culled() {
        let limits = wgpu::Limits::default();
        // Lights whose ranges hold the whole floor: culling could leave none out.
        let wide = frame(vec![lamp(Vec3::new(0.0, 1.0, 0.0), 100.0), lamp(Vec3::new(4.0, 1.0, 4.0), 50.0)]);
        assert!(plan(&wide, &limits, &MeshCache::default()).is_none());
        // One that reaches only part of it: culled, every light in the plan.
        let short = frame(vec![lamp(Vec3::new(0.0, 1.0, 0.0), 100.0), lamp(Vec3::new(4.0, 1.0, 4.0), 2.0)]);
        let p = plan(&short, &limits, &MeshCache::default()).expect("a plan");
        assert_eq!(p.spheres.len(), 2);
        // A range just short of the farthest corner (√(9² + 1² + 9²) ≈ 12.77 from (4, 1, 4)).
        let almost = frame(vec![lamp(Vec3::new(4.0, 1.0, 4.0), 12.7)]);
        assert!(plan(&almost, &limits, &MeshCache::default()).is_some());
        let enough = frame(vec![lamp(Vec3::new(4.0, 1.0, 4.0), 12.8)]);
        assert!(plan(&enough, &limits, &MeshCache::default()).is_none());
        // No Phong draw: nothing reads the lists.
        let mut gouraud = short;
        gouraud.draws[0].shading = ShadingMode::Gouraud;
        assert!(plan(&gouraud, &limits, &MeshCache::default()).is_none());
    }
}
