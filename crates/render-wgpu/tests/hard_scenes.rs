//! Numerical stability, end to end: scenes built on lighting-math's hard cases, rendered by
//! raster-cpu's fast path, by its f64 reference and by render-wgpu.
//!
//! Every frame is checked three ways:
//! 1. raster-cpu (`Renderer::render`): the linear f32 buffer and the depth are finite (depth in
//!    [0, 1]), and the image matches `raster_cpu::render_reference` (f64 interpolation and f64
//!    lighting) within [`FAST`]: at most 1/255 per sRGB channel on all but 0.1 % of the pixels;
//! 2. render-wgpu: the same finiteness checks on its f32 buffer, and agreement with raster-cpu
//!    within [`PARITY`] (parity.rs's: 99.5 % of the pixels within 2/255 per channel);
//! 3. a check of the case's own that it exercises what it claims (a closed form at the pixel
//!    centres, or a twin frame that must match or must differ).
//!
//! Cases (one test each):
//! - a light touching the surface: a point light at a sphere vertex (d = 0, 1/d² falloff) and
//!   one lying in the floor's plane (N·L = 0 exactly);
//! - L = −E exactly (a directional light towards an infinite viewer, inward normals), Blinn and
//!   Phong, σ = 32 and 0;
//! - grazing light, N·L = 10⁻³ (directional, from above and from below) and a point light
//!   10⁻³ above the floor;
//! - σ = 0 (0⁰ = 1 wherever N·L > 0) and σ = 10⁶ (a one-pixel highlight at a mirror point);
//! - smooth cones with inner == outer (30°, and 0° which lights nothing);
//! - zero and non-finite vertex normals (0, NaN, ±∞, f32::MAX) in a mesh;
//! - normals that cancel when interpolated (a checkerboard of ±Y vertex normals);
//! - zero-area triangles (repeated vertices, collinear on screen) in every shading mode;
//! - the same scene at 10⁻⁶, 1 and 10⁶ scale;
//! - 10,000 lights (random ones, and 10,000 copies of one light at 1/10,000 of its intensity);
//! - near = 10⁻⁴ with far = 10⁶;
//! - a mesh of 10 million triangles (memory proportional to the mesh on raster-cpu).
//!
//! Other bounds: a light lying in the floor's plane adds at most [`IN_PLANE`] (10⁻⁵) to the
//! floor; the closed forms hold to 1/255 plus 1 % of the term (grazing), 10⁻³ (cone, away
//! from its edge) or 10⁻⁴ (cancelling normals); raster-cpu's peak allocation for the 10M-triangle
//! mesh is at most [`MESH_MEMORY_FACTOR`] (2) times the mesh's bytes plus the image's.
//! render-wgpu draws that mesh in parts where its buffers exceed the device's storage-binding
//! limit (on lavapipe, 128 MiB: the 180.6 MB vertex buffer becomes two parts), and must agree.
//!
//! The GPU half is skipped (with the reason printed) when no adapter exists, and fails
//! instead with `KAPPA_REQUIRE_GPU=1`; the CPU half always runs. The tests take one lock, so
//! they run one at a time: they share one GPU renderer, and the counting allocator's peak is
//! the 10M-triangle render's own.

mod common;

use common::meshes::{cube, plane, sphere};
use glam::{DVec3, DVec4, Mat4, Vec3};
use lighting_math::{Attenuation, Cone, Light, LightingOptions, Specular, Viewer};
use material::{Camera, Draw, Encoding, Extras, Frame, Material, Mesh, Output, Rendered, ShadingMode};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

const WIDTH: u32 = 96;
const HEIGHT: u32 = 72;

/// A pixel matches when each of its 8-bit channels is within `channel` of the other image's;
/// at least `share` of the pixels must match.
#[derive(Clone, Copy, Debug)]
struct Tolerance {
    channel: u8,
    share: f64,
}

/// raster-cpu's fast path against its f64 reference: at most 1/255 per sRGB channel on all
/// but 0.1 % of the pixels (raster-cpu's own accuracy bound, `tests/accuracy.rs`). The healthy
/// cases here show at most 1/255 everywhere (an 8-bit rounding boundary crossed); the 0.1 %
/// leaves room for the pixel or two whose normal or cone factor is ill-conditioned (see the
/// cancelling-normals case), not for a wrong term.
const FAST: Tolerance = Tolerance { channel: 1, share: 0.999 };

/// render-wgpu against raster-cpu: parity.rs's tolerance (99.5 % of the pixels within 2/255
/// per channel); the 0.5 % holds the silhouette pixels where the two rasterizers' sub-pixel
/// precision differs.
const PARITY: Tolerance = Tolerance { channel: 2, share: 0.995 };

// ---------------------------------------------------------------------------------------------
// A counting global allocator: bytes live now, and the peak since the last reset.

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: forwards to the system allocator unchanged; only counts the bytes.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: the caller upholds `alloc`'s contract, passed on as is.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as for `alloc`.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: as for `alloc`; `ptr` came from this allocator with `layout`.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
            grew(new_size);
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Runs `f` and returns its result with the peak of the bytes it allocated on top of what was
/// live before (every thread counts, rayon's workers included; the tests run one at a time).
fn peak_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = LIVE.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let out = f();
    (out, PEAK.load(Ordering::Relaxed).saturating_sub(before))
}

// ---------------------------------------------------------------------------------------------
// One test at a time, sharing one GPU renderer.

struct Shared {
    /// `None` until asked for; then `Some(None)` where there is no adapter.
    gpu: Option<Option<render_wgpu::Renderer>>,
}

static SHARED: Mutex<Shared> = Mutex::new(Shared { gpu: None });

fn serial() -> MutexGuard<'static, Shared> {
    SHARED.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl Shared {
    /// The GPU renderer, or `None` (reason printed) without an adapter; panics then instead
    /// with `KAPPA_REQUIRE_GPU=1` (see `common::gpu`).
    fn gpu(&mut self) -> Option<&mut render_wgpu::Renderer> {
        if self.gpu.is_none() {
            self.gpu = Some(common::gpu("hard_scenes"));
        }
        self.gpu.as_mut().and_then(Option::as_mut)
    }
}

// ---------------------------------------------------------------------------------------------
// Frames.

fn material(ambient: f32, diffuse: Vec3, specular: f32, shininess: f32) -> Material {
    let emissive = Vec3::new(0.01, 0.015, 0.02);
    Material::new(diffuse * ambient, diffuse, Vec3::splat(specular), emissive, shininess).unwrap()
}

fn draw(mesh: &Arc<Mesh>, transform: Mat4, material: Material, shading: ShadingMode) -> Draw {
    Draw { mesh: mesh.clone(), transform, material, shading, textures: material::Textures::NONE }
}

