// The render pipelines, three shading modes: indexed draws read vertex attributes (`VertexIn`),
// flat draws pull their triangles' corners from storage.
// lighting.wgsl is concatenated in front of this file.
//
// Gouraud and Phong draws are indexed (vertex_index is the mesh vertex, so the GPU's vertex
// cache shades each vertex about once); flat draws are not (vertex_index / 3 is the triangle).
//
// Conventions (the same as raster-cpu): world positions are `model · p`, normals
// `normalize_or_zero(normal_matrix · n)`; clip positions `(view_proj · model) · p`, computed on
// the CPU as one matrix. Mirrored draws use a pipeline with clockwise front faces, so they keep
// their front faces. Flat triangles are lit once, with the face normal
// cross(p1 − p0, p2 − p0) of their world-space corners (in the mesh's winding, negated for
// mirrored draws) at the centroid (p0 + p1 + p2)/3, with the mean vertex colour, by cs_flat (a
// compute pass); the three vertices read that one colour, interpolated `flat` (no provoking
// vertex matters).

const OUT_RAW: u32 = 0u;
const OUT_CLAMP: u32 = 1u;
const OUT_SRGB: u32 = 2u;
const OUT_CLAMP_DECODE: u32 = 3u;

// Mirrors `render_wgpu::FrameRaw`.
struct FrameU {
    shading: Shading,
    output_mode: u32,
    tiles_x: u32,
    pad0: u32,
    pad1: u32,
}

// Mirrors `render_wgpu::DrawRaw`.
struct DrawU {
    model_to_clip: mat4x4<f32>,
    model: mat4x4<f32>,
    normal0: vec4<f32>,
    normal1: vec4<f32>,
    normal2: vec4<f32>,
    ambient: vec3<f32>,
    shininess: f32,
    diffuse: vec3<f32>,
    mirrored: u32,
    specular: vec3<f32>,
    flat_base: u32,
    emissive: vec3<f32>,
    triangle_count: u32,
}

@group(0) @binding(0) var<uniform> frame: FrameU;
// The per-tile light lists of the culling pass (cull.wgsl, whose constants these mirror): per
// tile of TILE_SIZE² pixels, a count (or TILE_OVERFLOW) and then up to TILE_MAX light indices.
@group(0) @binding(2) var<storage, read> tile_lights: array<u32>;

const TILE_SIZE: u32 = 16u;
const TILE_STRIDE: u32 = 257u;
const TILE_MAX: u32 = 256u;
const TILE_OVERFLOW: u32 = 0xffffffffu;
@group(1) @binding(0) var<uniform> draw: DrawU;
// Nine floats per vertex: position, normal, colour (1, 1, 1 without vertex colours).
@group(2) @binding(0) var<storage, read> vertices: array<f32>;
@group(2) @binding(1) var<storage, read> indices: array<u32>;
// Flat colours, two per triangle (front, back): written by cs_flat, read by vs_flat.
@group(3) @binding(0) var<storage, read_write> flat_write: array<vec4<f32>>;
@group(3) @binding(1) var<storage, read> flat_read: array<vec4<f32>>;

struct Corner {
    clip: vec4<f32>,
    world: vec3<f32>,
    normal: vec3<f32>,
    tint: vec3<f32>,
}

// A vertex as the indexed draws read it: the vertex buffer's attributes (the same nine floats
// as `vertices`, see `render_wgpu::meshes::VERTEX_LAYOUT`).
struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tint: vec3<f32>,
}

fn corner(v: VertexIn) -> Corner {
    let nm = mat3x3<f32>(draw.normal0.xyz, draw.normal1.xyz, draw.normal2.xyz);
    let world = (draw.model * vec4<f32>(v.position, 1.0)).xyz;
    return Corner(draw.model_to_clip * vec4<f32>(v.position, 1.0), world, normalize_or_zero(nm * v.normal), v.tint);
}

// Vertex `i` read from storage (flat draws and their compute pass, which read whole triangles).
fn fetch(i: u32) -> Corner {
    let b = i * 9u;
    let p = vec3<f32>(vertices[b], vertices[b + 1u], vertices[b + 2u]);
    let n = vec3<f32>(vertices[b + 3u], vertices[b + 4u], vertices[b + 5u]);
    let t = vec3<f32>(vertices[b + 6u], vertices[b + 7u], vertices[b + 8u]);
    return corner(VertexIn(p, n, t));
}

