//! Small procedural meshes for tests, benchmarks and examples.
//!
//! Every mesh is closed where its shape is (sphere, cube), shares vertices exactly between
//! neighbouring triangles, and winds its triangles counter-clockwise seen from outside (the
//! front face), so it suits watertightness and culling tests.

use glam::Vec3;
use material::Mesh;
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
/// the face's normal), 12 triangles.
pub fn cube(half: f32) -> Mesh {
    let mut m = Mesh::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            let (u, v) = (Vec3::AXES[(axis + 1) % 3], Vec3::AXES[(axis + 2) % 3]);
            let base = m.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push((n + u * a + v * b) * half);
                m.normals.push(n);
            }
            push_tri(&mut m, [base, base + 1, base + 2], n);
            push_tri(&mut m, [base, base + 2, base + 3], n);
        }
    }
    m
}

/// A square in the XZ plane (normal +Y) of side `size` centred on the origin, split into
/// `cells`×`cells` quads.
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

#[cfg(test)]
mod tests {
    use super::*;

    fn check_outward(m: &Mesh, centre_outward: bool) {
        m.validate().unwrap();
        for t in m.indices.chunks_exact(3) {
            let p = [t[0], t[1], t[2]].map(|i| m.positions[i as usize]);
            let n = (p[1] - p[0]).cross(p[2] - p[0]);
            assert!(n.length() > 0.0, "degenerate triangle {t:?}");
            let out = if centre_outward { p[0] + p[1] + p[2] } else { Vec3::Y };
            assert!(n.dot(out) > 0.0, "{t:?} faces inward");
        }
    }

    #[test]
    fn shapes_are_valid_and_face_outward() {
        let s = uv_sphere(2.0, 16, 8);
        assert_eq!(s.positions.len(), 2 + 16 * 7);
        assert_eq!(s.triangle_count(), 2 * 16 * 7);
        check_outward(&s, true);
        let c = cube(0.5);
        assert_eq!(c.triangle_count(), 12);
        check_outward(&c, true);
        let p = plane(4.0, 3);
        assert_eq!(p.triangle_count(), 18);
        check_outward(&p, false);
    }
}
