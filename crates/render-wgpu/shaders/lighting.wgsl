// The lighting equation of lighting-math (crates/lighting-math/src/equation.rs), mirrored in WGSL.
//
// Every rule of the f32 path is kept: robust normalisation (an exact power-of-two scaling that
// brings the largest component near 1, from the bits, so denormal vectors work even where a GPU
// flushes denormals), d = 0 → L = N, eye at the point → E = N, L = −E → s = 0, [N·L > 0]
// gating, σ = 0 → 1, s^σ = exp(σ·ln(1 − u)) with u = |N − H|²/2 (Blinn) or |R − E|²/2 (Phong),
// attenuation denominators clamped at 1e-30, lights out of reach where their offset overflows,
// the material colour factored out of each light sum and every term saturated at f32::MAX, and
// the cones prepared on the CPU in f64 (see `LightRaw::from_light`). Non-finite values are
// detected from their bits, so the result does not depend on how a driver treats NaN and ∞.
//
// This file is concatenated in front of render.wgsl and shade.wgsl; it declares the lights twice:
// as texels at @group(0) @binding(1) (render_wgpu's `light_texels`: six RGBA32F texels a light,
// LIGHTS_PER_ROW lights a row), and as a uniform array of UNIFORM_LIGHT_CAPACITY lights at
// @group(0) @binding(4). A frame's lights are in one of the two: the uniform window where a
// specialised pipeline's frame has that few (UNIFORM_LIGHTS), else the texels (lavapipe gathers
// texels and uniforms at an index that differs between pixels, but loads storage lane by lane
// with a branch per lane). Each includer defines `fn light_index(list: LightList, i: u32) -> u32`,
// the i-th light of a list: shade.wgsl has only full lists, render.wgsl also the per-tile lists
// of the light-culling pass (cull.wgsl).

// Pipeline specialisation (`render_wgpu::ShaderVariant`): what the frame's lights and the draw's
// material can use, as override constants. The defaults give the generic shader (every feature
// compiled in, every choice read from the frame at run time, the lights read from texels); a
// pipeline built for a frame sets to false what the frame does not use, so that its code is not
// compiled at all: no attenuation or cone code for lights without them, no ambient sums where no
// light has ambient colour, no specular code where the draw or every light has no specular
// colour. The light count is never a constant; only whether it fits the uniform window is.
override HAS_AMBIENT_KIND: bool = true;
override HAS_DIRECTIONAL: bool = true;
override HAS_POINT: bool = true;
override HAS_SPOT: bool = true;
override HAS_NO_FALLOFF: bool = true;
override HAS_CLASSIC_FALLOFF: bool = true;
override HAS_RANGE_FALLOFF: bool = true;
override HAS_CLASSIC_CONE: bool = true;
override HAS_SMOOTH_CONE: bool = true;
// A light other than an ambient one has an ambient colour.
override HAS_LIGHT_AMBIENT: bool = true;
override HAS_DIFFUSE: bool = true;
override HAS_SPECULAR: bool = true;
// 0 Phong, 1 Blinn, 2 the frame's `specular_model`.
override SPECULAR_FORM: u32 = 2u;
// 0 local, 1 infinite, 2 the frame's `viewer`.
override VIEWER_FORM: u32 = 2u;
// Two-sided lighting may be on (the frame's `two_sided` says whether it is).
override MAY_TWO_SIDED: bool = true;
// The frame's lights fit the uniform window (at most UNIFORM_LIGHT_CAPACITY): read them there,
// not from the texels.
override UNIFORM_LIGHTS: bool = false;
// Per-pixel lighting may read the per-tile light lists (the frame's `tiles_x` says whether it
// does): false where the frame was not culled, so that every pixel loops the full list.
override MAY_TILE: bool = true;
// How render.wgsl's fragment shaders write their colour: an `OutputMode` (0 raw, 1 clamp,
// 2 sRGB-encode, 3 clamp and decode), or 4, the frame's `output_mode` (lavapipe would otherwise
// evaluate both encodings for every pixel). Unused by the compute shaders.
override OUTPUT_FORM: u32 = 4u;

const KIND_AMBIENT: u32 = 0u;
const KIND_DIRECTIONAL: u32 = 1u;
const KIND_POINT: u32 = 2u;
const KIND_SPOT: u32 = 3u;

const ATT_NONE: u32 = 0u;
const ATT_CLASSIC: u32 = 1u;
const ATT_RANGE: u32 = 2u;

const CONE_CLASSIC: u32 = 0u;
const CONE_SMOOTH: u32 = 1u;

