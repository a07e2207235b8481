//! The f32-versus-f64 error on every hard case, printed as a table and asserted against each
//! case's stated tolerance. Run with
//! `cargo test -p lighting-math --test precision -- --nocapture` to see the table.

mod common;

use common::{cases, check, levels};
use glam::{DVec3, Vec3};
use lighting_math::{Eye, Light, Lighting, LightingOptions, Specular, Surface, Viewer};

#[test]
fn precision_table() {
    let lv: Vec<&str> = levels().iter().map(|l| l.name()).collect();
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(out, "\nf32 scalar path and batch (levels: {}) against the f64 reference", lv.join(", "));
    let _ = writeln!(out, "abs: max |x - ref|; /scale: abs over the case's largest term component;");
    let _ = writeln!(
        out,
        "rel: max |x - ref|/|ref| where |ref| >= 1e-3 scale; tol: fraction of the tolerance used (<= 1 passes)\n"
    );
    let _ = writeln!(
        out,
        "| {:<40} | {:>8} | {:>8} | {:>8} | {:>8} | {:>6} | {:>8} | {:>8} | {:>6} |",
        "case", "scale", "f32 abs", "f32 /scl", "f32 rel", "tol", "bat /scl", "bat rel", "tol"
    );
    let _ = writeln!(
        out,
        "|{:-<42}|{:->10}|{:->10}|{:->10}|{:->10}|{:->8}|{:->10}|{:->10}|{:->8}|",
        "", "", "", "", "", "", "", "", ""
    );
    let mut failures = Vec::new();
    for case in cases::all() {
        let m = common::measure(&case);
        let (b_scl, b_rel, b_tol) = m
            .batch
            .iter()
            .fold((0.0f64, 0.0f64, 0.0f64), |(s, r, t), (_, e)| (s.max(e.abs_scaled), r.max(e.rel), t.max(e.ratio)));
        let _ = writeln!(
            out,
            "| {:<40} | {:>8.1e} | {:>8.1e} | {:>8.1e} | {:>8.1e} | {:>6.3} | {:>8.1e} | {:>8.1e} | {:>6.3} |",
            case.name, m.scale, m.f32.abs, m.f32.abs_scaled, m.f32.rel, m.f32.ratio, b_scl, b_rel, b_tol
        );
        if !m.finite || m.f32.ratio > 1.0 || b_tol > 1.0 {
            failures.push(case.name.clone());
        }
    }
    println!("{out}");
    assert!(failures.is_empty(), "outside tolerance or not finite: {failures:?}");
    // And once more through the asserting helper, so a failure names the path and the numbers.
    for case in cases::all() {
        check(&case);
    }
}

/// `exp(σ·ln_1p(−u))` with u = |N − H|²/2 against a naive f32 `powf(N·H, σ)` on the same
/// f32 vectors: the narrow highlight of σ = 10⁶ stays accurate only with the former.
#[test]
fn large_sigma_beats_naive_powf() {
    let mut out = String::from("\n| sigma | equation f32 err/peak | naive powf f32 err/peak |\n|---|---|---|\n");
    for sigma in [1e2f32, 1e4, 1e5, 1e6] {
        let case = cases::highlight(Specular::Blinn, sigma);
        let refs = common::reference(&case);
        let peak = refs.iter().map(|t| t.specular.x).fold(0.0, f64::max);
        let to_light = Vec3::new(-0.4, 1.0, 0.3).normalize();
        let to_eye = Vec3::new(0.5, 0.8, -0.2).normalize();
        let h = (to_light + to_eye).normalize();
        let (mut ours, mut naive) = (0.0f64, 0.0f64);
        for (p, r) in case.points.iter().zip(&refs) {
            let t = case.lighting.shade(p.position, p.normal, false, &case.surface);
            ours = ours.max((t.specular.x as f64 - r.specular.x).abs() / peak);
            let ndh = p.normal.normalize().dot(h).max(0.0);
            let n = ndh.powf(sigma) * case.surface.specular.x * 0.7; // l_s.x = 0.7 (cases::coloured)
            naive = naive.max((n as f64 - r.specular.x).abs() / peak);
        }
        out += &format!("| {sigma:e} | {ours:.2e} | {naive:.2e} |\n");
        if sigma >= 1e4 {
            assert!(ours * 20.0 < naive, "sigma {sigma}: equation {ours:e} vs naive {naive:e}");
        }
    }
    println!("{out}");
}

/// The reference itself agrees with a direct evaluation of the formula in f64 on the highlight
/// (so the table does not compare two wrong numbers).
#[test]
fn reference_matches_direct_formula() {
    for sigma in [1.0f32, 100.0, 1e6] {
        let l = DVec3::new(-0.4, 1.0, 0.3).normalize();
        let e = DVec3::new(0.5, 0.8, -0.2).normalize();
        let light = Light::directional((-l).as_vec3(), Vec3::ONE, 1.0);
        let options = LightingOptions { specular: Specular::Blinn, viewer: Viewer::Infinite, ..Default::default() };
        let lighting = Lighting::new(&[light], options, Eye { position: Vec3::ZERO, backward: e.as_vec3() });
        let s = Surface { specular: Vec3::ONE, shininess: sigma, ..Surface::default() };
        for n in
            [DVec3::new(0.1, 1.0, 0.05), DVec3::new(0.05, 0.9, 0.06), (l + e).normalize() + DVec3::new(0.0, 0.0, 1e-3)]
        {
            let n32 = n.as_vec3().as_dvec3().normalize();
            let (l32, e32) = (l.as_vec3().as_dvec3().normalize(), e.as_vec3().as_dvec3().normalize());
            let h = (l32 + e32).normalize();
            let expected = n32.dot(h).max(0.0).powf(sigma as f64);
            let got = lighting.shade_f64(n.as_vec3().as_dvec3() * 0.0, n.as_vec3().as_dvec3(), false, &s).specular.x;
            assert!(
                (got - expected).abs() <= 1e-9 * expected.max(1e-300) + 1e-300,
                "sigma {sigma}: {got} vs {expected}"
            );
        }
    }
}
