//! The WGSL lighting function (through the compute pass) on lighting-math's numerical hard
//! cases, against the f64 reference `Lighting::shade_f64`: no NaN, and the same tolerance the
//! CPU f32 path (`Lighting::shade`) meets on the very same inputs.
//!
//! Two suites: lighting-math's own hard cases with their stated per-case tolerances (its
//! `tests/common`, included by path so that both backends are held to the very same cases), and
//! this crate's grid over every reflection model with one normwise tolerance.

mod common;

/// lighting-math's hard cases and tolerances (`crates/lighting-math/tests/common`).
#[path = "../../lighting-math/tests/common/mod.rs"]
mod lighting_math_cases;

use glam::{DVec3, Vec3};
use lighting_math::{
    Attenuation, Cone, Eye, Light, Lighting, LightingOptions, Specular, Surface, Terms, TermsF64, Viewer,
};
use render_wgpu::ShadeInput;

/// The tolerance both f32 paths must meet: the largest error relative to the largest term of
/// the point (a normwise relative error), with an absolute floor for all-zero references.
const TOLERANCE: f64 = 2e-5;

struct Case {
    name: &'static str,
    lights: Vec<Light>,
    options: LightingOptions,
    eye: Eye,
    points: Vec<ShadeInput>,
}

fn shiny(shininess: f32) -> Surface {
    Surface {
        ambient: Vec3::new(0.2, 0.3, 0.4),
        diffuse: Vec3::new(0.8, 0.6, 0.4),
        specular: Vec3::new(0.9, 0.9, 0.7),
        emissive: Vec3::new(0.01, 0.02, 0.03),
        shininess,
    }
}

fn point(position: Vec3, normal: Vec3, surface: Surface) -> ShadeInput {
    ShadeInput { position, normal, back_facing: false, surface }
}

/// A small deterministic generator (xorshift) for spread-out inputs.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn signed(&mut self) -> f32 {
        self.next() * 2.0 - 1.0
    }
    fn vec(&mut self) -> Vec3 {
        Vec3::new(self.signed(), self.signed(), self.signed())
    }
}

fn options(specular: Specular, viewer: Viewer, two_sided: bool) -> LightingOptions {
    LightingOptions { specular, viewer, two_sided, global_ambient: Vec3::splat(0.05), ..LightingOptions::default() }
}

fn every_model() -> Vec<LightingOptions> {
    let mut v = Vec::new();
    for s in [Specular::Blinn, Specular::Phong] {
        for viewer in [Viewer::Local, Viewer::Infinite] {
            for two_sided in [false, true] {
                v.push(options(s, viewer, two_sided));
            }
        }
    }
    v
}

/// Points around the origin facing +Z, some back-facing, with several shininesses.
fn grid(rng: &mut Rng, scale: f32, sigmas: &[f32]) -> Vec<ShadeInput> {
    let mut pts = Vec::new();
    for &s in sigmas {
        for i in 0..24 {
            let p = Vec3::new(rng.signed(), rng.signed(), rng.signed() * 0.1) * scale;
            let n = (Vec3::Z + rng.vec() * 0.3).normalize();
            pts.push(ShadeInput { position: p, normal: n, back_facing: i % 5 == 4, surface: shiny(s) });
        }
    }
    pts
}

