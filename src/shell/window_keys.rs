//! winit's keys and buttons in the interface's terms.

use winit::event::{MouseButton as WinitButton, MouseScrollDelta};
use winit::keyboard::{KeyCode, PhysicalKey};

use crate::logic::input::{Key, MouseButton};

/// Pixels of a touchpad scroll that count as one wheel notch.
const PIXELS_PER_NOTCH: f64 = 40.0;

macro_rules! from_winit {
    ($($key:ident [$($code:ident),+],)+) => {
        /// The interface key at a physical position (so letters work on any layout).
        pub fn key(physical: PhysicalKey) -> Option<Key> {
            let PhysicalKey::Code(code) = physical else {
                return None;
            };
            match code {
                $($(KeyCode::$code)|+ => Some(Key::$key),)+
                _ => None,
            }
        }
    };
}
crate::logic::input::with_keys!(from_winit);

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
