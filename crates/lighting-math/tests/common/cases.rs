//! The hard cases of the lighting equation, each with the tolerance its `f32` and batch paths
//! must keep against the `f64` reference.
//!
//! Tolerances read `|x − ref| ≤ rel·|ref| + abs·scale` (scale: the case's largest reference term
//! component). `EPS` is f32's unit roundoff, 2⁻²⁴ ≈ 6·10⁻⁸; each constant says where its
//! factor comes from. The measured errors are printed by `tests/precision.rs`.

use super::{Case, Lcg, Point, Tol};
use glam::Vec3;
use lighting_math::{Attenuation, Cone, Eye, Light, Lighting, LightingOptions, Specular, Surface, Viewer};

/// f32's unit roundoff.
pub const EPS: f64 = 5.960_464_5e-8;

/// Well-conditioned cases: a few dozen roundings, each ≤ EPS, along the longest chain
/// (normalise, dot, products, sum over a handful of lights).
pub const TOL_PLAIN: Tol = Tol { rel: 32.0 * EPS, abs: 32.0 * EPS };

/// Grazing light: N·L ≈ 0 is computed with an absolute error of a few EPS (the rounded unit
/// vectors), so its error is absolute, not relative to the tiny N·L.
pub const TOL_GRAZING: Tol = Tol { rel: 32.0 * EPS, abs: 16.0 * EPS };

/// Thousands of lights: n = 4096 rounded contributions are summed; their errors, of random
/// sign, grow like √n·EPS (the worst case, n·EPS, would be 64× larger); twice that is allowed.
pub const TOL_MANY_LIGHTS: Tol = Tol { rel: 2.0 * 64.0 * EPS, abs: 2.0 * 64.0 * EPS };

/// Smooth cone edge: spot = t², t = (cos θ − cos outer)·inv_span with inv_span up to 1000
/// (inner == outer), so an error of a few EPS in cos θ becomes 2·1000·(few EPS) in spot.
pub const TOL_SMOOTH_EDGE: Tol = Tol { rel: 32.0 * EPS, abs: 2.0 * 1000.0 * 8.0 * EPS };

/// Denormal inputs: a denormal carries fewer significant bits (down to ~2⁻¹⁴⁹ absolute), so
/// relative to a denormal colour scale the rounding error is larger than EPS.
pub const TOL_DENORMAL: Tol = Tol { rel: 1e-4, abs: 1e-4 };

/// The highlight at shininess σ: the f32 directions of N, L, E and H are off by δ ≈ a few EPS
/// (radians), so u = 1 − s ≈ θ²/2 is off by θ·δ and σ·u by σ·θ·δ. Over the highlight
/// (θ ≈ c/√σ) the error of s^σ = e^(−σu) relative to its peak is c·e^(−c²/2)·√σ·δ ≤ 0.61·√σ·δ.
/// A naive `powf(N·H, σ)` instead loses σ·EPS (the rounding of N·H near 1). For σ < 1 the
/// lobe is sampled down to s ≥ 0.15 only: below that, s^σ's slope σ·s^(σ−1) grows without bound
/// (an ill-conditioning of the equation itself, bounded in `tests/hard_cases.rs` by a backward
/// error instead).
pub fn tol_sigma(sigma: f64) -> Tol {
    Tol { rel: 64.0 * EPS, abs: 8.0 * EPS * sigma.sqrt().max(4.0) }
}

fn lighting(lights: &[Light], options: LightingOptions, eye: Eye) -> Lighting {
    Lighting::new(lights, options, eye)
}

fn specular_surface(sigma: f32) -> Surface {
    Surface {
        ambient: Vec3::new(0.2, 0.3, 0.4),
        diffuse: Vec3::new(0.8, 0.6, 0.4),
        specular: Vec3::new(0.9, 0.7, 0.5),
        emissive: Vec3::new(0.01, 0.02, 0.03),
        shininess: sigma,
    }
}

fn coloured(light: Light) -> Light {
    light.with_colors(Vec3::new(0.1, 0.2, 0.3), Vec3::new(1.0, 0.9, 0.8), Vec3::new(0.7, 0.8, 0.9))
}

/// Unit normals spread over the hemisphere around `axis` (deterministic).
fn hemisphere(axis: Vec3, n: usize, seed: u64) -> Vec<Vec3> {
    let mut g = Lcg(seed);
    (0..n)
        .map(|_| {
            let v = g.unit();
            if v.dot(axis) < 0.0 { -v } else { v }
        })
        .collect()
}

