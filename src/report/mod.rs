//! `kappa report speed-vs-error` (feature `report`): every configuration a user chooses between, timed as
//! `kappa bench` times it and measured against a supersampled f64 reference; written as a CSV,
//! a Markdown table and a plot of error against time with the Pareto front marked.
//!
//! - **Scenes**: the benchmark scenes (`assets/bench/`), the showcase, a real glTF model, and
//!   one sphere at three tessellation levels (whose reference is the finest level's).
//! - **Configurations**: flat, Gouraud, Phong and `auto` shading (at its default bound, 1/255)
//!   × Phong and Blinn specular × each path:
//!   raster-cpu's `f32` fast path, its `f64` path (`raster_cpu::render_reference`), and
//!   render-wgpu where it is compiled in and has an adapter.
//! - **Reference**: the same scene (the finest mesh of a family), per-pixel, in `f64`, at 4×4
//!   samples per pixel, averaged in linear light and encoded to sRGB: so that the error of
//!   Gouraud's interpolation, of coarse meshes and of edges is seen.
//! - **Errors** in what the user sees (8-bit sRGB): per pixel the largest channel difference, in
//!   1/255: max, mean and 99.9th percentile; PSNR over RGB; and FLIP (NVIDIA's perceptual
//!   metric, through `nv-flip`, at its default 67 pixels per degree), mean over the image.
//! - **Time**: the median milliseconds per frame over `--frames` frames after warm-up, gather
//!   included (the method of `kappa bench`).

mod metrics;
mod scenes;
mod write;

use kappa::lighting_math::Specular;
use kappa::material::{Rendered, ShadingMode};
use kappa::scene::{Scene, ShadingChoice};
use kappa::{Backend, BackendChoice, Error, select_backend};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use metrics::Errors;

/// Supersampling of the reference, per axis.
const SUPERSAMPLE: u32 = 4;

/// One measured row: a scene in one configuration.
#[derive(Clone, Debug)]
pub struct Row {
    pub scene: String,
    pub path: &'static str,
    pub shading: ShadingChoice,
    pub specular: Specular,
    pub ms: f64,
    pub errors: Errors,
}

/// What `report` is asked for.
pub struct Options {
    /// The folder the CSV, Markdown and SVG are written to.
    pub out: PathBuf,
    /// Frames timed per configuration.
    pub frames: usize,
    /// Image width and height.
    pub size: (u32, u32),
    /// The repository root (scenes are read from its `assets/`).
    pub root: PathBuf,
}

enum RenderPath {
    Fast(Box<dyn Backend>),
    Reference,
}

fn paths() -> Vec<(&'static str, RenderPath)> {
    let mut out = Vec::new();
    if let Ok(cpu) = select_backend(BackendChoice::Cpu) {
        out.push(("cpu-f32", RenderPath::Fast(cpu.backend)));
        out.push(("cpu-f64", RenderPath::Reference));
    }
    match select_backend(BackendChoice::Wgpu) {
        Ok(gpu) => out.push(("wgpu-f32", RenderPath::Fast(gpu.backend))),
        Err(e) => eprintln!("report: no wgpu path ({e})"),
    }
    out
}

const SHADINGS: [ShadingChoice; 4] = [
    ShadingChoice::Fixed(ShadingMode::Flat),
    ShadingChoice::Fixed(ShadingMode::Gouraud),
    ShadingChoice::Fixed(ShadingMode::Phong),
    ShadingChoice::AUTO,
];
const SPECULARS: [Specular; 2] = [Specular::Phong, Specular::Blinn];

/// Runs the report and writes its files; returns the rows.
pub fn run(opts: &Options) -> Result<Vec<Row>, Error> {
    let scenes = scenes::all(&opts.root)?;
    let mut paths = paths();
    let configs = SHADINGS.len() * SPECULARS.len() * paths.len();
    let bar = indicatif::ProgressBar::new((scenes.len() * (configs + SPECULARS.len())) as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg} [{elapsed_precise}, eta {eta}]")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let mut rows = Vec::new();
    for s in &scenes {
        for specular in SPECULARS {
            bar.set_message(format!("{} reference ({specular:?})", s.name));
            let reference = reference(&s.reference, specular, opts.size)?;
            bar.inc(1);
            for (name, path) in paths.iter_mut() {
                for shading in SHADINGS {
                    bar.set_message(format!("{} {name} {} {specular:?}", s.name, write::shading_name(shading)));
                    let mut scene = (s.build)()?;
                    configure(&mut scene, shading, specular, opts.size);
                    let (ms, image) = time(&mut scene, path, opts.frames)?;
                    let errors = metrics::errors(&reference, &image);
                    rows.push(Row { scene: s.name.clone(), path: name, shading, specular, ms, errors });
                    bar.inc(1);
                }
            }
        }
    }
    bar.finish_and_clear();
    write::all(&opts.out, &rows, opts)?;
    Ok(rows)
}

fn configure(scene: &mut Scene, shading: ShadingChoice, specular: Specular, (w, h): (u32, u32)) {
    scene.set_size(w, h);
    scene.force_shading(shading);
    scene.settings.lighting.specular = specular;
}

/// The reference image: `build`'s scene per pixel in f64 at SUPERSAMPLE² samples per pixel,
/// averaged in linear light, encoded to sRGB.
fn reference(build: &scenes::Build, specular: Specular, (w, h): (u32, u32)) -> Result<Rendered, Error> {
    let mut scene = build()?;
    configure(&mut scene, ShadingMode::Phong.into(), specular, (w * SUPERSAMPLE, h * SUPERSAMPLE));
    scene.settings.output.extras.linear = true;
    let big = kappa::raster_cpu::render_reference(&scene.frame())?;
    Ok(metrics::downsample(&big, SUPERSAMPLE, scene.settings.output.encoding))
}

/// The median time per frame and the last image.
fn time(scene: &mut Scene, path: &mut RenderPath, frames: usize) -> Result<(f64, Rendered), Error> {
    let mut image = Rendered::default();
    let mut once = |scene: &mut Scene, image: &mut Rendered| -> Result<(), Error> {
        let frame = scene.frame();
        match path {
            RenderPath::Fast(b) => b.render_into(&frame, image),
            RenderPath::Reference => {
                *image = kappa::raster_cpu::render_reference(&frame)?;
                Ok(())
            }
        }
    };
    for _ in 0..frames.clamp(1, 3) {
        once(scene, &mut image)?;
    }
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames.max(1) {
        let t0 = Instant::now();
        once(scene, &mut image)?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    Ok((times[times.len() / 2], image))
}

/// `out` relative to the current folder, for messages.
pub fn shown(out: &Path) -> String {
    out.display().to_string()
}
