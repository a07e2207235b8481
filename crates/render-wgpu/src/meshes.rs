//! Mesh buffers, uploaded once per mesh and kept while the mesh is alive: the vertices (vertex
//! attributes of indexed draws, storage of flat draws) and the indices (index buffer and storage).
//!
//! A mesh whose vertex or index buffer would exceed the device's storage-binding limit (128 MiB
//! on lavapipe: about 3.7 M vertices) is split into parts, runs of whole triangles in their
//! order, each with its own compacted vertices, drawn one after the other: the image is the
//! same, and a 10-million-triangle mesh renders on any device.
//!
//! Textured draws also read texture coordinates (both sets in one `vec4` per vertex, zero for
//! a set the mesh lacks) and, for normal maps, tangents: each is uploaded when a textured draw
//! first needs it, never for a mesh that only untextured draws use.

use crate::GpuError;
use glam::Vec3;
use material::Mesh;
use std::collections::HashMap;
use std::sync::{Arc, Weak};
use wgpu::util::DeviceExt;

/// Floats per vertex in the vertex buffer: position, normal, colour.
const FLOATS_PER_VERTEX: usize = 9;

/// The vertex buffer as the indexed (Gouraud, Phong, depth) pipelines read it: position,
/// normal and colour at locations 0, 1 and 2 (`VertexIn` in render.wgsl). Attributes rather
/// than loads from storage: lavapipe loads storage at a per-vertex index lane by lane, with a
/// branch per lane and component, and fetches attributes in its own vertex-fetch code.
pub(crate) const VERTEX_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: (FLOATS_PER_VERTEX * 4) as wgpu::BufferAddress,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x3],
};

/// One uploaded part of a mesh (the whole mesh when it fits the device's limits).
#[derive(Debug)]
pub(crate) struct MeshPart {
    pub bind_group: wgpu::BindGroup,
    /// The indices, also bound as the index buffer of indexed (Gouraud and Phong) draws.
    pub indices: wgpu::Buffer,
    pub vertex_count: u32,
    /// The vertices, also bound as the vertex buffer of indexed draws ([`VERTEX_LAYOUT`]).
    pub vertices: wgpu::Buffer,
    /// The mesh vertices of a part of a split mesh, in its order (`None`: every vertex).
    subset: Option<Vec<u32>>,
    /// What textured draws read, once one has drawn the mesh.
    pub textured: Option<TexturedPart>,
}

impl MeshPart {
    /// Uploads the part's texture coordinates unless they are, and its tangents when
    /// `tangents` unless they are, and rebinds what changed (`zeros` where the mesh has none).
    fn ensure_textured(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        mesh: &Mesh,
        tangents: bool,
        zeros: &wgpu::Buffer,
    ) {
        let has_tangents = self.textured.as_ref().is_some_and(|t| t.tangents.is_some());
        if self.textured.is_some() && (has_tangents || !tangents) {
            return;
        }
        let old = self.textured.take();
        let uvs = match old.as_ref() {
            Some(t) => t.uvs.clone(),
            None => upload_uvs(device, mesh, self.subset.as_deref()),
        };
        let tangents = match old.and_then(|t| t.tangents) {
            Some(b) => Some(b),
            None if tangents => upload_tangents(device, mesh, self.subset.as_deref()),
            None => None,
        };
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("kappa mesh textured"),
            layout,
            entries: &[
                storage_entry(0, &self.vertices),
                storage_entry(1, &self.indices),
                storage_entry(2, uvs.as_ref().unwrap_or(zeros)),
                storage_entry(3, tangents.as_ref().unwrap_or(zeros)),
            ],
        });
        self.textured = Some(TexturedPart { bind_group, uvs, tangents });
    }
}

fn storage_entry(binding: u32, buffer: &wgpu::Buffer) -> wgpu::BindGroupEntry<'_> {
    wgpu::BindGroupEntry { binding, resource: buffer.as_entire_binding() }
}

/// The texture coordinates and tangents of a part, and its bind group for textured pipelines.
#[derive(Debug)]
pub(crate) struct TexturedPart {
    pub bind_group: wgpu::BindGroup,
    /// `None` when the mesh has no texture coordinates (the shaders read zeros).
    uvs: Option<wgpu::Buffer>,
    /// `None` until a draw with a normal map needs them, or when the mesh has none.
    tangents: Option<wgpu::Buffer>,
}

/// One uploaded mesh: its parts, in triangle order.
#[derive(Debug)]
pub(crate) struct MeshBuffers {
    pub parts: Vec<MeshPart>,
    /// The box of its positions ([`local_bounds`]), kept for light culling.
    bounds: Option<(Vec3, Vec3)>,
}

