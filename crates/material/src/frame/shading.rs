//! How a draw is shaded.

/// How a draw is shaded: what is interpolated across its triangles.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ShadingMode {
    /// One colour per triangle: lit with its face normal at its centroid.
    Flat,
    /// Lit per vertex; colours interpolated perspective-correctly.
    Gouraud,
    /// Positions and normals interpolated perspective-correctly, normal renormalised, lit per pixel.
    #[default]
    Phong,
}

impl ShadingMode {
    /// Parses `flat`, `gouraud` or `phong`.
    pub fn parse(s: &str) -> Option<ShadingMode> {
        match s {
            "flat" => Some(ShadingMode::Flat),
            "gouraud" => Some(ShadingMode::Gouraud),
            "phong" => Some(ShadingMode::Phong),
            _ => None,
        }
    }
    /// The mode's name as the scene file spells it.
    pub fn name(self) -> &'static str {
        match self {
            ShadingMode::Flat => "flat",
            ShadingMode::Gouraud => "gouraud",
            ShadingMode::Phong => "phong",
        }
    }
}