fn frame(eye: Vec3, target: Vec3, lights: Vec<Light>, draws: Vec<Draw>) -> Frame {
    Frame {
        camera: Camera { eye, target, ..Camera::default() },
        output: Output {
            width: WIDTH,
            height: HEIGHT,
            background: Vec3::new(0.002, 0.003, 0.005),
            encoding: Encoding::Srgb,
            extras: Extras::ALL,
        },
        lighting: LightingOptions::default(),
        cull_back_faces: false,
        lights,
        draws,
        origin: Default::default(),
    }
}

fn sky() -> Light {
    Light::ambient(Vec3::new(0.6, 0.7, 0.8), 0.3)
}

// ---------------------------------------------------------------------------------------------
// Comparing images.

/// Per pixel, the largest difference of its RGB channels (8-bit).
fn pixel_diffs(a: &Rendered, b: &Rendered) -> Vec<u8> {
    a.rgba8
        .chunks_exact(4)
        .zip(b.rgba8.chunks_exact(4))
        .map(|(x, y)| (0..3).map(|c| x[c].abs_diff(y[c])).max().unwrap_or(0))
        .collect()
}

struct Agreement {
    max: u8,
    within: f64,
}

fn agreement(a: &Rendered, b: &Rendered, tol: Tolerance) -> Agreement {
    assert_eq!((a.width, a.height, a.rgba8.len()), (b.width, b.height, b.rgba8.len()), "image sizes");
    let d = pixel_diffs(a, b);
    let within = d.iter().filter(|x| **x <= tol.channel).count() as f64 / d.len().max(1) as f64;
    Agreement { max: d.iter().copied().max().unwrap_or(0), within }
}

/// Where the pixels differ by more than `tol.channel`: the first few, with their values.
fn worst_pixels(a: &Rendered, b: &Rendered, tol: Tolerance) -> String {
    let d = pixel_diffs(a, b);
    let mut bad: Vec<usize> = (0..d.len()).filter(|&i| d[i] > tol.channel).collect();
    bad.sort_by_key(|&i| std::cmp::Reverse(d[i]));
    let px = |r: &Rendered, i: usize| (r.rgba8[i * 4..i * 4 + 3].to_vec(), r.linear.get(i).copied());
    let w = a.width as usize;
    let list: Vec<String> =
        bad.iter().take(6).map(|&i| format!("({}, {}): {:?} vs {:?}", i % w, i / w, px(a, i), px(b, i))).collect();
    format!("{} pixels, worst: {}", bad.len(), list.join("; "))
}

fn check_agreement(case: &str, what: &str, a: &Rendered, b: &Rendered, tol: Tolerance) -> Agreement {
    let g = agreement(a, b, tol);
    if !what.contains("reference") && !what.starts_with("render-wgpu vs raster-cpu") {
        common::say(&format!("{case}: {what}: max {}/255, {:.3} % within {}", g.max, g.within * 100.0, tol.channel));
    }
    assert!(
        g.within >= tol.share,
        "{case}: {what}: {:.3} % of pixels within {}/255 (need {:.1} %); {}",
        g.within * 100.0,
        tol.channel,
        tol.share * 100.0,
        worst_pixels(a, b, tol)
    );
    g
}

/// No NaN or ∞ in the linear buffer, depth finite and in [0, 1].
fn assert_finite(case: &str, backend: &str, img: &Rendered) {
    let n = (img.width * img.height) as usize;
    assert_eq!((img.linear.len(), img.depth.len()), (n, n), "{case}: {backend}: extras missing");
    if let Some(i) = img.linear.iter().position(|c| !c.iter().all(|v| v.is_finite())) {
        let w = img.width as usize;
        panic!("{case}: {backend}: pixel ({}, {}) is not finite: {:?}", i % w, i / w, img.linear[i]);
    }
    if let Some(i) = img.depth.iter().position(|d| !(d.is_finite() && (0.0..=1.0).contains(d))) {
        panic!("{case}: {backend}: depth {} at pixel {i} is not in [0, 1]", img.depth[i]);
    }
}

fn covered(img: &Rendered) -> usize {
    img.depth.iter().filter(|d| **d < 1.0).count()
}

/// A frame through both backends, checked for finiteness and agreement.
struct Renders {
    fast: Rendered,
    reference: Rendered,
    gpu: Option<Rendered>,
}

fn render_cpu(case: &str, frame: &Frame) -> (Rendered, Rendered, Agreement) {
    let fast = raster_cpu::Renderer::new().render(frame).unwrap_or_else(|e| panic!("{case}: raster-cpu: {e}"));
    assert_finite(case, "raster-cpu", &fast);
    let reference = raster_cpu::render_reference(frame).unwrap_or_else(|e| panic!("{case}: reference: {e}"));
    assert_finite(case, "reference", &reference);
    assert!(covered(&fast) > 0, "{case}: nothing drawn");
    let g = check_agreement(case, "raster-cpu vs f64 reference", &fast, &reference, FAST);
    (fast, reference, g)
}

fn render_gpu(shared: &mut Shared, case: &str, frame: &Frame, fast: &Rendered) -> Option<Rendered> {
    let gpu = shared.gpu()?;
    let img = gpu.render(frame).unwrap_or_else(|e| panic!("{case}: render-wgpu: {e}"));
    assert_finite(case, "render-wgpu", &img);
    let g = check_agreement(case, "render-wgpu vs raster-cpu", &img, fast, PARITY);
    common::say(&format!(
        "{case:<44} gpu-vs-cpu: max {:>3}/255, {:>7.3} % within {}",
        g.max,
        g.within * 100.0,
        PARITY.channel
    ));
    Some(img)
}

/// Renders `frame` on both backends (the GPU's half skipped without an adapter), checked for
/// finiteness, raster-cpu against its reference within [`FAST`] and the GPU against raster-cpu
/// within [`PARITY`] (no case here needs a looser one).
fn render(shared: &mut Shared, case: &str, frame: &Frame) -> Renders {
    let (fast, reference, g) = render_cpu(case, frame);
    common::say(&format!(
        "{case:<44} cpu-vs-f64: max {:>3}/255, {:>7.3} % within {}",
        g.max,
        g.within * 100.0,
        FAST.channel
    ));
    let gpu = render_gpu(shared, case, frame, &fast);
    Renders { fast, reference, gpu }
}

impl Renders {
    /// The renders that hold the case's claim: raster-cpu, its reference and (if any) the GPU's.
    fn all(&self) -> Vec<(&'static str, &Rendered)> {
        let mut v = vec![("raster-cpu", &self.fast), ("reference", &self.reference)];
        v.extend(self.gpu.as_ref().map(|g| ("render-wgpu", g)));
        v
    }
}