/// The light exactly at the shaded point (d = 0), for each attenuation and a spot: L is taken
/// as N, attenuation denominators are clamped at 10⁻³⁰.
pub fn light_at_point() -> Vec<Case> {
    let p = Vec3::new(0.5, -1.25, 2.0);
    let eye = Eye::looking_at(Vec3::new(3.0, 2.0, 5.0), p);
    let normals = hemisphere(Vec3::Y, 48, 1);
    let atts = [
        ("none", Attenuation::None),
        ("classic 1,0.5,0.25", Attenuation::Classic { constant: 1.0, linear: 0.5, quadratic: 0.25 }),
        ("classic 0,0,1", Attenuation::Classic { constant: 0.0, linear: 0.0, quadratic: 1.0 }),
        ("range 10", Attenuation::Range { range: 10.0 }),
    ];
    let mut cases: Vec<Case> = atts
        .iter()
        .map(|(name, a)| Case {
            name: format!("d = 0, point, {name}"),
            lighting: lighting(
                &[coloured(Light::point(p, Vec3::ONE, 1.0)).with_attenuation(*a)],
                LightingOptions::default(),
                eye,
            ),
            surface: specular_surface(32.0),
            points: normals.iter().map(|n| Point::new(p, *n)).collect(),
            tol: TOL_PLAIN,
        })
        .collect();
    let spot = coloured(Light::spot(p, Vec3::new(0.0, -1.0, 0.2), Vec3::ONE, 1.0))
        .with_cone(Cone::Smooth { inner_deg: 20.0, outer_deg: 60.0 });
    cases.push(Case {
        name: "d = 0, smooth spot".into(),
        lighting: lighting(&[spot], LightingOptions::default(), eye),
        surface: specular_surface(32.0),
        points: normals.iter().map(|n| Point::new(p, *n)).collect(),
        tol: TOL_PLAIN,
    });
    cases
}

/// L = −E exactly: the light at +w from the point, the eye at −w (Blinn: H undefined, s = 0).
pub fn l_equals_minus_e(specular: Specular, sigma: f32) -> Case {
    let w = Vec3::new(0.3, 2.0, -0.7);
    let light = coloured(Light::point(w, Vec3::ONE, 1.0));
    let options = LightingOptions { specular, ..LightingOptions::default() };
    let eye = Eye { position: -w, backward: (-w).normalize() };
    // Normals facing the light (N·L > 0), so the specular term is not gated off by [N·L > 0].
    let points = hemisphere(w.normalize(), 48, 2).into_iter().map(|n| Point::new(Vec3::ZERO, n)).collect();
    Case {
        name: format!("L = -E, {specular:?}, sigma {sigma}"),
        lighting: lighting(&[light], options, eye),
        surface: specular_surface(sigma),
        points,
        tol: TOL_PLAIN,
    }
}

/// N·L exactly 0: points on the plane y = 0 with N = +Y, lights in that plane.
pub fn n_dot_l_zero(sigma: f32) -> Case {
    let lights = [
        coloured(Light::directional(Vec3::NEG_X, Vec3::ONE, 1.0)),
        coloured(Light::point(Vec3::new(4.0, 0.0, -3.0), Vec3::ONE, 1.0)),
    ];
    let mut g = Lcg(3);
    let points = (0..48).map(|_| Point::new(Vec3::new(g.range(-2.0, 2.0), 0.0, g.range(-2.0, 2.0)), Vec3::Y)).collect();
    Case {
        name: format!("N.L = 0 exactly, sigma {sigma}"),
        lighting: lighting(&lights, LightingOptions::default(), Eye::looking_at(Vec3::new(0.0, 3.0, 4.0), Vec3::ZERO)),
        surface: specular_surface(sigma),
        points,
        tol: TOL_PLAIN,
    }
}

/// Grazing light: a point light 10⁻³ above the plane y = 0, points out to 10⁴ along it
/// (N·L from 10⁻³ down to 10⁻⁷), and normals tilted towards a light along +X by 10⁻¹..10⁻⁷ rad.
pub fn grazing() -> Vec<Case> {
    let eye = Eye::looking_at(Vec3::new(-5.0, 2.0, 1.0), Vec3::ZERO);
    let low = coloured(Light::point(Vec3::new(0.0, 1e-3, 0.0), Vec3::ONE, 1.0));
    let plane = (0..48).map(|i| Point::new(Vec3::new(10f32.powf(i as f32 / 12.0), 0.0, 0.1), Vec3::Y)).collect();
    let along_x = coloured(Light::directional(Vec3::NEG_X, Vec3::ONE, 1.0));
    let tilted = (0..48)
        .map(|i| {
            let e = 10f64.powf(-1.0 - 6.0 * i as f64 / 47.0);
            Point::new(Vec3::ZERO, Vec3::new(e.sin() as f32, e.cos() as f32, 0.3 * e.cos() as f32))
        })
        .collect();
    vec![
        Case {
            name: "grazing, light 1e-3 above the plane".into(),
            lighting: lighting(&[low], LightingOptions::default(), eye),
            surface: specular_surface(16.0),
            points: plane,
            tol: TOL_GRAZING,
        },
        Case {
            name: "grazing, normals tilted 1e-1..1e-7".into(),
            lighting: lighting(&[along_x], LightingOptions::default(), eye),
            surface: specular_surface(16.0),
            points: tilted,
            tol: TOL_GRAZING,
        },
    ]
}

