//! A private Xvfb server and xdotool, for tests of real windows.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

pub struct Xvfb {
    child: Child,
    pub display: String,
}

impl Xvfb {
    /// Starts Xvfb on a free display. Outside CI, `None` (with a note) when Xvfb is
    /// not installed; in CI that is a failure.
    pub fn start() -> Option<Self> {
        // -displayfd makes Xvfb pick a free display itself and print its number, so
        // tests running side by side never race for one.
        let child = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1600x1000x24",
                "-nolisten",
                "tcp",
                // An X server resets when its last client leaves; a program started
                // during the reset cannot connect ("Failed to open connection to X
                // server", seen once in CI between two programs of one test).
                "-noreset",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn();
        let mut child = match child {
            Ok(c) => c,
            Err(e) if super::in_ci() => panic!("CI=true and Xvfb cannot start: {e}"),
            Err(e) => {
                eprintln!("skipping: Xvfb not available ({e}); install xvfb");
                return None;
            }
        };
        let mut line = String::new();
        let stdout = child.stdout.take().expect("piped stdout");
        BufReader::new(stdout)
            .read_line(&mut line)
            .expect("reading Xvfb's display number");
        let number: u32 = line
            .trim()
            .parse()
            .unwrap_or_else(|_| panic!("Xvfb printed {line:?}"));
        Some(Self {
            child,
            display: format!(":{number}"),
        })
    }

    /// Runs xdotool on this display and returns its stdout.
    pub fn xdotool(&self, args: &[&str]) -> Result<String, String> {
        let out = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .output()
            .map_err(|e| format!("xdotool: {e}"))?;
        if out.status.success() {
            Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
        } else {
            Err(String::from_utf8_lossy(&out.stderr).into_owned())
        }
    }

    /// The id of the first window whose name matches `pattern`, waiting for it.
    pub fn wait_for_window(&self, pattern: &str) -> String {
        wait_for("the window", Duration::from_secs(60), || {
            self.xdotool(&["search", "--name", pattern])
                .ok()
                .and_then(|ids| ids.lines().next().map(str::to_string))
        })
    }

    pub fn window_name(&self, id: &str) -> String {
        self.xdotool(&["getwindowname", id]).unwrap_or_default()
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Polls `probe` every 50 ms until it gives a value, panicking after `limit`.
pub fn wait_for<T>(what: &str, limit: Duration, mut probe: impl FnMut() -> Option<T>) -> T {
    let start = Instant::now();
    loop {
        if let Some(v) = probe() {
            return v;
        }
        assert!(
            start.elapsed() < limit,
            "timed out after {limit:?} waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}