/// The model-space box around `mesh`'s finite positions; `None` when it has none. (It only
/// decides whether a frame's light culling could leave a light out: see `cull::plan`.)
pub(crate) fn local_bounds(mesh: &Mesh) -> Option<(Vec3, Vec3)> {
    let (mut lo, mut hi) = (Vec3::INFINITY, Vec3::NEG_INFINITY);
    for p in mesh.positions.iter().filter(|p| p.is_finite()) {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    lo.cmple(hi).all().then_some((lo, hi))
}

#[derive(Debug)]
struct Entry {
    /// Held weakly: while it is alive the mesh cannot change (an `Arc` with weak references
    /// refuses `get_mut`), so the buffers stay valid; when it dies the entry is dropped.
    mesh: Weak<Mesh>,
    buffers: MeshBuffers,
}

/// The meshes seen in recent frames, by identity.
#[derive(Debug, Default)]
pub(crate) struct MeshCache {
    entries: HashMap<usize, Entry>,
    /// A zeroed 16-byte storage buffer bound where a mesh lacks coordinates or tangents.
    zeros: Option<wgpu::Buffer>,
}

fn key(mesh: &Arc<Mesh>) -> usize {
    Arc::as_ptr(mesh) as usize
}

impl MeshCache {
    /// Uploads `mesh` unless it is cached. The mesh must be valid and have triangles.
    pub fn ensure(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        mesh: &Arc<Mesh>,
    ) -> Result<(), GpuError> {
        let k = key(mesh);
        if let Some(e) = self.entries.get(&k)
            && e.mesh.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh))
        {
            return Ok(());
        }
        let buffers = upload(device, layout, mesh)?;
        self.entries.insert(k, Entry { mesh: Arc::downgrade(mesh), buffers });
        Ok(())
    }

    /// Uploads what a textured draw of `mesh` (already [`MeshCache::ensure`]d) reads: its
    /// texture coordinates, and its tangents when `tangents` (a draw that uses its normal map).
    pub fn ensure_textured(
        &mut self,
        device: &wgpu::Device,
        layout: &wgpu::BindGroupLayout,
        mesh: &Arc<Mesh>,
        tangents: bool,
    ) {
        let zeros = self.zeros.get_or_insert_with(|| {
            device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("kappa zeros"),
                contents: &[0; 16],
                usage: wgpu::BufferUsages::STORAGE,
            })
        });
        let Some(entry) = self.entries.get_mut(&key(mesh)) else { return };
        let want_tangents = tangents && mesh.tangents.is_some();
        for part in &mut entry.buffers.parts {
            part.ensure_textured(device, layout, mesh, want_tangents, zeros);
        }
    }

    /// [`local_bounds`] of `mesh`: kept from its upload when it is cached, else computed.
    pub fn bounds(&self, mesh: &Arc<Mesh>) -> Option<(Vec3, Vec3)> {
        match self.entries.get(&key(mesh)) {
            Some(e) if e.mesh.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh)) => e.buffers.bounds,
            _ => local_bounds(mesh),
        }
    }

    pub fn get(&self, mesh: &Arc<Mesh>) -> Option<&MeshBuffers> {
        self.entries.get(&key(mesh)).map(|e| &e.buffers)
    }

    /// Drops the buffers of meshes that no longer exist.
    pub fn prune(&mut self) {
        self.entries.retain(|_, e| e.mesh.strong_count() > 0);
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }
}

/// Checks that a buffer of `bytes` fits the device's storage-binding and buffer limits.
pub(crate) fn check_storage(device: &wgpu::Device, what: &'static str, bytes: u64) -> Result<(), GpuError> {
    let limits = device.limits();
    let allowed = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    if bytes > allowed {
        return Err(GpuError::LimitExceeded { what, needed: bytes, allowed });
    }
    Ok(())
}

/// The largest buffer the shaders can bind as storage.
pub(crate) fn storage_limit(device: &wgpu::Device) -> u64 {
    let limits = device.limits();
    limits.max_storage_buffer_binding_size.min(limits.max_buffer_size)
}

