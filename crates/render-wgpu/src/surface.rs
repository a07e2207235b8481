//! Drawing into a window surface (the viewer).

use crate::GpuError;
use crate::Renderer;
use crate::context::instance;
use material::Frame;

/// A configured window surface.
#[derive(Debug)]
pub struct WindowSurface<'w> {
    surface: wgpu::Surface<'w>,
    config: wgpu::SurfaceConfiguration,
}

/// What became of one frame drawn into a surface.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Presented {
    /// The frame was drawn and presented.
    Shown,
    /// The surface gave no texture this time (timeout, occluded, outdated: it was reconfigured);
    /// draw again on the next redraw.
    Skipped(&'static str),
}

impl Renderer {
    /// A renderer for a window, and the window's surface. `target` is, for example, an
    /// `Arc<winit::window::Window>`.
    pub fn for_window<'w>(
        target: impl Into<wgpu::SurfaceTarget<'w>>,
    ) -> Result<(Renderer, wgpu::Surface<'w>), GpuError> {
        let instance = instance();
        let surface = instance.create_surface(target).map_err(|e| GpuError::Surface(e.to_string()))?;
        let renderer = Renderer::for_surface(instance, &surface)?;
        Ok((renderer, surface))
    }

    /// Draws `frame` (at the surface's size) into the surface's next texture and presents it.
    pub fn render_to_surface(&mut self, frame: &Frame, target: &mut WindowSurface<'_>) -> Result<Presented, GpuError> {
        self.gpu.check_lost()?;
        let texture = match target.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t) | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Timeout => return Ok(Presented::Skipped("timeout")),
            wgpu::CurrentSurfaceTexture::Occluded => return Ok(Presented::Skipped("occluded")),
            wgpu::CurrentSurfaceTexture::Outdated => {
                target.surface.configure(&self.gpu.device, &target.config);
                return Ok(Presented::Skipped("outdated"));
            }
            wgpu::CurrentSurfaceTexture::Lost => return Err(GpuError::Surface("the surface was lost".into())),
            wgpu::CurrentSurfaceTexture::Validation => {
                self.gpu.take_errors()?;
                return Err(GpuError::Surface("validation error acquiring the surface texture".into()));
            }
        };
        let view = texture.texture.create_view(&wgpu::TextureViewDescriptor::default());
        let (width, height) = target.size();
        let result = if (frame.output.width, frame.output.height) == (width, height) {
            self.render_to_view(frame, &view, target.config.format)
        } else {
            let mut sized = frame.clone();
            (sized.output.width, sized.output.height) = (width, height);
            self.render_to_view(&sized, &view, target.config.format)
        };
        drop(view);
        result?;
        self.gpu.queue.present(texture);
        self.gpu.take_errors()?;
        Ok(Presented::Shown)
    }
}

impl<'w> WindowSurface<'w> {
    /// Configures `surface` (from [`Renderer::for_window`]) at `width × height` (at least 1×1),
    /// preferring an sRGB format.
    pub fn new(renderer: &Renderer, surface: wgpu::Surface<'w>, width: u32, height: u32) -> Result<Self, GpuError> {
        let (width, height) = (width.max(1), height.max(1));
        let mut config = surface.get_default_config(renderer.adapter(), width, height).ok_or_else(|| {
            GpuError::Surface(format!("adapter {} cannot present to this window", renderer.adapter_name()))
        })?;
        let caps = surface.get_capabilities(renderer.adapter());
        if let Some(f) = caps.formats.iter().find(|f| f.is_srgb()) {
            config.format = *f;
        }
        let limit = renderer.device().limits().max_texture_dimension_2d;
        (config.width, config.height) = (width.min(limit), height.min(limit));
        config.present_mode = wgpu::PresentMode::AutoVsync;
        surface.configure(renderer.device(), &config);
        renderer.gpu.take_errors()?;
        Ok(WindowSurface { surface, config })
    }

    /// Reconfigures the surface after the window was resized (zero sizes are ignored).
    pub fn resize(&mut self, renderer: &Renderer, width: u32, height: u32) -> Result<(), GpuError> {
        if width == 0 || height == 0 {
            return Ok(());
        }
        let limit = renderer.device().limits().max_texture_dimension_2d;
        (self.config.width, self.config.height) = (width.min(limit), height.min(limit));
        self.surface.configure(renderer.device(), &self.config);
        renderer.gpu.take_errors()
    }

    /// The configured size.
    pub fn size(&self) -> (u32, u32) {
        (self.config.width, self.config.height)
    }

    /// The configured texture format.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.config.format
    }
}
