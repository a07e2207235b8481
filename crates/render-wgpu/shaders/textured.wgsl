// Textured draws: the flat, Gouraud and Phong pipelines of render.wgsl with the draw's textures,
// as material::Textures defines them. lighting.wgsl and render.wgsl are concatenated in front of
// this file; untextured draws never use these entry points (their pipelines are those of
// render.wgsl alone).
//
// Bindings beyond render.wgsl's: group 1 binding 1 the draw's TexturesU (dynamic offset, beside
// DrawU) and binding 2 the flat terms (read); group 2 binding 2 the texture coordinates and
// binding 3 the tangents of the mesh; group 3 the three textures and their samplers.
//
// - Coordinates: each texture reads its set (uv0 or uv1, interpolated perspective-correctly;
//   (0, 0) where the mesh lacks the set) through its 2×3 affine KHR_texture_transform map, and
//   is sampled with textureSample (implicit derivatives). Every sample is taken at the top of a
//   fragment shader, in branches on the uniform flags only, so in uniform control flow; the alpha
//   test comes after the samples.
// - Phong: m_d ← m_d · vertex colour · base.rgb, m_a ← m_a · base.rgb when m_a follows the base
//   texture, m_e ← m_e · emissive.rgb, and the normal map replaces N (mapped_normal).
// - Gouraud and flat: the untextured lighting split into the part the base texture scales
//   (diffuse, and ambient when m_a follows the base texture) and the rest (specular, and ambient
//   otherwise), without the emissive term; per pixel scaled · base.rgb + rest + m_e · emissive.rgb.
//   Gouraud interpolates both parts; flat triangles keep cs_flat_tex's one pair per face.
// - Alpha mask: a pixel whose base_alpha · base alpha is below the cutoff is discarded, in the
//   Phong depth pre-pass (fs_depth_tex) as in the shading passes.

// Mirrors `render_wgpu::raw::UvRaw`: u' = u_row · (u, v, 1), v' = v_row · (u, v, 1).
struct UvMap {
    u_row: vec3<f32>,
    texcoord: u32,
    v_row: vec3<f32>,
    pad: f32,
}

// Mirrors `render_wgpu::raw::TexturesRaw`.
struct TexturesU {
    base: UvMap,
    emissive: UvMap,
    normal: UvMap,
    flags: u32,
    base_alpha: f32,
    alpha_cutoff: f32,
    normal_scale: f32,
}

// The bits of TexturesU.flags (render_wgpu::raw::TEX_*).
const TEX_BASE: u32 = 1u;
const TEX_EMISSIVE: u32 = 2u;
const TEX_NORMAL: u32 = 4u;
const TEX_MASK: u32 = 8u;
const TEX_AMBIENT_FROM_BASE: u32 = 16u;

@group(1) @binding(1) var<uniform> tex: TexturesU;
// Flat terms, six per textured triangle at (flat_base + 3·triangle)·2: the front face's ambient,
// diffuse and specular terms, then the back face's. Written by cs_flat_tex, read by vs_flat_tex.
@group(1) @binding(2) var<storage, read> flat_terms: array<vec4<f32>>;
// Per vertex: uv0 in xy, uv1 in zw.
@group(2) @binding(2) var<storage, read> uvs: array<vec4<f32>>;
// Per vertex: the model-space tangent (xyz) and its handedness (w); read only with TEX_NORMAL.
@group(2) @binding(3) var<storage, read> tangents: array<vec4<f32>>;
@group(3) @binding(2) var base_map: texture_2d<f32>;
@group(3) @binding(3) var base_sampler: sampler;
@group(3) @binding(4) var emissive_map: texture_2d<f32>;
@group(3) @binding(5) var emissive_sampler: sampler;
@group(3) @binding(6) var normal_map: texture_2d<f32>;
@group(3) @binding(7) var normal_sampler: sampler;

fn has(bit: u32) -> bool {
    return (tex.flags & bit) != 0u;
}

