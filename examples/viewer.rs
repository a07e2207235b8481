//! The interactive viewer: opens a window and draws a frame through render-wgpu on every redraw.
//!
//! ```text
//! cargo run --release --example viewer --features wgpu -- [SCENE.toml | MODEL.gltf] [--frames N]
//! ```
//!
//! Without a file it shows `assets/scenes/showcase.toml` with the camera orbiting. With a scene
//! file or glTF model it renders that scene. The scene is re-gathered at the window's size every
//! frame.
//! Escape or closing the window quits; `--frames N` quits after N presented frames (for tests).

use material::{Camera, Frame};
use render_wgpu::{Presented, Renderer, WindowSurface};
use scene::glam::Quat;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// The scene shown when no file is given.
const DEFAULT_SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenes/showcase.toml");

/// Gathers the scene at the window's size; without a file given, the camera orbits the target.
fn frame(scene: &mut scene::Scene, orbit: bool, width: u32, height: u32, n: u64) -> Frame {
    scene.set_size(width, height);
    if orbit {
        for camera in scene.world.query_mut::<&mut Camera>() {
            let offset = camera.eye - camera.target;
            let rotated = Quat::from_rotation_y(0.01) * offset;
            camera.eye = camera.target + if n == 0 { offset } else { rotated };
        }
    }
    scene.frame()
}

/// The window and what draws into it.
struct Gpu {
    window: Arc<Window>,
    renderer: Renderer,
    surface: WindowSurface<'static>,
}

struct Viewer {
    scene: scene::Scene,
    orbit: bool,
    gpu: Option<Gpu>,
    presented: u64,
    max_frames: Option<u64>,
    error: Option<String>,
}

impl Viewer {
    fn fail(&mut self, event_loop: &ActiveEventLoop, error: String) {
        self.error = Some(error);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Gpu, String> {
        let attributes = Window::default_attributes().with_title("kappa viewer");
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| format!("cannot open a window: {e}"))?);
        let (renderer, surface) = Renderer::for_window(window.clone()).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let surface = WindowSurface::new(&renderer, surface, size.width, size.height).map_err(|e| e.to_string())?;
        eprintln!("kappa viewer: {} ({:?})", renderer.adapter_name(), surface.format());
        Ok(Gpu { window, renderer, surface })
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gpu) = self.gpu.as_mut() else { return };
        let (width, height) = gpu.surface.size();
        let frame = frame(&mut self.scene, self.orbit, width, height, self.presented);
        match gpu.renderer.render_to_surface(&frame, &mut gpu.surface) {
            Ok(Presented::Shown) => self.presented += 1,
            Ok(Presented::Skipped(_)) => {}
            Err(e) => return self.fail(event_loop, e.to_string()),
        }
        if self.max_frames.is_some_and(|max| self.presented >= max) {
            event_loop.exit();
            return;
        }
        gpu.window.request_redraw();
    }
}

impl ApplicationHandler for Viewer {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(gpu) => {
                gpu.window.request_redraw();
                self.gpu = Some(gpu);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed && event.logical_key == Key::Named(NamedKey::Escape) =>
            {
                event_loop.exit()
            }
            WindowEvent::Resized(size) => {
                let resized = self.gpu.as_mut().map(|gpu| gpu.surface.resize(&gpu.renderer, size.width, size.height));
                if let Some(Err(e)) = resized {
                    self.fail(event_loop, e.to_string());
                }
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
    }
}

fn parse_args() -> Result<(Option<PathBuf>, Option<u64>), String> {
    let mut path = None;
    let mut frames = None;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--frames" {
            let v = args.next().ok_or("--frames needs a number")?;
            frames = Some(v.parse::<u64>().map_err(|e| format!("--frames {v}: {e}"))?);
        } else if a.starts_with("--") {
            return Err(format!("unknown option {a}; usage: viewer [SCENE.toml | MODEL.gltf] [--frames N]"));
        } else {
            path = Some(PathBuf::from(a));
        }
    }
    Ok((path, frames))
}

fn main() -> ExitCode {
    let run = || -> Result<(), String> {
        let (path, max_frames) = parse_args()?;
        let orbit = path.is_none();
        let path = path.unwrap_or_else(|| PathBuf::from(DEFAULT_SCENE));
        let scene = scene::Scene::load(&path).map_err(|e| e.to_string())?;
        let event_loop = EventLoop::new().map_err(|e| format!("cannot start the window system: {e}"))?;
        let mut viewer = Viewer { scene, orbit, gpu: None, presented: 0, max_frames, error: None };
        event_loop.run_app(&mut viewer).map_err(|e| e.to_string())?;
        match viewer.error {
            Some(e) => Err(e),
            None => {
                eprintln!("kappa viewer: {} frames presented", viewer.presented);
                Ok(())
            }
        }
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("kappa viewer: {e}");
            ExitCode::FAILURE
        }
    }
}
