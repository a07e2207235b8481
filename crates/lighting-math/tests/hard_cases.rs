//! The hard cases of the issue: each has a defined result (asserted here), is finite, and keeps
//! the `f32` and batch paths (every SIMD level this CPU has) within the tolerance stated in
//! `common/cases.rs` of the `f64` reference (`common::check`).

mod common;

use common::cases::{self, EPS};
use common::{Case, Point, check, d, reference};
use glam::{DVec3, Vec3};
use lighting_math::{Attenuation, Cone, Eye, Light, Lighting, LightingOptions, Specular, Surface, TermsF64, Viewer};

/// l_a, l_d, l_s of `cases::coloured` and the colours of `cases::specular_surface` (x channel).
const LA: f64 = 0.1f32 as f64;
const LD: f64 = 1.0f32 as f64;
const LS: f64 = 0.7f32 as f64;
const MA: f64 = 0.2f32 as f64;
const MD: f64 = 0.8f32 as f64;
const MS: f64 = 0.9f32 as f64;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs()) + 1e-300
}

fn single(case: &Case, i: usize) -> TermsF64 {
    let p = case.points[i];
    case.lighting.shade_f64(d(p.position), d(p.normal), p.back, &case.surface)
}

#[test]
fn light_at_the_point_faces_the_surface_head_on() {
    let expected_att = [1.0, 1.0, 1e30, 1e30]; // none, classic k_c = 1, k_c = 0 (clamped), range
    for (case, att) in cases::light_at_point().iter().zip(expected_att) {
        check(case);
        for (i, r) in reference(case).iter().enumerate() {
            // L = N, so N·L = 1: diffuse = att·l_d⊗m_d, ambient = att·l_a⊗m_a.
            assert!(close(r.diffuse.x, att * LD * MD, 1e-12), "{}: point {i}: {:?}", case.name, r);
            assert!(close(r.ambient.x, att * LA * MA, 1e-12), "{}: point {i}: {:?}", case.name, r);
            let t = case.lighting.shade(case.points[i].position, case.points[i].normal, false, &case.surface);
            assert!(close(t.diffuse.x as f64, att * LD * MD, 1e-6), "{}: f32 {:?}", case.name, t);
        }
    }
    // The spot at the point evaluates its cone with L = N: cos θ = −N·axis.
    let spot = cases::light_at_point().pop().expect("the spot case");
    let axis = Vec3::new(0.0, -1.0, 0.2).normalize().as_dvec3().normalize(); // as Light::spot stores it
    let (ci, co) = (20f64.to_radians().cos(), 60f64.to_radians().cos());
    for (i, r) in reference(&spot).iter().enumerate() {
        let n = d(spot.points[i].normal).normalize();
        let t = ((-n.dot(axis) - co) / (ci - co)).clamp(0.0, 1.0);
        assert!(close(r.diffuse.x, t * t * LD * MD, 1e-9), "point {i}: {} vs {}", r.diffuse.x, t * t * LD * MD);
    }
}

#[test]
fn l_equal_to_minus_e() {
    for sigma in [32.0, 0.0] {
        let blinn = cases::l_equals_minus_e(Specular::Blinn, sigma);
        check(&blinn);
        for (i, r) in reference(&blinn).iter().enumerate() {
            // H undefined: s = 0, so s^σ is 0, or 0⁰ = 1 for σ = 0 (N·L > 0 by construction).
            let want = if sigma == 0.0 { LS * MS } else { 0.0 };
            assert!(close(r.specular.x, want, 1e-12), "sigma {sigma}, point {i}: {:?}", r.specular);
            let p = blinn.points[i];
            let t = blinn.lighting.shade(p.position, p.normal, false, &blinn.surface);
            assert!(close(t.specular.x as f64, want, 1e-6) && t.is_finite(), "f32 {:?}", t);
        }
        // Phong has no singularity there: R·E = −R·L = 1 − 2(N·L)², clamped at 0.
        let phong = cases::l_equals_minus_e(Specular::Phong, sigma);
        check(&phong);
        let l = Vec3::new(0.3, 2.0, -0.7).as_dvec3().normalize();
        for (i, r) in reference(&phong).iter().enumerate() {
            let n = d(phong.points[i].normal).normalize();
            let s = (1.0 - 2.0 * n.dot(l).powi(2)).max(0.0);
            let want = if sigma == 0.0 { 1.0 } else { s.powf(sigma as f64) } * LS * MS;
            assert!(close(r.specular.x, want, 1e-9), "phong sigma {sigma}, point {i}: {} vs {want}", r.specular.x);
        }
    }
}

