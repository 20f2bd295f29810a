use std::fmt;

/// Every key the interface knows, written once: its variant (which is also its
/// script name) and the physical keys (winit `KeyCode`s, by position, so letters work
/// on any layout) that are it. `with_keys!(m)` hands the table to macro `m`: this
/// module builds `Key` from it, the window's `window_keys` the mapping from winit.
macro_rules! with_keys {
    ($then:ident) => {
        $then! {
            Escape [Escape],
            C [KeyC],
            O [KeyO],
            L [KeyL],
            K [KeyK],
            // Programs' own keys: G the compute glow in ex5a to ex5c; J, R and T
            // storm's growth round, random balls and threshold.
            G [KeyG],
            J [KeyJ],
            R [KeyR],
            T [KeyT],
            F1 [F1],
            F2 [F2],
            F3 [F3],
            F4 [F4],
            F12 [F12],
            Left [ArrowLeft],
            Right [ArrowRight],
            Up [ArrowUp],
            Down [ArrowDown],
            Ctrl [ControlLeft, ControlRight],
            Shift [ShiftLeft, ShiftRight],
            Alt [AltLeft, AltRight],
            Z [KeyZ],
            S [KeyS],
            X [KeyX],
            Plus [Equal, NumpadAdd],
            Minus [Minus, NumpadSubtract],
            PageUp [PageUp],
            PageDown [PageDown],
            Delete [Delete, Backspace],
            Tab [Tab],
            U [KeyU],
            F5 [F5],
            F6 [F6],
            F9 [F9],
            H [KeyH],
            // storm's mode key and the spline mode's: a DBM strike, a new spline,
            // resolution down and up.
            M [KeyM],
            D [KeyD],
            N [KeyN],
            Comma [Comma],
            Period [Period],
        }
    };
}
pub(crate) use with_keys;

macro_rules! define_keys {
    ($($key:ident [$($code:ident),+],)+) => {
        /// The keys the interface knows (docs/CONTROLS.md), by their script names.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Key {
            $($key,)+
        }

        impl Key {
            pub const ALL: [Key; [$(Key::$key,)+].len()] = [$(Key::$key,)+];

            /// Its script name.
            pub fn name(self) -> &'static str {
                match self {
                    $(Key::$key => stringify!($key),)+
                }
            }
        }
    };
}
with_keys!(define_keys);

impl Key {
    /// The key of a script name (letters in either case).
    pub fn from_name(name: &str) -> Option<Key> {
        Key::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(name))
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MouseButton {
    Left,
    Right,
    Middle,
}

/// One input event, from a window or a script.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum InputEvent {
    KeyDown(Key),
    KeyUp(Key),
    /// Cursor position in window pixels.
    MouseMove {
        x: f32,
        y: f32,
    },
    Button {
        button: MouseButton,
        pressed: bool,
    },
    /// Wheel notches; positive is away from the user.
    Wheel {
        dy: f32,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for key in Key::ALL {
            assert_eq!(Key::from_name(key.name()), Some(key));
        }
        assert_eq!(Key::from_name("escape"), Some(Key::Escape));
        assert_eq!(Key::from_name("Q"), None);
    }
}
