//! A triangle ready to rasterize: fixed-point edge functions, depth plane and attributes.

use glam::{DVec3, Vec3};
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
    /// Inclusive pixel bounds `[min_x, min_y, max_x, max_y]`, within the image.
    pub bbox: [i32; 4],
    /// Depth plane.
    pub depth: DepthPlane,
    /// 1/w of each vertex (perspective-correct interpolation).
    pub inv_w: [f64; 3],
    /// `inv_w` in `f32`, for the fast path.
    pub inv_w_f32: [f32; 3],
    /// World-space positions.
    pub world: [Vec3; 3],
    /// World-space normals.
    pub normal: [Vec3; 3],
    /// Diffuse tints (vertex colours).
    pub tint: [Vec3; 3],
    /// Gouraud: the lit colour of each vertex (for this triangle's facing).
    pub color: [DVec3; 3],
    /// Flat: the triangle's colour.
    pub flat: DVec3,
    /// `color` in `f32`, for the fast path.
    pub color_f32: [Vec3; 3],
    /// `flat` in `f32`, for the fast path.
    pub flat_f32: [f32; 3],
    /// Index of the frame's draw.
    pub draw: u32,
    /// The draw's shading mode.
    pub mode: ShadingMode,
    /// Lit as a back face.
    pub back_facing: bool,
}

impl Tri {
    /// The unnormalised screen-space weights of the three vertices at pixel (px, py).
    #[inline(always)]
    pub fn weights(&self, px: i64, py: i64) -> [i64; 3] {
        [self.edges[0].at(px, py), self.edges[1].at(px, py), self.edges[2].at(px, py)]
    }

    /// Perspective-correct weights at pixel (px, py), in `f32`, not yet normalised (their sum
    /// is positive at covered pixels).
    #[inline(always)]
    pub fn perspective_weights(&self, px: i64, py: i64) -> [f32; 3] {
        let e = self.weights(px, py);
        [0, 1, 2].map(|k| e[k] as f32 * self.inv_w_f32[k])
    }

    /// Perspective-correct barycentric coordinates at pixel (px, py), in `f32`.
    #[inline(always)]
    pub fn bary_f32(&self, px: i64, py: i64) -> [f32; 3] {
        let b = self.perspective_weights(px, py);
        let s = 1.0 / (b[0] + b[1] + b[2]);
        b.map(|v| v * s)
    }

    /// Perspective-correct barycentric coordinates at pixel (px, py), in `f64`.
    pub fn bary_f64(&self, px: i64, py: i64) -> [f64; 3] {
        let e = self.weights(px, py);
        let b = [0, 1, 2].map(|k| e[k] as f64 * self.inv_w[k]);
        let s = 1.0 / (b[0] + b[1] + b[2]);
        b.map(|v| v * s)
    }
}

/// Interpolates three `Vec3` attributes with `f32` weights.
#[inline(always)]
pub(crate) fn lerp3(v: &[Vec3; 3], b: [f32; 3]) -> Vec3 {
    v[0] * b[0] + v[1] * b[1] + v[2] * b[2]
}

/// Interpolates three `Vec3` attributes with `f64` weights, in `f64`.
pub(crate) fn lerp3_f64(v: &[Vec3; 3], b: [f64; 3]) -> DVec3 {
    v[0].as_dvec3() * b[0] + v[1].as_dvec3() * b[1] + v[2].as_dvec3() * b[2]
}
