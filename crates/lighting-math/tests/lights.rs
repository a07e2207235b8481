//! Lights: validation (each error names its field), the attenuation formulas and both cone
//! forms, against values computed by hand.

use glam::{DVec3, Vec3};
use lighting_math::{Attenuation, Cone, Eye, Light, LightKind, Lighting, LightingOptions, Surface};

/// A surface that reflects diffuse light only, with m_d = 1: the diffuse term is att·spot·N·L·l_d.
fn white() -> Surface {
    Surface { ambient: Vec3::ZERO, diffuse: Vec3::ONE, specular: Vec3::ZERO, emissive: Vec3::ZERO, shininess: 1.0 }
}

/// The diffuse term at a point `d` below `light` (which sits at the origin) facing it head on
/// (N·L = 1), in f32 and f64.
fn head_on(light: Light, point: Vec3) -> (f32, f64) {
    let lighting = Lighting::new(&[light], LightingOptions::default(), Eye::looking_at(Vec3::Z, Vec3::ZERO));
    let normal = if point == Vec3::ZERO { Vec3::Y } else { -point };
    let f = lighting.shade(point, normal, false, &white()).diffuse.x;
    let r = lighting.shade_f64(point.as_dvec3(), normal.as_dvec3(), false, &white()).diffuse.x;
    (f, r)
}

fn assert_value(light: Light, point: Vec3, want: f64) {
    let (f, r) = head_on(light, point);
    // The f32 point is the f64 angle rounded: a relative error of ~1e-8 before any arithmetic.
    assert!((r - want).abs() <= 1e-7 * want.max(1.0), "{light:?} at {point}: f64 {r}, want {want}");
    assert!((f as f64 - want).abs() <= 1e-6 * want.max(1.0), "{light:?} at {point}: f32 {f}, want {want}");
}

#[test]
fn attenuation_formulas() {
    let p = |d: f32| Vec3::new(0.0, -d, 0.0);
    let light = Light::point(Vec3::ZERO, Vec3::ONE, 1.0);
    // None: 1 at any distance.
    for d in [1e-3, 1.0, 1e4] {
        assert_value(light, p(d), 1.0);
    }
    // Classic 1/(k_c + k_l·d + k_q·d²): (1, 0.5, 0.25) at d = 2 gives 1/3.
    let classic = light.with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.5, quadratic: 0.25 });
    assert_value(classic, p(2.0), 1.0 / 3.0);
    assert_value(classic, p(0.0), 1.0);
    let linear = light.with_attenuation(Attenuation::Classic { constant: 0.0, linear: 2.0, quadratic: 0.0 });
    assert_value(linear, p(4.0), 1.0 / 8.0);
    // Range r = 4: clamp(1 − (d/r)⁴, 0, 1)/d², the window not squared.
    let range = light.with_attenuation(Attenuation::Range { range: 4.0 });
    assert_value(range, p(2.0), 0.234375); // (1 − 1/16)/4; a squared window would give 0.2197
    assert_value(range, p(0.5), 3.9990234375); // (1 − 1/4096)/0.25
    assert_value(range, p(3.0), 0.0759548611111111); // (1 − (3/4)⁴)/9
    assert_value(range, p(4.0), 0.0);
    assert_value(range, p(40.0), 0.0);
    // d = 0: the denominator clamps at 1e-30.
    assert_value(range, p(0.0), 1e30);
    assert_eq!(range.range(), Some(4.0));
    assert_eq!(classic.range(), None);
}

/// A spot at the origin pointing down; the point at angle `deg` from the axis, 5 units away.
fn at_angle(deg: f64) -> Vec3 {
    let t = deg.to_radians();
    (DVec3::new(t.sin(), -t.cos(), 0.0) * 5.0).as_vec3()
}

