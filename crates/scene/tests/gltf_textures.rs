//! glTF textures: the Khronos samples and the generated models of `assets/models/`, loaded
//! with their images, samplers, texture-coordinate sets, transforms, tangents and alpha modes,
//! and carried by the ECS into each draw.

mod common;

use glam::{Vec2, Vec3, Vec4};
use material::shapes;
use material::texture::{ColorSpace, Filter, Sampler, Textures, UvTransform, Wrap};
use scene::gltf::AssetPrimitive;
use scene::{GltfAsset, Scene, load_gltf, load_gltf_slice};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn model(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models").join(name)
}

fn load(name: &str) -> GltfAsset {
    load_gltf(&model(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// Every drawn primitive, in node order.
fn prims(a: &GltfAsset) -> Vec<&AssetPrimitive> {
    a.nodes.iter().flat_map(|n| &n.primitives).collect()
}

/// The file `name` as JSON, changed by `edit`, loaded as if it were the file itself.
fn edited(name: &str, edit: impl FnOnce(&mut gltf::json::Value)) -> Result<GltfAsset, scene::LoadError> {
    let text = std::fs::read(model(name)).unwrap();
    let mut json: gltf::json::Value = gltf::json::deserialize::from_slice(&text).unwrap();
    edit(&mut json);
    let bytes = gltf::json::serialize::to_vec(&json).unwrap();
    load_gltf_slice(&bytes, &model(name))
}

#[test]
fn box_textured_has_its_png_sampler_and_coordinates() {
    let a = load("khronos/BoxTextured.gltf");
    let p = prims(&a)[0];
    let base = p.textures.base.as_ref().expect("baseColorTexture");
    assert_eq!((base.texture.width(), base.texture.height()), (211, 211));
    assert_eq!(base.texture.color_space(), ColorSpace::Srgb);
    assert_eq!(base.texture.level_count(), 8, "211 → 105 → 52 → 26 → 13 → 6 → 3 → 1");
    // magFilter 9729, minFilter 9986 (NEAREST_MIPMAP_LINEAR), wrap 10497 both ways.
    let expected = Sampler {
        wrap_u: Wrap::Repeat,
        wrap_v: Wrap::Repeat,
        mag: Filter::Linear,
        min: Filter::Nearest,
        mipmap: Some(Filter::Linear),
    };
    assert_eq!(base.sampler, expected);
    assert_eq!((base.texcoord, base.transform), (0, UvTransform::IDENTITY));
    let t = &p.textures;
    assert!(t.emissive.is_none() && t.normal.is_none() && t.alpha_cutoff.is_none());
    assert!(t.ambient_from_base && t.base_alpha == 1.0);
    let mesh = p.mesh.mesh();
    let uv = mesh.uv0.as_ref().expect("TEXCOORD_0");
    assert_eq!(uv.len(), mesh.positions.len());
    // u runs over six copies of the image (the sampler repeats it), v over one.
    assert!(uv.iter().all(|t| (0.0..=6.0).contains(&t.x) && (0.0..=1.0).contains(&t.y)), "{uv:?}");
    assert_eq!(uv.iter().map(|t| t.x).fold(0.0, f32::max), 6.0);
    assert!(mesh.uv1.is_none() && mesh.tangents.is_none(), "no normal map: no tangents made");
    assert!(!a.report.ignored.iter().any(|n| n.contains("texture")), "{:?}", a.report.ignored);
}

#[test]
fn texture_coordinate_test_shares_one_texture_between_four_materials() {
    let a = load("khronos/TextureCoordinateTest.gltf");
    let p = prims(&a);
    let textured: Vec<_> = p.iter().filter_map(|p| p.textures.base.as_ref()).collect();
    assert_eq!((p.len(), textured.len()), (5, 4), "the back plane has no texture");
    for t in &textured {
        assert!(Arc::ptr_eq(&t.texture, &textured[0].texture), "one image, one Arc");
        assert_eq!(t.sampler, Sampler::default(), "`{{}}`: filters undefined, trilinear");
    }
    assert_eq!((textured[0].texture.width(), textured[0].texture.height()), (512, 512));
    let back = p.iter().find(|p| p.textures.base.is_none()).unwrap();
    assert_eq!(back.textures, Textures::NONE);
    // The base colour factor stays in the material (glTF: factor × texture): TopRightMat's.
    let expected = material::Material::from_metallic_roughness(&material::MetallicRoughness {
        base_color: Vec3::new(0.8, 0.08, 0.0),
        metallic: 0.0,
        ..Default::default()
    })
    .unwrap();
    let top_right = p.iter().find(|p| (p.material.diffuse() - expected.diffuse()).length() < 1e-6);
    assert!(top_right.is_some_and(|p| p.textures.base.is_some()));
}

#[test]
fn vertex_color_test_keeps_colours_tangents_and_two_textures() {
    let a = load("khronos/VertexColorTest.gltf");
    let p = prims(&a);
    assert_eq!(p.len(), 2);
    let (label, checks) = (p[0].textures.base.as_ref().unwrap(), p[1].textures.base.as_ref().unwrap());
    assert!(!Arc::ptr_eq(&label.texture, &checks.texture));
    for t in [label, checks] {
        assert_eq!((t.texture.width(), t.texture.height()), (256, 256));
    }
    let m = p[1].mesh.mesh();
    assert!(m.colors.is_some() && m.uv0.is_some());
    let tangents = m.tangents.as_ref().expect("TANGENT");
    assert_eq!(tangents.len(), m.positions.len());
    assert!(tangents.iter().all(|t| (t.truncate().length() - 1.0).abs() < 1e-3 && t.w.abs() == 1.0));
}

#[test]
fn the_bumpy_cube_reads_images_beside_it_and_gets_mikktspace_tangents() {
    let a = load("bumpy_cube.gltf");
    let p = prims(&a)[0];
    let base = p.textures.base.as_ref().unwrap();
    let normal = p.textures.normal.as_ref().expect("normalTexture");
    assert_eq!(
        (base.texture.color_space(), normal.texture.texture.color_space()),
        (ColorSpace::Srgb, ColorSpace::Linear)
    );
    assert_eq!((normal.texture.texture.width(), normal.texture.texture.level_count(), normal.scale), (64, 7, 1.0));
    // The grout texel (0, 0) is (90, 90, 95) in sRGB: decoded to linear.
    let grout = base.texture.texel(0, 0, 0);
    assert!((grout.x - material::texture::srgb_to_linear(90.0 / 255.0)).abs() < 1e-6, "{grout}");
    // The file has no TANGENT: MikkTSpace's are those `shapes::cube` carries by construction.
    let m = p.mesh.mesh();
    let expected = shapes::cube(0.5).tangents.unwrap();
    let got = m.tangents.as_ref().expect("generated tangents");
    assert_eq!(got.len(), expected.len(), "no vertex split on a cube whose faces each map the whole texture");
    for (g, e) in got.iter().zip(&expected) {
        assert!((*g - *e).abs().max_element() < 1e-4, "{g} vs {e}");
    }
}

#[test]
fn texture_modes_cover_samplers_transforms_sets_mask_and_glb_images() {
    let a = load("texture_modes.glb");
    let p = prims(&a);
    assert_eq!(p.len(), 4);
    // Clamp, nearest, no mipmaps; its coordinates run past [0, 1].
    let clamp = p[0].textures.base.as_ref().unwrap();
    let nearest = Sampler {
        wrap_u: Wrap::ClampToEdge,
        wrap_v: Wrap::ClampToEdge,
        mag: Filter::Nearest,
        min: Filter::Nearest,
        mipmap: None,
    };
    assert_eq!(clamp.sampler, nearest);
    assert_eq!(p[0].mesh.mesh().uv0.as_ref().unwrap()[0], Vec2::new(-0.25, 1.25));
    // The checker's corner texels, from the GLB's bufferView: red top left, yellow bottom right.
    let red = clamp.texture.texel(0, 0, 0);
    assert!((red - Vec4::new(0.7157, 0.0213, 0.0213, 1.0)).abs().max_element() < 1e-3, "{red}");
    assert!(clamp.texture.texel(0, 3, 3).z < 0.05 && clamp.texture.texel(0, 3, 3).x > 0.7);
    // The same image, mirrored along u, trilinear, transformed.
    let mirrored = p[1].textures.base.as_ref().unwrap();
    assert!(Arc::ptr_eq(&clamp.texture, &mirrored.texture), "one image shared by two textures");
    assert_eq!((mirrored.sampler.wrap_u, mirrored.sampler.wrap_v), (Wrap::MirroredRepeat, Wrap::Repeat));
    assert_eq!(mirrored.sampler.mipmap, Some(Filter::Linear));
    let expected = UvTransform { offset: Vec2::new(0.5, 0.0), rotation: 0.3, scale: Vec2::splat(2.0) };
    assert_eq!(mirrored.transform, expected);
    // MASK with its cutoff; the emissive texture reads set 1.
    let mask = &p[2].textures;
    assert_eq!((mask.alpha_cutoff, mask.base_alpha), (Some(0.4), 1.0));
    let emissive = mask.emissive.as_ref().unwrap();
    assert_eq!((emissive.texcoord, emissive.texture.color_space()), (1, ColorSpace::Srgb));
    assert!(p[2].mesh.mesh().uv1.is_some());
    assert_eq!(p[2].material.emissive(), Vec3::new(1.0, 0.6, 0.2));
    let cutout = mask.base.as_ref().unwrap();
    assert_eq!((cutout.texture.texel(0, 0, 0).w, cutout.texture.texel(0, 4, 4).w), (1.0, 0.0), "holes");
    // The normal map's set comes from KHR_texture_transform's texCoord (1 over the file's 0),
    // and its tangents from the file.
    let waves = p[3].textures.normal.as_ref().unwrap();
    assert_eq!((waves.texture.texcoord, waves.scale), (1, 0.8));
    assert_eq!(waves.texture.transform, UvTransform { scale: Vec2::splat(3.0), ..UvTransform::IDENTITY });
    assert_eq!(waves.texture.sampler.mipmap, Some(Filter::Nearest), "minFilter 9985");
    assert!(p[3].mesh.mesh().tangents.as_ref().unwrap().iter().all(|t| *t == Vec4::new(1.0, 0.0, 0.0, 1.0)));
}

#[test]
fn mask_defaults_its_cutoff_blend_is_noted_and_unsupported_textures_are_reported() {
    let a = edited("khronos/BoxTextured.gltf", |j| {
        j["materials"][0]["alphaMode"] = "MASK".into();
        j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"] =
            gltf::json::Value::from(vec![1.0, 1.0, 1.0, 0.25]);
    })
    .unwrap();
    assert_eq!((prims(&a)[0].textures.alpha_cutoff, prims(&a)[0].textures.base_alpha), (Some(0.5), 0.25));
    let a = edited("khronos/BoxTextured.gltf", |j| {
        j["materials"][0]["alphaMode"] = "BLEND".into();
        j["materials"][0]["occlusionTexture"] = gltf::json::deserialize::from_str(r#"{"index":0}"#).unwrap();
    })
    .unwrap();
    assert_eq!(prims(&a)[0].textures.alpha_cutoff, None, "BLEND is drawn opaque");
    let notes = &a.report.ignored;
    assert!(notes.iter().any(|n| n == "materials[0]: alphaMode BLEND is drawn opaque (no blending)"), "{notes:?}");
    assert!(notes.iter().any(|n| n == "materials[0].occlusionTexture: not supported (ignored)"), "{notes:?}");
}

#[test]
fn a_texture_on_a_set_the_primitive_lacks_is_left_out_and_noted() {
    let a = edited("khronos/BoxTextured.gltf", |j| {
        j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1.into();
    })
    .unwrap();
    assert!(prims(&a)[0].textures.base.is_none());
    let notes = &a.report.ignored;
    let expected = "meshes[0].primitives[0]: baseColorTexture reads TEXCOORD_1, which the primitive lacks (not drawn)";
    assert!(notes.iter().any(|n| n == expected), "{notes:?}");
}

#[test]
fn texture_transform_may_be_required_and_overrides_the_set() {
    let a = edited("khronos/BoxTextured.gltf", |j| {
        j["extensionsUsed"] = gltf::json::Value::from(vec!["KHR_texture_transform"]);
        j["extensionsRequired"] = gltf::json::Value::from(vec!["KHR_texture_transform"]);
        let t: gltf::json::Value =
            gltf::json::deserialize::from_str(r#"{"KHR_texture_transform":{"rotation":1.5,"texCoord":0}}"#).unwrap();
        j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["texCoord"] = 1.into();
        j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = t;
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let base = prims(&a)[0].textures.base.as_ref().expect("set 0 through the override");
    assert_eq!((base.texcoord, base.transform.rotation), (0, 1.5));
}

#[test]
fn textures_become_components_and_reach_the_draws() {
    let mut s = Scene::load(&model("khronos/TextureCoordinateTest.gltf")).unwrap();
    let with = s.world.query::<&Textures>().iter().count();
    assert_eq!(with, 4, "the untextured back plane has no Textures component");
    let frame = s.frame();
    let textured: Vec<_> = frame.draws.iter().filter(|d| d.textures.base.is_some()).collect();
    assert_eq!((frame.draws.len(), textured.len()), (5, 4));
    assert!(frame.draws.iter().filter(|d| d.textures.base.is_none()).all(|d| d.textures == Textures::NONE));
    let mut cube = Scene::load(&model("bumpy_cube.gltf")).unwrap();
    let d = &cube.frame().draws[0];
    assert!(d.textures.normal.is_some() && d.mesh.tangents.is_some());
    // A component added by a program is drawn too, and removing it untextures the draw.
    let e = cube.world.query::<(scene::hecs::Entity, &Textures)>().iter().map(|(e, _)| e).next().unwrap();
    cube.world.remove_one::<Textures>(e).unwrap();
    assert_eq!(cube.frame().draws[0].textures, Textures::NONE);
}

/// A triangle whose TEXCOORD_0 is `uv` (3 elements, each `stride` bytes apart) of
/// `componentType` `component`.
fn triangle_with_uvs(
    component: u32,
    normalized: bool,
    stride: usize,
    uv: &[u8],
) -> Result<GltfAsset, scene::LoadError> {
    let mut bin: Vec<u8> =
        [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|f| f.to_le_bytes()).collect();
    bin.extend_from_slice(&[0, 0, 1, 0, 2, 0, 0, 0]);
    bin.extend_from_slice(uv);
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"TEXCOORD_0":2}},"indices":1}}]}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}},
          {{"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}},
          {{"bufferView":2,"componentType":{component},"normalized":{normalized},"count":3,"type":"VEC2"}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}},{{"buffer":0,"byteOffset":36,"byteLength":6}},
          {{"buffer":0,"byteOffset":44,"byteLength":{},"byteStride":{stride}}}],
        "buffers":[{{"byteLength":{},"uri":"data:application/octet-stream;base64,{}"}}]}}"#,
        uv.len(),
        bin.len(),
        common::writer::base64(&bin)
    );
    load_gltf_slice(json.as_bytes(), &model("uvs.gltf"))
}

#[test]
fn integer_texture_coordinates_are_normalized() {
    let expected = [Vec2::new(0.0, 1.0), Vec2::new(1.0, 1.0), Vec2::new(0.0, 0.0)];
    let u16s: Vec<u8> = [0u16, 65535, 65535, 65535, 0, 0].iter().flat_map(|v| v.to_le_bytes()).collect();
    let a = triangle_with_uvs(5123, true, 4, &u16s).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(a.nodes[0].primitives[0].mesh.mesh().uv0.as_deref(), Some(&expected[..]));
    // Unsigned bytes, each element padded to 4 bytes (glTF's vertex alignment).
    let a = triangle_with_uvs(5121, true, 4, &[0, 255, 0, 0, 255, 255, 0, 0, 0, 0, 0, 0]).unwrap();
    assert_eq!(a.nodes[0].primitives[0].mesh.mesh().uv0.as_deref(), Some(&expected[..]));
    let e = triangle_with_uvs(5123, false, 4, &u16s).unwrap_err();
    assert_eq!(e.place, "meshes[0].primitives[0]");
    assert!(e.reason.contains("TEXCOORD_0 (accessor 2): integer texture coordinates must be normalized"), "{e}");
}
