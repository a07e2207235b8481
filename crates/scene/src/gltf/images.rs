//! Images: where a glTF image's bytes are, their declared sizes (read from the headers only,
//! against [`Limits::image_pixels`], so that an image claiming 10¹⁰ pixels is refused before any
//! decoder sees it), and decoding PNG and JPEG into a [`Texture`] through the `image` crate with
//! its memory limits set.

use gltf::Document;
use image::{ImageFormat, ImageReader};
use material::texture::{ColorSpace, MAX_TEXTURE_SIDE, Texture};
use std::io::Cursor;
use std::path::Path;

use super::uri;
use crate::error::ErrorKind;
use crate::limits::Limits;

/// How many bytes of an image file are read to find its size.
const HEADER_BYTES: u64 = 64 * 1024;

/// The width and height in an image's header, `None` when the format is not recognised.
pub fn header_size(bytes: &[u8]) -> Option<(u32, u32)> {
    ImageReader::new(Cursor::new(bytes)).with_guessed_format().ok()?.into_dimensions().ok()
}

/// The bytes of image `index` and the MIME type declared for them (a `mimeType`, or a data
/// URI's), reading at most `most` bytes of a file beside the asset. Read from the JSON: the
/// gltf crate's `Image::source` unwraps a `uri` or a `mimeType` that may be missing (a panic
/// found by fuzzing: `image_without_source.gltf`).
pub fn source(
    doc: &Document,
    buffers: &[Vec<u8>],
    dir: &Path,
    index: usize,
    most: u64,
) -> Result<(Vec<u8>, Option<String>), String> {
    let img = doc.as_json().images.get(index).ok_or_else(|| format!("image {index} does not exist"))?;
    let declared = img.mime_type.as_ref().map(|m| m.0.clone());
    match (&img.buffer_view, &img.uri) {
        (Some(view), _) => {
            let v =
                doc.views().nth(view.value()).ok_or_else(|| format!("bufferView {} does not exist", view.value()))?;
            let data = buffers.get(v.buffer().index()).map(Vec::as_slice).unwrap_or_default();
            let end = v.offset().saturating_add(v.length());
            let bytes =
                data.get(v.offset()..end).ok_or_else(|| format!("bufferView {} lies past its buffer", v.index()))?;
            Ok((bytes.to_vec(), declared))
        }
        (None, Some(u)) => {
            let data_mime = u.strip_prefix("data:").and_then(|r| r.split([';', ',']).next()).map(str::to_string);
            Ok((uri::resolve(u, dir, most)?, data_mime.or(declared)))
        }
        (None, None) => Err("has neither a uri nor a bufferView".into()),
    }
}

/// Checks every image's declared size against `limits`. Images that cannot be read, or whose
/// header is not understood, are noted in `unreadable`: they are an error only where a drawn
/// material uses them (see [`decode`]).
pub fn check(
    doc: &Document,
    buffers: &[Vec<u8>],
    dir: &Path,
    limits: &Limits,
    unreadable: &mut Vec<String>,
) -> Result<(), (ErrorKind, String, String)> {
    for i in 0..doc.as_json().images.len() {
        let place = format!("images[{i}]");
        // An image that cannot be read (missing, or a URI that would leave the folder, which
        // is then not read at all) is noted, not an error.
        let bytes = match source(doc, buffers, dir, i, HEADER_BYTES) {
            Ok((bytes, _)) => bytes,
            Err(why) => {
                unreadable.push(format!("{place}: {why}"));
                continue;
            }
        };
        match header_size(&bytes) {
            Some((w, h)) => check_pixels(w, h, limits).map_err(|r| (ErrorKind::Limit, place, r))?,
            None => unreadable.push(format!("{place}: not a PNG or JPEG image kappa can read")),
        }
    }
    Ok(())
}

fn check_pixels(w: u32, h: u32, limits: &Limits) -> Result<(), String> {
    Limits::check("image_pixels", &format!("pixels ({w}×{h})"), w as u64 * h as u64, limits.image_pixels)
}

/// Whether `mime` (declared, if at all) names a format kappa decodes. Generic types
/// (`application/octet-stream`) leave it to the content.
fn check_mime(mime: Option<&str>) -> Result<(), String> {
    match mime {
        None | Some("" | "image/png" | "image/jpeg" | "application/octet-stream") => Ok(()),
        Some(other) => Err(format!("MIME type `{other}` is not supported (PNG and JPEG only)")),
    }
}

