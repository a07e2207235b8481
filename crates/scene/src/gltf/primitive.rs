//! One glTF primitive → one [`Mesh`]: indices, triangulation, normals, vertex colours, texture
//! coordinates and tangents.

use glam::{Vec2, Vec3, Vec4};
use gltf::Primitive;
use gltf::accessor::DataType;
use gltf::mesh::{Mode, Semantic};
use material::Mesh;

use super::accessor::{self, COLORS, INDICES, TANGENTS, TEXCOORDS, VEC3_F32};

/// What a primitive became.
pub enum PrimitiveOut {
    /// A triangle mesh.
    Mesh(Mesh),
    /// Points or lines: not drawn; the reason.
    Skipped(String),
}

/// Turns `indices` of `mode` into a triangle list (glTF 2.0 §3.7.2.1: strip triangle i is
/// `{v_i, v_(i+1+i%2), v_(i+2−i%2)}`, fan triangle i is `{v_(i+1), v_(i+2), v_0}`).
pub fn triangulate(mode: Mode, indices: &[u32]) -> Result<Vec<u32>, String> {
    let n = indices.len();
    match mode {
        Mode::Triangles if n.is_multiple_of(3) => Ok(indices.to_vec()),
        Mode::Triangles => Err(format!("{n} indices (or vertices) is not a multiple of 3")),
        Mode::TriangleStrip => Ok((0..n.saturating_sub(2))
            .flat_map(|i| [indices[i], indices[i + 1 + i % 2], indices[i + 2 - i % 2]])
            .collect()),
        Mode::TriangleFan => {
            Ok((0..n.saturating_sub(2)).flat_map(|i| [indices[i + 1], indices[i + 2], indices[0]]).collect())
        }
        other => Err(format!("mode {other:?} is not a triangle mode")),
    }
}

/// Area-weighted vertex normals: each triangle adds its unnormalised cross product (twice its
/// area along its normal) to its three vertices.
pub fn compute_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0] as usize, t[1] as usize, t[2] as usize];
        let (Some(&pa), Some(&pb), Some(&pc)) = (positions.get(a), positions.get(b), positions.get(c)) else {
            continue;
        };
        let n = (pb - pa).cross(pc - pa);
        for i in [a, b, c] {
            normals[i] += n;
        }
    }
    normals.into_iter().map(|n| n.normalize_or_zero()).collect()
}

fn finite<T>(v: &[T], is_finite: impl Fn(&T) -> bool, what: &str) -> Result<(), String> {
    match v.iter().position(|p| !is_finite(p)) {
        Some(i) => Err(format!("{what}: element {i} is not finite")),
        None => Ok(()),
    }
}

/// Reads one primitive; `buffers` are the loaded buffers, `what` names the primitive in the
/// skip message (errors leave naming it to the caller).
pub fn read(prim: &Primitive, buffers: &[Vec<u8>], what: &str) -> Result<PrimitiveOut, String> {
    let mode = prim.mode();
    if !matches!(mode, Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
        return Ok(PrimitiveOut::Skipped(format!("{what}: mode {mode:?} is not drawn (triangles only)")));
    }
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let pos_acc = prim.get(&Semantic::Positions).ok_or_else(|| "no POSITION attribute".to_string())?;
    accessor::check(&pos_acc, VEC3_F32, buffers, "POSITION")?;
    let n = pos_acc.count();
    let positions: Vec<Vec3> =
        reader.read_positions().ok_or_else(|| "POSITION unreadable".to_string())?.map(Vec3::from).collect();
    finite(&positions, |p| p.is_finite(), "POSITION")?;
    let same_count = |acc: &gltf::Accessor, name: &str| {
        if acc.count() == n {
            Ok(())
        } else {
            Err(format!("{name}: count {} differs from POSITION's {n}", acc.count()))
        }
    };
    let mut normals = None;
    if let Some(acc) = prim.get(&Semantic::Normals) {
        accessor::check(&acc, VEC3_F32, buffers, "NORMAL")?;
        same_count(&acc, "NORMAL")?;
        let v: Vec<Vec3> =
            reader.read_normals().ok_or_else(|| "NORMAL unreadable".to_string())?.map(Vec3::from).collect();
        finite(&v, |p| p.is_finite(), "NORMAL")?;
        normals = Some(v);
    }
    let mut colors = None;
    if let Some(acc) = prim.get(&Semantic::Colors(0)) {
        accessor::check(&acc, COLORS, buffers, "COLOR_0")?;
        same_count(&acc, "COLOR_0")?;
        let v: Vec<Vec3> = reader
            .read_colors(0)
            .ok_or_else(|| "COLOR_0 unreadable".to_string())?
            .into_rgb_f32()
            .map(Vec3::from)
            .collect();
        finite(&v, |p| p.is_finite(), "COLOR_0")?;
        colors = Some(v);
    }
    let indices: Vec<u32> = match prim.indices() {
        Some(acc) => {
            accessor::check(&acc, INDICES, buffers, "indices")?;
            let v: Vec<u32> =
                reader.read_indices().ok_or_else(|| "indices unreadable".to_string())?.into_u32().collect();
            if let Some((at, i)) = v.iter().enumerate().find(|(_, i)| **i as usize >= n) {
                return Err(format!("indices: index {i} at position {at} is out of range ({n} vertices)"));
            }
            v
        }
        None => (0..n as u32).collect(),
    };
    let indices = triangulate(mode, &indices)?;
    let uv0 = texcoords(prim, buffers, 0, n)?;
    let uv1 = texcoords(prim, buffers, 1, n)?;
    // glTF 2.0 §3.7.2.1: without NORMAL, the TANGENTs given are ignored.
    let tangents = if normals.is_some() { tangents(prim, buffers, n)? } else { None };
    let normals = normals.unwrap_or_else(|| compute_normals(&positions, &indices));
    let mesh = Mesh { positions, normals, colors, indices, uv0, uv1, tangents };
    mesh.validate().map_err(|e| e.to_string())?;
    Ok(PrimitiveOut::Mesh(mesh))
}

