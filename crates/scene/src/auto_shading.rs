//! `mode = "auto"`: the cheapest shading mode whose error stays within a bound, estimated from
//! the geometry, the lights and the material, never by rendering.
//!
//! The lighting system ([`crate::gather_frame`]) resolves every draw whose [`ShadingChoice`] is
//! [`ShadingChoice::Auto`] to a concrete [`ShadingMode`] when it builds the frame, so that the
//! backends only ever see flat, Gouraud or Phong. The cost order is the classic one, flat <
//! Gouraud < Phong (one lighting per triangle, per vertex, per pixel): auto picks flat when the
//! estimated error of flat is within `max_error`, else Gouraud when its estimate is, else Phong.
//! Phong is the reference: the errors below are those of flat and Gouraud against Phong.
//!
//! # The error bound
//!
//! `max_error` is a fraction of the encoded output's full scale (the 8-bit value divided by 255,
//! after the output's encoding, sRGB by default); the default, [`DEFAULT_MAX_ERROR`], is 1/255:
//! one 8-bit step. The estimate is meant for most pixels of the draw; it ignores the thin bands
//! where a term switches on or off (the terminator, where `N·L` crosses 0, and the clamp of the
//! output to 1), which no per-vertex or per-triangle mode follows exactly.
//!
//! # What is measured, once per mesh ([`MeshStats`], cached in the [`crate::MeshHandle`])
//!
//! - `ℓ`: the longest triangle edge (model units);
//! - `δ_face`: the largest angle between a vertex normal and its triangle's face normal (0 for a
//!   faceted mesh such as [`material::shapes::cube`]);
//! - `δ_span`: the largest angle between two vertex normals of one triangle;
//! - the largest vertex-colour component `t_max` (1 without colours) and the largest deviation
//!   `t_dev` of a vertex colour from its triangle's centroid colour (flat uses the centroid's).
//!
//! # Per draw, per frame (O(lights), no allocation)
//!
//! With the draw's transform `A` (upper 3×3, eye space) of singular values `s_min ≤ s_max`, the
//! normal-angle magnification `κ = s_max / s_min` (1 without non-uniform scale or shear), and the
//! draw's eye-space bounding sphere (centre `c`, radius `r`):
//!
//! - world edge `ℓ_w = s_max·ℓ`; normal spans `Δ_face = κ·δ_face`, `Δ_span = κ·δ_span`;
//! - eye term: `Δ_e = ℓ_w / z` with `z = max(|c| − r, near)` the nearest depth (0 with
//!   `viewer = "infinite"`); on screen a triangle is at most `ℓ_px = ℓ_w·f / z` pixels, with
//!   `f = (height/2) / tan(fov_y/2)` ([`Estimate::triangle_px`]);
//! - per point or spot light at distance `d = max(|p − c| − r, ε)`: `Δ_l = ℓ_w / d` (how far `L`
//!   turns across a triangle), the attenuation at the nearest point `att(d)` and its relative
//!   change across a triangle `g = ℓ_w·|att′(d)| / att(d)` (+ `ρ·Δ_l` for a spot cone whose
//!   factor changes by at most `ρ` per radian: `2 / max(cos inner − cos outer, 0.001)` for the
//!   smooth cone, `exponent·sin cutoff` for the classic one); a classic cone whose edge (a jump)
//!   crosses the bounding sphere makes flat and Gouraud miss by the light's whole contribution.
//!   Directional lights have `Δ_l = g = 0`, `att = 1`.
//!
//! Per light, the peaks of its terms (per channel): `D = l_d⊗m_d·t_max·att`, `S = l_s⊗m_s·att`,
//! and the ambient `A = l_a⊗m_a·att`; the floor every point has (emissive, global ambient, ambient
//! lights, and `l_a⊗m_a` of point lights at the far side) is `a`. The specular argument (`R·E`
//! for Phong, `N·H` for Blinn) turns by `k_n·Δn + k_l·Δ_l + k_e·Δ_e` when the normal turns by
//! `Δn`, with `(k_n, k_l, k_e) = (2, 1, 1)` for Phong and `(1, ½, ½)` for Blinn.
//!
//! **Flat** (one lighting at the centroid with the face normal) errs to first order, by the
//! largest slope of each term times how far its argument moves across the triangle:
//!
//! ```text
//! E_flat = Σ D·min(1, Δ_face + Δ_l + g) + S·min(1, L(σ)·(k_n·Δ_face + k_l·Δ_l + k_e·Δ_e) + g)
//!          + A·min(1, g) + t_dev·Σ D / t_max
//! L(σ) = max|d cos^σ α / dα| = √σ·((σ−1)/σ)^((σ−1)/2) for σ > 1, else 1
//! encoded: e_flat = enc(a + E_flat) − enc(a)
//! ```
//!
//! (`enc` is concave, so an error sitting on the floor `a` is the largest it can be once
//! encoded.) A faceted mesh under directional lights, without a specular colour, has
//! `E_flat = 0`: flat is exact.
//!
//! **Gouraud** (exact at the vertices, colours interpolated linearly) errs to second order: the
//! linear interpolant of `f` over a triangle of enclosing radius `R ≤ ℓ/√3` is within
//! `max|f″|·R²/2 ≤ max|f″|·s²/6`, `s` the span of the argument. For the diffuse term,
//! `|cos″| = cos`, so the error is relative to the value itself, and once encoded is largest
//! where the colour is highest, `c_top = a + Σ(D + S)`: with `h(c) = c·enc′(c)`,
//!
//! ```text
//! e_diffuse = h(min(c_top, 1))·min(1, max over lights (Δ_span + Δ_l + g)² / 6)
//! E_spec    = Σ S·min(1, σ′·(k_n·Δ_span + k_l·Δ_l + k_e·Δ_e)² / 6 + g²/2) + A·min(1, g²/2)
//! e_gouraud = min(1, e_diffuse + enc(a + E_spec) − enc(a))   σ′ = max(σ, 1)
//! ```
//!
//! since `|d² cos^σ α / dα²| ≤ σ` (its value at the peak). In terms of the highlight: its
//! angular half-width (where `cos^σ` falls to ½) is `w = acos(0.5^(1/σ)) ≈ √(2 ln 2 / σ)`, so the
//! specular bound reads `S·(ln 2 / 3)·(s / w)²`: Gouraud is chosen only where the vertices sample
//! the highlight finely, `w / s ≥ √(S·ln 2 / (3·max_error))` triangles per half-width (on screen,
//! the highlight is that many triangles of `ℓ_px` pixels wide); otherwise, and when `S·min(…)`
//! says a highlight may fall between vertices, Phong.

