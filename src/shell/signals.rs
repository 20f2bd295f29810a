//! Ctrl+C (SIGINT) and SIGTERM: the run stops at the next frame boundary, finishes
//! the frames in flight and writes them, so only whole frames are left behind.

use std::sync::atomic::{AtomicBool, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);

/// The run was interrupted: exit code 130.
#[derive(Debug, thiserror::Error)]
#[error("interrupted; the frames finished so far were written")]
pub struct Interrupted;

/// A stop ended long work before it finished (exit code 130): what it was doing.
#[derive(Debug, thiserror::Error)]
#[error("interrupted while {0}; nothing was written")]
pub struct InterruptedWhile(pub String);

/// Installs the handler (once a process; later calls do nothing).
pub fn install() {
    let _ = ctrlc::set_handler(|| STOP.store(true, Ordering::SeqCst));
}

/// Whether a stop was asked for.
pub fn stop_requested() -> bool {
    STOP.load(Ordering::SeqCst)
}
