//! The sections of a scene file → [`SceneFile`].

use glam::{Quat, Vec3};
use lighting_math::{Attenuation, Cone, Light, LightKind, LightingOptions, Specular, TermSet, Viewer};
use material::{Camera, Encoding, Material, Output, ShadingMode};

use crate::auto_shading::{DEFAULT_MAX_ERROR, ShadingChoice};
use std::path::{Path, PathBuf};

use super::fields::{Fields, Spans};
use crate::components::Transform;
use crate::error::{ErrorKind, LoadError, Location};
use crate::limits::Limits;
use toml::de::DeTable;

use material::MAX_IMAGE_PIXELS;
/// The largest image side a scene file may ask for.
pub use material::MAX_IMAGE_SIDE;

/// One `[[object]]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDesc {
    /// The glTF file, resolved relative to the scene file.
    pub mesh: PathBuf,
    /// Where `mesh` is given in the scene file (for errors about the file it names).
    pub mesh_at: Option<Location>,
    /// `world = T·R·S·node`.
    pub transform: Transform,
    /// The per-object shading mode (`auto` with `[shading].max_error`).
    pub shading: Option<ShadingChoice>,
    /// `[object.material]`: replaces every primitive's material.
    pub material: Option<Material>,
    /// `[object.material]`'s texture files, and whether it set `ambient`.
    pub textures: TextureFiles,
}

/// A texture file named in a scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureFile {
    /// The PNG or JPEG file, resolved relative to the scene file.
    pub path: PathBuf,
    /// Where it is given in the scene file (for errors about the file it names).
    pub at: Option<Location>,
}

/// The textures `[object.material]` sets on every primitive of its object (each replaces the
/// model's texture of that kind; the others keep the model's). All read texture-coordinate set
/// 0 with the default sampler, untransformed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TextureFiles {
    /// `diffuse_texture`: the base colour texture (sRGB), scaling m_d (and m_a unless
    /// `ambient` is set).
    pub diffuse: Option<TextureFile>,
    /// `emissive_texture` (sRGB): scales m_e.
    pub emissive: Option<TextureFile>,
    /// `normal_texture` (linear): a tangent-space normal map, scale 1.
    pub normal: Option<TextureFile>,
    /// `ambient` was given: m_a stays as set, no base texture scales it (the model's included).
    pub ambient_set: bool,
}

impl TextureFiles {
    /// True when the object's textures are left as the model has them.
    pub fn is_empty(&self) -> bool {
        self.diffuse.is_none() && self.emissive.is_none() && self.normal.is_none() && !self.ambient_set
    }
}

/// A parsed, validated scene file.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFile {
    /// `[camera]`, if present.
    pub camera: Option<Camera>,
    /// `[output]`.
    pub output: Output,
    /// `[shading]` specular, viewer, two_sided, global_ambient.
    pub lighting: LightingOptions,
    /// `[shading].cull_back_faces`.
    pub cull_back_faces: bool,
    /// `[shading].mode` (`auto` with `[shading].max_error`).
    pub shading: ShadingChoice,
    /// `[[light]]`, in world space.
    pub lights: Vec<Light>,
    /// `[[object]]`.
    pub objects: Vec<ObjectDesc>,
}

/// The shading modes by name; `auto`'s bound is filled in from `[shading].max_error`.
const SHADING_MODES: &[(&str, ShadingChoice)] = &[
    ("flat", ShadingChoice::Fixed(ShadingMode::Flat)),
    ("gouraud", ShadingChoice::Fixed(ShadingMode::Gouraud)),
    ("phong", ShadingChoice::Fixed(ShadingMode::Phong)),
    ("auto", ShadingChoice::AUTO),
];

/// `auto` with the bound `max_error`; a fixed mode as it is.
fn with_bound(choice: ShadingChoice, max_error: f32) -> ShadingChoice {
    match choice {
        ShadingChoice::Auto { .. } => ShadingChoice::Auto { max_error },
        fixed => fixed,
    }
}

/// Parses scene-file text; `file` names it in errors and anchors relative mesh paths. Within
/// the default [`Limits`].
pub fn parse_scene(text: &str, file: &Path) -> Result<SceneFile, LoadError> {
    parse_scene_with(text, file, &Limits::default())
}