use glam::{Mat3, Mat4, Vec3};
use lighting_math::{Attenuation, Cone, Light, LightKind, LightingOptions, Specular, Viewer};
use material::{Camera, Encoding, Material, Mesh, Output, ShadingMode};

use crate::bounds::Aabb;

/// The default `max_error`: one 8-bit step of the encoded output.
pub const DEFAULT_MAX_ERROR: f32 = 1.0 / 255.0;

/// How a draw is to be shaded: a fixed mode, or the cheapest within an error bound.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShadingChoice {
    /// Always this mode.
    Fixed(ShadingMode),
    /// The cheapest of flat, Gouraud and Phong whose estimated error (see [`crate::auto_shading`])
    /// is within `max_error`, a fraction of the encoded output's full scale (1/255: one 8-bit step).
    Auto {
        /// The error bound, a fraction of full scale (> 0; [`DEFAULT_MAX_ERROR`] by default).
        max_error: f32,
    },
}

impl Default for ShadingChoice {
    /// Phong, the scene-file default.
    fn default() -> Self {
        ShadingChoice::Fixed(ShadingMode::Phong)
    }
}

impl From<ShadingMode> for ShadingChoice {
    fn from(mode: ShadingMode) -> Self {
        ShadingChoice::Fixed(mode)
    }
}

impl ShadingChoice {
    /// Auto with the default bound, 1/255.
    pub const AUTO: ShadingChoice = ShadingChoice::Auto { max_error: DEFAULT_MAX_ERROR };

    /// The fixed mode, if it is one.
    pub fn fixed(self) -> Option<ShadingMode> {
        match self {
            ShadingChoice::Fixed(m) => Some(m),
            ShadingChoice::Auto { .. } => None,
        }
    }

    /// `flat`, `gouraud`, `phong` or `auto`, as the scene file spells it.
    pub fn name(self) -> &'static str {
        match self {
            ShadingChoice::Fixed(m) => m.name(),
            ShadingChoice::Auto { .. } => "auto",
        }
    }
}

