//! Per-tile light culling: lights with a finite range that cannot reach a tile's visible points.

use glam::Vec3;
use lighting_math::{Light, Lighting};

/// The lights that may reach some point of the box `[lo, hi]`, or `None` when all of them may.
///
/// A light with a range contributes exactly zero beyond it (`Attenuation::Range`), so culling it
/// changes no pixel; directional, ambient and unbounded lights are always kept.
pub(crate) fn cull(lights: &[Light], lo: Vec3, hi: Vec3) -> Option<Vec<Light>> {
    let reaches = |l: &Light| match (l.range(), l.position()) {
        (Some(range), Some(p)) => {
            let dist2 = (p.clamp(lo, hi) - p).length_squared();
            // A small margin keeps the test conservative against rounding.
            dist2 <= (range * (1.0 + 1e-4)) * (range * (1.0 + 1e-4))
        }
        _ => true,
    };
    if lights.iter().all(reaches) {
        return None;
    }
    Some(lights.iter().filter(|l| reaches(l)).copied().collect())
}

/// `lighting` restricted to the lights reaching `[lo, hi]` (a clone of it when all do).
pub(crate) fn for_box(lighting: &Lighting, lo: Vec3, hi: Vec3) -> Option<Lighting> {
    cull(lighting.lights(), lo, hi).map(|lights| lighting.with_lights(&lights))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lighting_math::Attenuation;

    #[test]
    fn culls_only_out_of_range_lights() {
        let near =
            Light::point(Vec3::new(0.0, 2.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 2.5 });
        let far =
            Light::point(Vec3::new(10.0, 0.0, 0.0), Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 3.0 });
        let unbounded = Light::point(Vec3::new(100.0, 0.0, 0.0), Vec3::ONE, 1.0);
        let sun = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0);
        let kept = cull(&[near, far, unbounded, sun], Vec3::splat(-1.0), Vec3::splat(1.0)).unwrap();
        assert_eq!(kept, vec![near, unbounded, sun]);
        assert!(cull(&[near, sun], Vec3::splat(-1.0), Vec3::splat(1.0)).is_none());
    }
}