trait Finite {
    fn is_finite(&self) -> bool;
}
impl Finite for lighting_math::Terms {
    fn is_finite(&self) -> bool {
        self.ambient.is_finite() && self.diffuse.is_finite() && self.specular.is_finite() && self.emissive.is_finite()
    }
}

#[test]
fn n_dot_l_exactly_zero_lights_neither_diffuse_nor_specular() {
    for sigma in [32.0, 0.0] {
        let case = cases::n_dot_l_zero(sigma);
        check(&case);
        for p in &case.points {
            let r = case.lighting.shade_f64(d(p.position), d(p.normal), false, &case.surface);
            let t = case.lighting.shade(p.position, p.normal, false, &case.surface);
            assert_eq!((r.diffuse, r.specular), (DVec3::ZERO, DVec3::ZERO), "sigma {sigma}");
            assert_eq!((t.diffuse, t.specular), (Vec3::ZERO, Vec3::ZERO), "sigma {sigma}");
            // Both lights still give their (unattenuated) ambient term.
            assert!(close(r.ambient.x, 2.0 * LA * MA, 1e-12));
        }
    }
}

#[test]
fn grazing_light_fades_to_zero_smoothly() {
    for case in cases::grazing() {
        check(&case);
        let refs = reference(&case);
        for (i, r) in refs.iter().enumerate() {
            assert!(r.diffuse.x > 0.0, "{}: point {i} is lit, if barely", case.name);
            let t = case.lighting.shade(case.points[i].position, case.points[i].normal, false, &case.surface);
            assert!(t.diffuse.x > 0.0, "{}: f32 point {i} is lit, if barely", case.name);
        }
        // Monotone towards the terminator (the points are ordered that way).
        assert!(refs.windows(2).all(|w| w[1].diffuse.x < w[0].diffuse.x), "{}", case.name);
    }
    // The tilted normals: N·L = sin ε exactly as computed from the f32 normal.
    let tilted = cases::grazing().pop().expect("tilted case");
    for (i, r) in reference(&tilted).iter().enumerate() {
        let n = d(tilted.points[i].normal).normalize();
        assert!(close(r.diffuse.x, n.x * LD * MD, 1e-12), "point {i}");
    }
}

#[test]
fn sigma_zero_is_one_wherever_lit() {
    // A single directional light: specular = [N·L > 0]·l_s⊗m_s exactly.
    let light = cases_coloured(Light::directional(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE, 1.0));
    let lighting =
        Lighting::new(&[light], LightingOptions::default(), Eye::looking_at(Vec3::new(0.0, 1.0, 3.0), Vec3::ZERO));
    let surface = Surface { specular: Vec3::splat(0.9), shininess: 0.0, ..Surface::default() };
    let l = DVec3::new(0.3, -1.0, 0.2).normalize() * -1.0;
    let mut g = common::Lcg(11);
    for _ in 0..256 {
        let n = g.unit();
        let r = lighting.shade_f64(DVec3::ZERO, d(n), false, &surface);
        let lit = d(n).normalize().dot(l) > 0.0;
        assert_eq!(r.specular.x, if lit { LS * 0.9f32 as f64 } else { 0.0 }, "n = {n}");
    }
    for s in [Specular::Blinn, Specular::Phong] {
        check(&cases::sigma_zero(s));
    }
}

fn cases_coloured(light: Light) -> Light {
    light.with_colors(Vec3::new(0.1, 0.2, 0.3), Vec3::new(1.0, 0.9, 0.8), Vec3::new(0.7, 0.8, 0.9))
}