fn light_index(list: LightList, i: u32) -> u32 {
    if list.tiled {
        return tile_lights[list.base + i];
    }
    return i;
}

// The lights of the tile holding the fragment at `clip` (framebuffer coordinates and depth):
// its list when the frame was culled and the tile did not overflow, else every light. The lists
// are culled within the depths the pre-pass left in the tile, which hold every shaded fragment
// but one at depth 1 (the far plane: the pre-pass's "less" test leaves no trace of it, while
// the shading pass's "equal" test passes it against the cleared depth): that loops every light.
fn tile_list(clip: vec4<f32>) -> LightList {
    let full = full_list(frame.shading);
    if !MAY_TILE || frame.tiles_x == 0u || !(clip.z < 1.0) {
        return full;
    }
    let pixel = clip.xy;
    let t = vec2<u32>(max(pixel, vec2<f32>(0.0))) / TILE_SIZE;
    let base = (t.y * frame.tiles_x + min(t.x, frame.tiles_x - 1u)) * TILE_STRIDE;
    if base + TILE_STRIDE > arrayLength(&tile_lights) {
        return full;
    }
    let n = tile_lights[base];
    if n > TILE_MAX {
        return full;
    }
    return LightList(base + 1u, n, true);
}

fn surface(tint: vec3<f32>) -> SurfaceIn {
    return surface_of(material_of_draw(), tint);
}

// The draw's material colours as the Phong vertex shaders hand them to their fragments, as
// `flat` inputs: lavapipe (Mesa 22.3) loads every uniform a fragment shader reads lane by lane
// (eight loads and inserts a float, even at a constant offset); a flat input is broadcast from
// the triangle's setup. The same words as `draw`'s, so the pixels do not change.
struct Material {
    ambient_shininess: vec4<f32>,
    diffuse: vec3<f32>,
    specular: vec3<f32>,
    emissive: vec3<f32>,
}

fn material_of_draw() -> Material {
    return Material(vec4<f32>(draw.ambient, draw.shininess), draw.diffuse, draw.specular, draw.emissive);
}

// The material colours at a point of vertex colour `tint`.
fn surface_of(m: Material, tint: vec3<f32>) -> SurfaceIn {
    return SurfaceIn(m.ambient_shininess.xyz, m.diffuse * tint, m.specular, m.emissive, m.ambient_shininess.w);
}

fn lit(world: vec3<f32>, normal: vec3<f32>, back_facing: bool, tint: vec3<f32>, list: LightList) -> vec3<f32> {
    return lit_surface(world, normal, back_facing, surface(tint), list);
}

fn lit_surface(world: vec3<f32>, normal: vec3<f32>, back_facing: bool, s: SurfaceIn, list: LightList) -> vec3<f32> {
    return sum_terms(shade_list(frame.shading, world, normal, back_facing, s, list), frame.shading.terms);
}

fn srgb(c: f32) -> f32 {
    return select(1.055 * pow(c, 1.0 / 2.4) - 0.055, 12.92 * c, c <= 0.0031308);
}

fn srgb_to_linear(c: f32) -> f32 {
    return select(pow((c + 0.055) / 1.055, 2.4), c / 12.92, c <= 0.04045);
}

// The colour written to the target: raw linear (float read-back target, encoded on the CPU),
// clamped (a linear target, or an sRGB target that encodes itself), or encoded here.
fn output(c_in: vec3<f32>) -> vec4<f32> {
    let mode = select(OUTPUT_FORM, frame.output_mode, OUTPUT_FORM > OUT_CLAMP_DECODE);
    if mode == OUT_RAW {
        return vec4<f32>(c_in, 1.0);
    }
    var c = vec3<f32>(0.0);
    for (var i = 0; i < 3; i = i + 1) {
        c[i] = select(0.0, clamp(c_in[i], 0.0, 1.0), is_finite_f(c_in[i]) || c_in[i] > 0.0);
        if mode == OUT_SRGB {
            c[i] = srgb(c[i]);
        } else if mode == OUT_CLAMP_DECODE {
            c[i] = srgb_to_linear(c[i]);
        }
    }
    return vec4<f32>(c, 1.0);
}

struct FlatOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) @interpolate(flat) front: vec3<f32>,
    @location(1) @interpolate(flat) back: vec3<f32>,
}