const SPECULAR_PHONG: u32 = 0u;
const SPECULAR_BLINN: u32 = 1u;
const VIEWER_LOCAL: u32 = 0u;
const VIEWER_INFINITE: u32 = 1u;

const TERM_AMBIENT: u32 = 1u;
const TERM_DIFFUSE: u32 = 2u;
const TERM_SPECULAR: u32 = 4u;
const TERM_EMISSIVE: u32 = 8u;

// lighting_math::MIN_ATTENUATION_DENOMINATOR rounded to f32.
const MIN_ATTENUATION_DENOMINATOR: f32 = 1e-30;
// f32::MIN_POSITIVE: exp results below it are flushed to zero, as in lighting-math.
const MIN_POSITIVE: f32 = 1.17549435e-38;
// f32::MAX: sums, terms and distances saturate here.
const F32_MAX: f32 = 3.40282347e38;

// One light, prepared on the CPU: mirrors `render_wgpu::LightRaw` (96 bytes).
struct LightRaw {
    position: vec3<f32>,
    kind: u32,
    // Directional: the direction *to* the light (−direction). Spot: the cone axis.
    direction: vec3<f32>,
    attenuation: u32,
    ambient: vec3<f32>,
    cone: u32,
    diffuse: vec3<f32>,
    // Classic: k_c. Range: 1/range (computed in f64).
    att_a: f32,
    specular: vec3<f32>,
    // Classic: k_l.
    att_b: f32,
    // Classic: k_q.
    att_c: f32,
    // Classic cone: 1 − cos cutoff. Smooth cone: cos outer.
    cone_a: f32,
    // Classic cone: exponent. Smooth cone: 1/max(cos inner − cos outer, 0.001).
    cone_b: f32,
    pad: f32,
}

// The options and eye of a frame: mirrors `render_wgpu::ShadingRaw` (64 bytes).
struct Shading {
    eye_position: vec3<f32>,
    light_count: u32,
    eye_backward: vec3<f32>,
    specular_model: u32,
    global_ambient: vec3<f32>,
    viewer: u32,
    two_sided: u32,
    terms: u32,
    pad0: u32,
    pad1: u32,
}

// Material colours at a point (the diffuse already tinted by the vertex colour).
struct SurfaceIn {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    emissive: vec3<f32>,
    shininess: f32,
}

struct Terms {
    ambient: vec3<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    emissive: vec3<f32>,
}

struct Unit {
    v: vec3<f32>,
    len: f32,
    ok: bool,
}

@group(0) @binding(1) var light_texels: texture_2d<f32>;
// Mirrors `render_wgpu::light_texels`: light i is the six texels (6·(i mod LIGHTS_PER_ROW) + j,
// i / LIGHTS_PER_ROW), j = 0 … 5, the 24 words of its LightRaw in order.
const LIGHTS_PER_ROW: u32 = 256u;
// Mirrors `render_wgpu::raw::UNIFORM_LIGHT_CAPACITY`: 170 lights of 96 bytes, within WebGPU's
// smallest uniform binding (16 KiB).
const UNIFORM_LIGHT_CAPACITY: u32 = 170u;
@group(0) @binding(4) var<uniform> lights_u: array<LightRaw, UNIFORM_LIGHT_CAPACITY>;

// The light of index `i` (< the frame's light count).
fn light_at(i: u32) -> LightRaw {
    if UNIFORM_LIGHTS {
        return lights_u[min(i, UNIFORM_LIGHT_CAPACITY - 1u)];
    }
    let x = (i % LIGHTS_PER_ROW) * 6u;
    let y = i / LIGHTS_PER_ROW;
    let t0 = textureLoad(light_texels, vec2<u32>(x, y), 0);
    let t1 = textureLoad(light_texels, vec2<u32>(x + 1u, y), 0);
    let t2 = textureLoad(light_texels, vec2<u32>(x + 2u, y), 0);
    let t3 = textureLoad(light_texels, vec2<u32>(x + 3u, y), 0);
    let t4 = textureLoad(light_texels, vec2<u32>(x + 4u, y), 0);
    let t5 = textureLoad(light_texels, vec2<u32>(x + 5u, y), 0);
    return LightRaw(t0.xyz, bitcast<u32>(t0.w), t1.xyz, bitcast<u32>(t1.w), t2.xyz, bitcast<u32>(t2.w), t3.xyz, t3.w,
        t4.xyz, t4.w, t5.x, t5.y, t5.z, t5.w);
}

