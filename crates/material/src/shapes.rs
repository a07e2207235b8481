//! Simple procedural meshes, for games, examples, tests and benchmarks, on either backend:
//! [`uv_sphere`], [`cube`], [`plane`] and [`torus`].
//!
//! Every mesh is closed where its shape is (sphere, cube, torus), shares vertices exactly
//! between neighbouring triangles (except the cube, whose faces have their own normals), and
//! winds its triangles counter-clockwise seen from outside (the front face), so it suits
//! watertightness and culling tests. Normals are unit length.
//!
//! ```
//! use material::shapes;
//! let ring = shapes::torus(1.0, 0.25, 32, 12);
//! assert_eq!(ring.triangle_count(), 2 * 32 * 12);
//! ring.validate().unwrap();
//! ```

use crate::Mesh;
use glam::Vec3;
use std::f32::consts::PI;

/// Appends triangle (a, b, c), swapped if needed so that its winding faces `outward`.
fn push_tri(mesh: &mut Mesh, [a, b, c]: [u32; 3], outward: Vec3) {
    let p = |i: u32| mesh.positions[i as usize];
    let n = (p(b) - p(a)).cross(p(c) - p(a));
    mesh.indices.extend(if n.dot(outward) >= 0.0 { [a, b, c] } else { [a, c, b] });
}

/// A sphere of `radius` around the origin: `segments` around (≥ 3), `rings` from pole to pole
/// (≥ 2), with one vertex per pole; smooth normals.
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let mut m = Mesh::default();
    let mut vertex = |p: Vec3| {
        m.positions.push(p * radius);
        m.normals.push(p);
    };
    vertex(Vec3::Y);
    for i in 1..rings {
        let theta = PI * i as f32 / rings as f32;
        for j in 0..segments {
            let phi = 2.0 * PI * j as f32 / segments as f32;
            vertex(Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin()));
        }
    }
    vertex(Vec3::NEG_Y);
    let bottom = m.positions.len() as u32 - 1;
    let at = |i: u32, j: u32| 1 + (i - 1) * segments + j % segments;
    for j in 0..segments {
        let centre = |m: &Mesh, t: [u32; 3]| t.iter().map(|&i| m.positions[i as usize]).sum::<Vec3>();
        let top = [0, at(1, j), at(1, j + 1)];
        let c = centre(&m, top);
        push_tri(&mut m, top, c);
        let bot = [bottom, at(rings - 1, j + 1), at(rings - 1, j)];
        let c = centre(&m, bot);
        push_tri(&mut m, bot, c);
        for i in 1..rings - 1 {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                let c = centre(&m, t);
                push_tri(&mut m, t, c);
            }
        }
    }
    m
}

/// An axis-aligned cube with half side `half` around the origin: 24 vertices (4 per face, with
/// the face's normal), 12 triangles. Each face maps the whole texture (`uv0`), unmirrored seen
/// from outside, with tangents along +u.
pub fn cube(half: f32) -> Mesh {
    let mut m = Mesh::default();
    let (mut uvs, mut tangents) = (Vec::new(), Vec::new());
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            let (u, v) = (Vec3::AXES[(axis + 1) % 3], Vec3::AXES[(axis + 2) % 3]);
            let base = m.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push((n + u * a + v * b) * half);
                m.normals.push(n);
                // u along sign·u (so that −faces are not mirrored), image up along +v.
                uvs.push(glam::Vec2::new((sign * a + 1.0) / 2.0, (1.0 - b) / 2.0));
                tangents.push((u * sign).extend(1.0));
            }
            push_tri(&mut m, [base, base + 1, base + 2], n);
            push_tri(&mut m, [base, base + 2, base + 3], n);
        }
    }
    m.uv0 = Some(uvs);
    m.tangents = Some(tangents);
    m
}

