mod common;
use glam::Vec3;
use lighting_math::Light;
use material::{Draw, Frame, Material, Mesh, Output, ShadingMode};
use std::sync::Arc;
#[test]
fn smoke() {
    let Some(mut r) = common::gpu("smoke") else { return };
    let mesh = Mesh {
        positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 2],
    };
    let frame = Frame {
        output: Output { width: 32, height: 32, ..Output::default() },
        lights: vec![Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)],
        draws: vec![Draw { mesh: Arc::new(mesh), transform: glam::Mat4::IDENTITY, material: Material::default(), shading: ShadingMode::Phong }],
        ..Frame::default()
    };
    let img = r.render(&frame).unwrap();
    for y in 0..32 { let row: String = (0..32).map(|x| if img.rgba8[((y*32+x)*4) as usize] > 100 {'#'} else {'.'}).collect(); println!("{row}"); }
    println!("{:?} {:?}", img.linear[16*32+16], img.depth[16*32+16]);
}
