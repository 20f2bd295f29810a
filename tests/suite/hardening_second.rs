//! The second round of hostile use (issue "Hardening, second round"): reads bounded
//! whatever the file is, refusals before the work that would exhaust memory, exit codes
//! that say what happened, and stdout that carries only the data asked for.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use crate::support;
use crate::support::bin::{command, run, stderr};

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[track_caller]
fn assert_code(out: &Output, code: i32, expected: &str) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(code), "{err}");
    assert!(err.contains(expected), "expected {expected:?} in {err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// A device as an input file stops at the 64 MiB cap, quickly and with exit 2, for
/// every kind of input: a cloud, a bolt, a script.
#[test]
fn a_device_as_an_input_file_is_read_only_up_to_the_cap() {
    let dir = support::temp_dir("second-devices");
    let started = Instant::now();
    let out = run(
        "storm",
        &["--headless", "--cloud", "/dev/zero", "--out", arg(&dir)],
    );
    assert_code(&out, 2, "larger than 64 MiB");
    let out = run(
        "raytrace",
        &["--bolt", "/dev/zero", "--out", arg(&dir.join("z.png"))],
    );
    assert_code(&out, 2, "larger than 64 MiB");
    let out = run(
        "ex1",
        &["--headless", "--script", "/dev/zero", "--out", arg(&dir)],
    );
    assert_code(&out, 2, "larger than 64 MiB");
    assert!(started.elapsed() < Duration::from_secs(60));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Sends `signal` ("-INT") to `child` and waits for it to exit, failing past `limit`.
#[track_caller]
fn signal_and_wait(
    child: &mut std::process::Child,
    signal: &str,
    limit: Duration,
    what: &str,
) -> std::process::ExitStatus {
    let sent = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status;
        }
        assert!(
            started.elapsed() < limit,
            "{what}: still running {limit:?} after {signal}"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A FIFO that no one writes blocks its open; SIGINT ends the wait with exit 130, for
/// a cloud and for a bolt.
#[test]
fn sigint_ends_the_wait_for_a_fifo_with_no_writer() {
    let dir = support::temp_dir("second-fifo");
    let fifo = dir.join("input.fifo");
    let made = Command::new("mkfifo").arg(&fifo).status().unwrap();
    assert!(made.success());
    let image = dir.join("x.png");
    let runs = [
        (
            "storm",
            vec!["--headless", "--cloud", arg(&fifo), "--out", arg(&dir)],
        ),
        ("raytrace", vec!["--bolt", arg(&fifo), "--out", arg(&image)]),
    ];
    for (name, args) in runs {
        let mut child = command(name)
            .args(&args)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        assert!(
            child.try_wait().unwrap().is_none(),
            "{name}: waiting for a writer"
        );
        let status = signal_and_wait(&mut child, "-INT", Duration::from_secs(5), name);
        assert_eq!(status.code(), Some(130), "{name}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// 22,774 segments through the eye at 2048 x 2048: the lists' entries are counted
/// first and the render is refused before they are made.
#[test]
fn raytrace_refuses_lists_past_the_device_limit_before_making_them() {
    let dir = support::temp_dir("second-pairs");
    let bolt = dir.join("eye.json");
    let out = run(
        "bolt",
        &[
            "--model",
            "spark",
            "--start",
            "0,0.5,8",
            "--end",
            "0,0.5,6",
            "--mean-length",
            "1e-4",
            "--seed",
            "1",
            "--out",
            arg(&bolt),
        ],
    );
    support::bin::assert_success(&out);
    let started = Instant::now();
    let image = dir.join("x.png");
    let out = run(
        "raytrace",
        &[
            "--bolt",
            arg(&bolt),
            "--size",
            "2048x2048",
            "--out",
            arg(&image),
        ],
    );
    let err = stderr(&out);
    if out.status.success() {
        // A device whose storage buffers hold the lists renders them.
        assert!(image.exists(), "{err}");
    } else {
        assert!(err.contains("tile-segment pairs"), "{err}");
        assert!(!image.exists());
        assert!(started.elapsed() < Duration::from_secs(20), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn thread_counts_past_the_cap_are_refused() {
    let out = run(
        "raytrace",
        &[
            "--scene",
            "paper",
            "--cpu",
            "--threads",
            "10000",
            "--out",
            "/dev/null",
        ],
    );
    assert_code(&out, 2, "256");
}

/// An image to a pipe whose reader goes away ends quietly with exit 0.
#[test]
fn an_image_to_a_closed_pipe_ends_quietly() {
    let mut child = command("raytrace")
        .args([
            "--scene",
            "paper",
            "--size",
            "300x300",
            "--out",
            "/dev/stdout",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut head = [0u8; 10];
    child.stdout.take().unwrap().read_exact(&mut head).unwrap();
    assert_eq!(&head[1..4], b"PNG");
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    assert!(!stderr(&out).contains("error"), "{}", stderr(&out));
}

/// A full device is a runtime failure (1), not bad input (2), for every output.
#[test]
fn storm_write_failures_are_runtime_errors() {
    let dir = support::temp_dir("second-full");
    for flag in ["--save", "--export-obj", "--export-vdb"] {
        let out = run(
            "storm",
            &["--headless", flag, "/dev/full", "--out", arg(&dir)],
        );
        assert_code(&out, 1, "No space left on device");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A save is one storm file whatever the number of clouds (no numbered set to leave
/// stale), and it loads back whole.
#[test]
fn a_save_is_one_storm_file_that_loads_back_whole() {
    let dir = support::temp_dir("second-save");
    let cloud = dir.join("one.json");
    std::fs::write(
        &cloud,
        r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1}]}"#,
    )
    .unwrap();
    let save = dir.join("s.json");
    let again = dir.join("t.json");
    let frames = dir.join("frames");
    let three = [arg(&cloud); 3];
    let mut args = vec!["--headless", "--save", arg(&save), "--out", arg(&frames)];
    for c in three {
        args.extend(["--cloud", c]);
    }
    support::bin::assert_success(&run("storm", &args));
    let files = std::fs::read_dir(&dir).unwrap().count();
    assert_eq!(files, 3, "one.json, s.json and the frames folder");
    let out = run(
        "storm",
        &[
            "--headless",
            "--storm",
            arg(&save),
            "--save",
            arg(&again),
            "--out",
            arg(&frames),
        ],
    );
    support::bin::assert_success(&out);
    assert_eq!(
        std::fs::read_to_string(&save).unwrap(),
        std::fs::read_to_string(&again).unwrap()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Exposures up to f32's range saturate the bright parts: the image never turns black.
#[test]
fn a_huge_exposure_saturates_on_the_gpu() {
    let dir = support::temp_dir("second-exposure");
    let mut bright = Vec::new();
    for exposure in ["1", "1e25", "1e30"] {
        let path = dir.join(format!("e{exposure}.png"));
        let out = run(
            "raytrace",
            &[
                "--scene",
                "paper",
                "--size",
                "96x96",
                "--exposure",
                exposure,
                "--out",
                arg(&path),
            ],
        );
        support::bin::assert_success(&out);
        let image = image::open(&path).unwrap().to_rgb8();
        bright.push(image.pixels().filter(|p| p.0[0] > 200).count());
    }
    assert!(bright[0] > 0, "{bright:?}");
    assert!(
        bright[1] >= bright[0] && bright[2] == bright[1],
        "{bright:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_benchmark_of_too_few_frames_is_refused() {
    for frames in ["1", "2"] {
        let out = run("ex5b", &["--glow", "--benchmark", "--frames", frames]);
        assert_code(&out, 2, "--frames 10 or more");
        assert!(out.stdout.is_empty());
    }
}

/// Errors name the cloud file; a byte-order mark is fine, as in scripts.
#[test]
fn cloud_errors_name_their_file_and_a_byte_order_mark_is_accepted() {
    let dir = support::temp_dir("second-names");
    let good = dir.join("good.json");
    std::fs::write(
        &good,
        "\u{feff}{\"function\": \"wyvill\", \"balls\": [{\"center\": [0, 0, 0], \"radius\": 1}]}",
    )
    .unwrap();
    let bad = dir.join("third-bad.json");
    std::fs::write(
        &bad,
        r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": -1}]}"#,
    )
    .unwrap();
    let frames = dir.join("frames");
    let out = run(
        "storm",
        &["--headless", "--cloud", arg(&good), "--out", arg(&frames)],
    );
    support::bin::assert_success(&out);
    let out = run(
        "storm",
        &[
            "--headless",
            "--cloud",
            arg(&good),
            "--cloud",
            arg(&good),
            "--cloud",
            arg(&bad),
            "--out",
            arg(&frames),
        ],
    );
    assert_code(&out, 2, "third-bad.json");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// An OBJ on stdout is all that stdout carries: the frame's path goes to stderr.
#[test]
fn an_export_on_stdout_is_all_stdout_carries() {
    let dir = support::temp_dir("second-stdout");
    let out = run(
        "storm",
        &[
            "--headless",
            "--export-obj",
            "/dev/stdout",
            "--out",
            arg(&dir),
        ],
    );
    support::bin::assert_success(&out);
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap_or_default();
    assert!(last.starts_with("f "), "the OBJ ends with a face: {last:?}");
    assert!(!text.contains(".png"));
    assert!(stderr(&out).contains("storm-0000.png"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Nothing goes to stdout when the image cannot be written.
#[test]
fn a_failed_image_write_prints_nothing_on_stdout() {
    let out = run(
        "raytrace",
        &["--scene", "paper", "--size", "64x64", "--out", "/dev/full"],
    );
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        out.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
}

/// A ball far below the grid's resolution gives an empty mesh, and storm says why.
#[test]
fn a_cloud_with_no_surface_is_explained() {
    let dir = support::temp_dir("second-tiny");
    let cloud = dir.join("tiny.json");
    std::fs::write(
        &cloud,
        r#"{"function": "wyvill", "balls": [{"center": [0, 0, 0], "radius": 1e-30}]}"#,
    )
    .unwrap();
    let out = run(
        "storm",
        &["--headless", "--cloud", arg(&cloud), "--out", arg(&dir)],
    );
    support::bin::assert_success(&out);
    assert!(stderr(&out).contains("no surface"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `count` balls of radius `radius` at seeded random places in a cube of side
/// `side`, as a cloud file at grid `grid`.
fn scattered_cloud(path: &Path, count: usize, side: f32, radius: f32, grid: u32) {
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut unit = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let balls: Vec<String> = (0..count)
        .map(|_| {
            let [x, y, z] = [unit(), unit(), unit()].map(|u| (u - 0.5) * side);
            format!(r#"{{"center": [{x}, {y}, {z}], "radius": {radius}}}"#)
        })
        .collect();
    let text = format!(
        r#"{{"function": "wyvill", "grid": {grid}, "balls": [{}]}}"#,
        balls.join(",")
    );
    std::fs::write(path, text).unwrap();
}

/// SIGINT and SIGTERM stop storm while it meshes a cloud whose every grid point sums
/// 300 balls (seconds of work): exit 130 within a second, saying what was
/// interrupted, and no frame or save is written.
#[test]
fn storm_stops_its_long_work_at_sigint_and_sigterm() {
    let dir = support::temp_dir("second-stop");
    let cloud = dir.join("heavy.json");
    let ball = r#"{"center": [0, 0, 0], "radius": 2}"#;
    std::fs::write(
        &cloud,
        format!(
            r#"{{"function": "wyvill", "grid": 200, "balls": [{}]}}"#,
            vec![ball; 300].join(",")
        ),
    )
    .unwrap();
    let save = dir.join("saved.json");
    let frames = dir.join("frames");
    for signal in ["-INT", "-TERM"] {
        let mut child = command("storm")
            .args(["--headless", "--cloud", arg(&cloud), "--grow", "2"])
            .args(["--save", arg(&save), "--out", arg(&frames)])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        assert!(child.try_wait().unwrap().is_none(), "still meshing");
        let status = signal_and_wait(&mut child, signal, Duration::from_secs(1), signal);
        let mut err = String::new();
        child
            .stderr
            .take()
            .unwrap()
            .read_to_string(&mut err)
            .unwrap();
        assert_eq!(status.code(), Some(130), "{signal}: {err}");
        assert!(err.contains("interrupted while"), "{signal}: {err}");
        assert!(
            !save.exists() && !frames.exists(),
            "{signal}: nothing written"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// 3,000 scattered balls at grid 300 grow to 23,816 and then 59,289; a third round
/// would pass the 100,000-ball limit. It is refused before it runs, saying which
/// round and how many balls it would add, and the two rounds before it are saved.
#[test]
fn a_growth_round_past_the_ball_limit_is_refused_and_the_rounds_before_kept() {
    let dir = support::temp_dir("second-limit");
    let cloud = dir.join("scattered.json");
    scattered_cloud(&cloud, 3000, 40.0, 0.5, 300);
    let save = dir.join("grown.json");
    let out = run(
        "storm",
        &[
            "--headless",
            "--cloud",
            arg(&cloud),
            "--grow",
            "3",
            "--size",
            "64x64",
            "--save",
            arg(&save),
            "--out",
            arg(&dir.join("frames")),
        ],
    );
    let err = stderr(&out);
    support::bin::assert_success(&out);
    assert!(
        err.contains("growth round 3 of 3 was not run")
            && err.contains("would add")
            && err.contains("the clouds after round 2 are kept"),
        "{err}"
    );
    let saved = std::fs::read_to_string(&save).unwrap();
    let balls = saved.matches("\"radius\"").count();
    assert!((20_000..100_000).contains(&balls), "{balls} balls saved");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// 300 wheel notches on a selected ball: past the 100,000 radius limit every further
/// notch is refused, and the refusal is said once, not a line a notch.
#[test]
fn a_refused_edit_is_said_once() {
    let dir = support::temp_dir("second-refusals");
    let cloud = dir.join("one.json");
    std::fs::write(
        &cloud,
        r#"{"function": "wyvill", "grid": 16, "balls": [{"center": [0, 0, 0], "radius": 1}]}"#,
    )
    .unwrap();
    let mut script = String::from("0.0 move 160 90\n0.0 button right down\n0.0 button right up\n");
    script.push_str(&"0.0 wheel 1\n".repeat(300));
    let path = dir.join("wheel.txt");
    std::fs::write(&path, script).unwrap();
    let out = run(
        "storm",
        &[
            "--headless",
            "--cloud",
            arg(&cloud),
            "--script",
            arg(&path),
            "--size",
            "320x180",
            "--out",
            arg(&dir.join("frames")),
        ],
    );
    support::bin::assert_success(&out);
    let err = stderr(&out);
    assert_eq!(err.matches("edit was not made").count(), 1, "{err}");
    assert!(err.contains("at most 100000"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A ball of radius 40 at the origin and one at [30, 0, 0] both fill the start view:
/// the camera frames what is loaded (it showed only sky and only the axes).
#[test]
fn the_start_camera_frames_large_and_off_origin_clouds() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("second-framing");
    for (name, ball) in [
        ("large", r#"{"center": [0, 0, 0], "radius": 40}"#),
        ("off-origin", r#"{"center": [30, 0, 0], "radius": 1}"#),
    ] {
        let cloud = dir.join(format!("{name}.json"));
        std::fs::write(
            &cloud,
            format!(r#"{{"function": "wyvill", "balls": [{ball}]}}"#),
        )
        .unwrap();
        let frames = dir.join(name);
        let out = run(
            "storm",
            &[
                "--headless",
                "--cloud",
                arg(&cloud),
                "--size",
                "160x90",
                "--out",
                arg(&frames),
            ],
        );
        support::bin::assert_success(&out);
        let image = image::open(frames.join("storm-0000.png"))
            .unwrap()
            .to_rgba8();
        // The sky is one colour: the corner's.
        let sky = *image.get_pixel(0, 0);
        let cloud = image
            .pixels()
            .filter(|p| (0..3).any(|c| p[c].abs_diff(sky[c]) > 30))
            .count();
        let share = cloud as f64 / f64::from(image.width() * image.height());
        assert!(share > 0.05, "{name}: the cloud covers {share} of the view");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// One segment from -1e6 to 1e6 across the view (the loader's limit) lights every
/// column, and the GPU and the CPU agree on every pixel: segments are cut to the box
/// about the eye first (it lit 58 dotted columns, and the two differed from 1e5 on).
#[test]
fn a_segment_to_the_coordinate_limit_renders_whole_on_gpu_and_cpu() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("second-long");
    let bolt = dir.join("long.json");
    std::fs::write(
        &bolt,
        r#"{"segments": [{"start": [-1e6, 0.5, 0], "end": [1e6, 0.5, 0], "radius": 0.02}]}"#,
    )
    .unwrap();
    let mut images = Vec::new();
    for (name, extra) in [("gpu", None), ("cpu", Some("--cpu"))] {
        let out_path = dir.join(format!("{name}.png"));
        let mut args = vec![
            "--bolt",
            arg(&bolt),
            "--no-scene",
            "--size",
            "200x200",
            "--out",
            arg(&out_path),
        ];
        args.extend(extra);
        support::bin::assert_success(&run("raytrace", &args));
        let image = image::open(&out_path).unwrap().to_rgb8();
        let lit = (0..image.width())
            .filter(|&x| {
                (0..image.height()).any(|y| image.get_pixel(x, y).0.iter().any(|&c| c > 60))
            })
            .count();
        assert_eq!(lit, 200, "{name}: every column shows the channel");
        images.push(image);
    }
    assert!(images[0] == images[1], "the GPU and the CPU agree");
    std::fs::remove_dir_all(&dir).unwrap();
}
