//! The `kappa` command: render, benchmark and inspect scenes.

mod args;
#[cfg(feature = "report")]
mod report;
#[cfg(feature = "window")]
mod view;

use args::{Cli, Command, Options};
use clap::Parser;
use kappa::BackendChoice;
use kappa::scene::Scene;
use kappa::{Error, select_backend};
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    // A bug must still end in one clear line, not a backtrace.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("kappa: internal error (please report): {info}");
    }));
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return parse_error(e),
    };
    match run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kappa: error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// `--help` and `--version` print and succeed; a bad command line is one `kappa:` line (clap's
/// message, joined) on stderr, then the usage, and exit code 2.
fn parse_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            eprintln!("kappa: missing command\n\n{}", e.render());
            return ExitCode::from(2);
        }
        _ => {}
    }
    let text = e.render().to_string();
    let (message, rest) = text.split_once("\n\n").unwrap_or((&text, ""));
    let message: Vec<&str> = message.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
    let message = message.join(" ");
    eprintln!("kappa: {}\n\n{rest}", message.strip_prefix("error: ").unwrap_or(&message));
    ExitCode::from(2)
}

fn run(cmd: Command) -> Result<(), Error> {
    match cmd {
        Command::Render { opts, out, backend } => render(&opts, backend, &out),
        Command::Bench { opts, frames, stages, backend } => bench(&opts, backend, frames as usize, stages),
        Command::Info { opts } => info(&opts),
        #[cfg(feature = "report")]
        Command::Report { what: args::ReportKind::SpeedVsError { out, frames, width, height } } => {
            let opts = report::Options { out, frames: frames as usize, size: (width, height), root: ".".into() };
            let rows = report::run(&opts)?;
            println!("report: {} rows written to {}", rows.len(), report::shown(&opts.out));
            Ok(())
        }
        #[cfg(feature = "window")]
        Command::View { opts, backend, frames, screenshot } => view::view(&opts, backend, frames, screenshot),
    }
}

fn load(opts: &Options) -> Result<Scene, Error> {
    let mut scene = Scene::load_with(&opts.scene, &opts.limits())?;
    if scene.world.query::<&kappa::scene::MeshHandle>().iter().next().is_none() {
        eprintln!("kappa: warning: {} has no objects: the image shows only the background", opts.scene.display());
    }
    if opts.width.is_some() || opts.height.is_some() {
        let o = scene.settings.output;
        scene.set_size(opts.width.unwrap_or(o.width), opts.height.unwrap_or(o.height));
    }
    if let Some(mode) = opts.shading {
        scene.force_shading(kappa::scene::ShadingChoice::from(mode));
    }
    scene.settings.lighting = opts.lighting(scene.settings.lighting);
    Ok(scene)
}

fn backend(choice: BackendChoice) -> Result<Box<dyn kappa::Backend>, Error> {
    let selected = select_backend(choice)?;
    if let Some(note) = selected.fallback {
        eprintln!("kappa: {note}");
    }
    Ok(selected.backend)
}

/// Refuses an output path that is one of the files the scene was loaded from.
fn check_output_path(scene: &Scene, out: &std::path::Path) -> Result<(), Error> {
    // A file that does not exist yet is no input.
    let Ok(target) = out.canonicalize() else { return Ok(()) };
    let same = |a: &std::path::Path| a.canonicalize().is_ok_and(|a| a == target);
    let inputs = std::iter::once(scene.report.file.as_path()).chain(scene.report.gltf.iter().map(|(p, _)| p.as_path()));
    for input in inputs {
        if same(input) {
            return Err(Error::Write {
                path: out.to_path_buf(),
                reason: format!("it is an input of the scene ({}): refusing to overwrite it", input.display()),
            });
        }
    }
    Ok(())
}

fn render(opts: &Options, choice: BackendChoice, out: &std::path::Path) -> Result<(), Error> {
    let mut scene = load(opts)?;
    check_output_path(&scene, out)?;
    let mut backend = backend(choice)?;
    let (image, report) = kappa::render_scene(&mut scene, backend.as_mut())?;
    kappa::save_png(&image, out)?;
    println!(
        "rendered {} ({}x{}, {} draws, {} triangles, {} lights) with {} to {}",
        opts.scene.display(),
        image.width,
        image.height,
        report.draws,
        report.triangles,
        report.lights.total(),
        backend.description(),
        out.display()
    );
    Ok(())
}

