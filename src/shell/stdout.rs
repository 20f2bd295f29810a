//! What programs print on stdout (frame paths, screenshots, benchmark tables). A closed
//! pipe (`ex1 --headless | head -1`) is not a failure: it ends the run quietly with
//! exit 0. Any other failure (a full device) is an error, exit 1.

use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether a file's data went to stdout (`--export-obj /dev/stdout`).
static CLAIMED: AtomicBool = AtomicBool::new(false);

/// Marks stdout as carrying a file's data: from then on `say` prints on stderr, so
/// that the data is all that stdout carries.
pub fn claim() {
    CLAIMED.store(true, Ordering::SeqCst);
}

/// Stdout was closed by its reader.
#[derive(Debug, thiserror::Error)]
#[error("stdout was closed")]
pub struct StdoutClosed;

/// Prints `text` and a newline on stdout, flushed; on stderr once a file's data went
/// to stdout (`claim`).
pub fn say(text: impl std::fmt::Display) -> anyhow::Result<()> {
    if CLAIMED.load(Ordering::SeqCst) {
        note(text);
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Err(StdoutClosed.into()),
        Err(e) => Err(anyhow::anyhow!("writing to stdout: {e}")),
    }
}

/// Whether `path` is this process's stdout: `/dev/stdout`, `/proc/self/fd/1`, or the
/// file, pipe or terminal stdout goes to. An image written there must be the only
/// thing on it, so the program's own lines then go to stderr.
pub fn is_stdout(path: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        use std::os::unix::fs::MetadataExt;
        let Ok(fd) = std::io::stdout().as_fd().try_clone_to_owned() else {
            return false;
        };
        match (std::fs::File::from(fd).metadata(), std::fs::metadata(path)) {
            (Ok(out), Ok(target)) => out.dev() == target.dev() && out.ino() == target.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        false
    }
}

/// Prints `text` and a newline on stderr: notes and errors. A stderr that cannot be
/// written (closed, a full device) loses the line; nothing else can be told, and the
/// run goes on (`eprintln!` would panic).
pub fn note(text: impl std::fmt::Display) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

/// Prints a clap error, `--help` or `--version` where clap sends it, and returns the
/// exit code: clap's own (0 for help, 2 for bad arguments), 1 when the text could not
/// be written (a full device); a closed pipe keeps clap's code.
pub fn print_clap(error: &clap::Error) -> u8 {
    let code = error.exit_code().clamp(0, 255) as u8;
    match error.print() {
        Ok(()) => code,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => code,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "writing the message: {e}");
            1
        }
    }
}
