// The compute pass that evaluates the lighting function of lighting.wgsl (concatenated in front
// of this file) at arbitrary points: the GPU side of the hard-case comparison with lighting-math.

// Mirrors `render_wgpu::PointRaw`.
struct PointRaw {
    position: vec3<f32>,
    back_facing: u32,
    normal: vec3<f32>,
    shininess: f32,
    ambient: vec3<f32>,
    pad0: f32,
    diffuse: vec3<f32>,
    pad1: f32,
    specular: vec3<f32>,
    pad2: f32,
    emissive: vec3<f32>,
    pad3: f32,
}

// Mirrors `render_wgpu::TermsRaw`.
struct TermsRaw {
    ambient: vec4<f32>,
    diffuse: vec4<f32>,
    specular: vec4<f32>,
    emissive: vec4<f32>,
}

struct ComputeU {
    shading: Shading,
    count: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
}

@group(0) @binding(0) var<uniform> params: ComputeU;
@group(0) @binding(2) var<storage, read> points: array<PointRaw>;
@group(0) @binding(3) var<storage, read_write> results: array<TermsRaw>;

// Points here always sum the full light list.
fn light_index(list: LightList, i: u32) -> u32 {
    return i;
}

@compute @workgroup_size(64)
fn cs_shade(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if i >= params.count || i >= arrayLength(&points) {
        return;
    }
    let p = points[i];
    let s = SurfaceIn(p.ambient, p.diffuse, p.specular, p.emissive, p.shininess);
    let t = shade(params.shading, p.position, p.normal, p.back_facing != 0u, s);
    results[i] = TermsRaw(vec4<f32>(t.ambient, 0.0), vec4<f32>(t.diffuse, 0.0), vec4<f32>(t.specular, 0.0),
        vec4<f32>(t.emissive, 0.0));
}
