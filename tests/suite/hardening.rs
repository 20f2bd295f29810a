//! Hostile use of the programs, as docs/ROBUSTNESS.md promises:
//! extreme times and sizes are refused at once or cost what an ordinary frame costs;
//! no bolt has a non-finite number; a closed pipe ends a run quietly and a full
//! device is an error; concurrent runs, full disks and Ctrl+C leave only whole PNGs.

use crate::support;

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn program(name: &str) -> Command {
    support::bin::command(name)
}

fn run(name: &str, args: &[&str]) -> (Output, Duration) {
    let started = Instant::now();
    let out = program(name)
        .args(args)
        .output()
        .expect("running the program");
    (out, started.elapsed())
}

/// The run's stderr, which must hold no validation message (every run renders with
/// the layer, synchronization validation included).
fn stderr(out: &Output) -> String {
    let text = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!text.contains("vulkan validation"), "{text}");
    text
}

fn vulkan_missing(out: &Output) -> bool {
    let missing = out.status.code() == Some(1) && stderr(out).contains("Vulkan");
    if missing && std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!("CI=true and no Vulkan: {}", stderr(out));
    }
    missing
}

/// Every file in `dir`: each must be a whole PNG, and none a temporary.
fn only_whole_pngs(dir: &Path) -> usize {
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        assert!(
            name.ends_with(".png") && !name.starts_with('.'),
            "a leftover in {}: {name}",
            dir.display()
        );
        image::open(&path).unwrap_or_else(|e| panic!("{name} is not a whole PNG: {e}"));
        count += 1;
    }
    count
}

fn assert_bad_input(out: &Output, expected: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains(expected), "expected {expected:?} in {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.stdout.is_empty());
}

#[test]
fn simulated_times_out_of_range_are_refused_with_the_range() {
    let (out, _) = run("ex5c", &["--headless", "--at", "1e16", "--frames", "1"]);
    assert_bad_input(&out, "from 0 to 1000000000");
    let (out, _) = run("ex5c", &["--headless", "--fps", "1e-8", "--frames", "3"]);
    assert_bad_input(&out, "from 0.01 to 100000");
}

