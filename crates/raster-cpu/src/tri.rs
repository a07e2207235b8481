//! A triangle ready to rasterize: fixed-point edge functions, depth plane, and references to
//! its vertices' attributes (which stay in the frame's vertex buffers: nothing is copied).

use material::ShadingMode;

/// Sub-pixel precision of snapped vertex positions: 8 bits (1/256 pixel).
pub const SUBPIXEL_BITS: u32 = 8;
/// One pixel in fixed-point units.
pub(crate) const SUBPIXEL: i64 = 1 << SUBPIXEL_BITS;

/// An edge function in pixel-index form: `E(px, py) = a·px + b·py + c` is the edge function of
/// the fixed-point positions evaluated at the centre of pixel (px, py) (in fixed-point² units).
/// A pixel is inside when `E + bias ≥ 0` on all three edges (`bias` is −1 off top-left edges).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Edge {
    /// Change per pixel in x.
    pub a: i64,
    /// Change per pixel in y.
    pub b: i64,
    /// Value at the centre of pixel (0, 0).
    pub c: i64,
    /// 0 for top and left edges, −1 otherwise (the top-left fill rule on integers).
    pub bias: i64,
}

impl Edge {
    /// The edge function from fixed-point `p` to `q` (triangle wound so that the inside is ≥ 0).
    pub fn new(p: [i64; 2], q: [i64; 2]) -> Edge {
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        // E(X, Y) = dx·(Y − py) − dy·(X − px) at the fixed-point pixel centre X = 256·px + 128.
        let (a, b) = (-dy, dx);
        let c = -(b * p[1]) - a * p[0];
        let half = SUBPIXEL / 2;
        let top_left = dy < 0 || (dy == 0 && dx > 0);
        Edge { a: a * SUBPIXEL, b: b * SUBPIXEL, c: c + half * a + half * b, bias: if top_left { 0 } else { -1 } }
    }

    /// The (unbiased) edge function at the centre of pixel (px, py).
    #[inline(always)]
    pub fn at(&self, px: i64, py: i64) -> i64 {
        self.a * px + self.b * py + self.c
    }
}

/// Depth `z/w` as an affine function of the pixel index: `z = z00 + dzdx·px + dzdy·py`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct DepthPlane {
    /// Depth at the centre of pixel (0, 0).
    pub z00: f64,
    /// Change per pixel in x.
    pub dzdx: f64,
    /// Change per pixel in y.
    pub dzdy: f64,
}

/// A screen-space triangle after clipping and snapping, wound so that its inside is ≥ 0.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Tri {
    /// `edges[k]` is the edge opposite vertex k: its value is vertex k's (unnormalised) weight.
    pub edges: [Edge; 3],
    /// Depth plane.
    pub depth: DepthPlane,
    /// Inclusive pixel bounds `[min_x, min_y, max_x, max_y]`, within the image.
    pub bbox: [i32; 4],
    /// 1/w of each vertex (perspective-correct interpolation).
    pub inv_w: [f32; 3],
    /// The vertices: indices into the frame's vertex buffers, or (when `clipped`) into the
    /// setup chunk's clip vertices.
    pub verts: [u32; 3],
    /// Flat: the triangle's colour.
    pub flat: [f32; 3],
    /// Index of the frame's draw.
    pub draw: u32,
    /// The draw's shading mode.
    pub mode: ShadingMode,
    /// Lit as a back face.
    pub back_facing: bool,
    /// `verts` index the chunk's clip vertices (the triangle is a piece of a clipped one).
    pub clipped: bool,
    /// The draw's alpha mask cuts pixels in the depth resolve
    /// (`texturing::mask::resolve_masked`).
    pub masked: bool,
}

impl Tri {
    /// The unnormalised screen-space weights of the three vertices at pixel (px, py).
    #[inline(always)]
    pub fn weights(&self, px: i64, py: i64) -> [i64; 3] {
        [self.edges[0].at(px, py), self.edges[1].at(px, py), self.edges[2].at(px, py)]
    }
}

/// Bits of a triangle id that index the triangle within its setup chunk.
pub(crate) const LOCAL_BITS: u32 = 14;

/// The id of triangle `local` of chunk `chunk` (as stored in bins and visibility buffers).
#[inline(always)]
pub(crate) fn tri_id(chunk: usize, local: usize) -> u32 {
    ((chunk as u32) << LOCAL_BITS) | local as u32
}

/// The chunk and local index of a triangle id.
#[inline(always)]
pub(crate) fn split_id(id: u32) -> (usize, usize) {
    ((id >> LOCAL_BITS) as usize, (id & ((1 << LOCAL_BITS) - 1)) as usize)
}
