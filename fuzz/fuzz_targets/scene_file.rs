//! Scene-file parsing of arbitrary text: an error or a scene, never a panic. Only parses (mesh
//! paths are resolved but no file is read).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = scene::parse_scene(text, std::path::Path::new("/fuzz/scene.toml"));
    }
});
