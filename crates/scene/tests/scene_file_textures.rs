//! `[object.material]` textures: parsed with their locations, set on models without textures,
//! overriding a model's, combined with presets, and their errors.

use material::Material;
use material::texture::{Sampler, Textures};
use scene::{ErrorKind, Limits, Scene, parse_scene};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models")
}

/// A folder with `tex/color.png` and `tex/normal.png` (the bumpy cube's images) and the scene
/// file `scene.toml` = `text`, where `{m}` stands for the models folder.
fn scene_dir(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kappa-scene-tex-{name}-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("tex")).unwrap();
    for (from, to) in [("bumpy_cube_color.png", "color.png"), ("bumpy_cube_normal.png", "normal.png")] {
        std::fs::copy(models().join(from), dir.join("tex").join(to)).unwrap();
    }
    let text = text.replace("{m}", &models().display().to_string());
    std::fs::write(dir.join("scene.toml"), text).unwrap();
    dir
}

/// The textures of every draw of the scene in `dir`.
fn draws(dir: &Path) -> Vec<(Material, Textures, Arc<material::Mesh>)> {
    let mut s = Scene::load(&dir.join("scene.toml")).unwrap_or_else(|e| panic!("{e}"));
    s.frame().draws.into_iter().map(|d| (d.material, d.textures, d.mesh)).collect()
}

#[test]
fn texture_fields_parse_relative_to_the_scene_file_with_their_location() {
    let text = "[[object]]\nmesh = \"a.gltf\"\n[object.material]\npreset = \"jade\"\ndiffuse_texture = \"tex/a.png\"\n\
                normal_texture = \"../n.jpg\"\n";
    let s = parse_scene(text, Path::new("/scenes/test.toml")).unwrap();
    let o = &s.objects[0];
    assert_eq!(o.material, Material::preset("jade"));
    let d = o.textures.diffuse.as_ref().unwrap();
    assert_eq!((d.path.as_path(), d.at.map(|l| (l.line, l.column))), (Path::new("/scenes/tex/a.png"), Some((5, 19))));
    assert_eq!(o.textures.normal.as_ref().unwrap().path, Path::new("/scenes/../n.jpg"));
    assert!(o.textures.emissive.is_none() && !o.textures.ambient_set);
    let s = parse_scene(&format!("{text}ambient = [0, 0, 0]\n"), Path::new("/scenes/test.toml")).unwrap();
    assert!(s.objects[0].textures.ambient_set);
    let fails = |extra: &str, place: &str, reason: &str, at: (usize, usize)| {
        let t = format!("[[object]]\nmesh = \"a.gltf\"\n[object.material]\n{extra}\n");
        let e = parse_scene(&t, Path::new("/scenes/test.toml")).unwrap_err();
        assert_eq!((e.kind, e.place.as_str()), (ErrorKind::Field, place), "{e}");
        assert!(e.reason.contains(reason), "{e}");
        assert_eq!(e.location.map(|l| (l.line, l.column)), Some(at), "{e}");
    };
    fails("diffuse_texture = 3", "object[0].material.diffuse_texture", "expected a string", (4, 19));
    fails("emissive_texture = \"\"", "object[0].material.emissive_texture", "is empty", (4, 20));
    fails("specular_texture = \"s.png\"", "object[0].material.specular_texture", "unknown field", (4, 1));
}