fn upload(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, mesh: &Mesh) -> Result<MeshBuffers, GpuError> {
    let limit = storage_limit(device);
    let vertex_bytes = (mesh.positions.len() as u64) * (FLOATS_PER_VERTEX as u64) * 4;
    let index_bytes = mesh.indices.len() as u64 * 4;
    if vertex_bytes <= limit && index_bytes <= limit {
        let all: Vec<u32> = (0..mesh.positions.len() as u32).collect();
        let mut part = upload_part(device, layout, mesh, &all, &mesh.indices)?;
        part.subset = None;
        return Ok(MeshBuffers { parts: vec![part], bounds: local_bounds(mesh) });
    }
    let max_vertices = (limit / (FLOATS_PER_VERTEX as u64 * 4)).max(3) as usize;
    let max_indices = ((limit / 4) as usize / 3 * 3).max(3);
    let parts = split(mesh, max_vertices, max_indices)
        .into_iter()
        .map(|(vertices, indices)| upload_part(device, layout, mesh, &vertices, &indices))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(MeshBuffers { parts, bounds: local_bounds(mesh) })
}

/// Splits a mesh's triangles, in order, into parts of at most `max_vertices` distinct vertices
/// and `max_indices` indices: each part is its vertices (indices into the mesh) and its
/// triangles re-indexed into them.
pub(crate) fn split(mesh: &Mesh, max_vertices: usize, max_indices: usize) -> Vec<(Vec<u32>, Vec<u32>)> {
    const NONE: u32 = u32::MAX;
    let mut local = vec![NONE; mesh.positions.len()];
    let mut parts = Vec::new();
    let (mut vertices, mut indices): (Vec<u32>, Vec<u32>) = (Vec::new(), Vec::new());
    for tri in mesh.indices.chunks_exact(3) {
        let new = tri.iter().filter(|&&v| local[v as usize] == NONE).count();
        if vertices.len() + new > max_vertices || indices.len() + 3 > max_indices {
            for &v in &vertices {
                local[v as usize] = NONE;
            }
            parts.push((std::mem::take(&mut vertices), std::mem::take(&mut indices)));
        }
        for &v in tri {
            if local[v as usize] == NONE {
                local[v as usize] = vertices.len() as u32;
                vertices.push(v);
            }
            indices.push(local[v as usize]);
        }
    }
    if !indices.is_empty() {
        parts.push((vertices, indices));
    }
    parts
}

/// Uploads the mesh vertices `vertices` (indices into the mesh) and `indices` (into
/// `vertices`) as one part.
fn upload_part(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    mesh: &Mesh,
    vertices: &[u32],
    indices: &[u32],
) -> Result<MeshPart, GpuError> {
    let vertex_bytes = (vertices.len() as u64) * (FLOATS_PER_VERTEX as u64) * 4;
    check_storage(device, "mesh vertex buffer (bytes)", vertex_bytes)?;
    check_storage(device, "mesh index buffer (bytes)", indices.len() as u64 * 4)?;
    let vertex_count = u32::try_from(indices.len()).map_err(|_| GpuError::LimitExceeded {
        what: "indices per mesh",
        needed: indices.len() as u64,
        allowed: u32::MAX.into(),
    })?;
    let mut data = Vec::with_capacity(vertices.len() * FLOATS_PER_VERTEX);
    for &v in vertices {
        let i = v as usize;
        let color = mesh.colors.as_ref().and_then(|c| c.get(i).copied()).unwrap_or(glam::Vec3::ONE);
        data.extend_from_slice(&mesh.positions[i].to_array());
        data.extend_from_slice(&mesh.normals[i].to_array());
        data.extend_from_slice(&color.to_array());
    }
    let storage = wgpu::BufferUsages::STORAGE;
    // Read as vertex attributes by the indexed draws' vertex shaders, as storage by the flat
    // draws and their compute pass (which read a triangle's three corners).
    let vertex_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("kappa vertices"),
        contents: bytemuck::cast_slice(&data),
        usage: storage | wgpu::BufferUsages::VERTEX,
    });
    let index_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("kappa indices"),
        contents: bytemuck::cast_slice(indices),
        usage: storage | wgpu::BufferUsages::INDEX,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kappa mesh"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: vertex_buffer.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: index_buffer.as_entire_binding() },
        ],
    });
    Ok(MeshPart {
        bind_group,
        indices: index_buffer,
        vertex_count,
        vertices: vertex_buffer,
        subset: Some(vertices.to_vec()),
        textured: None,
    })
}

/// The mesh vertices a part holds, in its order.
fn part_vertices(mesh: &Mesh, subset: Option<&[u32]>) -> Vec<usize> {
    match subset {
        Some(s) => s.iter().map(|&v| v as usize).collect(),
        None => (0..mesh.positions.len()).collect(),
    }
}

/// A storage buffer of one `vec4` per vertex of the part.
fn vec4_buffer(device: &wgpu::Device, label: &str, data: &[[f32; 4]]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytemuck::cast_slice(data),
        usage: wgpu::BufferUsages::STORAGE,
    })
}