/// [`parse_scene`] within `limits` (the output size and the number of lights).
pub fn parse_scene_with(text: &str, file: &Path, limits: &Limits) -> Result<SceneFile, LoadError> {
    let syntax = |e: toml::de::Error| {
        let at = e.span().map(|s| Location::of_offset(text, s.start));
        LoadError::new(file, ErrorKind::Syntax, "", format!("invalid TOML: {}", e.message().trim_end())).at(at)
    };
    let table: toml::Table = text.parse().map_err(syntax)?;
    let spanned = DeTable::parse(text).map_err(syntax)?;
    let spans = Spans { text, table: Some(spanned.get_ref()), span: None };
    let mut root = Fields::new(&table, spans, "", file);
    let camera = match root.table("camera")? {
        Some(t) => Some(camera(t)?),
        None => None,
    };
    let output = match root.table("output")? {
        Some(t) => output(t, limits)?,
        None => Output::default(),
    };
    let (lighting, cull_back_faces, shading, max_error) = match root.table("shading")? {
        Some(t) => shading(t)?,
        None => (LightingOptions::default(), false, ShadingChoice::default(), DEFAULT_MAX_ERROR),
    };
    let light_tables = root.tables("light")?;
    if let Err(r) = Limits::check("lights", "lights", light_tables.len() as u64, limits.lights) {
        return Err(LoadError::new(file, ErrorKind::Limit, "light", r).at(root.location("light")));
    }
    let lights = light_tables.into_iter().map(light).collect::<Result<Vec<_>, _>>()?;
    let dir = file.parent().unwrap_or(Path::new(""));
    let objects =
        root.tables("object")?.into_iter().map(|t| object(t, dir, max_error)).collect::<Result<Vec<_>, _>>()?;
    root.finish()?;
    Ok(SceneFile { camera, output, lighting, cull_back_faces, shading, lights, objects })
}

fn camera(mut t: Fields) -> Result<Camera, LoadError> {
    let eye = t.vec3("eye")?.ok_or_else(|| t.error("eye", "required field is missing"))?;
    let target = t.vec3("target")?.unwrap_or(Vec3::ZERO);
    let up = t.vec3("up")?.unwrap_or(Vec3::Y);
    let fov_y_deg = t.f32("fov_y_deg")?.unwrap_or(45.0);
    let near = t.f32("near")?.unwrap_or(0.1);
    let far = t.f32("far")?.unwrap_or(100.0);
    if eye == target {
        return Err(t.error("target", "equals eye: the view direction is undefined"));
    }
    if up == Vec3::ZERO {
        return Err(t.error("up", "is the zero vector"));
    }
    if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
        return Err(t.error("fov_y_deg", format!("{fov_y_deg} is not in (0, 180)")));
    }
    if near <= 0.0 {
        return Err(t.error("near", format!("{near} must be > 0")));
    }
    if far <= near {
        return Err(t.error("far", format!("{far} must be greater than near ({near})")));
    }
    t.finish()?;
    Ok(Camera { eye, target, up, fov_y_deg, near, far })
}

fn output(mut t: Fields, limits: &Limits) -> Result<Output, LoadError> {
    let side = limits.image_side.min(MAX_IMAGE_SIDE);
    let width = t.uint("width", side)?.unwrap_or(640);
    let height = t.uint("height", side)?.unwrap_or(480);
    for (k, v) in [("width", width), ("height", height)] {
        if v == 0 {
            return Err(t.error(k, "must be at least 1"));
        }
    }
    let pixels = width as u64 * height as u64;
    if let Err(r) = Limits::check("image_pixels", "pixels", pixels, limits.image_pixels.min(MAX_IMAGE_PIXELS)) {
        return Err(LoadError { kind: ErrorKind::Limit, ..t.error("height", r) });
    }
    let background = t.color("background")?.unwrap_or(Vec3::ZERO);
    let encoding = t.choice("encoding", &[("srgb", Encoding::Srgb), ("linear", Encoding::Linear)])?.unwrap_or_default();
    t.finish()?;
    Ok(Output { width, height, background, encoding, extras: Default::default() })
}

fn shading(mut t: Fields) -> Result<(LightingOptions, bool, ShadingChoice, f32), LoadError> {
    let max_error = t.f32("max_error")?.unwrap_or(DEFAULT_MAX_ERROR);
    if !(max_error > 0.0 && max_error <= 1.0) {
        return Err(t.error(
            "max_error",
            format!("{max_error} is not in (0, 1] (a fraction of full scale: 1/255 ≈ 0.0039 is one 8-bit step)"),
        ));
    }
    let mode = with_bound(t.choice("mode", SHADING_MODES)?.unwrap_or_default(), max_error);
    let specular = t.choice("specular", &[("phong", Specular::Phong), ("blinn", Specular::Blinn)])?.unwrap_or_default();
    let viewer = t.choice("viewer", &[("local", Viewer::Local), ("infinite", Viewer::Infinite)])?.unwrap_or_default();
    let two_sided = t.bool("two_sided")?.unwrap_or(false);
    let cull = t.bool("cull_back_faces")?.unwrap_or(false);
    let global_ambient = t.color("global_ambient")?.unwrap_or(Vec3::ZERO);
    let terms = match t.strings("terms")? {
        None => TermSet::ALL,
        Some(names) => TermSet::from_names(names).map_err(|n| {
            let known: Vec<String> = TermSet::NAMES.iter().map(|k| format!("\"{k}\"")).collect();
            t.error("terms", format!("\"{n}\" is not one of {}", known.join(", ")))
        })?,
    };
    t.finish()?;
    let opts = LightingOptions { specular, viewer, two_sided, global_ambient, terms };
    Ok((opts, cull, mode, max_error))
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Point,
    Spot,
    Directional,
    Ambient,
}

