//! The systems over hand-built worlds: transform propagation, culling, light gathering.

use glam::{Mat4, Quat, Vec3};
use hecs::World;
use lighting_math::{Attenuation, Cone, Light, LightKind};
use material::{Camera, Material, Mesh, ShadingMode};
use scene::{
    ActiveCamera, FrameSettings, GlobalTransform, HierarchyError, HierarchyReport, LightCounts, LightSource,
    MeshHandle, Name, Parent, Shading, Transform, build_frame, build_frame_report, gather_frame_report,
    propagate_transforms, set_parent,
};
use std::f32::consts::FRAC_PI_2;

fn tri() -> MeshHandle {
    MeshHandle::new(Mesh {
        positions: vec![Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, -0.5, 0.0), Vec3::new(0.0, 0.5, 0.0)],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 2],
        ..Default::default()
    })
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).length() < 1e-5
}

/// A world with the default camera (eye (0, 0, 5) looking at the origin).
fn world() -> World {
    let mut w = World::new();
    w.spawn((Camera::default(),));
    w
}

#[test]
fn global_transforms_compose_down_a_hierarchy() {
    let mut w = World::new();
    let a = w.spawn((Transform::from_translation(Vec3::X).with_rotation(Quat::from_rotation_z(FRAC_PI_2)),));
    let b = w.spawn((Transform::from_translation(Vec3::X).with_scale(Vec3::splat(2.0)),));
    let c = w.spawn((Transform::from_translation(Vec3::X),));
    set_parent(&mut w, b, a).unwrap();
    set_parent(&mut w, c, b).unwrap();
    let report = propagate_transforms(&mut w);
    assert_eq!(report, HierarchyReport::default());
    let g = |w: &World, e| w.get::<&GlobalTransform>(e).unwrap().0.as_mat4();
    // a: at (1,0,0), rotated 90° about Z: its +X is world +Y.
    assert!(close(g(&w, b).transform_point3(Vec3::ZERO), Vec3::new(1.0, 1.0, 0.0)));
    // c is 1 unit along b's +X, which is scaled by 2 and rotated: world +2Y from b.
    assert!(close(g(&w, c).transform_point3(Vec3::ZERO), Vec3::new(1.0, 3.0, 0.0)));
    // Moving the root moves every descendant on the next propagation.
    w.get::<&mut Transform>(a).unwrap().translation = glam::DVec3::new(5.0, 0.0, 0.0);
    propagate_transforms(&mut w);
    assert!(close(g(&w, c).transform_point3(Vec3::ZERO), Vec3::new(5.0, 3.0, 0.0)));
}

#[test]
fn deep_hierarchies_do_not_overflow_the_stack() {
    let mut w = World::new();
    let chain: Vec<_> = (0..100_001).map(|_| w.spawn((Transform::from_translation(Vec3::X),))).collect();
    // Linked from the leaf upwards, so that set_parent's cycle check stays O(1) per link.
    for pair in chain.windows(2) {
        set_parent(&mut w, pair[0], pair[1]).unwrap();
    }
    let parent = chain[0];
    propagate_transforms(&mut w);
    let x = w.get::<&GlobalTransform>(parent).unwrap().0.w_axis.x;
    assert_eq!(x, 100_001.0);
}

#[test]
fn cycles_are_refused_by_set_parent_and_detected_by_propagation() {
    let mut w = World::new();
    let a = w.spawn((Transform::default(), Name("a".into()), tri()));
    let b = w.spawn((Transform::default(),));
    let c = w.spawn((Transform::default(),));
    set_parent(&mut w, b, a).unwrap();
    set_parent(&mut w, c, b).unwrap();
    assert_eq!(set_parent(&mut w, a, c), Err(HierarchyError::Cycle { child: a, parent: c }));
    assert_eq!(set_parent(&mut w, a, a), Err(HierarchyError::Cycle { child: a, parent: a }));
    // Moving c's Parent (which points at b) onto a closes the cycle a → b → a behind
    // set_parent's back; propagation must notice.
    let moved: Parent = w.remove_one::<Parent>(c).unwrap();
    assert_eq!(moved.entity(), b);
    w.insert_one(a, moved).unwrap();
    let report = propagate_transforms(&mut w);
    assert!(report.cycles.contains(&a), "{report:?}");
    assert!(w.get::<&GlobalTransform>(a).is_err());
    let (frame, gathered) = gather_frame_report(&w, &FrameSettings::default());
    assert!(frame.draws.is_empty());
    assert_eq!(gathered.invalid.len(), 1);
    assert!(gathered.invalid[0].name == "a" && gathered.invalid[0].reason.contains("cycle"));
}

