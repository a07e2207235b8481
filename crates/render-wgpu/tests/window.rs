//! A winit window with a wgpu surface presents a few frames drawn by the renderer (run under
//! `xvfb-run` in CI). Without a display this skips with a printed reason, and fails instead
//! when `KAPPA_REQUIRE_GPU=1`. No test harness: winit's event loop must own the main thread.

use glam::{Mat4, Vec3};
use lighting_math::Light;
use material::{Draw, Frame, Material, Mesh, Output, ShadingMode};
use render_wgpu::{Presented, Renderer, WindowSurface};
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

const FRAMES: u32 = 5;
const TIMEOUT: Duration = Duration::from_secs(60);

fn frame(width: u32, height: u32, n: u32) -> Frame {
    let mesh = Mesh {
        positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 2],
        ..Default::default()
    };
    Frame {
        output: Output { width, height, ..Output::default() },
        lights: vec![Light::point(Vec3::new(n as f32 * 0.2, 0.0, 2.0), Vec3::ONE, 1.0)],
        draws: vec![Draw {
            mesh: Arc::new(mesh),
            transform: Mat4::IDENTITY,
            material: Material::default(),
            shading: ShadingMode::Phong,
            textures: material::Textures::NONE,
        }],
        ..Frame::default()
    }
}

struct Gpu {
    window: Arc<Window>,
    renderer: Renderer,
    surface: WindowSurface<'static>,
}

#[derive(Default)]
struct App {
    gpu: Option<Gpu>,
    shown: u32,
    skipped: u32,
    resized: bool,
    error: Option<String>,
    started: Option<Instant>,
}

impl App {
    fn open(event_loop: &ActiveEventLoop) -> Result<Gpu, String> {
        let attributes = Window::default_attributes()
            .with_title("render-wgpu window test")
            .with_inner_size(winit::dpi::PhysicalSize::new(160, 120));
        let window = Arc::new(event_loop.create_window(attributes).map_err(|e| format!("create_window: {e}"))?);
        let (renderer, surface) = Renderer::for_window(window.clone()).map_err(|e| e.to_string())?;
        let size = window.inner_size();
        let surface = WindowSurface::new(&renderer, surface, size.width, size.height).map_err(|e| e.to_string())?;
        println!("window: {} presenting {:?} at {:?}", renderer.adapter_name(), surface.format(), surface.size());
        Ok(Gpu { window, renderer, surface })
    }

    fn draw(&mut self, event_loop: &ActiveEventLoop) {
        let Some(gpu) = self.gpu.as_mut() else { return };
        // Half-way through, resize the surface: the next frames must follow the new size.
        if self.shown == FRAMES / 2 && !self.resized {
            self.resized = true;
            if let Err(e) = gpu.surface.resize(&gpu.renderer, 96, 72) {
                self.error = Some(e.to_string());
                return event_loop.exit();
            }
        }
        let (w, h) = gpu.surface.size();
        match gpu.renderer.render_to_surface(&frame(w, h, self.shown), &mut gpu.surface) {
            Ok(Presented::Shown) => self.shown += 1,
            Ok(Presented::Skipped(_)) => self.skipped += 1,
            Err(e) => {
                self.error = Some(e.to_string());
                return event_loop.exit();
            }
        }
        if self.shown >= FRAMES {
            event_loop.exit();
        } else {
            gpu.window.request_redraw();
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        self.started.get_or_insert_with(Instant::now);
        if self.gpu.is_none() {
            match App::open(event_loop) {
                Ok(gpu) => {
                    gpu.window.request_redraw();
                    self.gpu = Some(gpu);
                }
                Err(e) => {
                    self.error = Some(e);
                    event_loop.exit();
                }
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        if let WindowEvent::RedrawRequested = event {
            self.draw(event_loop);
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.started.is_some_and(|t| t.elapsed() > TIMEOUT) {
            self.error = Some(format!("timed out after {TIMEOUT:?} with {} frames shown", self.shown));
            event_loop.exit();
        } else if let Some(gpu) = &self.gpu {
            gpu.window.request_redraw();
        }
    }
}

fn run() -> Result<(), String> {
    let event_loop = EventLoop::new().map_err(|e| format!("event loop: {e}"))?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App::default();
    event_loop.run_app(&mut app).map_err(|e| format!("run_app: {e}"))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    if app.shown < FRAMES {
        return Err(format!("only {} frames shown ({} skipped)", app.shown, app.skipped));
    }
    let size = app.gpu.as_ref().map(|g| g.surface.size());
    if size != Some((96, 72)) {
        return Err(format!("the surface was not resized: {size:?}"));
    }
    println!("window: {} frames shown, {} skipped", app.shown, app.skipped);
    Ok(())
}

fn main() -> ExitCode {
    let required = std::env::var("KAPPA_REQUIRE_GPU").is_ok_and(|v| v == "1");
    let has_display = std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    // `cargo test -- --list` and filters: this test has a single case and ignores them.
    if std::env::args().any(|a| a == "--list") {
        println!("window: test");
        return ExitCode::SUCCESS;
    }
    if !has_display {
        if required {
            eprintln!("window: FAILED: KAPPA_REQUIRE_GPU=1 but there is no display (run under xvfb-run)");
            return ExitCode::FAILURE;
        }
        println!("window: SKIPPED, no DISPLAY or WAYLAND_DISPLAY (run under xvfb-run to test presenting)");
        return ExitCode::SUCCESS;
    }
    match run() {
        Ok(()) => {
            println!("test window ... ok");
            ExitCode::SUCCESS
        }
        Err(e) if !required && Renderer::new().is_err() => {
            println!("window: SKIPPED, no GPU adapter: {e}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("window: FAILED: {e}");
            ExitCode::FAILURE
        }
    }
}
