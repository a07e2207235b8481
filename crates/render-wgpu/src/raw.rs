//! The `#[repr(C)]` layouts shared with the WGSL shaders (mirrored there field by field).

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Vec3};
use lighting_math::{
    Eye, Light, LightingOptions, PreparedAttenuation, PreparedCone, PreparedGeometry, Specular, Surface, TermSet,
    Viewer,
};
use material::texture::TextureRef;
use material::{Draw, ShadingMode};

/// One light as the shaders read it, from the lights' uniform window or their texels
/// (`LightRaw` in lighting.wgsl).
///
/// Built from lighting-math's own `f32` preparation ([`Light::prepared`]): the cosines of the
/// cone and the inverse range computed in `f64` and rounded to `f32` (cos 90° is exactly 0; the
/// smooth cone's `inv_span` is `1/max(cos inner − cos outer, 0.001)`), directions normalised in
/// `f64`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct LightRaw {
    /// Point and spot lights: the position.
    pub position: [f32; 3],
    /// 0 ambient, 1 directional, 2 point, 3 spot.
    pub kind: u32,
    /// Directional: the direction to the light (−direction); spot: the cone's axis.
    pub direction: [f32; 3],
    /// 0 none, 1 classic, 2 range.
    pub attenuation: u32,
    /// l_a.
    pub ambient: [f32; 3],
    /// 0 classic, 1 smooth.
    pub cone: u32,
    /// l_d.
    pub diffuse: [f32; 3],
    /// Classic attenuation: k_c; range: 1/range.
    pub att_a: f32,
    /// l_s.
    pub specular: [f32; 3],
    /// Classic attenuation: k_l.
    pub att_b: f32,
    /// Classic attenuation: k_q.
    pub att_c: f32,
    /// Classic cone: 1 − cos cutoff; smooth cone: cos outer.
    pub cone_a: f32,
    /// Classic cone: the exponent; smooth cone: 1/max(cos inner − cos outer, 0.001).
    pub cone_b: f32,
    /// Padding to 16 bytes.
    pub pad: f32,
}

/// The size of one [`LightRaw`], in bytes.
pub const LIGHT_RAW_SIZE: u64 = std::mem::size_of::<LightRaw>() as u64;

/// How many lights the shaders can read from the lights' uniform window (`170 × 96` bytes, a
/// uniform array within WebGPU's smallest uniform binding, 16 KiB). The frames of specialised
/// pipelines with at most this many lights read them there
/// ([`crate::ShaderVariant::uniform_lights`]), the others from texels.
pub const UNIFORM_LIGHT_CAPACITY: u64 = 170;

impl LightRaw {
    /// The shader layout of `light`, from lighting-math's own `f32` preparation
    /// ([`Light::prepared`]). A light with a zero or non-finite direction, or a non-finite
    /// position, lights nothing (its colours are zero, its position the origin).
    pub fn from_light(light: &Light) -> LightRaw {
        let p = light.prepared();
        let mut raw = LightRaw {
            ambient: p.ambient.to_array(),
            diffuse: p.diffuse.to_array(),
            specular: p.specular.to_array(),
            ..LightRaw::default()
        };
        match p.geometry {
            PreparedGeometry::Ambient => raw.kind = 0,
            PreparedGeometry::Directional { to_light } => {
                raw.kind = 1;
                raw.direction = to_light.to_array();
            }
            PreparedGeometry::Positional { position, attenuation, spot } => {
                raw.kind = 2;
                raw.position = position.to_array();
                match attenuation {
                    PreparedAttenuation::None => raw.attenuation = 0,
                    PreparedAttenuation::Classic { kc, kl, kq } => {
                        raw.attenuation = 1;
                        (raw.att_a, raw.att_b, raw.att_c) = (kc, kl, kq);
                    }
                    PreparedAttenuation::Range { inv_range } => {
                        raw.attenuation = 2;
                        raw.att_a = inv_range;
                    }
                }
                if let Some((axis, cone)) = spot {
                    raw.kind = 3;
                    raw.direction = axis.to_array();
                    (raw.cone, raw.cone_a, raw.cone_b) = match cone {
                        PreparedCone::Classic { one_minus_cos_cutoff, exponent } => (0, one_minus_cos_cutoff, exponent),
                        PreparedCone::Smooth { cos_outer, inv_span } => (1, cos_outer, inv_span),
                    };
                }
            }
        }
        if !p.usable {
            raw.position = [0.0; 3];
        }
        raw
    }
}

