//! Light culling per box of points: a light is left out where it provably contributes exactly
//! zero, so culling changes no pixel.
//!
//! A light is left out of a box when
//! - it has a finite range (`Attenuation::Range`) and no point of the box is within it;
//! - it is a spot light and the box lies outside its cone (the classic cutoff or the smooth
//!   cone's outer angle), tested on the box's bounding sphere;
//! - (per-pixel blocks, given the bounds of the block's normals) it has no ambient colour and
//!   lies behind every normal of the block: `N·L ≤ 0` for every normal N and every direction L
//!   from a point of the box to the light, bounded with interval arithmetic.
//!
//! Every test keeps a margin, so rounding never culls a light that reaches.

use glam::{DVec3, Vec3};
use lighting_math::{Cone, Light, LightKind, Lighting};

/// Relative margin of the facing test.
const FACING_MARGIN: f64 = 1e-3;
/// Angular margin of the cone test, radians.
const CONE_MARGIN: f64 = 1e-3;

/// The range test of every light of a lighting, as arrays (one pass over plain numbers per box,
/// where most of many lights fail it): a light with a range may reach the box only where
/// the box's nearest point to its position is within the range (plus a small margin, which
/// keeps the test conservative against rounding); a light without one always passes.
#[derive(Debug, Default)]
struct Spheres {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
    /// The squared range with its margin; +∞ for lights without a range.
    r2: Vec<f64>,
}

impl Spheres {
    fn fill(&mut self, lights: &[Light]) {
        for v in [&mut self.x, &mut self.y, &mut self.z, &mut self.r2] {
            v.clear();
        }
        for light in lights {
            let (p, r2) = match (light.range(), light.position()) {
                (Some(range), Some(p)) => {
                    let r = range as f64 * (1.0 + 1e-4);
                    (p.as_dvec3(), r * r)
                }
                _ => (DVec3::ZERO, f64::INFINITY),
            };
            self.x.push(p.x);
            self.y.push(p.y);
            self.z.push(p.z);
            self.r2.push(r2);
        }
    }

    fn len(&self) -> usize {
        self.r2.len()
    }

    /// Bit `j` set where light `start + j` (of the `n ≤ 64` from `start`) may reach the box
    /// `[lo, hi]`: the distance from the box's nearest point, (p.clamp(lo, hi) − p)² summed in
    /// x, y, z order, is not above the squared range. The box's bounds are never NaN (they are
    /// minima and maxima that skip NaN); a NaN position gives a NaN distance, which passes.
    #[inline(always)]
    fn within(&self, start: usize, n: usize, lo: DVec3, hi: DVec3) -> u64 {
        let r = start..start + n;
        let (x, y, z, r2) = (&self.x[r.clone()], &self.y[r.clone()], &self.z[r.clone()], &self.r2[r]);
        // Compare-and-select clamping (no NaN rules needed, see above), so that the loop
        // vectorises.
        let d = |c: f64, lo: f64, hi: f64| {
            let m = if c < lo { lo } else { c };
            let q = if m > hi { hi } else { m } - c;
            q * q
        };
        let mut bits = 0u64;
        for j in 0..n {
            let dist2 = d(x[j], lo.x, hi.x) + d(y[j], lo.y, hi.y) + d(z[j], lo.z, hi.z);
            let beyond = dist2 > r2[j];
            bits |= u64::from(!beyond) << j;
        }
        bits
    }
}

/// The tests other than the range ([`Spheres`]): the spot cone, and (given the normals'
/// bounds) the facing test.
fn reaches_otherwise(light: &Light, lo: DVec3, hi: DVec3, normals: Option<(DVec3, DVec3)>) -> bool {
    if let LightKind::Spot { position, direction, cone, .. } = light.kind
        && outside_cone(position.as_dvec3(), direction.as_dvec3(), cone, lo, hi)
    {
        return false;
    }
    if let Some((nlo, nhi)) = normals
        && light.ambient == Vec3::ZERO
        && behind(light, lo, hi, nlo, nhi)
    {
        return false;
    }
    true
}

/// True when the box lies entirely outside the spot cone (where `spot` is exactly 0).
fn outside_cone(apex: DVec3, axis: DVec3, cone: Cone, lo: DVec3, hi: DVec3) -> bool {
    let Some(axis) = axis.try_normalize() else { return false };
    let half_deg = match cone {
        Cone::Classic { cutoff_deg, .. } => cutoff_deg.min(90.0),
        Cone::Smooth { outer_deg, .. } => outer_deg,
    } as f64;
    if !(half_deg.is_finite() && half_deg < 90.0) {
        return false;
    }
    let centre = (lo + hi) * 0.5;
    let radius = (hi - lo).length() * 0.5;
    let v = centre - apex;
    let dist = v.length();
    if !(dist.is_finite() && radius.is_finite()) || dist <= radius * (1.0 + 1e-6) + 1e-12 {
        return false;
    }
    let angle = (v.dot(axis) / dist).clamp(-1.0, 1.0).acos();
    let spread = (radius / dist).asin();
    angle - spread > half_deg.to_radians() + CONE_MARGIN
}

