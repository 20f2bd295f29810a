//! Input files (scripts, bolts, clouds), read whole and bounded: every read stops at
//! `MAX_INPUT_BYTES`, whatever the file is (a regular file, a device such as
//! /dev/zero, a FIFO), and waits for a FIFO that has no writer yet, which blocks its
//! open, only until SIGINT or SIGTERM.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::mpsc;
use std::time::Duration;

use super::signals;

/// The most bytes an input file may hold: a cloud of the most balls is about 8 MB of
/// JSON, the largest bolt a program takes about 60 MB.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Why an input file was not read.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    #[error("reading {file}: {message}")]
    Read { file: String, message: String },
    #[error("{file}: larger than {}", size(*cap))]
    TooLarge { file: String, cap: u64 },
    /// SIGINT or SIGTERM came while the file was being read (exit 130).
    #[error("reading {file}: interrupted")]
    Interrupted { file: String },
}

/// `bytes` as MiB where it is a whole number of them.
fn size(bytes: u64) -> String {
    if bytes >= 1 << 20 && bytes.is_multiple_of(1 << 20) {
        format!("{} MiB", bytes >> 20)
    } else {
        format!("{bytes} bytes")
    }
}

impl InputError {
    /// What went wrong, without the file's name.
    pub fn reason(&self) -> String {
        match self {
            Self::Read { message, .. } => message.clone(),
            Self::TooLarge { cap, .. } => format!("larger than {}", size(*cap)),
            Self::Interrupted { .. } => "interrupted".into(),
        }
    }
}

/// At most `cap + 1` bytes of `path`: one past the cap tells a file at the cap from
/// a larger one.
fn read_capped(path: &Path, cap: u64) -> std::io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    std::fs::File::open(path)?
        .take(cap.saturating_add(1))
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// The whole of `path`, at most `cap` bytes, read on a thread of its own while this
/// one watches for a stop: a FIFO with no writer (whose open blocks) or a device that
/// is slow to give its bytes ends with `InputError::Interrupted` at SIGINT or SIGTERM.
pub fn read_bounded(path: &Path, cap: u64) -> Result<Vec<u8>, InputError> {
    let file = path.display().to_string();
    let (send, receive) = mpsc::channel();
    let owned: PathBuf = path.to_path_buf();
    std::thread::spawn(move || {
        let _ = send.send(read_capped(&owned, cap));
    });
    let read = loop {
        match receive.recv_timeout(Duration::from_millis(50)) {
            Ok(read) => break read,
            Err(mpsc::RecvTimeoutError::Timeout) if signals::stop_requested() => {
                return Err(InputError::Interrupted { file });
            }
            Err(mpsc::RecvTimeoutError::Timeout) => {}
            Err(mpsc::RecvTimeoutError::Disconnected) => {
                break Err(std::io::Error::other("the reading thread ended"));
            }
        }
    };
    let bytes = read.map_err(|e| InputError::Read {
        file: file.clone(),
        message: e.to_string(),
    })?;
    if bytes.len() as u64 > cap {
        return Err(InputError::TooLarge { file, cap });
    }
    Ok(bytes)
}

/// `read_bounded` with `MAX_INPUT_BYTES`.
pub fn read_input(path: &Path) -> Result<Vec<u8>, InputError> {
    read_bounded(path, MAX_INPUT_BYTES)
}

/// `read_input` as UTF-8 text.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    String::from_utf8(read_input(path)?).map_err(|e| InputError::Read {
        file: path.display().to_string(),
        message: format!("not UTF-8 text: {e}"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_read_stops_one_past_the_cap_whatever_the_file() {
        let error = read_bounded(Path::new("/dev/zero"), 1000).unwrap_err();
        assert!(matches!(error, InputError::TooLarge { .. }), "{error}");
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("ten");
        std::fs::write(&path, [7u8; 10]).unwrap();
        assert_eq!(read_bounded(&path, 10).unwrap(), [7u8; 10]);
        assert!(matches!(
            read_bounded(&path, 9),
            Err(InputError::TooLarge { .. })
        ));
        let error = read_bounded(&dir.path().join("missing"), 10).unwrap_err();
        assert!(error.to_string().contains("missing"), "{error}");
    }

    #[test]
    fn text_must_be_utf8() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("latin1");
        std::fs::write(&path, b"caf\xE9").unwrap();
        assert!(read_text(&path).is_err());
    }
}
