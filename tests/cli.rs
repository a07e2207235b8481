//! The `kappa` command, run as a user would.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn kappa(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kappa")).args(args).current_dir(root()).output().expect("kappa runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn out_dir(name: &str) -> PathBuf {
    let d = root().join("target").join("cli-tests").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Fails with `needle` in stderr, a non-zero exit, and no panic.
fn fails_with(args: &[&str], needle: &str) {
    let o = kappa(args);
    let err = text(&o.stderr);
    assert!(!o.status.success(), "{args:?} succeeded");
    assert!(err.contains(needle), "{args:?}: stderr `{err}` lacks `{needle}`");
    assert!(!err.contains("panicked") && !err.contains("RUST_BACKTRACE") && !err.contains("internal error"), "{err}");
    // One error message (drivers may print their own lines when a GPU backend starts, and
    // `auto` may note a fallback).
    let ours: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("kappa: ") && !l.contains("backend instead") && !l.contains("falling back"))
        .collect();
    assert_eq!(ours.len(), 1, "{err}");
    assert!(ours[0].contains(needle), "the message line lacks `{needle}`: {err}");
}

#[cfg(feature = "cpu")]
#[test]
fn render_writes_a_png_of_the_requested_size_with_lit_pixels() {
    let out = out_dir("render").join("showcase.png");
    let _ = std::fs::remove_file(&out);
    let o = kappa(&[
        "render",
        "assets/scenes/showcase.toml",
        "-o",
        out.to_str().unwrap(),
        "--backend",
        "cpu",
        "--width",
        "160",
        "--height",
        "120",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("160x120"));
    let img = image::open(&out).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (160, 120));
    let background = image::Rgb([Encoded::bg(0.02), Encoded::bg(0.025), Encoded::bg(0.04)]);
    let lit = img.pixels().filter(|p| **p != background).count();
    assert!(lit > 160 * 120 / 3, "only {lit} pixels differ from the background");
    // The default run, as CI does it (cpu, the scene's own size).
    let out2 = out_dir("render").join("ci-showcase.png");
    let o = kappa(&["render", "assets/scenes/showcase.toml", "-o", out2.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(image::open(&out2).unwrap().to_rgb8().dimensions(), (640, 480));
}

#[cfg(feature = "cpu")]
struct Encoded;
#[cfg(feature = "cpu")]
impl Encoded {
    fn bg(linear: f32) -> u8 {
        kappa::material::Encoding::Srgb.encode(linear)
    }
}

#[test]
fn render_accepts_gltf_and_glb_models_and_every_shading_mode() {
    let dir = out_dir("models");
    for (model, mode) in [
        ("assets/models/torus.glb", "flat"),
        ("assets/models/khronos/Box.gltf", "gouraud"),
        ("assets/models/lights.gltf", "phong"),
    ] {
        let out = dir.join(format!("{}.png", Path::new(model).file_stem().unwrap().to_str().unwrap()));
        let o = kappa(&[
            "render",
            model,
            "-o",
            out.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "64",
            "--shading",
            mode,
        ]);
        assert!(o.status.success(), "{model}: {}", text(&o.stderr));
        let img = image::open(&out).unwrap().to_rgb8();
        assert!(img.pixels().any(|p| p.0 != [0, 0, 0]), "{model}: all black");
    }
}

/// Renders the showcase at 96×72 with `extra` options; its RGB pixels.
fn showcase_with(name: &str, extra: &[&str]) -> image::RgbImage {
    let out = out_dir("options").join(format!("{name}.png"));
    let mut args =
        vec!["render", "assets/scenes/showcase.toml", "-o", out.to_str().unwrap(), "--width", "96", "--height", "72"];
    args.extend_from_slice(extra);
    let o = kappa(&args);
    assert!(o.status.success(), "{extra:?}: {}", text(&o.stderr));
    image::open(&out).unwrap().to_rgb8()
}

fn differing(a: &image::RgbImage, b: &image::RgbImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

#[test]
fn terms_specular_and_viewer_options_change_the_picture() {
    let full = showcase_with("full", &[]);
    let every = showcase_with("every", &["--terms", "ambient,diffuse,specular,emissive"]);
    assert_eq!(differing(&full, &every), 0, "naming every term is the default");
    let ambient = showcase_with("ambient", &["--terms", "ambient"]);
    let diffuse = showcase_with("diffuse", &["--terms", "diffuse"]);
    assert!(differing(&full, &ambient) > 500 && differing(&ambient, &diffuse) > 500);
    // Ambient alone is darker than everything at every pixel.
    let sum = |img: &image::RgbImage| img.pixels().map(|p| p.0.iter().map(|&c| c as u64).sum::<u64>()).sum::<u64>();
    assert!(sum(&ambient) * 2 < sum(&full), "ambient alone is not darker");
    let phong = showcase_with("phong-specular", &["--specular", "phong"]);
    let blinn = showcase_with("blinn-specular", &["--specular", "blinn"]);
    assert!(differing(&phong, &blinn) > 50, "--specular had no effect");
    let infinite = showcase_with("infinite", &["--viewer", "infinite"]);
    assert!(differing(&full, &infinite) > 50, "--viewer had no effect");
}

#[test]
fn help_for_each_subcommand_and_version() {
    for sub in ["render", "bench", "info"] {
        let o = kappa(&[sub, "--help"]);
        let s = text(&o.stdout);
        assert!(o.status.success(), "{sub} --help: {}", text(&o.stderr));
        assert!(s.contains("Usage: kappa ") && s.contains("--width") && s.contains("<SCENE>"), "{sub}: {s}");
    }
    assert!(text(&kappa(&["render", "--help"]).stdout).contains("--terms"));
    assert!(text(&kappa(&["bench", "--help"]).stdout).contains("--stages"));
    let o = kappa(&["--version"]);
    assert!(o.status.success());
    assert_eq!(text(&o.stdout).trim(), format!("kappa {}", env!("CARGO_PKG_VERSION")));
    let o = kappa(&["--help"]);
    assert!(o.status.success() && text(&o.stdout).contains("render") && text(&o.stdout).contains("bench"));
}

#[test]
fn flat_and_phong_shading_differ() {
    let dir = out_dir("modes");
    let render = |mode: &str| {
        let out = dir.join(format!("{mode}.png"));
        let o = kappa(&[
            "render",
            "assets/models/sphere.gltf",
            "-o",
            out.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "64",
            "--shading",
            mode,
        ]);
        assert!(o.status.success(), "{}", text(&o.stderr));
        image::open(&out).unwrap().to_rgb8()
    };
    let (flat, phong) = (render("flat"), render("phong"));
    let differ = flat.pixels().zip(phong.pixels()).filter(|(a, b)| a != b).count();
    assert!(differ > 100, "--shading had no visible effect ({differ} pixels differ)");
}

#[test]
fn info_reports_triangles_lights_and_culling() {
    let o = kappa(&["info", "assets/scenes/showcase.toml"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    // The floor (2·16² = 512), three spheres (2·48·23 = 2208 each), the torus (2·64·24 = 3072), the cube (12).
    assert!(s.contains("triangles: 10220"), "{s}");
    assert!(s.contains("lights: 5 (1 point, 2 spot, 1 directional, 1 ambient)"), "{s}");
    assert!(s.contains("culled draws: 0") && s.contains("dropped lights: 0"), "{s}");
    let o = kappa(&["info", "assets/models/primitives.gltf"]);
    let s = text(&o.stdout);
    assert!(s.contains("skipped: meshes[1].primitives[1]: mode Points"), "{s}");
    assert!(s.contains("default lights added"), "{s}");
}

#[test]
fn info_shows_what_shading_auto_chose() {
    let o = kappa(&["info", "assets/scenes/showcase.toml", "--shading", "auto"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(s.contains("auto shading: 6"), "{s}");
    assert!(s.contains("(estimated error flat"), "{s}");
    let o = kappa(&["info", "assets/scenes/showcase.toml", "--shading", "gouraud"]);
    let s = text(&o.stdout);
    assert!(s.contains("shading: 0 flat, 6 gouraud, 0 phong") && !s.contains("auto shading"), "{s}");
}

#[test]
fn info_lists_culled_draws_and_dropped_lights() {
    let dir = out_dir("info");
    let scene = dir.join("culled.toml");
    let sphere = root().join("assets/models/sphere.gltf");
    std::fs::write(
        &scene,
        format!(
            "[camera]\neye = [0, 0, 6]\n[[light]]\ntype = \"point\"\nposition = [40, 0, 0]\nrange = 5\n\
             [[object]]\nmesh = \"{0}\"\n[[object]]\nmesh = \"{0}\"\ntranslation = [40, 0, 0]\n",
            sphere.display()
        ),
    )
    .unwrap();
    let o = kappa(&["info", scene.to_str().unwrap()]);
    let s = text(&o.stdout);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(s.contains("culled draws: 1") && s.contains("object[1]/mesh/0: outside the view frustum"), "{s}");
    assert!(s.contains("dropped lights: 1") && s.contains("light[0]: range 5 reaches no visible draw"), "{s}");
}

#[cfg(feature = "cpu")]
#[test]
fn bench_prints_the_backend_median_p95_and_a_last_line() {
    let o = kappa(&[
        "bench",
        "assets/scenes/showcase.toml",
        "--frames",
        "3",
        "--width",
        "64",
        "--height",
        "48",
        "--backend",
        "cpu",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(s.contains("backend: cpu") && s.contains("SIMD"), "{s}");
    assert!(s.contains("median: ") && s.contains("p95: "), "{s}");
    let last = s.trim_end().lines().last().unwrap();
    let ms: f64 = last.strip_prefix("ms_per_frame ").expect(last).parse().unwrap();
    assert!(ms > 0.0 && ms.is_finite());
}

#[cfg(feature = "cpu")]
#[test]
fn bench_stages_prints_every_stage_the_peak_memory_and_still_ends_with_ms_per_frame() {
    let o = kappa(&[
        "bench",
        "assets/scenes/showcase.toml",
        "--frames",
        "2",
        "--stages",
        "--width",
        "64",
        "--height",
        "48",
        "--backend",
        "cpu",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    let stage = |name: &str| -> f64 {
        let prefix = format!("stage {name} ");
        let line = s.lines().find(|l| l.starts_with(&prefix)).unwrap_or_else(|| panic!("no `{prefix}` line in {s}"));
        line[prefix.len()..].parse().unwrap_or_else(|_| panic!("`{line}`: not a number of milliseconds"))
    };
    for name in [
        "gather",
        "vertices",
        "setup",
        "binning (cpu)",
        "tiles (wall)",
        "depth (cpu)",
        "interpolation (cpu)",
        "shading (cpu)",
        "encoding (cpu)",
    ] {
        let ms = stage(name);
        assert!(ms >= 0.0 && ms.is_finite(), "stage {name}: {ms}");
    }
    assert!(s.contains("count triangles_in "), "{s}");
    let lines: Vec<&str> = s.trim_end().lines().collect();
    let last = lines[lines.len() - 1];
    assert!(last.strip_prefix("ms_per_frame ").expect(last).parse::<f64>().unwrap() > 0.0);
    if cfg!(target_os = "linux") {
        let rss = lines[lines.len() - 2];
        let mb: f64 = rss.strip_prefix("peak_rss_mb ").expect(rss).parse().unwrap();
        assert!(mb > 1.0 && mb < 100_000.0, "{rss}");
    }
    // Without --stages: no stage lines, the peak memory all the same.
    let o = kappa(&["bench", "assets/scenes/showcase.toml", "--frames", "1", "--width", "32", "--height", "24"]);
    let s = text(&o.stdout);
    assert!(o.status.success() && !s.contains("stage ") && !s.contains("count "), "{s}");
    assert!(!cfg!(target_os = "linux") || s.contains("peak_rss_mb "), "{s}");
    fails_with(
        &["render", "assets/scenes/showcase.toml", "-o", "x.png", "--stages"],
        "unexpected argument '--stages' found",
    );
}

#[test]
fn an_empty_scene_file_is_an_error_and_a_scene_without_objects_a_warning() {
    fails_with(&["render", "assets/broken/empty.toml", "-o", "x.png"], "assets/broken/empty.toml: the file is empty");
    let dir = out_dir("no-objects");
    let scene = dir.join("lights-only.toml");
    std::fs::write(&scene, "[[light]]\ntype = \"ambient\"\ncolor = [1, 1, 1]\n").unwrap();
    let out = dir.join("lights-only.png");
    let o = kappa(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "8", "--height", "8"]);
    let err = text(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("warning: ") && err.contains("has no objects"), "{err}");
    assert!(out.exists());
}

#[test]
fn outputs_never_overwrite_an_input_nor_leave_a_truncated_file() {
    let dir = out_dir("nothing-lost");
    // A copy of a model and a scene file that uses it.
    let model = dir.join("sphere.gltf");
    std::fs::copy(root().join("assets/models/sphere.gltf"), &model).unwrap();
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, "[[object]]\nmesh = \"sphere.gltf\"\n").unwrap();
    let before = std::fs::read(&model).unwrap();
    for (input, out) in [(&scene, &scene), (&scene, &model), (&model, &model)] {
        let o =
            kappa(&["render", input.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "8", "--height", "8"]);
        let err = text(&o.stderr);
        assert!(!o.status.success() && err.contains("refusing to overwrite"), "{input:?} -> {out:?}: {err}");
    }
    assert_eq!(std::fs::read(&model).unwrap(), before, "the model is unchanged");
    assert!(std::fs::read_to_string(&scene).unwrap().contains("[[object]]"));
    // A write that fails (the target is a folder) leaves no temporary file behind.
    let folder = dir.join("a-folder.png");
    std::fs::create_dir_all(&folder).unwrap();
    let o =
        kappa(&["render", scene.to_str().unwrap(), "-o", folder.to_str().unwrap(), "--width", "8", "--height", "8"]);
    assert!(!o.status.success(), "wrote over a folder");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name())
        .filter(|n| n.to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    // And a good write replaces the old file whole.
    let out = dir.join("out.png");
    std::fs::write(&out, b"old").unwrap();
    let o = kappa(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "8", "--height", "8"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(image::open(&out).unwrap().width(), 8);
}

#[test]
fn bad_arguments_exit_non_zero_with_one_message() {
    fails_with(&[], "missing command");
    fails_with(&["draw", "x.toml"], "unrecognized subcommand 'draw'");
    fails_with(&["render", "assets/scenes/showcase.toml"], "required arguments were not provided: --output <OUT.png>");
    fails_with(&["render", "-o", "x.png"], "required arguments were not provided: <SCENE>");
    fails_with(
        &["render", "assets/scenes/showcase.toml", "-o", "x.png", "--width", "0"],
        "invalid value '0' for '--width <W>': expected an integer from 1 to 16384",
    );
    fails_with(
        &["render", "assets/scenes/showcase.toml", "-o", "x.png", "--backend", "vulkan"],
        "unknown backend `vulkan`",
    );
    fails_with(
        &["render", "assets/scenes/showcase.toml", "-o", "x.png", "--shading", "toon"],
        "invalid value 'toon' for '--shading <MODE>' [possible values: flat, gouraud, phong, auto]",
    );
    fails_with(
        &["bench", "assets/scenes/showcase.toml", "--frames", "0"],
        "invalid value '0' for '--frames <FRAMES>': 0 is not in 1..=1000000",
    );
    fails_with(&["info", "assets/scenes/showcase.toml", "--fast"], "unexpected argument '--fast' found");
    fails_with(&["info", "a.toml", "b.toml"], "unexpected argument 'b.toml' found");
    fails_with(
        &["render", "assets/scenes/showcase.toml", "-o", "x.png", "--terms", "ambient,glow"],
        "`glow` is not one of ambient, diffuse, specular, emissive",
    );
    fails_with(&["render", "assets/scenes/showcase.toml", "-o", "x.png", "--viewer", "near"], "invalid value 'near'");
    fails_with(
        &["info", "assets/scenes/showcase.toml", "--limit", "polys=3"],
        "unknown limit `polys`; known: file_bytes",
    );
    fails_with(&["info", "assets/scenes/showcase.toml", "--limit", "triangles"], "expected NAME=N");
    fails_with(&["info", "assets/scenes/showcase.toml", "--limit", "lights=-1"], "`-1` is not a whole number");
    fails_with(
        &["info", "assets/scenes/showcase.toml", "--limit", "image_side=99999"],
        "`image_side` cannot exceed 16384",
    );
}

#[test]
fn limits_given_on_the_command_line_are_errors_naming_the_limit() {
    fails_with(
        &["info", "assets/models/sphere.gltf", "--limit", "triangles=1000"],
        "sphere.gltf: meshes: 2208 triangles: over the limit `triangles` = 1000",
    );
    fails_with(
        &["info", "assets/models/sphere.gltf", "--limit", "file_bytes=100"],
        "over the limit `file_bytes` = 100",
    );
    let o = kappa(&["info", "assets/models/sphere.gltf", "--limit", "triangles=2_208", "--limit", "lights=10"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
}

#[test]
fn bad_inputs_exit_non_zero_naming_the_file_and_place() {
    fails_with(&["info", "no/such/scene.toml"], "no/such/scene.toml: cannot read");
    fails_with(&["info", "README.md"], "expected a .toml scene file or a .gltf/.glb model");
    fails_with(&["info", "assets/broken/unknown_field.toml"], "unknown_field.toml:3:1: camera.zoom: unknown field");
    fails_with(&["info", "assets/broken/index_out_of_range.gltf"], "meshes[0].primitives[0]: indices: index 7");
    fails_with(
        &["info", "assets/broken/uri_http.gltf"],
        "buffers[0]: URI `http://example.com/triangle.bin` has a scheme",
    );
    fails_with(&["info", "assets/broken/node_cycle.gltf"], "cycle");
    fails_with(&["render", "assets/broken/huge_count.gltf", "-o", "x.png"], "huge_count.gltf");
    let out = out_dir("bad").join("no-such-dir").join("x.png");
    fails_with(
        &["render", "assets/models/sphere.gltf", "-o", out.to_str().unwrap(), "--width", "8", "--height", "8"],
        "cannot write",
    );
}

#[test]
fn every_broken_file_fails_cleanly_through_the_command() {
    for e in std::fs::read_dir(root().join("assets/broken")).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_str().unwrap().to_string();
        // The valid files of the corpus (see crates/scene/tests/broken_inputs.rs).
        if name == "README.md"
            || name == "valid_triangle.gltf"
            || name == "wide_nodes.gltf"
            || name == "image_sources_missing.gltf"
            || name == "textured_triangle.gltf"
        {
            continue;
        }
        fails_with(&["info", p.to_str().unwrap()], &name.replace(".toml", "").replace(".gltf", "").replace(".glb", ""));
    }
}

#[cfg(not(feature = "wgpu"))]
#[test]
fn wgpu_without_the_feature_says_so() {
    fails_with(
        &["render", "assets/models/sphere.gltf", "-o", "x.png", "--backend", "wgpu"],
        "built without the wgpu backend",
    );
}

#[cfg(feature = "wgpu")]
#[test]
fn wgpu_backend_renders_or_says_there_is_no_adapter() {
    let out = out_dir("wgpu").join("sphere.png");
    let o = kappa(&[
        "render",
        "assets/models/sphere.gltf",
        "-o",
        out.to_str().unwrap(),
        "--backend",
        "wgpu",
        "--width",
        "64",
        "--height",
        "64",
    ]);
    if o.status.success() {
        assert!(text(&o.stdout).contains("wgpu"));
    } else {
        let err = text(&o.stderr);
        assert!(std::env::var("KAPPA_REQUIRE_GPU").as_deref() != Ok("1"), "KAPPA_REQUIRE_GPU=1 but: {err}");
        assert!(err.contains("wgpu backend:") && !err.contains("panicked"), "{err}");
        println!("skipped: no GPU adapter ({err})");
        // `auto` falls back to the CPU and says so.
        let o = kappa(&[
            "render",
            "assets/models/sphere.gltf",
            "-o",
            out.to_str().unwrap(),
            "--backend",
            "auto",
            "--width",
            "64",
            "--height",
            "64",
        ]);
        assert!(o.status.success() && text(&o.stderr).contains("falling back to the cpu backend"));
    }
    // `auto` takes the GPU only when it is real hardware: with a software adapter (lavapipe,
    // llvmpipe), or none, it takes the CPU backend and says why.
    let small = ["assets/models/sphere.gltf", "--frames", "1", "--width", "32", "--height", "32"];
    let gpu = kappa(&[&["bench"][..], &small, &["--backend", "wgpu"]].concat());
    let adapter = text(&gpu.stdout).lines().find(|l| l.starts_with("backend: ")).unwrap_or("").to_ascii_lowercase();
    let o = kappa(&[&["bench"][..], &small, &["--backend", "auto"]].concat());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let (out, err) = (text(&o.stdout), text(&o.stderr));
    if !gpu.status.success() {
        assert!(out.contains("backend: cpu") && err.contains("falling back"), "no adapter: {out}{err}");
    } else if !cfg!(feature = "cpu") {
        assert!(out.contains("backend: wgpu"), "without the cpu backend, auto takes any adapter: {out}{err}");
    } else if ["llvmpipe", "lavapipe", "swiftshader"].iter().any(|s| adapter.contains(s)) {
        assert!(out.contains("backend: cpu"), "auto took the software adapter ({adapter}): {out}");
        assert!(err.contains("software rasterizer"), "auto did not say why: {err}");
    } else {
        assert!(out.contains("backend: wgpu"), "auto passed over a hardware adapter ({adapter}): {out}{err}");
    }
}

#[cfg(feature = "report")]
#[test]
fn report_speed_vs_error_writes_its_csv_table_and_plot() {
    let out = out_dir("report");
    for f in ["speed-vs-error.csv", "speed-vs-error.md", "speed-vs-error.svg"] {
        let _ = std::fs::remove_file(out.join(f));
    }
    let o = kappa(&[
        "report",
        "speed-vs-error",
        "--out",
        out.to_str().unwrap(),
        "--frames",
        "1",
        "--width",
        "32",
        "--height",
        "18",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let csv = std::fs::read_to_string(out.join("speed-vs-error.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    // 15 scenes (the 10 of assets/bench, the showcase, a Khronos model, three spheres) × 4
    // shadings (auto too) × 2 specular models × the paths (CPU f32 and f64, wgpu
    // when present).
    let paths = if cfg!(feature = "wgpu") && !text(&o.stderr).contains("no wgpu path") { 3 } else { 2 };
    assert_eq!(rows.len(), 15 * 4 * 2 * paths, "{csv}");
    for row in &rows {
        let f: Vec<&str> = row.split(',').collect();
        assert_eq!(f.len(), 10, "{row}");
        let flip: f64 = f[9].parse().unwrap();
        assert!((0.0..=1.0).contains(&flip) && f[4].parse::<f64>().unwrap() > 0.0, "{row}");
    }
    // The coarse sphere under Gouraud is farther from the reference than the fine one under Phong.
    let flip_of = |scene: &str, shading: &str| -> f64 {
        let row = rows.iter().find(|r| r.starts_with(&format!("{scene},cpu-f32,{shading},phong,"))).unwrap();
        row.rsplit(',').next().unwrap().parse().unwrap()
    };
    assert!(flip_of("sphere-16", "gouraud") > flip_of("sphere-256", "phong"), "{csv}");
    let md = std::fs::read_to_string(out.join("speed-vs-error.md")).unwrap();
    assert!(md.contains("★") && md.contains("| cpu-f32 phong phong |") && md.contains("## Tessellation"), "{md}");
    assert!(md.contains("| cpu-f32 auto phong |") && md.contains("## auto against the fixed modes"), "{md}");
    let svg = std::fs::read_to_string(out.join("speed-vs-error.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("cpu-f32 gouraud phong"), "{}", &svg[..svg.len().min(200)]);
}
