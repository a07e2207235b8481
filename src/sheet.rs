//! Contact sheets: rendered panels in a grid, each with a label beneath (the examples' pictures).
//!
//! Labels use the public-domain 8×8 font of `font8x8` (ASCII; other characters show as `?`).
//!
//! ```
//! use kappa::material::Rendered;
//! use kappa::sheet::{Panel, compose};
//! let red = Rendered { width: 4, height: 4, rgba8: [255, 0, 0, 255].repeat(16), ..Rendered::default() };
//! let sheet = compose(&[Panel::new("a", red.clone()), Panel::new("b", red)], 2);
//! assert_eq!((sheet.width, sheet.height), (8 + 3 * 4, 4 + 2 * 4 + 12));
//! ```

use material::Rendered;

/// Pixels between panels and around the sheet.
pub const GAP: u32 = 4;
/// Height of the label strip under each panel.
pub const LABEL: u32 = 12;
/// The sheet's background (sRGB).
pub const BACKGROUND: [u8; 3] = [24, 24, 28];
/// The labels' colour (sRGB).
pub const INK: [u8; 3] = [230, 230, 230];

/// One picture of a sheet and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Shown under the picture (cut to the picture's width).
    pub label: String,
    /// The picture (RGBA8 is used).
    pub image: Rendered,
}

impl Panel {
    /// A panel.
    pub fn new(label: impl Into<String>, image: Rendered) -> Panel {
        Panel { label: label.into(), image }
    }
}

/// The panels in rows of `columns` (at least 1), each column as wide as its widest panel and
/// each row as tall as its tallest, with the label under each panel.
pub fn compose(panels: &[Panel], columns: usize) -> Rendered {
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns);
    let mut widths = vec![0u32; columns];
    let mut heights = vec![0u32; rows];
    for (i, p) in panels.iter().enumerate() {
        widths[i % columns] = widths[i % columns].max(p.image.width);
        heights[i / columns] = heights[i / columns].max(p.image.height + LABEL);
    }
    let offsets = |sizes: &[u32]| -> Vec<u32> {
        sizes.iter().scan(GAP, |at, s| Some(std::mem::replace(at, *at + s + GAP))).collect()
    };
    let (xs, ys) = (offsets(&widths), offsets(&heights));
    let width = GAP + widths.iter().map(|w| w + GAP).sum::<u32>();
    let height = GAP + heights.iter().map(|h| h + GAP).sum::<u32>();
    let mut sheet = Rendered {
        width,
        height,
        rgba8: [BACKGROUND[0], BACKGROUND[1], BACKGROUND[2], 255].repeat((width * height) as usize),
        ..Default::default()
    };
    for (i, p) in panels.iter().enumerate() {
        let (x0, y0) = (xs[i % columns], ys[i / columns]);
        blit(&mut sheet, &p.image, x0, y0);
        text(&mut sheet, x0, y0 + p.image.height + 2, p.image.width, &p.label, INK);
    }
    sheet
}

/// Copies `src` into `dst` with its top-left corner at (x0, y0), clipped to `dst`.
pub fn blit(dst: &mut Rendered, src: &Rendered, x0: u32, y0: u32) {
    for y in 0..src.height.min(dst.height.saturating_sub(y0)) {
        let n = src.width.min(dst.width.saturating_sub(x0)) as usize * 4;
        let s = (y * src.width) as usize * 4;
        let d = ((y0 + y) * dst.width + x0) as usize * 4;
        if let (Some(from), Some(to)) = (src.rgba8.get(s..s + n), dst.rgba8.get_mut(d..d + n)) {
            to.copy_from_slice(from);
        }
    }
}

/// Writes `label` at (x0, y0) in 8×8 characters, no wider than `max_width` pixels.
pub fn text(dst: &mut Rendered, x0: u32, y0: u32, max_width: u32, label: &str, ink: [u8; 3]) {
    for (k, c) in label.chars().take((max_width / 8) as usize).enumerate() {
        let glyph = font8x8::legacy::BASIC_LEGACY[if c.is_ascii() { c as usize } else { '?' as usize }];
        for (gy, bits) in glyph.iter().enumerate() {
            for gx in 0..8 {
                let (x, y) = (x0 + k as u32 * 8 + gx, y0 + gy as u32);
                if bits >> gx & 1 == 1 && x < dst.width && y < dst.height {
                    let i = (y * dst.width + x) as usize * 4;
                    dst.rgba8[i..i + 3].copy_from_slice(&ink);
                }
            }
        }
    }
}

/// The per-pixel difference `|a − b|` of two images of the same size, times `gain` (for showing
/// what one shading mode loses against another); `None` when the sizes differ.
pub fn difference(a: &Rendered, b: &Rendered, gain: f32) -> Option<Rendered> {
    if (a.width, a.height) != (b.width, b.height) || a.rgba8.len() != b.rgba8.len() {
        return None;
    }
    let rgba8 = a
        .rgba8
        .chunks_exact(4)
        .zip(b.rgba8.chunks_exact(4))
        .flat_map(|(p, q)| {
            let d = |c: usize| (p[c].abs_diff(q[c]) as f32 * gain).min(255.0) as u8;
            [d(0), d(1), d(2), 255]
        })
        .collect();
    Some(Rendered { width: a.width, height: a.height, rgba8, ..Default::default() })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, c: [u8; 3]) -> Rendered {
        Rendered { width: w, height: h, rgba8: [c[0], c[1], c[2], 255].repeat((w * h) as usize), ..Default::default() }
    }

    fn at(img: &Rendered, x: u32, y: u32) -> [u8; 3] {
        let i = (y * img.width + x) as usize * 4;
        [img.rgba8[i], img.rgba8[i + 1], img.rgba8[i + 2]]
    }

    #[test]
    fn panels_land_in_their_cells_with_their_labels() {
        let panels = [
            Panel::new("I", solid(16, 8, [255, 0, 0])),
            Panel::new("", solid(8, 8, [0, 255, 0])),
            Panel::new("", solid(16, 8, [0, 0, 255])),
        ];
        let s = compose(&panels, 2);
        assert_eq!((s.width, s.height), (GAP + 16 + GAP + 8 + GAP, GAP + 2 * (8 + LABEL + GAP)));
        assert_eq!(at(&s, GAP, GAP), [255, 0, 0]);
        assert_eq!(at(&s, GAP + 16 + GAP, GAP), [0, 255, 0]);
        assert_eq!(at(&s, GAP + 16 + GAP + 8, GAP), BACKGROUND, "the gap after the last column");
        assert_eq!(at(&s, GAP + 16, GAP), BACKGROUND, "the gap between the columns");
        assert_eq!(at(&s, GAP, GAP + 8 + LABEL + GAP), [0, 0, 255]);
        // The "I" is drawn in ink below the first panel, and nothing below the unlabelled one.
        let strip = |x0: u32| {
            (0..8)
                .flat_map(|x| (0..8).map(move |y| (x0 + x, GAP + 8 + 2 + y)))
                .filter(|&(x, y)| at(&s, x, y) == INK)
                .count()
        };
        assert!(strip(GAP) > 4);
        assert_eq!(strip(GAP + 16 + GAP), 0);
    }

    #[test]
    fn differences_are_amplified_and_sizes_checked() {
        let d = difference(&solid(2, 2, [10, 20, 30]), &solid(2, 2, [12, 20, 0]), 4.0).unwrap();
        assert_eq!(at(&d, 1, 1), [8, 0, 120]);
        assert!(difference(&solid(2, 2, [0; 3]), &solid(3, 2, [0; 3]), 1.0).is_none());
    }
}