impl PartialEq<ShadingMode> for ShadingChoice {
    fn eq(&self, other: &ShadingMode) -> bool {
        *self == ShadingChoice::Fixed(*other)
    }
}

/// What [`estimate`] needs of a mesh that does not depend on the camera, measured once.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeshStats {
    /// The longest triangle edge, model units.
    pub max_edge: f32,
    /// The largest angle (radians) between a vertex normal and its triangle's face normal.
    pub face_deviation: f32,
    /// The largest angle (radians) between two vertex normals of one triangle.
    pub normal_span: f32,
    /// The largest vertex-colour component (1 without vertex colours).
    pub tint_max: f32,
    /// The largest deviation of a vertex-colour component from its triangle's centroid colour.
    pub tint_deviation: f32,
}

/// The angle between two unit vectors, `2·asin(|a − b| / 2)` (accurate for small angles); π
/// when either is zero.
fn angle(a: Vec3, b: Vec3) -> f32 {
    if a == Vec3::ZERO || b == Vec3::ZERO {
        return std::f32::consts::PI;
    }
    2.0 * ((a - b).length() * 0.5).min(1.0).asin()
}

impl MeshStats {
    /// Measures `mesh` (one pass over its triangles; degenerate triangles are skipped for the
    /// face normal, which they have none of, and cover no pixel).
    pub fn of(mesh: &Mesh) -> MeshStats {
        let mut s = MeshStats { tint_max: 1.0, ..MeshStats::default() };
        if let Some(c) = &mesh.colors {
            s.tint_max = c.iter().map(|c| c.max_element()).fold(0.0, f32::max);
        }
        let n = |i: u32| mesh.normals.get(i as usize).map_or(Vec3::ZERO, |n| n.normalize_or_zero());
        let p = |i: u32| mesh.positions.get(i as usize).copied().unwrap_or(Vec3::ZERO);
        for t in mesh.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]];
            let (pa, pb, pc) = (p(a), p(b), p(c));
            let edge = (pb - pa).length().max((pc - pb).length()).max((pa - pc).length());
            if edge.is_finite() {
                s.max_edge = s.max_edge.max(edge);
            }
            let (na, nb, nc) = (n(a), n(b), n(c));
            s.normal_span = s.normal_span.max(angle(na, nb)).max(angle(nb, nc)).max(angle(nc, na));
            let face = (pb - pa).cross(pc - pa).normalize_or_zero();
            if face != Vec3::ZERO {
                // The backends light flat triangles with the face normal, oriented as the vertex
                // normals are (a mesh wound either way has the same flat colours).
                let sum = na + nb + nc;
                let face = if face.dot(sum) < 0.0 { -face } else { face };
                s.face_deviation = s.face_deviation.max(angle(na, face)).max(angle(nb, face)).max(angle(nc, face));
            }
            if let Some(cols) = &mesh.colors {
                let col = |i: u32| cols.get(i as usize).copied().unwrap_or(Vec3::ONE);
                let (ca, cb, cc) = (col(a), col(b), col(c));
                let centroid = (ca + cb + cc) / 3.0;
                let dev = (ca - centroid).abs().max((cb - centroid).abs()).max((cc - centroid).abs());
                s.tint_deviation = s.tint_deviation.max(dev.max_element());
            }
        }
        s
    }
}

/// What one auto draw is estimated to lose in each cheaper mode, and why.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    /// Flat against Phong, a fraction of full scale.
    pub flat: f32,
    /// Gouraud against Phong, a fraction of full scale.
    pub gouraud: f32,
    /// The longest triangle edge on screen at the draw's nearest depth, in pixels.
    pub triangle_px: f32,
    /// The specular highlight's angular half-width `acos(0.5^(1/σ))` over the angle its argument
    /// turns across one triangle: how many triangles sample a half-width (`None` without a
    /// specular colour or light).
    pub highlight_triangles: Option<f32>,
}

impl Estimate {
    /// The cheapest mode within `max_error`: flat, else Gouraud, else Phong.
    pub fn choose(&self, max_error: f32) -> ShadingMode {
        if self.flat <= max_error {
            ShadingMode::Flat
        } else if self.gouraud <= max_error {
            ShadingMode::Gouraud
        } else {
            ShadingMode::Phong
        }
    }
}

