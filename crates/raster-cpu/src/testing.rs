//! Test hooks (not part of the stable API).

use crate::error::RasterError;
use material::Frame;

/// Per pixel (row-major), how many triangles cover its centre, ignoring depth: the same setup,
/// culling, clipping, binning and coverage as a render. For watertightness and fill-rule tests.
pub fn coverage(frame: &Frame) -> Result<Vec<u32>, RasterError> {
    crate::pipeline::coverage(frame)
}