fn cases() -> Vec<Case> {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut cases = Vec::new();
    let eye = Eye::looking_at(Vec3::new(0.5, 0.7, 4.0), Vec3::ZERO);
    let sigmas = [0.0, 1e-3, 1.0, 32.0, 128.0, 1e4, 1e6];
    let p0 = Vec3::new(0.25, -0.5, 0.0);
    let s = shiny(32.0);

    // Every light kind, attenuation and cone form, in every reflection model.
    let kinds = vec![
        Light::point(Vec3::new(1.0, 2.0, 3.0), Vec3::new(1.0, 0.9, 0.8), 1.5),
        Light::point(Vec3::new(-2.0, 1.0, 2.0), Vec3::ONE, 4.0).with_attenuation(Attenuation::Classic {
            constant: 0.5,
            linear: 0.2,
            quadratic: 0.1,
        }),
        Light::point(Vec3::new(0.0, -1.0, 1.5), Vec3::ONE, 2.0).with_attenuation(Attenuation::Range { range: 3.0 }),
        Light::spot(Vec3::new(0.0, 0.0, 3.0), Vec3::NEG_Z, Vec3::ONE, 2.0)
            .with_cone(Cone::Classic { cutoff_deg: 30.0, exponent: 8.0 }),
        Light::spot(Vec3::new(0.3, 0.2, 2.0), Vec3::new(-0.1, -0.1, -1.0).normalize(), Vec3::ONE, 2.0)
            .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 25.0 }),
        Light::directional(Vec3::new(-0.3, -0.4, -1.0), Vec3::new(0.7, 0.8, 1.0), 1.0),
        Light::ambient(Vec3::new(0.3, 0.2, 0.1), 0.5),
        Light::point(Vec3::new(0.5, 0.5, 1.0), Vec3::ONE, 1.0).with_colors(
            Vec3::splat(0.1),
            Vec3::new(0.2, 0.4, 0.6),
            Vec3::ONE,
        ),
    ];
    for o in every_model() {
        cases.push(Case {
            name: "every light kind",
            lights: kinds.clone(),
            options: o,
            eye,
            points: grid(&mut rng, 1.0, &sigmas),
        });
    }

    // d = 0: the light at the shaded point (L = N), denominators clamped at 1e-30.
    let at = |a| Light::point(p0, Vec3::ONE, 1.0).with_attenuation(a);
    let d0 = vec![
        at(Attenuation::None),
        at(Attenuation::Classic { constant: 0.0, linear: 0.0, quadratic: 1.0 }),
        at(Attenuation::Classic { constant: 1.0, linear: 0.0, quadratic: 0.0 }),
        at(Attenuation::Range { range: 2.0 }),
        Light::spot(p0, Vec3::NEG_Z, Vec3::ONE, 1.0).with_cone(Cone::Smooth { inner_deg: 5.0, outer_deg: 5.0 }),
    ];
    for l in d0 {
        cases.push(Case {
            name: "light at the point (d = 0)",
            lights: vec![l],
            options: LightingOptions::default(),
            eye,
            points: vec![point(p0, Vec3::Z, s), point(p0, Vec3::new(0.0, 0.3, 2.0), s)],
        });
    }

    // Eye at the point (local viewer: E = N); L = −E (Blinn's H undefined: s = 0).
    for o in every_model() {
        let at_eye = Eye { position: p0, backward: Vec3::Z };
        cases.push(Case {
            name: "eye at the point (E = N)",
            lights: vec![Light::point(Vec3::new(1.0, 1.0, 2.0), Vec3::ONE, 1.0)],
            options: o,
            eye: at_eye,
            points: vec![point(p0, Vec3::Z, s), point(p0, Vec3::new(0.2, 0.0, 1.0), shiny(0.0))],
        });
        let behind = Eye { position: Vec3::new(0.0, 0.0, 5.0), backward: Vec3::Z };
        cases.push(Case {
            name: "L = -E",
            lights: vec![
                Light::directional(Vec3::Z, Vec3::ONE, 1.0),
                Light::point(Vec3::new(0.0, 0.0, -3.0), Vec3::ONE, 1.0),
            ],
            options: o,
            eye: behind,
            points: vec![point(Vec3::ZERO, Vec3::NEG_Z, s), point(Vec3::ZERO, Vec3::new(0.0, 0.6, -0.8), shiny(0.0))],
        });
    }

    // N·L = 0 exactly: no diffuse, no specular.
    cases.push(Case {
        name: "N·L = 0",
        lights: vec![
            Light::directional(Vec3::X, Vec3::ONE, 1.0),
            Light::point(Vec3::new(3.0, 0.0, 0.0), Vec3::ONE, 1.0),
        ],
        options: LightingOptions::default(),
        eye,
        points: vec![point(Vec3::ZERO, Vec3::Z, shiny(0.0)), point(Vec3::ZERO, Vec3::Y, shiny(1e6))],
    });

    // σ from 0 to 1e6 near the highlight's centre: the eye along the mirror direction.
    let mut highlight = Vec::new();
    for &sigma in &[0.0, 1e-3, 1.0, 1e2, 1e4, 1e5, 1e6] {
        for k in 0..16 {
            let off = (k as f32 - 8.0) * 1e-4;
            highlight.push(point(Vec3::new(off, off * 0.5, 0.0), Vec3::Z, shiny(sigma)));
        }
    }
    for spec in [Specular::Blinn, Specular::Phong] {
        cases.push(Case {
            name: "σ up to 1e6 at the highlight",
            lights: vec![Light::point(Vec3::new(1.0, 0.0, 2.0), Vec3::ONE, 1.0)],
            options: options(spec, Viewer::Local, false),
            eye: Eye::looking_at(Vec3::new(-1.0, 0.0, 2.0), Vec3::ZERO),
            points: highlight.clone(),
        });
    }

    // Cones: inner == outer, cutoff 0 (only the axis) and 90 (the half space), exponent 0 and large.
    let spot = |c| Light::spot(Vec3::new(0.0, 0.0, 2.0), Vec3::NEG_Z, Vec3::ONE, 1.0).with_cone(c);
    let cone_lights = vec![
        spot(Cone::Smooth { inner_deg: 20.0, outer_deg: 20.0 }),
        spot(Cone::Smooth { inner_deg: 0.0, outer_deg: 90.0 }),
        spot(Cone::Classic { cutoff_deg: 0.0, exponent: 0.0 }),
        spot(Cone::Classic { cutoff_deg: 90.0, exponent: 0.0 }),
        spot(Cone::Classic { cutoff_deg: 90.0, exponent: 1e4 }),
        spot(Cone::Classic { cutoff_deg: 45.0, exponent: 1.0 }),
    ];
    for l in cone_lights {
        let pts = (0..20)
            .map(|i| point(Vec3::new(i as f32 * 0.17, 0.0, 0.0), Vec3::Z, s))
            .chain([point(Vec3::ZERO, Vec3::Z, s), point(Vec3::new(0.0, 0.0, 3.0), Vec3::Z, s)])
            .collect();
        cases.push(Case { name: "cones", lights: vec![l], options: LightingOptions::default(), eye, points: pts });
    }

    // Degenerate normals: zero, NaN, infinite, tiny, huge, unnormalised, denormal.
    let normals = [
        Vec3::ZERO,
        Vec3::new(f32::NAN, 0.0, 1.0),
        Vec3::new(0.0, f32::INFINITY, 1.0),
        Vec3::new(0.0, 0.0, f32::NEG_INFINITY),
        Vec3::new(1e-30, 2e-30, 3e-30),
        Vec3::new(1e30, 2e30, 3e30),
        Vec3::new(0.0, 0.3, 7.0),
        Vec3::new(0.0, 0.0, 1e-3),
        Vec3::new(1e-40, 0.0, 2e-40),
        Vec3::new(f32::MAX, f32::MAX, f32::MAX),
    ];
    for o in every_model() {
        cases.push(Case {
            name: "degenerate normals",
            lights: kinds.clone(),
            options: o,
            eye,
            points: normals.iter().map(|&n| point(Vec3::new(0.1, 0.2, 0.0), n, s)).collect(),
        });
    }

    // Scales 1e-6 .. 1e6 of the whole scene, and of the light colours.
    for scale in [1e-6f32, 1e-3, 1e3, 1e6] {
        let lights = vec![
            Light::point(Vec3::new(1.0, 2.0, 3.0) * scale, Vec3::ONE, 1.0).with_attenuation(Attenuation::Classic {
                constant: 0.0,
                linear: 0.0,
                quadratic: 1.0,
            }),
            Light::spot(Vec3::new(0.0, 0.0, 3.0) * scale, Vec3::NEG_Z, Vec3::ONE, scale)
                .with_attenuation(Attenuation::Range { range: 5.0 * scale }),
            Light::directional(Vec3::new(0.2, -0.3, -1.0), Vec3::ONE, scale),
        ];
        cases.push(Case {
            name: "scales 1e-6..1e6",
            lights,
            options: options(Specular::Blinn, Viewer::Local, true),
            eye: Eye::looking_at(Vec3::new(0.5, 0.7, 4.0) * scale, Vec3::ZERO),
            points: grid(&mut rng, scale, &[1.0, 64.0]),
        });
    }

    // Many lights.
    let many: Vec<Light> = (0..1000)
        .map(|i| {
            let p = rng.vec() * 4.0 + Vec3::Z * 2.0;
            match i % 4 {
                0 => Light::point(p, Vec3::splat(0.01), 1.0),
                1 => Light::spot(p, -p.normalize(), Vec3::splat(0.01), 1.0)
                    .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 40.0 }),
                2 => Light::point(p, Vec3::splat(0.02), 1.0).with_attenuation(Attenuation::Range { range: 4.0 }),
                _ => Light::directional(rng.vec().normalize(), Vec3::splat(0.005), 1.0),
            }
        })
        .collect();
    cases.push(Case {
        name: "1000 lights",
        lights: many,
        options: LightingOptions::default(),
        eye,
        points: grid(&mut rng, 1.0, &[16.0]),
    });

    // Overflow: huge colours saturate at f32::MAX; an offset beyond f32's range is out of reach.
    let huge = Vec3::splat(1e38);
    cases.push(Case {
        name: "overflow",
        lights: vec![
            Light::point(Vec3::new(0.0, 0.0, 2.0), Vec3::ONE, 1.0).with_colors(huge, huge * 3.0, huge),
            Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0).with_colors(huge, huge, huge),
            Light::point(Vec3::new(3e38, 0.0, 0.0), Vec3::ONE, 1.0),
        ],
        options: LightingOptions { global_ambient: huge, ..LightingOptions::default() },
        eye,
        points: vec![point(Vec3::ZERO, Vec3::Z, s), point(Vec3::new(-3e38, 0.0, 0.0), Vec3::Z, s)],
    });

    // Denormal offsets of the position and the light.
    let tiny = Vec3::new(1e-39, -2e-39, 3e-40);
    cases.push(Case {
        name: "denormals",
        lights: vec![Light::point(tiny, Vec3::ONE, 1.0), Light::point(Vec3::new(1.0, 1.0, 1.0), Vec3::ONE, 1.0)],
        options: LightingOptions::default(),
        eye,
        points: vec![
            point(Vec3::ZERO, Vec3::Z, s),
            point(tiny * 0.5, Vec3::Z, s),
            point(Vec3::new(1e-38, 0.0, 0.0), tiny, s),
        ],
    });
    cases
}

