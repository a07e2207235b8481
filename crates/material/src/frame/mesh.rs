//! Indexed triangle meshes and their validation.

use glam::{Vec2, Vec3, Vec4};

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
    /// Optional texture coordinates, set 0 (glTF `TEXCOORD_0`), one per position (see
    /// [`crate::texture`] for their convention).
    pub uv0: Option<Vec<Vec2>>,
    /// Optional texture coordinates, set 1 (glTF `TEXCOORD_1`), one per position.
    pub uv1: Option<Vec<Vec2>>,
    /// Optional tangents for normal maps, one per position: xyz a unit vector along +u in model
    /// space, w = ±1 the handedness of the bitangent B = w · (N × T) (glTF `TANGENT`).
    pub tangents: Option<Vec<Vec4>>,
}

/// Why a mesh is malformed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MeshError {
    /// The normal (or colour) array's length differs from the position array's.
    #[error("mesh has {positions} positions but {found} {what}")]
    Length {
        /// The other array: `normals`, `colors`, `uv0`, `uv1` or `tangents`.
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
        let optional = [
            ("colors", self.colors.as_ref().map(Vec::len)),
            ("uv0", self.uv0.as_ref().map(Vec::len)),
            ("uv1", self.uv1.as_ref().map(Vec::len)),
            ("tangents", self.tangents.as_ref().map(Vec::len)),
        ];
        if let Some((what, Some(found))) = optional.into_iter().find(|(_, len)| len.is_some_and(|l| l != n)) {
            return Err(MeshError::Length { what, positions: n, found });
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError::IndexCount(self.indices.len()));
        }
        if let Some((at, &index)) = self.indices.iter().enumerate().find(|(_, i)| **i as usize >= n) {
            return Err(MeshError::IndexRange { at, index, vertices: n });
        }
        Ok(())
    }

    /// Texture coordinate set `set` (0 or 1; any other is set 0), if the mesh has it.
    pub fn uv(&self, set: u32) -> Option<&[Vec2]> {
        if set == 1 { self.uv1.as_deref() } else { self.uv0.as_deref() }
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}
