//! Light culling per batch of pixels: lights with a finite range that cannot reach any of the
//! batch's points are left out.

use glam::Vec3;
use lighting_math::{Light, Lighting};

/// True when `light` may reach some point of the box `[lo, hi]`.
///
/// A light with a range contributes exactly zero beyond it (`Attenuation::Range`), so culling it
/// changes no pixel; directional, ambient and unbounded lights always reach.
fn reaches(light: &Light, lo: Vec3, hi: Vec3) -> bool {
    match (light.range(), light.position()) {
        (Some(range), Some(p)) => {
            let dist2 = (p.clamp(lo, hi) - p).length_squared();
            // A small margin keeps the test conservative against rounding.
            let r = range * (1.0 + 1e-4);
            dist2 <= r * r
        }
        _ => true,
    }
}

/// Culls the frame's lights box by box, reusing the last culled [`Lighting`] while the set of
/// lights that reach stays the same (neighbouring blocks usually share it).
pub(crate) struct Culler<'a> {
    all: &'a Lighting,
    kept: Vec<Light>,
    candidate: Vec<Light>,
    cached: Option<Lighting>,
}

impl<'a> Culler<'a> {
    /// A culler of `all`'s lights.
    pub fn new(all: &'a Lighting) -> Culler<'a> {
        Culler { all, kept: Vec::new(), candidate: Vec::new(), cached: None }
    }

    /// The lighting with only the lights that may reach the box `[lo, hi]`.
    pub fn for_box(&mut self, lo: Vec3, hi: Vec3) -> &Lighting {
        let lights = self.all.lights();
        self.candidate.clear();
        self.candidate.extend(lights.iter().filter(|l| reaches(l, lo, hi)).copied());
        if self.candidate.len() == lights.len() {
            return self.all;
        }
        if self.cached.is_none() || self.candidate != self.kept {
            core::mem::swap(&mut self.kept, &mut self.candidate);
            self.cached = None;
        }
        let (all, kept) = (self.all, &self.kept);
        self.cached.get_or_insert_with(|| all.with_lights(kept))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use lighting_math::{Attenuation, Eye, LightingOptions};

    #[test]
    fn culls_only_out_of_range_lights() {
        let near =
            Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 2.5 });
        let far =
            Light::point(Vec3::new(10.0, 0.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 3.0 });
        let unbounded = Light::point(Vec3::new(100.0, 0.0, 0.0), Vec3::ONE, 1.0);
        let sun = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0);
        let all = Lighting::new(
            &[near, far, unbounded, sun],
            LightingOptions::default(),
            Eye::looking_at(Vec3::Z, Vec3::ZERO),
        );
        let mut c = Culler::new(&all);
        assert_eq!(c.for_box(Vec3::splat(-1.0), Vec3::splat(1.0)).lights(), &[near, unbounded, sun]);
        assert_eq!(c.for_box(Vec3::splat(-1.0), Vec3::splat(0.5)).lights(), &[near, unbounded, sun]);
        assert_eq!(c.for_box(Vec3::new(8.0, 0.0, 0.0), Vec3::new(9.0, 1.0, 1.0)).lights(), &[far, unbounded, sun]);
        assert_eq!(c.for_box(Vec3::new(2.0, 0.0, 0.0), Vec3::new(8.0, 1.0, 1.0)).lights().len(), 4);
        assert_eq!(c.for_box(Vec3::splat(50.0), Vec3::splat(51.0)).lights(), &[unbounded, sun]);
    }
}
