//! Mesh storage buffers, uploaded once per mesh and kept while the mesh is alive.

use crate::GpuError;
use material::Mesh;
use std::collections::HashMap;
use std::sync::{Arc, Weak};
use wgpu::util::DeviceExt;

/// Floats per vertex in the vertex storage buffer: position, normal, colour.
const FLOATS_PER_VERTEX: usize = 9;

/// One uploaded mesh.
#[derive(Debug)]
pub(crate) struct MeshBuffers {
    pub bind_group: wgpu::BindGroup,
    /// The indices, also bound as the index buffer of indexed (Gouraud and Phong) draws.
    pub indices: wgpu::Buffer,
    pub vertex_count: u32,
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

fn upload(device: &wgpu::Device, layout: &wgpu::BindGroupLayout, mesh: &Mesh) -> Result<MeshBuffers, GpuError> {
    let n = mesh.positions.len();
    let vertex_bytes = (n as u64) * (FLOATS_PER_VERTEX as u64) * 4;
    check_storage(device, "mesh vertex buffer (bytes)", vertex_bytes)?;
    check_storage(device, "mesh index buffer (bytes)", mesh.indices.len() as u64 * 4)?;
    let vertex_count = u32::try_from(mesh.indices.len()).map_err(|_| GpuError::LimitExceeded {
        what: "indices per mesh",
        needed: mesh.indices.len() as u64,
        allowed: u32::MAX.into(),
    })?;
    let mut data = Vec::with_capacity(n * FLOATS_PER_VERTEX);
    for i in 0..n {
        let color = mesh.colors.as_ref().and_then(|c| c.get(i).copied()).unwrap_or(glam::Vec3::ONE);
        data.extend_from_slice(&mesh.positions[i].to_array());
        data.extend_from_slice(&mesh.normals[i].to_array());
        data.extend_from_slice(&color.to_array());
    }
    let storage = wgpu::BufferUsages::STORAGE;
    let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("kappa vertices"),
        contents: bytemuck::cast_slice(&data),
        usage: storage,
    });
    let indices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("kappa indices"),
        contents: bytemuck::cast_slice(&mesh.indices),
        usage: storage | wgpu::BufferUsages::INDEX,
    });
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("kappa mesh"),
        layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: vertices.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: indices.as_entire_binding() },
        ],
    });
    Ok(MeshBuffers { bind_group, indices, vertex_count })
}
