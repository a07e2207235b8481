//! Rendering a scene and writing PNGs.

use crate::{Backend, Error};
use material::Rendered;
use scene::{GatherReport, Scene};
use std::path::Path;

/// Gathers the scene's frame and renders it.
pub fn render_scene(scene: &mut Scene, backend: &mut dyn Backend) -> Result<(Rendered, GatherReport), Error> {
    let (frame, report) = scene.frame_report();
    Ok((backend.render(&frame)?, report))
}

/// Writes an RGBA8 image as PNG.
pub fn save_png(image: &Rendered, path: &Path) -> Result<(), Error> {
    let err = |reason: String| Error::Write { path: path.to_path_buf(), reason };
    let buf = image::RgbaImage::from_raw(image.width, image.height, image.rgba8.clone())
        .ok_or_else(|| err("the pixel buffer does not match the image size".into()))?;
    buf.save_with_format(path, image::ImageFormat::Png).map_err(|e| err(e.to_string()))
}
