//! Indexed triangle meshes and their validation.

use glam::Vec3;

/// An indexed triangle mesh: per-vertex positions and normals (model space), optional vertex
/// colours that modulate the diffuse colour, and a triangle list of indices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Optional vertex colours (linear RGB), one per position; they multiply m_d.
    pub colors: Option<Vec<Vec3>>,
    /// Triangle list: three indices per triangle, counter-clockwise front faces.
    pub indices: Vec<u32>,
}

/// Why a mesh is malformed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MeshError {
    /// The normal (or colour) array's length differs from the position array's.
    #[error("mesh has {positions} positions but {found} {what}")]
    Length {
        /// The other array: `normals` or `colors`.
        what: &'static str,
        /// Number of positions.
        positions: usize,
        /// Length of the other array.
        found: usize,
    },
    /// The index count is not a multiple of 3.
    #[error("mesh has {0} indices, not a multiple of 3")]
    IndexCount(usize),
    /// An index points past the vertices.
    #[error("mesh index {index} at position {at} is out of range ({vertices} vertices)")]
    IndexRange {
        /// Where in the index array.
        at: usize,
        /// The index.
        index: u32,
        /// Number of vertices.
        vertices: usize,
    },
}

impl Mesh {
    /// Checks the invariants the backends rely on; backends skip (never panic on) meshes that fail.
    pub fn validate(&self) -> Result<(), MeshError> {
        let n = self.positions.len();
        if self.normals.len() != n {
            return Err(MeshError::Length { what: "normals", positions: n, found: self.normals.len() });
        }
        if let Some(c) = &self.colors
            && c.len() != n
        {
            return Err(MeshError::Length { what: "colors", positions: n, found: c.len() });
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError::IndexCount(self.indices.len()));
        }
        if let Some((at, &index)) = self.indices.iter().enumerate().find(|(_, i)| **i as usize >= n) {
            return Err(MeshError::IndexRange { at, index, vertices: n });
        }
        Ok(())
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}
