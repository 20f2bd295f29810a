//! The workspace's binaries run as a user would, headless: the validation layer on
//! (it fails the run with exit 3 on any message) and no display.

use std::process::{Command, Output};

/// The built binary `name`.
pub fn path(name: &str) -> &'static str {
    match name {
        "ex1" => env!("CARGO_BIN_EXE_ex1"),
        "ex2" => env!("CARGO_BIN_EXE_ex2"),
        "ex3" => env!("CARGO_BIN_EXE_ex3"),
        "ex4" => env!("CARGO_BIN_EXE_ex4"),
        "ex5a" => env!("CARGO_BIN_EXE_ex5a"),
        "ex5b" => env!("CARGO_BIN_EXE_ex5b"),
        "ex5c" => env!("CARGO_BIN_EXE_ex5c"),
        "bolt" => env!("CARGO_BIN_EXE_bolt"),
        "raytrace" => env!("CARGO_BIN_EXE_raytrace"),
        "storm" => env!("CARGO_BIN_EXE_storm"),
        other => panic!("no binary {other}"),
    }
}

/// `name` with validation on and no display, ready for arguments.
pub fn command(name: &str) -> Command {
    let mut command = Command::new(path(name));
    command
        .env("FRANKENLAB_VALIDATION", "1")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY");
    command
}

/// Runs `name` with `args` to the end.
pub fn run(name: &str, args: &[&str]) -> Output {
    command(name)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("running {name}: {e}"))
}

pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The run succeeded (exit 0); else its stderr is the failure.
#[track_caller]
pub fn assert_success(out: &Output) {
    assert_eq!(out.status.code(), Some(0), "{}", stderr(out));
}