// The coordinates texture `m` reads from a vertex's (or pixel's) two sets.
fn map_uv(m: UvMap, uv: vec4<f32>) -> vec2<f32> {
    let h = vec3<f32>(select(uv.xy, uv.zw, m.texcoord == 1u), 1.0);
    return vec2<f32>(dot(m.u_row, h), dot(m.v_row, h));
}

struct Texels {
    base: vec4<f32>,
    emissive: vec3<f32>,
    normal: vec3<f32>,
}

// Every bound texture at the pixel (linear colour: sRGB textures are decoded by the sampler);
// an absent base or emissive texture reads white. Branches on the uniform flags only.
fn sample_textures(uv: vec4<f32>) -> Texels {
    var t = Texels(vec4<f32>(1.0), vec3<f32>(1.0), vec3<f32>(0.5, 0.5, 1.0));
    if has(TEX_BASE) {
        t.base = textureSample(base_map, base_sampler, map_uv(tex.base, uv));
    }
    if has(TEX_EMISSIVE) {
        t.emissive = textureSample(emissive_map, emissive_sampler, map_uv(tex.emissive, uv)).rgb;
    }
    if has(TEX_NORMAL) {
        t.normal = textureSample(normal_map, normal_sampler, map_uv(tex.normal, uv)).rgb;
    }
    return t;
}

// glTF's alpha mask: no colour, no depth where base_alpha · base alpha is below the cutoff.
fn cut(base: vec4<f32>) {
    if has(TEX_MASK) && tex.base_alpha * base.a < tex.alpha_cutoff {
        discard;
    }
}

// The normal map's normal: n the interpolated normal (of the front face), t the
// interpolated tangent (xyz transformed like the positions, w the handedness), texel the map's.
// N = normalize(T·x·s + B·y·s + N·z) with (x, y, z) = 2·texel − 1, N normalised, T made
// orthogonal to N (Gram–Schmidt), B = sign(w) · (N × T); where the frame degenerates, N.
fn mapped_normal(n_in: vec3<f32>, t: vec4<f32>, texel: vec3<f32>) -> vec3<f32> {
    let z = vec3<f32>(0.0);
    let n = normalize_or_zero(n_in);
    if all(n == z) {
        return n_in;
    }
    let to = normalize_or_zero(t.xyz - n * dot(n, t.xyz));
    if all(to == z) {
        return n;
    }
    let b = cross(n, to) * select(1.0, -1.0, t.w < 0.0);
    let m = texel * 2.0 - 1.0;
    let s = tex.normal_scale;
    let p = normalize_or_zero(to * (m.x * s) + b * (m.y * s) + n * m.z);
    return select(p, n, all(p == z));
}

// The untextured material `m` of a textured Phong pixel of vertex colour `tint`: m_d · tint, and
// m_a · tint where m_a follows the base colour (a base texture and ambient_from_base), since the
// vertex colour scales the base colour.
fn tex_surface(m: Material, tint: vec3<f32>) -> SurfaceIn {
    var s = surface_of(m, tint);
    if has(TEX_AMBIENT_FROM_BASE) {
        s.ambient = s.ambient * tint;
    }
    return s;
}

// The terms the frame sums, split into the part the base texture scales and the rest.
struct Split {
    scaled: vec3<f32>,
    rest: vec3<f32>,
}

// `tint` is the vertex colour: where m_a follows the base colour, the vertex colour scales it as
// it scales m_d (the ambient term is linear in m_a, so the term is scaled instead).
fn split(t: Terms, tint: vec3<f32>) -> Split {
    let w = frame.shading.terms;
    let z = vec3<f32>(0.0);
    let a = select(z, t.ambient, (w & TERM_AMBIENT) != 0u);
    let d = select(z, t.diffuse, (w & TERM_DIFFUSE) != 0u);
    let s = select(z, t.specular, (w & TERM_SPECULAR) != 0u);
    let scales_ambient = has(TEX_AMBIENT_FROM_BASE);
    return Split(d + select(z, a * tint, scales_ambient), s + select(a, z, scales_ambient));
}

