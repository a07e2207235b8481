//! The command line, parsed by clap: `render`, `bench` and `info`, each with `--help`.

use clap::{Args, Parser, Subcommand, ValueEnum};
use kappa::BackendChoice;
use kappa::lighting_math::{LightingOptions, Specular, TermSet, Viewer};
use kappa::material::{MAX_IMAGE_SIDE, ShadingMode};
use kappa::scene::Limits;
use kappa::scene::ShadingChoice;
use std::path::PathBuf;

/// kappa renders scenes of classic local illumination (κ = c_a + I_d·c_d + I_s·c_s).
///
/// SCENE is a scene file (.toml) or a glTF model (.gltf, .glb).
#[derive(Parser, Debug)]
#[command(name = "kappa", version, about, long_about = None)]
#[command(propagate_version = true, arg_required_else_help = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene to a PNG file.
    Render {
        #[command(flatten)]
        opts: Options,
        /// The PNG file to write.
        #[arg(short = 'o', long = "output", value_name = "OUT.png")]
        out: PathBuf,
        /// The backend.
        #[arg(long, value_name = "cpu|wgpu|auto", default_value = "auto", value_parser = backend)]
        backend: BackendChoice,
    },
    /// Time frames of a scene: the median and p95, then `ms_per_frame MEDIAN` as the last line.
    ///
    /// With --stages, also the median time of each stage (`stage NAME MS`: gather, then the
    /// backend's) and the last frame's counts (`count NAME N`); the peak resident memory
    /// (`peak_rss_mb X`, on Linux) before the last line.
    Bench {
        #[command(flatten)]
        opts: Options,
        /// Frames measured (after up to 3 warm-up frames).
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
        frames: u32,
        /// Print the time of each stage and the frame's counts.
        #[arg(long)]
        stages: bool,
        /// The backend.
        #[arg(long, value_name = "cpu|wgpu|auto", default_value = "auto", value_parser = backend)]
        backend: BackendChoice,
    },
    /// Show a scene live in a window: orbit, pan and zoom with the mouse; `h` prints the keys.
    #[cfg(feature = "window")]
    View {
        #[command(flatten)]
        opts: Options,
        /// The backend (switch at run time with `g`).
        #[arg(long, value_name = "cpu|wgpu|auto", default_value = "auto", value_parser = backend)]
        backend: BackendChoice,
        /// Quit after this many frames.
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        frames: Option<u64>,
        /// After the last frame (see --frames), write it here as PNG.
        #[arg(long, value_name = "OUT.png", requires = "frames")]
        screenshot: Option<PathBuf>,
    },
    /// What was loaded, gathered and culled.
    Info {
        #[command(flatten)]
        opts: Options,
    },
    /// Reports: `speed-vs-error` times every configuration and measures its error.
    #[cfg(feature = "report")]
    Report {
        #[command(subcommand)]
        what: ReportKind,
    },
}

/// The reports `kappa report` writes.
#[cfg(feature = "report")]
#[derive(Subcommand, Debug)]
pub enum ReportKind {
    /// Every shading mode, specular model, tessellation level and path (CPU f32 and f64, wgpu
    /// where compiled in and available) on the benchmark scenes, the showcase and a glTF model:
    /// time against error (supersampled f64 reference), as CSV, Markdown and an SVG plot. Run
    /// from the repository root (it reads `assets/`).
    SpeedVsError {
        /// The folder the files are written to.
        #[arg(long, value_name = "DIR", default_value = "docs/report")]
        out: PathBuf,
        /// Frames timed per configuration (after up to 3 warm-up frames).
        #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=1000))]
        frames: u32,
        /// Image width.
        #[arg(long, default_value_t = 320, value_parser = size)]
        width: u32,
        /// Image height.
        #[arg(long, default_value_t = 180, value_parser = size)]
        height: u32,
    },
}

