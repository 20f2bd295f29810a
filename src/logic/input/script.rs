//! Timed input scripts, the same in windowed and headless runs. One event a line,
//! `#` starts a comment:
//!
//! ```text
//! # T is simulated seconds from the start of the run
//! 0.5 key F2            # press and release
//! 1.0 down Left         # hold...
//! 2.0 up Left           # ...for one second
//! 2.5 move 400 300      # cursor position in window pixels
//! 2.5 button left down
//! 2.6 move 450 300
//! 2.7 button left up
//! 3.0 wheel -2          # notches; positive is away from the user
//! ```

use super::{InputEvent, Key, MouseButton};

/// An event and when it happens, in seconds from the start of the run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimedEvent {
    pub time: f64,
    pub event: InputEvent,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScriptError {
    #[error("{file}: {0}", file = .1)]
    Io(String, String),
    #[error("{file} line {line}: {message}: {text:?}")]
    Line {
        file: String,
        line: usize,
        message: String,
        text: String,
    },
}

/// A parsed script: its events in time order (ties keep their order in the file).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Script {
    pub events: Vec<TimedEvent>,
}

/// The most characters of a bad line an error repeats.
pub const ECHOED_CHARS: usize = 80;
/// The largest cursor coordinate, in window pixels, a script may give.
pub const MAX_POSITION: f32 = 1.0e6;
/// The most wheel notches one script line may turn.
pub const MAX_NOTCHES: f32 = 1000.0;

/// `text` cut to `ECHOED_CHARS` characters, with an ellipsis when cut.
fn echo(text: &str) -> String {
    let mut chars = text.chars();
    let head: String = chars.by_ref().take(ECHOED_CHARS).collect();
    if chars.next().is_some() {
        format!("{head}...")
    } else {
        head
    }
}