// A Gouraud or flat pixel: scaled · base.rgb + rest + m_e · emissive.rgb.
fn textured_colour(scaled: vec3<f32>, rest: vec3<f32>, t: Texels) -> vec3<f32> {
    let emits = (frame.shading.terms & TERM_EMISSIVE) != 0u;
    let e = select(vec3<f32>(0.0), sat(draw.emissive) * t.emissive, emits);
    return scaled * t.base.rgb + rest + e;
}

// Lights every triangle of a textured flat draw once, as cs_flat, keeping the terms apart.
@compute @workgroup_size(64)
fn cs_flat_tex(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let tri = id.x + id.y * groups.x * 64u;
    if tri >= draw.triangle_count {
        return;
    }
    let f = face(tri);
    let s = surface(f.tint);
    let all = full_list(frame.shading);
    let front = shade_list(frame.shading, f.centroid, f.normal, false, s, all);
    var back = front;
    if MAY_TWO_SIDED && frame.shading.two_sided != 0u {
        back = shade_list(frame.shading, f.centroid, f.normal, true, s, all);
    }
    let o = (draw.flat_base + tri * 3u) * 2u;
    flat_write[o] = vec4<f32>(front.ambient, 0.0);
    flat_write[o + 1u] = vec4<f32>(front.diffuse, 0.0);
    flat_write[o + 2u] = vec4<f32>(front.specular, 0.0);
    flat_write[o + 3u] = vec4<f32>(back.ambient, 0.0);
    flat_write[o + 4u] = vec4<f32>(back.diffuse, 0.0);
    flat_write[o + 5u] = vec4<f32>(back.specular, 0.0);
}

struct FlatTexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) front_scaled: vec3<f32>,
    @location(1) @interpolate(flat) front_rest: vec3<f32>,
    @location(2) @interpolate(flat) back_scaled: vec3<f32>,
    @location(3) @interpolate(flat) back_rest: vec3<f32>,
    @location(4) uv: vec4<f32>,
}

fn flat_face(o: u32, tint: vec3<f32>) -> Split {
    return split(Terms(flat_terms[o].xyz, flat_terms[o + 1u].xyz, flat_terms[o + 2u].xyz, vec3<f32>(0.0)), tint);
}

// The vertex colour of vertex `i` (as `fetch` reads it, without the transforms).
fn vertex_tint(i: u32) -> vec3<f32> {
    let b = i * 9u;
    return vec3<f32>(vertices[b + 6u], vertices[b + 7u], vertices[b + 8u]);
}

@vertex
fn vs_flat_tex(@builtin(vertex_index) vi: u32) -> FlatTexOut {
    let i = indices[vi];
    let first = (vi / 3u) * 3u;
    let o = (draw.flat_base + first) * 2u;
    // The triangle's colour, as cs_flat_tex lit it with: the mean of its vertex colours.
    let tint = (vertex_tint(indices[first]) + vertex_tint(indices[first + 1u]) + vertex_tint(indices[first + 2u])) / 3.0;
    let front = flat_face(o, tint);
    let back = flat_face(o + 3u, tint);
    return FlatTexOut(fetch(i).clip, front.scaled, front.rest, back.scaled, back.rest, uvs[i]);
}

// A flat or Gouraud pixel from its side's two parts of the lighting and its texels.
fn split_pixel(front: Split, back: Split, uv: vec4<f32>, front_facing: bool) -> vec4<f32> {
    let t = sample_textures(uv);
    cut(t.base);
    let scaled = select(back.scaled, front.scaled, front_facing);
    let rest = select(back.rest, front.rest, front_facing);
    return output(textured_colour(scaled, rest, t));
}

@fragment
fn fs_flat_tex(v: FlatTexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return split_pixel(Split(v.front_scaled, v.front_rest), Split(v.back_scaled, v.back_rest), v.uv, front_facing);
}

struct GouraudTexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) front_scaled: vec3<f32>,
    @location(1) front_rest: vec3<f32>,
    @location(2) back_scaled: vec3<f32>,
    @location(3) back_rest: vec3<f32>,
    @location(4) uv: vec4<f32>,
}

