//! Disjoint writes into one image from parallel tile jobs, without splitting it into per-tile
//! slices every frame (which would allocate).
// `unsafe` builds `&mut` row segments from a raw pointer. It is sound because every segment is
// bounds-checked against the buffer, and the only callers (the tile stage's writers, `unsafe fn`s
// with that contract) ask only for rows of their job's part, and the parts of a frame's plan
// never overlap (a heavy tile is split into parts, each its own job): no two live segments
// overlap (see `TileImage::segment`).
#![allow(unsafe_code)]

use core::marker::PhantomData;

/// A row-major image of `per_px` elements per pixel, shared by the tile jobs of one frame.
pub(crate) struct TileImage<'a, T> {
    ptr: *mut T,
    len: usize,
    row_len: usize,
    per_px: usize,
    _buf: PhantomData<&'a mut [T]>,
}

// SAFETY: the jobs write disjoint parts (see the module comment); `T: Send` moves values only.
unsafe impl<T: Send> Sync for TileImage<'_, T> {}
// SAFETY: as above.
unsafe impl<T: Send> Send for TileImage<'_, T> {}

impl<'a, T> TileImage<'a, T> {
    /// Shares `buf`, an image `width` pixels wide of `per_px` elements per pixel.
    pub fn new(buf: &'a mut [T], width: usize, per_px: usize) -> Self {
        TileImage { ptr: buf.as_mut_ptr(), len: buf.len(), row_len: width * per_px, per_px, _buf: PhantomData }
    }

    /// The `n` pixels of row `y` from column `x`.
    ///
    /// # Safety
    /// No other segment overlapping this one may be alive at the same time (on any thread):
    /// each tile job asks only for segments inside its own part of the plan.
    #[allow(clippy::mut_from_ref)]
    pub unsafe fn segment(&self, y: usize, x: usize, n: usize) -> &mut [T] {
        let start = y * self.row_len + x * self.per_px;
        let count = n * self.per_px;
        assert!(start + count <= self.len, "segment out of the image");
        // SAFETY: in bounds (checked above) and not aliased (the caller's contract).
        unsafe { core::slice::from_raw_parts_mut(self.ptr.add(start), count) }
    }
}
