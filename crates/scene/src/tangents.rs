//! Tangents for normal maps, generated with MikkTSpace (the algorithm glTF 2.0 names for
//! normal-mapped primitives without `TANGENT`), in glTF's convention.
//!
//! # Convention
//! A tangent (xyz, w) points along +u in model space, and the bitangent is B = w · (N × T)
//! ([`material::Mesh::tangents`]). glTF's normal maps have +Y *up* in the image, that is along
//! −v (v grows downwards), so B must follow −v: MikkTSpace is given the coordinates
//! (u, 1 − v), whose second axis grows upwards, and its sign is then glTF's w. An unmirrored
//! mapping (u to the right, v down, seen from the front) gets w = +1.
//!
//! MikkTSpace computes one tangent per triangle corner. Corners of one vertex that get different
//! tangents (at a UV seam, or where the mapping mirrors) split the vertex: the mesh returned
//! may have more vertices than the one given, each copy with all the attributes of the
//! original. Vertices no triangle uses, and the corners of degenerate triangles MikkTSpace
//! gives no tangent, get a unit vector perpendicular to the normal, w = +1.

use bevy_mikktspace::{Geometry, TangentSpace, generate_tangents};
use glam::{Vec2, Vec3, Vec4};
use material::Mesh;
use std::collections::HashMap;

/// Corner tangents this close (dot product of their directions, same handedness) are one.
const SAME: f32 = 0.9999;

struct Corners<'a> {
    mesh: &'a Mesh,
    uv: &'a [Vec2],
    tangents: Vec<Option<Vec4>>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[3 * face + vert] as usize
    }
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangle_count()
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.vertex(face, vert)].to_array()
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.uv[self.vertex(face, vert)];
        [uv.x, 1.0 - uv.y]
    }
    fn set_tangent(&mut self, t: Option<TangentSpace>, face: usize, vert: usize) {
        self.tangents[3 * face + vert] = t.map(|t| Vec4::from(t.tangent_encoded()));
    }
}

/// A unit tangent perpendicular to `n`, w = +1 (where MikkTSpace gives none).
fn fallback(n: Vec3) -> Vec4 {
    n.normalize_or(Vec3::Z).any_orthonormal_vector().extend(1.0)
}

fn same(a: Vec4, b: Vec4) -> bool {
    a.w.signum() == b.w.signum() && a.truncate().dot(b.truncate()) >= SAME
}

/// Appends a copy of vertex `v` (every attribute), with tangent `t`; returns its index.
fn split(mesh: &mut Mesh, tangents: &mut Vec<Vec4>, v: usize, t: Vec4) -> u32 {
    let i = mesh.positions.len() as u32;
    mesh.positions.push(mesh.positions[v]);
    mesh.normals.push(mesh.normals[v]);
    for a in [&mut mesh.uv0, &mut mesh.uv1].into_iter().flatten() {
        a.push(a[v]);
    }
    if let Some(c) = &mut mesh.colors {
        c.push(c[v]);
    }
    tangents.push(t);
    i
}