/// Converts lights to their shader layout.
pub fn to_raw(lights: &[Light]) -> Vec<LightRaw> {
    lights.iter().map(LightRaw::from_light).collect()
}

/// The options and eye of a frame (`Shading` in lighting.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ShadingRaw {
    /// The eye position.
    pub eye_position: [f32; 3],
    /// How many lights the frame has (in the uniform window or the texels).
    pub light_count: u32,
    /// The camera's backward axis.
    pub eye_backward: [f32; 3],
    /// 0 Phong, 1 Blinn.
    pub specular_model: u32,
    /// The global ambient colour.
    pub global_ambient: [f32; 3],
    /// 0 local, 1 infinite.
    pub viewer: u32,
    /// 1 for two-sided lighting.
    pub two_sided: u32,
    /// Bit set of the summed terms: 1 ambient, 2 diffuse, 4 specular, 8 emissive.
    pub terms: u32,
    /// Padding.
    pub pad: [u32; 2],
}

fn term_bits(t: TermSet) -> u32 {
    u32::from(t.ambient) | u32::from(t.diffuse) << 1 | u32::from(t.specular) << 2 | u32::from(t.emissive) << 3
}

impl ShadingRaw {
    /// The shader layout of `options` seen from `eye`, with `light_count` lights.
    pub fn new(options: &LightingOptions, eye: &Eye, light_count: u32) -> ShadingRaw {
        ShadingRaw {
            eye_position: eye.position.to_array(),
            light_count,
            // As lighting-math prepares the eye: normalised in f64, +Z where zero or non-finite.
            eye_backward: eye.prepared_backward().to_array(),
            specular_model: match options.specular {
                Specular::Phong => 0,
                Specular::Blinn => 1,
            },
            global_ambient: options.global_ambient.to_array(),
            viewer: match options.viewer {
                Viewer::Local => 0,
                Viewer::Infinite => 1,
            },
            two_sided: u32::from(options.two_sided),
            terms: term_bits(options.terms),
            pad: [0; 2],
        }
    }
}

/// How the fragment shader writes its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum OutputMode {
    /// The linear colour as is (the float read-back target; encoded on the CPU).
    Raw = 0,
    /// Clamped to [0, 1]: a linear target, or an sRGB target that encodes by itself.
    Clamp = 1,
    /// Clamped and sRGB-encoded in the shader (a unorm target with sRGB output).
    Srgb = 2,
    /// Clamped and sRGB-decoded, so that an sRGB target stores the clamped linear value.
    ClampDecode = 3,
}

/// The frame uniform of the render shader (`FrameU` in render.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct FrameRaw {
    /// Options and eye.
    pub shading: ShadingRaw,
    /// An [`OutputMode`].
    pub output_mode: u32,
    /// Light tiles per row of the frame's per-tile light lists; 0 when the frame has none (light
    /// culling off, or no light to cull): every pixel then loops the full light list.
    pub tiles_x: u32,
    /// Padding.
    pub pad: [u32; 2],
}

/// The per-draw uniform of the render shader (`DrawU` in render.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct DrawRaw {
    /// `view_projection · model` (both in eye space), computed on the CPU as raster-cpu does.
    pub model_to_clip: [[f32; 4]; 4],
    /// Model to eye space (world space moved to the eye).
    pub model: [[f32; 4]; 4],
    /// The normal matrix, one column per row (w unused).
    pub normal: [[f32; 4]; 3],
    /// m_a.
    pub ambient: [f32; 3],
    /// σ.
    pub shininess: f32,
    /// m_d.
    pub diffuse: [f32; 3],
    /// 1 when the transform mirrors.
    pub mirrored: u32,
    /// m_s.
    pub specular: [f32; 3],
    /// Flat draws: the index of the draw's first triangle in the flat-colour buffer.
    pub flat_base: u32,
    /// m_e.
    pub emissive: [f32; 3],
    /// The number of triangles.
    pub triangle_count: u32,
}

impl DrawRaw {
    /// The uniform of `draw`, placed by `model` (its transform in eye space), seen through
    /// `view_proj` (`flat_base` and `triangle_count` zero).
    pub fn new(draw: &Draw, model: Mat4, view_proj: Mat4) -> DrawRaw {
        let s: &Surface = draw.material.surface();
        let nm = draw.normal_matrix();
        let col = |v: Vec3| [v.x, v.y, v.z, 0.0];
        DrawRaw {
            model_to_clip: (view_proj * model).to_cols_array_2d(),
            model: model.to_cols_array_2d(),
            normal: [col(nm.x_axis), col(nm.y_axis), col(nm.z_axis)],
            ambient: s.ambient.to_array(),
            shininess: s.shininess.max(0.0),
            diffuse: s.diffuse.to_array(),
            mirrored: u32::from(draw.mirrored()),
            specular: s.specular.to_array(),
            flat_base: 0,
            emissive: s.emissive.to_array(),
            triangle_count: 0,
        }
    }
}

