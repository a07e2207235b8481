//! How a game embeds kappa: a hecs world it updates every frame, drawn by either backend.
//!
//! A ball the player rolls over a floor with the arrow keys (or W, A, S, D), a cube that spins,
//! a lamp that circles the scene, a spot that blinks, and `m` to swap the ball's material.
//! Everything is a component in `scene.world`; the game changes components, and each frame
//! the lighting system gathers them for the backend.
//!
//! ```text
//! cargo run --release --example small_game -- --window            # play (Esc quits)
//! cargo run --release --example small_game -- --window --backend wgpu
//! cargo run --release --example small_game -- --frames 60         # headless: scripted keys,
//!                                                                 # writes the last frame
//! ```

use clap::Parser;
use kappa::prelude::*;
use kappa::window::WindowOptions;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser, Debug)]
struct Args {
    /// Play in a window; without it, run headless with scripted keys.
    #[arg(long)]
    window: bool,
    /// Stop after this many frames (headless default: 60).
    #[arg(long)]
    frames: Option<u64>,
    /// The backend.
    #[arg(long, value_name = "cpu|wgpu|auto", default_value = "auto", value_parser = |v: &str| v.parse::<BackendChoice>().map_err(|e| e.to_string()))]
    backend: BackendChoice,
    /// Where the headless run writes its last frame.
    #[arg(short = 'o', long = "output", default_value = "target/examples/small_game.png")]
    out: PathBuf,
}

/// The ball's materials, swapped with `m`.
const MATERIALS: [&str; 4] = ["ruby", "emerald", "chrome", "gold"];
/// The ball's speed, units per second.
const SPEED: f32 = 2.5;
/// How far the ball may roll from the centre.
const BOUND: f32 = 3.5;

/// The game's own state: which entities are what, and what the components cannot say.
struct Game {
    ball: Entity,
    cube: Entity,
    lamp: Entity,
    spot: Entity,
    spot_light: LightSource,
    material: usize,
}

impl Game {
    /// Spawns the world.
    fn new(scene: &mut Scene) -> Game {
        scene.settings.output.background = Vec3::new(0.03, 0.035, 0.05);
        scene.settings.lighting.global_ambient = Vec3::splat(0.03);
        scene.set_camera(Camera {
            eye: Vec3::new(0.0, 5.5, 7.5),
            target: Vec3::new(0.0, 0.0, 0.5),
            fov_y_deg: 45.0,
            ..Camera::default()
        });
        let w = &mut scene.world;
        let floor = Material::new(Vec3::splat(0.2), Vec3::new(0.45, 0.5, 0.45), Vec3::splat(0.1), Vec3::ZERO, 8.0)
            .unwrap_or_default();
        w.spawn((MeshHandle::new(shapes::plane(9.0, 18)), Transform::default(), floor, Name("floor".into())));
        let ball = w.spawn((
            MeshHandle::new(shapes::uv_sphere(0.5, 48, 24)),
            Transform::from_translation(Vec3::new(0.0, 0.5, 1.5)),
            Material::preset(MATERIALS[0]).unwrap_or_default(),
            Name("ball".into()),
        ));
        let cube = w.spawn((
            MeshHandle::new(shapes::cube(0.6)),
            Transform::from_translation(Vec3::new(-1.5, 0.6, -1.0)),
            Material::preset("brass").unwrap_or_default(),
            Name("cube".into()),
        ));
        let lamp_light = Light::point(Vec3::ZERO, Vec3::new(1.0, 0.85, 0.6), 1.5)
            .with_attenuation(Attenuation::Classic { constant: 1.0, linear: 0.1, quadratic: 0.05 });
        let lamp = w.spawn((LightSource(lamp_light), Transform::default(), Name("lamp".into())));
        let spot_light = LightSource(
            Light::spot(Vec3::new(2.0, 4.0, -1.0), Vec3::new(-0.3, -1.0, 0.2), Vec3::new(0.5, 0.7, 1.0), 1.5)
                .with_cone(Cone::Smooth { inner_deg: 15.0, outer_deg: 25.0 }),
        );
        let spot = w.spawn((spot_light, Name("blinking spot".into())));
        w.spawn((LightSource(Light::directional(Vec3::new(0.3, -1.0, -0.5), Vec3::ONE, 0.35)), Name("sky".into())));
        Game { ball, cube, lamp, spot, spot_light, material: 0 }
    }

