// Light culling per screen tile: a compute pass, before the render pass, that writes for every
// tile of TILE_SIZE × TILE_SIZE pixels the indices of the lights that may reach one of its
// pixels, in ascending order, so that the per-pixel (Phong) path sums only those (render.wgsl's
// `tile_list`), in the order of the full list.
//
// Only ranged point and spot lights (`Attenuation::Range`, exactly zero beyond the range) are
// tested: each is a view-space sphere (prepared on the CPU, its radius already widened by a
// margin), tested against the tile's sub-frustum (its four side planes, widened by a pixel on
// every side) cut to the depths of the tile's Phong pixels: the pass runs after the depth
// pre-pass, whose depths (of the Phong draws, the only ones that read the lists) give each
// tile the nearest and farthest view distance it shades, widened by a margin for rounding; a
// sphere that passes the planes and distances must also reach the view-space box around that
// cut sub-frustum (which leaves out the spheres that only pass near its corners). A tile
// without such a pixel gets an empty list. The test is conservative: a light can be kept
// where it reaches no pixel, never left out where it reaches one. Every other light (ambient,
// directional, unranged) comes with a negative radius and is in every tile's list.
//
// Two dispatches: `cs_coarse` first tests every light against each coarse tile of COARSE ×
// COARSE tiles (the same tests, on its pixels and depths) into `coarse_lights`; `cs_cull` then
// tests, for each tile, only its coarse tile's lights (every light where that list overflowed).
// A tile's pixels, depths and box lie within its coarse tile's, so the coarse list holds every
// light the tile's own test keeps, and the tile's list keeps the lights' order.
//
// Layout of `tile_lights`, per tile: the count, then up to TILE_MAX indices. A tile with more
// lights than that stores TILE_OVERFLOW as its count and its pixels loop the full list.
// `coarse_lights` likewise, with COARSE_MAX indices per coarse tile.

const TILE_SIZE: u32 = 16u;
const TILE_MAX: u32 = 256u;
const TILE_STRIDE: u32 = 257u;
const TILE_OVERFLOW: u32 = 0xffffffffu;
const GROUP: u32 = 64u;
const COARSE: u32 = 4u;
const COARSE_MAX: u32 = 1024u;
const COARSE_STRIDE: u32 = 1025u;

// Mirrors `render_wgpu::cull::CullRaw`.
struct CullU {
    tiles_x: u32,
    tiles_y: u32,
    light_count: u32,
    // Relative widening of the view distances read back from the depths; negative: no depth
    // bounds (the near and far planes instead).
    depth_margin: f32,
    // The output size in pixels.
    size: vec2<f32>,
    // The projection's x and y scales (clip.x = p00·x, clip.y = p11·y, clip.w = −z).
    p00: f32,
    p11: f32,
    near: f32,
    far: f32,
    // View distance t = −z from a depth d: t = depth_b / (d + depth_a) (glam's perspective_rh).
    depth_a: f32,
    depth_b: f32,
    // Coarse tiles across and down.
    coarse_x: u32,
    coarse_y: u32,
}

@group(0) @binding(0) var<uniform> params: CullU;
// Per light: the view-space centre and the widened radius; a negative radius: never culled.
@group(0) @binding(1) var<storage, read> spheres: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> tile_lights: array<u32>;
// The depth pre-pass's depths (1 where no Phong pixel is).
@group(0) @binding(3) var depth: texture_depth_2d;
@group(0) @binding(4) var<storage, read_write> coarse_lights: array<u32>;
var<workgroup> depth_lo: atomic<u32>;
var<workgroup> depth_hi: atomic<u32>;

// The current batch's kept lights, one bit per thread.
var<workgroup> marks: array<atomic<u32>, 2>;
// The length of the coarse list a tile tests (read once for the workgroup).
var<workgroup> coarse_count: u32;

// The sphere lies wholly on the negative side of the plane through the eye with normal `n`.
// NaN never culls.
fn outside(n: vec3<f32>, c: vec3<f32>, r: f32) -> bool {
    return dot(n, c) < -r * length(n);
}

