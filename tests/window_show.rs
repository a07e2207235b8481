//! `kappa::window::show` (the lecture examples' `--window`) in a real window under Xvfb: three
//! frames of a picture, and the screenshot is that picture. Without a display it skips with a
//! printed reason, and fails instead when `KAPPA_REQUIRE_GPU=1` or `KAPPA_REQUIRE_DISPLAY=1`.
//! No test harness: winit's event loop must own the main thread.

use kappa::material::Rendered;
use kappa::window::{Control, WindowOptions, show};
use std::process::ExitCode;

fn required() -> bool {
    ["KAPPA_REQUIRE_GPU", "KAPPA_REQUIRE_DISPLAY"].iter().any(|v| std::env::var(v).as_deref() == Ok("1"))
}

fn main() -> ExitCode {
    // A gradient, different in every pixel.
    let (w, h) = (96u32, 64u32);
    let rgba8 = (0..w * h).flat_map(|i| [(i % w * 2) as u8, (i / w * 3) as u8, 128, 255]).collect();
    let picture = Rendered { width: w, height: h, rgba8, ..Rendered::default() };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target/window-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("show.png");
    let _ = std::fs::remove_file(&shot);
    let options = WindowOptions {
        title: "window_show test".into(),
        size: (w, h),
        frames: Some(3),
        screenshot: Some(shot.clone()),
        ..WindowOptions::default()
    };
    let mut frames_drawn = 0;
    let result = show(options, |input, image| {
        assert_eq!(input.frame, frames_drawn, "frames are numbered from 0");
        frames_drawn += 1;
        if image.width == 0 {
            *image = picture.clone();
        }
        Control::Continue
    });
    match result {
        Err(e) if !required() && e.to_string().contains("window system") => {
            println!("skipped: no display ({e})");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("window_show: {e}");
            ExitCode::FAILURE
        }
        Ok(summary) => {
            assert_eq!(summary.frames, 3);
            // Whether the window's own pixels were read back (and matched) depends on when the
            // X server maps the window: reported, not required.
            println!("window_show: read back from the window: {}", summary.read_back);
            let got = image::open(&shot).expect("the screenshot").to_rgba8();
            assert_eq!(got.dimensions(), (w, h));
            assert_eq!(got.into_raw(), picture.rgba8, "the screenshot is the picture shown");
            println!("window_show: 3 frames shown, screenshot ok");
            ExitCode::SUCCESS
        }
    }
}