// ---------------------------------------------------------------------------------------------
// Closed forms at pixel centres.

/// Where the ray through pixel (x, y)'s centre meets the plane where coordinate `axis` (0, 1, 2
/// for x, y, z) equals `value`, in f64 (from the camera's f32 matrix).
fn hit(frame: &Frame, x: u32, y: u32, axis: usize, value: f64) -> Option<DVec3> {
    let inv = frame.camera.view_projection(frame.output.aspect()).as_dmat4().inverse();
    let ndc = |v: u32, n: u32| (v as f64 + 0.5) / n as f64 * 2.0 - 1.0;
    let (nx, ny) = (ndc(x, frame.output.width), -ndc(y, frame.output.height));
    let unproject = |depth: f64| {
        let p = inv * DVec4::new(nx, ny, depth, 1.0);
        p.truncate() / p.w
    };
    let (a, b) = (unproject(0.0), unproject(0.5));
    let t = (value - a[axis]) / (b[axis] - a[axis]);
    (t.is_finite() && t > 0.0).then(|| a + (b - a) * t)
}

/// Where the ray through pixel (x, y) meets the plane y = `height`.
fn hit_plane(frame: &Frame, x: u32, y: u32, height: f64) -> Option<DVec3> {
    hit(frame, x, y, 1, height)
}

fn lum(c: [f32; 3]) -> f32 {
    c[0].max(c[1]).max(c[2])
}

fn near(a: [f32; 3], b: DVec3, abs: f64) -> bool {
    (0..3).all(|c| (a[c] as f64 - b[c]).abs() <= abs)
}

/// The ambient and emissive part of a material's colour: a pixel of it is never darker.
fn floor_of(m: &Material, ambient_light: DVec3) -> DVec3 {
    m.emissive().as_dvec3() + m.ambient().as_dvec3() * ambient_light
}

fn sky_ambient() -> DVec3 {
    DVec3::new(0.6, 0.7, 0.8) * 0.3
}

// ---------------------------------------------------------------------------------------------
// The cases.

/// A point light at a sphere vertex (d = 0 there: L is taken as N, 1/d² clamped) and one lying
/// in the floor's plane (N·L = 0 exactly on the floor).
#[test]
fn a_light_touching_the_surface() {
    let mut shared = serial();
    let ball = Arc::new(sphere(1.0, 32, 16));
    // The vertex at θ = 45° facing the camera (ring 4, segment 8 of 32).
    let at = ball.positions[1 + 3 * 32 + 8];
    assert!(at.z > 0.6, "{at}");
    let touching = Light::point(at, Vec3::ONE, 0.05).with_attenuation(Attenuation::Classic {
        constant: 0.0,
        linear: 0.0,
        quadratic: 1.0,
    });
    let in_floor = Light::point(Vec3::new(1.5, -1.0, 1.0), Vec3::new(1.0, 0.8, 0.6), 2.0);
    let floor = Arc::new(plane(6.0, 6));
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.5, 32.0);
    for mode in [ShadingMode::Phong, ShadingMode::Gouraud] {
        let f = frame(
            Vec3::new(0.5, 1.0, 4.0),
            Vec3::new(0.0, 0.0, 0.0),
            vec![touching, in_floor, sky()],
            vec![draw(&ball, Mat4::IDENTITY, m, mode), draw(&floor, Mat4::from_translation(Vec3::NEG_Y), m, mode)],
        );
        let case = format!("light touching, {}", mode.name());
        let r = render(&mut shared, &case, &f);
        // The light's own pixel is saturated (1/d² with d below a pixel's size), and finite.
        let p = f.camera.view_projection(f.output.aspect()).project_point3(at);
        let (x, y) = (((p.x + 1.0) * 0.5 * WIDTH as f32) as usize, ((1.0 - p.y) * 0.5 * HEIGHT as f32) as usize);
        for (backend, img) in r.all() {
            let c = img.linear[y * WIDTH as usize + x];
            assert!(lum(c) > 1.0, "{case}: {backend}: the pixel ({x}, {y}) at the light is {c:?}");
        }
        check_floor_light_adds_nothing(&mut shared, &case, &f);
    }
}

/// The floor alone, with and without the light lying in its plane: the same image.
fn check_floor_light_adds_nothing(shared: &mut Shared, case: &str, f: &Frame) {
    let mut with = f.clone();
    with.draws.remove(0);
    let mut without = with.clone();
    without.lights.remove(1);
    let a = raster_cpu::Renderer::new().render(&with).unwrap();
    assert!(covered(&a) > a.depth.len() / 4, "{case}: the floor covers too little");
    let mut pairs = vec![
        ("raster-cpu", a, raster_cpu::Renderer::new().render(&without).unwrap()),
        ("reference", raster_cpu::render_reference(&with).unwrap(), raster_cpu::render_reference(&without).unwrap()),
    ];
    if let Some(gpu) = shared.gpu() {
        pairs.push(("render-wgpu", gpu.render(&with).unwrap(), gpu.render(&without).unwrap()));
    }
    for (backend, a, b) in pairs {
        let most = max_linear_difference(&a, &b);
        common::say(&format!("{case}: {backend}: the in-plane light adds at most {most:e}"));
        assert!(most <= IN_PLANE, "{case}: {backend}: a light in the floor's plane adds up to {most} to the floor");
    }
}

/// What a light lying in the floor's plane may add to the floor: its N·L is 0 exactly at the
/// floor's vertices, but an interpolated position may sit an f32 ulp (10⁻⁷) off the plane;
/// l_d·m_d·10⁻⁷·(a few) stays below this, a mishandled N·L = 0 (or d = 0) would not.
const IN_PLANE: f32 = 1e-5;

fn max_linear_difference(a: &Rendered, b: &Rendered) -> f32 {
    a.linear.iter().zip(&b.linear).flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs())).fold(0.0, f32::max)
}

