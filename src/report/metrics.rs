//! The error of an image against the reference, in what the user sees (8-bit sRGB).

use kappa::material::{Encoder, Encoding, Rendered};

/// Errors of one image against its reference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Errors {
    /// The largest per-pixel error (the largest channel difference), in 1/255.
    pub max: f64,
    /// The mean per-pixel error, in 1/255.
    pub mean: f64,
    /// The 99.9th percentile of the per-pixel error, in 1/255.
    pub p999: f64,
    /// Peak signal-to-noise ratio over the RGB channels, dB (∞ for identical images).
    pub psnr: f64,
    /// FLIP's mean error over the image, in [0, 1].
    pub flip: f64,
}

/// The errors of `image` against `reference` (same size).
pub fn errors(reference: &Rendered, image: &Rendered) -> Errors {
    let px = |r: &Rendered| r.rgba8.chunks_exact(4).map(|p| [p[0], p[1], p[2]]).collect::<Vec<_>>();
    let (a, b) = (px(reference), px(image));
    if a.len() != b.len() || a.is_empty() {
        return Errors { max: 255.0, mean: 255.0, p999: 255.0, psnr: 0.0, flip: 1.0 };
    }
    let mut per_pixel: Vec<u8> = Vec::with_capacity(a.len());
    let mut squares = 0.0f64;
    for (p, q) in a.iter().zip(&b) {
        let d = [0, 1, 2].map(|c| p[c].abs_diff(q[c]));
        per_pixel.push(d[0].max(d[1]).max(d[2]));
        squares += d.iter().map(|&x| (x as f64).powi(2)).sum::<f64>();
    }
    let mean = per_pixel.iter().map(|&d| d as f64).sum::<f64>() / per_pixel.len() as f64;
    per_pixel.sort_unstable();
    let p999 = per_pixel[((per_pixel.len() - 1) as f64 * 0.999).round() as usize] as f64;
    let mse = squares / (a.len() * 3) as f64;
    let psnr = if mse == 0.0 { f64::INFINITY } else { 10.0 * (255.0f64 * 255.0 / mse).log10() };
    Errors { max: *per_pixel.last().unwrap_or(&0) as f64, mean, p999, psnr, flip: flip(reference, image, &a, &b) }
}

fn flip(reference: &Rendered, image: &Rendered, a: &[[u8; 3]], b: &[[u8; 3]]) -> f64 {
    let rgb = |v: &[[u8; 3]]| v.iter().flatten().copied().collect::<Vec<u8>>();
    let r = nv_flip::FlipImageRgb8::with_data(reference.width, reference.height, &rgb(a));
    let t = nv_flip::FlipImageRgb8::with_data(image.width, image.height, &rgb(b));
    let map = nv_flip::flip(r, t, nv_flip::DEFAULT_PIXELS_PER_DEGREE);
    nv_flip::FlipPool::from_image(&map).mean() as f64
}

/// Averages `n`×`n` blocks of `big`'s linear colour and encodes the result.
pub fn downsample(big: &Rendered, n: u32, encoding: Encoding) -> Rendered {
    let (w, h) = (big.width / n, big.height / n);
    let mut linear = vec![[0.0f32; 3]; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0.0f64; 3];
            for dy in 0..n {
                for dx in 0..n {
                    let i = ((y * n + dy) * big.width + x * n + dx) as usize;
                    let c = big.linear.get(i).copied().unwrap_or_default();
                    for k in 0..3 {
                        // Clamped first: the display shows at most white.
                        sum[k] += c[k].clamp(0.0, 1.0) as f64;
                    }
                }
            }
            linear[(y * w + x) as usize] = sum.map(|s| (s / (n * n) as f64) as f32);
        }
    }
    let mut rgba8 = vec![0u8; linear.len() * 4];
    Encoder::new(encoding).row(&linear, &mut rgba8);
    Rendered { width: w, height: h, rgba8, linear, depth: Vec::new() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn solid(w: u32, h: u32, v: u8) -> Rendered {
        Rendered { width: w, height: h, rgba8: [v, v, v, 255].repeat((w * h) as usize), ..Rendered::default() }
    }

    #[test]
    fn identical_images_have_no_error_and_a_known_offset_has_its_figures() {
        let a = solid(32, 32, 100);
        let e = errors(&a, &a);
        assert_eq!((e.max, e.mean, e.p999, e.psnr), (0.0, 0.0, 0.0, f64::INFINITY));
        assert!(e.flip < 1e-6, "{}", e.flip);
        let mut b = a.clone();
        b.rgba8[0] = 110; // one pixel, one channel, 10 off
        let e = errors(&a, &b);
        assert_eq!((e.max, e.p999), (10.0, 0.0));
        assert!((e.mean - 10.0 / 1024.0).abs() < 1e-12);
        let mse = 100.0 / (1024.0 * 3.0);
        assert!((e.psnr - 10.0 * (65025.0f64 / mse).log10()).abs() < 1e-9);
        assert!(e.flip > 0.0);
    }

    #[test]
    fn downsampling_averages_in_linear_light() {
        let mut big = solid(2, 2, 0);
        big.linear = vec![[1.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]];
        let small = downsample(&big, 2, Encoding::Linear);
        assert_eq!(small.linear, vec![[0.25; 3]]);
        assert_eq!(small.rgba8[0], 64);
    }
}
