//! The images of a glTF file: their declared sizes, read from their headers only (nothing is
//! decoded), against [`Limits::image_pixels`], so that an image claiming 10¹⁰ pixels is refused
//! before any decoder sees it.

use gltf::Document;
use std::io::Cursor;
use std::path::Path;

use super::uri;
use crate::error::ErrorKind;
use crate::limits::Limits;

/// How many bytes of an image file are read to find its size.
const HEADER_BYTES: u64 = 64 * 1024;

/// The width and height in an image's header, `None` when the format is not recognised.
pub fn header_size(bytes: &[u8]) -> Option<(u32, u32)> {
    image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().ok()?.into_dimensions().ok()
}

/// Checks every image's declared size against `limits`; images that cannot be read, or whose
/// header is not understood, are noted in `unreadable` (textures are not drawn, so they are not
/// an error).
pub fn check(
    doc: &Document,
    buffers: &[Vec<u8>],
    dir: &Path,
    limits: &Limits,
    unreadable: &mut Vec<String>,
) -> Result<(), (ErrorKind, String, String)> {
    // Read from the JSON: the gltf crate's `Image::source` unwraps a `uri` or a `mimeType` that
    // may be missing (a panic found by fuzzing: `image_without_source.gltf`).
    for (i, img) in doc.as_json().images.iter().enumerate() {
        let place = format!("images[{i}]");
        let bytes = match (&img.buffer_view, &img.uri) {
            (Some(view), _) => {
                let Some(view) = doc.views().nth(view.value()) else {
                    unreadable.push(format!("{place}: bufferView {} does not exist", view.value()));
                    continue;
                };
                let data = buffers.get(view.buffer().index()).map(Vec::as_slice).unwrap_or_default();
                data.get(view.offset()..view.offset().saturating_add(view.length())).unwrap_or_default().to_vec()
            }
            // An image that cannot be read (missing, or a URI that would leave the folder, which
            // is then not read at all) is not drawn anyway: noted, not an error.
            (None, Some(uri)) => match uri::resolve(uri, dir, HEADER_BYTES) {
                Ok(bytes) => bytes,
                Err(why) => {
                    unreadable.push(format!("{place}: {why}"));
                    continue;
                }
            },
            (None, None) => {
                unreadable.push(format!("{place}: has neither a uri nor a bufferView"));
                continue;
            }
        };
        match header_size(&bytes) {
            Some((w, h)) => {
                let pixels = w as u64 * h as u64;
                Limits::check("image_pixels", &format!("pixels ({w}×{h})"), pixels, limits.image_pixels)
                    .map_err(|r| (ErrorKind::Limit, place, r))?;
            }
            None => unreadable.push(format!("{place}: not a PNG or JPEG image kappa can read")),
        }
    }
    Ok(())
}