fn terms_f64(t: &Terms) -> [DVec3; 4] {
    [t.ambient.as_dvec3(), t.diffuse.as_dvec3(), t.specular.as_dvec3(), t.emissive.as_dvec3()]
}

/// The normwise relative error of `t` against `r`: max |t − r| over every channel of every term,
/// divided by the largest |r| of the point (or absolute when the reference is all zero).
fn error(t: &Terms, r: &TermsF64) -> f64 {
    let rs = [r.ambient, r.diffuse, r.specular, r.emissive];
    let scale = rs.iter().map(|v| v.abs().max_element()).fold(0.0f64, f64::max);
    let diff = terms_f64(t).iter().zip(rs).map(|(a, b)| (*a - b).abs().max_element()).fold(0.0f64, f64::max);
    if scale > 0.0 { diff / scale } else { diff }
}

fn finite(t: &Terms) -> bool {
    [t.ambient, t.diffuse, t.specular, t.emissive].iter().all(|v| v.is_finite())
}

#[test]
fn hard_cases_match_the_f64_reference() {
    let Some(mut gpu) = common::gpu("hard_cases") else { return };
    let mut worst: Vec<(&str, f64, f64)> = Vec::new();
    let mut failures = Vec::new();
    for case in cases() {
        let lighting = Lighting::new(&case.lights, case.options, case.eye);
        let got = gpu.shade_points(&case.lights, &case.options, &case.eye, &case.points).expect("shade_points");
        assert_eq!(got.len(), case.points.len());
        let (mut cpu_worst, mut gpu_worst) = (0.0f64, 0.0f64);
        for (p, g) in case.points.iter().zip(&got) {
            let r = lighting.shade_f64(p.position.as_dvec3(), p.normal.as_dvec3(), p.back_facing, &p.surface);
            let c = lighting.shade(p.position, p.normal, p.back_facing, &p.surface);
            let (ec, eg) = (error(&c, &r), error(g, &r));
            if !finite(g) || eg > TOLERANCE {
                failures.push(format!(
                    "{}: point {:?} n {:?} back {}: gpu {g:?} vs f64 {r:?} (err {eg:e})",
                    case.name, p.position, p.normal, p.back_facing
                ));
            }
            assert!(ec <= TOLERANCE, "{}: the CPU f32 path itself misses the tolerance: {ec:e}", case.name);
            cpu_worst = cpu_worst.max(ec);
            gpu_worst = gpu_worst.max(eg);
        }
        match worst.iter_mut().find(|w| w.0 == case.name) {
            Some(w) => (w.1, w.2) = (w.1.max(cpu_worst), w.2.max(gpu_worst)),
            None => worst.push((case.name, cpu_worst, gpu_worst)),
        }
    }
    eprintln!("{:<32} {:>12} {:>12}", "case", "cpu f32 err", "wgsl err");
    for (name, c, g) in &worst {
        eprintln!("{name:<32} {c:>12.3e} {g:>12.3e}");
    }
    assert!(
        failures.is_empty(),
        "{} GPU results miss the tolerance {TOLERANCE:e}:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// |x − ref| / (rel·|ref| + abs·scale), lighting-math's tolerance ratio (≤ 1 passes).
fn ratio(x: f64, r: f64, scale: f64, tol: lighting_math_cases::Tol) -> f64 {
    let e = if x.is_finite() { (x - r).abs() } else { f64::INFINITY };
    let bound = tol.rel * r.abs() + tol.abs * scale;
    if e == 0.0 {
        0.0
    } else if bound > 0.0 {
        e / bound
    } else {
        f64::INFINITY
    }
}

#[test]
fn lighting_math_hard_cases_within_their_tolerances() {
    use lighting_math_cases::{cases, comps, reference};
    let Some(mut gpu) = common::gpu("lighting-math hard cases") else { return };
    let all = cases::all();
    assert!(all.len() > 20, "lighting-math's hard cases were not found");
    let mut failures = Vec::new();
    eprintln!("{:<40} {:>10} {:>10}  (tolerance ratio, <= 1 passes)", "lighting-math case", "cpu f32", "wgsl");
    for case in &all {
        let l = &case.lighting;
        let points: Vec<ShadeInput> = case
            .points
            .iter()
            .map(|p| ShadeInput { position: p.position, normal: p.normal, back_facing: p.back, surface: case.surface })
            .collect();
        let got = gpu.shade_points(l.lights(), l.options(), l.eye(), &points).expect("shade_points");
        let refs = reference(case);
        let scale = refs.iter().flat_map(comps).map(|c| c.max_element()).fold(0.0f64, f64::max).max(f64::MIN_POSITIVE);
        let (mut cpu_worst, mut gpu_worst) = (0.0f64, 0.0f64);
        for ((p, g), r) in case.points.iter().zip(&got).zip(&refs) {
            let c = l.shade(p.position, p.normal, p.back, &case.surface);
            for (k, rv) in comps(r).iter().enumerate() {
                for ch in 0..3 {
                    cpu_worst = cpu_worst.max(ratio(terms_f64(&c)[k][ch], rv[ch], scale, case.tol));
                    gpu_worst = gpu_worst.max(ratio(terms_f64(g)[k][ch], rv[ch], scale, case.tol));
                }
            }
            if !finite(g) {
                failures.push(format!("{}: non-finite GPU result {g:?}", case.name));
            }
        }
        eprintln!("{:<40} {cpu_worst:>10.3} {gpu_worst:>10.3}", case.name);
        if gpu_worst > 1.0 {
            failures.push(format!("{}: GPU at {gpu_worst:.3} of the tolerance {:?}", case.name, case.tol));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