/// `TEXCOORD_<set>`, if present: float, or normalized unsigned byte or short (read as
/// `value / 255` or `value / 65535`).
fn texcoords(prim: &Primitive, buffers: &[Vec<u8>], set: u32, n: usize) -> Result<Option<Vec<Vec2>>, String> {
    let name = format!("TEXCOORD_{set}");
    let Some(acc) = prim.get(&Semantic::TexCoords(set)) else { return Ok(None) };
    accessor::check(&acc, TEXCOORDS, buffers, &name)?;
    if acc.count() != n {
        return Err(format!("{name}: count {} differs from POSITION's {n}", acc.count()));
    }
    if acc.data_type() != DataType::F32 && !acc.normalized() {
        return Err(format!("{name} (accessor {}): integer texture coordinates must be normalized", acc.index()));
    }
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let unreadable = || format!("{name} unreadable");
    let v: Vec<Vec2> = reader.read_tex_coords(set).ok_or_else(unreadable)?.into_f32().map(Vec2::from).collect();
    finite(&v, |p| p.is_finite(), &name)?;
    Ok(Some(v))
}

/// `TANGENT`, if present: xyz as given (normalised), w made ±1 (its sign).
fn tangents(prim: &Primitive, buffers: &[Vec<u8>], n: usize) -> Result<Option<Vec<Vec4>>, String> {
    let Some(acc) = prim.get(&Semantic::Tangents) else { return Ok(None) };
    accessor::check(&acc, TANGENTS, buffers, "TANGENT")?;
    if acc.count() != n {
        return Err(format!("TANGENT: count {} differs from POSITION's {n}", acc.count()));
    }
    let reader = prim.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let v: Vec<Vec4> =
        reader.read_tangents().ok_or_else(|| "TANGENT unreadable".to_string())?.map(Vec4::from).collect();
    finite(&v, |p| p.is_finite(), "TANGENT")?;
    let unit = |t: &Vec4| t.truncate().normalize_or(Vec3::X).extend(if t.w < 0.0 { -1.0 } else { 1.0 });
    Ok(Some(v.iter().map(unit).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strips_alternate_winding_and_fans_share_the_first_vertex() {
        assert_eq!(triangulate(Mode::TriangleStrip, &[0, 1, 2, 3, 4]).unwrap(), [0, 1, 2, 1, 3, 2, 2, 3, 4]);
        assert_eq!(triangulate(Mode::TriangleFan, &[0, 1, 2, 3]).unwrap(), [1, 2, 0, 2, 3, 0]);
        assert_eq!(triangulate(Mode::TriangleStrip, &[0, 1]).unwrap(), Vec::<u32>::new());
        assert!(triangulate(Mode::Triangles, &[0, 1]).is_err());
    }

    #[test]
    fn computed_normals_are_area_weighted() {
        // Two triangles share vertex 0: a large one facing +Z and a small one facing +X.
        let p = [Vec3::ZERO, Vec3::new(4.0, 0.0, 0.0), Vec3::new(0.0, 4.0, 0.0), Vec3::new(0.0, 0.0, -1.0)];
        let n = compute_normals(&p, &[0, 1, 2, 0, 2, 3]);
        let expected = (Vec3::new(0.0, 0.0, 16.0) + Vec3::new(-4.0, 0.0, 0.0)).normalize();
        assert!((n[0] - expected).length() < 1e-6, "{:?}", n[0]);
        assert_eq!(n[1], Vec3::Z);
    }
}