/// Options every subcommand takes.
#[derive(Args, Debug)]
pub struct Options {
    /// The scene file (.toml) or glTF model (.gltf, .glb).
    #[arg(value_name = "SCENE")]
    pub scene: PathBuf,
    /// Image (or window) width in pixels (default: the scene's).
    #[arg(long, value_name = "W", value_parser = size)]
    pub width: Option<u32>,
    /// Image (or window) height in pixels (default: the scene's).
    #[arg(long, value_name = "H", value_parser = size)]
    pub height: Option<u32>,
    /// Shade every object this way.
    #[arg(long, value_name = "MODE")]
    pub shading: Option<Shading>,
    /// The terms summed into the colour, comma-separated (default: the scene's, else all).
    #[arg(long, value_name = "ambient,diffuse,specular,emissive", value_parser = terms)]
    pub terms: Option<TermSet>,
    /// The specular model: (R·E)^σ or (N·H)^σ.
    #[arg(long, value_name = "MODEL")]
    pub specular: Option<SpecularArg>,
    /// Where E points: to the eye from each point, or along the camera's axis.
    #[arg(long, value_name = "VIEWER")]
    pub viewer: Option<ViewerArg>,
    /// Lower (or raise) a loading limit, e.g. `--limit triangles=1000000` (repeatable). Names:
    /// file_bytes, buffer_bytes, triangles, lights, nodes, node_depth, image_side, image_pixels.
    #[arg(long = "limit", value_name = "NAME=N", value_parser = limit)]
    pub limits: Vec<(String, u64)>,
}

impl Options {
    /// The loading limits: the defaults with every `--limit` applied (each was checked by
    /// `limit` as it was parsed).
    pub fn limits(&self) -> Limits {
        let mut limits = Limits::default();
        for (name, value) in &self.limits {
            let _checked_when_parsed = limits.set(name, *value);
        }
        limits
    }

    /// `lighting` with the options given on the command line applied.
    pub fn lighting(&self, lighting: LightingOptions) -> LightingOptions {
        LightingOptions {
            terms: self.terms.unwrap_or(lighting.terms),
            specular: self.specular.map_or(lighting.specular, Into::into),
            viewer: self.viewer.map_or(lighting.viewer, Into::into),
            ..lighting
        }
    }
}

/// `--shading`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Shading {
    /// One colour per triangle.
    Flat,
    /// Lit per vertex, colours interpolated.
    Gouraud,
    /// Lit per pixel.
    Phong,
    /// Per object, the cheapest of the three within one 8-bit step of Phong (estimated).
    Auto,
}

impl From<Shading> for ShadingChoice {
    fn from(s: Shading) -> ShadingChoice {
        match s {
            Shading::Flat => ShadingMode::Flat.into(),
            Shading::Gouraud => ShadingMode::Gouraud.into(),
            Shading::Phong => ShadingMode::Phong.into(),
            Shading::Auto => ShadingChoice::AUTO,
        }
    }
}

/// `--specular`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum SpecularArg {
    /// (R·E)^σ.
    Phong,
    /// (N·H)^σ, H = normalize(L + E).
    Blinn,
}

impl From<SpecularArg> for Specular {
    fn from(s: SpecularArg) -> Specular {
        match s {
            SpecularArg::Phong => Specular::Phong,
            SpecularArg::Blinn => Specular::Blinn,
        }
    }
}

/// `--viewer`.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum ViewerArg {
    /// E from each point to the eye.
    Local,
    /// E along the camera's backward axis everywhere.
    Infinite,
}

impl From<ViewerArg> for Viewer {
    fn from(v: ViewerArg) -> Viewer {
        match v {
            ViewerArg::Local => Viewer::Local,
            ViewerArg::Infinite => Viewer::Infinite,
        }
    }
}

fn size(v: &str) -> Result<u32, String> {
    match v.parse::<u32>() {
        Ok(n) if (1..=MAX_IMAGE_SIDE).contains(&n) => Ok(n),
        _ => Err(format!("expected an integer from 1 to {MAX_IMAGE_SIDE}")),
    }
}

fn limit(v: &str) -> Result<(String, u64), String> {
    let (name, value) = v.split_once('=').ok_or("expected NAME=N, e.g. triangles=1000000")?;
    let name = name.trim();
    let value = value.trim().replace('_', "").parse::<u64>().map_err(|_| format!("`{value}` is not a whole number"))?;
    Limits::default().set(name, value)?;
    Ok((name.to_string(), value))
}

fn backend(v: &str) -> Result<BackendChoice, String> {
    v.parse().map_err(|e: kappa::Error| e.to_string())
}

fn terms(v: &str) -> Result<TermSet, String> {
    TermSet::from_names(v.split(',').map(str::trim).filter(|s| !s.is_empty()))
        .map_err(|n| format!("`{n}` is not one of {}", TermSet::NAMES.join(", ")))
}