    /// One frame of the game.
    fn update(&mut self, scene: &mut Scene, input: &Input) -> Control {
        let w = &mut scene.world;
        // The player: arrows or WASD roll the ball over the floor.
        let axis = |neg: [Key; 2], pos: [Key; 2]| {
            (pos.iter().any(|&k| input.held(k)) as i32 - neg.iter().any(|&k| input.held(k)) as i32) as f32
        };
        let dir = Vec3::new(
            axis([Key::Left, Key::Char('a')], [Key::Right, Key::Char('d')]),
            0.0,
            axis([Key::Up, Key::Char('w')], [Key::Down, Key::Char('s')]),
        );
        if let Ok(mut t) = w.get::<&mut Transform>(self.ball) {
            let step = dir.normalize_or_zero() * SPEED * input.dt;
            let at =
                (t.translation.as_vec3() + step).clamp(Vec3::new(-BOUND, 0.5, -BOUND), Vec3::new(BOUND, 0.5, BOUND));
            t.translation = at.as_dvec3();
            // Rolling: turn about the axis across the motion by distance / radius.
            let across = Vec3::Y.cross(step);
            if let Some(axis) = across.try_normalize() {
                t.rotation = Quat::from_axis_angle(axis, step.length() / 0.5) * t.rotation;
            }
        }
        // `m` swaps the ball's material.
        if input.pressed(Key::Char('m')) {
            self.material = (self.material + 1) % MATERIALS.len();
            let _ = w.insert_one(self.ball, Material::preset(MATERIALS[self.material]).unwrap_or_default());
        }
        // The cube spins; the lamp circles.
        if let Ok(mut t) = w.get::<&mut Transform>(self.cube) {
            t.rotation = Quat::from_rotation_y(input.time * 1.2) * Quat::from_rotation_x(0.4);
        }
        if let Ok(mut t) = w.get::<&mut Transform>(self.lamp) {
            t.translation = Vec3::new(3.0 * (input.time * 0.8).cos(), 2.0, 3.0 * (input.time * 0.8).sin()).as_dvec3();
        }
        // The spot blinks: on for 0.6 s, off for 0.4 s.
        let on = (input.time % 1.0) < 0.6;
        if on != w.satisfies::<&LightSource>(self.spot) {
            if on {
                let _ = w.insert_one(self.spot, self.spot_light);
            } else {
                let _ = w.remove_one::<LightSource>(self.spot);
            }
        }
        if input.pressed(Key::Char('q')) { Control::Exit } else { Control::Continue }
    }
}

/// The headless run's keys: right for the first half, `m` at a third, up for the second half.
fn scripted(frame: u64, frames: u64, dt: f32) -> Input {
    let input = Input::new(frame, frame as f32 * dt, if frame == 0 { 0.0 } else { dt }, (480, 320));
    let input = if frame == frames / 3 { input.with_pressed(&[Key::Char('m')]) } else { input };
    input.with_held(&[if frame < frames / 2 { Key::Right } else { Key::Up }])
}

/// Runs `frames` frames headless at 30 frames per second; the last frame's image.
fn headless(backend: &mut dyn Backend, frames: u64) -> Result<Rendered, Error> {
    let mut scene = Scene::new();
    scene.set_size(480, 320);
    let mut game = Game::new(&mut scene);
    let mut image = Rendered::default();
    for i in 0..frames.max(1) {
        game.update(&mut scene, &scripted(i, frames, 1.0 / 30.0));
        backend.render_into(&scene.frame(), &mut image)?;
    }
    Ok(image)
}

fn run(args: Args) -> Result<(), Error> {
    if args.window {
        let mut scene = Scene::new();
        let mut game = Game::new(&mut scene);
        let options = WindowOptions {
            title: "kappa small game".into(),
            size: (800, 540),
            backend: args.backend,
            frames: args.frames,
            ..WindowOptions::default()
        };
        let summary = kappa::window::run(&mut scene, options, |scene, input| game.update(scene, input))?;
        println!("small_game: {} frames on {}", summary.frames, summary.backend);
        return Ok(());
    }
    let selected = select_backend(args.backend)?;
    let mut backend = selected.backend;
    let frames = args.frames.unwrap_or(60);
    let image = headless(backend.as_mut(), frames)?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| Error::Write { path: dir.to_path_buf(), reason: e.to_string() })?;
    }
    save_png(&image, &args.out)?;
    println!("small_game: {frames} frames on {}; wrote {}", backend.description(), args.out.display());
    Ok(())
}

fn main() -> ExitCode {
    match run(Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("small_game: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
#[path = "../tests/common/golden.rs"]
mod golden;

#[cfg(test)]
mod tests {
    use super::*;

    fn cpu() -> Box<dyn Backend> {
        select_backend(BackendChoice::Cpu).unwrap().backend
    }

    #[test]
    fn thirty_scripted_frames_match_the_golden() {
        let image = headless(cpu().as_mut(), 30).unwrap();
        golden::compare(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/examples"),
            "small_game",
            &image,
        );
    }

    #[test]
    fn keys_move_the_ball_swap_its_material_and_the_spot_blinks() {
        let mut scene = Scene::new();
        let mut game = Game::new(&mut scene);
        let ball = game.ball;
        let at = |scene: &Scene| scene.world.get::<&Transform>(ball).unwrap().translation.as_vec3();
        let start = at(&scene);
        let right = Input::new(1, 0.1, 0.5, (64, 48)).with_held(&[Key::Right]);
        game.update(&mut scene, &right);
        assert!((at(&scene) - start - Vec3::new(SPEED * 0.5, 0.0, 0.0)).length() < 1e-4);
        // Held long enough, the ball stops at the edge.
        for _ in 0..20 {
            game.update(&mut scene, &right);
        }
        assert_eq!(at(&scene).x, BOUND);
        let before = *scene.world.get::<&Material>(game.ball).unwrap();
        game.update(&mut scene, &Input::new(2, 0.2, 0.1, (64, 48)).with_pressed(&[Key::Char('m')]));
        assert_ne!(*scene.world.get::<&Material>(game.ball).unwrap(), before);
        let lights = |scene: &mut Scene| scene.frame().lights.len();
        game.update(&mut scene, &Input::new(3, 0.3, 0.1, (64, 48)));
        let lit = lights(&mut scene);
        game.update(&mut scene, &Input::new(4, 0.8, 0.5, (64, 48)));
        assert_eq!(lights(&mut scene), lit - 1, "the spot is off in the second part of each second");
        assert_eq!(
            game.update(&mut scene, &Input::new(5, 0.9, 0.1, (64, 48)).with_pressed(&[Key::Char('q')])),
            Control::Exit
        );
    }
}
