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
//! The defined results of the hard cases (light or eye at the point, L = −E, σ = 0, degenerate
//! normals, overflow, …) are listed in the crate docs, section "Hard cases": that list is the
//! contract this module implements.

use crate::light::{Attenuation, Cone, Light, LightKind, MIN_ATTENUATION_DENOMINATOR};
use crate::options::{LightingOptions, Specular, Viewer};
use crate::real::{FromScalar, Mask, Real, V3};
use crate::surface::Surface;

/// A light prepared for evaluation in precision `T`: cosines computed, values splatted.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Prepared<T> {
    kind: PreparedKind<T>,
    ambient: V3<T>,
    diffuse: V3<T>,
    specular: V3<T>,
    /// Which of the three colours are not all zero: a term whose colour is zero adds exactly
    /// zero, so its work is skipped.
    has: Has,
    /// Whether the light's geometry is usable (see [`Prepared::new`]); where not, the colours
    /// are zero and the geometry a harmless stand-in.
    usable: bool,
}

/// Which colours of a light are not zero.
#[derive(Clone, Copy, Debug)]
struct Has {
    ambient: bool,
    diffuse: bool,
    specular: bool,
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
    Classic {
        kc: T,
        kl: T,
        kq: T,
    },
    /// `beyond_d2`: a squared distance past which the window is exactly zero (see
    /// [`range_cull_d2`]), so a group of lanes that are all beyond it skips the light.
    Range {
        inv_range: T,
        beyond_d2: T,
    },
}

#[derive(Clone, Copy, Debug)]
struct PreparedCone<T> {
    axis: V3<T>,
    form: ConeForm<T>,
}

#[derive(Clone, Copy, Debug)]
enum ConeForm<T> {
    Classic { one_minus_cos_cutoff: T, exponent: T },
    Smooth { cos_outer: T, inv_span: T },
}

/// cos of an angle in degrees, computed in f64, with cos 90° exactly 0.
fn cos_deg(deg: f32) -> f64 {
    if deg == 90.0 { 0.0 } else { (deg as f64).to_radians().cos() }
}

/// 1 − cos of an angle in degrees, as 2·sin²(θ/2) in f64 (no cancellation near 0°), 1 at 90°.
fn one_minus_cos_deg(deg: f32) -> f64 {
    if deg == 90.0 { 1.0 } else { 2.0 * ((deg as f64).to_radians() * 0.5).sin().powi(2) }
}

/// `v` normalised in `f64` and rounded to `T`; `None` for a zero or non-finite vector.
fn unit<T: Real>(v: glam::Vec3) -> Option<V3<T>> {
    let d = v.as_dvec3();
    let m = d.abs().max_element();
    if !d.is_finite() || m == 0.0 {
        return None;
    }
    let u = (d / m).normalize();
    Some(V3::new(T::splat(u.x), T::splat(u.y), T::splat(u.z)))
}

impl<T: Real> Prepared<T> {
    /// Prepares `light` for precision `T`.
    pub(crate) fn new(light: &Light) -> Self {
        let v = V3::<T>::from_vec3;
        // Where the geometry is unusable (zero or non-finite direction, non-finite position), the
        // light lights nothing: its colours count as zero, and its geometry is replaced by a harmless one.
        let mut usable = true;
        let mut dir = |d: glam::Vec3| {
            unit::<T>(d).unwrap_or_else(|| {
                usable = false;
                V3::new(T::splat(0.0), T::splat(-1.0), T::splat(0.0))
            })
        };
        let kind = match light.kind {
            LightKind::Ambient => PreparedKind::Ambient,
            LightKind::Directional { direction } => PreparedKind::Directional { to_light: dir(direction).neg() },
            LightKind::Point { position, attenuation } => {
                PreparedKind::Positional { position: v(position), attenuation: prepare_att(attenuation), spot: None }
            }
            LightKind::Spot { position, direction, attenuation, cone } => {
                let axis = dir(direction);
                let form = match cone {
                    Cone::Classic { cutoff_deg, exponent } => ConeForm::Classic {
                        one_minus_cos_cutoff: T::splat(one_minus_cos_deg(cutoff_deg)),
                        exponent: T::from_f32(exponent.max(0.0)),
                    },
                    Cone::Smooth { inner_deg, outer_deg } => {
                        let (ci, co) = (cos_deg(inner_deg), cos_deg(outer_deg));
                        ConeForm::Smooth { cos_outer: T::splat(co), inv_span: T::splat(1.0 / (ci - co).max(0.001)) }
                    }
                };
                PreparedKind::Positional {
                    position: v(position),
                    attenuation: prepare_att(attenuation),
                    spot: Some(PreparedCone { axis, form }),
                }
            }
        };
        let usable = usable && light.position().is_none_or(|p| p.is_finite());
        let colour = |c: glam::Vec3| if usable { v(c) } else { V3::zero() };
        let has = |c: glam::Vec3| usable && c != glam::Vec3::ZERO;
        Prepared {
            kind,
            ambient: colour(light.ambient),
            diffuse: colour(light.diffuse),
            specular: colour(light.specular),
            has: Has { ambient: has(light.ambient), diffuse: has(light.diffuse), specular: has(light.specular) },
            usable,
        }
    }
}