/// L = −E exactly at every pixel: a directional light travelling towards an infinite viewer,
/// seen on a sphere whose normals point inwards (so N·L > 0). Blinn's H is undefined: s = 0.
#[test]
fn light_opposite_the_eye() {
    let mut shared = serial();
    let mut inward = sphere(1.0, 32, 16);
    inward.normals.iter_mut().for_each(|n| *n = -*n);
    let inward = Arc::new(inward);
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.6, 32.0);
    for (specular, sigma) in [(Specular::Blinn, 32.0), (Specular::Phong, 32.0), (Specular::Blinn, 0.0)] {
        let m = m.with_shininess(sigma).unwrap();
        let light = Light::directional(Vec3::Z, Vec3::new(1.0, 0.9, 0.8), 1.0);
        let mut f = frame(
            Vec3::new(0.0, 0.0, 5.0),
            Vec3::ZERO,
            vec![light, sky()],
            vec![draw(&inward, Mat4::IDENTITY, m, ShadingMode::Phong)],
        );
        f.lighting = LightingOptions { specular, viewer: Viewer::Infinite, ..LightingOptions::default() };
        let case = format!("L = -E, {specular:?}, sigma {sigma}");
        let r = render(&mut shared, &case, &f);
        // The centre: N = L, so the diffuse term is m_d ⊗ l_d (N·L ≈ 1).
        let lit = floor_of(&m, sky_ambient()) + m.diffuse().as_dvec3() * DVec3::new(1.0, 0.9, 0.8);
        let spec = if specular == Specular::Blinn && sigma == 0.0 {
            m.specular().as_dvec3() * DVec3::new(1.0, 0.9, 0.8)
        } else {
            DVec3::ZERO
        };
        for (backend, img) in r.all() {
            let c = img.linear[(HEIGHT / 2 * WIDTH + WIDTH / 2) as usize];
            assert!(near(c, lit + spec, 2e-3), "{case}: {backend}: centre {c:?}, closed form {:?}", lit + spec);
        }
        if specular == Specular::Blinn && sigma > 0.0 {
            let mut dull = f.clone();
            dull.draws[0].material = m.with_specular(Vec3::ZERO).unwrap();
            let d = raster_cpu::Renderer::new().render(&dull).unwrap();
            assert_eq!(d.linear, r.fast.linear, "{case}: H undefined must give s = 0 (raster-cpu)");
        }
    }
}

/// Grazing light on the floor (N = +Y exactly): a directional light 10⁻³ rad above the horizon
/// (N·L = sin 10⁻³ at every pixel), the same from below (N·L < 0: ambient only), and a point
/// light 10⁻³ above the floor (N·L from ≈ 1 at its foot to 10⁻³/d).
#[test]
fn grazing_light() {
    let mut shared = serial();
    let floor = Arc::new(plane(4.0, 8));
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.0, 16.0);
    let eps = 1e-3f64;
    let cases = [
        (
            "grazing from above",
            Light::directional(Vec3::new(-(eps.cos() as f32), -(eps.sin() as f32), 0.0), Vec3::ONE, 400.0),
        ),
        (
            "grazing from below",
            Light::directional(Vec3::new(-(eps.cos() as f32), eps.sin() as f32, 0.0), Vec3::ONE, 400.0),
        ),
        ("point 1e-3 above", Light::point(Vec3::new(0.3, 1e-3, 0.2), Vec3::ONE, 50.0)),
    ];
    for (name, light) in cases {
        for mode in [ShadingMode::Phong, ShadingMode::Gouraud] {
            let f = frame(
                Vec3::new(0.0, 2.5, 4.0),
                Vec3::ZERO,
                vec![light, sky()],
                vec![draw(&floor, Mat4::IDENTITY, m, mode)],
            );
            let case = format!("{name}, {}", mode.name());
            let r = render(&mut shared, &case, &f);
            if mode == ShadingMode::Phong || name != "point 1e-3 above" {
                check_grazing_closed_form(&case, &f, &light, &m, &r);
            }
        }
    }
}

/// The diffuse term at the floor point `p` (N = +Y), in f64.
fn floor_diffuse(light: &Light, m: &Material, p: DVec3) -> DVec3 {
    let l = match light.kind {
        lighting_math::LightKind::Directional { direction } => -direction.as_dvec3().normalize(),
        lighting_math::LightKind::Point { position, .. } => (position.as_dvec3() - p).normalize(),
        _ => unreachable!("the grazing lights are directional or point lights without falloff"),
    };
    m.diffuse().as_dvec3() * light.diffuse.as_dvec3() * l.y.max(0.0)
}

fn check_grazing_closed_form(case: &str, f: &Frame, light: &Light, m: &Material, r: &Renders) {
    let base = floor_of(m, sky_ambient());
    let mut lit = 0;
    for (backend, img) in r.all() {
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let i = (y * WIDTH + x) as usize;
                let Some(p) = hit_plane(f, x, y, 0.0).filter(|_| img.depth[i] < 1.0) else { continue };
                let expect = base + floor_diffuse(light, m, p);
                // 1 % of the diffuse term plus 1/255: the pixel's position is interpolated.
                let tol = 0.01 * (expect - base).max_element() + 1.0 / 255.0;
                let c = img.linear[i];
                assert!(near(c, expect, tol), "{case}: {backend}: ({x}, {y}) is {c:?}, closed form {expect:?}");
                lit += usize::from(lum(c) as f64 > base.max_element() + 0.05);
            }
        }
    }
    let from_below = case.contains("below");
    assert_eq!(lit == 0, from_below, "{case}: {lit} pixels lit above the ambient floor");
}

/// σ = 0: s⁰ = 1 wherever N·L > 0, so the specular term is exactly m_s ⊗ l_s on the lit side
/// and 0 on the other (Phong shading, both reflection models).
#[test]
fn shininess_zero() {
    let mut shared = serial();
    let ball = Arc::new(sphere(1.0, 48, 24));
    let light = Light::point(Vec3::new(3.0, 1.0, 0.5), Vec3::new(1.0, 0.9, 0.8), 1.0);
    for specular in [Specular::Blinn, Specular::Phong] {
        let m = material(0.3, Vec3::new(0.5, 0.4, 0.3), 0.4, 0.0);
        let mut f = frame(
            Vec3::new(0.0, 0.5, 4.0),
            Vec3::ZERO,
            vec![light, sky()],
            vec![draw(&ball, Mat4::IDENTITY, m, ShadingMode::Phong)],
        );
        f.lighting.specular = specular;
        let case = format!("sigma = 0, {specular:?}");
        let r = render(&mut shared, &case, &f);
        let mut dull = f.clone();
        dull.draws[0].material = m.with_specular(Vec3::ZERO).unwrap();
        let d = raster_cpu::Renderer::new().render(&dull).unwrap();
        let s = m.specular().as_dvec3() * light.specular.as_dvec3();
        let (mut on, mut off) = (0, 0);
        for (i, (a, b)) in r.fast.linear.iter().zip(&d.linear).enumerate().filter(|(i, _)| r.fast.depth[*i] < 1.0) {
            let diff = DVec3::from_array([0, 1, 2].map(|c| (a[c] - b[c]) as f64));
            let is_on = (diff - s).abs().max_element() < 1e-5;
            assert!(is_on || diff.abs().max_element() < 1e-6, "{case}: pixel {i}: specular {diff}, not 0 or {s}");
            (on, off) = if is_on { (on + 1, off) } else { (on, off + 1) };
        }
        assert!(on > 500 && off > 300, "{case}: {on} pixels with the specular term, {off} without");
    }
}