/// One draw as the lighting system sees it when it resolves auto, in eye space.
#[derive(Clone, Copy, Debug)]
pub struct DrawContext<'a> {
    /// The mesh's measures.
    pub stats: &'a MeshStats,
    /// Model to eye space.
    pub transform: Mat4,
    /// The draw's eye-space bounding box.
    pub bounds: Aabb,
    /// The material.
    pub material: &'a Material,
    /// The frame's lights (eye space).
    pub lights: &'a [Light],
    /// The frame's reflection-model options.
    pub lighting: &'a LightingOptions,
    /// The camera (eye space: its eye at the origin).
    pub camera: &'a Camera,
    /// The output (its height and encoding).
    pub output: &'a Output,
}

/// The singular values `(s_min, s_max)` of a 3×3 matrix: the square roots of the eigenvalues of
/// `AᵀA`, in closed form (the trigonometric solution of the symmetric cubic).
pub fn singular_range(a: Mat3) -> (f32, f32) {
    let m = (a.transpose() * a).to_cols_array_2d().map(|c| c.map(f64::from));
    let p1 = m[0][1].powi(2) + m[0][2].powi(2) + m[1][2].powi(2);
    let (lo, hi) = if p1 <= 1e-30 * (m[0][0].abs() + m[1][1].abs() + m[2][2].abs()).powi(2) {
        let d = [m[0][0], m[1][1], m[2][2]];
        (d.iter().copied().fold(f64::INFINITY, f64::min), d.iter().copied().fold(0.0, f64::max))
    } else {
        let q = (m[0][0] + m[1][1] + m[2][2]) / 3.0;
        let p2 = (m[0][0] - q).powi(2) + (m[1][1] - q).powi(2) + (m[2][2] - q).powi(2) + 2.0 * p1;
        let p = (p2 / 6.0).sqrt();
        let mut b = m;
        for (i, col) in b.iter_mut().enumerate() {
            for (j, v) in col.iter_mut().enumerate() {
                *v = (*v - if i == j { q } else { 0.0 }) / p;
            }
        }
        let det = b[0][0] * (b[1][1] * b[2][2] - b[2][1] * b[1][2]) - b[1][0] * (b[0][1] * b[2][2] - b[2][1] * b[0][2])
            + b[2][0] * (b[0][1] * b[1][2] - b[1][1] * b[0][2]);
        let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
        let hi = q + 2.0 * p * phi.cos();
        let lo = q + 2.0 * p * (phi + 2.0 * std::f64::consts::PI / 3.0).cos();
        (lo, hi)
    };
    (lo.max(0.0).sqrt() as f32, hi.max(0.0).sqrt() as f32)
}

/// `L(σ)`: the largest slope of `cos^σ α` in α, `√σ·((σ−1)/σ)^((σ−1)/2)` for σ > 1, else 1.
pub fn specular_slope(sigma: f32) -> f32 {
    if sigma <= 1.0 {
        return 1.0;
    }
    let s = sigma as f64;
    (s.sqrt() * ((s - 1.0) / s).powf((s - 1.0) / 2.0)) as f32
}

/// The highlight's angular half-width: the angle where `cos^σ` falls to ½, `acos(0.5^(1/σ))`
/// (π/2 for σ = 0, which has no highlight to sample).
pub fn highlight_half_width(sigma: f32) -> f32 {
    if sigma <= 0.0 { std::f32::consts::FRAC_PI_2 } else { 0.5f32.powf(1.0 / sigma).acos() }
}

fn encode(e: Encoding, c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    match e {
        Encoding::Linear => c,
        Encoding::Srgb => material::frame::linear_to_srgb(c),
    }
}

/// `h(c) = c·enc′(c)`, increasing in c for both encodings.
fn value_times_slope(e: Encoding, c: f32) -> f32 {
    let c = c.clamp(0.0, 1.0);
    match e {
        Encoding::Linear => c,
        Encoding::Srgb if c <= 0.003_130_8 => 12.92 * c,
        Encoding::Srgb => 1.055 / 2.4 * c.powf(1.0 / 2.4),
    }
}