impl Prepared<f32> {
    /// The public, plain-data view of the `f32` preparation.
    pub(crate) fn to_public(self) -> crate::prepared::PreparedLight {
        use crate::prepared::{PreparedAttenuation as A, PreparedCone as C, PreparedGeometry as G};
        let v = |v: V3<f32>| glam::Vec3::new(v.x, v.y, v.z);
        let geometry = match self.kind {
            PreparedKind::Ambient => G::Ambient,
            PreparedKind::Directional { to_light } => G::Directional { to_light: v(to_light) },
            PreparedKind::Positional { position, attenuation, spot } => G::Positional {
                position: v(position),
                attenuation: match attenuation {
                    PreparedAttenuation::None => A::None,
                    PreparedAttenuation::Classic { kc, kl, kq } => A::Classic { kc, kl, kq },
                    PreparedAttenuation::Range { inv_range, .. } => A::Range { inv_range },
                },
                spot: spot.map(|c| {
                    let form = match c.form {
                        ConeForm::Classic { one_minus_cos_cutoff, exponent } => {
                            C::Classic { one_minus_cos_cutoff, exponent }
                        }
                        ConeForm::Smooth { cos_outer, inv_span } => C::Smooth { cos_outer, inv_span },
                    };
                    (v(c.axis), form)
                }),
            },
        };
        crate::prepared::PreparedLight {
            geometry,
            ambient: v(self.ambient),
            diffuse: v(self.diffuse),
            specular: v(self.specular),
            usable: self.usable,
        }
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
        Attenuation::Range { range } => PreparedAttenuation::Range {
            inv_range: T::splat(1.0 / range as f64),
            beyond_d2: T::splat(range_cull_d2(range)),
        },
    }
}

/// The squared distance beyond which a `range` light's window 1 − (d/range)⁴ is exactly zero
/// in the evaluation below, in either precision: (range·(1 + 10⁻³))². Past it the computed
/// distance exceeds range·(1 + 10⁻³)·(1 − 4ε) and q = d·(1/range) exceeds 1, so q⁴ > 1 and the
/// window clamps to 0: the light adds exactly nothing, and skipping it changes no bit.
/// `+∞` (never skip) where the square would leave the range in which `f32` keeps that margin.
fn range_cull_d2(range: f32) -> f64 {
    let r = range as f64 * (1.0 + 1e-3);
    let d2 = r * r;
    let tiny = f32::MIN_POSITIVE as f64 * 1024.0;
    if d2.is_finite() && d2 >= tiny && d2 <= f32::MAX as f64 * 0.5 { d2 } else { f64::INFINITY }
}

/// Material colours in precision `T` (the diffuse may vary per lane, for vertex colours).
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfaceT<T> {
    /// m_a.
    pub(crate) ambient: V3<T>,
    /// m_d.
    pub(crate) diffuse: V3<T>,
    /// m_s.
    pub(crate) specular: V3<T>,
    /// m_e.
    pub(crate) emissive: V3<T>,
    /// σ.
    pub(crate) shininess: T,
}

impl<T: Real> SurfaceT<T> {
    /// The surface in every lane.
    #[inline(always)]
    pub(crate) fn splat(s: &Surface) -> Self {
        SurfaceT {
            ambient: V3::from_vec3(s.ambient),
            diffuse: V3::from_vec3(s.diffuse),
            specular: V3::from_vec3(s.specular),
            emissive: V3::from_vec3(s.emissive),
            // Negative and NaN σ are invalid input; `max` maps both to 0 (NaN falls to the 0).
            shininess: T::from_f32(s.shininess.max(0.0)),
        }
    }
}

/// The terms at a point (or lane of points) in precision `T`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TermsT<T> {
    /// Ambient.
    pub(crate) ambient: V3<T>,
    /// Diffuse.
    pub(crate) diffuse: V3<T>,
    /// Specular.
    pub(crate) specular: V3<T>,
    /// Emissive.
    pub(crate) emissive: V3<T>,
}