/// σ = 10⁶ on the floor (N = +Y, local viewer): the light is placed at the mirror image of the
/// eye through pixel (48, 36)'s floor point, so that H = N there; the highlight (1/√σ = 10⁻³
/// rad wide) covers that pixel and at most a few around it.
#[test]
fn shininess_one_million() {
    let mut shared = serial();
    let floor = Arc::new(plane(4.0, 4));
    let m = Material::new(Vec3::ZERO, Vec3::ZERO, Vec3::splat(0.9), Vec3::splat(0.01), 1e6).unwrap();
    let eye = Vec3::new(0.0, 3.0, 4.0);
    for specular in [Specular::Blinn, Specular::Phong] {
        let mut f = frame(eye, Vec3::ZERO, vec![], vec![draw(&floor, Mat4::IDENTITY, m, ShadingMode::Phong)]);
        f.lighting.specular = specular;
        let p = hit_plane(&f, 48, 36, 0.0).unwrap();
        let e = (eye.as_dvec3() - p).normalize();
        let mirror = DVec3::new(-e.x, e.y, -e.z);
        f.lights.push(Light::point((p + mirror * 3.0).as_vec3(), Vec3::ONE, 1.0));
        let case = format!("sigma = 1e6, {specular:?}");
        let r = render(&mut shared, &case, &f);
        for (backend, img) in r.all() {
            let bright: Vec<usize> = (0..img.linear.len()).filter(|&i| lum(img.linear[i]) > 0.02).collect();
            let centre = (36 * WIDTH + 48) as usize;
            assert!(lum(img.linear[centre]) > 0.5, "{case}: {backend}: the mirror pixel is {:?}", img.linear[centre]);
            assert!(bright.len() <= 9, "{case}: {backend}: the highlight covers {} pixels: {bright:?}", bright.len());
        }
    }
}

/// Smooth cones with inner == outer: 30° (a ramp 0.001 wide in cos θ: a hard edge) and 0°
/// (lights nothing), on the floor; the diffuse term against its closed form at each pixel.
#[test]
fn cones_with_inner_equal_to_outer() {
    let mut shared = serial();
    let floor = Arc::new(plane(8.0, 16));
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.0, 8.0);
    let wide = Light::spot(Vec3::new(-1.0, 3.0, 0.0), Vec3::NEG_Y, Vec3::ONE, 1.0)
        .with_cone(Cone::Smooth { inner_deg: 30.0, outer_deg: 30.0 });
    let none = Light::spot(Vec3::new(1.5, 3.0, 0.0), Vec3::NEG_Y, Vec3::ONE, 1.0)
        .with_cone(Cone::Smooth { inner_deg: 0.0, outer_deg: 0.0 });
    for mode in [ShadingMode::Phong, ShadingMode::Gouraud] {
        let f = frame(
            Vec3::new(0.0, 5.0, 5.0),
            Vec3::ZERO,
            vec![wide, none, sky()],
            vec![draw(&floor, Mat4::IDENTITY, m, mode)],
        );
        let case = format!("inner == outer cones, {}", mode.name());
        let r = render(&mut shared, &case, &f);
        if mode == ShadingMode::Phong {
            check_cone_closed_form(&case, &f, &m, &r);
        }
    }
}

/// The spot factor of the 30° cone at floor point `p`, and how far cos θ is from its edge.
fn cone_at(p: DVec3) -> (f64, f64) {
    let to_p = (p - DVec3::new(-1.0, 3.0, 0.0)).normalize();
    let cos = -to_p.y;
    let edge = 30f64.to_radians().cos();
    let t = ((cos - edge) / 0.001).clamp(0.0, 1.0);
    (t * t, cos - edge)
}

fn check_cone_closed_form(case: &str, f: &Frame, m: &Material, r: &Renders) {
    let base = floor_of(m, sky_ambient());
    for (backend, img) in r.all() {
        let (mut lit, mut edge) = (0, 0);
        for (x, y) in (0..HEIGHT).flat_map(|y| (0..WIDTH).map(move |x| (x, y))) {
            let i = (y * WIDTH + x) as usize;
            let Some(p) = hit_plane(f, x, y, 0.0).filter(|_| img.depth[i] < 1.0) else { continue };
            let (spot, off) = cone_at(p);
            if off.abs() < 0.002 {
                edge += 1; // the pixel's interpolated position decides on which side of the edge it lies
                continue;
            }
            let n_dot_l = (DVec3::new(-1.0, 3.0, 0.0) - p).normalize().y;
            let expect = base + m.diffuse().as_dvec3() * n_dot_l * spot;
            let c = img.linear[i];
            assert!(near(c, expect, 1e-3), "{case}: {backend}: ({x}, {y}) is {c:?}, closed form {expect:?}");
            lit += usize::from(spot > 0.0);
        }
        assert!(lit > 300, "{case}: {backend}: {lit} pixels inside the cone");
        assert!(edge < 60, "{case}: {backend}: {edge} pixels on the edge");
    }
}

/// Zero, NaN, ±∞ and f32::MAX vertex normals in a sphere: only the triangles touching them
/// change (ambient and emissive stay: nothing turns black), and nothing is NaN.
#[test]
fn zero_and_non_finite_normals() {
    let mut shared = serial();
    let clean = sphere(1.0, 24, 12);
    let bad_normals = [
        Vec3::ZERO,
        Vec3::NAN,
        Vec3::new(0.0, f32::INFINITY, 0.0),
        Vec3::new(f32::NEG_INFINITY, 1.0, 1.0),
        Vec3::new(f32::MAX, f32::MAX, 0.0),
    ];
    // Vertices on the side facing the camera, spread over the sphere.
    let targets: Vec<usize> = (0..clean.positions.len()).filter(|&i| clean.positions[i].z > 0.3).step_by(7).collect();
    let mut broken = clean.clone();
    for (k, &i) in targets.iter().enumerate() {
        broken.normals[i] = bad_normals[k % bad_normals.len()];
    }
    let touched = touching(&broken, &targets);
    let (clean, broken, touched) = (Arc::new(clean), Arc::new(broken), Arc::new(touched));
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.5, 24.0);
    let lights = vec![Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::ONE, 1.0), sky()];
    let scene = |mesh: &Arc<Mesh>| {
        let at = |x: f32| Mat4::from_translation(Vec3::new(x, 0.0, 0.0));
        let draws = vec![draw(mesh, at(-1.1), m, ShadingMode::Phong), draw(mesh, at(1.1), m, ShadingMode::Gouraud)];
        frame(Vec3::new(0.0, 0.5, 4.5), Vec3::ZERO, lights.clone(), draws)
    };
    let case = "zero and non-finite normals";
    let r = render(&mut shared, case, &scene(&broken));
    let clean = raster_cpu::Renderer::new().render(&scene(&clean)).unwrap();
    let mask = raster_cpu::testing::coverage(&scene(&touched)).unwrap();
    check_broken_normals(case, &r, &clean, &mask, floor_of(&m, sky_ambient()));
}

