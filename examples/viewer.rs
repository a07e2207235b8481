//! The interactive viewer: opens a window and draws a frame through render-wgpu on every redraw.
//!
//! ```text
//! cargo run --release --example viewer --features wgpu -- [SCENE.toml | MODEL.gltf] [--frames N]
//! ```
//!
//! Without a file it shows a built-in scene (a sphere and a floor under an orbiting light). With a
//! scene file or glTF model it renders that scene, re-gathered at the window's size every frame.
//! Escape or closing the window quits; `--frames N` quits after N presented frames (for tests).

use lighting_math::{Attenuation, Light};
use material::{Camera, Draw, Frame, Material, Mesh, Output, ShadingMode};
use render_wgpu::{Presented, Renderer, WindowSurface};
use scene::glam::{Mat4, Vec3};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// Where frames come from.
enum Source {
    /// The built-in scene, animated by the frame number.
    Demo { sphere: Arc<Mesh>, floor: Arc<Mesh> },
    /// A loaded scene file or glTF model.
    Loaded(Box<scene::Scene>),
}

impl Source {
    fn frame(&mut self, width: u32, height: u32, n: u64) -> Frame {
        match self {
            Source::Loaded(s) => {
                s.set_size(width, height);
                s.frame().0
            }
            Source::Demo { sphere, floor } => demo_frame(sphere, floor, width, height, n),
        }
    }
}

fn uv_sphere(segments: u32, rings: u32) -> Mesh {
    let mut m = Mesh::default();
    for i in 0..=rings {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        for j in 0..=segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), -theta.sin() * phi.sin());
            m.positions.push(n);
            m.normals.push(n);
        }
    }
    let row = segments + 1;
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (i * row + j, (i + 1) * row + j, (i + 1) * row + j + 1, i * row + j + 1);
            m.indices.extend([a, b, d, d, b, c]);
        }
    }
    m
}

fn floor() -> Mesh {
    Mesh {
        positions: vec![
            Vec3::new(-4.0, 0.0, -4.0),
            Vec3::new(-4.0, 0.0, 4.0),
            Vec3::new(4.0, 0.0, 4.0),
            Vec3::new(4.0, 0.0, -4.0),
        ],
        normals: vec![Vec3::Y; 4],
        colors: Some(vec![Vec3::new(1.0, 0.6, 0.6), Vec3::new(0.6, 1.0, 0.6), Vec3::new(0.6, 0.6, 1.0), Vec3::ONE]),
        indices: vec![0, 1, 2, 0, 2, 3],
    }
}

fn demo_frame(sphere: &Arc<Mesh>, floor: &Arc<Mesh>, width: u32, height: u32, n: u64) -> Frame {
    let t = n as f32 * 0.02;
    let gold = Material::preset("gold").unwrap_or_default();
    let lamp = Light::point(Vec3::new(3.0 * t.cos(), 2.5, 3.0 * t.sin()), Vec3::ONE, 6.0)
        .with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.2, quadratic: 0.1 });
    Frame {
        camera: Camera { eye: Vec3::new(0.0, 2.0, 6.0), target: Vec3::new(0.0, 0.5, 0.0), ..Camera::default() },
        output: Output { width, height, background: Vec3::new(0.02, 0.02, 0.04), ..Output::default() },
        lights: vec![lamp, Light::ambient(Vec3::ONE, 0.15)],
        draws: vec![
            Draw {
                mesh: sphere.clone(),
                transform: Mat4::from_translation(Vec3::Y),
                material: gold,
                shading: ShadingMode::Phong,
            },
            Draw {
                mesh: floor.clone(),
                transform: Mat4::IDENTITY,
                material: Material::default(),
                shading: ShadingMode::Gouraud,
            },
        ],
        ..Frame::default()
    }
}

/// The window and what draws into it.
struct Gpu {
    window: Arc<Window>,
    renderer: Renderer,
    surface: WindowSurface<'static>,
}

struct Viewer {
    source: Source,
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
        let frame = self.source.frame(width, height, self.presented);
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
        let source = match path {
            Some(p) => Source::Loaded(Box::new(scene::Scene::load(&p).map_err(|e| e.to_string())?)),
            None => Source::Demo { sphere: Arc::new(uv_sphere(48, 24)), floor: Arc::new(floor()) },
        };
        let event_loop = EventLoop::new().map_err(|e| format!("cannot start the window system: {e}"))?;
        let mut viewer = Viewer { source, gpu: None, presented: 0, max_frames, error: None };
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