#[test]
fn highlight_centre_and_width_for_every_sigma() {
    for s in [Specular::Blinn, Specular::Phong] {
        for sigma in cases::SIGMAS {
            let case = cases::highlight(s, sigma);
            check(&case);
            // The first sample is the lobe's centre: s = 1, so s^σ = 1 for every σ, 10⁶ included.
            let centre = single(&case, 0);
            assert!(close(centre.specular.x, LS * MS, 1e-9), "{}: centre {}", case.name, centre.specular.x);
            let p = case.points[0];
            let t = case.lighting.shade(p.position, p.normal, false, &case.surface);
            assert!(close(t.specular.x as f64, LS * MS, 1e-5), "{}: f32 centre {}", case.name, t.specular.x);
        }
    }
}

/// The half maximum of the highlight where the closed form puts it: s^σ = 1/2 at
/// s = 2^(−1/σ). For Blinn (s = N·H) that is the normal at θ = acos(2^(−1/σ)) from H, in any
/// direction (here across the plane of L and E, so that N·L stays positive); for Phong
/// (s = R·E), turning N by θ within that plane turns R by 2θ, so at half that angle. Checked
/// in f64 at the angle (to 10⁻⁹ plus what the f32 light and eye directions allow), and the lobe
/// is above half just inside and below just outside.
#[test]
fn highlight_half_maximum_at_its_closed_form_angle() {
    // The vectors of `cases::highlight`.
    let l = DVec3::new(-0.4, 1.0, 0.3).normalize();
    let e = DVec3::new(0.5, 0.8, -0.2).normalize();
    let (l, e) = (l.as_vec3().as_dvec3(), e.as_vec3().as_dvec3());
    for s in [Specular::Blinn, Specular::Phong] {
        for sigma in [1.0f32, 2.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6] {
            let case = cases::highlight(s, sigma);
            // The lobe's centre: H for Blinn, the normal that mirrors L onto E for Phong (the same).
            let h = (l + e).normalize();
            let dir = match s {
                Specular::Blinn => l.cross(e).normalize(),
                Specular::Phong => (l - h * l.dot(h)).normalize(),
            };
            let value = |theta: f64| {
                let n = h * theta.cos() + dir * theta.sin();
                case.lighting.shade_f64(DVec3::ZERO, n, false, &case.surface).specular.x / (LS * MS)
            };
            let mut half = (2f64).powf(-1.0 / sigma as f64).acos();
            if s == Specular::Phong {
                half *= 0.5;
            }
            let v = value(half);
            // The light and eye directions are f32 (rounded by ~6·10⁻⁸): the lobe's slope there,
            // about σ·θ/2 per radian, bounds what that moves the value.
            let tol = 1e-9 + 1e-7 * sigma as f64 * half;
            assert!((v - 0.5).abs() < tol, "{}: {v} at the half-maximum angle {half}", case.name);
            assert!(value(half * 0.98) > 0.5 && value(half * 1.02) < 0.5, "{}: not the half maximum", case.name);
        }
    }
}

/// For σ < 1, s^σ is ill-conditioned as s → 0 (slope σ·s^(σ−1)); there the f32 result is
/// checked by its backward error: it is (s + δ)^σ for some |δ| ≤ 16·EPS.
#[test]
fn small_sigma_near_s_zero_has_a_small_backward_error() {
    for sigma in [1e-3f32, 1e-2, 0.1, 0.5] {
        let case = |sig: f32| {
            let mut c = cases::highlight(Specular::Phong, sig);
            // Sweep the normal far enough for R·E to cross 0.
            let h = c.points[0].normal.as_dvec3();
            let a = h.any_orthonormal_vector();
            c.points = (0..200)
                .map(|i| {
                    let th = 0.6 + 0.4 * i as f64 / 199.0;
                    Point::new(Vec3::ZERO, (h * th.cos() + a * th.sin()).as_vec3())
                })
                .collect();
            c
        };
        let (c, unit) = (case(sigma), case(1.0));
        let cs = LS * MS;
        let mut crossed = false;
        for (i, p) in c.points.iter().enumerate() {
            let s = unit.lighting.shade_f64(d(p.position), d(p.normal), false, &unit.surface).specular.x / cs;
            crossed |= s == 0.0;
            let got = c.lighting.shade(p.position, p.normal, false, &c.surface).specular.x as f64 / cs;
            let delta = 16.0 * EPS;
            let lo = if s - delta > 0.0 { (s - delta).powf(sigma as f64) } else { 0.0 };
            let hi = (s + delta).min(1.0).powf(sigma as f64);
            assert!(got >= lo * (1.0 - 1e-6) && got <= hi * (1.0 + 1e-6), "sigma {sigma}, point {i}: s {s}, got {got}");
        }
        assert!(crossed, "the sweep reaches s = 0");
    }
}