/// Decodes a PNG or JPEG image into a texture in `space` (level 0 as decoded, RGBA8; grey and
/// RGB images get alpha 1, 16-bit channels are rounded to 8 bits). Before anything is decoded,
/// the header's size is checked: each side at most [`MAX_TEXTURE_SIDE`] (a larger image is an
/// error, not downscaled) and [`Limits::image_side`], the pixels at most
/// [`Limits::image_pixels`]; the decoder runs with `image::Limits` of the same sides and an
/// allocation bound of 8 bytes per allowed pixel. The format is read from the content; a
/// declared MIME type other than PNG or JPEG is refused. The error's kind is
/// [`ErrorKind::Limit`] for a limit and [`ErrorKind::Gltf`] otherwise.
pub fn decode(
    bytes: &[u8],
    mime: Option<&str>,
    space: ColorSpace,
    limits: &Limits,
) -> Result<Texture, (ErrorKind, String)> {
    let bad = |r: String| (ErrorKind::Gltf, r);
    check_mime(mime).map_err(bad)?;
    let reader = ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| bad(e.to_string()))?;
    let format = match reader.format() {
        Some(f @ (ImageFormat::Png | ImageFormat::Jpeg)) => f,
        _ => return Err(bad("not a PNG or JPEG image".into())),
    };
    let name = if format == ImageFormat::Png { "PNG" } else { "JPEG" };
    let (w, h) = header_size(bytes).ok_or_else(|| bad(format!("the {name} header cannot be read")))?;
    if w > MAX_TEXTURE_SIDE || h > MAX_TEXTURE_SIDE {
        return Err(bad(format!("the {name} image is {w}×{h}: each side must be at most {MAX_TEXTURE_SIDE}")));
    }
    let side = limits.image_side.min(MAX_TEXTURE_SIDE);
    Limits::check("image_side", &format!("pixels wide or high ({w}×{h})"), w.max(h) as u64, side as u64)
        .and_then(|()| check_pixels(w, h, limits))
        .map_err(|r| (ErrorKind::Limit, r))?;
    let mut decoder_limits = image::Limits::default();
    decoder_limits.max_image_width = Some(side);
    decoder_limits.max_image_height = Some(side);
    decoder_limits.max_alloc = Some(limits.image_pixels.saturating_mul(8).saturating_add(1 << 20));
    let mut reader = reader;
    reader.limits(decoder_limits);
    let image = reader.decode().map_err(|e| bad(format!("cannot decode the {name} image: {e}")))?;
    let rgba = image.into_rgba8();
    let (w, h) = rgba.dimensions();
    Texture::from_rgba8(w, h, rgba.into_raw(), space).map_err(|e| bad(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2×1 PNG (red, then half-transparent blue), written by the `image` crate.
    fn png() -> Vec<u8> {
        let img = image::RgbaImage::from_raw(2, 1, vec![255, 0, 0, 255, 0, 0, 255, 128]).unwrap();
        let mut out = Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Png).unwrap();
        out.into_inner()
    }

    #[test]
    fn a_png_decodes_to_its_texels() {
        let t = decode(&png(), Some("image/png"), ColorSpace::Linear, &Limits::default()).unwrap();
        assert_eq!((t.width(), t.height(), t.level_count()), (2, 1, 2));
        assert_eq!(t.levels()[0].rgba8, [255, 0, 0, 255, 0, 0, 255, 128]);
    }

    #[test]
    fn a_jpeg_decodes_to_rgba_with_opaque_alpha() {
        // 16×8 grey (JPEG has no alpha): two flat halves, dark and light.
        let px: Vec<u8> = (0..8 * 16).map(|i| if i % 16 < 8 { 40 } else { 200 }).collect();
        let img = image::GrayImage::from_raw(16, 8, px).unwrap();
        let mut out = Cursor::new(Vec::new());
        img.write_to(&mut out, ImageFormat::Jpeg).unwrap();
        let t = decode(out.get_ref(), Some("image/jpeg"), ColorSpace::Srgb, &Limits::default()).unwrap();
        assert_eq!((t.width(), t.height(), t.level_count()), (16, 8, 5));
        let l = &t.levels()[0].rgba8;
        let (dark, light) = (&l[4 * 17..4 * 17 + 4], &l[4 * 30..4 * 30 + 4]);
        assert!(dark[0].abs_diff(40) <= 3 && light[0].abs_diff(200) <= 3, "{dark:?} {light:?}");
        assert_eq!((dark[0], dark[3], light[3]), (dark[1], 255, 255), "grey to RGB, alpha 1");
    }

    #[test]
    fn limits_mime_types_and_garbage_are_refused_before_decoding() {
        let tight = Limits { image_pixels: 1, ..Limits::default() };
        let (kind, why) = decode(&png(), None, ColorSpace::Srgb, &tight).unwrap_err();
        assert_eq!(kind, ErrorKind::Limit);
        assert!(why.contains("2 pixels (2×1): over the limit `image_pixels` = 1"), "{why}");
        let narrow = Limits { image_side: 1, ..Limits::default() };
        assert!(decode(&png(), None, ColorSpace::Srgb, &narrow).unwrap_err().1.contains("`image_side` = 1"));
        let (kind, why) = decode(&png(), Some("image/ktx2"), ColorSpace::Srgb, &Limits::default()).unwrap_err();
        assert_eq!(kind, ErrorKind::Gltf);
        assert!(why.contains("`image/ktx2` is not supported"), "{why}");
        let why = decode(b"GIF89a....", None, ColorSpace::Srgb, &Limits::default()).unwrap_err().1;
        assert_eq!(why, "not a PNG or JPEG image");
        let mut cut = png();
        cut.truncate(cut.len() - 20);
        let why = decode(&cut, None, ColorSpace::Srgb, &Limits::default()).unwrap_err().1;
        assert!(why.starts_with("cannot decode the PNG image"), "{why}");
    }
}
