//! The lighting equation, written once over [`Real`] for every precision and lane width.
//!
//! For one light at a surface point, with N the unit normal, L the unit vector to the light
//! (directional: −direction), E the unit vector to the eye, R the reflection of L about N:
//!
//! ```text
//! contribution = att · spot · ( l_a⊗m_a + max(N·L, 0)·l_d⊗m_d + [N·L > 0]·s^σ·l_s⊗m_s )
//! s = max(R·E, 0) (Phong) or max(N·H, 0) with H = normalize(L + E) (Blinn)
//! colour = m_e + global_ambient⊗m_a + Σ contributions
//! ```
//!
//! Defined results on the hard cases (every one of them finite for finite input):
//! - **d = 0** (light at the point): L is taken to be N (the light faces the surface head-on);
//!   attenuation denominators are clamped at [`MIN_ATTENUATION_DENOMINATOR`].
//! - **Eye at the point** (local viewer): E is taken to be N.
//! - **L = −E**: the halfway vector is undefined; H is taken as zero, so `s = 0`.
//! - **N·L = 0** exactly: no diffuse and no specular (`[N·L > 0]` is 0).
//! - **σ = 0**: `s^0 = 1` wherever N·L > 0, including `s = 0` (0⁰ = 1).
//! - **Large σ** (up to 10⁶ and beyond): `s^σ` is computed as `exp(σ·ln(1 − u))` with
//!   `u = |N − H|²/2` (Blinn) or `|R − E|²/2` (Phong), which is `1 − s` without the cancellation
//!   of `1 − cos` near the highlight's centre: the f32 path keeps narrow highlights accurate.
//! - **Zero-length or non-finite normal**: no diffuse and no specular; ambient and emissive remain.
//! - **Unnormalised normal**: normalised first.
//! - **Tiny, huge and denormal vectors**: every normalisation divides by the largest component
//!   first ([`V3::robust_normalize`]), so neither squares underflow nor overflow.

use crate::light::{Attenuation, Cone, Light, LightKind, MIN_ATTENUATION_DENOMINATOR};
use crate::options::{LightingOptions, Specular, Viewer};
use crate::real::{Mask, Real, V3};
use crate::surface::Surface;

/// A light prepared for evaluation in precision `T`: cosines computed, values splatted.
#[derive(Clone, Copy, Debug)]
pub struct Prepared<T> {
    kind: PreparedKind<T>,
    ambient: V3<T>,
    diffuse: V3<T>,
    specular: V3<T>,
}

#[derive(Clone, Copy, Debug)]
enum PreparedKind<T> {
    Ambient,
    Directional { to_light: V3<T> },
    Positional { position: V3<T>, attenuation: PreparedAttenuation<T>, spot: Option<PreparedCone<T>> },
}

#[derive(Clone, Copy, Debug)]
enum PreparedAttenuation<T> {
    None,
    Classic { kc: T, kl: T, kq: T },
    Range { inv_range: T },
}

#[derive(Clone, Copy, Debug)]
struct PreparedCone<T> {
    axis: V3<T>,
    form: ConeForm<T>,
}

#[derive(Clone, Copy, Debug)]
enum ConeForm<T> {
    Classic { cos_cutoff: T, exponent: T },
    Smooth { cos_outer: T, inv_span: T },
}

/// cos of an angle in degrees, computed in f64, with cos 90° exactly 0.
fn cos_deg(deg: f32) -> f64 {
    if deg == 90.0 { 0.0 } else { (deg as f64).to_radians().cos() }
}