fn not_for(t: &Fields, keys: &[&str], kind: &str) -> Result<(), LoadError> {
    match keys.iter().find(|k| t.has(k)) {
        Some(k) => Err(t.error(k, format!("does not apply to {kind} lights"))),
        None => Ok(()),
    }
}

fn light(mut t: Fields) -> Result<Light, LoadError> {
    let kinds =
        [("point", Kind::Point), ("spot", Kind::Spot), ("directional", Kind::Directional), ("ambient", Kind::Ambient)];
    let kind = t.choice("type", &kinds)?.ok_or_else(|| t.error("type", "required field is missing"))?;
    let kind_name = kinds.iter().find(|k| k.1 == kind).map_or("", |k| k.0);
    let positional = matches!(kind, Kind::Point | Kind::Spot);
    if !positional {
        not_for(&t, &["position", "attenuation", "range"], kind_name)?;
    }
    if kind != Kind::Spot {
        not_for(&t, &["cutoff_deg", "exponent", "inner_deg", "outer_deg"], kind_name)?;
    }
    if matches!(kind, Kind::Point | Kind::Ambient) {
        not_for(&t, &["direction"], kind_name)?;
    }
    let geometry = light_geometry(&mut t, kind)?;
    let color = t.color("color")?.unwrap_or(Vec3::ONE);
    let intensity = t.f32("intensity")?.unwrap_or(1.0);
    if intensity < 0.0 {
        return Err(t.error("intensity", format!("{intensity} must be ≥ 0")));
    }
    let c = color * intensity;
    let (sa, sds) = if kind == Kind::Ambient { (c, Vec3::ZERO) } else { (Vec3::ZERO, c) };
    let ambient = t.color("ambient")?.unwrap_or(sa);
    let diffuse = t.color("diffuse")?.unwrap_or(sds);
    let specular = t.color("specular")?.unwrap_or(sds);
    let light = Light { kind: geometry, ambient, diffuse, specular };
    light.validate().map_err(|e| t.error(e.field, e.reason))?;
    t.finish()?;
    Ok(light)
}

fn light_geometry(t: &mut Fields, kind: Kind) -> Result<LightKind, LoadError> {
    let direction = match t.vec3("direction")? {
        Some(d) => d.try_normalize().ok_or_else(|| t.error("direction", "is the zero vector"))?,
        None => Vec3::NEG_Y,
    };
    Ok(match kind {
        Kind::Ambient => LightKind::Ambient,
        Kind::Directional => LightKind::Directional { direction },
        Kind::Point | Kind::Spot => {
            let position = t.vec3("position")?.ok_or_else(|| t.error("position", "required field is missing"))?;
            let attenuation = attenuation(t)?;
            if kind == Kind::Point {
                LightKind::Point { position, attenuation }
            } else {
                LightKind::Spot { position, direction, attenuation, cone: cone(t)? }
            }
        }
    })
}

fn attenuation(t: &mut Fields) -> Result<Attenuation, LoadError> {
    if t.has("range") && t.has("attenuation") {
        return Err(t.error("range", "`range` and `attenuation` are exclusive; give one"));
    }
    if let Some(range) = t.f32("range")? {
        if range <= 0.0 {
            return Err(t.error("range", format!("{range} must be > 0")));
        }
        return Ok(Attenuation::Range { range });
    }
    let [constant, linear, quadratic] = t.array::<3>("attenuation")?.unwrap_or([1.0, 0.0, 0.0]);
    Ok(Attenuation::Classic { constant, linear, quadratic })
}

fn cone(t: &mut Fields) -> Result<Cone, LoadError> {
    let classic = ["cutoff_deg", "exponent"].into_iter().find(|k| t.has(k));
    let smooth = ["inner_deg", "outer_deg"].into_iter().find(|k| t.has(k));
    if let (Some(c), Some(s)) = (classic, smooth) {
        return Err(t.error(s, format!("the smooth cone (inner_deg/outer_deg) cannot be mixed with the classic `{c}`")));
    }
    if smooth.is_some() {
        let inner_deg = t.f32("inner_deg")?.unwrap_or(0.0);
        let outer_deg = t.f32("outer_deg")?.unwrap_or(45.0);
        return Ok(Cone::Smooth { inner_deg, outer_deg });
    }
    let cutoff_deg = t.f32("cutoff_deg")?.unwrap_or(45.0);
    let exponent = t.f32("exponent")?.unwrap_or(0.0);
    Ok(Cone::Classic { cutoff_deg, exponent })
}