/// Normals at angle θ from `centre`, θ from 0 to `max_angle`, in several azimuths.
fn normals_around(centre: Vec3, max_angle: f64, n: usize) -> Vec<Vec3> {
    let c = centre.as_dvec3().normalize();
    let a = c.any_orthonormal_vector();
    let b = c.cross(a);
    (0..n)
        .map(|i| {
            let theta = max_angle * i as f64 / (n - 1) as f64;
            let phi = i as f64 * 2.399_963; // golden angle
            let dir = a * phi.cos() + b * phi.sin();
            (c * theta.cos() + dir * theta.sin()).as_vec3()
        })
        .collect()
}

/// The highlight at shininess `sigma`: normals sampled across the lobe, up to 4 widths out.
pub fn highlight(specular: Specular, sigma: f32) -> Case {
    let to_light = Vec3::new(-0.4, 1.0, 0.3).normalize();
    let to_eye = Vec3::new(0.5, 0.8, -0.2).normalize();
    let h = (to_light + to_eye).normalize();
    // Phong's lobe in the normal's angle is half as wide as Blinn's (R turns twice as fast); the
    // samples stop at s = cos 1.4 ≈ 0.17 (see `tol_sigma`).
    let half = if specular == Specular::Phong { 0.5 } else { 1.0 };
    let max_angle = (4.0 / (sigma as f64).sqrt()).min(1.4) * half;
    let options = LightingOptions { specular, viewer: Viewer::Infinite, ..LightingOptions::default() };
    let light = coloured(Light::directional(-to_light, Vec3::ONE, 1.0));
    Case {
        name: format!("highlight, {specular:?}, sigma {sigma:e}"),
        lighting: lighting(&[light], options, Eye { position: to_eye * 10.0, backward: to_eye }),
        surface: Surface { ambient: Vec3::ZERO, diffuse: Vec3::ZERO, ..specular_surface(sigma) },
        points: normals_around(h, max_angle, 64).into_iter().map(|n| Point::new(Vec3::ZERO, n)).collect(),
        tol: tol_sigma(sigma as f64),
    }
}

/// The shininess sweep of the issue: 0 and 10⁻³ .. 10⁶.
pub const SIGMAS: [f32; 11] = [0.0, 1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6];

/// A spot at (0, 5, 0) pointing down, points on the plane y = 0 across its edge.
pub fn spot_case(name: &str, cone: Cone, edge_deg: f64, tol: Tol) -> Case {
    let light = coloured(Light::spot(Vec3::new(0.0, 5.0, 0.0), Vec3::NEG_Y, Vec3::ONE, 1.0)).with_cone(cone);
    let mut points: Vec<Point> = (0..64)
        .map(|i| {
            // Angles from 0 to 1.5× the edge (at least up to 10°), in several azimuths.
            let theta = (edge_deg.max(10.0) * 1.5 * i as f64 / 63.0).min(89.0).to_radians();
            let r = 5.0 * theta.tan();
            let phi = i as f64 * 2.399_963;
            Point::new(Vec3::new((r * phi.cos()) as f32, 0.0, (r * phi.sin()) as f32), Vec3::Y)
        })
        .collect();
    points.push(Point::new(Vec3::ZERO, Vec3::Y)); // exactly on the axis
    // Densely across the edge itself (±0.2°), where a smooth cone with inner == outer is steepest.
    points.extend((0..33).filter(|_| edge_deg > 0.0 && edge_deg < 90.0).map(|i| {
        let theta = (edge_deg + 0.2 * (i as f64 - 16.0) / 16.0).to_radians();
        Point::new(Vec3::new((5.0 * theta.tan()) as f32, 0.0, 0.0), Vec3::Y)
    }));
    Case {
        name: name.into(),
        lighting: lighting(&[light], LightingOptions::default(), Eye::looking_at(Vec3::new(1.0, 6.0, 2.0), Vec3::ZERO)),
        surface: specular_surface(8.0),
        points,
        tol,
    }
}