#[test]
fn a_late_frame_costs_what_an_early_one_does() {
    let dir = support::temp_dir("hard-late");
    let out_dir = dir.to_str().unwrap();
    let frame = |at: &str| {
        run(
            "ex5c",
            &[
                "--headless",
                "--size",
                "32x32",
                "--at",
                at,
                "--out",
                out_dir,
            ],
        )
    };
    let (early, early_time) = frame("0");
    if vulkan_missing(&early) {
        return;
    }
    let (late, late_time) = frame("1e9");
    support::bin::assert_success(&late);
    assert!(
        late_time < early_time * 3 + Duration::from_secs(2),
        "--at 1e9 took {late_time:?} against {early_time:?} at 0"
    );
    let (slow, _) = frame("0");
    support::bin::assert_success(&slow);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn huge_spline_resolutions_are_refused_before_allocating() {
    for resolution in ["18446744073709551615", "1000000000", "100000000"] {
        let (out, took) = run("bolt", &["--model", "spline", "--resolution", resolution]);
        assert_bad_input(&out, "resolution");
        assert!(took < Duration::from_secs(5), "{resolution}: {took:?}");
    }
}

#[test]
fn geometry_beyond_f32_is_refused_and_no_bolt_prints_nan() {
    for args in [
        &["--end", "1e30,0,0"][..],
        &["--end", "1e30,0,0", "--format", "obj"],
        &[
            "--model",
            "paper",
            "--start",
            "0,3e19,0",
            "--end",
            "0,-3e19,0",
        ],
        &["--model", "branching", "--mean-length", "1e30"],
    ] {
        let (out, _) = run("bolt", args);
        assert_bad_input(&out, "at most");
        assert!(
            !stderr(&out).contains("Usage"),
            "usage only for argument errors: {}",
            stderr(&out)
        );
    }
}

#[test]
fn an_inverted_branch_range_is_refused_at_once_for_every_model() {
    for model in ["branching", "paper", "spline"] {
        let (out, took) = run("bolt", &["--model", model, "--branch-range", "5,3"]);
        assert_bad_input(&out, "above its maximum");
        assert!(took < Duration::from_secs(2), "{model}: {took:?}");
    }
}

#[test]
fn a_closed_pipe_ends_the_run_quietly() {
    let dir = support::temp_dir("hard-pipe");
    let mut child = program("ex1")
        .args(["--headless", "--frames", "50", "--size", "32x32", "--out"])
        .arg(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    {
        use std::io::BufRead;
        let mut lines = std::io::BufReader::new(child.stdout.take().unwrap());
        lines.read_line(&mut first).unwrap();
    }
    let out = child.wait_with_output().unwrap();
    if vulkan_missing(&out) {
        return;
    }
    support::bin::assert_success(&out);
    assert!(first.contains("ex1-0000.png"), "{first}");
    assert!(!stderr(&out).contains("panicked"), "{}", stderr(&out));
    only_whole_pngs(&dir);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    for name in ["ex1", "bolt"] {
        let out = program(name)
            .arg("--help")
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{name}: {}", stderr(&out));
        assert!(stderr(&out).contains("No space left"), "{}", stderr(&out));
        assert!(!stderr(&out).contains("panicked"));
    }
}

/// The start-up line and other notes go to stderr; a stderr that cannot be written
/// loses them and the run goes on (exit 0 with its frame written), where
/// `eprintln!` panicked (exit 101).
#[test]
fn a_full_stderr_loses_the_notes_and_the_run_goes_on() {
    let dir = support::temp_dir("hard-full-stderr");
    let out = program("ex1")
        .args(["--headless", "--size", "32x32", "--out"])
        .arg(&dir)
        .stderr(std::fs::File::create("/dev/full").unwrap())
        .output()
        .unwrap();
    if !std::env::var("CI").is_ok_and(|v| v == "true") && out.status.code() == Some(1) {
        return; // no Vulkan driver here (the note saying so was lost)
    }
    support::bin::assert_success(&out);
    assert_eq!(only_whole_pngs(&dir), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn four_runs_into_one_folder_all_succeed() {
    let dir = support::temp_dir("hard-concurrent");
    let children: Vec<_> = (0..4)
        .map(|seed| {
            program("ex1")
                .args(["--headless", "--frames", "4", "--size", "48x32", "--seed"])
                .arg(seed.to_string())
                .arg("--out")
                .arg(&dir)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for child in children {
        let out = child.wait_with_output().unwrap();
        if vulkan_missing(&out) {
            return;
        }
        support::bin::assert_success(&out);
    }
    assert_eq!(
        only_whole_pngs(&dir),
        4,
        "the four runs wrote the same four names"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_full_disk_is_an_error_that_leaves_no_partial_file() {
    let dir = support::temp_dir("hard-full-disk");
    // A file size limit stands in for a full disk: writes past 16 KiB fail with EFBIG
    // (SIGXFSZ ignored, as a full disk gives ENOSPC rather than a signal).
    let out = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "trap '' XFSZ; ulimit -f 16; exec '{}' --headless --size 512x512 --out '{}'",
            env!("CARGO_BIN_EXE_ex1"),
            dir.display()
        ))
        .env("FRANKENLAB_VALIDATION", "1")
        .output()
        .unwrap();
    if vulkan_missing(&out) {
        return;
    }
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stderr(&out).contains("ex1-0000.png"), "{}", stderr(&out));
    assert_eq!(only_whole_pngs(&dir), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sigint_and_sigterm_stop_at_a_frame_boundary_with_whole_frames() {
    for signal in ["-INT", "-TERM"] {
        let dir = support::temp_dir(&format!("hard-signal{signal}"));
        let mut child = program("ex1")
            .args([
                "--headless",
                "--frames",
                "100000",
                "--size",
                "64x48",
                "--out",
            ])
            .arg(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let started = Instant::now();
        while std::fs::read_dir(&dir).unwrap().count() < 3 {
            if let Some(status) = child.try_wait().unwrap() {
                let out = child.wait_with_output().unwrap();
                if vulkan_missing(&out) {
                    return;
                }
                panic!("ended early: {status:?} {}", stderr(&out));
            }
            assert!(started.elapsed() < Duration::from_secs(60), "no frames");
            std::thread::sleep(Duration::from_millis(20));
        }
        let killed = Command::new("kill")
            .arg(signal)
            .arg(child.id().to_string())
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(130), "{signal}: {}", stderr(&out));
        assert!(stderr(&out).contains("interrupted"), "{}", stderr(&out));
        assert!(only_whole_pngs(&dir) >= 3);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn environment_values_outside_the_documented_ones_are_refused() {
    for (name, value, expected) in [
        ("FRANKENLAB_MSAA", "3", "1, 2 or 4"),
        ("FRANKENLAB_MSAA", "8", "1, 2 or 4"),
        ("FRANKENLAB_DETAIL", "low", "full or reduced"),
        ("FRANKENLAB_VALIDATION", "yes", "FRANKENLAB_VALIDATION"),
    ] {
        let out = program("ex1")
            .args(["--headless", "--size", "16x16", "--out"])
            .arg(std::env::temp_dir())
            .env(name, value)
            .output()
            .unwrap();
        assert_bad_input(&out, expected);
    }
}

#[test]
fn scripts_with_a_bom_run_and_hostile_lines_are_named_briefly() {
    let dir = support::temp_dir("hard-scripts");
    let bom = dir.join("bom.txt");
    std::fs::write(&bom, b"\xEF\xBB\xBF0 key F2 # \xFF comment\n").unwrap();
    let (out, _) = run(
        "ex1",
        &[
            "--headless",
            "--size",
            "16x16",
            "--out",
            dir.to_str().unwrap(),
            "--script",
            bom.to_str().unwrap(),
        ],
    );
    if !vulkan_missing(&out) {
        support::bin::assert_success(&out);
    }
    let long = dir.join("long.txt");
    std::fs::write(&long, format!("0 key F2\n1 {}\n", "z".repeat(10_000_000))).unwrap();
    let (out, _) = run("ex1", &["--headless", "--script", long.to_str().unwrap()]);
    assert_bad_input(&out, "line 2");
    assert!(
        stderr(&out).len() < 400,
        "{} bytes of error",
        stderr(&out).len()
    );
    let wheel = dir.join("wheel.txt");
    std::fs::write(&wheel, "0.01 wheel -3e38\n").unwrap();
    let (out, _) = run("ex1", &["--headless", "--script", wheel.to_str().unwrap()]);
    assert_bad_input(&out, "line 1");
    std::fs::remove_dir_all(&dir).unwrap();
}