/// Both texture-coordinate sets (uv0 in xy, uv1 in zw, zero for a set the mesh lacks), or
/// `None` when it has neither. A `vec4` is smaller than a vertex, so the part fits the limits.
fn upload_uvs(device: &wgpu::Device, mesh: &Mesh, subset: Option<&[u32]>) -> Option<wgpu::Buffer> {
    if mesh.uv0.is_none() && mesh.uv1.is_none() {
        return None;
    }
    let at = |set: u32, i: usize| mesh.uv(set).and_then(|u| u.get(i)).copied().unwrap_or(glam::Vec2::ZERO);
    let data: Vec<[f32; 4]> = part_vertices(mesh, subset)
        .into_iter()
        .map(|i| {
            let (a, b) = (at(0, i), at(1, i));
            [a.x, a.y, b.x, b.y]
        })
        .collect();
    Some(vec4_buffer(device, "kappa texture coordinates", &data))
}

/// The tangents (xyz, handedness w), or `None` when the mesh has none.
fn upload_tangents(device: &wgpu::Device, mesh: &Mesh, subset: Option<&[u32]>) -> Option<wgpu::Buffer> {
    let tangents = mesh.tangents.as_ref()?;
    let data: Vec<[f32; 4]> = part_vertices(mesh, subset)
        .into_iter()
        .map(|i| tangents.get(i).copied().unwrap_or(glam::Vec4::ZERO).to_array())
        .collect();
    Some(vec4_buffer(device, "kappa tangents", &data))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vertex_layout_reads_the_uploaded_floats_as_render_wgsl_declares_them() {
        // Upload order: position, normal, colour, nine floats a vertex.
        assert_eq!(VERTEX_LAYOUT.array_stride, 36);
        let read: Vec<(u32, u64, wgpu::VertexFormat)> =
            VERTEX_LAYOUT.attributes.iter().map(|a| (a.shader_location, a.offset, a.format)).collect();
        let f3 = wgpu::VertexFormat::Float32x3;
        assert_eq!(read, [(0, 0, f3), (1, 12, f3), (2, 24, f3)]);
        let wgsl = crate::shaders::RENDER_WGSL;
        for field in
            ["@location(0) position: vec3<f32>", "@location(1) normal: vec3<f32>", "@location(2) tint: vec3<f32>"]
        {
            assert!(wgsl.contains(field), "render.wgsl's VertexIn lacks `{field}`");
        }
        // The storage path of flat draws reads the same nine floats.
        assert!(wgsl.contains(&format!("let b = i * {FLOATS_PER_VERTEX}u;")));
    }

    #[test]
    fn a_mesh_box_holds_its_finite_positions_and_an_empty_mesh_has_none() {
        let mut mesh = material::shapes::uv_sphere(2.0, 16, 8);
        let (lo, hi) = local_bounds(&mesh).expect("a box");
        assert!(lo.abs_diff_eq(Vec3::splat(-2.0), 1e-5) && hi.abs_diff_eq(Vec3::splat(2.0), 1e-5), "{lo} {hi}");
        mesh.positions.push(Vec3::new(f32::NAN, 9.0, 0.0));
        mesh.positions.push(Vec3::new(0.0, f32::INFINITY, 0.0));
        mesh.positions.push(Vec3::new(0.5, 0.5, 7.0));
        assert_eq!(local_bounds(&mesh), Some((lo, hi.with_z(7.0))));
        mesh.positions.clear();
        assert_eq!(local_bounds(&mesh), None);
        // Not uploaded: the cache computes it.
        let mesh = Arc::new(material::shapes::uv_sphere(1.0, 8, 4));
        assert_eq!(MeshCache::default().bounds(&mesh), local_bounds(&mesh));
    }

    #[test]
    fn split_parts_keep_every_triangle_in_order_within_the_bounds() {
        let mesh = material::shapes::uv_sphere(1.0, 16, 8);
        for (max_v, max_i) in [(3, 3), (10, 30), (40, 12), (1000, 6000)] {
            let parts = split(&mesh, max_v, max_i);
            let mut rebuilt: Vec<Vec3> = Vec::new();
            for (vertices, indices) in &parts {
                assert!(vertices.len() <= max_v && indices.len() <= max_i && indices.len() % 3 == 0);
                rebuilt.extend(indices.iter().map(|&i| mesh.positions[vertices[i as usize] as usize]));
            }
            let original: Vec<Vec3> = mesh.indices.iter().map(|&i| mesh.positions[i as usize]).collect();
            assert_eq!(rebuilt, original, "max {max_v} vertices, {max_i} indices");
        }
        assert_eq!(split(&mesh, usize::MAX, usize::MAX).len(), 1);
    }
}