/// Against the clean mesh's image: pixels on no triangle with a bad vertex normal (`mask` 0)
/// are unchanged; the others change but keep the ambient floor and, in the Phong draw (left
/// half), their light: a bad vertex normal counts as zero, so the other two vertices still
/// light the triangle (it must not fall back to ambient as a whole, as a NaN would make it).
fn check_broken_normals(case: &str, r: &Renders, clean: &Rendered, mask: &[u32], floor: DVec3) {
    let (mut changed, mut unlit) = (0, 0);
    for i in (0..mask.len()).filter(|&i| r.fast.depth[i] < 1.0) {
        let (px, was) = (r.fast.linear[i], clean.linear[i]);
        if mask[i] == 0 {
            assert_eq!(px, was, "{case}: pixel {i}, on no broken triangle, changed");
            continue;
        }
        changed += usize::from(px != was);
        let left = i % WIDTH as usize <= WIDTH as usize / 2;
        unlit += usize::from(left && lum(was) > 0.2 && lum(px) < 0.5 * lum(was));
    }
    assert_eq!(unlit, 0, "{case}: {unlit} lit pixels of triangles with a bad vertex normal lost their light");
    assert!(changed > 20, "{case}: only {changed} pixels changed: the broken normals are not exercised");
    for (backend, img) in r.all() {
        for i in (0..img.linear.len()).filter(|&i| img.depth[i] < 1.0) {
            let c = img.linear[i];
            assert!(
                (0..3).all(|k| c[k] as f64 >= floor[k] - 1e-4),
                "{case}: {backend}: pixel {i} below ambient: {c:?}"
            );
        }
    }
}

/// The triangles of `mesh` that use one of `vertices`, as a mesh of their own.
fn touching(mesh: &Mesh, vertices: &[usize]) -> Mesh {
    let indices = mesh
        .indices
        .chunks_exact(3)
        .filter(|t| t.iter().any(|v| vertices.contains(&(*v as usize))))
        .flatten()
        .copied()
        .collect();
    Mesh { indices, ..mesh.clone() }
}

/// A checkerboard of +Y and −Y vertex normals on the floor: interpolated, they cancel along a
/// line across every triangle. Renormalised, every normal is ±Y, so every pixel is one of two
/// colours (lit from above, or ambient only), never NaN.
#[test]
fn normals_that_cancel() {
    let mut shared = serial();
    let mut board = plane(4.0, 7);
    for (k, n) in board.normals.iter_mut().enumerate() {
        *n = if (k / 8 + k % 8) % 2 == 0 { Vec3::Y } else { Vec3::NEG_Y };
    }
    let board = Arc::new(board);
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.0, 8.0);
    let light = Light::directional(Vec3::new(0.3, -1.0, 0.2), Vec3::ONE, 0.8);
    let f = frame(
        Vec3::new(0.3, 4.0, 3.0),
        Vec3::ZERO,
        vec![light, sky()],
        vec![draw(&board, Mat4::IDENTITY, m, ShadingMode::Phong)],
    );
    let case = "normals that cancel";
    let r = render(&mut shared, case, &f);
    let dark = floor_of(&m, sky_ambient());
    let up = -light_dir(&light);
    let bright = dark + m.diffuse().as_dvec3() * light.diffuse.as_dvec3() * up.y;
    for (backend, img) in r.all() {
        let (mut lit, mut unlit) = (0, 0);
        for (i, c) in img.linear.iter().enumerate().filter(|(i, _)| img.depth[*i] < 1.0) {
            let (is_lit, is_dark) = (near(*c, bright, 1e-4), near(*c, dark, 1e-4));
            assert!(is_lit || is_dark, "{case}: {backend}: pixel {i} is {c:?}, neither {bright} nor {dark}");
            (lit, unlit) = (lit + usize::from(is_lit), unlit + usize::from(is_dark));
        }
        assert!(lit > 1000 && unlit > 1000, "{case}: {backend}: {lit} lit and {unlit} unlit pixels");
    }
}

fn light_dir(light: &Light) -> DVec3 {
    match light.kind {
        lighting_math::LightKind::Directional { direction } => direction.as_dvec3().normalize(),
        _ => unreachable!(),
    }
}

/// Zero-area triangles (repeated vertices; three points on one vertical line through the
/// image's centre, collinear on screen) added to three spheres, one per shading mode: the
/// image is the one without them, on each backend.
#[test]
fn zero_area_triangles() {
    let mut shared = serial();
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.5, 24.0);
    let lights = vec![Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::ONE, 1.0), sky()];
    let scene = |with_degenerate: bool| {
        let draws = [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong]
            .into_iter()
            .enumerate()
            .map(|(k, mode)| {
                let mut ball = sphere(0.7, 24, 12);
                if with_degenerate {
                    add_degenerate(&mut ball);
                }
                let at = Mat4::from_translation(Vec3::new(k as f32 * 1.5 - 1.5, 0.0, 0.0));
                draw(&Arc::new(ball), at, m, mode)
            })
            .collect();
        frame(Vec3::new(0.0, 0.4, 4.0), Vec3::ZERO, lights.clone(), draws)
    };
    let (f, clean) = (scene(true), scene(false));
    let case = "zero-area triangles";
    let r = render(&mut shared, case, &f);
    let mut cpu = raster_cpu::Renderer::new();
    let c = cpu.render(&clean).unwrap();
    assert_eq!(r.fast.linear, c.linear, "{case}: raster-cpu: the degenerate triangles changed the image");
    assert_eq!(r.reference.linear, raster_cpu::render_reference(&clean).unwrap().linear, "{case}: reference");
    if let Some(gpu) = shared.gpu() {
        let g = gpu.render(&clean).unwrap();
        assert_eq!(r.gpu.as_ref().map(|x| &x.rgba8), Some(&g.rgba8), "{case}: render-wgpu: the image changed");
    }
}

