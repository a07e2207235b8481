//! Golden-image comparison, shared by the golden tests and the examples' tests. A missing
//! reference fails; `BLESS=1` writes it. On a mismatch, `NAME-actual.png` and `NAME-diff.png`
//! are written next to the reference.

use kappa::material::Rendered;
use std::path::Path;

/// Largest per-channel difference tolerated, and the share of pixels that may exceed it
/// (rasterization may shift single edge pixels between SIMD levels).
pub const CHANNEL_TOLERANCE: u8 = 3;
/// The share of pixels allowed above [`CHANNEL_TOLERANCE`].
pub const PIXEL_SHARE: f64 = 0.002;

/// True when `BLESS=1` (exactly) asks for references to be written.
pub fn blessing() -> bool {
    std::env::var_os("BLESS").is_some_and(|v| v == "1")
}

/// Compares `image` with the PNG `dir/NAME.png` (see the module docs).
pub fn compare(dir: &Path, name: &str, image: &Rendered) {
    let actual = image::RgbaImage::from_raw(image.width, image.height, image.rgba8.clone()).expect("RGBA8 of its size");
    let reference = dir.join(format!("{name}.png"));
    if blessing() {
        std::fs::create_dir_all(dir).unwrap();
        actual.save(&reference).unwrap();
        return;
    }
    let Ok(expected) = image::open(&reference) else {
        panic!("{} is missing: run with BLESS=1 to create it", reference.display());
    };
    let expected = expected.to_rgba8();
    let side = |suffix: &str| dir.join(format!("{name}-{suffix}.png"));
    if expected.dimensions() != actual.dimensions() {
        actual.save(side("actual")).unwrap();
        panic!(
            "{name}: {:?} pixels, but {} has {:?}; see {} (BLESS=1 to accept)",
            actual.dimensions(),
            reference.display(),
            expected.dimensions(),
            side("actual").display()
        );
    }
    let (width, height) = actual.dimensions();
    let mut diff = image::RgbaImage::new(width, height);
    let mut bad = 0usize;
    for (x, y, a) in actual.enumerate_pixels() {
        let e = expected.get_pixel(x, y);
        let d = (0..3).map(|c| a[c].abs_diff(e[c])).max().unwrap_or(0);
        if d > CHANNEL_TOLERANCE {
            bad += 1;
        }
        let v = (d as u32 * 8).min(255) as u8;
        diff.put_pixel(x, y, image::Rgba([v, v, v, 255]));
    }
    let allowed = (PIXEL_SHARE * (width * height) as f64) as usize;
    if bad > allowed {
        actual.save(side("actual")).unwrap();
        diff.save(side("diff")).unwrap();
        panic!(
            "{name}: {bad} pixels differ by more than {CHANNEL_TOLERANCE} (allowed {allowed}); see {} (BLESS=1 to accept)",
            side("diff").display()
        );
    }
}
