//! Presenting frames to a window: raster-cpu through softbuffer, render-wgpu through its
//! surface. The backends know nothing of windows; this is the layer above them.

use crate::{BackendChoice, Error};
use material::{Frame, Rendered};
use std::sync::Arc;
use winit::window::Window;

fn window_error(what: &str, e: impl std::fmt::Display) -> Error {
    Error::Window(format!("{what}: {e}"))
}

/// A window's softbuffer: RGBA8 images copied into the window.
pub(super) struct Blit(softbuffer::Surface<Arc<Window>, Arc<Window>>);

impl Blit {
    pub fn new(window: &Arc<Window>) -> Result<Blit, Error> {
        let context = softbuffer::Context::new(window.clone()).map_err(|e| window_error("softbuffer", e))?;
        let surface = softbuffer::Surface::new(&context, window.clone()).map_err(|e| window_error("softbuffer", e))?;
        Ok(Blit(surface))
    }

    /// Shows `image` (the window takes its size); false for an empty image.
    pub fn show(&mut self, image: &Rendered) -> Result<bool, Error> {
        let (Some(w), Some(h)) = (std::num::NonZeroU32::new(image.width), std::num::NonZeroU32::new(image.height))
        else {
            return Ok(false);
        };
        self.0.resize(w, h).map_err(|e| window_error("softbuffer resize", e))?;
        let mut buffer = self.0.buffer_mut().map_err(|e| window_error("softbuffer buffer", e))?;
        for (dst, px) in buffer.iter_mut().zip(image.rgba8.chunks_exact(4)) {
            *dst = (px[0] as u32) << 16 | (px[1] as u32) << 8 | px[2] as u32;
        }
        buffer.present().map_err(|e| window_error("softbuffer present", e))?;
        Ok(true)
    }

    /// What the window shows, read back from the window system (X11), as a `width`×`height`
    /// image; `None` where the platform cannot read a window back (Wayland, macOS). Right after
    /// the window opens it may not be shown yet, and the pixels read back then are not the
    /// picture: callers compare.
    pub fn read_back(&mut self, width: u32, height: u32) -> Option<Rendered> {
        let pixels = self.0.fetch().ok()?;
        if pixels.len() != (width as usize) * (height as usize) {
            return None;
        }
        let rgba8 = pixels.iter().flat_map(|&p| [(p >> 16) as u8, (p >> 8) as u8, p as u8, 255]).collect();
        Some(Rendered { width, height, rgba8, ..Rendered::default() })
    }
}

/// A backend bound to a window.
pub(super) enum Presenter {
    /// raster-cpu renders into an image, copied into the window's softbuffer.
    #[cfg(feature = "cpu")]
    Cpu { renderer: Box<raster_cpu::Renderer>, blit: Blit, image: Rendered },
    /// render-wgpu renders into the window's surface.
    #[cfg(feature = "wgpu")]
    Gpu { renderer: Box<render_wgpu::Renderer>, surface: Box<render_wgpu::WindowSurface<'static>> },
}

impl Presenter {
    /// The presenter `choice` asks for on `window`, and a note when `auto` fell back.
    pub fn open(window: &Arc<Window>, choice: BackendChoice) -> Result<(Presenter, Option<String>), Error> {
        match choice {
            BackendChoice::Cpu => Ok((Presenter::cpu(window)?, None)),
            BackendChoice::Wgpu => Ok((Presenter::gpu(window)?, None)),
            BackendChoice::Auto if !cfg!(feature = "wgpu") => Ok((Presenter::cpu(window)?, None)),
            BackendChoice::Auto => crate::backend::choose_auto(
                || Presenter::gpu(window),
                Presenter::description,
                || Presenter::cpu(window),
            ),
        }
    }

    /// The other backend's presenter, for a switch at run time.
    pub fn other(&self, window: &Arc<Window>) -> Result<Presenter, Error> {
        match self.name() {
            "cpu" => Presenter::gpu(window),
            _ => Presenter::cpu(window),
        }
    }