/// A square in the XZ plane (normal +Y) of side `size` centred on the origin, split into
/// `cells`×`cells` quads. It maps the whole texture (`uv0`: u along +X, v along +Z, so the
/// image's top is at −Z), with tangents along +X.
pub fn plane(size: f32, cells: u32) -> Mesh {
    let cells = cells.max(1);
    let mut m = Mesh::default();
    for i in 0..=cells {
        for j in 0..=cells {
            let (x, z) = (i as f32 / cells as f32 - 0.5, j as f32 / cells as f32 - 0.5);
            m.positions.push(Vec3::new(x * size, 0.0, z * size));
            m.normals.push(Vec3::Y);
        }
    }
    let n = m.positions.len();
    m.uv0 = Some(m.positions.iter().map(|p| glam::Vec2::new(p.x / size + 0.5, p.z / size + 0.5)).collect());
    m.tangents = Some(vec![glam::Vec4::new(1.0, 0.0, 0.0, 1.0); n]);
    let at = |i: u32, j: u32| i * (cells + 1) + j;
    for i in 0..cells {
        for j in 0..cells {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            push_tri(&mut m, [q[0], q[1], q[2]], Vec3::Y);
            push_tri(&mut m, [q[0], q[2], q[3]], Vec3::Y);
        }
    }
    m
}

/// A torus around the Y axis: the tube's centre circle has radius `major`, the tube radius
/// `minor`; `segments` around the axis (≥ 3) and `sides` around the tube (≥ 3), with smooth
/// normals. The seams share vertices, so the surface is closed.
pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Mesh {
    let (segments, sides) = (segments.max(3), sides.max(3));
    let mut m = Mesh::default();
    for i in 0..segments {
        let u = 2.0 * PI * i as f32 / segments as f32;
        let (su, cu) = u.sin_cos();
        for j in 0..sides {
            let v = 2.0 * PI * j as f32 / sides as f32;
            let (sv, cv) = v.sin_cos();
            let n = Vec3::new(cv * cu, sv, -cv * su);
            m.positions.push(Vec3::new(major * cu, 0.0, -major * su) + minor * n);
            m.normals.push(n);
        }
    }
    let at = |i: u32, j: u32| (i % segments) * sides + j % sides;
    for i in 0..segments {
        for j in 0..sides {
            let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
                // Outward: from the tube's centre circle towards the triangle.
                let c: Vec3 = t.iter().map(|&k| m.positions[k as usize]).sum::<Vec3>() / 3.0;
                let ring = Vec3::new(c.x, 0.0, c.z).normalize_or_zero() * major;
                push_tri(&mut m, t, c - ring);
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    use std::collections::HashMap;

    /// Checks validity, unit normals and that each triangle faces `outward(centroid)`.
    fn check_outward(m: &Mesh, outward: impl Fn(Vec3) -> Vec3) {
        m.validate().unwrap();
        assert!(m.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
        for t in m.indices.chunks_exact(3) {
            let p = [t[0], t[1], t[2]].map(|i| m.positions[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            assert!(n.length() > 0.0, "degenerate triangle {t:?}");
            assert!(n.dot(outward((p[0] + p[1] + p[2]) / 3.0)) > 0.0, "{t:?} faces inward");
        }
    }

    /// Every edge of a closed mesh is used exactly twice, once in each direction.
    fn check_closed(m: &Mesh) {
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for t in m.indices.chunks_exact(3) {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
            }
        }
        assert!(edges.values().all(|&v| v == 0), "an edge is open or used twice the same way");
    }

    #[test]
    fn shapes_are_valid_and_face_outward() {
        let s = uv_sphere(2.0, 16, 8);
        assert_eq!(s.positions.len(), 2 + 16 * 7);
        assert_eq!(s.triangle_count(), 2 * 16 * 7);
        check_outward(&s, |c| c);
        check_closed(&s);
        let c = cube(0.5);
        assert_eq!(c.triangle_count(), 12);
        check_outward(&c, |c| c);
        let p = plane(4.0, 3);
        assert_eq!(p.triangle_count(), 18);
        check_outward(&p, |_| Vec3::Y);
        let t = torus(1.0, 0.25, 24, 8);
        assert_eq!((t.positions.len(), t.triangle_count()), (24 * 8, 2 * 24 * 8));
        check_outward(&t, |c| c - Vec3::new(c.x, 0.0, c.z).normalize() * 1.0);
        check_closed(&t);
        assert!(
            t.positions
                .iter()
                .all(|p| ((Vec3::new(p.x, 0.0, p.z).length() - 1.0).powi(2) + p.y * p.y - 0.0625).abs() < 1e-5)
        );
    }
}