fn object(mut t: Fields, dir: &Path, max_error: f32) -> Result<ObjectDesc, LoadError> {
    let mesh = t.string("mesh")?.ok_or_else(|| t.error("mesh", "required field is missing"))?;
    if mesh.is_empty() {
        return Err(t.error("mesh", "is empty"));
    }
    let mesh = dir.join(mesh);
    let mesh_at = t.location("mesh");
    let translation = t.dvec3("translation")?.unwrap_or_default();
    let rotation = rotation(&mut t)?;
    let scale = t.number_or_vec3("scale")?.unwrap_or(Vec3::ONE);
    if scale.abs().min_element() == 0.0 {
        return Err(t.error("scale", format!("{scale} has a zero component")));
    }
    let shading = t.choice("shading", SHADING_MODES)?.map(|c| with_bound(c, max_error));
    let (material, textures) = match t.table("material")? {
        Some(m) => {
            let (m, tex) = material(m, dir)?;
            (Some(m), tex)
        }
        None => (None, TextureFiles::default()),
    };
    t.finish()?;
    let transform = Transform { translation, rotation, scale };
    Ok(ObjectDesc { mesh, mesh_at, transform, shading, material, textures })
}

/// `rotation` (unit quaternion) or `rotation_deg` (R = Rz·Ry·Rx), exclusive.
fn rotation(t: &mut Fields) -> Result<Quat, LoadError> {
    if t.has("rotation") && t.has("rotation_deg") {
        return Err(t.error("rotation_deg", "`rotation` and `rotation_deg` are exclusive; give one"));
    }
    if let Some(q) = t.array::<4>("rotation")? {
        let q = Quat::from_array(q);
        if (q.length() - 1.0).abs() > 1e-3 {
            return Err(t.error("rotation", format!("{q} is not a unit quaternion (length {})", q.length())));
        }
        return Ok(q.normalize());
    }
    let [x, y, z] = t.array::<3>("rotation_deg")?.unwrap_or([0.0; 3]);
    Ok(euler_deg(x, y, z))
}

/// The rotation by `x`, then `y`, then `z` degrees about the world axes: `R = Rz·Ry·Rx`.
pub fn euler_deg(x: f32, y: f32, z: f32) -> Quat {
    Quat::from_rotation_z(z.to_radians())
        * Quat::from_rotation_y(y.to_radians())
        * Quat::from_rotation_x(x.to_radians())
}

/// A texture file field: a non-empty path, relative to the scene file's folder `dir`.
fn texture_file<'a>(t: &mut Fields<'a>, key: &'a str, dir: &Path) -> Result<Option<TextureFile>, LoadError> {
    let Some(p) = t.string(key)? else { return Ok(None) };
    if p.is_empty() {
        return Err(t.error(key, "is empty"));
    }
    Ok(Some(TextureFile { path: dir.join(p), at: t.location(key) }))
}

fn material(mut t: Fields, dir: &Path) -> Result<(Material, TextureFiles), LoadError> {
    let preset = match t.string("preset")? {
        Some(name) => Some(Material::preset(name).ok_or_else(|| {
            let names: Vec<&str> = material::preset_names().collect();
            t.error("preset", format!("\"{name}\" is not a preset; known: {}", names.join(", ")))
        })?),
        None => None,
    };
    let diffuse = t.color("diffuse")?;
    let ambient = t.color("ambient")?;
    let specular = t.color("specular")?;
    let emissive = t.color("emissive")?;
    let shininess = t.f32("shininess")?;
    if let Some(s) = shininess
        && s < 0.0
    {
        return Err(t.error("shininess", format!("{s} must be ≥ 0")));
    }
    let base = preset.unwrap_or_default();
    let d = diffuse.unwrap_or(base.diffuse());
    // Without a preset, ambient defaults to the diffuse colour, given or not.
    let a = ambient.unwrap_or(if preset.is_some() { base.ambient() } else { d });
    let m = Material::new(
        a,
        d,
        specular.unwrap_or(base.specular()),
        emissive.unwrap_or(base.emissive()),
        shininess.unwrap_or(base.shininess()),
    )
    .map_err(|e| t.error(e.field, e.reason))?;
    let textures = TextureFiles {
        diffuse: texture_file(&mut t, "diffuse_texture", dir)?,
        emissive: texture_file(&mut t, "emissive_texture", dir)?,
        normal: texture_file(&mut t, "normal_texture", dir)?,
        ambient_set: ambient.is_some(),
    };
    t.finish()?;
    Ok((m, textures))
}
