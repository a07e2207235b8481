//! Options of the reflection model shared by every light.

use glam::Vec3;

/// The specular reflection model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Specular {
    /// Phong: `s = max(R·E, 0)`, R the reflection of L about N.
    Phong,
    /// Blinn: `s = max(N·H, 0)`, H = normalize(L + E), the halfway vector.
    #[default]
    Blinn,
}

/// Where the viewer is, for the eye vector E.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Viewer {
    /// E points from the surface point to the eye position.
    #[default]
    Local,
    /// E is the camera's backward axis everywhere (the viewer is infinitely far away).
    Infinite,
}

/// Which terms go into the summed colour, so that a renderer can show any term alone.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TermSet {
    /// Include the ambient terms (global ambient and every light's `l_a ⊗ m_a`).
    pub ambient: bool,
    /// Include the diffuse terms.
    pub diffuse: bool,
    /// Include the specular terms.
    pub specular: bool,
    /// Include the emissive colour.
    pub emissive: bool,
}

impl TermSet {
    /// Every term: the full lighting equation.
    pub const ALL: TermSet = TermSet { ambient: true, diffuse: true, specular: true, emissive: true };
    /// The ambient terms only.
    pub const AMBIENT: TermSet = TermSet { ambient: true, diffuse: false, specular: false, emissive: false };
    /// The diffuse terms only.
    pub const DIFFUSE: TermSet = TermSet { ambient: false, diffuse: true, specular: false, emissive: false };
    /// The specular terms only.
    pub const SPECULAR: TermSet = TermSet { ambient: false, diffuse: false, specular: true, emissive: false };
    /// The emissive term only.
    pub const EMISSIVE: TermSet = TermSet { ambient: false, diffuse: false, specular: false, emissive: true };
    /// No term (every point black).
    pub const NONE: TermSet = TermSet { ambient: false, diffuse: false, specular: false, emissive: false };
    /// The terms' names, as the scene file (`[shading] terms`) and the command line
    /// (`--terms`) spell them.
    pub const NAMES: [&'static str; 4] = ["ambient", "diffuse", "specular", "emissive"];

    /// This set with the term named `name` (one of [`TermSet::NAMES`]) added; `None` for any
    /// other name.
    pub fn with_name(self, name: &str) -> Option<TermSet> {
        let mut t = self;
        match name {
            "ambient" => t.ambient = true,
            "diffuse" => t.diffuse = true,
            "specular" => t.specular = true,
            "emissive" => t.emissive = true,
            _ => return None,
        }
        Some(t)
    }

    /// The set of the terms named in `names`; `Err` with the first unknown name.
    ///
    /// ```
    /// use lighting_math::TermSet;
    /// assert_eq!(TermSet::from_names(["diffuse", "ambient"]), Ok(TermSet { specular: false, emissive: false, ..TermSet::ALL }));
    /// assert_eq!(TermSet::from_names(["glow"]), Err("glow"));
    /// ```
    pub fn from_names<'a>(names: impl IntoIterator<Item = &'a str>) -> Result<TermSet, &'a str> {
        names.into_iter().try_fold(TermSet::NONE, |t, n| t.with_name(n).ok_or(n))
    }
}

impl Default for TermSet {
    fn default() -> Self {
        TermSet::ALL
    }
}

/// The options of the reflection model, the same for every light and point of a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightingOptions {
    /// Phong or Blinn specular.
    pub specular: Specular,
    /// Local or infinite viewer.
    pub viewer: Viewer,
    /// When true, back faces are lit with the flipped normal; when false, with the normal as given.
    pub two_sided: bool,
    /// Added as `global_ambient ⊗ m_a` to every lit point (linear RGB).
    pub global_ambient: Vec3,
    /// Which terms make up the summed colour.
    pub terms: TermSet,
}

impl Default for LightingOptions {
    /// The scene-file defaults: Blinn, local viewer, one-sided, no global ambient, every term.
    fn default() -> Self {
        LightingOptions {
            specular: Specular::Blinn,
            viewer: Viewer::Local,
            two_sided: false,
            global_ambient: Vec3::ZERO,
            terms: TermSet::ALL,
        }
    }
}

/// The viewer of a frame: the eye's position and the camera's backward axis (unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Eye {
    /// The eye position, world space (used by [`Viewer::Local`]).
    pub position: Vec3,
    /// The camera's backward axis, pointing from the scene to the viewer (used by [`Viewer::Infinite`]).
    pub backward: Vec3,
}

impl Eye {
    /// The eye of a camera at `position` looking at `target`; when the two coincide the
    /// backward axis is +Z.
    pub fn looking_at(position: Vec3, target: Vec3) -> Eye {
        Eye { position, backward: (position - target).try_normalize().unwrap_or(Vec3::Z) }
    }
}
