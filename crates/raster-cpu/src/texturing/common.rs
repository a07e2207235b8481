//! What the textured paths share: bound textures and their texels, a triangle's texture data,
//! tangents and normal perturbation, and the `f64` barycentrics of a pixel.

use crate::attrs::ShadeCtx;
use crate::draw_info::TexFlags;
use crate::tri::{Tri, split_id};
use glam::{DVec2, DVec3, DVec4, Mat3, Vec2, Vec3, Vec4};
use material::ShadingMode;
use material::texture::{TextureRef, Textures, level_of_detail};

/// The set a texture reads: 1, or 0 for any other value.
#[inline]
pub(crate) fn set_of(r: &TextureRef) -> usize {
    usize::from(r.texcoord == 1)
}

/// One bound texture: its reference, the set it reads and its transform's matrix (`None` for
/// the identity).
#[derive(Clone, Copy)]
pub(crate) struct Bound<'a> {
    tex: &'a TextureRef,
    set: usize,
    m: Option<Mat3>,
}

impl<'a> Bound<'a> {
    fn new(tex: &'a TextureRef) -> Bound<'a> {
        Bound { tex, set: set_of(tex), m: (!tex.transform.is_identity()).then(|| tex.transform.matrix()) }
    }

    /// Samples the texture at the coordinates of its set, `uv[set]`, with their derivatives.
    #[inline]
    pub fn read(&self, uv: &[Vec2; 2], dx: &[Vec2; 2], dy: &[Vec2; 2]) -> Vec4 {
        let (mut p, mut x, mut y) = (uv[self.set], dx[self.set], dy[self.set]);
        if let Some(m) = self.m {
            (p, x, y) = (m.transform_point2(p), m.transform_vector2(x), m.transform_vector2(y));
        }
        let lod = level_of_detail(x, y, self.tex.size());
        self.tex.sampler.sample(&self.tex.texture, p, lod)
    }
}

/// The textures a triangle's pixels read, bound for sampling.
pub(crate) struct Binding<'a> {
    base: Option<Bound<'a>>,
    emissive: Option<Bound<'a>>,
    normal: Option<(Bound<'a>, f32)>,
}

/// The texels of one pixel: white where a texture is absent; the normal map's texel if used.
pub(crate) struct Texels {
    pub base: Vec4,
    pub emissive: Vec4,
    pub normal: Option<(Vec4, f32)>,
}

impl<'a> Binding<'a> {
    /// The textures of `t` that `f` says are used.
    pub fn of(t: &'a Textures, f: &TexFlags) -> Binding<'a> {
        Binding {
            base: t.base.as_ref().map(Bound::new),
            emissive: t.emissive.as_ref().map(Bound::new),
            normal: t.normal.as_ref().filter(|_| f.normal).map(|n| (Bound::new(&n.texture), n.scale)),
        }
    }

    /// The base texture alone (the alpha mask's).
    pub fn base_only(t: &'a Textures) -> Option<Bound<'a>> {
        t.base.as_ref().map(Bound::new)
    }

    /// Samples every bound texture at one pixel (coordinates of both sets, and derivatives).
    #[inline]
    pub fn texels(&self, uv: &[Vec2; 2], dx: &[Vec2; 2], dy: &[Vec2; 2]) -> Texels {
        Texels {
            base: self.base.map_or(Vec4::ONE, |b| b.read(uv, dx, dy)),
            emissive: self.emissive.map_or(Vec4::ONE, |b| b.read(uv, dx, dy)),
            normal: self.normal.map(|(b, s)| (b.read(uv, dx, dy), s)),
        }
    }
}

/// A triangle's texture data for the fast attribute pass, gathered once per triangle and tile.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct TexPrep {
    /// Texture coordinates of both sets at the three vertices (zero for a set the mesh lacks).
    pub uv: [[Vec2; 3]; 2],
    /// Gouraud: the unscaled part of each vertex's colour; flat: the face's (all three).
    pub rest: [Vec3; 3],
    /// Normal maps: the world-space tangents (xyz) and handedness (w) at the vertices.
    pub tangent: [Vec4; 3],
    /// `∂w_k/∂x` and `∂w_k/∂y` of the perspective weights (`[axis][vertex]`).
    pub dw: [[f32; 3]; 2],
    /// A two-sided back face: its (interpolated, already flipped) normal is mapped unflipped,
    /// and the mapped normal flipped.
    pub flip: bool,
}

/// The model-space attributes of the triangle's vertex `k` that texturing reads: its
/// coordinates in both sets and its tangent.
pub(crate) fn vertex_tex(ctx: &ShadeCtx, id: u32, tri: &Tri, k: usize) -> ([Vec2; 2], Vec4) {
    let v = tri.verts[k] as usize;
    if tri.clipped {
        let cv = &ctx.chunks[split_id(id).0].clip_verts[v];
        return (cv.uv, cv.tangent);
    }
    let d = tri.draw as usize;
    let (mesh, i) = (&ctx.draws[d].mesh, v - ctx.infos[d].base as usize);
    let uv = |set: u32| mesh.uv(set).and_then(|u| u.get(i)).copied().unwrap_or(Vec2::ZERO);
    let tangent = mesh.tangents.as_ref().and_then(|t| t.get(i)).copied().unwrap_or(Vec4::ZERO);
    ([uv(0), uv(1)], tangent)
}

/// A world-space tangent from a model-space one: `m` the linear part of the model matrix. A
/// mirroring `m` turns the handedness over: `(M a) × (M b) = det M · M⁻ᵀ (a × b)`, so the
/// bitangent `w · (N × T)` keeps following the texture only with `w · sign(det M)`.
#[inline]
pub(crate) fn world_tangent(m: &Mat3, t: Vec4) -> Vec4 {
    let w = if m.determinant() < 0.0 { -t.w } else { t.w };
    (*m * t.truncate()).extend(w)
}

/// Gathers [`TexPrep`] for triangle `id` (fast path), out of line (once per triangle and tile).
#[inline(never)]
pub(crate) fn prep(ctx: &ShadeCtx, id: u32, tri: &Tri) -> TexPrep {
    let d = tri.draw as usize;
    let flags = ctx.infos[d].tex;
    let m = Mat3::from_mat4(ctx.draws[d].transform);
    let mut p = TexPrep { flip: tri.back_facing && ctx.lighting.options().two_sided, ..TexPrep::default() };
    for k in 0..3 {
        let (uv, t) = vertex_tex(ctx, id, tri, k);
        p.uv[0][k] = uv[0];
        p.uv[1][k] = uv[1];
        if flags.normal {
            p.tangent[k] = world_tangent(&m, t);
        }
        p.dw[0][k] = tri.edges[k].a as f32 * tri.inv_w[k];
        p.dw[1][k] = tri.edges[k].b as f32 * tri.inv_w[k];
        let v = tri.verts[k] as usize;
        p.rest[k] = match tri.mode {
            ShadingMode::Flat => {
                let (c, l) = split_id(id);
                Vec3::from_array(ctx.chunks[c].flat_rest.get(l).copied().unwrap_or([0.0; 3]))
            }
            ShadingMode::Gouraud if tri.clipped => ctx.chunks[split_id(id).0].clip_verts[v].rest,
            ShadingMode::Gouraud => ctx.verts.rest(v, tri.back_facing),
            ShadingMode::Phong => Vec3::ZERO,
        };
    }
    p
}

/// The sign of a tangent's handedness: −1 where w < 0, else 1.
#[inline]
fn handedness(w: f64) -> f64 {
    if w < 0.0 { -1.0 } else { 1.0 }
}

/// The normal-mapped normal (see the module docs): `n` the interpolated normal, `t` the
/// interpolated world tangent and handedness, `texel` the map's texel, `scale` its scale. Falls
/// back to `n` normalised where the frame degenerates (a zero normal stays zero).
#[inline]
pub(crate) fn perturb(n: Vec3, t: Vec4, texel: Vec4, scale: f32) -> Vec3 {
    let Some(n) = n.try_normalize() else { return n };
    let t3 = t.truncate();
    let Some(to) = (t3 - n * n.dot(t3)).try_normalize() else { return n };
    let b = n.cross(to) * handedness(t.w as f64) as f32;
    let m = texel.truncate() * 2.0 - Vec3::ONE;
    (to * (m.x * scale) + b * (m.y * scale) + n * m.z).try_normalize().unwrap_or(n)
}

/// [`perturb`] in `f64` (the reference).
pub(crate) fn perturb64(n: DVec3, t: DVec4, texel: Vec4, scale: f32) -> DVec3 {
    let Some(n) = n.try_normalize() else { return n };
    let t3 = t.truncate();
    let Some(to) = (t3 - n * n.dot(t3)).try_normalize() else { return n };
    let b = n.cross(to) * handedness(t.w);
    let m = texel.truncate().as_dvec3() * 2.0 - DVec3::ONE;
    let s = scale as f64;
    (to * (m.x * s) + b * (m.y * s) + n * m.z).try_normalize().unwrap_or(n)
}

/// Perspective-correct barycentrics at a pixel centre and their screen derivatives, in `f64`.
pub(crate) struct Bary64 {
    /// `b_k`.
    pub b: [f64; 3],
    /// `∂b_k/∂x`.
    pub dx: [f64; 3],
    /// `∂b_k/∂y`.
    pub dy: [f64; 3],
}

impl Bary64 {
    /// At pixel (px, py) of `tri`, with the vertices' 1/w `inv_w`.
    pub fn at(tri: &Tri, inv_w: [f64; 3], px: i64, py: i64) -> Bary64 {
        let e = tri.weights(px, py);
        let w = [0, 1, 2].map(|k| e[k] as f64 * inv_w[k]);
        let wx = [0, 1, 2].map(|k| tri.edges[k].a as f64 * inv_w[k]);
        let wy = [0, 1, 2].map(|k| tri.edges[k].b as f64 * inv_w[k]);
        let inv = 1.0 / (w[0] + w[1] + w[2]);
        let (qx, qy) = (wx[0] + wx[1] + wx[2], wy[0] + wy[1] + wy[2]);
        let b = w.map(|v| v * inv);
        Bary64 { b, dx: [0, 1, 2].map(|k| (wx[k] - b[k] * qx) * inv), dy: [0, 1, 2].map(|k| (wy[k] - b[k] * qy) * inv) }
    }

    /// A 2-vector attribute, its x and y derivatives (difference form, as every attribute).
    pub fn lerp2(&self, v: &[Vec2; 3]) -> (DVec2, DVec2, DVec2) {
        let v = v.map(|v| v.as_dvec2());
        let (d1, d2) = (v[1] - v[0], v[2] - v[0]);
        (v[0] + d1 * self.b[1] + d2 * self.b[2], d1 * self.dx[1] + d2 * self.dx[2], d1 * self.dy[1] + d2 * self.dy[2])
    }

    /// The coordinates of both sets and their derivatives, rounded to `f32` for sampling.
    pub fn uvs(&self, uv: &[[Vec2; 3]; 2]) -> ([Vec2; 2], [Vec2; 2], [Vec2; 2]) {
        let (a, b) = (self.lerp2(&uv[0]), self.lerp2(&uv[1]));
        ([a.0.as_vec2(), b.0.as_vec2()], [a.1.as_vec2(), b.1.as_vec2()], [a.2.as_vec2(), b.2.as_vec2()])
    }
}