/// True when every `N·L` is ≤ 0 (with a margin) for N in `[nlo, nhi]` and L towards the light
/// from any point of `[lo, hi]`.
fn behind(light: &Light, lo: DVec3, hi: DVec3, nlo: DVec3, nhi: DVec3) -> bool {
    let (olo, ohi) = match light.kind {
        LightKind::Directional { direction } => {
            let Some(d) = (-direction.as_dvec3()).try_normalize() else { return false };
            (d, d)
        }
        LightKind::Point { position, .. } | LightKind::Spot { position, .. } => {
            let p = position.as_dvec3();
            (p - hi, p - lo)
        }
        LightKind::Ambient => return false,
    };
    let mut max = 0.0;
    let mut scale = 0.0;
    for i in 0..3 {
        let corners = [nlo[i] * olo[i], nlo[i] * ohi[i], nhi[i] * olo[i], nhi[i] * ohi[i]];
        max += corners.into_iter().fold(f64::NEG_INFINITY, f64::max);
        scale += nlo[i].abs().max(nhi[i].abs()) * olo[i].abs().max(ohi[i].abs());
    }
    max.is_finite() && scale.is_finite() && max < -FACING_MARGIN * scale
}

/// Culls a frame's lights box by box into a reusable [`Lighting`], rebuilding it only when the
/// set of lights kept changes (neighbouring blocks usually share it). Allocates nothing once
/// its buffers have grown.
#[derive(Debug, Default)]
pub(crate) struct Culler {
    kept: Vec<u32>,
    last: Vec<u32>,
    /// `last` describes what the caller's lighting holds.
    valid: bool,
    /// The range test's arrays of the lighting culled from, built at its first cull after a
    /// [`Culler::reset`] or [`Culler::forget`].
    spheres: Spheres,
    spheres_valid: bool,
}

impl Culler {
    /// Forgets what the caller's lighting holds (call when the frame's lights change), and
    /// makes room for culling up to `n` lights without allocating (the caller's lighting, for
    /// [`Culler::cull`], reserves its own: [`Lighting::reserve_lights`]).
    pub fn reset(&mut self, n: usize) {
        self.valid = false;
        self.spheres_valid = false;
        self.kept.reserve(n.saturating_sub(self.kept.len()));
        self.last.reserve(n.saturating_sub(self.last.len()));
    }

    /// Forgets what the caller's lighting holds (call when the lighting culled from changes).
    pub fn forget(&mut self) {
        self.valid = false;
        self.spheres_valid = false;
    }

    /// Makes `out` the lighting of `all` restricted to the lights that may reach the box
    /// `[lo, hi]` (facing one of the normals in `normals`, if given). Returns false when every
    /// light is kept: then `all` is to be used and `out` is left as it was. `all` must be the
    /// lighting of the previous call unless [`Culler::reset`] or [`Culler::forget`] came between.
    pub fn cull(
        &mut self,
        all: &Lighting,
        lo: Vec3,
        hi: Vec3,
        normals: Option<(Vec3, Vec3)>,
        out: &mut Lighting,
    ) -> bool {
        if self.keep(all, lo, hi, normals).is_none() {
            return false;
        }
        if !self.valid || self.kept != self.last {
            out.assign_subset(all, self.kept.iter().map(|&i| i as usize));
            core::mem::swap(&mut self.kept, &mut self.last);
            self.valid = true;
        }
        true
    }

    /// The indices (increasing) of the lights of `all` that may reach the box `[lo, hi]`
    /// (facing one of the normals in `normals`, if given), for
    /// [`Lighting::shade_batch_subset`]; `None` when every light is kept. Copies no light.
    /// `all` must be the lighting of the previous call unless [`Culler::reset`] or
    /// [`Culler::forget`] came between (the range test's arrays are kept from call to call).
    pub fn keep(&mut self, all: &Lighting, lo: Vec3, hi: Vec3, normals: Option<(Vec3, Vec3)>) -> Option<&[u32]> {
        let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
        let normals = normals.map(|(a, b)| (a.as_dvec3(), b.as_dvec3()));
        let lights = all.lights();
        if !self.spheres_valid || self.spheres.len() != lights.len() {
            self.spheres.fill(lights);
            self.spheres_valid = true;
        }
        self.kept.clear();
        for start in (0..lights.len()).step_by(64) {
            let mut bits = self.spheres.within(start, (lights.len() - start).min(64), lo, hi);
            while bits != 0 {
                let i = start + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                if reaches_otherwise(&lights[i], lo, hi, normals) {
                    self.kept.push(i as u32);
                }
            }
        }
        (self.kept.len() != lights.len()).then_some(&self.kept[..])
    }