#[test]
fn cones_at_their_limits() {
    for case in cases::cones() {
        check(&case);
    }
    let cones = cases::cones();
    // inner == outer == 0: t = 0 even on the axis (the KHR formula), so the spot lights nothing.
    assert!(reference(&cones[0]).iter().all(|r| r.diffuse == DVec3::ZERO));
    // inner == outer == 30°: full inside, nothing outside, a ramp 0.001 wide in cos θ between.
    let edge = 30f64.to_radians().cos();
    for (p, r) in cones[1].points.iter().zip(reference(&cones[1])) {
        let cos = 5.0 / (d(p.position) - DVec3::new(0.0, 5.0, 0.0)).length();
        if cos >= edge + 0.001 {
            assert!(close(r.diffuse.x, cos * LD * MD, 1e-9), "inside, cos {cos}");
        } else if cos <= edge {
            assert_eq!(r.diffuse.x, 0.0, "outside, cos {cos}");
        }
    }
    // Cutoff 0: the axis only.
    for (p, r) in cones[3].points.iter().zip(reference(&cones[3])) {
        let on_axis = p.position.x == 0.0 && p.position.z == 0.0;
        assert_eq!(r.diffuse.x > 0.0, on_axis, "cutoff 0 at {}", p.position);
    }
    // Cutoff 90 with exponent 3: in the light's own plane cos θ = 0, so 0³ = 0; below it, lit.
    for (p, r) in cones[4].points.iter().zip(reference(&cones[4])) {
        if p.position.y == 5.0 {
            assert_eq!(r.ambient.x, 0.0, "at the cone's 90° edge");
        } else {
            assert!(r.diffuse.x > 0.0, "inside the half space: {}", p.position);
        }
    }
}

#[test]
fn degenerate_normals() {
    let case = cases::normals();
    check(&case);
    let refs = reference(&case);
    let base = refs[4];
    for (i, r) in refs.iter().enumerate() {
        let n = case.points[i].normal;
        let degenerate = !n.is_finite() || n == Vec3::ZERO;
        if degenerate {
            // No diffuse, no specular; ambient (attenuated, spot-weighted) and emissive remain.
            assert_eq!((r.diffuse, r.specular), (DVec3::ZERO, DVec3::ZERO), "normal {n}");
            assert!(close(r.ambient.x, base.ambient.x, 1e-12) && r.emissive == base.emissive, "normal {n}");
        } else {
            // Normalised first: tiny, denormal, huge, ×3 normals shade like their direction.
            let p = case.points[i];
            let unit = case.lighting.shade_f64(d(p.position), d(n).normalize(), false, &case.surface);
            assert!((r.sum() - unit.sum()).abs().max_element() <= 1e-12, "normal {n}: {r:?} vs {unit:?}");
            let t = case.lighting.shade(p.position, n, false, &case.surface);
            assert!((t.sum().as_dvec3() - unit.sum()).abs().max_element() <= 32.0 * EPS, "f32 normal {n}");
        }
    }
    let _ = base;
}

#[test]
fn scene_scale_does_not_change_the_image() {
    let unit = cases::scaled(1.0);
    let want = reference(&unit);
    for k in cases::SCALES {
        let case = cases::scaled(k);
        check(&case);
        for (i, (r, w)) in reference(&case).iter().zip(&want).enumerate() {
            let err = (r.sum() - w.sum()).abs().max_element();
            assert!(err <= 64.0 * EPS * 2.0, "scale {k}, point {i}: {} vs {}", r.sum(), w.sum());
            let p = case.points[i];
            let t = case.lighting.shade(p.position, p.normal, false, &case.surface).sum().as_dvec3();
            assert!((t - w.sum()).abs().max_element() <= 64.0 * EPS * 2.0, "f32 scale {k}, point {i}");
        }
    }
}

