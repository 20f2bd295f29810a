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

/// Drops the wheel notches that winit 0.30 makes of a wheel button's release on X11.
/// There a wheel "button" (4 to 7) press and its release each become a notch when
/// the server does not mark them as emulated: XTest input such as xdotool's, VNC,
/// xrdp (winit's pull request 4386, merged after 0.30). The raw device events come
/// before the window's and say which is which: a notch right after a raw release of a
/// wheel button is that release, and is dropped. Without raw events (Wayland, a real
/// wheel's smooth scrolling) every notch is kept.
#[derive(Clone, Copy, Debug, Default)]
pub struct WheelEcho {
    released: bool,
}

impl WheelEcho {
    /// A raw button event (`DeviceEvent::Button`).
    pub fn raw_button(&mut self, button: u32, pressed: bool) {
        if (4..=7).contains(&button) {
            self.released = !pressed;
        }
    }

    /// Whether a window's wheel event is a notch, not a release's echo.
    pub fn keep(&mut self, delta: MouseScrollDelta) -> bool {
        match delta {
            MouseScrollDelta::LineDelta(..) => !std::mem::take(&mut self.released),
            MouseScrollDelta::PixelDelta(_) => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wheel_button_release_is_not_a_second_notch() {
        let notch = MouseScrollDelta::LineDelta(0.0, 1.0);
        let mut echo = WheelEcho::default();
        assert!(echo.keep(notch), "no raw events: every notch counts");
        assert!(echo.keep(notch));
        for _ in 0..3 {
            echo.raw_button(4, true);
            assert!(echo.keep(notch), "the press");
            echo.raw_button(4, false);
            assert!(!echo.keep(notch), "its release");
        }
        echo.raw_button(1, false);
        assert!(echo.keep(notch), "other buttons do not count");
    }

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
