//! The lighting equation's result, term by term.

use crate::options::TermSet;
use glam::{DVec3, Vec3};

macro_rules! terms {
    ($name:ident, $v:ty, $doc:literal) => {
        #[doc = $doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct $name {
            /// `global_ambient ⊗ m_a + Σ att·spot·l_a ⊗ m_a`.
            pub ambient: $v,
            /// `Σ att·spot·max(N·L, 0)·l_d ⊗ m_d`.
            pub diffuse: $v,
            /// `Σ att·spot·[N·L > 0]·s^σ·l_s ⊗ m_s`.
            pub specular: $v,
            /// `m_e`.
            pub emissive: $v,
        }

        impl $name {
            /// The colour: the sum of all four terms, saturated at `f32::MAX` like each term.
            pub fn sum(&self) -> $v {
                self.sum_of(TermSet::ALL)
            }

            /// The sum of the terms in `set`, saturated at `f32::MAX`, as
            /// [`Lighting::shade_batch`](crate::Lighting::shade_batch) writes it.
            pub fn sum_of(&self, set: TermSet) -> $v {
                let pick = |on: bool, v: $v| if on { v } else { <$v>::ZERO };
                let s = pick(set.ambient, self.ambient)
                    + pick(set.diffuse, self.diffuse)
                    + pick(set.specular, self.specular)
                    + pick(set.emissive, self.emissive);
                s.min(<$v>::splat(f32::MAX as _))
            }
        }
    };
}

terms!(Terms, Vec3, "The four terms of the lighting equation at a point, in `f32`.");
terms!(TermsF64, DVec3, "The four terms of the lighting equation at a point, in `f64` (the reference).");
