use std::sync::Mutex;
use std::sync::atomic::{AtomicU32, Ordering};

/// What the validation layer said: counts of warnings and errors and the first
/// messages in full. The debug messenger writes it; tests and programs read it at exit.
#[derive(Debug, Default)]
pub struct ValidationLog {
    warnings: AtomicU32,
    errors: AtomicU32,
    messages: Mutex<Vec<String>>,
}

const KEPT_MESSAGES: usize = 32;

impl ValidationLog {
    pub(crate) fn record(&self, is_error: bool, message: String) {
        let counter = if is_error {
            &self.errors
        } else {
            &self.warnings
        };
        counter.fetch_add(1, Ordering::Relaxed);
        if let Ok(mut messages) = self.messages.lock()
            && messages.len() < KEPT_MESSAGES
        {
            messages.push(message);
        }
    }

    pub fn warnings(&self) -> u32 {
        self.warnings.load(Ordering::Relaxed)
    }

    pub fn errors(&self) -> u32 {
        self.errors.load(Ordering::Relaxed)
    }

    /// Warnings plus errors.
    pub fn count(&self) -> u32 {
        self.warnings() + self.errors()
    }

    /// The first messages, in the order they arrived.
    pub fn messages(&self) -> Vec<String> {
        self.messages.lock().map(|m| m.clone()).unwrap_or_default()
    }
}
