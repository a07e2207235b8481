//! Property tests over random lights, options, surfaces and points: every term ≥ 0 and finite,
//! each term within its colour-product bound, the batch equal to the scalar f32 path, and the
//! smooth cone continuous across its edges.

mod common;

use common::{Point, levels};
use glam::{DVec3, Vec3};
use lighting_math::{
    Attenuation, Cone, Eye, Light, LightKind, Lighting, LightingOptions, Specular, Surface, TermSet, Viewer,
};
use proptest::prelude::*;

fn v3(lo: f32, hi: f32) -> impl Strategy<Value = Vec3> {
    (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Exact axes and diagonals: with them N·L is exactly 0 (grazing) or ±1 far more often than at
/// random.
fn axis() -> impl Strategy<Value = Vec3> {
    prop::sample::select(vec![
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
        Vec3::new(1.0, 1.0, 0.0).normalize(),
        Vec3::new(0.0, -1.0, 1.0).normalize(),
    ])
}

/// Light directions: unit, exact axes, unnormalised (10⁻³ to 10³ long), denormal and zero
/// (which lights nothing).
fn direction() -> impl Strategy<Value = Vec3> {
    let unit = || v3(-1.0, 1.0).prop_filter("not too short", |v| v.length() > 0.05).prop_map(|v| v.normalize());
    prop_oneof![
        6 => unit(),
        2 => axis(),
        1 => (unit(), -3.0f32..3.0).prop_map(|(v, e)| v * 10f32.powf(e)),
        1 => unit().prop_map(|v| v * 1e-40),
        1 => Just(Vec3::ZERO),
    ]
}

fn attenuation() -> impl Strategy<Value = Attenuation> {
    prop_oneof![
        Just(Attenuation::None),
        (0.0f32..2.0, 0.0f32..1.0, 0.0f32..1.0).prop_map(|(c, l, q)| Attenuation::Classic {
            constant: c,
            linear: l,
            quadratic: q
        }),
        (0.1f32..20.0).prop_map(|range| Attenuation::Range { range }),
    ]
}

/// Cone angles, with the edges of their domain (0° and exactly 90°) mixed in.
fn angle() -> impl Strategy<Value = f32> {
    prop_oneof![6 => 0.0f32..=90.0, 1 => Just(90.0f32), 1 => Just(0.0f32)]
}

fn cone() -> impl Strategy<Value = Cone> {
    prop_oneof![
        (angle(), prop_oneof![3 => 0.0f32..64.0, 1 => Just(0.0f32), 1 => Just(1e4f32)])
            .prop_map(|(cutoff_deg, exponent)| Cone::Classic { cutoff_deg, exponent }),
        (angle(), angle()).prop_map(|(a, b)| Cone::Smooth { inner_deg: a.min(b), outer_deg: a.max(b) }),
    ]
}

/// Light positions: random, and the origin (where some points are too: d = 0).
fn position() -> impl Strategy<Value = Vec3> {
    prop_oneof![8 => v3(-5.0, 5.0), 1 => Just(Vec3::ZERO)]
}

fn light() -> impl Strategy<Value = Light> {
    let kind = prop_oneof![
        (position(), attenuation()).prop_map(|(position, attenuation)| LightKind::Point { position, attenuation }),
        (position(), direction(), attenuation(), cone()).prop_map(|(position, direction, attenuation, cone)| {
            LightKind::Spot { position, direction, attenuation, cone }
        }),
        direction().prop_map(|direction| LightKind::Directional { direction }),
        Just(LightKind::Ambient),
    ];
    (kind, v3(0.0, 2.0), v3(0.0, 2.0), v3(0.0, 2.0))
        .prop_map(|(kind, ambient, diffuse, specular)| Light { kind, ambient, diffuse, specular })
        // The special directions above stay inside what `Light::validate` accepts.
        .prop_filter("a valid light", |l| l.validate().is_ok())
}

/// σ from 0 and 10⁻³ up to 10⁶, with 10⁶ itself and its neighbourhood mixed in.
fn shininess() -> impl Strategy<Value = f32> {
    prop_oneof![
        1 => Just(0.0f32),
        6 => (-3.0f32..6.0).prop_map(|e| 10f32.powf(e)),
        1 => Just(1e6f32),
        1 => (5.9f32..6.0).prop_map(|e| 10f32.powf(e)),
    ]
}

fn surface() -> impl Strategy<Value = Surface> {
    (v3(0.0, 1.0), v3(0.0, 1.0), v3(0.0, 1.0), v3(0.0, 0.5), shininess()).prop_map(
        |(ambient, diffuse, specular, emissive, shininess)| Surface { ambient, diffuse, specular, emissive, shininess },
    )
}

fn options() -> impl Strategy<Value = LightingOptions> {
    (any::<bool>(), any::<bool>(), any::<bool>(), v3(0.0, 0.3)).prop_map(|(phong, infinite, two_sided, g)| {
        LightingOptions {
            specular: if phong { Specular::Phong } else { Specular::Blinn },
            viewer: if infinite { Viewer::Infinite } else { Viewer::Local },
            two_sided,
            global_ambient: g,
            terms: TermSet::ALL,
        }
    })
}

/// Normals as meshes deliver them: unnormalised, exact axes, huge (10³⁰), tiny and denormal,
/// zero, infinite and NaN.
fn normal() -> impl Strategy<Value = Vec3> {
    prop_oneof![
        12 => v3(-1.0, 1.0),
        3 => axis(),
        1 => v3(-1.0, 1.0).prop_map(|v| v * 1e30),
        1 => v3(-1.0, 1.0).prop_map(|v| v * 1e-30),
        1 => v3(-1.0, 1.0).prop_map(|v| v * 1e-40),
        1 => Just(Vec3::ZERO),
        1 => Just(Vec3::new(f32::INFINITY, 0.0, 1.0)),
        1 => Just(Vec3::new(f32::NAN, 1.0, 0.0)),
    ]
}

fn point() -> impl Strategy<Value = Point> {
    (position(), normal(), any::<bool>()).prop_map(|(position, normal, back)| Point { position, normal, back })
}

/// The attenuation of `light` at `p` per its documented formula (1 where none applies).
fn att(light: &Light, p: DVec3) -> f64 {
    let (pos, a) = match light.kind {
        LightKind::Point { position, attenuation } | LightKind::Spot { position, attenuation, .. } => {
            (position.as_dvec3(), attenuation)
        }
        _ => return 1.0,
    };
    let d = (pos - p).length();
    let floor = lighting_math::MIN_ATTENUATION_DENOMINATOR;
    match a {
        Attenuation::None => 1.0,
        Attenuation::Classic { constant, linear, quadratic } => {
            1.0 / (constant as f64 + linear as f64 * d + quadratic as f64 * d * d).max(floor)
        }
        Attenuation::Range { range } => (1.0 - (d / range as f64).powi(4)).clamp(0.0, 1.0) / (d * d).max(floor),
    }
}

/// The colour-product bounds of each term: spot ≤ 1, N·L ≤ 1 and s^σ ≤ 1, so
/// ambient ≤ g⊗m_a + Σ att·l_a⊗m_a, diffuse ≤ Σ att·l_d⊗m_d, specular ≤ Σ att·l_s⊗m_s
/// (att at the point's distance; ambient and directional lights have att = 1).
fn bounds(lights: &[Light], options: &LightingOptions, s: &Surface, p: DVec3) -> [DVec3; 3] {
    bounds_with(lights, options, s, p, att)
}

/// The same bounds with 1/d² for the range window (its f32 rounding is absolute, not relative:
/// near the range, `1 − (d/r)⁴` cancels), for the f32 slack.
fn window_scale(lights: &[Light], options: &LightingOptions, s: &Surface, p: DVec3) -> [DVec3; 3] {
    bounds_with(lights, options, s, p, |l, p| match l.kind {
        LightKind::Point { position, attenuation: Attenuation::Range { .. } }
        | LightKind::Spot { position, attenuation: Attenuation::Range { .. }, .. } => {
            1.0 / (position.as_dvec3() - p).length_squared().max(lighting_math::MIN_ATTENUATION_DENOMINATOR)
        }
        _ => 0.0,
    })
}

fn bounds_with(
    lights: &[Light],
    options: &LightingOptions,
    s: &Surface,
    p: DVec3,
    att: impl Fn(&Light, DVec3) -> f64,
) -> [DVec3; 3] {
    let m = |v: Vec3| v.as_dvec3();
    let mut b = [m(options.global_ambient) * m(s.ambient), DVec3::ZERO, DVec3::ZERO];
    for l in lights {
        let a = att(l, p);
        b[0] += a * m(l.ambient) * m(s.ambient);
        if l.kind != LightKind::Ambient {
            b[1] += a * m(l.diffuse) * m(s.diffuse);
            b[2] += a * m(l.specular) * m(s.specular);
        }
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn terms_are_finite_non_negative_and_bounded(
        lights in prop::collection::vec(light(), 1..6),
        options in options(),
        surface in surface(),
        eye in v3(-6.0, 6.0),
        points in prop::collection::vec(point(), 1..8),
    ) {
        let lighting = Lighting::new(&lights, options, Eye::looking_at(eye, Vec3::ZERO));
        for p in &points {
            let r = lighting.shade_f64(p.position.as_dvec3(), p.normal.as_dvec3(), p.back, &surface);
            let t = lighting.shade(p.position, p.normal, p.back, &surface);
            let b = bounds(&lights, &options, &surface, p.position.as_dvec3());
            let w = window_scale(&lights, &options, &surface, p.position.as_dvec3());
            let rs = [r.ambient, r.diffuse, r.specular];
            let ts = [t.ambient, t.diffuse, t.specular];
            for k in 0..3 {
                prop_assert!(rs[k].is_finite() && ts[k].is_finite(), "term {k}: {r:?} {t:?}");
                prop_assert!(rs[k].min_element() >= 0.0 && ts[k].min_element() >= 0.0, "term {k}: {r:?} {t:?}");
                let slack = b[k] * 1e-9 + DVec3::splat(1e-300);
                prop_assert!(rs[k].cmple(b[k] + slack).all(), "f64 term {k}: {} > bound {}", rs[k], b[k]);
                // f32: a relative 1e-5, plus 16 EPS (1e-6) of each range window's 1/d² scale.
                let slack32 = b[k] * 1e-5 + w[k] * 1e-6 + DVec3::splat(1e-30);
                prop_assert!(ts[k].as_dvec3().cmple(b[k] + slack32).all(), "f32 term {k}: {} > bound {}", ts[k], b[k]);
            }
            prop_assert_eq!(t.emissive, surface.emissive);
        }
    }

    #[test]
    fn batch_equals_scalar_f32(
        lights in prop::collection::vec(light(), 1..6),
        options in options(),
        surface in surface(),
        eye in v3(-6.0, 6.0),
        points in prop::collection::vec(point(), 1..40),
    ) {
        let lighting = Lighting::new(&lights, options, Eye::looking_at(eye, Vec3::ZERO));
        for level in levels() {
            let colours = common::batch(&lighting, level, &points, &surface);
            for (p, c) in points.iter().zip(&colours) {
                let t = lighting.shade(p.position, p.normal, p.back, &surface).sum();
                let b = bounds(&lights, &options, &surface, p.position.as_dvec3());
                let scale = (b[0] + b[1] + b[2]).max_element() + surface.emissive.max_element() as f64;
                // The lanes' exp and ln are polynomials (relative error < 2e-7); s^σ = e^(σ·ln(1−u))
                // then differs by at most x·e^(−x)·4e-7 ≤ 1.5e-7 of its colour product.
                let err = (c.as_dvec3() - t.as_dvec3()).abs().max_element();
                prop_assert!(c.is_finite(), "{}: {c}", level.name());
                prop_assert!(err <= 2e-6 * scale + 1e-30, "{}: batch {c} vs scalar {t} (scale {scale})", level.name());
            }
        }
    }

    #[test]
    fn a_batch_of_a_subset_is_the_batch_of_a_lighting_of_that_subset(
        lights in prop::collection::vec(light(), 1..10),
        picks in prop::collection::vec(any::<bool>(), 10),
        options in options(),
        surface in surface(),
        eye in v3(-6.0, 6.0),
        points in prop::collection::vec(point(), 1..40),
    ) {
        let look = Eye::looking_at(eye, Vec3::ZERO);
        let lighting = Lighting::new(&lights, options, look);
        let mut keep: Vec<u32> = (0..lights.len() as u32).filter(|&i| picks[i as usize]).collect();
        let subset = Lighting::new(&keep.iter().map(|&i| lights[i as usize]).collect::<Vec<_>>(), options, look);
        // Indices past the end are ignored.
        keep.push(lights.len() as u32);
        keep.push(u32::MAX);
        for level in levels() {
            let got = common::batch_of(&lighting, Some(&keep), level, &points, &surface);
            let want = common::batch(&subset, level, &points, &surface);
            for (g, w) in got.iter().zip(&want) {
                prop_assert_eq!(g.to_array().map(f32::to_bits), w.to_array().map(f32::to_bits), "{}", level.name());
            }
        }
    }

    #[test]
    fn smooth_cone_is_continuous_across_its_edges(
        a in 0.0f32..=89.0,
        b in 0.0f32..=89.0,
        dist in 0.5f32..50.0,
        h in 1e-5f64..1e-2,
    ) {
        let (inner, outer) = (a.min(b), a.max(b));
        let light = Light::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, 1.0)
            .with_cone(Cone::Smooth { inner_deg: inner, outer_deg: outer });
        let lighting = Lighting::new(&[light], LightingOptions::default(), Eye::looking_at(Vec3::Z, Vec3::ZERO));
        let s = Surface { ambient: Vec3::ZERO, diffuse: Vec3::ONE, specular: Vec3::ZERO, ..Surface::default() };
        // spot at angle θ, with the point facing the light (N·L = 1, no attenuation): diffuse = spot.
        let spot = |deg: f64| {
            let t = deg.to_radians();
            let p = DVec3::new(t.sin(), -t.cos(), 0.0) * dist as f64;
            lighting.shade_f64(p, -p, false, &s).diffuse.x
        };
        let (ci, co) = ((inner as f64).to_radians().cos(), (outer as f64).to_radians().cos());
        let inv_span = 1.0 / (ci - co).max(0.001);
        for edge in [inner as f64, outer as f64] {
            // |d spot/dθ| = 2t·sin θ·inv_span ≤ 2·inv_span: a jump of at most that times 2h.
            let (lo, hi) = (spot(edge - h), spot(edge + h));
            prop_assert!((lo - hi).abs() <= 2.0 * inv_span * (2.0 * h).to_radians() * 1.0001 + 1e-12,
                "edge {edge}: {lo} vs {hi} (inner {inner}, outer {outer}, h {h})");
        }
        prop_assert!(spot(outer as f64 + 0.01).abs() == 0.0);
        // Full strength inside the inner angle, unless the span was clamped to 0.001.
        prop_assert!((spot(inner as f64 * 0.5) - 1.0).abs() < 1e-9 || ci - co < 0.001);
    }
}