/// The nearest-rank percentile `p` (0..=100) of sorted values.
fn percentile(sorted: &[f64], p: f64) -> f64 {
    let rank = ((p / 100.0 * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

/// The median of unsorted values (nearest rank).
fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    percentile(values, 50.0)
}

/// The peak resident set size of this process in MiB (`VmHWM` of `/proc/self/status`): `None`
/// where there is no such file (not Linux).
fn peak_rss_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: f64 = line["VmHWM:".len()..].trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kib / 1024.0)
}

fn bench(opts: &Options, choice: BackendChoice, frames: usize, stages: bool) -> Result<(), Error> {
    let mut scene = load(opts)?;
    let mut backend = backend(choice)?;
    let (frame, report) = scene.frame_report();
    println!(
        "scene: {} ({}x{}, {} draws, {} triangles, {} lights)",
        opts.scene.display(),
        frame.output.width,
        frame.output.height,
        report.draws,
        report.triangles,
        report.lights.total()
    );
    println!("backend: {}", backend.description());
    let warmup = frames.clamp(1, 3);
    // One image for every frame, as a frame loop keeps it: no allocation per frame.
    let mut image =
        kappa::material::Rendered { width: 0, height: 0, rgba8: Vec::new(), linear: Vec::new(), depth: Vec::new() };
    for _ in 0..warmup {
        let frame = scene.frame();
        backend.render_into(&frame, &mut image)?;
    }
    let mut times = Vec::with_capacity(frames);
    // Per measured frame: the gather time, then the backend's stages.
    let mut stage_times: Vec<Vec<f64>> = Vec::with_capacity(frames);
    for _ in 0..frames {
        let start = Instant::now();
        let frame = scene.frame();
        let gathered = start.elapsed();
        backend.render_into(&frame, &mut image)?;
        std::hint::black_box(&image);
        times.push(start.elapsed().as_secs_f64() * 1e3);
        if stages {
            let mut t = vec![gathered.as_secs_f64() * 1e3];
            t.extend(backend.stages().iter().map(|&(_, ms)| ms));
            stage_times.push(t);
        }
    }
    times.sort_by(f64::total_cmp);
    let median_ms = percentile(&times, 50.0);
    println!("warm-up: {warmup} frames; measured: {frames} frames (gather + render each)");
    println!("median: {median_ms:.3} ms");
    println!("p95: {:.3} ms", percentile(&times, 95.0));
    if stages {
        let names: Vec<&str> = std::iter::once("gather").chain(backend.stages().iter().map(|&(n, _)| n)).collect();
        for (i, name) in names.iter().enumerate() {
            let mut column: Vec<f64> = stage_times.iter().filter_map(|t| t.get(i).copied()).collect();
            if !column.is_empty() {
                println!("stage {name} {:.3}", median(&mut column));
            }
        }
        for (name, n) in backend.counts() {
            println!("count {name} {n}");
        }
    }
    if let Some(mb) = peak_rss_mb() {
        println!("peak_rss_mb {mb:.1}");
    }
    println!("ms_per_frame {median_ms:.3}");
    Ok(())
}

fn info(opts: &Options) -> Result<(), Error> {
    let mut scene = load(opts)?;
    let (frame, report) = scene.frame_report();
    let r = &scene.report;
    println!("file: {}", r.file.display());
    println!("camera: {:?} (eye {}, target {})", r.camera, frame.camera.eye, frame.camera.target);
    println!("output: {}x{}", frame.output.width, frame.output.height);
    if r.default_lights_added {
        println!("default lights added (the file has none)");
    }
    for (path, g) in &r.gltf {
        println!("gltf: {}", path.display());
        for s in &g.skipped_primitives {
            println!("  skipped: {s}");
        }
        for s in &g.ignored {
            println!("  ignored: {s}");
        }
    }
    println!("{report}");
    Ok(())
}