#[test]
fn a_texture_is_set_on_a_model_without_textures() {
    let dir = scene_dir(
        "set",
        "[[object]]\nmesh = \"{m}/khronos/BoxVertexColors.gltf\"\n[object.material]\ndiffuse_texture = \"tex/color.png\"\n",
    );
    let d = draws(&dir);
    assert!(!d.is_empty());
    for (m, t, mesh) in &d {
        let base = t.base.as_ref().expect("the scene file's texture");
        assert_eq!((base.texture.width(), base.sampler, base.texcoord), (64, Sampler::default(), 0));
        assert!(t.ambient_from_base && t.normal.is_none() && t.alpha_cutoff.is_none());
        assert_eq!(*m, Material::default(), "the table replaces the material, as without textures");
        assert!(mesh.colors.is_some(), "vertex colours still multiply m_d");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_texture_overrides_the_models_and_one_file_is_shared() {
    let dir = scene_dir(
        "override",
        "[[object]]\nmesh = \"{m}/khronos/BoxTextured.gltf\"\n[object.material]\ndiffuse_texture = \"tex/color.png\"\n\
         [[object]]\nmesh = \"{m}/khronos/TextureCoordinateTest.gltf\"\n[object.material]\npreset = \"jade\"\n\
         emissive = [0.2, 0.2, 0.2]\ndiffuse_texture = \"./tex/../tex/color.png\"\nemissive_texture = \"tex/color.png\"\n",
    );
    let d = draws(&dir);
    let first = d[0].1.base.as_ref().unwrap();
    assert_eq!(first.texture.width(), 64, "not BoxTextured's 211×211 logo");
    assert_eq!(first.sampler, Sampler::default(), "not BoxTextured's sampler");
    // The second object: its four textured primitives get the file; its back plane, without
    // TEXCOORD_0, is left untextured (and noted). Jade's colours (and the emissive colour)
    // with the file's textures.
    let second: Vec<_> = d[1..].iter().collect();
    assert_eq!(second.len(), 5);
    let jade = Material::preset("jade").unwrap().with_emissive(glam::Vec3::splat(0.2)).unwrap();
    assert!(second.iter().all(|(m, ..)| *m == jade));
    let (plain, textured): (Vec<_>, Vec<_>) = second.into_iter().partition(|(_, _, mesh)| mesh.uv0.is_none());
    assert_eq!((plain.len(), plain[0].1.clone()), (1, Textures::NONE));
    for (_, t, _) in textured {
        let (base, emissive) = (t.base.as_ref().unwrap(), t.emissive.as_ref().unwrap());
        // The same file, as sRGB, once for the whole scene (two spellings of one path excepted:
        // paths are not canonicalised, so `./tex/../tex/color.png` is a file of its own).
        assert!(Arc::ptr_eq(&emissive.texture, &first.texture));
        assert_eq!(base.texture, first.texture);
        assert!(t.ambient_from_base, "ambient not given: m_a follows the texture");
    }
    let s = Scene::load(&dir.join("scene.toml")).unwrap();
    let (_, report) = s.report.gltf.iter().find(|(p, _)| p.ends_with("TextureCoordinateTest.gltf")).unwrap();
    let note = "object[1]: meshes[3].primitives[0] has no TEXCOORD_0: diffuse_texture not applied";
    assert!(report.ignored.iter().any(|n| n == note), "{:?}", report.ignored);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_explicit_ambient_stops_any_base_texture_scaling_it() {
    let dir = scene_dir(
        "ambient",
        "[[object]]\nmesh = \"{m}/khronos/BoxTextured.gltf\"\n[object.material]\nambient = [0.1, 0.1, 0.1]\n",
    );
    let d = draws(&dir);
    let t = &d[0].1;
    assert_eq!(t.base.as_ref().unwrap().texture.width(), 211, "the model's own texture stays");
    assert!(!t.ambient_from_base);
    assert_eq!(d[0].0.ambient(), glam::Vec3::splat(0.1));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_normal_texture_gives_tangentless_meshes_shared_mikktspace_tangents() {
    let dir = scene_dir(
        "normal",
        "[[object]]\nmesh = \"{m}/khronos/BoxVertexColors.gltf\"\n[object.material]\nnormal_texture = \"tex/normal.png\"\n\
         [[object]]\nmesh = \"{m}/khronos/BoxVertexColors.gltf\"\ntranslation = [0.5, 0, 0]\n[object.material]\n\
         normal_texture = \"tex/normal.png\"\n",
    );
    let d = draws(&dir);
    let half = d.len() / 2;
    for (i, (_, t, mesh)) in d.iter().enumerate() {
        let n = t.normal.as_ref().expect("normal map");
        assert_eq!((n.texture.texture.color_space(), n.scale), (material::texture::ColorSpace::Linear, 1.0));
        let tangents = mesh.tangents.as_ref().expect("generated tangents");
        assert!(tangents.iter().all(|t| (t.truncate().length() - 1.0).abs() < 1e-4 && t.w.abs() == 1.0));
        if i < half {
            assert!(Arc::ptr_eq(mesh, &d[i + half].2), "one mesh with tangents for both objects");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn texture_files_over_the_limits_are_limit_errors_at_their_field() {
    let dir = scene_dir(
        "limit",
        "[[object]]\nmesh = \"{m}/khronos/BoxVertexColors.gltf\"\n[object.material]\n  diffuse_texture = \"tex/color.png\"\n",
    );
    let tight = Limits { image_pixels: 1000, ..Limits::default() };
    let e = Scene::load_with(&dir.join("scene.toml"), &tight).err().unwrap();
    assert_eq!((e.kind, e.place.as_str()), (ErrorKind::Limit, "object[0].material.diffuse_texture"), "{e}");
    assert!(e.reason.contains("4096 pixels (64×64): over the limit `image_pixels` = 1000"), "{e}");
    assert_eq!(e.location.map(|l| (l.line, l.column)), Some((4, 21)));
    // The model (6 353 bytes) is within 10 000 bytes, the texture file (12 420) is not.
    let small = Limits { file_bytes: 10_000, ..Limits::default() };
    let e = Scene::load_with(&dir.join("scene.toml"), &small).err().unwrap();
    assert_eq!((e.kind, e.place.as_str()), (ErrorKind::Limit, "object[0].material.diffuse_texture"), "{e}");
    assert!(e.reason.contains("12420 bytes: over the limit `file_bytes` = 10000"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