#[test]
fn thousands_of_lights_add_up() {
    let case = cases::many_lights(4096);
    check(&case);
    // Linearity: the light sum equals the sum of each light alone (in f64, to 1e-12).
    let lights = case.lighting.lights().to_vec();
    let singles: Vec<Lighting> = lights.iter().map(|l| case.lighting.with_lights(&[*l])).collect();
    for p in case.points.iter().take(4) {
        let all = case.lighting.shade_f64(d(p.position), d(p.normal), false, &case.surface);
        let mut sum = DVec3::ZERO;
        for l in &singles {
            let t = l.shade_f64(d(p.position), d(p.normal), false, &case.surface);
            sum += t.ambient + t.diffuse + t.specular;
        }
        sum += all.emissive;
        assert!((sum - all.sum()).abs().max_element() <= 1e-12 * all.sum().max_element());
    }
}

#[test]
fn denormal_inputs() {
    for case in cases::denormals() {
        check(&case);
    }
    // The light at a denormal offset lights the point as the same offset in normal numbers does
    // (attenuation none): directions come out exact.
    let case = &cases::denormals()[0];
    let first = case.lighting.with_lights(&case.lighting.lights()[..1]);
    let big = 1e30f32;
    let pos = case.lighting.lights()[0].position().expect("a point light") * big;
    let eye = Eye { position: case.lighting.eye().position * big, ..*case.lighting.eye() };
    let scaled = Lighting::new(&[cases_coloured(Light::point(pos, Vec3::ONE, 1.0))], LightingOptions::default(), eye);
    for p in &case.points {
        let a = first.shade(p.position, p.normal, false, &case.surface).sum();
        let b = scaled.shade(p.position * big, p.normal * big, false, &case.surface).sum();
        assert!((a - b).abs().max_element() <= 1e-5, "{a} vs {b} at {}", p.position);
    }
    // Denormal colours are not flushed to zero.
    let dim = &cases::denormals()[1];
    for r in reference(dim) {
        assert!(r.diffuse.x > 0.0 && r.diffuse.x < 1e-38);
    }
    let p = dim.points[0];
    assert!(dim.lighting.shade(p.position, p.normal, false, &dim.surface).diffuse.x > 0.0);
}

#[test]
fn huge_finite_colours_saturate_instead_of_overflowing() {
    let light = Light::point(Vec3::ZERO, Vec3::ONE, 1.0).with_colors(
        Vec3::splat(f32::MAX),
        Vec3::splat(f32::MAX),
        Vec3::splat(f32::MAX),
    );
    let spot = Light::spot(Vec3::new(0.0, 2.0, 0.0), Vec3::Y, Vec3::splat(f32::MAX), 1.0)
        .with_attenuation(Attenuation::Range { range: 1.0 }); // points away: spot = 0 and att = 0
    let options = LightingOptions { global_ambient: Vec3::splat(f32::MAX), ..LightingOptions::default() };
    let lighting = Lighting::new(&[light, spot, light], options, Eye::looking_at(Vec3::new(0.0, 1.0, 1.0), Vec3::ZERO));
    let surface = Surface {
        ambient: Vec3::splat(f32::MAX),
        diffuse: Vec3::splat(2.0),
        specular: Vec3::ONE,
        emissive: Vec3::splat(f32::MAX),
        shininess: 1.0,
    };
    let points: Vec<Point> = [Vec3::ZERO, Vec3::new(0.0, 1e-3, 0.0), Vec3::new(3.0, -1.0, 0.0)]
        .iter()
        .map(|p| Point::new(*p, Vec3::Y))
        .collect();
    for p in &points {
        let t = lighting.shade(p.position, p.normal, false, &surface);
        let r = lighting.shade_f64(d(p.position), d(p.normal), false, &surface);
        assert!(t.is_finite() && t.sum().is_finite(), "{t:?}");
        assert_eq!(t.ambient, Vec3::splat(f32::MAX));
        assert_eq!(r.ambient, DVec3::splat(f32::MAX as f64), "the reference saturates alike");
    }
    for level in common::levels() {
        for c in common::batch(&lighting, level, &points, &surface) {
            assert_eq!(c, Vec3::splat(f32::MAX), "{}", level.name());
        }
    }
}

