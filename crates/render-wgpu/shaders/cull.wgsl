// Light culling per screen tile: a compute pass, before the render pass, that writes for every
// tile of TILE_SIZE × TILE_SIZE pixels the indices of the lights that may reach one of its
// pixels, in ascending order, so that the per-pixel (Phong) path sums only those (render.wgsl's
// `tile_list`), in the order of the full list.
//
// Only ranged point and spot lights (`Attenuation::Range`, exactly zero beyond the range) are
// tested: each is a view-space sphere (prepared on the CPU, its radius already widened by a
// margin), tested against the tile's sub-frustum (its four side planes, widened by a pixel on
// every side, and the near and far planes). The test is conservative: a light can be kept where
// it reaches no pixel, never left out where it reaches one. Every other light (ambient,
// directional, unranged) comes with a negative radius and is in every tile's list.
//
// Layout of `tile_lights`, per tile: the count, then up to TILE_MAX indices. A tile with more
// lights than that stores TILE_OVERFLOW as its count and its pixels loop the full list.

const TILE_SIZE: u32 = 16u;
const TILE_MAX: u32 = 256u;
const TILE_STRIDE: u32 = 257u;
const TILE_OVERFLOW: u32 = 0xffffffffu;
const GROUP: u32 = 64u;

// Mirrors `render_wgpu::cull::CullRaw`.
struct CullU {
    tiles_x: u32,
    tiles_y: u32,
    light_count: u32,
    pad0: u32,
    // The output size in pixels.
    size: vec2<f32>,
    // The projection's x and y scales (clip.x = p00·x, clip.y = p11·y, clip.w = −z).
    p00: f32,
    p11: f32,
    near: f32,
    far: f32,
    pad1: f32,
    pad2: f32,
}

@group(0) @binding(0) var<uniform> params: CullU;
// Per light: the view-space centre and the widened radius; a negative radius: never culled.
@group(0) @binding(1) var<storage, read> spheres: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> tile_lights: array<u32>;

var<workgroup> keep: array<u32, 64>;

// The sphere lies wholly on the negative side of the plane through the eye with normal `n`.
// NaN never culls.
fn outside(n: vec3<f32>, c: vec3<f32>, r: f32) -> bool {
    return dot(n, c) < -r * length(n);
}

// Whether the sphere `s` may touch the view-space frustum of the pixels [lo, hi].
fn touches(s: vec4<f32>, lo: vec2<f32>, hi: vec2<f32>) -> bool {
    if !(s.w >= 0.0) {
        return true;
    }
    let c = s.xyz;
    let r = s.w;
    // NDC bounds of the pixels: x right, y up (pixel rows go down).
    let x0 = lo.x / params.size.x * 2.0 - 1.0;
    let x1 = hi.x / params.size.x * 2.0 - 1.0;
    let y_top = 1.0 - lo.y / params.size.y * 2.0;
    let y_bottom = 1.0 - hi.y / params.size.y * 2.0;
    // x_ndc = p00·x / (−z) ≥ x0  ⇔  p00·x + x0·z ≥ 0 (in front of the eye), and so on.
    if outside(vec3<f32>(params.p00, 0.0, x0), c, r) || outside(vec3<f32>(-params.p00, 0.0, -x1), c, r)
        || outside(vec3<f32>(0.0, params.p11, y_bottom), c, r) || outside(vec3<f32>(0.0, -params.p11, -y_top), c, r) {
        return false;
    }
    return !(-c.z + r < params.near || -c.z - r > params.far);
}

@compute @workgroup_size(64)
fn cs_cull(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) tid: u32) {
    let tile = wg.y * params.tiles_x + wg.x;
    let base = tile * TILE_STRIDE;
    // The tile's pixels, a pixel wider on every side.
    let lo = vec2<f32>(f32(wg.x * TILE_SIZE), f32(wg.y * TILE_SIZE)) - vec2<f32>(1.0);
    let hi = lo + vec2<f32>(f32(TILE_SIZE + 2u));
    // Thread 0 appends each batch of GROUP lights in order; its count is the one that matters.
    var count = 0u;
    for (var first = 0u; first < params.light_count; first = first + GROUP) {
        let i = first + tid;
        keep[tid] = select(0u, 1u, i < params.light_count && touches(spheres[i], lo, hi));
        workgroupBarrier();
        if tid == 0u {
            for (var k = 0u; k < GROUP; k = k + 1u) {
                if keep[k] != 0u {
                    if count < TILE_MAX {
                        tile_lights[base + 1u + count] = first + k;
                    }
                    count = count + 1u;
                }
            }
        }
        workgroupBarrier();
    }
    if tid == 0u {
        tile_lights[base] = select(count, TILE_OVERFLOW, count > TILE_MAX);
    }
}