/// The encoded error of a linear error `err` (per channel) above the floor `a`: largest there,
/// as the encodings are concave.
fn encoded(e: Encoding, a: Vec3, err: Vec3) -> f32 {
    (0..3).map(|i| encode(e, a[i] + err[i]) - encode(e, a[i])).fold(0.0, f32::max)
}

fn attenuation(att: &Attenuation, d: f32) -> f32 {
    match *att {
        Attenuation::None => 1.0,
        Attenuation::Classic { constant, linear, quadratic } => {
            1.0 / (constant + linear * d + quadratic * d * d).max(1e-30)
        }
        Attenuation::Range { range } => (1.0 - (d / range).powi(4)).clamp(0.0, 1.0) / (d * d).max(1e-30),
    }
}

/// `|att′(d)| / att(d)`: the relative change of the attenuation per unit of distance.
fn attenuation_rate(att: &Attenuation, d: f32) -> f32 {
    match *att {
        Attenuation::None => 0.0,
        Attenuation::Classic { constant, linear, quadratic } => {
            (linear + 2.0 * quadratic * d) / (constant + linear * d + quadratic * d * d).max(1e-30)
        }
        Attenuation::Range { range } => {
            let w = (1.0 - (d / range).powi(4)).max(1e-6);
            2.0 / d + 4.0 * d.powi(3) / (range.powi(4) * w)
        }
    }
}

/// A light's geometry relative to the draw's bounding sphere `(c, r)`.
struct Reach {
    /// `Δ_l`: how far L turns across a triangle.
    turn: f32,
    /// Attenuation × spot at the nearest point (`peak`), at the farthest for the floor.
    peak: f32,
    floor: f32,
    /// `g`: relative change of attenuation × spot across a triangle.
    rate: f32,
    /// A classic cone's edge crosses the bounds.
    edge: bool,
}

fn reach(light: &Light, c: Vec3, r: f32, edge_w: f32) -> Reach {
    let positional = |p: Vec3, att: &Attenuation| {
        let dist = (p - c).length();
        let d = (dist - r).max(1e-6 * (1.0 + dist));
        let turn = (edge_w / d).min(std::f32::consts::PI);
        (dist, turn, attenuation(att, d), attenuation(att, dist + r), edge_w * attenuation_rate(att, d))
    };
    match light.kind {
        LightKind::Ambient => Reach { turn: 0.0, peak: 1.0, floor: 1.0, rate: 0.0, edge: false },
        LightKind::Directional { .. } => Reach { turn: 0.0, peak: 1.0, floor: 1.0, rate: 0.0, edge: false },
        LightKind::Point { position, attenuation } => {
            let (_, turn, peak, floor, rate) = positional(position, &attenuation);
            Reach { turn, peak, floor, rate, edge: false }
        }
        LightKind::Spot { position, direction, attenuation, cone } => {
            let (dist, turn, peak, _, rate) = positional(position, &attenuation);
            let (per_radian, edge) = match cone {
                Cone::Smooth { inner_deg, outer_deg } => {
                    let width = (inner_deg.to_radians().cos() - outer_deg.to_radians().cos()).max(0.001);
                    (2.0 / width, false)
                }
                Cone::Classic { cutoff_deg, exponent } => {
                    let cut = cutoff_deg.to_radians();
                    let axis_angle =
                        if dist > 0.0 { direction.dot((c - position) / dist).clamp(-1.0, 1.0).acos() } else { 0.0 };
                    let spread = if dist > r { (r / dist).asin() } else { std::f32::consts::PI };
                    let jump = cut.cos().powf(exponent) > 0.0 && cutoff_deg < 90.0;
                    (exponent * cut.sin(), jump && (axis_angle - cut).abs() <= spread)
                }
            };
            Reach { turn, peak, floor: 0.0, rate: rate + per_radian * turn, edge }
        }
    }
}

