//! `kappa view` in a real window (Xvfb in CI): a few frames on each compiled-in backend, then a
//! screenshot that must show the scene as `kappa render` draws it. Without a display it skips
//! with a printed reason, and fails instead when `KAPPA_REQUIRE_GPU=1` or
//! `KAPPA_REQUIRE_DISPLAY=1` (CI sets the first).
#![cfg(feature = "window")]

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn required() -> bool {
    ["KAPPA_REQUIRE_GPU", "KAPPA_REQUIRE_DISPLAY"].iter().any(|v| std::env::var(v).as_deref() == Ok("1"))
}

fn kappa(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_kappa")).args(args).current_dir(root()).output().expect("kappa runs")
}

fn view_matches_render(backend: &str) {
    let dir = root().join("target").join("view-tests");
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join(format!("{backend}-screenshot.png"));
    let still = dir.join(format!("{backend}-render.png"));
    let _ = std::fs::remove_file(&shot);
    let size = ["--width", "160", "--height", "120", "--backend", backend];
    let mut args = vec!["view", "assets/scenes/showcase.toml", "--frames", "3", "--screenshot", shot.to_str().unwrap()];
    args.extend_from_slice(&size);
    let o = kappa(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    if !o.status.success() {
        let no_display = err.contains("cannot start the window system") || err.contains("cannot open a window");
        assert!(no_display && !required(), "kappa view --backend {backend} failed: {err}");
        println!("skipped ({backend}): no display ({})", err.trim());
        return;
    }
    assert!(err.contains(&format!("3 frames on {backend}")), "{err}");
    let mut args = vec!["render", "assets/scenes/showcase.toml", "-o", still.to_str().unwrap()];
    args.extend_from_slice(&size);
    assert!(kappa(&args).status.success());
    let (a, b) = (image::open(&shot).unwrap().to_rgb8(), image::open(&still).unwrap().to_rgb8());
    assert_eq!(a.dimensions(), (160, 120), "the screenshot has the window's size");
    let bg = a.get_pixel(0, 0).0;
    let drawn = a.pixels().filter(|p| p.0 != bg).count();
    assert!(drawn > 160 * 120 / 4, "the screenshot is nearly empty: {drawn} pixels differ from the corner");
    let close =
        a.pixels().zip(b.pixels()).filter(|(p, q)| p.0.iter().zip(q.0).all(|(x, y)| x.abs_diff(y) <= 2)).count();
    assert!(close as f64 >= 0.99 * (160.0 * 120.0), "the window shows another picture: {close} of 19200 pixels agree");
}

#[test]
fn view_shows_the_scene_on_the_cpu() {
    view_matches_render("cpu");
}

#[cfg(feature = "wgpu")]
#[test]
fn view_shows_the_scene_on_wgpu() {
    view_matches_render("wgpu");
}
