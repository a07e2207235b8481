//! Which camera a [`Scene`] renders from: the program's, never the framing camera once the
//! program has one (issue 10: `set_size` before spawning used to make the framing camera win).

use glam::Vec3;
use material::{Camera, Material, Mesh};
use scene::{FramingCamera, LightSource, MeshHandle, Scene, Transform};

fn triangle() -> MeshHandle {
    MeshHandle::new(Mesh {
        positions: vec![Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0)],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 2],
        ..Default::default()
    })
}

/// The README's program, up to its camera.
fn readme_scene() -> Scene {
    let mut scene = Scene::new();
    scene.set_size(32, 32);
    scene.world.spawn((triangle(), Transform::default(), Material::preset("gold").unwrap()));
    scene
        .world
        .spawn((LightSource(lighting_math::Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)), Transform::default()));
    scene
}

fn framing_cameras(scene: &Scene) -> usize {
    scene.world.query::<&FramingCamera>().iter().count()
}

#[test]
fn a_camera_spawned_after_set_size_wins_over_the_framing_camera() {
    let mut scene = readme_scene();
    // The case: a camera looking away from the triangle.
    let away = Camera { eye: Vec3::new(0.0, 0.0, 3.0), target: Vec3::new(0.0, 0.0, 10.0), ..Camera::default() };
    let e = scene.world.spawn((away,));
    let (frame, report) = scene.frame_report();
    assert_eq!(report.camera, Some(e));
    assert_eq!((frame.world_camera().eye, frame.world_camera().target), (away.eye, away.target));
    assert_eq!(report.draws, 0, "the triangle is behind the camera: culled");
    // A later resize neither spawns a framing camera nor takes the view back.
    scene.set_size(64, 48);
    assert_eq!(framing_cameras(&scene), 0);
    assert_eq!(scene.camera().1, Some(e));
}

#[test]
fn the_framing_camera_frames_the_meshes_until_the_program_sets_one() {
    let mut scene = readme_scene();
    scene.reframe();
    assert_eq!(framing_cameras(&scene), 1);
    let (framed, _) = scene.camera();
    assert!(framed.eye.length() > 1.0 && framed.target.length() < 1e-3, "looks at the triangle: {framed:?}");
    let (_, report) = scene.frame_report();
    assert_eq!(report.draws, 1);
    scene.set_size(64, 32);
    assert_eq!(framing_cameras(&scene), 1, "re-placed, not duplicated");

    let mine = Camera { eye: Vec3::new(0.5, 0.0, 4.0), ..Camera::default() };
    let e = scene.set_camera(mine);
    assert_eq!(framing_cameras(&scene), 0);
    assert_eq!(scene.report.camera, scene::CameraSource::Program);
    assert_eq!(scene.camera(), (mine, Some(e)));
    // A second call moves the same camera.
    let moved = Camera { eye: Vec3::new(-0.5, 0.0, 4.0), ..mine };
    assert_eq!(scene.set_camera(moved), e);
    assert_eq!(scene.camera(), (moved, Some(e)));
    assert_eq!(scene.world.query::<&Camera>().iter().count(), 1);
}

#[test]
fn set_camera_takes_over_from_a_scene_files_active_camera() {
    let mut scene = readme_scene();
    let file_cam = scene.world.spawn((Camera::default(), scene::ActiveCamera));
    let mine = Camera { eye: Vec3::new(0.0, 2.0, 4.0), ..Camera::default() };
    let e = scene.set_camera(mine);
    assert_ne!(e, file_cam);
    assert_eq!(scene.camera(), (mine, Some(e)));
    assert!(!scene.world.satisfies::<&scene::ActiveCamera>(file_cam));
}
