//! Backends behind one trait, and their selection at run time.

use crate::Error;
use material::{Frame, Rendered};

/// Something that draws frames.
pub trait Backend {
    /// A short name: `cpu` or `wgpu`.
    fn name(&self) -> &'static str;
    /// What runs the work: the SIMD level, the GPU adapter.
    fn description(&self) -> String;
    /// Draws one frame into a new image.
    fn render(&mut self, frame: &Frame) -> Result<Rendered, Error>;
    /// Draws one frame into `image`, reusing its buffers: a frame loop's way to draw without
    /// allocating (the CPU backend then allocates nothing at all once warmed up).
    fn render_into(&mut self, frame: &Frame, image: &mut Rendered) -> Result<(), Error> {
        *image = self.render(frame)?;
        Ok(())
    }
    /// The time of each stage of the last frame, in milliseconds, in pipeline order (for
    /// `kappa bench --stages`); empty when the backend does not measure them.
    fn stages(&self) -> Vec<(&'static str, f64)> {
        Vec::new()
    }
    /// Counts from the last frame (triangles rasterized, pixels shaded, …); empty when the
    /// backend does not keep them.
    fn counts(&self) -> Vec<(&'static str, usize)> {
        Vec::new()
    }
}

#[cfg(feature = "cpu")]
impl Backend for raster_cpu::Renderer {
    fn name(&self) -> &'static str {
        "cpu"
    }
    fn description(&self) -> String {
        format!("cpu (raster-cpu, SIMD {:?}, {} threads)", self.simd_level(), rayon_threads())
    }
    fn render(&mut self, frame: &Frame) -> Result<Rendered, Error> {
        Ok(raster_cpu::Renderer::render(self, frame)?)
    }
    fn render_into(&mut self, frame: &Frame, image: &mut Rendered) -> Result<(), Error> {
        Ok(raster_cpu::Renderer::render_into(self, frame, image)?)
    }
    fn stages(&self) -> Vec<(&'static str, f64)> {
        self.last_stats().stages.list().to_vec()
    }
    fn counts(&self) -> Vec<(&'static str, usize)> {
        let s = self.last_stats();
        vec![
            ("triangles_in", s.triangles_in),
            ("triangles_rasterized", s.triangles_rasterized),
            ("pixels_visible", s.pixels_visible),
            ("pixels_lit", s.pixels_lit),
            ("lanes_shaded", s.lanes_shaded),
            ("pixel_lights", s.pixel_lights),
            ("tile_jobs", s.tile_jobs),
        ]
    }
}

/// The size of rayon's global pool, as rayon sizes it: `RAYON_NUM_THREADS` when it is a positive
/// number, else the number of cores.
#[cfg(feature = "cpu")]
fn rayon_threads() -> usize {
    std::env::var("RAYON_NUM_THREADS")
        .ok()
        .and_then(|v| v.trim().parse::<usize>().ok())
        .filter(|&n| n > 0)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

#[cfg(feature = "wgpu")]
impl Backend for render_wgpu::Renderer {
    fn name(&self) -> &'static str {
        "wgpu"
    }
    fn description(&self) -> String {
        format!("wgpu ({})", self.adapter_name())
    }
    fn render(&mut self, frame: &Frame) -> Result<Rendered, Error> {
        Ok(render_wgpu::Renderer::render(self, frame)?)
    }
    fn render_into(&mut self, frame: &Frame, image: &mut Rendered) -> Result<(), Error> {
        Ok(render_wgpu::Renderer::render_into(self, frame, image)?)
    }
}

/// Which backend to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BackendChoice {
    /// The software rasterizer.
    Cpu,
    /// The GPU; an error when there is no adapter.
    Wgpu,
    /// The GPU when the `wgpu` feature is on and a hardware adapter exists, else the CPU.
    #[default]
    Auto,
}

impl std::str::FromStr for BackendChoice {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "cpu" => Ok(BackendChoice::Cpu),
            "wgpu" | "gpu" => Ok(BackendChoice::Wgpu),
            "auto" => Ok(BackendChoice::Auto),
            _ => Err(Error::Backend(format!("unknown backend `{s}`: expected cpu, wgpu or auto"))),
        }
    }
}

/// The selected backend, and a note when `auto` fell back.
pub struct Selected {
    /// The backend.
    pub backend: Box<dyn Backend>,
    /// Set when the choice was `auto` and the GPU was not usable: why, and that the CPU is used.
    pub fallback: Option<String>,
}

#[cfg(feature = "cpu")]
fn cpu() -> Result<Selected, Error> {
    Ok(Selected { backend: Box::new(raster_cpu::Renderer::new()), fallback: None })
}

#[cfg(not(feature = "cpu"))]
fn cpu() -> Result<Selected, Error> {
    Err(Error::Backend("this kappa was built without the cpu backend (enable the `cpu` feature)".into()))
}

#[cfg(feature = "wgpu")]
fn wgpu() -> Result<Selected, Error> {
    let r = render_wgpu::Renderer::new()?;
    Ok(Selected { backend: Box::new(r), fallback: None })
}

#[cfg(not(feature = "wgpu"))]
fn wgpu() -> Result<Selected, Error> {
    Err(Error::Backend("this kappa was built without the wgpu backend (rebuild with `--features wgpu`)".into()))
}

/// True for adapters that rasterize on the CPU (Mesa's llvmpipe/lavapipe, SwiftShader, WARP):
/// `auto` prefers kappa's own CPU backend to them.
pub(crate) fn is_software(description: &str) -> bool {
    let d = description.to_ascii_lowercase();
    ["llvmpipe", "lavapipe", "swiftshader", "basic render"].iter().any(|s| d.contains(s))
}

/// The `auto` choice, for any pair of constructors: the GPU result unless it failed or is a
/// software rasterizer, in which case the CPU one (when the `cpu` feature is on), with the note
/// saying why. `describe` names what the GPU constructor built (its adapter).
pub(crate) fn choose_auto<T>(
    gpu: impl FnOnce() -> Result<T, Error>,
    describe: impl Fn(&T) -> String,
    cpu: impl FnOnce() -> Result<T, Error>,
) -> Result<(T, Option<String>), Error> {
    match gpu() {
        Ok(g) if cfg!(feature = "cpu") && is_software(&describe(&g)) => {
            let note = format!(
                "the only GPU adapter is a software rasterizer ({}); using the cpu backend instead",
                describe(&g)
            );
            drop(g);
            Ok((cpu()?, Some(note)))
        }
        Ok(g) => Ok((g, None)),
        Err(e) if cfg!(feature = "cpu") => {
            Ok((cpu()?, Some(format!("wgpu not used ({e}); falling back to the cpu backend"))))
        }
        Err(e) => Err(e),
    }
}

/// Creates the backend `choice` asks for: `auto` takes the GPU when the `wgpu` feature is on
/// and a hardware adapter exists, and otherwise the CPU backend, saying why in
/// [`Selected::fallback`].
pub fn select_backend(choice: BackendChoice) -> Result<Selected, Error> {
    match choice {
        BackendChoice::Cpu => cpu(),
        BackendChoice::Wgpu => wgpu(),
        BackendChoice::Auto if !cfg!(feature = "wgpu") => cpu(),
        BackendChoice::Auto => {
            let (mut s, note) = choose_auto(wgpu, |s| s.backend.description(), cpu)?;
            s.fallback = note;
            Ok(s)
        }
    }
}