// Whether the sphere `s` may touch the view-space frustum of the pixels [lo, hi] between the
// view distances `t`.
fn touches(s: vec4<f32>, lo: vec2<f32>, hi: vec2<f32>, t: vec2<f32>) -> bool {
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
    if -c.z + r < t.x || -c.z - r > t.y {
        return false;
    }
    // The box around the sub-frustum between the distances (its corners: x = x_ndc·t / p00,
    // y = y_ndc·t / p11, z = −t): the planes above keep spheres that only pass near the
    // frustum's corners, which a narrow tile has many of; the box leaves most of them out.
    let xs = vec4<f32>(x0 * t.x, x1 * t.x, x0 * t.y, x1 * t.y) / params.p00;
    let ys = vec4<f32>(y_bottom * t.x, y_top * t.x, y_bottom * t.y, y_top * t.y) / params.p11;
    let box_lo = vec3<f32>(min(min(xs.x, xs.y), min(xs.z, xs.w)), min(min(ys.x, ys.y), min(ys.z, ys.w)), -t.y);
    let box_hi = vec3<f32>(max(max(xs.x, xs.y), max(xs.z, xs.w)), max(max(ys.x, ys.y), max(ys.z, ys.w)), -t.x);
    let q = clamp(c, box_lo, box_hi) - c;
    return !(dot(q, q) > r * r);
}

// The view distance of depth `d`.
fn distance_of(d: f32) -> f32 {
    return params.depth_b / (d + params.depth_a);
}

// The least and greatest depth below 1 among the `side` × `side` pixels from `px0` (each thread
// reads every GROUP-th of them), as view distances widened by the margin; an empty range where
// there is none.
fn tile_distances(px0: vec2<u32>, side: u32, tid: u32) -> vec2<f32> {
    if tid == 0u {
        atomicStore(&depth_lo, 0x7f800000u);
        atomicStore(&depth_hi, 0u);
    }
    workgroupBarrier();
    let size = textureDimensions(depth);
    // This thread's pixels first (clamped into the image: a repeated pixel changes no bound),
    // then one atomic each for the workgroup. Depths are in [0, 1]: their bits order as they do.
    var lo = 0x7f800000u;
    var hi = 0u;
    for (var k = tid; k < side * side; k = k + GROUP) {
        let x = min(px0.x + k % side, size.x - 1u);
        let y = min(px0.y + k / side, size.y - 1u);
        let d = textureLoad(depth, vec2<u32>(x, y), 0);
        let b = bitcast<u32>(max(d, 0.0));
        lo = select(lo, min(lo, b), d < 1.0);
        hi = select(hi, max(hi, b), d < 1.0);
    }
    if lo <= hi {
        atomicMin(&depth_lo, lo);
        atomicMax(&depth_hi, hi);
    }
    workgroupBarrier();
    let lo_bits = atomicLoad(&depth_lo);
    let hi_bits = atomicLoad(&depth_hi);
    if params.depth_margin < 0.0 {
        return vec2<f32>(params.near, params.far);
    }
    if lo_bits > hi_bits {
        // Nothing to shade: every sphere lies outside (an empty list).
        return vec2<f32>(3.4e38, -3.4e38);
    }
    let m = params.depth_margin;
    let t_lo = distance_of(bitcast<f32>(lo_bits)) * (1.0 - m);
    let t_hi = distance_of(bitcast<f32>(hi_bits)) * (1.0 + m);
    return vec2<f32>(max(t_lo, params.near * (1.0 - m)), select(params.far, t_hi, t_hi < params.far));
}