    #[cfg(feature = "cpu")]
    fn cpu(window: &Arc<Window>) -> Result<Presenter, Error> {
        Ok(Presenter::Cpu {
            renderer: Box::new(raster_cpu::Renderer::new()),
            blit: Blit::new(window)?,
            image: Rendered::default(),
        })
    }

    #[cfg(not(feature = "cpu"))]
    fn cpu(_: &Arc<Window>) -> Result<Presenter, Error> {
        Err(Error::Backend("this kappa was built without the cpu backend (enable the `cpu` feature)".into()))
    }

    #[cfg(feature = "wgpu")]
    fn gpu(window: &Arc<Window>) -> Result<Presenter, Error> {
        let (renderer, surface) = render_wgpu::Renderer::for_window(window.clone())?;
        let size = window.inner_size();
        let surface = render_wgpu::WindowSurface::new(&renderer, surface, size.width, size.height)?;
        Ok(Presenter::Gpu { renderer: Box::new(renderer), surface: Box::new(surface) })
    }

    #[cfg(not(feature = "wgpu"))]
    fn gpu(_: &Arc<Window>) -> Result<Presenter, Error> {
        Err(Error::Backend("this kappa was built without the wgpu backend (rebuild with `--features wgpu`)".into()))
    }

    /// `cpu` or `wgpu`.
    pub fn name(&self) -> &'static str {
        match self {
            #[cfg(feature = "cpu")]
            Presenter::Cpu { .. } => "cpu",
            #[cfg(feature = "wgpu")]
            Presenter::Gpu { .. } => "wgpu",
        }
    }

    /// What runs the work, as [`crate::Backend::description`] says it.
    pub fn description(&self) -> String {
        use crate::Backend;
        match self {
            #[cfg(feature = "cpu")]
            Presenter::Cpu { renderer, .. } => renderer.description(),
            #[cfg(feature = "wgpu")]
            Presenter::Gpu { renderer, .. } => renderer.description(),
        }
    }

    /// Draws `frame` (whose output is the window's size) and shows it. False when the window
    /// system gave nothing to draw into this time (drawn again on the next redraw).
    pub fn present(&mut self, frame: &Frame) -> Result<bool, Error> {
        match self {
            #[cfg(feature = "cpu")]
            Presenter::Cpu { renderer, blit, image } => {
                renderer.render_into(frame, image)?;
                blit.show(image)
            }
            #[cfg(feature = "wgpu")]
            Presenter::Gpu { renderer, surface } => {
                let (w, h) = surface.size();
                if (w, h) != (frame.output.width, frame.output.height) {
                    surface.resize(renderer, frame.output.width, frame.output.height)?;
                }
                Ok(renderer.render_to_surface(frame, surface)? == render_wgpu::Presented::Shown)
            }
        }
    }

    /// The picture of `frame` as the window shows it: on the CPU the window's pixels read back
    /// (where the window system allows, else the pixels presented last); on the GPU the same
    /// frame drawn by the same renderer into an image (a surface cannot be read back).
    /// The second value is true when the pixels were read back from the window.
    #[cfg_attr(not(feature = "wgpu"), allow(unused_variables))]
    pub fn screenshot(&mut self, frame: &Frame) -> Result<(Rendered, bool), Error> {
        match self {
            #[cfg(feature = "cpu")]
            Presenter::Cpu { image, blit, .. } => Ok(match blit.read_back(image.width, image.height) {
                // The window may not be mapped yet (X keeps no pixels of an unmapped window):
                // the read-back counts only when it shows what was presented.
                Some(shot) if shot.rgba8 == image.rgba8 => (shot, true),
                _ => (image.clone(), false),
            }),
            #[cfg(feature = "wgpu")]
            Presenter::Gpu { renderer, .. } => Ok((renderer.render(frame)?, false)),
        }
    }
}
