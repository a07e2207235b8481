//! The gather report costs nothing when it is not asked for: `build_frame` makes no allocation per
//! culled entity, while `build_frame_report` names each of them.

use glam::Vec3;
use hecs::World;
use material::{Camera, Mesh};
use scene::{FrameSettings, MeshHandle, Name, Transform, build_frame, build_frame_report};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts (per thread, so that tests running in
// parallel do not disturb each other).
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

/// One visible triangle and `culled` named triangles behind the camera.
fn world(culled: usize) -> World {
    let tri = MeshHandle::new(Mesh {
        positions: vec![Vec3::new(-0.5, -0.5, 0.0), Vec3::new(0.5, -0.5, 0.0), Vec3::new(0.0, 0.5, 0.0)],
        normals: vec![Vec3::Z; 3],
        colors: None,
        indices: vec![0, 1, 2],
        ..Default::default()
    });
    let mut w = World::new();
    w.spawn((Camera::default(),));
    w.spawn((tri.clone(), Transform::default()));
    for i in 0..culled {
        w.spawn((tri.clone(), Transform::from_translation(Vec3::new(0.0, 0.0, 50.0)), Name(format!("behind {i}"))));
    }
    w
}

#[test]
fn the_report_is_paid_for_only_when_asked() {
    let settings = FrameSettings::default();
    let (mut few, mut many) = (world(1), world(100));
    // Warm up (first-use allocations of the query machinery).
    let _ = build_frame(&mut few, &settings);
    let _ = build_frame(&mut many, &settings);
    let quiet = [&mut few, &mut many].map(|w| allocations(|| assert_eq!(build_frame(w, &settings).draws.len(), 1)));
    // Growing the per-frame buffers to 101 entities takes a few more allocations (logarithmic),
    // never one per culled entity.
    assert!(quiet[1] <= quiet[0] + 10, "an allocation per culled entity without a report: {quiet:?}");

    let (_, report) = build_frame_report(&mut many, &settings);
    assert_eq!(report.culled_draws.len(), 100);
    assert_eq!(report.culled_draws[7].name, "behind 7");
    let reported = allocations(|| drop(build_frame_report(&mut many, &settings)));
    assert!(reported >= quiet[1] + 150, "names and reasons are made for the report: {reported} vs {}", quiet[1]);
}