#[test]
fn classic_cone() {
    let spot = |cutoff_deg: f32, exponent: f32| {
        Light::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, 1.0).with_cone(Cone::Classic { cutoff_deg, exponent })
    };
    assert_value(spot(30.0, 2.0), at_angle(0.0), 1.0);
    assert_value(spot(30.0, 2.0), at_angle(20.0), 0.8830222215594891); // cos² 20°
    assert_value(spot(30.0, 2.0), at_angle(31.0), 0.0);
    assert_value(spot(30.0, 0.0), at_angle(29.0), 1.0); // exponent 0: a hard-edged disc
    assert_value(spot(90.0, 0.5), at_angle(60.0), std::f64::consts::FRAC_1_SQRT_2); // cos(60°)^0.5
    assert_value(spot(90.0, 0.0), at_angle(89.0), 1.0);
    assert_value(spot(0.0, 3.0), at_angle(0.0), 1.0); // cutoff 0: the axis itself only
    assert_value(spot(0.0, 3.0), at_angle(0.01), 0.0);
    // Behind the light, nothing, even with cutoff 90.
    assert_value(spot(90.0, 0.0), Vec3::new(0.0, 5.0, 0.0), 0.0);
    assert_eq!(Cone::default(), Cone::Classic { cutoff_deg: 45.0, exponent: 0.0 });
}

#[test]
fn smooth_cone() {
    let spot = |inner_deg: f32, outer_deg: f32| {
        Light::spot(Vec3::ZERO, Vec3::NEG_Y, Vec3::ONE, 1.0).with_cone(Cone::Smooth { inner_deg, outer_deg })
    };
    // t = (cos θ − cos outer)/(cos inner − cos outer), spot = t².
    assert_value(spot(10.0, 40.0), at_angle(5.0), 1.0);
    assert_value(spot(10.0, 40.0), at_angle(25.0), 0.4110923598606763);
    assert_value(spot(10.0, 40.0), at_angle(39.0), 0.0025752286185999943);
    assert_value(spot(10.0, 40.0), at_angle(41.0), 0.0);
    // inner == outer: the span is clamped at 0.001 in cos θ, a steep but continuous edge.
    let edge = 20f64.to_radians().cos();
    let theta = (edge + 0.0005).acos().to_degrees();
    let (_, r) = head_on(spot(20.0, 20.0), at_angle(theta));
    assert!((r - 0.25).abs() < 1e-6, "halfway up the 0.001 ramp: t = 0.5, spot = {r}");
}

#[test]
fn directional_and_ambient_lights() {
    let sun = Light::directional(Vec3::new(0.0, -2.0, 0.0), Vec3::ONE, 0.5);
    assert_eq!(sun.kind, LightKind::Directional { direction: Vec3::NEG_Y });
    assert_value(sun, Vec3::new(0.0, -1e6, 0.0), 0.5);
    let amb = Light::ambient(Vec3::new(1.0, 0.5, 0.25), 2.0);
    assert_eq!((amb.ambient, amb.diffuse, amb.specular), (Vec3::new(2.0, 1.0, 0.5), Vec3::ZERO, Vec3::ZERO));
    // The shorthand: diffuse = specular = colour·intensity, ambient = 0.
    let p = Light::point(Vec3::ONE, Vec3::new(1.0, 0.5, 0.0), 3.0);
    assert_eq!((p.ambient, p.diffuse, p.specular), (Vec3::ZERO, Vec3::new(3.0, 1.5, 0.0), Vec3::new(3.0, 1.5, 0.0)));
    // An ambient light is never attenuated and has no diffuse or specular part.
    let lighting = Lighting::new(
        &[amb.with_colors(Vec3::ONE, Vec3::ONE, Vec3::ONE)],
        LightingOptions::default(),
        Eye::looking_at(Vec3::Z, Vec3::ZERO),
    );
    let s = Surface { specular: Vec3::ONE, ..Surface::default() };
    let t = lighting.shade(Vec3::splat(1e5), Vec3::Y, false, &s);
    assert_eq!((t.ambient, t.diffuse, t.specular), (Vec3::splat(0.8), Vec3::ZERO, Vec3::ZERO));
}

fn field(l: Light) -> &'static str {
    match l.validate() {
        Err(e) => {
            assert!(e.to_string().starts_with(e.field), "{e}");
            e.field
        }
        Ok(()) => "ok",
    }
}