#[test]
fn draws_carry_world_transform_material_and_shading() {
    let mut w = world();
    let jade = Material::preset("jade").unwrap();
    let a = w.spawn((
        tri(),
        Transform::from_translation(Vec3::new(0.5, 0.0, 0.0)),
        jade,
        Shading::fixed(ShadingMode::Flat),
    ));
    w.spawn((tri(),)); // no transform: identity; no material: the default; no shading: the frame's
    let settings = FrameSettings { shading: ShadingMode::Gouraud.into(), ..Default::default() };
    let (frame, report) = build_frame_report(&mut w, &settings);
    assert_eq!((report.draws, report.triangles), (2, 2));
    // The frame is in eye space: the camera's eye (0, 0, 5) at its origin.
    assert_eq!(frame.origin, glam::DVec3::new(0.0, 0.0, 5.0));
    assert_eq!(frame.draws[0].transform, Mat4::from_translation(Vec3::new(0.5, 0.0, -5.0)));
    assert_eq!((frame.draws[0].material, frame.draws[0].shading), (jade, ShadingMode::Flat));
    assert_eq!((frame.draws[1].material, frame.draws[1].shading), (Material::default(), ShadingMode::Gouraud));
    assert_eq!(frame.world_camera(), Camera::default());
    assert!(w.get::<&GlobalTransform>(a).is_ok());
}

#[test]
fn draws_outside_the_frustum_are_culled() {
    let mut w = world();
    let cases = [
        ("centre", Vec3::ZERO, true),
        ("behind the camera", Vec3::new(0.0, 0.0, 8.0), false),
        ("far left", Vec3::new(-30.0, 0.0, 0.0), false),
        ("above", Vec3::new(0.0, 30.0, 0.0), false),
        ("past far", Vec3::new(0.0, 0.0, -200.0), false),
        ("at the edge, half inside", Vec3::new(2.5, 0.0, 0.0), true),
    ];
    for (name, at, _) in cases {
        w.spawn((tri(), Transform::from_translation(at), Name(name.into())));
    }
    // A big mesh whose centre is outside but whose box reaches in.
    let big = w.spawn((tri(), Transform::from_translation(Vec3::new(10.0, 0.0, 0.0)).with_scale(Vec3::splat(30.0))));
    let _ = big;
    let (frame, report) = build_frame_report(&mut w, &FrameSettings::default());
    let culled: Vec<&str> = report.culled_draws.iter().map(|s| s.name.as_str()).collect();
    let expected: Vec<&str> = cases.iter().filter(|c| !c.2).map(|c| c.0).collect();
    assert_eq!(culled, expected);
    assert_eq!(frame.draws.len(), 3);
}

#[test]
fn lights_are_transformed_to_world_space() {
    let mut w = world();
    w.spawn((tri(),));
    let rig = w.spawn((
        Transform::from_translation(Vec3::new(0.0, 2.0, 0.0)).with_rotation(Quat::from_rotation_x(-FRAC_PI_2)),
    ));
    let spot = Light::spot(Vec3::new(0.0, 0.0, 1.0), Vec3::NEG_Z, Vec3::ONE, 1.0)
        .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 20.0 })
        .with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.0, quadratic: 0.5 });
    let s = w.spawn((LightSource(spot), Transform::default()));
    set_parent(&mut w, s, rig).unwrap();
    let sun = w.spawn((
        LightSource(Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)),
        Transform::default().with_rotation(Quat::from_rotation_y(FRAC_PI_2)).with_scale(Vec3::splat(3.0)),
    ));
    let _ = sun;
    w.spawn((LightSource(Light::ambient(Vec3::ONE, 0.1)),)); // no transform: as given
    let (frame, report) = build_frame_report(&mut w, &FrameSettings::default());
    assert_eq!(report.lights, LightCounts { point: 0, spot: 1, directional: 1, ambient: 1 });
    let LightKind::Spot { position, direction, attenuation, cone } = frame.lights[0].kind else { panic!() };
    // Rotating −90° about X maps local +Z to world +Y and −Z to −Y.
    let position = frame.world_point(position);
    assert!(close(position, Vec3::new(0.0, 3.0, 0.0)), "{position}");
    assert!(close(direction, Vec3::NEG_Y), "{direction}");
    assert_eq!(cone, Cone::Smooth { inner_deg: 10.0, outer_deg: 20.0 });
    assert_eq!(attenuation, Attenuation::Classic { constant: 1.0, linear: 0.0, quadratic: 0.5 });
    // Directions stay unit length under scale: −Z rotated 90° about Y is −X.
    let LightKind::Directional { direction } = frame.lights[1].kind else { panic!() };
    assert!(close(direction, Vec3::NEG_X), "{direction}");
}

