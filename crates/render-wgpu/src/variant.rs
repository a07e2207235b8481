//! Pipeline specialisation: what a frame's lights and a draw's material use, as the override
//! constants of lighting.wgsl.
//!
//! Every render and compute pipeline that lights is built for one [`ShaderVariant`] value, and set
//! to `false` the constants of what its frame does not use; the shader compiler then removes
//! that code (no attenuation or cone code where no light has one, no specular code for a draw
//! without specular colour). The constants are derived from the lights' kinds, falloffs, cones
//! and non-zero colours and from the options, never from positions, and from the light count
//! only through whether the lights fit the lights' uniform window (at most
//! [`crate::raw::UNIFORM_LIGHT_CAPACITY`], read as a uniform array; more, from texels): a frame
//! whose lights move, or whose light count changes on the same side of that bound, reuses its
//! pipelines.
//! [`ShaderVariant::GENERIC`] (the shader's defaults: every feature compiled in, the choices read
//! from the frame at run time, the lights read from texels) gives the same pixels.

use crate::raw::{LightRaw, OutputMode};
use lighting_math::{LightingOptions, Specular, Viewer};
use material::Draw;

/// What the shaders of one pipeline variant contain (each `true`: may occur, compiled in).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderVariant {
    /// An ambient light.
    pub ambient_kind: bool,
    /// A directional light.
    pub directional: bool,
    /// A point light.
    pub point: bool,
    /// A spot light.
    pub spot: bool,
    /// A point or spot light without attenuation.
    pub no_falloff: bool,
    /// Classic attenuation 1/(k_c + k_l·d + k_q·d²).
    pub classic_falloff: bool,
    /// `range` attenuation.
    pub range_falloff: bool,
    /// A classic (`cutoff_deg`, `exponent`) cone.
    pub classic_cone: bool,
    /// A smooth (`inner_deg`, `outer_deg`) cone.
    pub smooth_cone: bool,
    /// A light other than an ambient one has ambient colour.
    pub light_ambient: bool,
    /// A light has diffuse colour.
    pub diffuse: bool,
    /// A light has specular colour and the draw's material too.
    pub specular: bool,
    /// The specular model: `None` reads the frame's at run time.
    pub specular_model: Option<Specular>,
    /// The viewer: `None` reads the frame's at run time.
    pub viewer: Option<Viewer>,
    /// Two-sided lighting may be on.
    pub two_sided: bool,
    /// Per-pixel lighting may read the light-culling pass's per-tile lists (false: every pixel
    /// loops every light).
    pub tiled: bool,
    /// The frame's lights fit the lights' uniform window
    /// ([`crate::raw::UNIFORM_LIGHT_CAPACITY`]) and are read from it.
    pub uniform_lights: bool,
    /// How the fragment shaders write their colour (clamped, encoded or decoded for the
    /// target): `None` reads the frame's mode at run time.
    pub output: Option<OutputMode>,
}

impl ShaderVariant {
    /// Everything compiled in, every choice read at run time, the lights read from texels:
    /// the shader's defaults.
    pub const GENERIC: ShaderVariant = ShaderVariant {
        ambient_kind: true,
        directional: true,
        point: true,
        spot: true,
        no_falloff: true,
        classic_falloff: true,
        range_falloff: true,
        classic_cone: true,
        smooth_cone: true,
        light_ambient: true,
        diffuse: true,
        specular: true,
        specular_model: None,
        viewer: None,
        two_sided: true,
        tiled: true,
        uniform_lights: false,
        output: None,
    };

    /// Nothing compiled in (the start of [`ShaderVariant::of_frame`]'s union).
    const NONE: ShaderVariant = ShaderVariant {
        ambient_kind: false,
        directional: false,
        point: false,
        spot: false,
        no_falloff: false,
        classic_falloff: false,
        range_falloff: false,
        classic_cone: false,
        smooth_cone: false,
        light_ambient: false,
        diffuse: false,
        specular: false,
        specular_model: None,
        viewer: None,
        two_sided: false,
        tiled: false,
        uniform_lights: false,
        output: None,
    };

    /// What a frame with `lights` (in their shader layout) and `options` uses, for a draw whose
    /// material has specular colour (see [`ShaderVariant::for_draw`]); `tiled`: whether the
    /// frame's lights were culled per tile. The output mode is left to the frame (`None`; see
    /// [`ShaderVariant::writing`]).
    pub fn of_frame(lights: &[LightRaw], options: &LightingOptions, tiled: bool) -> ShaderVariant {
        let mut f = ShaderVariant::NONE;
        for l in lights {
            let colour = |c: [f32; 3]| c != [0.0; 3];
            match l.kind {
                0 => f.ambient_kind |= colour(l.ambient),
                1 => f.directional = true,
                _ => {
                    f.point |= l.kind == 2;
                    f.spot |= l.kind == 3;
                    f.no_falloff |= l.attenuation == 0;
                    f.classic_falloff |= l.attenuation == 1;
                    f.range_falloff |= l.attenuation == 2;
                    f.classic_cone |= l.kind == 3 && l.cone == 0;
                    f.smooth_cone |= l.kind == 3 && l.cone == 1;
                }
            }
            if l.kind != 0 {
                f.light_ambient |= colour(l.ambient);
                f.diffuse |= colour(l.diffuse);
                f.specular |= colour(l.specular);
            }
        }
        f.specular_model = Some(options.specular);
        f.viewer = Some(options.viewer);
        f.two_sided = options.two_sided;
        f.tiled = tiled;
        f.uniform_lights = lights.len() as u64 <= crate::raw::UNIFORM_LIGHT_CAPACITY;
        f
    }

