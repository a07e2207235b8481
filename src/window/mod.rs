//! A window on either backend (feature `window`): [`run`] opens a winit window and, on every
//! frame, calls the game's update function, gathers the scene at the window's size, and
//! presents it (raster-cpu through softbuffer, render-wgpu through its surface).
//!
//! The loop is the small one a game needs:
//!
//! ```no_run
//! use kappa::prelude::*;
//! use kappa::window::{Control, Key, WindowOptions};
//!
//! let mut scene = Scene::new();
//! let ball = scene.world.spawn((MeshHandle::new(shapes::uv_sphere(1.0, 32, 16)), Transform::default(), Material::preset("ruby").unwrap()));
//! scene.world.spawn((LightSource(Light::point(Vec3::new(2.0, 2.0, 3.0), Vec3::ONE, 1.0)),));
//! scene.set_camera(Camera { eye: Vec3::new(0.0, 0.0, 5.0), ..Camera::default() });
//! kappa::window::run(&mut scene, WindowOptions::default(), |scene, input| {
//!     let mut t = scene.world.get::<&mut Transform>(ball).unwrap();
//!     if input.held(Key::Left) {
//!         t.translation.x -= 2.0 * input.dt as f64;
//!     }
//!     if input.held(Key::Right) {
//!         t.translation.x += 2.0 * input.dt as f64;
//!     }
//!     if input.pressed(Key::Char('q')) { Control::Exit } else { Control::Continue }
//! })
//! .unwrap();
//! ```
//!
//! Escape and closing the window end the loop. [`WindowOptions::frames`] ends it after that
//! many frames and [`WindowOptions::screenshot`] then writes the last one as PNG: the window's
//! own pixels where the window system can read them back (X11) and they show the picture
//! presented ([`Summary::read_back`] says so), else the picture presented. The title shows the
//! backend and the frame time.

mod keys;
mod present;

pub use crate::input::{Control, Input, Key};

use crate::{BackendChoice, Error};
use present::Presenter;
use scene::Scene;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::PhysicalKey;
use winit::window::{Window, WindowId};

/// How [`run`] opens its window.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowOptions {
    /// The window title (the backend and frame time are appended).
    pub title: String,
    /// The window's inner size in pixels at start (it may be resized).
    pub size: (u32, u32),
    /// The backend: `Auto` takes a hardware GPU when the `wgpu` feature is on, else the CPU.
    pub backend: BackendChoice,
    /// Stop after this many presented frames.
    pub frames: Option<u64>,
    /// After the last frame, write it here as PNG.
    pub screenshot: Option<PathBuf>,
}

impl Default for WindowOptions {
    fn default() -> Self {
        WindowOptions {
            title: "kappa".into(),
            size: (800, 600),
            backend: BackendChoice::Auto,
            frames: None,
            screenshot: None,
        }
    }
}

/// What a finished [`run`] did.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Summary {
    /// Frames presented.
    pub frames: u64,
    /// The backend of the last frame (`cpu` or `wgpu`).
    pub backend: &'static str,
    /// True when the window's own pixels were read back and showed the picture presented (the
    /// screenshot is then those pixels); false where they could not be read (not X11, the
    /// window not shown yet) or on the GPU (the same frame drawn again off screen).
    pub read_back: bool,
}

/// Runs the game loop in a window until `update` returns [`Control::Exit`], Escape is pressed,
/// the window is closed or [`WindowOptions::frames`] were presented.
///
/// Each frame: `update(scene, input)`, then the scene's image size follows the window, then
/// [`Scene::frame`] is drawn and presented. Must be called from the main thread (winit's rule).
pub fn run<F>(scene: &mut Scene, options: WindowOptions, update: F) -> Result<Summary, Error>
where
    F: FnMut(&mut Scene, &Input) -> Control,
{
    let event_loop = event_loop()?;
    let mut app = App {
        scene,
        options,
        update,
        open: None,
        events: Events::default(),
        start: Instant::now(),
        presented: 0,
        title_at: 0.0,
        read_back: false,
        error: None,
    };
    event_loop.run_app(&mut app).map_err(|e| Error::Window(e.to_string()))?;
    if let Some(e) = app.error {
        return Err(e);
    }
    let backend = app.open.as_ref().map_or("none", |o| o.presenter.name());
    Ok(Summary { frames: app.presented, backend, read_back: app.read_back })
}

