//! The programs' command line: bad input gets a clear message and a non-zero exit,
//! never a panic; a headless run writes its PNGs and prints where.

use crate::support;

use std::process::{Command, Output};

use support::bin::{self, stderr};

fn ex1(args: &[&str]) -> Output {
    bin::run("ex1", args)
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
        (&["--out"], "a value is required for '--out <DIR>'"),
    ] {
        let out = ex1(args);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expected),
            "{args:?}: message should mention {expected:?}: {err}"
        );
        assert!(
            err.contains("--help"),
            "{args:?}: the message points to --help: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    }
}

#[test]
fn help_exits_0() {
    let out = ex1(&["--help"]);
    support::bin::assert_success(&out);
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
    support::bin::assert_success(&out);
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

fn pngs(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".png"))
        .collect();
    names.sort();
    names
}

#[test]
fn a_bad_script_line_is_named_and_nothing_is_rendered() {
    let dir = support::temp_dir("bad-script");
    let script = dir.join("bad.txt");
    std::fs::write(&script, "# fine\n0.5 key F2\n1.0 key Q\n").unwrap();
    let out = ex1(&[
        "--headless",
        "--out",
        dir.to_str().unwrap(),
        "--script",
        script.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("line 3") && err.contains("unknown key"),
        "{err}"
    );
    assert!(pngs(&dir).is_empty(), "nothing rendered: {:?}", pngs(&dir));
    let missing = ex1(&["--headless", "--script", "/nonexistent/script.txt"]);
    assert_eq!(missing.status.code(), Some(2), "{}", stderr(&missing));
    assert!(stderr(&missing).contains("/nonexistent/script.txt"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scripted_headless_run_takes_screenshots_and_stops_on_escape() {
    let dir = support::temp_dir("script-run");
    let script = dir.join("s.txt");
    std::fs::write(&script, "0.1 key F12\n0.25 key F12\n0.5 key Escape\n").unwrap();
    let out = ex1(&[
        "--headless",
        "--size",
        "64x48",
        "--frames",
        "30",
        "--fps",
        "10",
        "--out",
        dir.to_str().unwrap(),
        "--script",
        script.to_str().unwrap(),
    ]);
    let err = stderr(&out);
    if out.status.code() == Some(1) && err.contains("Vulkan") && std::env::var("CI").is_err() {
        return eprintln!("skipping: {err}");
    }
    assert_eq!(
        out.status.code(),
        Some(0),
        "Escape ends the run with success: {err}"
    );
    let names = pngs(&dir);
    let frames: Vec<_> = names.iter().filter(|n| n.starts_with("ex1-")).collect();
    assert_eq!(
        frames.len(),
        5,
        "frames at 0.0 to 0.4 s, then Escape at 0.5: {names:?}"
    );
    assert!(
        names.contains(&"screenshot-ex1-1.png".to_string())
            && names.contains(&"screenshot-ex1-2.png".to_string()),
        "{names:?}"
    );
    let shot = image::open(dir.join("screenshot-ex1-1.png"))
        .unwrap()
        .to_rgba8();
    let frame = image::open(dir.join("ex1-0001.png")).unwrap().to_rgba8();
    assert!(
        shot == frame,
        "the F12 at 0.1 s captures the frame at 0.1 s"
    );
    let printed = String::from_utf8_lossy(&out.stdout);
    assert!(printed.contains("screenshot: "), "{printed}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn benchmark_prints_its_table_and_summary_line() {
    let out = ex1(&["--benchmark", "--frames", "12", "--size", "64x48"]);
    let err = stderr(&out);
    if out.status.code() == Some(1) && err.contains("Vulkan") && std::env::var("CI").is_err() {
        return eprintln!("skipping: {err}");
    }
    support::bin::assert_success(&out);
    let printed = String::from_utf8_lossy(&out.stdout);
    assert!(printed.contains("| wall (frame to frame) |"), "{printed}");
    let last = printed.lines().last().unwrap();
    let values: Vec<f64> = last
        .split(' ')
        .map(|field| {
            let (_, value) = field.split_once('=').expect("key=value");
            value.parse().expect("a number")
        })
        .collect();
    assert!(
        last.starts_with("frame_ms=") && last.contains(" gpu_ms=") && last.contains(" cpu_ms=")
    );
    assert_eq!(values.len(), 3, "{last}");
    assert!(values[0] > 0.0 && values[2] > 0.0, "{last}");
    assert!(!err.contains("validation"), "{err}");
}

/// `FRANKENLAB_DEVICE` is an index or a name (whole, or its first words): digits
/// that merely occur in the device's name pick nothing, and a choice that matches
/// no device is bad input naming the devices there are.
#[test]
fn the_device_is_chosen_by_index_or_name_and_a_bad_choice_exits_2() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("device-choice");
    let run = |value: &str| {
        Command::new(env!("CARGO_BIN_EXE_ex1"))
            .args(["--headless", "--size", "16x16", "--out"])
            .arg(&dir)
            .env("FRANKENLAB_DEVICE", value)
            .env("FRANKENLAB_VALIDATION", "1")
            .output()
            .unwrap()
    };
    for good in ["0", "llvmpipe", "LLVMPIPE"] {
        let out = run(good);
        assert_eq!(out.status.code(), Some(0), "{good}: {}", stderr(&out));
    }
    for bad in ["15", "99", "llvm", "pipe"] {
        let out = run(bad);
        let err = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(
            err.contains("FRANKENLAB_DEVICE") && err.contains("0: llvmpipe"),
            "{bad}: {err}"
        );
    }
}

/// The loader's own note that VK_INSTANCE_LAYERS enabled the validation layer is not
/// a validation message: a clean run still exits 0.
#[test]
fn layers_enabled_from_the_environment_are_not_a_validation_failure() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("instance-layers");
    let out = bin::command("ex1")
        .args(["--headless", "--size", "16x16", "--out"])
        .arg(&dir)
        .env("VK_INSTANCE_LAYERS", "VK_LAYER_KHRONOS_validation")
        .output()
        .unwrap();
    bin::assert_success(&out);
}