// How many lights the frame's lights are read from: the uniform window's, or the texels'. Both
// read the texels' size (at least LIGHTS_PER_ROW > UNIFORM_LIGHT_CAPACITY), which is not a
// uniform: lavapipe (Mesa 22.3) inlines the values of uniforms that alone bound a loop, and so
// re-creates the fragment shader for every draw (seen with the frame's count and a constant as
// the bound: a fresh copy of the shader's code in every frame).
fn light_capacity() -> u32 {
    let texels = textureDimensions(light_texels).y * LIGHTS_PER_ROW;
    return select(texels, min(texels, UNIFORM_LIGHT_CAPACITY), UNIFORM_LIGHTS);
}

// The lights a point sums, in ascending index order: every light of the buffer (tiled false), or
// the `count` indices at `base` of a tile's list (render.wgsl). A tile's list leaves out only
// lights whose contribution is exactly zero there, so both sum the same non-zero terms in the
// same order.
struct LightList {
    base: u32,
    count: u32,
    tiled: bool,
}

// Every light of the frame.
fn full_list(sh: Shading) -> LightList {
    return LightList(0u, min(sh.light_count, light_capacity()), false);
}

// Neither NaN nor ±∞, from the bits.
fn is_finite_f(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) != 0x7f800000u;
}

fn is_finite_v(v: vec3<f32>) -> bool {
    return is_finite_f(v.x) && is_finite_f(v.y) && is_finite_f(v.z);
}

// V3::robust_normalize: scale exactly by the power of two that brings the largest component to
// [1, 2) (denormal vectors to at least 2⁻²², rebuilt from their bits), then divide by the length.
// Invalid (zero, NaN, ∞) → zero vector, zero length.
fn robust_normalize(v: vec3<f32>) -> Unit {
    let bits = bitcast<vec3<u32>>(v);
    let a = bits & vec3<u32>(0x7fffffffu);
    let mb = max(max(a.x, a.y), a.z);
    let ok = all(a < vec3<u32>(0x7f800000u)) && mb != 0u;
    let e = mb >> 23u;
    let p = bitcast<f32>(select(1u, 254u - e, e <= 253u) << 23u);
    var s = v * p;
    if e == 0u {
        // Every component is zero or denormal: c·2¹²⁷ = mantissa·2⁻²², exactly.
        // Below 2²³: the signed conversion (one instruction on x86) is exact.
        let mant = vec3<f32>(vec3<i32>(bits & vec3<u32>(0x007fffffu)));
        let sign = select(vec3<f32>(1.0), vec3<f32>(-1.0), (bits >> vec3<u32>(31u)) != vec3<u32>(0u));
        s = sign * mant * 2.38418579e-7;
    }
    s = select(vec3<f32>(0.0), s, ok);
    let l = sqrt(dot(s, s));
    let inv = 1.0 / select(1.0, l, ok);
    return Unit(select(vec3<f32>(0.0), s * inv, ok), select(0.0, l / p, ok), ok);
}

// Whether a light whose offset to the point is `o` can reach it: no component overflowed (NaN
// components are ignored, as by lighting-math's max, unless all three are NaN).
fn reachable(o: vec3<f32>) -> bool {
    let a = bitcast<vec3<u32>>(o) & vec3<u32>(0x7fffffffu);
    return !any(a == vec3<u32>(0x7f800000u)) && !all(a > vec3<u32>(0x7f800000u));
}

// Saturation at f32::MAX (overflow never becomes ∞, and so never ∞·0).
fn sat(v: vec3<f32>) -> vec3<f32> {
    return min(v, vec3<f32>(F32_MAX));
}

// glam's normalize_or_zero: v / |v| when 1/|v| is finite and positive, else zero.
fn normalize_or_zero(v: vec3<f32>) -> vec3<f32> {
    let len = sqrt(dot(v, v));
    let ok = is_finite_v(v) && is_finite_f(len) && len > 0.0;
    let rcp = 1.0 / select(1.0, len, ok);
    return select(vec3<f32>(0.0), v * rcp, ok);
}

// e^x (Cephes expf, as lighting-math's SIMD lanes); results below f32::MIN_POSITIVE are 0.
fn exp_f(x: f32) -> f32 {
    let below = !(x >= -87.33655);
    let xc = clamp(select(x, 0.0, below), -87.33655, 88.37626);
    let t = xc * 1.44269504;
    let k = i32(t + select(-0.5, 0.5, t >= 0.0));
    let kf = f32(k);
    let r = xc - kf * 0.6933594 - kf * -2.1219444e-4;
    let r2 = r * r;
    var p = 1.9875691e-4;
    p = p * r + 1.3982e-3;
    p = p * r + 8.333452e-3;
    p = p * r + 4.1665796e-2;
    p = p * r + 1.6666665e-1;
    p = p * r + 5.0000001e-1;
    let e = p * r2 + r + 1.0;
    let scale = bitcast<f32>(u32(clamp(k + 127, 1, 254)) << 23u);
    let v = e * scale;
    return select(v, 0.0, below || v < MIN_POSITIVE);
}

