//! The `f32` preparation of lights and the eye, as plain data: for backends that evaluate the
//! equation elsewhere (a GPU shader) and must start from exactly the values lighting-math's own
//! `f32` path uses (cosines and inverse ranges computed in `f64` and rounded, directions
//! normalised in `f64`, unusable lights turned off).

use crate::{Eye, Light};
use glam::Vec3;

/// A light as lighting-math's `f32` path evaluates it ([`Light::prepared`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedLight {
    /// Where the light is and how it falls off.
    pub geometry: PreparedGeometry,
    /// l_a (zero where the light is not usable).
    pub ambient: Vec3,
    /// l_d (zero where the light is not usable).
    pub diffuse: Vec3,
    /// l_s (zero where the light is not usable).
    pub specular: Vec3,
    /// Whether the light's geometry is usable: a zero or non-finite direction, or a non-finite
    /// position, lights nothing (the colours are zero, a direction is replaced by −Y).
    pub usable: bool,
}

/// The geometry of a [`PreparedLight`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PreparedGeometry {
    /// An ambient light.
    Ambient,
    /// A directional light.
    Directional {
        /// The unit direction *to* the light (−direction).
        to_light: Vec3,
    },
    /// A point light, or a spot light (with a cone).
    Positional {
        /// The position (as given).
        position: Vec3,
        /// The falloff.
        attenuation: PreparedAttenuation,
        /// Spot lights: the unit cone axis and the cone.
        spot: Option<(Vec3, PreparedCone)>,
    },
}

/// A prepared [`Attenuation`](crate::Attenuation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PreparedAttenuation {
    /// No falloff.
    None,
    /// k_c, k_l, k_q.
    Classic {
        /// k_c.
        kc: f32,
        /// k_l.
        kl: f32,
        /// k_q.
        kq: f32,
    },
    /// The range window.
    Range {
        /// 1/range, in `f64` rounded to `f32`.
        inv_range: f32,
    },
}

/// A prepared [`Cone`](crate::Cone).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PreparedCone {
    /// The classic cone.
    Classic {
        /// 1 − cos cutoff, as 2·sin²(θ/2) in `f64` (exactly 1 at 90°).
        one_minus_cos_cutoff: f32,
        /// The exponent (negative and NaN count as 0).
        exponent: f32,
    },
    /// The smooth cone.
    Smooth {
        /// cos outer (exactly 0 at 90°).
        cos_outer: f32,
        /// 1/max(cos inner − cos outer, 0.001), in `f64`.
        inv_span: f32,
    },
}

impl Light {
    /// The light as lighting-math's `f32` path prepares it.
    pub fn prepared(&self) -> PreparedLight {
        crate::equation::Prepared::<f32>::new(self).to_public()
    }
}

impl Eye {
    /// The camera's backward axis as lighting-math's `f32` path prepares it: normalised in
    /// `f64`, +Z where it is zero or not finite.
    pub fn prepared_backward(&self) -> Vec3 {
        let e = crate::equation::EyeT::<f32>::new(self);
        Vec3::new(e.backward.x, e.backward.y, e.backward.z)
    }
}
