//! What a frame of a game loop sees of the player: time, keys and the mouse.
//!
//! [`Input`] is what [`crate::window::run`] (feature `window`) hands the update function on
//! every frame; a headless loop (a test, `--frames N`) builds its own with [`Input::new`] and
//! [`Input::with_pressed`], so that the same update code runs with and without a window.

use scene::glam::Vec2;

/// A key, by its position on a US keyboard (so that W, A, S, D are where the player expects
/// them on any layout).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    /// A letter `a`–`z`, a digit `0`–`9`, or one of `- = [ ] , . /` (lower case).
    Char(char),
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Arrow left.
    Left,
    /// Arrow right.
    Right,
    /// Space bar.
    Space,
    /// Enter.
    Enter,
    /// Escape.
    Escape,
    /// Tab.
    Tab,
    /// Backspace.
    Backspace,
    /// Either shift key.
    Shift,
    /// A function key F1–F12.
    F(u8),
}

/// One frame's input.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Input {
    /// The frame number, from 0.
    pub frame: u64,
    /// Seconds since the loop started.
    pub time: f32,
    /// Seconds since the previous frame (0 on the first).
    pub dt: f32,
    /// The image size in pixels.
    pub size: (u32, u32),
    /// The name of the backend drawing the frames (`cpu` or `wgpu`).
    pub backend: &'static str,
    /// Mouse movement with the left button held, in pixels, since the previous frame.
    pub drag: Vec2,
    /// Mouse movement with the right or middle button held, in pixels.
    pub pan: Vec2,
    /// Wheel movement in lines (positive: away from the user).
    pub scroll: f32,
    held: Vec<Key>,
    pressed: Vec<Key>,
}

impl Input {
    /// A frame's input with no key and no mouse movement.
    pub fn new(frame: u64, time: f32, dt: f32, size: (u32, u32)) -> Input {
        Input { frame, time, dt, size, ..Input::default() }
    }

    /// This input with `keys` pressed on this frame (and held).
    pub fn with_pressed(mut self, keys: &[Key]) -> Input {
        for &k in keys {
            self.press(k);
        }
        self
    }

    /// This input with `keys` held down (pressed on an earlier frame).
    pub fn with_held(mut self, keys: &[Key]) -> Input {
        for &k in keys {
            if !self.held.contains(&k) {
                self.held.push(k);
            }
        }
        self
    }

    /// True while `key` is down.
    pub fn held(&self, key: Key) -> bool {
        self.held.contains(&key)
    }

    /// True on the frame `key` went down.
    pub fn pressed(&self, key: Key) -> bool {
        self.pressed.contains(&key)
    }

    /// The keys that went down on this frame, in order.
    pub fn pressed_keys(&self) -> &[Key] {
        &self.pressed
    }

    /// Records `key` going down.
    pub(crate) fn press(&mut self, key: Key) {
        if !self.held.contains(&key) {
            self.held.push(key);
            self.pressed.push(key);
        }
    }

    /// Records `key` going up.
    #[cfg_attr(not(feature = "window"), allow(dead_code))] // the window loop's
    pub(crate) fn release(&mut self, key: Key) {
        self.held.retain(|&k| k != key);
    }

    /// Sets the time (seconds since the start: `dt` follows, 0 on frame 0) and the size of the
    /// frame about to be drawn.
    #[cfg_attr(not(feature = "window"), allow(dead_code))] // the window loop's
    pub(crate) fn begin_frame(&mut self, time: f32, size: (u32, u32)) {
        self.dt = if self.frame == 0 { 0.0 } else { (time - self.time).max(0.0) };
        self.time = time;
        self.size = size;
    }

    /// Ends a frame: keeps the held keys, forgets this frame's presses and motion.
    #[cfg_attr(not(feature = "window"), allow(dead_code))] // the window loop's
    pub(crate) fn end_frame(&mut self) {
        self.frame += 1;
        self.pressed.clear();
        self.drag = Vec2::ZERO;
        self.pan = Vec2::ZERO;
        self.scroll = 0.0;
    }
}

/// What the update function asks of the loop after a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Control {
    /// Draw the next frame.
    #[default]
    Continue,
    /// Switch to the other backend (where both are compiled in and the GPU can present), then
    /// continue.
    SwitchBackend,
    /// Stop the loop.
    Exit,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presses_last_one_frame_and_holds_until_released() {
        let mut i = Input::new(0, 0.0, 0.0, (8, 8));
        i.press(Key::Char('w'));
        i.press(Key::Char('w')); // a repeat is not a new press
        assert!(i.pressed(Key::Char('w')) && i.held(Key::Char('w')));
        assert_eq!(i.pressed_keys(), &[Key::Char('w')]);
        i.drag = Vec2::new(3.0, 0.0);
        i.begin_frame(0.25, (8, 8));
        assert_eq!(i.dt, 0.0, "no time before the first frame");
        i.end_frame();
        i.begin_frame(0.75, (16, 8));
        assert_eq!((i.frame, i.dt, i.drag, i.size), (1, 0.5, Vec2::ZERO, (16, 8)));
        assert!(!i.pressed(Key::Char('w')) && i.held(Key::Char('w')));
        i.release(Key::Char('w'));
        assert!(!i.held(Key::Char('w')));
        let scripted = Input::new(3, 0.1, 0.1, (8, 8)).with_pressed(&[Key::Space]).with_held(&[Key::Left]);
        assert!(scripted.pressed(Key::Space) && scripted.held(Key::Left) && !scripted.pressed(Key::Left));
    }
}
