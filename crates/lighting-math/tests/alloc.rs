//! `Lighting::shade`, `Lighting::shade_batch` and `Lighting::shade_batch_subset` allocate
//! nothing (they run per vertex and per pixel block): counted with a global allocator wrapper.

mod common;

use glam::Vec3;
use lighting_math::{Attenuation, BatchInput, Cone, Eye, Light, Lighting, LightingOptions, Surface};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (other threads of the test harness do not count).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// SAFETY: forwards to the system allocator unchanged; only counts the calls.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller upholds `alloc`'s contract, passed on as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn shading_does_not_allocate() {
    let lights: Vec<Light> = (0..16)
        .map(|i| {
            let p = Vec3::new(i as f32, 3.0, 1.0);
            match i % 3 {
                0 => Light::point(p, Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 10.0 }),
                1 => Light::spot(p, Vec3::NEG_Y, Vec3::ONE, 1.0)
                    .with_cone(Cone::Smooth { inner_deg: 5.0, outer_deg: 30.0 }),
                _ => Light::directional(Vec3::new(0.1, -1.0, 0.0), Vec3::ONE, 0.2),
            }
        })
        .collect();
    let lighting =
        Lighting::new(&lights, LightingOptions::default(), Eye::looking_at(Vec3::new(0.0, 2.0, 5.0), Vec3::ZERO));
    let surface = Surface { specular: Vec3::splat(0.5), ..Surface::default() };
    let n = 1000;
    let xs: Vec<f32> = (0..n).map(|i| i as f32 * 0.01).collect();
    let zeros = vec![0.0f32; n];
    let ones = vec![1.0f32; n];
    let back = vec![false; n];
    let (mut r, mut g, mut b) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let levels = common::levels();

    let before = allocations();
    let mut acc = 0.0;
    for x in &xs {
        acc += lighting.shade(Vec3::new(*x, 0.0, 0.0), Vec3::Y, false, &surface).sum().x;
    }
    for level in &levels {
        let input = BatchInput {
            position: [&xs, &zeros, &zeros],
            normal: [&zeros, &ones, &zeros],
            back_facing: &back,
            tint: Some([&ones, &ones, &ones]),
            ambient_tint: None,
            emissive_tint: None,
        };
        lighting.shade_batch(*level, &input, &surface, [&mut r, &mut g, &mut b]).expect("equal lengths");
        acc += r[n / 2];
        lighting
            .shade_batch_subset(*level, &[1, 3, 8], &input, &surface, [&mut r, &mut g, &mut b])
            .expect("equal lengths");
        acc += r[n / 2];
    }
    let after = allocations();
    assert!(acc > 0.0);
    assert_eq!(after - before, 0, "allocations while shading");
    // The counter works: a Vec allocates.
    let v = vec![acc; 4];
    assert_eq!(allocations() - after, 1, "{v:?}");
}