#[test]
fn unnormalised_light_directions_and_eye_axis_are_normalised() {
    let surface = Surface { specular: Vec3::ONE, ..Surface::default() };
    let options = LightingOptions { viewer: Viewer::Infinite, specular: Specular::Phong, ..Default::default() };
    let eye = Eye { position: Vec3::ZERO, backward: Vec3::new(0.0, 1.0, 1.0) };
    let unit_eye = Eye { position: Vec3::ZERO, backward: Vec3::new(0.0, 1.0, 1.0).normalize() };
    let mk = |dir: Vec3, eye: Eye| {
        let mut l = Light::directional(Vec3::ZERO, Vec3::ONE, 1.0);
        l.kind = lighting_math::LightKind::Directional { direction: dir };
        Lighting::new(&[l], options, eye)
    };
    let a = mk(Vec3::new(0.0, -5.0, 5.0), eye).shade(Vec3::ZERO, Vec3::Y, false, &surface);
    let b = mk(Vec3::new(0.0, -1.0, 1.0).normalize(), unit_eye).shade(Vec3::ZERO, Vec3::Y, false, &surface);
    assert!((a.sum() - b.sum()).abs().max_element() < 1e-6, "{a:?} vs {b:?}");
    // A zero or non-finite direction lights nothing (its ambient colour included).
    for dir in [Vec3::ZERO, Vec3::new(f32::NAN, -1.0, 0.0), Vec3::new(0.0, f32::INFINITY, 0.0)] {
        let mut l = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0).with_colors(Vec3::ONE, Vec3::ONE, Vec3::ONE);
        l.kind = lighting_math::LightKind::Directional { direction: dir };
        let mut s = Light::spot(Vec3::Y, Vec3::NEG_Y, Vec3::ONE, 1.0).with_colors(Vec3::ONE, Vec3::ONE, Vec3::ONE);
        if let lighting_math::LightKind::Spot { direction, .. } = &mut s.kind {
            *direction = dir;
        }
        for light in [l, s.with_cone(Cone::Classic { cutoff_deg: 90.0, exponent: 0.0 })] {
            let t = Lighting::new(&[light], options, unit_eye).shade(Vec3::ZERO, Vec3::Y, false, &surface);
            assert_eq!(t.ambient + t.diffuse + t.specular, Vec3::ZERO, "direction {dir}");
        }
    }
    let nan_pos = Light::point(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::ONE, 1.0);
    let t = Lighting::new(&[nan_pos], options, unit_eye).shade(Vec3::ZERO, Vec3::Y, false, &surface);
    assert_eq!(t.ambient + t.diffuse + t.specular, Vec3::ZERO);
}

#[test]
fn a_light_whose_offset_overflows_is_out_of_reach() {
    let far = Light::point(Vec3::new(3e38, 0.0, 0.0), Vec3::ONE, 1.0).with_colors(Vec3::ONE, Vec3::ONE, Vec3::ONE);
    let near = Light::point(Vec3::new(0.0, 1.0, 0.0), Vec3::ONE, 1.0);
    let lighting = Lighting::new(&[far, near], LightingOptions::default(), Eye::looking_at(Vec3::Y, Vec3::ZERO));
    let p = Vec3::new(-3e38, 0.0, 0.0);
    let s = Surface::default();
    let t = lighting.shade(p, Vec3::X, false, &s);
    let r = lighting.shade_f64(d(p), DVec3::X, false, &s);
    // Only the near light reaches the point (grazing, N·L ≈ 0): the far one adds no ambient.
    assert_eq!(t.ambient, Vec3::ZERO, "{t:?}");
    assert!(t.is_finite() && r.ambient == DVec3::ZERO);
}
