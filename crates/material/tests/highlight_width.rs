//! The exponent conversions measured, not only computed: highlights are shaded with
//! `lighting-math` over a sweep of directions and their full width at half maximum (FWHM) is
//! found numerically.

use glam::{DVec3, Vec3};
use lighting_math::{Eye, Light, Lighting, LightingOptions, Specular, Surface, Viewer};
use material::{blinn_from_phong, blinn_shininess_from_roughness, phong_from_blinn};

/// The specular term with a unit-colour light along `to_light`, the infinite viewer along
/// `to_eye`, normal `n` and exponent `sigma`.
fn specular(model: Specular, sigma: f32, to_light: DVec3, to_eye: DVec3, n: DVec3) -> f64 {
    let light = Light::directional((-to_light).as_vec3(), Vec3::ONE, 1.0);
    let options = LightingOptions { specular: model, viewer: Viewer::Infinite, ..LightingOptions::default() };
    let lighting = Lighting::new(&[light], options, Eye { position: Vec3::ZERO, backward: to_eye.as_vec3() });
    let s = Surface {
        ambient: Vec3::ZERO,
        diffuse: Vec3::ZERO,
        specular: Vec3::ONE,
        shininess: sigma,
        ..Surface::default()
    };
    lighting.shade_f64(DVec3::ZERO, n, false, &s).specular.x
}

