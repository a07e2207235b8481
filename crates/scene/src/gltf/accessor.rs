//! Bounds and type checks of accessors, done before any data is read, so that reading can
//! neither panic nor allocate more than the buffers hold.

use gltf::accessor::{Accessor, DataType, Dimensions};
use gltf::buffer::View;

/// Checks that `[offset, offset + stride·(count − 1) + elem)` lies inside the view and the view
/// inside its buffer's data.
fn check_range(
    view: &View,
    buffers: &[Vec<u8>],
    offset: usize,
    count: usize,
    elem: usize,
    what: &str,
) -> Result<(), String> {
    let stride = view.stride().unwrap_or(elem);
    if stride < elem {
        return Err(format!("{what}: byteStride {stride} is smaller than the element size {elem}"));
    }
    let need = count
        .checked_sub(1)
        .and_then(|c| c.checked_mul(stride))
        .and_then(|n| n.checked_add(elem))
        .and_then(|n| n.checked_add(offset))
        .ok_or_else(|| format!("{what}: count {count} × stride {stride} overflows"))?;
    if need > view.length() {
        return Err(format!(
            "{what}: needs {need} bytes (offset {offset}, count {count}, stride {stride}) but bufferView {} has {}",
            view.index(),
            view.length()
        ));
    }
    let data_len = buffers.get(view.buffer().index()).map_or(0, Vec::len);
    let end = view.offset().checked_add(view.length()).ok_or_else(|| format!("{what}: bufferView range overflows"))?;
    if end > data_len {
        return Err(format!(
            "{what}: bufferView {} ends at byte {end} but buffer {} has {data_len} bytes",
            view.index(),
            view.buffer().index()
        ));
    }
    Ok(())
}

/// Checks an accessor before reading it: its type is one of `allowed`, its count is at least 1,
/// and every byte it (and its sparse part) covers lies inside the loaded buffers. An accessor
/// without a bufferView (all zeros plus sparse values) may have no more elements than the
/// buffers have bytes, so that memory stays bounded by the input's size.
pub fn check(
    acc: &Accessor,
    allowed: &[(DataType, Dimensions)],
    buffers: &[Vec<u8>],
    what: &str,
) -> Result<(), String> {
    let what = format!("{what} (accessor {})", acc.index());
    let ty = (acc.data_type(), acc.dimensions());
    if !allowed.contains(&ty) {
        return Err(format!("{what}: type {:?} {:?} is not one of {allowed:?}", ty.1, ty.0));
    }
    let count = acc.count();
    if count == 0 {
        return Err(format!("{what}: count is 0"));
    }
    let elem = acc.size();
    match acc.view() {
        Some(view) => check_range(&view, buffers, acc.offset(), count, elem, &what)?,
        None if acc.sparse().is_none() => return Err(format!("{what}: has neither a bufferView nor sparse values")),
        None => {
            let total: usize = buffers.iter().map(Vec::len).sum();
            if count > total {
                return Err(format!("{what}: count {count} exceeds the {total} bytes of all buffers"));
            }
        }
    }
    if let Some(sparse) = acc.sparse() {
        let n = sparse.count();
        if n == 0 || n > count {
            return Err(format!("{what}: sparse count {n} is not in 1..={count}"));
        }
        let idx = sparse.indices();
        check_range(&idx.view(), buffers, idx.offset(), n, idx.index_type().size(), &format!("{what} sparse indices"))?;
        let val = sparse.values();
        check_range(&val.view(), buffers, val.offset(), n, elem, &format!("{what} sparse values"))?;
    }
    Ok(())
}

/// The float VEC3 type of positions and normals.
pub const VEC3_F32: &[(DataType, Dimensions)] = &[(DataType::F32, Dimensions::Vec3)];

/// Index types.
pub const INDICES: &[(DataType, Dimensions)] =
    &[(DataType::U8, Dimensions::Scalar), (DataType::U16, Dimensions::Scalar), (DataType::U32, Dimensions::Scalar)];

/// Vertex colour types (`COLOR_0`).
pub const COLORS: &[(DataType, Dimensions)] = &[
    (DataType::F32, Dimensions::Vec3),
    (DataType::F32, Dimensions::Vec4),
    (DataType::U8, Dimensions::Vec3),
    (DataType::U8, Dimensions::Vec4),
    (DataType::U16, Dimensions::Vec3),
    (DataType::U16, Dimensions::Vec4),
];

/// Texture-coordinate types (`TEXCOORD_n`): float, or normalized unsigned byte or short.
pub const TEXCOORDS: &[(DataType, Dimensions)] =
    &[(DataType::F32, Dimensions::Vec2), (DataType::U8, Dimensions::Vec2), (DataType::U16, Dimensions::Vec2)];

/// The tangent type (`TANGENT`): float VEC4.
pub const TANGENTS: &[(DataType, Dimensions)] = &[(DataType::F32, Dimensions::Vec4)];