/// One texture's coordinate map in [`TexturesRaw`] (`UvMap` in textured.wgsl): the set it
/// reads and its `KHR_texture_transform` as a 2×3 affine map, `u' = u_row · (u, v, 1)` and
/// `v' = v_row · (u, v, 1)` (the first two rows of
/// [`material::texture::UvTransform::matrix`]).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct UvRaw {
    /// The first row of the transform.
    pub u_row: [f32; 3],
    /// The texture-coordinate set: 0 or 1.
    pub set: u32,
    /// The second row of the transform.
    pub v_row: [f32; 3],
    /// Padding.
    pub pad: f32,
}

impl UvRaw {
    /// The map of `texture` (the identity map of set 0 when absent).
    pub fn new(texture: Option<&TextureRef>) -> UvRaw {
        let Some(t) = texture else { return UvRaw::new_identity() };
        let m = t.transform.matrix();
        UvRaw {
            u_row: [m.x_axis.x, m.y_axis.x, m.z_axis.x],
            set: u32::from(t.texcoord == 1),
            v_row: [m.x_axis.y, m.y_axis.y, m.z_axis.y],
            pad: 0.0,
        }
    }

    fn new_identity() -> UvRaw {
        UvRaw { u_row: [1.0, 0.0, 0.0], set: 0, v_row: [0.0, 1.0, 0.0], pad: 0.0 }
    }
}

/// [`TexturesRaw::flags`]: a base colour texture is bound.
pub const TEX_BASE: u32 = 1;
/// [`TexturesRaw::flags`]: an emissive texture is bound.
pub const TEX_EMISSIVE: u32 = 2;
/// [`TexturesRaw::flags`]: the normal map is used (a Phong draw of a mesh with tangents).
pub const TEX_NORMAL: u32 = 4;
/// [`TexturesRaw::flags`]: alpha mask, pixels with `base_alpha · base alpha < alpha_cutoff` cut.
pub const TEX_MASK: u32 = 8;
/// [`TexturesRaw::flags`]: m_a follows the base texture.
pub const TEX_AMBIENT_FROM_BASE: u32 = 16;

/// The per-draw texture uniform of textured draws (`TexturesU` in textured.wgsl), beside
/// [`DrawRaw`]; untextured draws have none.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TexturesRaw {
    /// The base colour texture's coordinates.
    pub base: UvRaw,
    /// The emissive texture's coordinates.
    pub emissive: UvRaw,
    /// The normal map's coordinates.
    pub normal: UvRaw,
    /// [`TEX_BASE`] | [`TEX_EMISSIVE`] | [`TEX_NORMAL`] | [`TEX_MASK`] |
    /// [`TEX_AMBIENT_FROM_BASE`].
    pub flags: u32,
    /// The base colour factor's alpha.
    pub base_alpha: f32,
    /// The alpha cutoff (with [`TEX_MASK`]).
    pub alpha_cutoff: f32,
    /// The normal map's scale of x and y.
    pub normal_scale: f32,
}

impl TexturesRaw {
    /// The uniform of `draw`'s textures: the normal map is used only by Phong draws of meshes
    /// with tangents (see [`material::Textures`]).
    pub fn new(draw: &Draw) -> TexturesRaw {
        let t = &draw.textures;
        let normal = t.normal.as_ref().filter(|_| uses_normal_map(draw));
        let flag = |on: bool, bit: u32| if on { bit } else { 0 };
        TexturesRaw {
            base: UvRaw::new(t.base.as_ref()),
            emissive: UvRaw::new(t.emissive.as_ref()),
            normal: UvRaw::new(normal.map(|n| &n.texture)),
            flags: flag(t.base.is_some(), TEX_BASE)
                | flag(t.emissive.is_some(), TEX_EMISSIVE)
                | flag(normal.is_some(), TEX_NORMAL)
                | flag(t.alpha_cutoff.is_some(), TEX_MASK)
                | flag(t.base.is_some() && t.ambient_from_base, TEX_AMBIENT_FROM_BASE),
            base_alpha: t.base_alpha,
            alpha_cutoff: t.alpha_cutoff.unwrap_or(0.0),
            normal_scale: normal.map_or(1.0, |n| n.scale),
        }
    }
}