/// The eye, prepared.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EyeT<T> {
    /// Eye position.
    pub(crate) position: V3<T>,
    /// Camera backward axis, unit length.
    pub(crate) backward: V3<T>,
}

impl<T: Real> EyeT<T> {
    /// Prepares `eye`: the backward axis is normalised in `f64` (+Z where it is zero or non-finite).
    pub(crate) fn new(eye: &crate::Eye) -> Self {
        let backward = unit(eye.backward).unwrap_or(V3::new(T::splat(0.0), T::splat(0.0), T::splat(1.0)));
        EyeT { position: V3::from_vec3(eye.position), backward }
    }

    /// The same eye in the lanes of `L`.
    #[inline(always)]
    pub(crate) fn lift<L: FromScalar<T>>(&self) -> EyeT<L> {
        let v = |v: V3<T>| V3::new(L::lift(v.x), L::lift(v.y), L::lift(v.z));
        EyeT { position: v(self.position), backward: v(self.backward) }
    }
}

/// `v` saturated at `f32::MAX` (see the crate docs, "Hard cases": overflow).
#[inline(always)]
fn sat<T: Real>(v: V3<T>) -> V3<T> {
    let m = T::splat(f32::MAX as f64);
    V3::new(v.x.min(m), v.y.min(m), v.z.min(m))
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
pub(crate) fn shade_point<'a, S: Real + 'a, T: FromScalar<S>>(
    lights: impl IntoIterator<Item = &'a Prepared<S>>,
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
    // The light sums Σ weight·l (the material colour factored out of each sum, and applied once
    // at the end): fewer registers and products per light. All terms are ≥ 0, so the sums can
    // reach ∞ (huge finite colours) but never NaN; `sat` brings them back before the product.
    let mut ambient = V3::from_vec3(options.global_ambient);
    let mut diffuse = V3::zero();
    let mut specular = V3::zero();
    // A material without specular colour gets no specular term at all: its work is skipped
    // (the term is exactly zero either way, as every light sum is finite after `sat`).
    let m_s = surface.specular;
    let any_specular = !m_s.x.eq(zero).and(m_s.y.eq(zero)).and(m_s.z.eq(zero)).all();
    for light in lights {
        // Each value is broadcast where it is used (no lifted copy of the light is built).
        let lv = |v: V3<S>| V3::new(T::lift(v.x), T::lift(v.y), T::lift(v.z));
        let (l, weight) = match light.kind {
            PreparedKind::Ambient => {
                ambient = ambient.add(lv(light.ambient));
                continue;
            }
            PreparedKind::Directional { to_light } => (lv(to_light), T::splat(1.0)),
            PreparedKind::Positional { position: lp, attenuation, spot } => {
                let offset = lv(lp).sub(position);
                // A ranged light that no lane of the group is within adds exactly zero to every
                // sum (its weight is 0 and its colours finite): skipped before any other work.
                // NaN distances fail the test, so such lanes keep the general path.
                if let PreparedAttenuation::Range { beyond_d2, .. } = attenuation
                    && offset.dot(offset).gt(T::lift(beyond_d2)).all()
                {
                    continue;
                }
                let (l, d, ok, common) = offset.robust_normalize_tell();
                if common {
                    // Every lane valid, its distance far inside f32's range: reachable, no
                    // fallback direction, no saturation (the general branch's results, exactly).
                    (l, attenuate(attenuation, d) * cone(spot, l))
                } else {
                    let l = V3::select(ok, l, n);
                    let d = d.min(T::splat(f32::MAX as f64));
                    // Out of reach where the offset leaves f32's range (in f64 too, so both agree).
                    let big = offset.x.abs().max(offset.y.abs()).max(offset.z.abs());
                    let max = T::splat(f32::MAX as f64);
                    let reachable = big.lt(max).or(big.eq(max));
                    (l, T::select(reachable, attenuate(attenuation, d) * cone(spot, l), zero))
                }
            }
        };
        // Terms whose light colour is zero add exactly zero (the weights are finite): skipped.
        if light.has.ambient {
            ambient = ambient.add(lv(light.ambient).scale(weight));
        }
        let ndl = n.dot(l);
        let lit = ndl.gt(zero).and(n_valid);
        if light.has.diffuse {
            let lambert = T::select(lit, ndl, zero);
            diffuse = diffuse.add(lv(light.diffuse).scale(weight * lambert));
        }
        if !(light.has.specular && any_specular) {
            continue;
        }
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
        specular = specular.add(lv(light.specular).scale(weight * s));
    }
    let term = |sum: V3<T>, m: V3<T>| sat(sat(sum).mul(m));
    TermsT {
        ambient: term(ambient, surface.ambient),
        diffuse: term(diffuse, surface.diffuse),
        specular: term(specular, surface.specular),
        emissive: sat(surface.emissive),
    }
}

#[inline(always)]
fn attenuate<S: Real, T: FromScalar<S>>(a: PreparedAttenuation<S>, d: T) -> T {
    let one = T::splat(1.0);
    let floor = T::splat(MIN_ATTENUATION_DENOMINATOR);
    match a {
        PreparedAttenuation::None => one,
        PreparedAttenuation::Classic { kc, kl, kq } => {
            one / (T::lift(kc) + T::lift(kl) * d + T::lift(kq) * d * d).max(floor)
        }
        PreparedAttenuation::Range { inv_range, .. } => {
            let q = d * T::lift(inv_range);
            let q2 = q * q;
            let window = (one - q2 * q2).max(T::splat(0.0)).min(one);
            window / (d * d).max(floor)
        }
    }
}

#[inline(always)]
fn cone<S: Real, T: FromScalar<S>>(spot: Option<PreparedCone<S>>, l: V3<T>) -> T {
    let Some(c) = spot else { return T::splat(1.0) };
    let zero = T::splat(0.0);
    let axis = V3::new(T::lift(c.axis.x), T::lift(c.axis.y), T::lift(c.axis.z));
    let cos_theta = -l.dot(axis);
    match c.form {
        ConeForm::Classic { one_minus_cos_cutoff, exponent } => {
            // u = 1 − cos θ as |(−L) − axis|²/2 near the axis (where 1 − cos θ would cancel, and
            // f32's cos θ cannot tell angles below ~0.02° from 0); away from it, 1 − cos θ itself,
            // so that cos θ = 0 gives exactly 0^exponent. Inside where u ≤ 1 − cos cutoff.
            let w = l.neg().sub(axis);
            let half = T::splat(0.5);
            let u = T::select(cos_theta.lt(half), T::splat(1.0) - cos_theta, w.dot(w) * half);
            let limit = T::lift(one_minus_cos_cutoff);
            let inside = u.lt(limit).or(u.eq(limit)).and(cos_theta.ge(zero));
            T::select(inside, pow_one_minus(u, T::lift(exponent)), zero)
        }
        ConeForm::Smooth { cos_outer, inv_span } => {
            let t = ((cos_theta - T::lift(cos_outer)) * T::lift(inv_span)).max(zero).min(T::splat(1.0));
            t * t
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The window of a `range` light at the distance its squared offset `d2` gives, as the
    /// equation computes it in `T`.
    fn window_at<T: Real + FromScalar<T>>(range: f32, d2: T) -> T {
        attenuate::<T, T>(prepare_att::<T>(Attenuation::Range { range }), d2.sqrt())
    }

    #[test]
    fn lanes_beyond_the_cull_distance_get_exactly_zero() {
        // Ranges over many binades, and squared offsets from just past the bound outwards: the
        // skipped light would have added exactly zero in both precisions.
        let mut checked = 0;
        for e in -30..=30 {
            for m in [1.0f32, 1.1, 1.37, 1.5, 1.99] {
                let range = m * 2f32.powi(e);
                let b = range_cull_d2(range);
                assert!(b.is_finite(), "range {range}: no bound");
                for k in 0..64 {
                    let d2 = b * (1.0 + k as f64 * 1e-5);
                    let (f, g) = ((d2 as f32).max(next_up(b as f32)), d2);
                    assert_eq!(window_at::<f32>(range, f), 0.0, "f32: range {range}, d² {f}");
                    assert_eq!(window_at::<f64>(range, g), 0.0, "f64: range {range}, d² {g}");
                    checked += 1;
                }
                // And the bound is tight enough to cull: a little past the range itself reaches
                // nothing, and the bound is within 0.3 % of the squared range.
                assert!(b < (range as f64).powi(2) * 1.003, "range {range}: bound {b} too loose");
            }
        }
        assert!(checked > 10_000);
        // Ranges whose squared bound leaves f32 are never culled this way.
        assert_eq!(range_cull_d2(1e30), f64::INFINITY);
        assert_eq!(range_cull_d2(1e-25), f64::INFINITY);
    }

    fn next_up(x: f32) -> f32 {
        f32::from_bits(x.to_bits() + 1)
    }
}
