//! Shared by the integration tests: the hard cases, and the measurement of the `f32` scalar and
//! batch paths against the `f64` reference.
#![allow(dead_code)] // each test binary uses a different part of this module

pub mod cases;

use glam::{DVec3, Vec3};
use lighting_math::{BatchInput, Lighting, SimdLevel, Surface, TermsF64};

/// One shaded point: position, normal (as given, any length), back-facing flag.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    pub position: Vec3,
    pub normal: Vec3,
    pub back: bool,
}

impl Point {
    pub fn new(position: Vec3, normal: Vec3) -> Point {
        Point { position, normal, back: false }
    }
}

/// A tolerance: `|x − reference| ≤ rel·|reference| + abs·scale`, where `scale` is the case's
/// colour scale (the largest reference term component over its points).
#[derive(Clone, Copy, Debug)]
pub struct Tol {
    pub rel: f64,
    pub abs: f64,
}

/// A hard case: lights, options and eye, a surface and the points to shade.
pub struct Case {
    pub name: String,
    pub lighting: Lighting,
    pub surface: Surface,
    pub points: Vec<Point>,
    pub tol: Tol,
}

/// The largest errors of one path against the reference.
#[derive(Clone, Copy, Debug, Default)]
pub struct Err {
    /// Largest |x − ref|.
    pub abs: f64,
    /// Largest |x − ref| / scale.
    pub abs_scaled: f64,
    /// Largest |x − ref| / |ref| over components with |ref| ≥ 10⁻³·scale.
    pub rel: f64,
    /// Largest |x − ref| / (rel_tol·|ref| + abs_tol·scale): ≤ 1 passes.
    pub ratio: f64,
}

impl Err {
    fn add(&mut self, x: f64, r: f64, scale: f64, tol: Tol) {
        let e = if x.is_finite() { (x - r).abs() } else { f64::INFINITY };
        self.abs = self.abs.max(e);
        self.abs_scaled = self.abs_scaled.max(e / scale);
        if r.abs() >= 1e-3 * scale {
            self.rel = self.rel.max(e / r.abs());
        }
        let bound = tol.rel * r.abs() + tol.abs * scale;
        self.ratio = self.ratio.max(if e == 0.0 {
            0.0
        } else if bound > 0.0 {
            e / bound
        } else {
            f64::INFINITY
        });
    }
}

/// The errors of a case: the `f32` scalar path per term, and the batch at each level (summed colour).
#[derive(Clone, Debug)]
pub struct Measured {
    pub scale: f64,
    pub f32: Err,
    pub batch: Vec<(SimdLevel, Err)>,
    /// Every output of every path was finite.
    pub finite: bool,
}

/// The SIMD levels this machine can run, lowest first.
pub fn levels() -> Vec<SimdLevel> {
    let best = SimdLevel::best_available();
    // CI names the level its CPU has: a test there must not pass by skipping it.
    if let Ok(v) = std::env::var("KAPPA_REQUIRE_SIMD") {
        let want = SimdLevel::parse(&v).unwrap_or_else(|| panic!("KAPPA_REQUIRE_SIMD={v}: expected avx2 or avx512"));
        assert!(best.lanes() >= want.lanes(), "KAPPA_REQUIRE_SIMD={v}, but this CPU runs at most {}", best.name());
    }
    [SimdLevel::Scalar, SimdLevel::Avx2, SimdLevel::Avx512].into_iter().filter(|l| l.lanes() <= best.lanes()).collect()
}

pub fn d(v: Vec3) -> DVec3 {
    v.as_dvec3()
}

pub fn comps(t: &TermsF64) -> [DVec3; 4] {
    [t.ambient, t.diffuse, t.specular, t.emissive]
}

/// The reference at every point of a case.
pub fn reference(case: &Case) -> Vec<TermsF64> {
    case.points.iter().map(|p| case.lighting.shade_f64(d(p.position), d(p.normal), p.back, &case.surface)).collect()
}