struct Open {
    window: Arc<Window>,
    presenter: Presenter,
}

/// Turns window events into [`Input`].
#[derive(Default)]
struct Events {
    input: Input,
    /// Left, and right or middle, mouse buttons held.
    buttons: [bool; 2],
    cursor: Option<(f64, f64)>,
}

impl Events {
    /// Records `event`; true when it asks to quit (Escape, closing the window).
    fn record(&mut self, event: &WindowEvent) -> bool {
        match event {
            WindowEvent::CloseRequested => return true,
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else { return false };
                let Some(key) = keys::key(code) else { return false };
                match event.state {
                    ElementState::Pressed if key == Key::Escape => return true,
                    ElementState::Pressed => self.input.press(key),
                    ElementState::Released => self.input.release(key),
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let i = match button {
                    MouseButton::Left => 0,
                    MouseButton::Right | MouseButton::Middle => 1,
                    _ => return false,
                };
                self.buttons[i] = *state == ElementState::Pressed;
            }
            WindowEvent::CursorMoved { position, .. } => {
                if let Some((x, y)) = self.cursor {
                    let d = scene::glam::Vec2::new((position.x - x) as f32, (position.y - y) as f32);
                    if self.buttons[0] {
                        self.input.drag += d;
                    } else if self.buttons[1] {
                        self.input.pan += d;
                    }
                }
                self.cursor = Some((position.x, position.y));
            }
            WindowEvent::MouseWheel { delta, .. } => {
                self.input.scroll += match delta {
                    MouseScrollDelta::LineDelta(_, y) => *y,
                    MouseScrollDelta::PixelDelta(p) => p.y as f32 / 40.0,
                };
            }
            _ => {}
        }
        false
    }
}

fn create_window(event_loop: &ActiveEventLoop, options: &WindowOptions) -> Result<Arc<Window>, Error> {
    let (w, h) = options.size;
    let attributes = Window::default_attributes()
        .with_title(options.title.clone())
        .with_inner_size(winit::dpi::PhysicalSize::new(w.max(1), h.max(1)));
    let window =
        event_loop.create_window(attributes).map_err(|e| Error::Window(format!("cannot open a window: {e}")))?;
    Ok(Arc::new(window))
}

fn event_loop() -> Result<EventLoop<()>, Error> {
    EventLoop::new().map_err(|e| Error::Window(format!("cannot start the window system: {e}")))
}

struct App<'s, F> {
    scene: &'s mut Scene,
    options: WindowOptions,
    update: F,
    open: Option<Open>,
    events: Events,
    start: Instant,
    presented: u64,
    /// When the title was last updated (seconds since the start).
    title_at: f32,
    read_back: bool,
    error: Option<Error>,
}

impl<F: FnMut(&mut Scene, &Input) -> Control> App<'_, F> {
    fn fail(&mut self, event_loop: &ActiveEventLoop, e: Error) {
        self.error = Some(e);
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<Open, Error> {
        let window = create_window(event_loop, &self.options)?;
        let (presenter, note) = Presenter::open(&window, self.options.backend)?;
        if let Some(note) = note {
            eprintln!("kappa: {note}");
        }
        Ok(Open { window, presenter })
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        let Some(open) = self.open.as_mut() else { return Ok(()) };
        let size = open.window.inner_size();
        let (w, h) = (size.width.max(1), size.height.max(1));
        let began = Instant::now();
        let input = &mut self.events.input;
        input.begin_frame(self.start.elapsed().as_secs_f32(), (w, h));
        input.backend = open.presenter.name();
        let control = (self.update)(self.scene, input);
        let out = self.scene.settings.output;
        if (out.width, out.height) != (w, h) {
            self.scene.set_size(w, h);
        }
        let frame = self.scene.frame();
        if open.presenter.present(&frame)? {
            self.presented += 1;
        }
        self.events.input.end_frame();
        let now = self.start.elapsed().as_secs_f32();
        if now - self.title_at > 0.5 || self.presented == 1 {
            self.title_at = now;
            let ms = began.elapsed().as_secs_f64() * 1e3;
            open.window.set_title(&format!("{} — {} — {ms:.1} ms", self.options.title, open.presenter.description()));
        }
        let done = self.options.frames.is_some_and(|n| self.presented >= n);
        if done && let Some(path) = &self.options.screenshot {
            let (shot, read_back) = open.presenter.screenshot(&frame)?;
            self.read_back = read_back;
            crate::save_png(&shot, path)?;
        }
        match control {
            Control::Exit => event_loop.exit(),
            _ if done => event_loop.exit(),
            Control::SwitchBackend => match open.presenter.other(&open.window) {
                Ok(p) => open.presenter = p,
                Err(e) => eprintln!("kappa: cannot switch the backend: {e}"),
            },
            Control::Continue => {}
        }
        open.window.request_redraw();
        Ok(())
    }
}