// ln(w) for a positive normal w (Cephes logf, as lighting-math's SIMD lanes).
fn ln_f(w: f32) -> f32 {
    let bits = bitcast<u32>(w);
    var e = i32((bits >> 23u) & 0xffu) - 126;
    var m = bitcast<f32>((bits & 0x007fffffu) | 0x3f000000u);
    if m < 0.70710678 {
        e = e - 1;
        m = m + m;
    }
    m = m - 1.0;
    let z = m * m;
    var y = 7.0376836e-2;
    y = y * m - 1.151461e-1;
    y = y * m + 1.1676999e-1;
    y = y * m - 1.2420141e-1;
    y = y * m + 1.4249323e-1;
    y = y * m - 1.6668058e-1;
    y = y * m + 2.0000714e-1;
    y = y * m - 2.4999994e-1;
    y = y * m + 3.3333331e-1;
    y = y * m * z;
    let ef = f32(e);
    y = y + ef * -2.1219444e-4;
    y = y - z * 0.5;
    return m + y + ef * 0.6933594;
}

// ln(1 + x) for x in (−1, ∞), accurate for small x. WGSL has no ln_1p: near 0 (1 + x in
// [√½, √2)) it is 2·atanh(z) with z = x/(2 + x) summed as a series, which uses x itself and so
// needs no cancellation trick a shader compiler could reassociate away; elsewhere ln(1 + x).
fn ln_1p(x: f32) -> f32 {
    let w = 1.0 + x;
    if w >= 0.70710678 && w < 1.41421356 {
        let z = x / (2.0 + x);
        let z2 = z * z;
        var p = 1.0 / 13.0;
        p = p * z2 + 1.0 / 11.0;
        p = p * z2 + 1.0 / 9.0;
        p = p * z2 + 1.0 / 7.0;
        p = p * z2 + 1.0 / 5.0;
        p = p * z2 + 1.0 / 3.0;
        let zz = z + z;
        return zz + zz * z2 * p;
    }
    return ln_f(w);
}

// x^σ for x = 1 − u (u given without cancellation); 0⁰ = 1. Never forms ln 0.
fn pow_one_minus(u_in: f32, sigma: f32) -> f32 {
    let u = clamp(select(0.0, u_in, u_in > 0.0), 0.0, 1.0);
    let below = u < 1.0;
    let p = exp_f(sigma * ln_1p(-select(0.0, u, below)));
    return select(select(0.0, p, below), 1.0, sigma == 0.0);
}

// Whether a value of a run-time field is `wanted`, given which values the pipeline's constants
// allow: false where the value cannot occur, true without reading the field where no other can.
fn only_or(allowed: bool, others: bool, field_is_wanted: bool) -> bool {
    return allowed && (!others || field_is_wanted);
}

fn attenuate(light: LightRaw, d: f32) -> f32 {
    if only_or(HAS_CLASSIC_FALLOFF, HAS_RANGE_FALLOFF || HAS_NO_FALLOFF, light.attenuation == ATT_CLASSIC) {
        let den = light.att_a + light.att_b * d + light.att_c * d * d;
        return 1.0 / max(den, MIN_ATTENUATION_DENOMINATOR);
    }
    if only_or(HAS_RANGE_FALLOFF, HAS_NO_FALLOFF, light.attenuation == ATT_RANGE) {
        let q = d * light.att_a;
        let q2 = q * q;
        let window = clamp(1.0 - q2 * q2, 0.0, 1.0);
        return window / max(d * d, MIN_ATTENUATION_DENOMINATOR);
    }
    return 1.0;
}

fn cone(light: LightRaw, l: vec3<f32>) -> f32 {
    if !only_or(HAS_SPOT, HAS_POINT, light.kind == KIND_SPOT) {
        return 1.0;
    }
    let cos_theta = -dot(l, light.direction);
    if only_or(HAS_SMOOTH_CONE, HAS_CLASSIC_CONE, light.cone == CONE_SMOOTH) {
        let t = clamp((cos_theta - light.cone_a) * light.cone_b, 0.0, 1.0);
        return t * t;
    }
    // u = 1 − cos θ: as |(−L) − axis|²/2 near the axis (no cancellation), else 1 − cos θ itself
    // (so that cos θ = 0 gives exactly 0^exponent). Inside where u ≤ 1 − cos cutoff.
    let w = -l - light.direction;
    let u = select(dot(w, w) * 0.5, 1.0 - cos_theta, cos_theta < 0.5);
    let inside = u <= light.cone_a && cos_theta >= 0.0;
    return select(0.0, pow_one_minus(u, light.cone_b), inside);
}

