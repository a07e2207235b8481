//! Coverage: watertightness, the top-left fill rule, sub-pixel and sliver triangles, near-plane
//! clipping and huge screen coordinates, through the render's own setup and rasterization
//! (`raster_cpu::testing::coverage`).

mod common;

use common::{draw, empty_frame, screen_mesh, world_at};
use glam::{Mat4, Vec3};
use material::shapes;
use material::{Camera, Frame, Material, Mesh, ShadingMode};
use proptest::prelude::*;
use raster_cpu::Renderer;
use raster_cpu::testing::coverage;

const W: u32 = 96;
const H: u32 = 64;

fn frame_with(mesh: Mesh, cull: bool) -> Frame {
    let mut f = empty_frame(W, H);
    f.draws.push(draw(mesh, Mat4::IDENTITY, Material::default(), ShadingMode::Flat));
    f.cull_back_faces = cull;
    f
}

/// Coverage of screen-space triangles (pixel coordinates, y down) at NDC depth 0.5.
fn cover(tris: &[[(f64, f64); 3]], cull: bool) -> Vec<u32> {
    let f = empty_frame(W, H);
    coverage(&frame_with(screen_mesh(&f, tris, 0.5), cull)).unwrap()
}

fn at(c: &[u32], x: u32, y: u32) -> u32 {
    c[(y * W + x) as usize]
}

/// A grid of `nx`×`ny` cells over the screen and beyond, vertices shared, jittered by `jitter`
/// (pixels, per vertex), each at its own depth; cells split along alternating diagonals.
fn grid_mesh(f: &Frame, nx: usize, ny: usize, jitter: &[(f64, f64)], depth: &[f64]) -> Mesh {
    let (x0, y0, x1, y1) = (-7.0, -5.0, W as f64 + 6.0, H as f64 + 9.0);
    let mut m = Mesh::default();
    for j in 0..=ny {
        for i in 0..=nx {
            let k = j * (nx + 1) + i;
            let (jx, jy) = jitter[k % jitter.len()];
            let x = x0 + (x1 - x0) * i as f64 / nx as f64 + jx;
            let y = y0 + (y1 - y0) * j as f64 / ny as f64 + jy;
            m.positions.push(world_at(f, x, y, depth[k % depth.len()]));
            m.normals.push(Vec3::Z);
        }
    }
    let v = |i: usize, j: usize| (j * (nx + 1) + i) as u32;
    for j in 0..ny {
        for i in 0..nx {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            // Screen y is down: (a, d, c) is counter-clockwise on screen.
            if (i + j) % 2 == 0 {
                m.indices.extend([a, d, c, a, c, b]);
            } else {
                m.indices.extend([a, d, b, b, d, c]);
            }
        }
    }
    m
}