#[test]
fn validate_names_the_field() {
    let p = Light::point(Vec3::ONE, Vec3::ONE, 1.0);
    let s = Light::spot(Vec3::ONE, Vec3::NEG_Y, Vec3::ONE, 1.0);
    let nan = f32::NAN;
    assert_eq!(field(p), "ok");
    assert_eq!(field(s), "ok");
    assert_eq!(field(Light::ambient(Vec3::ONE, 0.2)), "ok");
    assert_eq!(field(Light::directional(Vec3::new(1.0, -1.0, 0.0), Vec3::ONE, 1.0)), "ok");
    assert_eq!(field(p.with_colors(Vec3::new(-0.1, 0.0, 0.0), Vec3::ONE, Vec3::ONE)), "ambient");
    assert_eq!(field(p.with_colors(Vec3::ZERO, Vec3::new(0.0, nan, 0.0), Vec3::ONE)), "diffuse");
    assert_eq!(field(p.with_colors(Vec3::ZERO, Vec3::ONE, Vec3::splat(f32::INFINITY))), "specular");
    assert_eq!(field(Light::point(Vec3::new(nan, 0.0, 0.0), Vec3::ONE, 1.0)), "position");
    assert_eq!(field(Light::spot(Vec3::ONE, Vec3::ZERO, Vec3::ONE, 1.0)), "direction");
    assert_eq!(field(Light::directional(Vec3::ZERO, Vec3::ONE, 1.0)), "direction");
    let mut unnormalised = s;
    if let LightKind::Spot { direction, .. } = &mut unnormalised.kind {
        *direction = Vec3::new(0.0, -2.0, 0.0);
    }
    assert_eq!(field(unnormalised), "direction");
    let classic =
        |c: f32, l: f32, q: f32| p.with_attenuation(Attenuation::Classic { constant: c, linear: l, quadratic: q });
    assert_eq!(field(classic(1.0, 0.0, 0.0)), "ok");
    assert_eq!(field(classic(0.0, 0.0, 1.0)), "ok");
    assert_eq!(field(classic(0.0, 0.0, 0.0)), "attenuation");
    assert_eq!(field(classic(1.0, -0.1, 0.0)), "attenuation");
    assert_eq!(field(classic(1.0, 0.0, nan)), "attenuation");
    for r in [0.0, -1.0, f32::INFINITY, nan] {
        assert_eq!(field(p.with_attenuation(Attenuation::Range { range: r })), "range", "range {r}");
    }
    assert_eq!(field(s.with_attenuation(Attenuation::Range { range: 3.0 })), "ok");
    let classic_cone = |c: f32, e: f32| s.with_cone(Cone::Classic { cutoff_deg: c, exponent: e });
    assert_eq!(field(classic_cone(0.0, 0.0)), "ok");
    assert_eq!(field(classic_cone(90.0, 128.0)), "ok");
    for c in [-1.0, 90.5, nan] {
        assert_eq!(field(classic_cone(c, 1.0)), "cutoff_deg", "cutoff {c}");
    }
    for e in [-1.0, nan, f32::INFINITY] {
        assert_eq!(field(classic_cone(30.0, e)), "exponent", "exponent {e}");
    }
    let smooth = |i: f32, o: f32| s.with_cone(Cone::Smooth { inner_deg: i, outer_deg: o });
    assert_eq!(field(smooth(0.0, 0.0)), "ok");
    assert_eq!(field(smooth(30.0, 30.0)), "ok");
    assert_eq!(field(smooth(0.0, 90.0)), "ok");
    assert_eq!(field(smooth(40.0, 30.0)), "inner_deg");
    assert_eq!(field(smooth(-5.0, 30.0)), "inner_deg");
    assert_eq!(field(smooth(10.0, 91.0)), "outer_deg");
    // Cones and attenuation are ignored where they do not apply.
    let sun = Light::directional(Vec3::NEG_Y, Vec3::ONE, 1.0);
    assert_eq!(sun.with_attenuation(Attenuation::Range { range: -1.0 }), sun);
    assert_eq!(p.with_cone(Cone::Smooth { inner_deg: 1.0, outer_deg: 2.0 }), p);
}
