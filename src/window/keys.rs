//! winit's physical key codes as kappa's [`Key`].

use crate::input::Key;
use winit::keyboard::KeyCode;

/// The [`Key`] at `code`'s position, if kappa names it.
pub(super) fn key(code: KeyCode) -> Option<Key> {
    use KeyCode as K;
    const LETTERS: [KeyCode; 26] = [
        K::KeyA,
        K::KeyB,
        K::KeyC,
        K::KeyD,
        K::KeyE,
        K::KeyF,
        K::KeyG,
        K::KeyH,
        K::KeyI,
        K::KeyJ,
        K::KeyK,
        K::KeyL,
        K::KeyM,
        K::KeyN,
        K::KeyO,
        K::KeyP,
        K::KeyQ,
        K::KeyR,
        K::KeyS,
        K::KeyT,
        K::KeyU,
        K::KeyV,
        K::KeyW,
        K::KeyX,
        K::KeyY,
        K::KeyZ,
    ];
    const DIGITS: [KeyCode; 10] =
        [K::Digit0, K::Digit1, K::Digit2, K::Digit3, K::Digit4, K::Digit5, K::Digit6, K::Digit7, K::Digit8, K::Digit9];
    const FUNCTION: [KeyCode; 12] =
        [K::F1, K::F2, K::F3, K::F4, K::F5, K::F6, K::F7, K::F8, K::F9, K::F10, K::F11, K::F12];
    if let Some(i) = LETTERS.iter().position(|&c| c == code) {
        return Some(Key::Char((b'a' + i as u8) as char));
    }
    if let Some(i) = DIGITS.iter().position(|&c| c == code) {
        return Some(Key::Char((b'0' + i as u8) as char));
    }
    if let Some(i) = FUNCTION.iter().position(|&c| c == code) {
        return Some(Key::F(i as u8 + 1));
    }
    Some(match code {
        K::Minus => Key::Char('-'),
        K::Equal => Key::Char('='),
        K::BracketLeft => Key::Char('['),
        K::BracketRight => Key::Char(']'),
        K::Comma => Key::Char(','),
        K::Period => Key::Char('.'),
        K::Slash => Key::Char('/'),
        K::ArrowUp => Key::Up,
        K::ArrowDown => Key::Down,
        K::ArrowLeft => Key::Left,
        K::ArrowRight => Key::Right,
        K::Space => Key::Space,
        K::Enter | K::NumpadEnter => Key::Enter,
        K::Escape => Key::Escape,
        K::Tab => Key::Tab,
        K::Backspace => Key::Backspace,
        K::ShiftLeft | K::ShiftRight => Key::Shift,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters_digits_and_named_keys_map() {
        assert_eq!(key(KeyCode::KeyA), Some(Key::Char('a')));
        assert_eq!(key(KeyCode::KeyZ), Some(Key::Char('z')));
        assert_eq!(key(KeyCode::Digit7), Some(Key::Char('7')));
        assert_eq!(key(KeyCode::F12), Some(Key::F(12)));
        assert_eq!(key(KeyCode::ArrowLeft), Some(Key::Left));
        assert_eq!(key(KeyCode::CapsLock), None);
    }
}
