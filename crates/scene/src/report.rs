//! What the lighting system gathered and skipped.

use hecs::Entity;
use lighting_math::{Light, LightKind};
use material::ShadingMode;
use std::fmt;

use crate::auto_shading::Estimate;

/// Lights counted by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LightCounts {
    /// Point lights.
    pub point: usize,
    /// Spot lights.
    pub spot: usize,
    /// Directional lights.
    pub directional: usize,
    /// Ambient lights.
    pub ambient: usize,
}

impl LightCounts {
    /// Counts `lights` by kind.
    pub fn of(lights: &[Light]) -> LightCounts {
        let mut c = LightCounts::default();
        for l in lights {
            match l.kind {
                LightKind::Point { .. } => c.point += 1,
                LightKind::Spot { .. } => c.spot += 1,
                LightKind::Directional { .. } => c.directional += 1,
                LightKind::Ambient => c.ambient += 1,
            }
        }
        c
    }

    /// The number of lights.
    pub fn total(&self) -> usize {
        self.point + self.spot + self.directional + self.ambient
    }
}

impl fmt::Display for LightCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} ({} point, {} spot, {} directional, {} ambient)",
            self.total(),
            self.point,
            self.spot,
            self.directional,
            self.ambient
        )
    }
}

/// Draws counted by the shading mode they are rendered with (after `auto` was resolved).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ShadingCounts {
    /// Flat draws.
    pub flat: usize,
    /// Gouraud draws.
    pub gouraud: usize,
    /// Phong draws.
    pub phong: usize,
}

impl ShadingCounts {
    /// Counts `modes`.
    pub fn of(modes: impl IntoIterator<Item = ShadingMode>) -> ShadingCounts {
        let mut c = ShadingCounts::default();
        for m in modes {
            match m {
                ShadingMode::Flat => c.flat += 1,
                ShadingMode::Gouraud => c.gouraud += 1,
                ShadingMode::Phong => c.phong += 1,
            }
        }
        c
    }
}

impl fmt::Display for ShadingCounts {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} flat, {} gouraud, {} phong", self.flat, self.gouraud, self.phong)
    }
}

/// What `auto` chose for one draw, and the estimate it chose from.
#[derive(Clone, Debug, PartialEq)]
pub struct AutoChoice {
    /// The entity drawn.
    pub entity: Entity,
    /// Its [`crate::Name`], or the entity id.
    pub name: String,
    /// The mode chosen.
    pub mode: ShadingMode,
    /// The bound it was chosen within (a fraction of full scale).
    pub max_error: f32,
    /// The estimated errors of flat and Gouraud.
    pub estimate: Estimate,
}

impl fmt::Display for AutoChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.estimate;
        write!(
            f,
            "{}: {} (estimated error flat {:.2}/255, gouraud {:.2}/255, bound {:.2}/255; triangles up to {:.1} px",
            self.name,
            self.mode.name(),
            e.flat * 255.0,
            e.gouraud * 255.0,
            self.max_error * 255.0,
            e.triangle_px
        )?;
        if let Some(h) = e.highlight_triangles {
            write!(f, "; highlight half-width {h:.1} triangles")?;
        }
        write!(f, ")")
    }
}

/// An entity the lighting system left out, and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Skipped {
    /// The entity.
    pub entity: Entity,
    /// Its [`crate::Name`], or the entity id.
    pub name: String,
    /// Why it was left out.
    pub reason: String,
}

/// What [`crate::gather_frame`] put into the frame and what it left out.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct GatherReport {
    /// The camera entity used (`None`: no camera in the world, the default camera was used).
    pub camera: Option<Entity>,
    /// Draws in the frame.
    pub draws: usize,
    /// Triangles in the frame.
    pub triangles: usize,
    /// Lights in the frame, by kind.
    pub lights: LightCounts,
    /// Draws in the frame by the mode they are shaded with (`auto` resolved).
    pub shading: ShadingCounts,
    /// What `auto` chose for each draw shaded `auto`, in the frame's draw order.
    pub auto: Vec<AutoChoice>,
    /// Draws outside the view frustum.
    pub culled_draws: Vec<Skipped>,
    /// Lights that light nothing: switched off (every colour zero), or whose range reaches no
    /// visible draw.
    pub dropped_lights: Vec<Skipped>,
    /// Meshes or lights that are unusable (invalid mesh, invalid light after transformation,
    /// entity on a parent cycle, empty mesh).
    pub invalid: Vec<Skipped>,
}

impl fmt::Display for GatherReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "draws: {}", self.draws)?;
        writeln!(f, "triangles: {}", self.triangles)?;
        writeln!(f, "lights: {}", self.lights)?;
        writeln!(f, "shading: {}", self.shading)?;
        if !self.auto.is_empty() {
            writeln!(f, "auto shading: {}", self.auto.len())?;
            for a in &self.auto {
                writeln!(f, "  {a}")?;
            }
        }
        writeln!(f, "culled draws: {}", self.culled_draws.len())?;
        for s in &self.culled_draws {
            writeln!(f, "  {}: {}", s.name, s.reason)?;
        }
        writeln!(f, "dropped lights: {}", self.dropped_lights.len())?;
        for s in &self.dropped_lights {
            writeln!(f, "  {}: {}", s.name, s.reason)?;
        }
        write!(f, "invalid: {}", self.invalid.len())?;
        for s in &self.invalid {
            write!(f, "\n  {}: {}", s.name, s.reason)?;
        }
        Ok(())
    }
}