/// A tensor grid over the columns `xs` and rows `ys` (pixels, ascending, spanning the screen),
/// vertices shared, each at depth 0.5; cells split along alternating diagonals.
fn tensor_mesh(f: &Frame, xs: &[f64], ys: &[f64]) -> Mesh {
    let mut m = Mesh::default();
    for &y in ys {
        for &x in xs {
            m.positions.push(world_at(f, x, y, 0.5));
            m.normals.push(Vec3::Z);
        }
    }
    let nx = xs.len();
    let v = |i: usize, j: usize| (j * nx + i) as u32;
    for j in 0..ys.len() - 1 {
        for i in 0..nx - 1 {
            let (a, b, c, d) = (v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
            if (i + j) % 2 == 0 {
                m.indices.extend([a, d, c, a, c, b]);
            } else {
                m.indices.extend([a, d, b, b, d, c]);
            }
        }
    }
    m
}

/// Sorted, deduplicated grid lines over `0..size`: the picked interior lines, each perhaps with
/// a sliver twin a hair away, and outer lines far beyond the screen (up to 10⁶ pixels: past the
/// guard band, so clipped).
fn lines(size: f64, picks: &[(f64, bool)], far: (f64, f64)) -> Vec<f64> {
    let mut v = vec![-far.0, size + far.1];
    for &(t, sliver) in picks {
        let x = t * size;
        v.push(x);
        if sliver {
            v.push(x + 1e-3);
        }
    }
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Slivers (columns and rows 10⁻³ pixel wide) and huge coordinates (the outer vertices up
    /// to 10⁶ pixels off screen, clipped against the guard band) leave no pixel uncovered and
    /// none covered twice.
    #[test]
    fn sliver_and_huge_grids_are_watertight(
        xs in prop::collection::vec((0.0f64..1.0, prop::bool::weighted(0.3)), 1..9),
        ys in prop::collection::vec((0.0f64..1.0, prop::bool::weighted(0.3)), 1..7),
        far in prop::sample::select(vec![(2.0, 3.0), (1e3, 7.5), (9e3, 2e4), (1e6, 3e5)]),
    ) {
        let f = empty_frame(W, H);
        let mesh = tensor_mesh(&f, &lines(W as f64, &xs, far), &lines(H as f64, &ys, (far.1, far.0)));
        let c = coverage(&frame_with(mesh, true)).unwrap();
        prop_assert!(c.iter().all(|&n| n == 1), "{} pixels not covered exactly once", c.iter().filter(|&&n| n != 1).count());
    }

    /// Every pixel of a closed tessellation of the screen is covered exactly once, whatever the
    /// jitter (including vertices on pixel centres and on the sub-pixel grid) and depths.
    #[test]
    fn jittered_grid_is_watertight(
        jitter in prop::collection::vec((-16i32..=16, -16i32..=16, prop::bool::ANY), 64),
        depth in prop::collection::vec(0.05f64..0.95, 17),
        nx in 3usize..14,
        ny in 2usize..11,
    ) {
        check_jittered(&jitter, &depth, nx, ny)?;
    }
}

fn check_jittered(jitter: &[(i32, i32, bool)], depth: &[f64], nx: usize, ny: usize) -> Result<(), TestCaseError> {
    // Jitter in steps of 1/32 px; half of the vertices land exactly on pixel centres.
    let jitter: Vec<(f64, f64)> = jitter
        .iter()
        .map(|&(x, y, centre)| {
            if centre { (x as f64 / 32.0, y as f64 / 32.0) } else { (x as f64 / 32.0 + 0.013, y as f64 / 32.0 - 0.007) }
        })
        .collect();
    let f = empty_frame(W, H);
    let mesh = grid_mesh(&f, nx, ny, &jitter, depth);
    let c = coverage(&frame_with(mesh.clone(), true)).unwrap();
    prop_assert!(c.iter().all(|&n| n == 1), "counts {:?}", c.iter().filter(|&&n| n != 1).count());
    // Reversed winding: every triangle is a back face and culling removes them all.
    let mut back = mesh;
    for t in back.indices.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
    prop_assert!(coverage(&frame_with(back, true)).unwrap().iter().all(|&n| n == 0));
    Ok(())
}

/// A closed sphere covers every pixel of its silhouette exactly once with its front faces and
/// once with its back faces; the silhouette holds the pixels near its centre.
#[test]
fn closed_sphere_is_watertight() {
    for (segments, rings, shift) in [(48, 24, 0.0), (17, 9, 0.37), (96, 64, -0.21)] {
        let mut f = empty_frame(W, H);
        f.camera.eye = Vec3::new(shift, 0.1, 4.0);
        let m = shapes::uv_sphere(1.0, segments, rings);
        f.draws.push(draw(m, Mat4::from_rotation_z(0.3 + shift), Material::default(), ShadingMode::Phong));
        let both = coverage(&f).unwrap();
        f.cull_back_faces = true;
        let front = coverage(&f).unwrap();
        assert!(both.iter().all(|&n| n == 0 || n == 2), "{segments}x{rings}: some pixel covered by one side only");
        assert!(front.iter().all(|&n| n <= 1), "{segments}x{rings}: overlap");
        assert_eq!(both.iter().filter(|&&n| n == 2).count(), front.iter().filter(|&&n| n == 1).count());
        let (cx, cy, _) = common::project(&f, Vec3::ZERO);
        for y in 0..H {
            for x in 0..W {
                let r = ((x as f64 + 0.5 - cx).powi(2) + (y as f64 + 0.5 - cy).powi(2)).sqrt();
                if r < 10.0 {
                    assert_eq!(at(&front, x, y), 1, "hole at ({x}, {y})");
                }
                if r > 30.0 {
                    assert_eq!(at(&front, x, y), 0, "spill at ({x}, {y})");
                }
            }
        }
    }
}

/// Edges exactly on pixel centres: left and top edges include them, right and bottom edges
/// do not; a shared diagonal through pixel centres is covered once.
#[test]
fn top_left_fill_rule() {
    let (a, b, c, d) = ((2.5, 2.5), (10.5, 2.5), (10.5, 10.5), (2.5, 10.5));
    // Counter-clockwise on screen (y down): a, d, c, b.
    for quad in [[[a, d, c], [a, c, b]], [[a, d, b], [b, d, c]], [[a, c, d], [a, b, c]]] {
        let cull = quad[0] == [a, d, c] || quad[0] == [a, d, b];
        let cov = cover(&quad, cull);
        for y in 0..H {
            for x in 0..W {
                let inside = (2..10).contains(&x) && (2..10).contains(&y);
                assert_eq!(at(&cov, x, y), inside as u32, "pixel ({x}, {y}) of {quad:?}");
            }
        }
    }
    // A lone right triangle: left and top edges on centres in, the hypotenuse's ties out.
    let cov = cover(&[[a, d, b]], false);
    for y in 0..H {
        for x in 0..W {
            let inside = x >= 2 && y >= 2 && x + y < 12;
            assert_eq!(at(&cov, x, y), inside as u32, "pixel ({x}, {y})");
        }
    }
    // Horizontal and vertical edges between two triangles stacked exactly on a row of centres.
    let cov = cover(&[[(1.5, 1.5), (1.5, 4.5), (20.5, 1.5)], [(20.5, 1.5), (1.5, 4.5), (20.5, 4.5)]], false);
    for x in 0..W {
        for y in 0..H {
            let inside = (1..20).contains(&x) && (1..4).contains(&y);
            assert_eq!(at(&cov, x, y), inside as u32, "pixel ({x}, {y})");
        }
    }
}

#[test]
fn sub_pixel_and_sliver_triangles() {
    // Holds the centre of pixel (5, 5) only.
    let cov = cover(&[[(5.4, 5.4), (5.45, 5.7), (5.7, 5.45)]], false);
    assert_eq!(at(&cov, 5, 5), 1);
    assert_eq!(cov.iter().sum::<u32>(), 1);
    // Holds no centre at all.
    assert_eq!(cover(&[[(5.6, 5.6), (5.6, 5.9), (5.9, 5.6)]], false).iter().sum::<u32>(), 0);
    // Zero area (collinear) and a single point.
    assert_eq!(cover(&[[(1.5, 1.5), (9.5, 9.5), (5.5, 5.5)], [(3.5, 3.5); 3]], false).iter().sum::<u32>(), 0);
    // A sliver 0.2 px thin along row 3 (coordinates on the 1/256 grid): it holds the centres
    // (x + 0.5, 3.5) where its lower edge is above 3.5, that is x + 0.5 < 28.69.
    let cov = cover(&[[(1.0, 872.0 / 256.0), (1.0, 924.0 / 256.0), (61.0, 924.0 / 256.0)]], false);
    for y in 0..H {
        for x in 0..W {
            assert_eq!(at(&cov, x, y), (y == 3 && (1..=28).contains(&x)) as u32, "pixel ({x}, {y})");
        }
    }
    // A vertical sliver 0.1 px wide across column 7's centres: every row it spans, once.
    let cov = cover(&[[(7.45, 0.0), (7.45, 40.0), (7.55, 40.0)], [(7.45, 0.0), (7.55, 40.0), (7.55, 0.0)]], false);
    for y in 0..H {
        for x in 0..W {
            assert_eq!(at(&cov, x, y), (x == 7 && y < 40) as u32, "pixel ({x}, {y})");
        }
    }
}

/// A floor reaching behind the camera: crossing the near plane it covers exactly the pixels
/// below the horizon, with the depth of the ray's hit; a triangle behind the camera draws nothing.
#[test]
fn near_plane_clipping() {
    let mut f = empty_frame(W, H);
    f.camera = Camera {
        eye: Vec3::new(0.0, 1.0, 0.0),
        target: Vec3::new(0.0, 1.0, -1.0),
        near: 0.1,
        far: 100.0,
        ..Camera::default()
    };
    let floor = Mesh {
        positions: vec![
            Vec3::new(-60.0, 0.0, -60.0),
            Vec3::new(-60.0, 0.0, 60.0),
            Vec3::new(60.0, 0.0, 60.0),
            Vec3::new(60.0, 0.0, -60.0),
        ],
        normals: vec![Vec3::Y; 4],
        colors: None,
        indices: vec![0, 1, 2, 0, 2, 3],
        ..Default::default()
    };
    f.draws.push(draw(floor, Mat4::IDENTITY, Material::default(), ShadingMode::Flat));
    let cov = coverage(&f).unwrap();
    let img = Renderer::new().render(&f).unwrap();
    let proj = f.camera.projection(f.output.aspect()).as_dmat4();
    let tan = (f.camera.fov_y_deg as f64).to_radians().mul_add(0.5, 0.0).tan();
    for y in 0..H {
        for x in 0..W {
            let ndc_y = 1.0 - (y as f64 + 0.5) / H as f64 * 2.0;
            let ndc_x = (x as f64 + 0.5) / W as f64 * 2.0 - 1.0;
            let dir = glam::DVec3::new(ndc_x * tan * W as f64 / H as f64, ndc_y * tan, -1.0);
            let i = (y * W + x) as usize;
            if dir.y >= -1e-9 {
                assert_eq!(cov[i], 0, "above the horizon ({x}, {y})");
                continue;
            }
            let hit = dir * (1.0 / -dir.y);
            if -hit.z < 50.0 {
                assert_eq!(cov[i], 1, "below the horizon ({x}, {y})");
                let c = proj * hit.extend(1.0);
                let expect = c.z / c.w;
                assert!(
                    (img.depth[i] as f64 - expect).abs() < 2e-5,
                    "depth at ({x}, {y}): {} vs {expect}",
                    img.depth[i]
                );
            }
        }
    }
    // Wholly behind the camera (and one triangle spanning from behind to beside it).
    let mut f2 = f.clone();
    let behind = Mesh {
        positions: vec![
            Vec3::new(-1.0, 0.0, 5.0),
            Vec3::new(1.0, 0.0, 5.0),
            Vec3::new(0.0, 2.0, 5.0),
            Vec3::new(3.0, 1.0, 0.05),
        ],
        normals: vec![Vec3::Z; 4],
        colors: None,
        indices: vec![0, 1, 2, 0, 3, 1],
        ..Default::default()
    };
    f2.draws[0] = draw(behind, Mat4::IDENTITY, Material::default(), ShadingMode::Phong);
    assert!(coverage(&f2).unwrap().iter().all(|&n| n == 0));
    let img = Renderer::new().render(&f2).unwrap();
    assert!(img.depth.iter().all(|&d| d == 1.0));
}

/// Vertices 10⁷ pixels off screen: the guard band clips them and the edge through the image
/// stays where it belongs.
#[test]
fn huge_screen_coordinates() {
    let f = empty_frame(W, H);
    let big = 1.0e7;
    // Lower-left half of the screen, below the diagonal y = x (y down) through the image.
    let tri = [(-big, -big), (-big, big), (big, big)];
    for cull in [false, true] {
        let cov = coverage(&frame_with(screen_mesh(&f, &[tri], 0.5), cull)).unwrap();
        for y in 0..H {
            for x in 0..W {
                let (cx, cy) = (x as f64 + 0.5, y as f64 + 0.5);
                let expect = cy > cx;
                // Unprojecting 1e7-pixel points in f32 moves the diagonal by up to a few pixels.
                if (cy - cx).abs() > 3.0 {
                    assert_eq!(at(&cov, x, y), expect as u32, "pixel ({x}, {y}) cull={cull}");
                } else {
                    assert!(at(&cov, x, y) <= 1);
                }
            }
        }
    }
    // Two triangles sharing a huge edge across the screen still cover each pixel once.
    let quad = [[(-big, -big), (-big, big), (big, big)], [(-big, -big), (big, big), (big, -big)]];
    let cov = coverage(&frame_with(screen_mesh(&f, &quad, 0.5), false)).unwrap();
    assert!(cov.iter().all(|&n| n == 1));
    let mut frame = frame_with(screen_mesh(&f, &quad, 0.5), false);
    frame.lights.push(lighting_math::Light::directional(Vec3::NEG_Z, Vec3::ONE, 1.0));
    let img = Renderer::new().render(&frame).unwrap();
    assert!(img.depth.iter().all(|d| (d - 0.5).abs() < 1e-3), "depth of the huge quad");
    assert!(img.linear.iter().flatten().all(|c| c.is_finite()));
}