/// Estimates what flat and Gouraud lose against Phong for one draw (see the module's docs).
pub fn estimate(ctx: &DrawContext) -> Estimate {
    let st = ctx.stats;
    let m = ctx.material;
    let terms = ctx.lighting.terms;
    let enc = ctx.output.encoding;
    let (s_min, s_max) = singular_range(Mat3::from_mat4(ctx.transform));
    let kappa = if s_min > 0.0 { (s_max / s_min).min(1e6) } else { 1e6 };
    let edge_w = st.max_edge * s_max;
    let (face, span) = ((kappa * st.face_deviation).min(4.0), (kappa * st.normal_span).min(4.0));
    let c = ctx.bounds.center();
    let r = (ctx.bounds.max - ctx.bounds.min).length() * 0.5;
    let z = (c.length() - r).max(ctx.camera.near).max(1e-6);
    let focal = ctx.output.height as f32 * 0.5 / (ctx.camera.fov_y_deg.to_radians() * 0.5).tan();
    let eye_turn = if ctx.lighting.viewer == Viewer::Local { (edge_w / z).min(std::f32::consts::PI) } else { 0.0 };
    let (kn, kl, ke) = match ctx.lighting.specular {
        Specular::Phong => (2.0, 1.0, 1.0),
        Specular::Blinn => (1.0, 0.5, 0.5),
    };
    let sigma = m.shininess();
    let slope = specular_slope(sigma);
    let on = |b: bool| if b { 1.0 } else { 0.0 };
    let (m_a, m_d, m_s) =
        (m.ambient() * on(terms.ambient), m.diffuse() * on(terms.diffuse), m.specular() * on(terms.specular));

    let mut floor = m.emissive() * on(terms.emissive) + ctx.lighting.global_ambient * m_a;
    let (mut flat, mut spec, mut top) = (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO);
    let mut diffuse_q = 0.0f32;
    let (mut spec_turn, mut has_spec) = (0.0f32, false);
    for light in ctx.lights {
        let g = reach(light, c, r, edge_w);
        let d = light.diffuse * m_d * st.tint_max * g.peak;
        let s = light.specular * m_s * g.peak;
        let a = light.ambient * m_a * g.peak;
        floor += light.ambient * m_a * g.floor;
        top += d + s + a;
        if g.edge {
            flat += d + s + a;
            spec += d + s + a;
            continue;
        }
        let f_spec_arg = kn * face + kl * g.turn + ke * eye_turn;
        let g_spec_arg = kn * span + kl * g.turn + ke * eye_turn;
        flat += d * (face + g.turn + g.rate).min(1.0)
            + s * (slope * f_spec_arg + g.rate).min(1.0)
            + a * g.rate.min(1.0)
            + d * (st.tint_deviation / st.tint_max.max(1e-6));
        if s.max_element() > 0.0 {
            has_spec = true;
            spec_turn = spec_turn.max(g_spec_arg);
        }
        spec += s * (sigma.max(1.0) * g_spec_arg * g_spec_arg / 6.0 + g.rate * g.rate / 2.0).min(1.0)
            + a * (g.rate * g.rate / 2.0).min(1.0);
        if d.max_element() > 0.0 {
            diffuse_q = diffuse_q.max((span + g.turn + g.rate).powi(2) / 6.0);
        }
    }
    let top = floor + top;
    let h = (0..3).map(|i| value_times_slope(enc, top[i])).fold(0.0, f32::max);
    // No error exceeds full scale.
    let gouraud = (h * diffuse_q.min(1.0) + encoded(enc, floor, spec)).min(1.0);
    let highlight_triangles = has_spec.then(|| highlight_half_width(sigma) / spec_turn);
    Estimate { flat: encoded(enc, floor, flat), gouraud, triangle_px: edge_w * focal / z, highlight_triangles }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singular_values_of_scales_rotations_and_shears() {
        let (lo, hi) = singular_range(Mat3::from_diagonal(Vec3::new(2.0, 0.5, 3.0)));
        assert!((lo - 0.5).abs() < 1e-5 && (hi - 3.0).abs() < 1e-5, "{lo} {hi}");
        let r = Mat3::from_quat(glam::Quat::from_rotation_y(0.7) * glam::Quat::from_rotation_x(0.3));
        let (lo, hi) = singular_range(r * Mat3::from_diagonal(Vec3::new(1.0, 4.0, 2.0)) * r.transpose());
        assert!((lo - 1.0).abs() < 1e-4 && (hi - 4.0).abs() < 1e-4, "{lo} {hi}");
        let (lo, hi) = singular_range(Mat3::IDENTITY * 5.0);
        assert!((lo - 5.0).abs() < 1e-5 && (hi - 5.0).abs() < 1e-5);
        // A shear [[1, 1], [0, 1]] has singular values φ and 1/φ.
        let shear = Mat3::from_cols(Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Z);
        let (lo, hi) = singular_range(shear);
        let phi = (1.0 + 5f32.sqrt()) / 2.0;
        assert!((lo - 1.0 / phi).abs() < 1e-4 && (hi - phi).abs() < 1e-4, "{lo} {hi}");
    }

    #[test]
    fn specular_slope_is_the_largest_slope_of_cos_pow_sigma() {
        for sigma in [2.0f32, 10.0, 100.0, 1000.0] {
            let numeric = (1..20000)
                .map(|i| {
                    let a = i as f64 * 1e-4;
                    let s = sigma as f64;
                    s * a.cos().powf(s - 1.0) * a.sin()
                })
                .fold(0.0, f64::max) as f32;
            let l = specular_slope(sigma);
            assert!((l - numeric).abs() <= 1e-3 * numeric, "σ = {sigma}: {l} against {numeric}");
            // ≈ √(σ/e) for large σ.
            if sigma >= 100.0 {
                assert!((l / (sigma / std::f32::consts::E).sqrt() - 1.0).abs() < 0.01);
            }
        }
        assert_eq!(specular_slope(0.5), 1.0);
    }

    #[test]
    fn highlight_half_width_is_where_cos_pow_sigma_halves() {
        for sigma in [1.0f32, 8.0, 60.0, 200.0] {
            let w = highlight_half_width(sigma);
            assert!((w.cos().powf(sigma) - 0.5).abs() < 1e-4, "σ = {sigma}");
            // ≈ √(2 ln 2 / σ) for large σ.
            if sigma >= 60.0 {
                assert!((w / (2.0 * 2f32.ln() / sigma).sqrt() - 1.0).abs() < 0.01);
            }
        }
    }

    #[test]
    fn mesh_stats_of_a_cube_and_a_sphere() {
        let cube = MeshStats::of(&material::shapes::cube(1.0));
        assert!(cube.face_deviation < 1e-5 && cube.normal_span < 1e-5, "{cube:?}");
        assert!((cube.max_edge - 8f32.sqrt()).abs() < 1e-5);
        assert_eq!((cube.tint_max, cube.tint_deviation), (1.0, 0.0));
        let sphere = MeshStats::of(&material::shapes::uv_sphere(1.0, 32, 16));
        // Neighbouring vertices are 2π/32 apart around and π/16 apart along a meridian; the
        // quads' diagonals are the widest spans.
        let step = std::f32::consts::PI / 16.0;
        assert!(sphere.normal_span > step * 0.99 && sphere.normal_span < step * 1.5, "{sphere:?}");
        assert!(sphere.face_deviation > 0.3 * step && sphere.face_deviation < step, "{sphere:?}");
        let mut tinted = material::shapes::cube(1.0);
        tinted.colors = Some((0..tinted.positions.len()).map(|i| Vec3::splat((i % 2) as f32)).collect());
        let t = MeshStats::of(&tinted);
        assert_eq!(t.tint_max, 1.0);
        assert!(t.tint_deviation > 0.3);
    }

    #[test]
    fn encoded_errors_are_largest_on_a_dark_floor() {
        let e = 0.01;
        let dark = encoded(Encoding::Srgb, Vec3::ZERO, Vec3::splat(e));
        let bright = encoded(Encoding::Srgb, Vec3::splat(0.5), Vec3::splat(e));
        assert!(dark > bright && (dark - material::frame::linear_to_srgb(e)).abs() < 1e-6);
        assert!((encoded(Encoding::Linear, Vec3::splat(0.5), Vec3::splat(e)) - e).abs() < 1e-6);
        // h(c) = c·enc′(c) matches a finite difference.
        let c = 0.3f32;
        let fd = (material::frame::linear_to_srgb(c + 1e-3) - material::frame::linear_to_srgb(c - 1e-3)) / 2e-3 * c;
        assert!((value_times_slope(Encoding::Srgb, c) - fd).abs() < 1e-3);
    }

    #[test]
    fn choose_takes_the_cheapest_within_the_bound() {
        let e = Estimate { flat: 0.002, gouraud: 0.001, ..Estimate::default() };
        assert_eq!(e.choose(0.003), ShadingMode::Flat);
        assert_eq!(e.choose(0.0015), ShadingMode::Gouraud);
        assert_eq!(e.choose(0.0005), ShadingMode::Phong);
    }
}
