//! The textured lighting split of Gouraud and flat shading: the part of the lit colour a base
//! texture scales, and the rest (see the `texturing` module's documentation).

use glam::{DVec3, Vec3};
use lighting_math::{Surface, TermSet, TermsF64};

/// The untextured material split for Gouraud and flat shading: `(scaled, rest)`, the part the
/// base texture multiplies (m_d, and m_a when `ambient`) and the rest (m_s, and m_a otherwise);
/// neither emits. Each term of the equation is linear in its material colour, so lighting the
/// two surfaces gives exactly the terms of the split.
pub(crate) fn split_surfaces(s: &Surface, ambient: bool) -> (Surface, Surface) {
    let z = Vec3::ZERO;
    let scaled = Surface { ambient: if ambient { s.ambient } else { z }, specular: z, emissive: z, ..*s };
    let rest = Surface { ambient: if ambient { z } else { s.ambient }, diffuse: z, emissive: z, ..*s };
    (scaled, rest)
}

/// The reference's split of the terms of one point (see [`split_surfaces`]), in `set`.
pub(crate) fn split_terms(t: &TermsF64, set: TermSet, ambient: bool) -> (DVec3, DVec3) {
    let pick = |on: bool, v: DVec3| if on { v } else { DVec3::ZERO };
    let scaled = pick(set.diffuse, t.diffuse) + pick(set.ambient && ambient, t.ambient);
    let rest = pick(set.specular, t.specular) + pick(set.ambient && !ambient, t.ambient);
    (scaled, rest)
}