/// Shades `points` with the batch entry point at `level`; returns the summed colours.
pub fn batch(lighting: &Lighting, level: SimdLevel, points: &[Point], surface: &Surface) -> Vec<Vec3> {
    batch_of(lighting, None, level, points, surface)
}

/// [`batch`] with only the lights `keep` lists (`Lighting::shade_batch_subset`), or all.
pub fn batch_of(
    lighting: &Lighting,
    keep: Option<&[u32]>,
    level: SimdLevel,
    points: &[Point],
    surface: &Surface,
) -> Vec<Vec3> {
    let col = |f: &dyn Fn(&Point) -> f32| points.iter().map(f).collect::<Vec<f32>>();
    let (px, py, pz) = (col(&|p| p.position.x), col(&|p| p.position.y), col(&|p| p.position.z));
    let (nx, ny, nz) = (col(&|p| p.normal.x), col(&|p| p.normal.y), col(&|p| p.normal.z));
    let back: Vec<bool> = points.iter().map(|p| p.back).collect();
    let input = BatchInput {
        position: [&px, &py, &pz],
        normal: [&nx, &ny, &nz],
        back_facing: &back,
        tint: None,
        ambient_tint: None,
        emissive_tint: None,
    };
    let (mut r, mut g, mut b) = (vec![0.0; points.len()], vec![0.0; points.len()], vec![0.0; points.len()]);
    let out = [&mut r[..], &mut g[..], &mut b[..]];
    match keep {
        None => lighting.shade_batch(level, &input, surface, out),
        Some(keep) => lighting.shade_batch_subset(level, keep, &input, surface, out),
    }
    .expect("equal lengths");
    (0..points.len()).map(|i| Vec3::new(r[i], g[i], b[i])).collect()
}

/// Measures the `f32` and batch paths of `case` against the `f64` reference.
pub fn measure(case: &Case) -> Measured {
    let refs = reference(case);
    let mut finite = refs.iter().all(|t| comps(t).iter().all(|c| c.is_finite()));
    let scale = refs.iter().flat_map(comps).map(|c| c.max_element()).fold(0.0f64, f64::max).max(f64::MIN_POSITIVE);
    let mut f32e = Err::default();
    for (p, r) in case.points.iter().zip(&refs) {
        let t = case.lighting.shade(p.position, p.normal, p.back, &case.surface);
        let got = [t.ambient, t.diffuse, t.specular, t.emissive];
        for (g, r) in got.iter().zip(comps(r)) {
            finite &= g.is_finite();
            for k in 0..3 {
                f32e.add(g[k] as f64, r[k], scale, case.tol);
            }
        }
    }
    let terms = case.lighting.options().terms;
    let mut batch_errs = Vec::new();
    for level in levels() {
        let mut e = Err::default();
        for (c, r) in batch(&case.lighting, level, &case.points, &case.surface).iter().zip(&refs) {
            finite &= c.is_finite();
            let r = r.sum_of(terms);
            for k in 0..3 {
                e.add(c[k] as f64, r[k], scale, case.tol);
            }
        }
        batch_errs.push((level, e));
    }
    Measured { scale, f32: f32e, batch: batch_errs, finite }
}

/// Asserts that `case` is finite everywhere and within its tolerance on every path.
pub fn check(case: &Case) -> Measured {
    let m = measure(case);
    assert!(m.finite, "{}: a non-finite output", case.name);
    assert!(m.f32.ratio <= 1.0, "{}: f32 path outside tolerance {:?}: {:?}", case.name, case.tol, m.f32);
    for (level, e) in &m.batch {
        assert!(e.ratio <= 1.0, "{}: batch {} outside tolerance {:?}: {:?}", case.name, level.name(), case.tol, e);
    }
    m
}

/// A small deterministic generator (no dependency, reproducible across runs).
pub struct Lcg(pub u64);

impl Lcg {
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f64() as f32
    }
    pub fn vec(&mut self, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
    pub fn unit(&mut self) -> Vec3 {
        loop {
            let v = self.vec(-1.0, 1.0);
            if v.length_squared() > 0.01 && v.length_squared() <= 1.0 {
                return v.normalize();
            }
        }
    }
}