impl<F: FnMut(&mut Scene, &Input) -> Control> ApplicationHandler for App<'_, F> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.open.is_some() {
            return;
        }
        match self.open(event_loop) {
            Ok(open) => {
                open.window.request_redraw();
                self.open = Some(open);
            }
            Err(e) => self.fail(event_loop, e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.events.record(&event) {
            return event_loop.exit();
        }
        if let WindowEvent::RedrawRequested = event
            && let Err(e) = self.redraw(event_loop)
        {
            self.fail(event_loop, e);
        }
    }
}

/// Shows pictures in a window (copied through softbuffer, whichever backend drew them) until
/// `draw` returns [`Control::Exit`], Escape, the window closing or [`WindowOptions::frames`]:
/// each frame, `draw(input, image)` fills `image` (reused from frame to frame; the window
/// takes its size). [`WindowOptions::backend`] is not used: `draw` renders as it likes.
pub fn show<F>(options: WindowOptions, draw: F) -> Result<Summary, Error>
where
    F: FnMut(&Input, &mut material::Rendered) -> Control,
{
    let mut app = Show {
        options,
        draw,
        open: None,
        image: material::Rendered::default(),
        events: Events::default(),
        start: Instant::now(),
        presented: 0,
        read_back: false,
        error: None,
    };
    event_loop()?.run_app(&mut app).map_err(|e| Error::Window(e.to_string()))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(Summary { frames: app.presented, backend: "image", read_back: app.read_back }),
    }
}

struct Show<F> {
    options: WindowOptions,
    draw: F,
    open: Option<(Arc<Window>, present::Blit)>,
    image: material::Rendered,
    events: Events,
    start: Instant,
    presented: u64,
    read_back: bool,
    error: Option<Error>,
}

impl<F: FnMut(&Input, &mut material::Rendered) -> Control> Show<F> {
    fn redraw(&mut self, event_loop: &ActiveEventLoop) -> Result<(), Error> {
        let Some((window, blit)) = self.open.as_mut() else { return Ok(()) };
        let size = window.inner_size();
        let input = &mut self.events.input;
        input.begin_frame(self.start.elapsed().as_secs_f32(), (size.width.max(1), size.height.max(1)));
        input.backend = "image";
        let control = (self.draw)(input, &mut self.image);
        if blit.show(&self.image)? {
            self.presented += 1;
        }
        self.events.input.end_frame();
        let done = self.options.frames.is_some_and(|n| self.presented >= n);
        if done && let Some(path) = &self.options.screenshot {
            // The window's pixels where the window system can read them back.
            // The read-back counts only when the window shows the picture (it may not be
            // mapped yet); otherwise the picture handed to it is written.
            let shot = blit.read_back(self.image.width, self.image.height).filter(|s| s.rgba8 == self.image.rgba8);
            self.read_back = shot.is_some();
            crate::save_png(shot.as_ref().unwrap_or(&self.image), path)?;
        }
        if done || control == Control::Exit {
            event_loop.exit();
        }
        window.request_redraw();
        Ok(())
    }
}

impl<F: FnMut(&Input, &mut material::Rendered) -> Control> ApplicationHandler for Show<F> {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.open.is_some() {
            return;
        }
        let opened = create_window(event_loop, &self.options).and_then(|w| Ok((w.clone(), present::Blit::new(&w)?)));
        match opened {
            Ok((window, blit)) => {
                window.request_redraw();
                self.open = Some((window, blit));
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        if self.events.record(&event) {
            return event_loop.exit();
        }
        if let WindowEvent::RedrawRequested = event
            && let Err(e) = self.redraw(event_loop)
        {
            self.error = Some(e);
            event_loop.exit();
        }
    }
}
