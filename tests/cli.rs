//! The programs' command line: bad input gets a clear message and a non-zero exit,
//! never a panic; a headless run writes its PNGs and prints where.

use std::process::{Command, Output};

fn ex1(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ex1"))
        .args(args)
        .env("FRANKENLAB_VALIDATION", "1")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("running ex1")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn bad_arguments_exit_2_with_a_message() {
    for (args, expected) in [
        (&["--size", "0x0"][..], "--size"),
        (&["--size", "banana"], "banana"),
        (&["--frames", "-3"], "-3"),
        (&["--frames", "0"], "--frames"),
        (&["--fps", "nan"], "--fps"),
        (&["--at", "-2"], "--at"),
        (&["--seed", "x"], "--seed"),
        (&["--frobnicate"], "--frobnicate"),
        (&["--out"], "--out needs a value"),
    ] {
        let out = ex1(args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expected),
            "{args:?}: message should mention {expected:?}: {err}"
        );
        assert!(
            err.contains("usage:"),
            "{args:?}: usage should follow: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    }
}

#[test]
fn help_exits_0() {
    let out = ex1(&["--help"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("--headless"));
}

#[test]
fn windowed_without_a_display_says_how_to_run_headless() {
    let out = ex1(&[]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no display") && err.contains("--headless"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn headless_writes_numbered_pngs_and_prints_their_paths() {
    let dir = std::env::temp_dir().join(format!("frankenlab-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let out = ex1(&[
        "--headless",
        "--size",
        "96x64",
        "--frames",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    if out.status.code() == Some(1) && err.contains("Vulkan") && std::env::var("CI").is_err() {
        eprintln!("skipping: {err}");
        return;
    }
    assert_eq!(out.status.code(), Some(0), "{err}");
    let printed = String::from_utf8_lossy(&out.stdout);
    for i in 0..3 {
        let path = dir.join(format!("ex1-{i:04}.png"));
        assert!(printed.contains(path.to_str().unwrap()), "{printed}");
        let image = image::open(&path).unwrap();
        assert_eq!((image.width(), image.height()), (96, 64));
    }
    assert!(!err.contains("validation"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unwritable_out_dir_is_an_error() {
    let out = ex1(&[
        "--headless",
        "--size",
        "32x32",
        "--out",
        "/proc/frankenlab-cannot-write",
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("/proc/frankenlab-cannot-write"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn no_vulkan_driver_is_a_clear_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_ex1"))
        .args([
            "--headless",
            "--size",
            "32x32",
            "--out",
            std::env::temp_dir().to_str().unwrap(),
        ])
        .env("VK_DRIVER_FILES", "/nonexistent/frankenlab-no-driver.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/frankenlab-no-driver.json")
        .env("FRANKENLAB_VALIDATION", "0")
        .output()
        .unwrap();
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("Vulkan") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