/// Cones: inner == outer (0°, 30°, 90°); classic cutoff 0 and 90.
pub fn cones() -> Vec<Case> {
    let mut v: Vec<Case> = [0.0f32, 30.0, 90.0]
        .iter()
        .map(|&a| {
            let cone = Cone::Smooth { inner_deg: a, outer_deg: a };
            spot_case(&format!("smooth cone, inner = outer = {a}"), cone, a as f64, TOL_SMOOTH_EDGE)
        })
        .collect();
    v.push(spot_case("classic cone, cutoff 0", Cone::Classic { cutoff_deg: 0.0, exponent: 2.0 }, 0.0, TOL_PLAIN));
    // Cutoff 90 lights the whole half space; the plane y = 5 through the light is its edge.
    let mut c90 =
        spot_case("classic cone, cutoff 90", Cone::Classic { cutoff_deg: 90.0, exponent: 3.0 }, 80.0, TOL_PLAIN);
    c90.points.extend((0..8).map(|i| Point::new(Vec3::new(1.0 + i as f32, 5.0, 0.5), Vec3::NEG_Z)));
    v.push(c90);
    v
}

/// Degenerate normals: zero, NaN, ±∞, tiny (10⁻³⁰, denormal), huge (10³⁰), unnormalised.
pub fn normals() -> Case {
    let base = Vec3::new(0.3, 0.9, -0.2);
    let ns = [
        Vec3::ZERO,
        Vec3::new(f32::NAN, 1.0, 0.0),
        Vec3::new(0.0, f32::INFINITY, 0.0),
        Vec3::new(f32::NEG_INFINITY, 1.0, 1.0),
        base,
        base * 1e-30,
        base * 1e-40,
        base * 1e30,
        base * 3.0,
        Vec3::new(1e-45, 0.0, 0.0),
        Vec3::new(f32::MAX, f32::MAX, 0.0),
    ];
    let lights = [
        coloured(Light::point(Vec3::new(1.0, 3.0, 1.0), Vec3::ONE, 1.0)),
        coloured(Light::directional(Vec3::new(0.2, -1.0, 0.1), Vec3::ONE, 0.5)),
    ];
    Case {
        name: "degenerate normals".into(),
        lighting: lighting(&lights, LightingOptions::default(), Eye::looking_at(Vec3::new(2.0, 2.0, 2.0), Vec3::ZERO)),
        surface: specular_surface(32.0),
        points: ns.iter().map(|n| Point::new(Vec3::new(0.1, 0.0, 0.2), *n)).collect(),
        tol: TOL_PLAIN,
    }
}

/// The same scene at scale `k`: positions ×k, point light ranges ×k and intensities ×k².
pub fn scaled(k: f32) -> Case {
    let lights = [
        coloured(Light::point(Vec3::new(1.0, 3.0, 1.0) * k, Vec3::ONE, 1.0)),
        Light::point(Vec3::new(-2.0, 1.0, 2.0) * k, Vec3::new(1.0, 0.8, 0.6), 4.0 * k * k)
            .with_attenuation(Attenuation::Range { range: 8.0 * k }),
        Light::spot(Vec3::new(0.0, 4.0, 0.0) * k, Vec3::new(0.1, -1.0, 0.0), Vec3::ONE, 9.0 * k * k)
            .with_attenuation(Attenuation::Range { range: 20.0 * k })
            .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 40.0 }),
    ];
    let mut g = Lcg(4);
    let points = (0..64)
        .map(|_| {
            let p = g.vec(-1.5, 1.5) * Vec3::new(1.0, 0.2, 1.0);
            Point::new(p * k, (Vec3::Y + g.vec(-0.5, 0.5)).normalize())
        })
        .collect();
    Case {
        name: format!("scene scale {k:e}"),
        lighting: lighting(
            &lights,
            LightingOptions::default(),
            Eye::looking_at(Vec3::new(0.5, 2.0, 4.0) * k, Vec3::ZERO),
        ),
        surface: specular_surface(24.0),
        points,
        tol: TOL_PLAIN,
    }
}

/// The scene scales of the issue.
pub const SCALES: [f32; 5] = [1e-6, 1e-3, 1.0, 1e3, 1e6];

