//! winit's keys and buttons in the interface's terms.

use winit::event::{MouseButton as WinitButton, MouseScrollDelta};
use winit::keyboard::{KeyCode, PhysicalKey};

use crate::logic::input::{Key, MouseButton};

/// Pixels of a touchpad scroll that count as one wheel notch.
const PIXELS_PER_NOTCH: f64 = 40.0;

/// The interface key at a physical position (so letters work on any layout).
pub fn key(physical: PhysicalKey) -> Option<Key> {
    let PhysicalKey::Code(code) = physical else {
        return None;
    };
    Some(match code {
        KeyCode::Escape => Key::Escape,
        KeyCode::KeyC => Key::C,
        KeyCode::KeyO => Key::O,
        KeyCode::KeyL => Key::L,
        KeyCode::KeyK => Key::K,
        KeyCode::KeyG => Key::G,
        KeyCode::KeyJ => Key::J,
        KeyCode::KeyR => Key::R,
        KeyCode::KeyT => Key::T,
        KeyCode::F1 => Key::F1,
        KeyCode::F2 => Key::F2,
        KeyCode::F3 => Key::F3,
        KeyCode::F4 => Key::F4,
        KeyCode::F12 => Key::F12,
        KeyCode::ArrowLeft => Key::Left,
        KeyCode::ArrowRight => Key::Right,
        KeyCode::ArrowUp => Key::Up,
        KeyCode::ArrowDown => Key::Down,
        KeyCode::ControlLeft | KeyCode::ControlRight => Key::Ctrl,
        KeyCode::ShiftLeft | KeyCode::ShiftRight => Key::Shift,
        KeyCode::AltLeft | KeyCode::AltRight => Key::Alt,
        KeyCode::KeyZ => Key::Z,
        KeyCode::KeyS => Key::S,
        KeyCode::KeyX => Key::X,
        KeyCode::Equal | KeyCode::NumpadAdd => Key::Plus,
        KeyCode::Minus | KeyCode::NumpadSubtract => Key::Minus,
        KeyCode::PageUp => Key::PageUp,
        KeyCode::PageDown => Key::PageDown,
        KeyCode::Delete | KeyCode::Backspace => Key::Delete,
        KeyCode::Tab => Key::Tab,
        KeyCode::KeyU => Key::U,
        KeyCode::F5 => Key::F5,
        KeyCode::F9 => Key::F9,
        _ => return None,
    })
}

pub fn button(button: WinitButton) -> Option<MouseButton> {
    match button {
        WinitButton::Left => Some(MouseButton::Left),
        WinitButton::Right => Some(MouseButton::Right),
        WinitButton::Middle => Some(MouseButton::Middle),
        _ => None,
    }
}

/// Wheel notches, positive away from the user.
pub fn wheel(delta: MouseScrollDelta) -> f32 {
    match delta {
        MouseScrollDelta::LineDelta(_, y) => y,
        MouseScrollDelta::PixelDelta(p) => (p.y / PIXELS_PER_NOTCH) as f32,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_modifier_spellings_map() {
        assert_eq!(
            key(PhysicalKey::Code(KeyCode::ControlRight)),
            Some(Key::Ctrl)
        );
        assert_eq!(key(PhysicalKey::Code(KeyCode::KeyZ)), Some(Key::Z));
        assert_eq!(key(PhysicalKey::Code(KeyCode::AltLeft)), Some(Key::Alt));
        assert_eq!(key(PhysicalKey::Code(KeyCode::KeyQ)), None);
    }

    #[test]
    fn wheel_up_is_positive() {
        assert_eq!(wheel(MouseScrollDelta::LineDelta(0.0, 1.0)), 1.0);
    }
}