// What flat shading lights a triangle at: its centroid, its face normal (in the mesh's own
// winding, flipped for mirrored draws) and the mean of its vertex colours.
struct Face {
    centroid: vec3<f32>,
    normal: vec3<f32>,
    tint: vec3<f32>,
}

fn face(tri: u32) -> Face {
    let a = fetch(indices[tri * 3u]);
    let b = fetch(indices[tri * 3u + 1u]);
    let c = fetch(indices[tri * 3u + 2u]);
    let cross_n = cross(b.world - a.world, c.world - a.world);
    let normal = select(cross_n, -cross_n, draw.mirrored != 0u);
    return Face((a.world + b.world + c.world) / 3.0, normal, (a.tint + b.tint + c.tint) / 3.0);
}

// Lights every triangle of a flat draw once (a compute pass before the render pass).
@compute @workgroup_size(64)
fn cs_flat(@builtin(global_invocation_id) id: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    let tri = id.x + id.y * groups.x * 64u;
    if tri >= draw.triangle_count {
        return;
    }
    let f = face(tri);
    // A triangle spans any number of tiles: flat lighting loops every light.
    let all = full_list(frame.shading);
    let front = lit(f.centroid, f.normal, false, f.tint, all);
    var back = front;
    if MAY_TWO_SIDED && frame.shading.two_sided != 0u {
        back = lit(f.centroid, f.normal, true, f.tint, all);
    }
    let o = (draw.flat_base + tri) * 2u;
    flat_write[o] = vec4<f32>(front, 0.0);
    flat_write[o + 1u] = vec4<f32>(back, 0.0);
}

@vertex
fn vs_flat(@builtin(vertex_index) vi: u32) -> FlatOut {
    let o = (draw.flat_base + vi / 3u) * 2u;
    return FlatOut(fetch(indices[vi]).clip, flat_read[o].xyz, flat_read[o + 1u].xyz);
}

@fragment
fn fs_flat(v: FlatOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return output(select(v.back, v.front, front_facing));
}

struct GouraudOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) front: vec3<f32>,
    @location(1) back: vec3<f32>,
}

@vertex
fn vs_gouraud(vertex: VertexIn) -> GouraudOut {
    let v = corner(vertex);
    // Lit per vertex, not per pixel (a vertex's triangles span any number of tiles): Gouraud
    // lighting loops every light.
    let all = full_list(frame.shading);
    let front = lit(v.world, v.normal, false, v.tint, all);
    var back = front;
    if MAY_TWO_SIDED && frame.shading.two_sided != 0u {
        back = lit(v.world, v.normal, true, v.tint, all);
    }
    return GouraudOut(v.clip, front, back);
}

@fragment
fn fs_gouraud(v: GouraudOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    return output(select(v.back, v.front, front_facing));
}

struct PhongOut {
    @builtin(position) @invariant clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tint: vec3<f32>,
    // The draw's `Material`, flat.
    @location(3) @interpolate(flat) ambient_shininess: vec4<f32>,
    @location(4) @interpolate(flat) diffuse: vec3<f32>,
    @location(5) @interpolate(flat) specular: vec3<f32>,
    @location(6) @interpolate(flat) emissive: vec3<f32>,
}

@vertex
fn vs_phong(vertex: VertexIn) -> PhongOut {
    let v = corner(vertex);
    let m = material_of_draw();
    return PhongOut(v.clip, v.world, v.normal, v.tint, m.ambient_shininess, m.diffuse, m.specular, m.emissive);
}

@fragment
fn fs_phong(v: PhongOut, @builtin(front_facing) front_facing: bool) -> @location(0) vec4<f32> {
    // Per pixel: only the lights of the pixel's tile (the culling pass's list).
    let s = surface_of(Material(v.ambient_shininess, v.diffuse, v.specular, v.emissive), v.tint);
    return output(lit_surface(v.world, v.normal, !front_facing, s, tile_list(v.clip)));
}

// The depth pre-pass of Phong draws: the same clip position as vs_phong (@invariant), so that
// the shading pass (depth test "equal") lights each visible pixel once, as raster-cpu does.
struct DepthOut {
    @builtin(position) @invariant clip: vec4<f32>,
}

@vertex
fn vs_depth(vertex: VertexIn) -> DepthOut {
    return DepthOut(corner(vertex).clip);
}

// Writes nothing (the pipeline's colour write mask is empty).
@fragment
fn fs_depth() -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}
