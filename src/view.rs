//! `kappa view`: a scene or glTF model live in a window, on either backend.

use crate::args::Options;
use kappa::lighting_math::{Specular, TermSet, Viewer};
use kappa::material::{Material, ShadingMode};
use kappa::scene::hecs::Entity;
use kappa::scene::{LightSource, Scene, ShadingChoice};
use kappa::window::{Control, Input, Key, WindowOptions};
use kappa::{BackendChoice, Error, Orbit};
use std::path::PathBuf;

/// The viewer's keys, printed by `h`.
pub const KEYS: &str = "kappa view keys:
  mouse      left drag: orbit; right or middle drag: pan; wheel: zoom
  m          shading mode: flat, gouraud, phong, auto
  b          specular: phong (R·E)^σ or blinn (N·H)^σ
  v          viewer: local or infinite
  t          terms: all, ambient alone, diffuse alone, specular alone, emissive alone
  1-9        light 1-9 on or off; 0: every light on
  = or ]     shininess σ up (×1.25); - or [: down
  g          switch the backend (cpu, wgpu)
  r          reset the camera
  h          this help
  Esc        quit";

const TERMS: [(&str, TermSet); 5] = [
    ("all", TermSet::ALL),
    ("ambient", TermSet::AMBIENT),
    ("diffuse", TermSet::DIFFUSE),
    ("specular", TermSet::SPECULAR),
    ("emissive", TermSet::EMISSIVE),
];

/// The viewer's state between frames.
struct State {
    home: Orbit,
    orbit: Orbit,
    /// Every light, as loaded, and whether it is on.
    lights: Vec<(Entity, LightSource, bool)>,
    /// Every material, as loaded.
    materials: Vec<(Entity, Material)>,
    sigma_scale: f32,
    terms: usize,
}

impl State {
    fn new(scene: &mut Scene) -> State {
        let (camera, _) = scene.camera();
        let orbit = Orbit::from_camera(&camera);
        let mut lights: Vec<_> =
            scene.world.query::<(Entity, &LightSource)>().iter().map(|(e, l)| (e, *l, true)).collect();
        lights.sort_by_key(|l| l.0.id());
        let materials = scene.world.query::<(Entity, &Material)>().iter().map(|(e, m)| (e, *m)).collect();
        let terms = TERMS.iter().position(|t| t.1 == scene.settings.lighting.terms).unwrap_or(0);
        scene.set_camera(orbit.camera());
        State { home: orbit, orbit, lights, materials, sigma_scale: 1.0, terms }
    }

    fn update(&mut self, scene: &mut Scene, input: &Input) -> Control {
        let mut control = Control::Continue;
        for &key in input.pressed_keys() {
            match key {
                Key::Char('h') => println!("{KEYS}"),
                Key::Char('m') => {
                    let next = match scene.settings.shading {
                        ShadingChoice::Fixed(ShadingMode::Flat) => ShadingMode::Gouraud.into(),
                        ShadingChoice::Fixed(ShadingMode::Gouraud) => ShadingMode::Phong.into(),
                        ShadingChoice::Fixed(ShadingMode::Phong) => ShadingChoice::AUTO,
                        ShadingChoice::Auto { .. } => ShadingMode::Flat.into(),
                    };
                    scene.force_shading(next);
                    eprintln!("shading: {}", next.name());
                }
                Key::Char('b') => {
                    let l = &mut scene.settings.lighting;
                    l.specular = if l.specular == Specular::Phong { Specular::Blinn } else { Specular::Phong };
                    eprintln!("specular: {:?}", l.specular);
                }
                Key::Char('v') => {
                    let l = &mut scene.settings.lighting;
                    l.viewer = if l.viewer == Viewer::Local { Viewer::Infinite } else { Viewer::Local };
                    eprintln!("viewer: {:?}", l.viewer);
                }
                Key::Char('t') => {
                    self.terms = (self.terms + 1) % TERMS.len();
                    scene.settings.lighting.terms = TERMS[self.terms].1;
                    eprintln!("terms: {}", TERMS[self.terms].0);
                }
                Key::Char(c @ '0'..='9') => self.toggle_light(scene, c as usize - '0' as usize),
                Key::Char('=' | ']') => self.scale_sigma(scene, 1.25),
                Key::Char('-' | '[') => self.scale_sigma(scene, 0.8),
                Key::Char('g') => control = Control::SwitchBackend,
                Key::Char('r') => self.orbit = self.home,
                _ => {}
            }
        }
        if self.orbit.apply(input) || input.pressed(Key::Char('r')) {
            scene.set_camera(self.orbit.camera());
        }
        control
    }

    /// Light `n` (from 1) on or off; 0 turns every light on.
    fn toggle_light(&mut self, scene: &mut Scene, n: usize) {
        for (i, (e, light, on)) in self.lights.iter_mut().enumerate() {
            let want = if n == 0 {
                true
            } else if i + 1 == n {
                !*on
            } else {
                *on
            };
            if want != *on {
                *on = want;
                if want {
                    let _ = scene.world.insert_one(*e, *light);
                } else {
                    let _ = scene.world.remove_one::<LightSource>(*e);
                }
                eprintln!("light {}: {}", i + 1, if want { "on" } else { "off" });
            }
        }
    }

    fn scale_sigma(&mut self, scene: &mut Scene, factor: f32) {
        self.sigma_scale = (self.sigma_scale * factor).clamp(1e-3, 1e4);
        for (e, m) in &self.materials {
            if let Ok(scaled) = m.with_shininess(m.shininess() * self.sigma_scale) {
                let _ = scene.world.insert_one(*e, scaled);
            }
        }
        eprintln!("shininess: ×{:.3} of each material's own", self.sigma_scale);
    }
}

/// Runs the viewer until Escape, the window closing, or `frames` frames.
pub fn view(
    opts: &Options,
    backend: BackendChoice,
    frames: Option<u64>,
    screenshot: Option<PathBuf>,
) -> Result<(), Error> {
    let mut scene = crate::load(opts)?;
    let out = scene.settings.output;
    let options = WindowOptions {
        title: format!("kappa view {}", opts.scene.display()),
        size: (out.width, out.height),
        backend,
        frames,
        screenshot: screenshot.clone(),
    };
    let mut state = State::new(&mut scene);
    eprintln!("kappa view: press h for the keys");
    let summary = kappa::window::run(&mut scene, options, |scene, input| state.update(scene, input))?;
    eprintln!("kappa view: {} frames on {}", summary.frames, summary.backend);
    if summary.read_back {
        eprintln!("kappa view: the screenshot is the window's own pixels, read back");
    }
    if let Some(path) = screenshot {
        println!("screenshot: {}", path.display());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use kappa::scene::glam::Vec2;

    fn showcase() -> Scene {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        Scene::load(&root.join("assets/scenes/showcase.toml")).unwrap()
    }

    fn press(state: &mut State, scene: &mut Scene, keys: &[Key]) -> Control {
        state.update(scene, &Input::new(1, 0.1, 0.1, (64, 48)).with_pressed(keys))
    }

    #[test]
    fn each_key_changes_what_it_says() {
        let mut scene = showcase();
        let mut s = State::new(&mut scene);
        let start = scene.settings;
        press(&mut s, &mut scene, &[Key::Char('m')]);
        assert_ne!(scene.settings.shading, start.shading);
        press(&mut s, &mut scene, &[Key::Char('b'), Key::Char('v')]);
        assert_ne!(scene.settings.lighting.specular, start.lighting.specular);
        assert_ne!(scene.settings.lighting.viewer, start.lighting.viewer);
        press(&mut s, &mut scene, &[Key::Char('t')]);
        assert_eq!(scene.settings.lighting.terms, TermSet::AMBIENT);
        let lights = |scene: &Scene| scene.world.query::<&LightSource>().iter().count();
        let n = lights(&scene);
        press(&mut s, &mut scene, &[Key::Char('1')]);
        assert_eq!(lights(&scene), n - 1);
        press(&mut s, &mut scene, &[Key::Char('2')]);
        assert_eq!(lights(&scene), n - 2);
        press(&mut s, &mut scene, &[Key::Char('0')]);
        assert_eq!(lights(&scene), n);
        let sigma = |scene: &Scene| scene.world.query::<&Material>().iter().map(|m| m.shininess()).sum::<f32>();
        let before = sigma(&scene);
        press(&mut s, &mut scene, &[Key::Char('=')]);
        assert!((sigma(&scene) - 1.25 * before).abs() < 1e-3 * before);
        assert_eq!(press(&mut s, &mut scene, &[Key::Char('g')]), Control::SwitchBackend);
        // Dragging moves the program's camera; `r` puts it back.
        let (home, _) = scene.camera();
        let mut drag = Input::new(2, 0.2, 0.1, (64, 48));
        drag.drag = Vec2::new(40.0, 0.0);
        assert_eq!(s.update(&mut scene, &drag), Control::Continue);
        let (moved, _) = scene.camera();
        assert!((moved.eye - home.eye).length() > 0.1);
        press(&mut s, &mut scene, &[Key::Char('r')]);
        assert!((scene.camera().0.eye - home.eye).length() < 1e-3);
    }
}