// lighting_math::equation::shade_point for one point, every light of the buffer.
fn shade(sh: Shading, position: vec3<f32>, normal: vec3<f32>, back_facing: bool, s: SurfaceIn) -> Terms {
    return shade_list(sh, position, normal, back_facing, s, full_list(sh));
}

// `shade` summing only the lights of `list`.
fn shade_list(sh: Shading, position: vec3<f32>, normal: vec3<f32>, back_facing: bool, s: SurfaceIn, list: LightList)
    -> Terms {
    let nn = robust_normalize(normal);
    let n = select(nn.v, -nn.v, MAY_TWO_SIDED && sh.two_sided != 0u && back_facing);
    var e = sh.eye_backward;
    let local_viewer = select(VIEWER_FORM == VIEWER_LOCAL, sh.viewer == VIEWER_LOCAL, VIEWER_FORM == 2u);
    let positional = HAS_POINT || HAS_SPOT;
    // As on the CPU: a material without specular colour gets no specular work at all, nor does
    // a light without one (the term is exactly zero either way). Uniform per draw and per light.
    let any_specular = HAS_SPECULAR && any(s.specular != vec3<f32>(0.0));
    // The eye vector is needed for specular only.
    if any_specular && local_viewer {
        let eu = robust_normalize(sh.eye_position - position);
        e = select(n, eu.v, eu.ok);
    }
    let blinn = select(SPECULAR_FORM == SPECULAR_BLINN, sh.specular_model == SPECULAR_BLINN, SPECULAR_FORM == 2u);
    // The light sums Σ weight·l; the material colours are applied once at the end.
    var ambient = sh.global_ambient;
    var diffuse = vec3<f32>(0.0);
    var specular = vec3<f32>(0.0);
    for (var i = 0u; i < list.count; i = i + 1u) {
        let light = light_at(light_index(list, i));
        if HAS_AMBIENT_KIND && light.kind == KIND_AMBIENT {
            ambient = ambient + light.ambient;
            continue;
        }
        var l = light.direction;
        var weight = 1.0;
        if only_or(positional, HAS_DIRECTIONAL, light.kind != KIND_DIRECTIONAL) {
            let offset = light.position - position;
            let lu = robust_normalize(offset);
            l = select(n, lu.v, lu.ok);
            let d = min(lu.len, F32_MAX);
            weight = select(0.0, attenuate(light, d) * cone(light, l), reachable(offset));
        }
        if HAS_LIGHT_AMBIENT {
            ambient = ambient + light.ambient * weight;
        }
        let ndl = dot(n, l);
        let lit = ndl > 0.0 && nn.ok;
        if HAS_DIFFUSE {
            let lambert = select(0.0, ndl, lit);
            diffuse = diffuse + light.diffuse * (weight * lambert);
        }
        if !any_specular || all(light.specular == vec3<f32>(0.0)) {
            continue;
        }
        var u = 1.0;
        if blinn {
            let hu = robust_normalize(l + e);
            let nh = n - hu.v;
            u = select(1.0, dot(nh, nh) * 0.5, hu.ok);
        } else {
            let r = n * (ndl + ndl) - l;
            let re = r - e;
            u = dot(re, re) * 0.5;
        }
        let sp = select(0.0, pow_one_minus(u, s.shininess), lit);
        specular = specular + light.specular * (weight * sp);
    }
    return Terms(sat(sat(ambient) * s.ambient), sat(sat(diffuse) * s.diffuse), sat(sat(specular) * s.specular), sat(s.emissive));
}

// Terms::sum_of: the terms the frame asks for, in the CPU's order.
fn sum_terms(t: Terms, wanted: u32) -> vec3<f32> {
    let z = vec3<f32>(0.0);
    return select(z, t.ambient, (wanted & TERM_AMBIENT) != 0u) + select(z, t.diffuse, (wanted & TERM_DIFFUSE) != 0u)
        + select(z, t.specular, (wanted & TERM_SPECULAR) != 0u) + select(z, t.emissive, (wanted & TERM_EMISSIVE) != 0u);
}