    /// [`Culler::cull`] by position only.
    pub fn cull_box(&mut self, all: &Lighting, lo: Vec3, hi: Vec3, out: &mut Lighting) -> bool {
        self.cull(all, lo, hi, None, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lighting_math::{Attenuation, Eye, LightingOptions};

    fn lighting(lights: &[Light]) -> Lighting {
        Lighting::new(lights, LightingOptions::default(), Eye::looking_at(Vec3::Z, Vec3::ZERO))
    }

    fn kept(all: &Lighting, lo: Vec3, hi: Vec3, normals: Option<(Vec3, Vec3)>) -> Vec<Light> {
        let mut c = Culler::default();
        let mut out = Lighting::default();
        c.reset(all.lights().len());
        out.reserve_lights(all.lights().len());
        let culled = if c.cull(all, lo, hi, normals, &mut out) { out.lights().to_vec() } else { all.lights().to_vec() };
        // The indices of `keep` name the very lights `cull` copies.
        let mut k = Culler::default();
        k.reset(all.lights().len());
        let named: Vec<Light> = match k.keep(all, lo, hi, normals) {
            Some(ix) => ix.iter().map(|&i| all.lights()[i as usize]).collect(),
            None => all.lights().to_vec(),
        };
        assert_eq!(named, culled);
        culled
    }

    #[test]
    fn culls_only_out_of_range_lights() {
        let near =
            Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 2.5 });
        let far =
            Light::point(Vec3::new(10.0, 0.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 3.0 });
        let unbounded = Light::point(Vec3::new(100.0, 0.0, 0.0), Vec3::ONE, 1.0);
        let sun = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0);
        let all = lighting(&[near, far, unbounded, sun]);
        assert_eq!(kept(&all, Vec3::splat(-1.0), Vec3::splat(1.0), None), [near, unbounded, sun]);
        assert_eq!(kept(&all, Vec3::new(8.0, 0.0, 0.0), Vec3::new(9.0, 1.0, 1.0), None), [far, unbounded, sun]);
        assert_eq!(kept(&all, Vec3::new(2.0, 0.0, 0.0), Vec3::new(8.0, 1.0, 1.0), None).len(), 4);
        assert_eq!(kept(&all, Vec3::splat(50.0), Vec3::splat(51.0), None), [unbounded, sun]);
    }

    #[test]
    fn culls_boxes_outside_a_spot_cone() {
        let cone = Cone::Classic { cutoff_deg: 20.0, exponent: 0.0 };
        let spot = Light::spot(Vec3::new(0.0, 5.0, 0.0), Vec3::NEG_Y, Vec3::ONE, 1.0).with_cone(cone);
        let all = lighting(&[spot]);
        // Straight below: inside. Far to the side at the same height: outside.
        assert_eq!(kept(&all, Vec3::splat(-0.5), Vec3::splat(0.5), None).len(), 1);
        assert!(kept(&all, Vec3::new(6.0, -0.5, -0.5), Vec3::new(7.0, 0.5, 0.5), None).is_empty());
        // A box straddling the cone's edge (tan 20° · 5 ≈ 1.82) is kept.
        assert_eq!(kept(&all, Vec3::new(1.7, -0.1, -0.1), Vec3::new(2.0, 0.1, 0.1), None).len(), 1);
        // A box around the apex is kept.
        assert_eq!(kept(&all, Vec3::new(-1.0, 4.0, -1.0), Vec3::new(1.0, 6.0, 1.0), None).len(), 1);
    }

    #[test]
    fn culls_lights_behind_every_normal_unless_they_have_ambient() {
        let above = Light::point(Vec3::new(0.0, 3.0, 0.0), Vec3::ONE, 1.0);
        let below = Light::point(Vec3::new(0.0, -3.0, 0.0), Vec3::ONE, 1.0);
        let below_ambient = Light { ambient: Vec3::splat(0.1), ..below };
        let sun_below = Light::directional(Vec3::Y, Vec3::ONE, 1.0);
        let all = lighting(&[above, below, below_ambient, sun_below]);
        let up = Some((Vec3::new(-0.1, 0.9, -0.1), Vec3::new(0.1, 1.0, 0.1)));
        let (lo, hi) = (Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0));
        assert_eq!(kept(&all, lo, hi, up), [above, below_ambient]);
        // Normals spanning every direction keep every light.
        let any = Some((Vec3::splat(-1.0), Vec3::splat(1.0)));
        assert_eq!(kept(&all, lo, hi, any).len(), 4);
        // A light level with the box's plane is kept (N·L reaches 0 and above at grazing).
        let level = Light::point(Vec3::new(5.0, 0.0, 0.0), Vec3::ONE, 1.0);
        assert_eq!(kept(&lighting(&[level]), lo, hi, up).len(), 1);
    }
}
