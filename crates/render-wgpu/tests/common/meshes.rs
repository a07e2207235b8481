//! Procedural meshes (counter-clockwise front faces seen from outside).

use glam::Vec3;
use material::Mesh;
use std::f32::consts::PI;

/// A UV sphere of `radius` with smooth normals.
pub fn sphere(radius: f32, segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh::default();
    for i in 0..=rings {
        let theta = PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = 2.0 * PI * j as f32 / segments as f32;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            m.positions.push(n * radius);
            m.normals.push(n);
        }
    }
    let row = segments + 1;
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (i * row + j, (i + 1) * row + j, (i + 1) * row + j + 1, i * row + j + 1);
            if i != 0 {
                m.indices.extend([a, b, d]);
            }
            if i != rings - 1 {
                m.indices.extend([d, b, c]);
            }
        }
    }
    m
}

/// An axis-aligned cube of half side `half`, one normal per face.
pub fn cube(half: f32) -> Mesh {
    let mut m = Mesh::default();
    for axis in 0..3 {
        for sign in [1.0f32, -1.0] {
            let mut n = Vec3::ZERO;
            n[axis] = sign;
            let (u, v) = (Vec3::AXES[(axis + 1) % 3] * sign, Vec3::AXES[(axis + 2) % 3]);
            let base = m.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push((n + u * a + v * b) * half);
                m.normals.push(n);
            }
            m.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    m
}

/// A square of side `size` in the XZ plane facing +Y, `cells`×`cells` quads.
pub fn plane(size: f32, cells: u32) -> Mesh {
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
            m.indices.extend([at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    m
}

/// `mesh` with a colour per vertex derived from its position.
pub fn colored(mut mesh: Mesh) -> Mesh {
    let colors = mesh
        .positions
        .iter()
        .map(|p| Vec3::new(0.5 + 0.5 * p.x.sin(), 0.5 + 0.5 * (p.y * 2.0).cos(), 0.6 + 0.4 * p.z.sin()))
        .collect();
    mesh.colors = Some(colors);
    mesh
}

#[cfg(test)]
mod tests {}
