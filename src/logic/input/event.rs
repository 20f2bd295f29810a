use std::fmt;

/// The keys the interface knows (SPEC section 2), by their script names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Key {
    Escape,
    C,
    O,
    L,
    K,
    /// Programs' own keys: G the compute glow in ex5a to ex5c; J, R and T storm's
    /// growth round, random balls and threshold.
    G,
    J,
    R,
    T,
    F1,
    F2,
    F3,
    F4,
    F12,
    Left,
    Right,
    Up,
    Down,
    Ctrl,
    Shift,
    Alt,
    Z,
    S,
    X,
    Plus,
    Minus,
    PageUp,
    PageDown,
    Delete,
    Tab,
    U,
    F5,
    F9,
}

impl Key {
    pub const ALL: [Key; 33] = [
        Key::Escape,
        Key::C,
        Key::O,
        Key::L,
        Key::K,
        Key::G,
        Key::J,
        Key::R,
        Key::T,
        Key::F1,
        Key::F2,
        Key::F3,
        Key::F4,
        Key::F12,
        Key::Left,
        Key::Right,
        Key::Up,
        Key::Down,
        Key::Ctrl,
        Key::Shift,
        Key::Alt,
        Key::Z,
        Key::S,
        Key::X,
        Key::Plus,
        Key::Minus,
        Key::PageUp,
        Key::PageDown,
        Key::Delete,
        Key::Tab,
        Key::U,
        Key::F5,
        Key::F9,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Key::Escape => "Escape",
            Key::C => "C",
            Key::O => "O",
            Key::L => "L",
            Key::K => "K",
            Key::G => "G",
            Key::J => "J",
            Key::R => "R",
            Key::T => "T",
            Key::F1 => "F1",
            Key::F2 => "F2",
            Key::F3 => "F3",
            Key::F4 => "F4",
            Key::F12 => "F12",
            Key::Left => "Left",
            Key::Right => "Right",
            Key::Up => "Up",
            Key::Down => "Down",
            Key::Ctrl => "Ctrl",
            Key::Shift => "Shift",
            Key::Alt => "Alt",
            Key::Z => "Z",
            Key::S => "S",
            Key::X => "X",
            Key::Plus => "Plus",
            Key::Minus => "Minus",
            Key::PageUp => "PageUp",
            Key::PageDown => "PageDown",
            Key::Delete => "Delete",
            Key::Tab => "Tab",
            Key::U => "U",
            Key::F5 => "F5",
            Key::F9 => "F9",
        }
    }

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