/// 4096 point lights with classic attenuation, random positions and colours.
pub fn many_lights(n: usize) -> Case {
    let mut g = Lcg(5);
    let lights: Vec<Light> = (0..n)
        .map(|_| {
            let p = g.vec(-10.0, 10.0) + Vec3::new(0.0, 11.0, 0.0);
            Light::point(p, g.vec(0.0, 1.0), 0.5).with_attenuation(Attenuation::Classic {
                constant: 1.0,
                linear: 0.1,
                quadratic: 0.01,
            })
        })
        .collect();
    let points = (0..32).map(|_| Point::new(g.vec(-3.0, 3.0) * Vec3::new(1.0, 0.0, 1.0), Vec3::Y)).collect();
    Case {
        name: format!("{n} lights"),
        lighting: lighting(&lights, LightingOptions::default(), Eye::looking_at(Vec3::new(0.0, 5.0, 8.0), Vec3::ZERO)),
        surface: specular_surface(16.0),
        points,
        tol: TOL_MANY_LIGHTS,
    }
}

/// Denormal inputs: denormal light offsets and positions, normals and colours.
pub fn denormals() -> Vec<Case> {
    let tiny = 1e-40f32;
    assert!(tiny.is_subnormal());
    let lights = [
        coloured(Light::point(Vec3::new(1.0, 3.0, 2.0) * tiny, Vec3::ONE, 1.0)),
        coloured(Light::point(Vec3::new(-2.0, 1.0, 0.5) * tiny, Vec3::ONE, 1.0))
            .with_attenuation(Attenuation::Classic { constant: 1.0, linear: 1.0, quadratic: 1.0 }),
    ];
    let mut g = Lcg(6);
    let points: Vec<Point> = (0..32)
        .map(|i| {
            let n = (Vec3::Y + g.vec(-0.5, 0.5)) * if i % 2 == 0 { tiny } else { 1.0 };
            Point::new(g.vec(-1.0, 1.0) * tiny * Vec3::new(1.0, 0.0, 1.0), n)
        })
        .collect();
    let geometry = Case {
        name: "denormal offsets and normals".into(),
        lighting: lighting(
            &lights,
            LightingOptions::default(),
            Eye::looking_at(Vec3::new(0.5, 2.0, 4.0) * tiny, Vec3::ZERO),
        ),
        surface: specular_surface(24.0),
        points: points.clone(),
        tol: TOL_PLAIN,
    };
    let dim = [Light::point(Vec3::new(1.0, 3.0, 2.0), Vec3::new(1.0, 0.5, 0.25), 1e-39).with_colors(
        Vec3::splat(3e-39),
        Vec3::splat(2e-39),
        Vec3::splat(1e-39),
    )];
    let colours = Case {
        name: "denormal colours".into(),
        lighting: lighting(&dim, LightingOptions::default(), Eye::looking_at(Vec3::new(0.5, 2.0, 4.0), Vec3::ZERO)),
        surface: Surface { emissive: Vec3::ZERO, ..specular_surface(24.0) },
        points: points.iter().map(|p| Point::new(p.position * 1e20 * 1e20, Vec3::Y)).collect(),
        tol: TOL_DENORMAL,
    };
    vec![geometry, colours]
}

/// σ = 0 over random geometry (0⁰ = 1 wherever N·L > 0), Blinn and Phong.
pub fn sigma_zero(specular: Specular) -> Case {
    let mut g = Lcg(7);
    let lights = [
        coloured(Light::point(Vec3::new(1.0, 2.0, 1.0), Vec3::ONE, 1.0)),
        coloured(Light::directional(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE, 0.5)),
    ];
    let points = (0..64).map(|_| Point::new(g.vec(-1.0, 1.0), g.unit())).collect();
    let options = LightingOptions { specular, ..LightingOptions::default() };
    Case {
        name: format!("sigma = 0, {specular:?}"),
        lighting: lighting(&lights, options, Eye::looking_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO)),
        surface: specular_surface(0.0),
        points,
        tol: TOL_PLAIN,
    }
}

/// Every case, for the precision table.
pub fn all() -> Vec<Case> {
    let mut v = light_at_point();
    for s in [Specular::Blinn, Specular::Phong] {
        v.push(l_equals_minus_e(s, 32.0));
        v.push(l_equals_minus_e(s, 0.0));
    }
    v.push(n_dot_l_zero(32.0));
    v.push(n_dot_l_zero(0.0));
    v.extend(grazing());
    v.push(sigma_zero(Specular::Blinn));
    v.push(sigma_zero(Specular::Phong));
    for s in [Specular::Blinn, Specular::Phong] {
        v.extend(SIGMAS.iter().map(|&sigma| highlight(s, sigma)));
    }
    v.extend(cones());
    v.push(normals());
    v.extend(SCALES.iter().map(|&k| scaled(k)));
    v.push(many_lights(4096));
    v.extend(denormals());
    v
}
