//! glTF and GLB loading of arbitrary bytes, then spawning and gathering what loads: an error or
//! a frame, never a panic. Relative URIs resolve into a folder that does not exist, so no file
//! is read.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(asset) = scene::load_gltf_slice(data, std::path::Path::new("/nonexistent-fuzz-dir/model.gltf")) else {
        return;
    };
    let mut s = scene::Scene::new();
    scene::spawn_asset(&mut s.world, &asset, Default::default(), "fuzz", Default::default());
    s.set_size(16, 12);
    let frame = s.frame();
    assert!(frame.draws.len() <= asset.nodes.iter().map(|n| n.primitives.len()).sum::<usize>());
});