/// `mesh` with MikkTSpace tangents of texture-coordinate set `set` (see the module's
/// convention); any tangents it had are replaced. Fails when the mesh is invalid or has no such
/// set.
pub fn generate(mesh: &Mesh, set: u32) -> Result<Mesh, String> {
    mesh.validate().map_err(|e| e.to_string())?;
    let uv = mesh.uv(set).ok_or_else(|| format!("no texture coordinates TEXCOORD_{set} to build tangents from"))?;
    let finite = mesh.positions.iter().chain(&mesh.normals).all(|v| v.is_finite()) && uv.iter().all(|v| v.is_finite());
    if !finite {
        return Err("non-finite positions, normals or texture coordinates: no tangents can be built".into());
    }
    let mut corners = Corners { mesh, uv, tangents: vec![None; mesh.indices.len()] };
    // The crate's error type has no variant: generation always succeeds on a valid mesh.
    let _ = generate_tangents(&mut corners);
    let per_corner = corners.tangents;
    let mut out = Mesh { tangents: None, ..mesh.clone() };
    let mut chosen: Vec<Option<Vec4>> = vec![None; mesh.positions.len()];
    let mut tangents: Vec<Vec4> = Vec::new();
    let mut copies: HashMap<usize, Vec<(Vec4, u32)>> = HashMap::new();
    for (c, t) in per_corner.into_iter().enumerate() {
        let v = mesh.indices[c] as usize;
        let t = t.map_or_else(|| fallback(mesh.normals[v]), |t| t.truncate().normalize_or(Vec3::X).extend(t.w));
        match chosen[v] {
            None => chosen[v] = Some(t),
            Some(first) if same(first, t) => {}
            Some(_) => {
                let list = copies.entry(v).or_default();
                out.indices[c] = match list.iter().find(|(u, _)| same(*u, t)) {
                    Some(&(_, i)) => i,
                    None => {
                        let i = split(&mut out, &mut tangents, v, t);
                        list.push((t, i));
                        i
                    }
                };
            }
        }
    }
    let mut all: Vec<Vec4> = chosen.iter().zip(&mesh.normals).map(|(t, n)| t.unwrap_or_else(|| fallback(*n))).collect();
    all.extend(tangents);
    out.tangents = Some(all);
    out.validate().map_err(|e| e.to_string())?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use material::shapes;

    fn close(a: Vec4, b: Vec4) -> bool {
        (a - b).abs().max_element() < 1e-4
    }

    #[test]
    fn the_shapes_own_tangents_are_regenerated() {
        // The plane and the cube carry tangents written by hand in glTF's convention.
        for mesh in [shapes::plane(2.0, 3), shapes::cube(0.5)] {
            let expected = mesh.tangents.clone().unwrap();
            let got = generate(&Mesh { tangents: None, ..mesh.clone() }, 0).unwrap();
            assert_eq!(got.positions.len(), mesh.positions.len(), "no vertex split");
            for (g, e) in got.tangents.unwrap().iter().zip(&expected) {
                assert!(close(*g, *e), "{g} vs {e}");
            }
        }
    }

    #[test]
    fn a_mirrored_mapping_gets_w_minus_one_and_a_shared_vertex_splits() {
        // Two triangles of a quad in XY facing +Z share the edge 1–2; the second mirrors u.
        let mesh = Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)],
            normals: vec![Vec3::Z; 4],
            indices: vec![0, 1, 2, 2, 1, 3],
            // Unmirrored: u along +x, v along −y (down the image as y goes up).
            uv0: Some(vec![Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0), Vec2::new(-1.0, 0.0)]),
            ..Mesh::default()
        };
        let got = generate(&mesh, 0).unwrap();
        let t = got.tangents.as_ref().unwrap();
        assert!(close(t[0], Vec4::new(1.0, 0.0, 0.0, 1.0)), "{}", t[0]);
        // Vertex 3 only in the mirrored triangle: u along −x … the frame flips.
        assert_eq!(t[3].w, -1.0, "{}", t[3]);
        assert!(got.positions.len() > 4, "the shared vertices split");
        for tri in got.indices.chunks(3).skip(1) {
            assert!(tri.iter().all(|&i| t[i as usize].w == -1.0), "{tri:?}");
        }
    }

    #[test]
    fn a_mesh_without_the_set_or_with_non_finite_values_is_refused() {
        let m = shapes::uv_sphere(1.0, 8, 4);
        assert!(generate(&m, 0).unwrap_err().contains("TEXCOORD_0"));
        assert!(generate(&shapes::plane(1.0, 1), 1).unwrap_err().contains("TEXCOORD_1"));
        let mut nan = shapes::plane(1.0, 1);
        nan.uv0.as_mut().unwrap()[0].x = f32::NAN;
        assert!(generate(&nan, 0).unwrap_err().contains("non-finite"));
    }
}