#[test]
fn lights_whose_range_reaches_no_visible_draw_are_dropped() {
    let mut w = world();
    w.spawn((tri(),)); // visible, at the origin
    w.spawn((tri(), Transform::from_translation(Vec3::new(0.0, 0.0, 50.0)))); // behind the camera, culled
    let ranged = |p: Vec3, r: f32| {
        LightSource(Light::point(p, Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: r }))
    };
    w.spawn((ranged(Vec3::new(0.0, 0.0, 2.0), 2.5), Name("reaches".into())));
    w.spawn((ranged(Vec3::new(0.0, 0.0, 10.0), 2.0), Name("too short".into())));
    w.spawn((ranged(Vec3::new(0.0, 0.0, 50.0), 5.0), Name("only reaches the culled draw".into())));
    w.spawn((LightSource(Light::point(Vec3::new(0.0, 0.0, 1000.0), Vec3::ONE, 1.0)), Name("no range".into())));
    // A ranged light outside the frustum but reaching a visible draw stays.
    w.spawn((ranged(Vec3::new(0.0, 3.0, 0.0), 3.2), Name("off-screen but reaching".into())));
    let (frame, report) = build_frame_report(&mut w, &FrameSettings::default());
    let dropped: Vec<&str> = report.dropped_lights.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(dropped, ["too short", "only reaches the culled draw"]);
    assert_eq!(frame.lights.len(), 3);
    assert_eq!(report.lights.point, 3);
}

#[test]
fn switched_off_lights_are_dropped() {
    let mut w = world();
    w.spawn((tri(),));
    let off = |l: Light| LightSource(l.with_colors(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO));
    w.spawn((LightSource(Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0)), Name("sun".into())));
    w.spawn((off(Light::point(Vec3::new(0.0, 0.0, 2.0), Vec3::ONE, 1.0)), Name("lamp".into())));
    w.spawn((off(Light::spot(Vec3::new(0.0, 0.0, 2.0), Vec3::NEG_Z, Vec3::ONE, 1.0)), Name("torch".into())));
    w.spawn((LightSource(Light::ambient(Vec3::ZERO, 1.0)), Name("dark ambient".into())));
    // One colour is enough to keep a light.
    let glow = Light::point(Vec3::ONE, Vec3::ONE, 1.0).with_colors(Vec3::splat(0.1), Vec3::ZERO, Vec3::ZERO);
    w.spawn((LightSource(glow), Name("glow".into())));
    let (frame, report) = build_frame_report(&mut w, &FrameSettings::default());
    let dropped: Vec<&str> = report.dropped_lights.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(dropped, ["lamp", "torch", "dark ambient"]);
    assert!(report.dropped_lights.iter().all(|s| s.reason.contains("switched off")), "{report}");
    assert_eq!(frame.lights.len(), 2);
    assert!(matches!(frame.lights[0].kind, LightKind::Directional { .. }));
    assert!(matches!(frame.lights[1].kind, LightKind::Point { .. }));
}

#[test]
fn invalid_meshes_and_lights_are_reported_not_drawn() {
    let mut w = world();
    let bad = MeshHandle::new(Mesh {
        positions: vec![Vec3::ZERO],
        normals: vec![],
        colors: None,
        indices: vec![0, 0, 0],
        ..Default::default()
    });
    w.spawn((bad, Name("bad mesh".into())));
    w.spawn((MeshHandle::new(Mesh::default()), Name("empty".into())));
    // Zero scale collapses the spot direction: invalid in world space.
    w.spawn((
        LightSource(Light::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, 1.0)),
        Transform::default().with_scale(Vec3::ZERO),
        Name("squashed".into()),
    ));
    let (frame, report) = build_frame_report(&mut w, &FrameSettings::default());
    assert!(frame.draws.is_empty() && frame.lights.is_empty());
    let names: Vec<&str> = report.invalid.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["bad mesh", "empty", "squashed"]);
    assert!(report.invalid[0].reason.contains("normals"));
    assert!(report.invalid[2].reason.contains("direction"));
}

#[test]
fn the_active_camera_wins_and_cameras_follow_their_transform() {
    let mut w = World::new();
    w.spawn((Camera::default(),));
    let rig = w.spawn((Transform::from_translation(Vec3::new(10.0, 0.0, 0.0)),));
    let cam = w.spawn((Camera::default(), ActiveCamera, Transform::default()));
    set_parent(&mut w, cam, rig).unwrap();
    let (frame, report) = build_frame_report(&mut w, &FrameSettings::default());
    assert_eq!(report.camera, Some(cam));
    let c = frame.world_camera();
    assert!(close(c.eye, Vec3::new(10.0, 0.0, 5.0)) && close(c.target, Vec3::new(10.0, 0.0, 0.0)));
    // Without any camera: the default one, reported as None.
    let (frame, report) = build_frame_report(&mut World::new(), &FrameSettings::default());
    assert_eq!((frame.world_camera(), report.camera), (Camera::default(), None));
}

#[test]
fn a_mirrored_object_keeps_its_box_for_culling() {
    let mut w = world();
    w.spawn((tri(), Transform::default().with_scale(Vec3::new(-1.0, 1.0, 1.0))));
    let frame = build_frame(&mut w, &FrameSettings::default());
    assert!(frame.draws[0].mirrored());
}