/// Appends zero-area triangles: repeated vertices, and three new vertices on the line x = 0
/// (the camera's own vertical plane for the middle draw: collinear on screen).
fn add_degenerate(mesh: &mut Mesh) {
    let n = mesh.positions.len() as u32;
    for v in (0..n).step_by(5) {
        let w = (v + 13) % n;
        mesh.indices.extend([v, v, w, v, w, v, v, v, v]);
    }
    for (p, normal) in [(0.2, Vec3::Z), (0.5, Vec3::NAN), (0.9, Vec3::ZERO)] {
        mesh.positions.push(Vec3::new(0.0, p - 0.5, 0.75));
        mesh.normals.push(normal);
    }
    mesh.indices.extend([n, n + 1, n + 2, n + 2, n, n + 1]);
}

/// One scene at scale k (positions, ranges and the camera ×k, point intensities ×k²): the
/// same image at 10⁻⁶, 1 and 10⁶.
#[test]
fn scene_scale() {
    let mut shared = serial();
    let ball = Arc::new(sphere(1.0, 32, 16));
    let mut images = Vec::new();
    for k in [1.0f32, 1e-6, 1e6] {
        let f = scaled_scene(&ball, k);
        let r = render(&mut shared, &format!("scene scale {k:e}"), &f);
        images.push(r);
    }
    for (r, k) in images[1..].iter().zip([1e-6, 1e6]) {
        check_agreement(&format!("scene scale {k:e}"), "raster-cpu vs scale 1", &r.fast, &images[0].fast, FAST);
        if let (Some(a), Some(b)) = (&r.gpu, &images[0].gpu) {
            check_agreement(&format!("scene scale {k:e}"), "render-wgpu vs scale 1", a, b, FAST);
        }
    }
}

fn scaled_scene(ball: &Arc<Mesh>, k: f32) -> Frame {
    let mut floor = plane(6.0, 6);
    floor.positions.iter_mut().for_each(|p| *p *= k);
    let floor = Arc::new(floor);
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.5, 24.0);
    let lights = vec![
        Light::point(Vec3::new(-2.0, 1.5, 2.0) * k, Vec3::new(1.0, 0.8, 0.6), 4.0 * k * k)
            .with_attenuation(Attenuation::Range { range: 8.0 * k }),
        Light::spot(Vec3::new(1.0, 4.0, 0.5) * k, Vec3::new(-0.1, -1.0, 0.0), Vec3::ONE, 9.0 * k * k)
            .with_attenuation(Attenuation::Range { range: 20.0 * k })
            .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 30.0 }),
        Light::directional(Vec3::new(0.3, -1.0, -0.4), Vec3::splat(0.3), 1.0),
        sky(),
    ];
    // The sphere is scaled by its transform (its normal matrix then scales normals by 1/k),
    // the floor in its vertices.
    let ball_at = Mat4::from_scale(Vec3::splat(k));
    let draws = vec![
        draw(ball, ball_at, m, ShadingMode::Phong),
        draw(&floor, Mat4::from_translation(Vec3::new(0.0, -k, 0.0)), m, ShadingMode::Gouraud),
    ];
    let mut f = frame(Vec3::new(0.5, 2.0, 4.5) * k, Vec3::ZERO, lights, draws);
    (f.camera.near, f.camera.far) = (0.1 * k, 100.0 * k);
    f
}

/// 10,000 point lights at random places and colours; and 10,000 copies of one light at
/// 1/10,000 of its intensity, which must give that light's image (within [`FAST`]).
#[test]
fn ten_thousand_lights() {
    let mut shared = serial();
    let (ball, floor) = (Arc::new(sphere(1.0, 24, 12)), Arc::new(plane(6.0, 4)));
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.5, 24.0);
    let scene = |lights: Vec<Light>| {
        let draws = vec![
            draw(&ball, Mat4::IDENTITY, m, ShadingMode::Phong),
            draw(&floor, Mat4::from_translation(Vec3::NEG_Y), m, ShadingMode::Phong),
        ];
        frame(Vec3::new(0.5, 2.0, 4.5), Vec3::ZERO, lights, draws)
    };
    let one = Light::point(Vec3::new(2.0, 3.0, 2.0), Vec3::new(1.0, 0.9, 0.8), 1.2);
    let single = render(&mut shared, "one light", &scene(vec![one]));
    let copies = vec![Light::point(Vec3::new(2.0, 3.0, 2.0), Vec3::new(1.0, 0.9, 0.8), 1.2e-4); 10_000];
    let summed = render(&mut shared, "10,000 copies of one light", &scene(copies));
    check_agreement("10,000 copies", "raster-cpu vs one light", &summed.fast, &single.fast, FAST);
    if let (Some(a), Some(b)) = (&summed.gpu, &single.gpu) {
        check_agreement("10,000 copies", "render-wgpu vs one light", a, b, FAST);
    }
    let random = render(&mut shared, "10,000 random lights", &scene(random_lights(10_000)));
    let g = agreement(&random.fast, &single.fast, Tolerance { channel: 8, share: 1.0 });
    assert!(
        g.within < 0.5,
        "10,000 random lights: the image is that of one light ({:.1} % within 8/255)",
        g.within * 100.0
    );
}

/// `n` point lights (classic falloff) above the scene, of random colours, summing to about 3.
fn random_lights(n: usize) -> Vec<Light> {
    let mut s = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32
    };
    (0..n)
        .map(|_| {
            let p = Vec3::new(next() * 10.0 - 5.0, next() * 4.0 + 0.5, next() * 10.0 - 5.0);
            let c = Vec3::new(next(), next(), next());
            let falloff = Attenuation::Classic { constant: 1.0, linear: 0.2, quadratic: 0.05 };
            Light::point(p, c, 6.0 / n as f32).with_attenuation(falloff)
        })
        .collect()
}

/// near = 10⁻⁴, far = 10⁶: a red quad 0.1 in front of a blue one at distance 5 (seven depth
/// steps apart at this near plane), a green one 10⁻³ from the eye, and a floor out to 200.
#[test]
fn near_and_far_planes_far_apart() {
    let mut shared = serial();
    let quad = Arc::new(cube(0.5));
    let floor = Arc::new(plane(400.0, 40));
    let flat = |c: Vec3| Material::new(c * 0.5, c * 0.5, Vec3::ZERO, Vec3::ZERO, 8.0).unwrap();
    let squash = |at: Vec3, s: f32| Mat4::from_translation(at) * Mat4::from_scale(Vec3::new(s, s, 1e-3));
    let eye = Vec3::new(0.0, 0.0, 5.0);
    let draws = vec![
        draw(&quad, squash(Vec3::new(-0.3, 0.0, 0.0), 1.0), flat(Vec3::X), ShadingMode::Phong),
        draw(&quad, squash(Vec3::new(0.3, 0.2, -0.1), 1.0), flat(Vec3::Z), ShadingMode::Phong),
        draw(&quad, squash(eye + Vec3::new(0.00045, -0.0003, -1e-3), 1e-4), flat(Vec3::Y), ShadingMode::Flat),
        draw(&floor, Mat4::from_translation(Vec3::new(0.0, -1.0, -190.0)), flat(Vec3::ONE), ShadingMode::Gouraud),
    ];
    let mut f = frame(eye, Vec3::new(0.0, 0.0, 0.0), vec![sky()], draws);
    (f.camera.near, f.camera.far) = (1e-4, 1e6);
    let case = "near 1e-4, far 1e6";
    let r = render(&mut shared, case, &f);
    for (backend, img) in r.all() {
        check_depth_order(case, backend, &f, img);
    }
}

