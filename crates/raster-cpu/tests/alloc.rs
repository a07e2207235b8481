//! Drawing the same scene again allocates nothing: every per-frame buffer (vertices, triangles,
//! bins, tile scratch, culled lights, outputs; textured draws' too) is reused. Counted with a
//! global allocator wrapper over every thread (rayon's workers included); this binary holds one
//! test only, so nothing else allocates meanwhile.

mod common;

use common::{light, scene};
use glam::{Mat4, Vec3};
use lighting_math::{Attenuation, Light};
use material::shapes;
use material::{Extras, Rendered, ShadingMode};
use raster_cpu::Renderer;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts the calls.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller upholds `alloc`'s contract, passed on as is.
        unsafe { System.alloc(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as for `alloc`.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_second_frame_allocates_nothing() {
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        for extras in [Extras::NONE, Extras::ALL] {
            let mut lights = light("mixed");
            // Ranged lights, so that the per-block culling rebuilds lightings as it goes.
            lights.extend((0..12).map(|i| {
                let p = Vec3::new(i as f32 * 0.5 - 3.0, 0.4, (i % 3) as f32 - 1.0);
                Light::point(p, Vec3::ONE, 2.0).with_attenuation(Attenuation::Range { range: 1.0 })
            }));
            let mut frame = scene(333, 211, mode, lights);
            frame.output.extras = extras;
            frame.lighting.two_sided = true;
            // A tinted mesh crossing the near plane (clipped every frame).
            let mut tinted = shapes::uv_sphere(1.0, 12, 6);
            tinted.colors = Some(tinted.positions.iter().map(|p| p.abs()).collect());
            // Textured too: every texture, a mask, coordinates and tangents through clipping.
            tinted.uv0 = Some(tinted.positions.iter().map(|p| glam::Vec2::new(p.x, p.y) * 2.0).collect());
            tinted.tangents = Some(tinted.positions.iter().map(|p| glam::Vec4::new(-p.z, 0.0, p.x, 1.0)).collect());
            let texels: Vec<u8> = (0..16 * 16 * 4).map(|i| (i * 37 % 256) as u8).collect();
            let tex = Arc::new(material::texture::Texture::from_rgba8(16, 16, texels, Default::default()).unwrap());
            let bound = material::texture::TextureRef::new(tex);
            let textures = material::Textures {
                base: Some(bound.clone()),
                emissive: Some(bound.clone()),
                normal: Some(material::texture::NormalMap { texture: bound, scale: 1.0 }),
                alpha_cutoff: Some(0.3),
                ..material::Textures::NONE
            };
            frame.draws[1].textures = textures.clone();
            frame.draws.push(material::Draw {
                mesh: Arc::new(tinted),
                transform: Mat4::from_translation(Vec3::new(0.0, 2.2, 5.0)),
                material: common::shiny(Vec3::ONE),
                shading: mode,
                textures,
            });
            let mut r = Renderer::new();
            let mut image = Rendered { width: 0, height: 0, rgba8: Vec::new(), linear: Vec::new(), depth: Vec::new() };
            for _ in 0..2 {
                r.render_into(&frame, &mut image).unwrap();
            }
            let before = ALLOCATIONS.load(Ordering::Relaxed);
            for _ in 0..3 {
                r.render_into(&frame, &mut image).unwrap();
            }
            let made = ALLOCATIONS.load(Ordering::Relaxed) - before;
            assert_eq!(made, 0, "{mode:?} {extras:?}: frames 3 to 5 allocated {made} times");
            assert!(r.last_stats().triangles_rasterized > 0 && r.last_stats().pixels_visible > 0);
            assert_eq!(image.linear.is_empty(), !extras.linear);
            assert_eq!(image.depth.is_empty(), !extras.depth);
        }
    }
}