impl<T: Real> Prepared<T> {
    /// Prepares `light` for precision `T`.
    pub fn new(light: &Light) -> Self {
        let v = V3::<T>::from_vec3;
        let kind = match light.kind {
            LightKind::Ambient => PreparedKind::Ambient,
            LightKind::Directional { direction } => PreparedKind::Directional { to_light: v(-direction) },
            LightKind::Point { position, attenuation } => {
                PreparedKind::Positional { position: v(position), attenuation: prepare_att(attenuation), spot: None }
            }
            LightKind::Spot { position, direction, attenuation, cone } => {
                let form = match cone {
                    Cone::Classic { cutoff_deg, exponent } => {
                        ConeForm::Classic { cos_cutoff: T::splat(cos_deg(cutoff_deg)), exponent: T::from_f32(exponent) }
                    }
                    Cone::Smooth { inner_deg, outer_deg } => {
                        let (ci, co) = (cos_deg(inner_deg), cos_deg(outer_deg));
                        ConeForm::Smooth { cos_outer: T::splat(co), inv_span: T::splat(1.0 / (ci - co).max(0.001)) }
                    }
                };
                PreparedKind::Positional {
                    position: v(position),
                    attenuation: prepare_att(attenuation),
                    spot: Some(PreparedCone { axis: v(direction), form }),
                }
            }
        };
        Prepared { kind, ambient: v(light.ambient), diffuse: v(light.diffuse), specular: v(light.specular) }
    }
}

fn prepare_att<T: Real>(a: Attenuation) -> PreparedAttenuation<T> {
    match a {
        Attenuation::None => PreparedAttenuation::None,
        Attenuation::Classic { constant, linear, quadratic } => PreparedAttenuation::Classic {
            kc: T::from_f32(constant),
            kl: T::from_f32(linear),
            kq: T::from_f32(quadratic),
        },
        Attenuation::Range { range } => PreparedAttenuation::Range { inv_range: T::splat(1.0 / range as f64) },
    }
}

/// Material colours in precision `T` (the diffuse may vary per lane, for vertex colours).
#[derive(Clone, Copy, Debug)]
pub struct SurfaceT<T> {
    /// m_a.
    pub ambient: V3<T>,
    /// m_d.
    pub diffuse: V3<T>,
    /// m_s.
    pub specular: V3<T>,
    /// m_e.
    pub emissive: V3<T>,
    /// σ.
    pub shininess: T,
}

impl<T: Real> SurfaceT<T> {
    /// The surface in every lane.
    #[inline(always)]
    pub fn splat(s: &Surface) -> Self {
        SurfaceT {
            ambient: V3::from_vec3(s.ambient),
            diffuse: V3::from_vec3(s.diffuse),
            specular: V3::from_vec3(s.specular),
            emissive: V3::from_vec3(s.emissive),
            shininess: T::from_f32(s.shininess),
        }
    }
}

/// The terms at a point (or lane of points) in precision `T`.
#[derive(Clone, Copy, Debug)]
pub struct TermsT<T> {
    /// Ambient.
    pub ambient: V3<T>,
    /// Diffuse.
    pub diffuse: V3<T>,
    /// Specular.
    pub specular: V3<T>,
    /// Emissive.
    pub emissive: V3<T>,
}

/// The eye, prepared.
#[derive(Clone, Copy, Debug)]
pub struct EyeT<T> {
    /// Eye position.
    pub position: V3<T>,
    /// Camera backward axis.
    pub backward: V3<T>,
}

/// `x^σ` for `x = 1 − u` (`u = 1 − x` given without cancellation), `0 ≤ x ≤ 1`; `0⁰ = 1`.
#[inline(always)]
fn pow_one_minus<T: Real>(u: T, sigma: T) -> T {
    let zero = T::splat(0.0);
    let one = T::splat(1.0);
    let u = u.max(zero).min(one);
    // ln(1 − u) is −∞ at u = 1, so σ·ln is −∞ (exp gives 0) unless σ = 0, selected as 1.
    let p = (sigma * (-u).ln_1p()).exp();
    T::select(sigma.eq(zero), one, T::select(u.lt(one), p, zero))
}