/// The overlap of the red and blue quads is red; the green quad's pixels are green; the floor
/// is drawn out to the far end.
fn check_depth_order(case: &str, backend: &str, f: &Frame, img: &Rendered) {
    let (mut red, mut green, mut floor) = (0, 0, 0);
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let c = img.linear[(y * WIDTH + x) as usize];
            let at_z = |z: f64| hit(f, x, y, 2, z);
            let in_red = at_z(0.0).is_some_and(|p| (p.x + 0.3).abs() < 0.45 && p.y.abs() < 0.45);
            let in_blue = at_z(-0.1).is_some_and(|p| (p.x - 0.3).abs() < 0.45 && (p.y - 0.2).abs() < 0.45);
            if in_red && in_blue {
                assert!(c[0] > 0.05 && c[2] < 0.01, "{case}: {backend}: ({x}, {y}) in front is red, not {c:?}");
                red += 1;
            }
            green += usize::from(c[1] > 0.05 && c[0] < 0.01);
            floor += usize::from(y > HEIGHT / 2 + 2 && c[0] > 0.05 && c[1] > 0.05);
        }
    }
    assert!(red > 50, "{case}: {backend}: {red} pixels where red hides blue");
    assert!(green > 20, "{case}: {backend}: {green} green pixels (the quad 1e-3 from the eye)");
    assert!(floor > 500, "{case}: {backend}: {floor} floor pixels");
}

/// raster-cpu's peak allocation while it renders the 10M-triangle mesh, as a multiple of the
/// mesh's own bytes (positions, normals, indices), on top of the image: its per-vertex
/// transforms (clip, world, normal, screen) and per-triangle setup and bins are each a fixed
/// number of bytes per element, so memory is proportional to the mesh; measured 1.37×.
const MESH_MEMORY_FACTOR: f64 = 2.0;

/// A sphere of about 10 million triangles on both backends; raster-cpu's peak allocation
/// during the render at most [`MESH_MEMORY_FACTOR`] times the mesh's own bytes plus the image.
#[test]
fn ten_million_triangles() {
    let mut shared = serial();
    let ball = Arc::new(sphere(1.0, 2240, 2240));
    let triangles = ball.triangle_count();
    assert!(triangles >= 10_000_000, "{triangles} triangles");
    let mesh_bytes = ball.positions.len() * 12 + ball.normals.len() * 12 + ball.indices.len() * 4;
    let m = material(0.3, Vec3::new(0.8, 0.6, 0.4), 0.5, 24.0);
    let lights = vec![Light::point(Vec3::new(2.0, 3.0, 4.0), Vec3::ONE, 1.0), sky()];
    let f =
        frame(Vec3::new(0.0, 0.3, 3.2), Vec3::ZERO, lights, vec![draw(&ball, Mat4::IDENTITY, m, ShadingMode::Phong)]);
    let case = "10M triangles";
    let fast = ten_million_on_the_cpu(case, &f, triangles, mesh_bytes);
    ten_million_on_the_gpu(&mut shared, case, &f, &fast);
}

/// raster-cpu's half of the 10M-triangle case: finite, the whole mesh taken, the reference
/// matched, and the peak allocation of the fast render within [`MESH_MEMORY_FACTOR`].
fn ten_million_on_the_cpu(case: &str, f: &Frame, triangles: usize, mesh_bytes: usize) -> Rendered {
    let mut cpu = raster_cpu::Renderer::new();
    let (fast, peak) = peak_during(|| cpu.render(f).unwrap_or_else(|e| panic!("{case}: raster-cpu: {e}")));
    assert_finite(case, "raster-cpu", &fast);
    assert_eq!(cpu.last_stats().triangles_in, triangles, "{case}: raster-cpu took the whole mesh");
    assert!(covered(&fast) > fast.depth.len() / 4, "{case}: the sphere covers {} pixels", covered(&fast));
    let (reference, reference_peak) = peak_during(|| raster_cpu::render_reference(f).unwrap());
    assert_finite(case, "reference", &reference);
    let g = check_agreement(case, "raster-cpu vs f64 reference", &fast, &reference, FAST);
    let mb = |b: usize| b as f64 / 1e6;
    common::say(&format!(
        "{case}: {triangles} triangles, mesh {:.1} MB; peak allocated: raster-cpu {:.1} MB ({:.2}x the mesh), reference {:.1} MB",
        mb(mesh_bytes),
        mb(peak),
        peak as f64 / mesh_bytes as f64,
        mb(reference_peak),
    ));
    common::say(&format!(
        "{case:<44} cpu-vs-f64: max {:>3}/255, {:>7.3} % within {}",
        g.max,
        g.within * 100.0,
        FAST.channel
    ));
    let image_bytes = (WIDTH * HEIGHT) as usize * (4 + 12 + 4);
    let allowed = MESH_MEMORY_FACTOR * mesh_bytes as f64 + image_bytes as f64;
    assert!((peak as f64) <= allowed, "{case}: raster-cpu allocated {peak} bytes at its peak, more than {allowed}");
    fast
}

/// render-wgpu draws the 10M-triangle mesh and agrees with raster-cpu. On lavapipe its vertex
/// buffer (5,015,362 vertices × 36 bytes = 180.6 MB) is above `max_storage_buffer_binding_size`
/// (128 MiB there), so render-wgpu splits the mesh into parts: this case is the test of that.
fn ten_million_on_the_gpu(shared: &mut Shared, case: &str, f: &Frame, fast: &Rendered) {
    let Some(gpu) = shared.gpu() else { return };
    let img = gpu.render(f).unwrap_or_else(|e| panic!("{case}: render-wgpu: {e}"));
    assert_finite(case, "render-wgpu", &img);
    let g = check_agreement(case, "render-wgpu vs raster-cpu", &img, fast, PARITY);
    common::say(&format!(
        "{case:<44} gpu-vs-cpu: max {:>3}/255, {:>7.3} % within {}",
        g.max,
        g.within * 100.0,
        PARITY.channel
    ));
}