/// Whether `draw` shades with its normal map: per-pixel (Phong) shading of a mesh with tangents.
pub fn uses_normal_map(draw: &Draw) -> bool {
    draw.textures.normal.is_some() && draw.shading == ShadingMode::Phong && draw.mesh.tangents.is_some()
}

/// One point of the compute pass (`PointRaw` in shade.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct PointRaw {
    /// Position.
    pub position: [f32; 3],
    /// 1 when back-facing.
    pub back_facing: u32,
    /// Normal (any length).
    pub normal: [f32; 3],
    /// σ.
    pub shininess: f32,
    /// m_a.
    pub ambient: [f32; 3],
    /// Padding.
    pub pad0: f32,
    /// m_d.
    pub diffuse: [f32; 3],
    /// Padding.
    pub pad1: f32,
    /// m_s.
    pub specular: [f32; 3],
    /// Padding.
    pub pad2: f32,
    /// m_e.
    pub emissive: [f32; 3],
    /// Padding.
    pub pad3: f32,
}

/// The compute pass's uniform (`ComputeU` in shade.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct ComputeRaw {
    /// Options and eye.
    pub shading: ShadingRaw,
    /// Number of points.
    pub count: u32,
    /// Padding.
    pub pad: [u32; 3],
}

/// The compute pass's result per point (`TermsRaw` in shade.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct TermsRaw {
    /// Ambient (w unused).
    pub ambient: [f32; 4],
    /// Diffuse.
    pub diffuse: [f32; 4],
    /// Specular.
    pub specular: [f32; 4],
    /// Emissive.
    pub emissive: [f32; 4],
}

#[cfg(test)]
mod tests {
    use super::*;
    use lighting_math::{Attenuation, Cone, LightKind};

    #[test]
    fn sizes_match_the_wgsl_layouts() {
        assert_eq!(std::mem::size_of::<LightRaw>(), 96);
        assert_eq!(std::mem::size_of::<ShadingRaw>(), 64);
        assert_eq!(std::mem::size_of::<FrameRaw>(), 80);
        assert_eq!(std::mem::size_of::<DrawRaw>(), 240);
        assert_eq!(std::mem::size_of::<PointRaw>(), 96);
        assert_eq!(std::mem::size_of::<TermsRaw>(), 64);
        assert_eq!(std::mem::size_of::<UvRaw>(), 32);
        assert_eq!(std::mem::size_of::<TexturesRaw>(), 112);
    }

    #[test]
    fn cones_are_prepared_in_f64() {
        let spot = Light::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, 1.0);
        let r = LightRaw::from_light(&spot.with_cone(Cone::Classic { cutoff_deg: 90.0, exponent: 2.0 }));
        assert_eq!((r.kind, r.cone, r.cone_a, r.cone_b), (3, 0, 1.0, 2.0));
        let r = LightRaw::from_light(&spot.with_cone(Cone::Classic { cutoff_deg: 0.0, exponent: -1.0 }));
        assert_eq!((r.cone_a, r.cone_b), (0.0, 0.0));
        let r = LightRaw::from_light(&spot.with_cone(Cone::Smooth { inner_deg: 30.0, outer_deg: 30.0 }));
        assert_eq!(r.cone_b, 1000.0);
        assert_eq!(r.cone_a, (30f64.to_radians().cos()) as f32);
        let r = LightRaw::from_light(
            &Light::point(Vec3::ONE, Vec3::ONE, 1.0).with_attenuation(Attenuation::Range { range: 3.0 }),
        );
        assert_eq!((r.attenuation, r.att_a), (2, (1.0f64 / 3.0) as f32));
        let d = LightRaw::from_light(&Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0));
        assert_eq!((d.kind, d.direction), (1, [0.0, 1.0, 0.0]));
        let mut broken = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0);
        broken.kind = LightKind::Directional { direction: Vec3::ZERO };
        assert_eq!(LightRaw::from_light(&broken).diffuse, [0.0; 3], "a zero direction lights nothing");
        let far = Light::point(Vec3::new(f32::INFINITY, 0.0, 0.0), Vec3::ONE, 1.0);
        assert_eq!(LightRaw::from_light(&far).specular, [0.0; 3], "a non-finite position lights nothing");
    }

    #[test]
    fn term_bits_follow_the_set() {
        assert_eq!(term_bits(TermSet::ALL), 15);
        assert_eq!(term_bits(TermSet::SPECULAR), 4);
        assert_eq!(term_bits(TermSet::EMISSIVE), 8);
    }
}
