//! Every WGSL file of the crate is used by a shader module, and every module parses and
//! validates with naga (the compiler wgpu uses), without a GPU.

use render_wgpu::shaders::modules;
use render_wgpu::wgpu::naga;
use std::path::Path;

fn wgsl_files() -> Vec<String> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".wgsl"))
        .collect();
    names.sort();
    names
}

/// Module `name`'s source parsed and validated by naga (panics with naga's message otherwise).
fn validated(name: &str, source: &str) -> (naga::Module, naga::valid::ModuleInfo) {
    let module =
        naga::front::wgsl::parse_str(source).unwrap_or_else(|e| panic!("module {name}: {}", e.emit_to_string(source)));
    let mut validator =
        naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::all());
    let info = validator.validate(&module).unwrap_or_else(|e| panic!("module {name}: {}", e.emit_to_string(source)));
    (module, info)
}

#[test]
fn every_shader_file_is_part_of_a_module() {
    let files = wgsl_files();
    assert!(!files.is_empty(), "no .wgsl file found under shaders/");
    let used: Vec<&str> = modules().iter().flat_map(|(_, parts, _)| parts.clone()).collect();
    for f in &files {
        assert!(used.contains(&f.as_str()), "shaders/{f} is not part of any shader module");
    }
    for (name, parts, source) in modules() {
        for p in parts {
            let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders").join(p))
                .unwrap_or_else(|e| panic!("{p}: {e}"));
            assert!(source.contains(text.trim()), "module {name} does not contain {p}");
        }
    }
}

#[test]
fn every_module_validates_with_naga() {
    let modules = modules();
    assert!(modules.len() >= 2, "expected the render and the compute module");
    for (name, _, source) in modules {
        let (module, _) = validated(name, &source);
        let entry_points: Vec<&str> = module.entry_points.iter().map(|e| e.name.as_str()).collect();
        let expected: &[&str] = match name {
            "render" => &["vs_flat", "fs_flat", "vs_gouraud", "fs_gouraud", "vs_phong", "fs_phong"],
            "textured" => &[
                "cs_flat_tex",
                "vs_flat_tex",
                "fs_flat_tex",
                "vs_gouraud_tex",
                "fs_gouraud_tex",
                "vs_phong_tex",
                "fs_phong_tex",
                "vs_depth_tex",
                "fs_depth_tex",
            ],
            "cull" => &["cs_cull"],
            _ => &["cs_shade"],
        };
        for e in expected {
            assert!(entry_points.contains(e), "module {name} lacks entry point {e}: {entry_points:?}");
        }
    }
}

/// The Phong fragment shaders take the draw's material from their flat inputs (the vertex
/// shaders copy it there): lavapipe loads every uniform a fragment shader reads lane by lane,
/// so a read of `draw` per pixel is what this guards against (docs/BENCHMARKS.md).
#[test]
fn the_phong_fragment_shaders_do_not_read_the_draw_uniform() {
    let mut checked = Vec::new();
    for (name, _, source) in modules() {
        let (module, info) = validated(name, &source);
        let Some((draw, _)) = module.global_variables.iter().find(|(_, g)| g.name.as_deref() == Some("draw")) else {
            continue;
        };
        for (i, ep) in module.entry_points.iter().enumerate() {
            let uses = info.get_entry_point(i)[draw];
            match ep.name.as_str() {
                "fs_phong" | "fs_phong_tex" => {
                    assert!(uses.is_empty(), "module {name}: {} reads the draw uniform ({uses:?})", ep.name);
                    checked.push(ep.name.clone());
                }
                // The vertex shaders are where the material comes from.
                "vs_phong" | "vs_phong_tex" => {
                    assert!(!uses.is_empty(), "module {name}: {} reads no draw uniform", ep.name)
                }
                _ => {}
            }
        }
    }
    for e in ["fs_phong", "fs_phong_tex"] {
        assert!(checked.iter().any(|c| c == e), "{e} not found in any module: {checked:?}");
    }
}