/// The FWHM of `f` (peak at 0, falling on both sides), found by bracketing and bisection.
fn fwhm(f: impl Fn(f64) -> f64, max: f64) -> f64 {
    let half = f(0.0) / 2.0;
    let side = |sign: f64| {
        let (mut lo, mut hi) = (0.0, max / 1000.0);
        while f(sign * hi) > half {
            lo = hi;
            hi *= 1.5;
            assert!(hi < max, "no half maximum within {max}");
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if f(sign * mid) > half { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    side(1.0) + side(-1.0)
}

/// The highlight width as the eye turns away from the mirror direction, in the plane of
/// incidence (`in_plane`) or across it, with the light at `incidence_deg` from the normal.
fn eye_sweep_width(model: Specular, sigma: f32, incidence_deg: f64, in_plane: bool) -> f64 {
    let t = incidence_deg.to_radians();
    let l = DVec3::new(-t.sin(), t.cos(), 0.0);
    let r = DVec3::new(t.sin(), t.cos(), 0.0);
    let across = if in_plane { DVec3::new(t.cos(), -t.sin(), 0.0) } else { DVec3::Z };
    fwhm(|phi| specular(model, sigma, l, r * phi.cos() + across * phi.sin(), DVec3::Y), 1.5)
}

/// σ_blinn = 4·σ_phong: in the plane of incidence the two highlights have the same width
/// within 2% for σ ≥ 8 (the small-angle approximation behind the factor 4 is exact as σ → ∞);
/// across the plane, Blinn's highlight is narrower by cos(incidence), which is measured too.
#[test]
fn phong_and_blinn_at_four_times_sigma_have_equal_widths() {
    const TOL: f64 = 0.02;
    let mut table =
        String::from("\n| sigma | incidence | phong FWHM | blinn(4 sigma) FWHM | ratio | across-plane ratio |\n");
    for sigma in [8.0f32, 16.0, 32.0, 64.0, 128.0, 256.0, 1000.0] {
        for inc in [0.0, 30.0, 60.0] {
            let p = eye_sweep_width(Specular::Phong, sigma, inc, true);
            let b = eye_sweep_width(Specular::Blinn, blinn_from_phong(sigma), inc, true);
            let ratio = b / p;
            assert!((ratio - 1.0).abs() <= TOL, "sigma {sigma}, incidence {inc}: phong {p}, blinn {b}");
            let pa = eye_sweep_width(Specular::Phong, sigma, inc, false);
            let ba = eye_sweep_width(Specular::Blinn, blinn_from_phong(sigma), inc, false);
            let across = ba / pa;
            let want = inc.to_radians().cos();
            assert!(
                (across / want - 1.0).abs() <= TOL + 0.01,
                "across, sigma {sigma}, incidence {inc}: {across} vs {want}"
            );
            table += &format!("| {sigma} | {inc} | {p:.5} | {b:.5} | {ratio:.4} | {across:.4} |\n");
        }
    }
    println!("{table}");
    // And the conversion is its own inverse, and factor 4 is what was measured.
    assert_eq!(phong_from_blinn(blinn_from_phong(37.5)), 37.5);
    // A wrong factor is caught: Blinn at 2σ is clearly wider than Phong at σ.
    let p = eye_sweep_width(Specular::Phong, 64.0, 30.0, true);
    let b = eye_sweep_width(Specular::Blinn, 128.0, 30.0, true);
    assert!(b / p > 1.3, "{b} vs {p}");
}

/// glTF's GGX lobe D(θ_h)/D(0) = α⁴/(cos²θ_h(α² − 1) + 1)², its FWHM in θ_h found by bisection.
fn ggx_fwhm(alpha: f64) -> f64 {
    let a2 = alpha * alpha;
    fwhm(|t| a2 * a2 / (t.cos().powi(2) * (a2 - 1.0) + 1.0).powi(2), std::f64::consts::FRAC_PI_2 - 1e-4)
}

/// The Beckmann lobe exp(−tan²θ/α²)/cos⁴θ, normalised to 1 at θ = 0.
fn beckmann_fwhm(alpha: f64) -> f64 {
    fwhm(|t| (-(t.tan() / alpha).powi(2)).exp() / t.cos().powi(4), std::f64::consts::FRAC_PI_2 - 1e-4)
}

/// The Blinn lobe (N·H)^σ of lighting-math, measured by turning the normal away from H.
fn blinn_fwhm(sigma: f32) -> f64 {
    let h = DVec3::Y;
    let (l, e) = (DVec3::new(-0.3, 1.0, 0.0).normalize(), DVec3::new(0.3, 1.0, 0.0).normalize());
    assert!((l + e).normalize().abs_diff_eq(h, 1e-12));
    fwhm(|t| specular(Specular::Blinn, sigma, l, e, h * t.cos() + DVec3::Z * t.sin()), 1.5)
}

/// roughness → σ gives the Blinn lobe the FWHM of glTF's GGX lobe (within 1%), for roughness
/// 0.05..0.9; the Beckmann-matched `2/α² − 2` is printed beside it for comparison.
#[test]
fn roughness_mapping_matches_the_ggx_lobe_width() {
    let mut table =
        String::from("\n| roughness | sigma | blinn FWHM | GGX FWHM | ratio | Beckmann FWHM | 2/a^2-2 blinn FWHM |\n");
    for r in [0.05f32, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9] {
        let alpha = (r as f64).powi(2);
        let sigma = blinn_shininess_from_roughness(r);
        let b = blinn_fwhm(sigma);
        let g = ggx_fwhm(alpha);
        let walter = (2.0 / alpha.powi(2) - 2.0) as f32;
        let (bk, wb) = (beckmann_fwhm(alpha), blinn_fwhm(walter));
        table += &format!("| {r} | {sigma:.4} | {b:.5} | {g:.5} | {:.4} | {bk:.5} | {wb:.5} |\n", b / g);
        assert!((b / g - 1.0).abs() <= 0.01, "roughness {r}: sigma {sigma}, blinn {b}, ggx {g}");
    }
    println!("{table}");
}

#[test]
fn roughness_mapping_is_monotone_and_bounded() {
    let mut last = f32::INFINITY;
    for i in 0..=1000 {
        let r = i as f32 / 1000.0;
        let s = blinn_shininess_from_roughness(r);
        assert!((0.0..=material::mapping::MAX_MAPPED_SHININESS).contains(&s), "{r}: {s}");
        assert!(s <= last, "not decreasing at {r}: {s} > {last}");
        last = s;
    }
    assert_eq!(blinn_shininess_from_roughness(0.0), material::mapping::MAX_MAPPED_SHININESS);
    assert_eq!(blinn_shininess_from_roughness(1.0), 0.0);
    assert_eq!(blinn_shininess_from_roughness(0.95), 0.0, "past 0.917 the GGX lobe never halves");
    assert!(blinn_shininess_from_roughness(0.9) > 0.0);
    assert_eq!(blinn_shininess_from_roughness(f32::NAN), 0.0);
    // Smooth limit: σ ≈ 2·ln 2/((√2 − 1)·α²).
    let a = 0.2f64 * 0.2;
    let want = 2.0 * std::f64::consts::LN_2 / ((2f64.sqrt() - 1.0) * a * a);
    assert!((blinn_shininess_from_roughness(0.2) as f64 / want - 1.0).abs() < 0.01);
}