// Tests `n` lights against the pixels [lo, hi] between the distances `t`, in batches of GROUP:
// light k is `k` itself (`from_coarse` false) or entry k of the coarse list at `src`. Every
// thread tests one light a batch and marks it in a 64-bit mask; each kept light's slot is the
// count so far plus the marks below its own, so the list keeps the lights' order and every
// thread writes at most one entry (no thread appends serially). The kept indices go to the
// list at `dst` (of `tile_lights`, or of `coarse_lights` when `to_coarse`), up to `max`;
// returns how many were kept. `n` is uniform across the workgroup.
fn cull_lights(
    n: u32, from_coarse: bool, src: u32, to_coarse: bool, dst: u32, max: u32,
    lo: vec2<f32>, hi: vec2<f32>, t: vec2<f32>, tid: u32,
) -> u32 {
    var count = 0u;
    for (var first = 0u; first < n; first = first + GROUP) {
        if tid < 2u {
            atomicStore(&marks[tid], 0u);
        }
        workgroupBarrier();
        let k = first + tid;
        var i = k;
        if from_coarse && k < n {
            i = coarse_lights[src + 1u + k];
        }
        let kept = k < n && touches(spheres[i], lo, hi, t);
        if kept {
            atomicOr(&marks[tid / 32u], 1u << (tid % 32u));
        }
        workgroupBarrier();
        let m0 = atomicLoad(&marks[0]);
        let m1 = atomicLoad(&marks[1]);
        // The marks of the threads below this one (the shift that `select` keeps is below 32).
        let below_low = countOneBits(m0 & ((1u << tid) - 1u));
        let below_high = countOneBits(m0) + countOneBits(m1 & ((1u << (tid - 32u)) - 1u));
        let slot = count + select(below_low, below_high, tid >= 32u);
        if kept && slot < max {
            if to_coarse {
                coarse_lights[dst + 1u + slot] = i;
            } else {
                tile_lights[dst + 1u + slot] = i;
            }
        }
        count = count + countOneBits(m0) + countOneBits(m1);
        // Every thread has read the marks before the next batch clears them.
        workgroupBarrier();
    }
    return count;
}

// The pixels of `side` × `side` from `px0`, a pixel wider on every side.
fn pixel_bounds(px0: vec2<u32>, side: u32) -> array<vec2<f32>, 2> {
    let lo = vec2<f32>(px0) - vec2<f32>(1.0);
    return array<vec2<f32>, 2>(lo, lo + vec2<f32>(f32(side + 2u)));
}

@compute @workgroup_size(64)
fn cs_coarse(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) tid: u32) {
    let base = (wg.y * params.coarse_x + wg.x) * COARSE_STRIDE;
    let side = TILE_SIZE * COARSE;
    let px0 = wg.xy * side;
    let b = pixel_bounds(px0, side);
    let t = tile_distances(px0, side, tid);
    let count = cull_lights(params.light_count, false, 0u, true, base, COARSE_MAX, b[0], b[1], t, tid);
    if tid == 0u {
        coarse_lights[base] = select(count, TILE_OVERFLOW, count > COARSE_MAX);
    }
}

@compute @workgroup_size(64)
fn cs_cull(@builtin(workgroup_id) wg: vec3<u32>, @builtin(local_invocation_index) tid: u32) {
    let base = (wg.y * params.tiles_x + wg.x) * TILE_STRIDE;
    let coarse = ((wg.y / COARSE) * params.coarse_x + wg.x / COARSE) * COARSE_STRIDE;
    let px0 = wg.xy * TILE_SIZE;
    let b = pixel_bounds(px0, TILE_SIZE);
    let t = tile_distances(px0, TILE_SIZE, tid);
    if tid == 0u {
        coarse_count = coarse_lights[coarse];
    }
    let n = workgroupUniformLoad(&coarse_count);
    var count = 0u;
    if n == TILE_OVERFLOW {
        count = cull_lights(params.light_count, false, 0u, false, base, TILE_MAX, b[0], b[1], t, tid);
    } else {
        count = cull_lights(n, true, coarse, false, base, TILE_MAX, b[0], b[1], t, tid);
    }
    if tid == 0u {
        tile_lights[base] = select(count, TILE_OVERFLOW, count > TILE_MAX);
    }
}