/// Shades one point (or one lane of points) with every light: the core of every render path.
///
/// `normal` need not be unit length; `back_facing` flips it when `options.two_sided`.
#[inline(always)]
pub fn shade_point<T: Real>(
    lights: &[Prepared<T>],
    options: &LightingOptions,
    eye: &EyeT<T>,
    position: V3<T>,
    normal: V3<T>,
    back_facing: T::Mask,
    surface: &SurfaceT<T>,
) -> TermsT<T> {
    let zero = T::splat(0.0);
    let (n, _, n_valid) = normal.robust_normalize();
    let n = if options.two_sided { V3::select(back_facing, n.neg(), n) } else { n };
    let e = match options.viewer {
        Viewer::Local => {
            let (e, _, ok) = eye.position.sub(position).robust_normalize();
            V3::select(ok, e, n)
        }
        Viewer::Infinite => eye.backward,
    };
    let mut ambient = V3::from_vec3(options.global_ambient).mul(surface.ambient);
    let mut diffuse = V3::zero();
    let mut specular = V3::zero();
    for light in lights {
        let (l, weight) = match light.kind {
            PreparedKind::Ambient => {
                ambient = ambient.add(light.ambient.mul(surface.ambient));
                continue;
            }
            PreparedKind::Directional { to_light } => (to_light, T::splat(1.0)),
            PreparedKind::Positional { position: lp, attenuation, spot } => {
                let (l, d, ok) = lp.sub(position).robust_normalize();
                let l = V3::select(ok, l, n);
                (l, attenuate(attenuation, d) * cone(spot, l))
            }
        };
        ambient = ambient.add(light.ambient.mul(surface.ambient).scale(weight));
        let ndl = n.dot(l);
        let lit = ndl.gt(zero).and(n_valid);
        let lambert = T::select(lit, ndl, zero);
        diffuse = diffuse.add(light.diffuse.mul(surface.diffuse).scale(weight * lambert));
        let u = match options.specular {
            Specular::Blinn => {
                let (h, _, h_ok) = l.add(e).robust_normalize();
                let nh = n.sub(h);
                T::select(h_ok, nh.dot(nh) * T::splat(0.5), T::splat(1.0))
            }
            Specular::Phong => {
                let r = n.scale(ndl + ndl).sub(l);
                let re = r.sub(e);
                re.dot(re) * T::splat(0.5)
            }
        };
        let s = T::select(lit, pow_one_minus(u, surface.shininess), zero);
        specular = specular.add(light.specular.mul(surface.specular).scale(weight * s));
    }
    TermsT { ambient, diffuse, specular, emissive: surface.emissive }
}

#[inline(always)]
fn attenuate<T: Real>(a: PreparedAttenuation<T>, d: T) -> T {
    let one = T::splat(1.0);
    let floor = T::splat(MIN_ATTENUATION_DENOMINATOR);
    match a {
        PreparedAttenuation::None => one,
        PreparedAttenuation::Classic { kc, kl, kq } => one / (kc + kl * d + kq * d * d).max(floor),
        PreparedAttenuation::Range { inv_range } => {
            let q = d * inv_range;
            let q2 = q * q;
            let window = (one - q2 * q2).max(T::splat(0.0)).min(one);
            window / (d * d).max(floor)
        }
    }
}

#[inline(always)]
fn cone<T: Real>(spot: Option<PreparedCone<T>>, l: V3<T>) -> T {
    let Some(c) = spot else { return T::splat(1.0) };
    let zero = T::splat(0.0);
    let cos_theta = -l.dot(c.axis);
    match c.form {
        ConeForm::Classic { cos_cutoff, exponent } => {
            // 1 − cos θ = |(−L) − axis|²/2, exact near the axis.
            let w = l.neg().sub(c.axis);
            let u = w.dot(w) * T::splat(0.5);
            let inside = cos_theta.ge(cos_cutoff).and(cos_theta.ge(zero));
            T::select(inside, pow_one_minus(u, exponent), zero)
        }
        ConeForm::Smooth { cos_outer, inv_span } => {
            let t = ((cos_theta - cos_outer) * inv_span).max(zero).min(T::splat(1.0));
            t * t
        }
    }
}
