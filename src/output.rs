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

/// Writes an RGBA8 image as PNG, atomically: into a temporary file beside `path`, renamed into
/// place once complete, so that a failure never leaves a truncated file (nor destroys the file
/// that was there).
pub fn save_png(image: &Rendered, path: &Path) -> Result<(), Error> {
    let err = |reason: String| Error::Write { path: path.to_path_buf(), reason };
    let buf = image::RgbaImage::from_raw(image.width, image.height, image.rgba8.clone())
        .ok_or_else(|| err("the pixel buffer does not match the image size".into()))?;
    let name = path.file_name().ok_or_else(|| err("not a file name".into()))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let written = buf.save_with_format(&tmp, image::ImageFormat::Png).map_err(|e| e.to_string());
    let renamed = written.and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string()));
    renamed.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        err(e)
    })
}
