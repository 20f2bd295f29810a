//! Long work's progress and its stop flag, shared between the thread doing the work
//! and whoever waits on it (a progress bar, a window's panel, a signal handler).

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// How far long work has got, in units it counts as it learns of them (planes of the
/// field, chunks to mesh, triangles to grow on), and whether it was asked to stop.
/// Work that sees the stop returns `CloudError::Stopped` within one unit.
#[derive(Debug, Default)]
pub struct Progress {
    done: AtomicU64,
    total: AtomicU64,
    stop: AtomicBool,
}

impl Progress {
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the work to stop.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::SeqCst);
    }

    /// Whether a stop was asked for.
    pub fn stopped(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// The units done and the units known so far.
    pub fn counts(&self) -> (u64, u64) {
        (
            self.done.load(Ordering::Relaxed),
            self.total.load(Ordering::Relaxed),
        )
    }

    /// The share done, 0 to 1 (0 before any unit is known).
    pub fn fraction(&self) -> f32 {
        let (done, total) = self.counts();
        if total == 0 {
            0.0
        } else {
            (done as f64 / total as f64).min(1.0) as f32
        }
    }

    /// `units` more units of work are known.
    pub(crate) fn expect(&self, units: u64) {
        self.total.fetch_add(units, Ordering::Relaxed);
    }

    /// `units` units are done.
    pub(crate) fn advance(&self, units: u64) {
        self.done.fetch_add(units, Ordering::Relaxed);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fraction_follows_the_counts_and_the_stop_sticks() {
        let p = Progress::new();
        assert_eq!(p.fraction(), 0.0);
        p.expect(4);
        p.advance(1);
        assert_eq!(p.fraction(), 0.25);
        p.advance(9);
        assert_eq!(p.fraction(), 1.0);
        assert!(!p.stopped());
        p.stop();
        assert!(p.stopped());
    }
}