@vertex
fn vs_gouraud_tex(@builtin(vertex_index) vi: u32, vertex: VertexIn) -> GouraudTexOut {
    let v = corner(vertex);
    let all = full_list(frame.shading);
    let s = surface(v.tint);
    let front = split(shade_list(frame.shading, v.world, v.normal, false, s, all), v.tint);
    var back = front;
    if MAY_TWO_SIDED && frame.shading.two_sided != 0u {
        back = split(shade_list(frame.shading, v.world, v.normal, true, s, all), v.tint);
    }
    return GouraudTexOut(v.clip, front.scaled, front.rest, back.scaled, back.rest, uvs[vi]);
}

@fragment
fn fs_gouraud_tex(v: GouraudTexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return split_pixel(Split(v.front_scaled, v.front_rest), Split(v.back_scaled, v.back_rest), v.uv, front_facing);
}

struct PhongTexOut {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tint: vec3<f32>,
    @location(3) uv: vec4<f32>,
    @location(4) tangent: vec4<f32>,
    // The draw's `Material`, flat (see render.wgsl).
    @location(5) @interpolate(flat) ambient_shininess: vec4<f32>,
    @location(6) @interpolate(flat) diffuse: vec3<f32>,
    @location(7) @interpolate(flat) specular: vec3<f32>,
    @location(8) @interpolate(flat) emissive: vec3<f32>,
}

// The tangent of vertex `vi` in eye space (the linear part of the model matrix), zero without
// a normal map.
fn eye_tangent(vi: u32) -> vec4<f32> {
    if !has(TEX_NORMAL) {
        return vec4<f32>(0.0);
    }
    let t = tangents[vi];
    let m = mat3x3<f32>(draw.model[0].xyz, draw.model[1].xyz, draw.model[2].xyz);
    // A mirroring model matrix turns the handedness over (as raster-cpu's world_tangent).
    return vec4<f32>(m * t.xyz, select(t.w, -t.w, draw.mirrored != 0u));
}

@vertex
fn vs_phong_tex(@builtin(vertex_index) vi: u32, vertex: VertexIn) -> PhongTexOut {
    let v = corner(vertex);
    let m = material_of_draw();
    return PhongTexOut(v.clip, v.world, v.normal, v.tint, uvs[vi], eye_tangent(vi), m.ambient_shininess, m.diffuse,
        m.specular, m.emissive);
}

@fragment
fn fs_phong_tex(v: PhongTexOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    let t = sample_textures(v.uv);
    cut(t.base);
    var s = tex_surface(Material(v.ambient_shininess, v.diffuse, v.specular, v.emissive), v.tint);
    s.diffuse = s.diffuse * t.base.rgb;
    if has(TEX_AMBIENT_FROM_BASE) {
        s.ambient = s.ambient * t.base.rgb;
    }
    s.emissive = s.emissive * t.emissive;
    var normal = v.normal;
    var back_facing = !front_facing;
    if has(TEX_NORMAL) {
        // Mapped as the front face's, then turned to the lit side (two-sided lighting: T, B and
        // N all turned over); then lit as it is.
        let flip = MAY_TWO_SIDED && frame.shading.two_sided != 0u && back_facing;
        let mapped = mapped_normal(v.normal, v.tangent, t.normal);
        normal = select(mapped, -mapped, flip);
        back_facing = false;
    }
    let terms = shade_list(frame.shading, v.world, normal, back_facing, s, tile_list(v.clip));
    return output(sum_terms(terms, frame.shading.terms));
}

// The depth pre-pass of textured Phong draws: vs_depth's position, and the alpha mask's cut.
struct DepthTexOut {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) uv: vec4<f32>,
}

@vertex
fn vs_depth_tex(@builtin(vertex_index) vi: u32, vertex: VertexIn) -> DepthTexOut {
    return DepthTexOut(corner(vertex).clip, uvs[vi]);
}

@fragment
fn fs_depth_tex(v: DepthTexOut) -> @location(0) vec4<f32> {
    var base = vec4<f32>(1.0);
    if has(TEX_BASE) && has(TEX_MASK) {
        base = textureSample(base_map, base_sampler, map_uv(tex.base, v.uv));
    }
    cut(base);
    return vec4<f32>(0.0);
}