    /// These features, writing their colour as `mode` does (only that mode's encoding is
    /// compiled in).
    pub fn writing(self, mode: OutputMode) -> ShaderVariant {
        ShaderVariant { output: Some(mode), ..self }
    }

    /// These features for `draw`: no specular code when its material has no specular colour.
    pub fn for_draw(self, draw: &Draw) -> ShaderVariant {
        ShaderVariant { specular: self.specular && draw.material.specular() != glam::Vec3::ZERO, ..self }
    }

    /// The override constants of lighting.wgsl that give these features.
    pub fn constants(&self) -> Vec<(&'static str, f64)> {
        let b = |v: bool| if v { 1.0 } else { 0.0 };
        let specular_form = match self.specular_model {
            Some(Specular::Phong) => 0.0,
            Some(Specular::Blinn) => 1.0,
            None => 2.0,
        };
        let viewer_form = match self.viewer {
            Some(Viewer::Local) => 0.0,
            Some(Viewer::Infinite) => 1.0,
            None => 2.0,
        };
        // Past the last mode: the frame's `output_mode`.
        let output_form = self.output.map_or(4.0, |m| m as u32 as f64);
        vec![
            ("HAS_AMBIENT_KIND", b(self.ambient_kind)),
            ("HAS_DIRECTIONAL", b(self.directional)),
            ("HAS_POINT", b(self.point)),
            ("HAS_SPOT", b(self.spot)),
            ("HAS_NO_FALLOFF", b(self.no_falloff)),
            ("HAS_CLASSIC_FALLOFF", b(self.classic_falloff)),
            ("HAS_RANGE_FALLOFF", b(self.range_falloff)),
            ("HAS_CLASSIC_CONE", b(self.classic_cone)),
            ("HAS_SMOOTH_CONE", b(self.smooth_cone)),
            ("HAS_LIGHT_AMBIENT", b(self.light_ambient)),
            ("HAS_DIFFUSE", b(self.diffuse)),
            ("HAS_SPECULAR", b(self.specular)),
            ("SPECULAR_FORM", specular_form),
            ("VIEWER_FORM", viewer_form),
            ("MAY_TWO_SIDED", b(self.two_sided)),
            ("MAY_TILE", b(self.tiled)),
            ("UNIFORM_LIGHTS", b(self.uniform_lights)),
            ("OUTPUT_FORM", output_form),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use lighting_math::{Attenuation, Cone, Light};

    fn raw(l: Light) -> LightRaw {
        LightRaw::from_light(&l)
    }

    #[test]
    fn directional_only_frames_compile_no_positional_code() {
        let lights = [raw(Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0))];
        let f = ShaderVariant::of_frame(&lights, &LightingOptions::default(), false);
        assert!(f.directional && !f.point && !f.spot && !f.ambient_kind);
        assert!(!f.no_falloff && !f.classic_falloff && !f.range_falloff && !f.classic_cone && !f.smooth_cone);
    }

    #[test]
    fn each_kind_falloff_and_cone_is_seen() {
        let spot = Light::spot(Vec3::Y, Vec3::NEG_Y, Vec3::ONE, 1.0)
            .with_attenuation(Attenuation::Range { range: 4.0 })
            .with_cone(Cone::Smooth { inner_deg: 10.0, outer_deg: 20.0 });
        let point = Light::point(Vec3::ONE, Vec3::ONE, 1.0);
        let lights = [raw(point), raw(spot), raw(Light::ambient(Vec3::ONE, 0.1))];
        let f = ShaderVariant::of_frame(&lights, &LightingOptions::default(), false);
        assert!(f.point && f.spot && f.ambient_kind && !f.directional);
        assert!(f.range_falloff && f.no_falloff && !f.classic_falloff && f.smooth_cone && !f.classic_cone);
    }

    #[test]
    fn zero_colours_compile_no_terms() {
        let l = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0).with_colors(Vec3::ZERO, Vec3::ONE, Vec3::ZERO);
        let f = ShaderVariant::of_frame(&[raw(l)], &LightingOptions::default(), false);
        assert!(f.diffuse && !f.specular && !f.light_ambient);
        let dark = ShaderVariant::of_frame(&[raw(Light::ambient(Vec3::ZERO, 1.0))], &LightingOptions::default(), false);
        assert!(!dark.ambient_kind);
    }

    #[test]
    fn constants_name_every_override_once() {
        let wgsl = crate::shaders::LIGHTING_WGSL;
        let c = ShaderVariant::GENERIC.constants();
        for (name, _) in &c {
            assert!(wgsl.contains(&format!("override {name}:")), "{name} is not an override of lighting.wgsl");
        }
        assert_eq!(wgsl.matches("\noverride ").count(), c.len(), "an override of lighting.wgsl has no constant");
    }
}