impl Script {
    /// Parses `text`; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, ScriptError> {
        Self::parse_bytes(text.as_bytes(), file)
    }

    /// Parses a script file's bytes: a UTF-8 byte-order mark is skipped, comments may
    /// hold any bytes, and the rest of each line must be UTF-8.
    pub fn parse_bytes(bytes: &[u8], file: &str) -> Result<Self, ScriptError> {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let mut events = Vec::new();
        for (index, raw) in bytes.split(|&b| b == b'\n').enumerate() {
            let code = raw.split(|&b| b == b'#').next().unwrap_or_default();
            let fail = |message: &str| ScriptError::Line {
                file: file.to_string(),
                line: index + 1,
                message: message.to_string(),
                text: echo(String::from_utf8_lossy(raw).trim()),
            };
            let content = std::str::from_utf8(code)
                .map_err(|_| fail("the line is not UTF-8 text"))?
                .trim();
            if content.is_empty() {
                continue;
            }
            let words: Vec<&str> = content.split_whitespace().collect();
            let time: f64 = words[0]
                .parse()
                .map_err(|_| fail("the time must be a number of seconds"))?;
            if !(time.is_finite() && time >= 0.0) {
                return Err(fail("the time must be 0 or more seconds"));
            }
            let key = |w: Option<&&str>| -> Result<Key, ScriptError> {
                let name = w.ok_or_else(|| fail("missing key name"))?;
                Key::from_name(name).ok_or_else(|| fail("unknown key (known: Escape C O L K G J R T F1 F2 F3 F4 F5 F6 F9 F12 Left Right Up Down Ctrl Shift Alt Z S X Plus Minus PageUp PageDown Delete Tab U)"))
            };
            let number = |w: Option<&&str>, what: &str, max: f32| -> Result<f32, ScriptError> {
                w.and_then(|w| w.parse::<f32>().ok())
                    .filter(|v| v.is_finite() && v.abs() <= max)
                    .ok_or_else(|| fail(&format!("{what} must be a number from -{max} to {max}")))
            };
            let (parsed, arity): (Vec<InputEvent>, usize) = match words.get(1).copied() {
                Some("key") => {
                    let k = key(words.get(2))?;
                    (vec![InputEvent::KeyDown(k), InputEvent::KeyUp(k)], 3)
                }
                Some("down") => (vec![InputEvent::KeyDown(key(words.get(2))?)], 3),
                Some("up") => (vec![InputEvent::KeyUp(key(words.get(2))?)], 3),
                Some("move") => {
                    let x = number(words.get(2), "x", MAX_POSITION)?;
                    let y = number(words.get(3), "y", MAX_POSITION)?;
                    (vec![InputEvent::MouseMove { x, y }], 4)
                }
                Some("button") => {
                    let button = match words.get(2).copied() {
                        Some("left") => MouseButton::Left,
                        Some("right") => MouseButton::Right,
                        Some("middle") => MouseButton::Middle,
                        _ => return Err(fail("the button must be left, right or middle")),
                    };
                    let pressed = match words.get(3).copied() {
                        Some("down") => true,
                        Some("up") => false,
                        _ => return Err(fail("a button goes down or up")),
                    };
                    (vec![InputEvent::Button { button, pressed }], 4)
                }
                Some("wheel") => (
                    vec![InputEvent::Wheel {
                        dy: number(words.get(2), "the wheel amount", MAX_NOTCHES)?,
                    }],
                    3,
                ),
                _ => return Err(fail("unknown event (key, down, up, move, button, wheel)")),
            };
            if words.len() != arity {
                return Err(fail("too many words"));
            }
            events.extend(parsed.into_iter().map(|event| TimedEvent { time, event }));
        }
        events.sort_by(|a, b| a.time.total_cmp(&b.time));
        Ok(Self { events })
    }

    /// Events with `from < time <= to`, in order.
    pub fn between(&self, from: f64, to: f64) -> impl Iterator<Item = &TimedEvent> {
        self.events
            .iter()
            .filter(move |e| e.time > from && e.time <= to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_of_line() {
        let s = Script::parse(
            "# comment\n\n0.5 key F2\n1 down left # trailing\n2 up Left\n2.5 move 10 20.5\n2.5 button right down\n3 wheel -2\n",
            "s",
        )
        .unwrap();
        use InputEvent::*;
        let events: Vec<_> = s.events.iter().map(|e| (e.time, e.event)).collect();
        assert_eq!(
            events,
            vec![
                (0.5, KeyDown(Key::F2)),
                (0.5, KeyUp(Key::F2)),
                (1.0, KeyDown(Key::Left)),
                (2.0, KeyUp(Key::Left)),
                (2.5, MouseMove { x: 10.0, y: 20.5 }),
                (
                    2.5,
                    Button {
                        button: MouseButton::Right,
                        pressed: true
                    }
                ),
                (3.0, Wheel { dy: -2.0 }),
            ]
        );
    }

    #[test]
    fn events_are_sorted_by_time() {
        let s = Script::parse("2 key C\n1 key L\n", "s").unwrap();
        assert_eq!(s.events[0].event, InputEvent::KeyDown(Key::L));
        assert_eq!(s.between(1.0, 2.0).count(), 2);
    }

    #[test]
    fn bad_lines_name_the_line() {
        for (text, line) in [
            ("0 key Q", 1),
            ("0 key C\nsoon key C", 2),
            ("-1 key C", 1),
            ("nan key C", 1),
            ("1 jump", 1),
            ("1 move 3", 1),
            ("1 button left sideways", 1),
            ("1 button top down", 1),
            ("1 wheel lots", 1),
            ("1 key C C", 1),
            ("\n\n1 down", 3),
        ] {
            match Script::parse(text, "bad.txt") {
                Err(ScriptError::Line { line: l, file, .. }) => {
                    assert_eq!((l, file.as_str()), (line, "bad.txt"), "{text:?}");
                }
                other => panic!("{text:?} gave {other:?}"),
            }
        }
        let message = Script::parse("0 key Q", "bad.txt").unwrap_err().to_string();
        assert!(
            message.contains("bad.txt line 1") && message.contains("unknown key"),
            "{message}"
        );
    }

    #[test]
    fn a_byte_order_mark_and_odd_bytes_in_comments_are_fine() {
        let mut bytes = b"\xEF\xBB\xBF0.5 key F2 # caf\xE9\n".to_vec();
        bytes.extend_from_slice(b"# \xFF\xFE\r\n1.0 key F1\r\n");
        let script = Script::parse_bytes(&bytes, "bom.txt").unwrap();
        assert_eq!(script.events.len(), 4);
    }

    #[test]
    fn a_non_utf8_byte_outside_a_comment_names_its_line() {
        let bytes = b"0.5 key F2\n1.0 key F\xFF\n";
        match Script::parse_bytes(bytes, "odd.txt") {
            Err(ScriptError::Line { line, message, .. }) => {
                assert_eq!(line, 2);
                assert!(message.contains("UTF-8"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_huge_bad_line_is_echoed_cut_short() {
        let text = format!("1 {}", "x".repeat(10_000_000));
        let message = Script::parse(&text, "big.txt").unwrap_err().to_string();
        assert!(message.len() < 300, "{} characters", message.len());
        assert!(message.contains("line 1") && message.contains("..."));
    }

    #[test]
    fn extreme_positions_and_wheel_turns_are_refused() {
        for text in [
            "0.01 wheel -3e38",
            "0 move 3e38 3e38",
            "0 move -2000000 0",
            "0 wheel 1001",
        ] {
            assert!(
                matches!(
                    Script::parse(text, "x"),
                    Err(ScriptError::Line { line: 1, .. })
                ),
                "{text}"
            );
        }
        assert!(Script::parse("0 move -999999 999999\n0 wheel -1000", "x").is_ok());
    }
}
