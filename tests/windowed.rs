//! The programs in a real window under Xvfb, driven by xdotool (focus first, then
//! keys: winit ignores synthetic events sent to a window). ex1 in depth: keys, a drag
//! and the wheel change what F12 captures; the window survives resizes down to 1x1, a
//! minimise and a resize storm. Every program: keys, a resize, F12 and Escape, exit 0
//! with the validation layer (synchronization validation included) silent; ex5a to
//! ex5c also with G, the compute glow.

mod support;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use image::RgbaImage;
use support::xvfb::{Xvfb, wait_for};

/// One window test at a time: Xvfb servers started side by side with `-displayfd`
/// were seen to lose each other's connections (a program then fails to open its
/// display), and two cores gain nothing from running them together.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner())
}

struct Running {
    name: &'static str,
    child: Child,
    window: String,
    out: PathBuf,
    log: PathBuf,
    shots: u32,
}

/// The binary of each program.
const PROGRAMS: [(&str, &str); 8] = [
    ("ex1", env!("CARGO_BIN_EXE_ex1")),
    ("ex2", env!("CARGO_BIN_EXE_ex2")),
    ("ex3", env!("CARGO_BIN_EXE_ex3")),
    ("ex4", env!("CARGO_BIN_EXE_ex4")),
    ("ex5a", env!("CARGO_BIN_EXE_ex5a")),
    ("ex5b", env!("CARGO_BIN_EXE_ex5b")),
    ("ex5c", env!("CARGO_BIN_EXE_ex5c")),
    ("storm", env!("CARGO_BIN_EXE_storm")),
];

/// The share of what each program mostly shows: the green plane, or storm's white
/// cloud.
fn content_share(name: &str, image: &RgbaImage) -> f64 {
    if name == "storm" {
        let white = image
            .pixels()
            .filter(|p| p[0] > 170 && p[1] > 170 && p[2] > 170)
            .count();
        white as f64 / f64::from(image.width() * image.height())
    } else {
        green_share(image)
    }
}

fn start(x: &Xvfb, test: &str) -> Running {
    start_program(x, test, "ex1")
}

fn start_program(x: &Xvfb, test: &str, name: &'static str) -> Running {
    start_with(x, test, name, &[])
}

/// `start_program` with more arguments after the size and the screenshot folder.
fn start_with(x: &Xvfb, test: &str, name: &'static str, args: &[&str]) -> Running {
    let binary = PROGRAMS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, b)| *b)
        .expect("a known program");
    let out = support::output_dir().join(test);
    let _ = std::fs::remove_dir_all(&out);
    std::fs::create_dir_all(&out).unwrap();
    let log = out.join("stderr.txt");
    let child = Command::new(binary)
        .args(["--size", "640x360", "--out", out.to_str().unwrap()])
        .args(args)
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("FRANKENLAB_VALIDATION", "1")
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap_or_else(|e| panic!("starting {name}: {e}"));
    let window = x.wait_for_window(&format!("^{name}"));
    // The title gains its FPS figure only once frames have been presented.
    wait_for("a rendered frame", Duration::from_secs(60), || {
        x.window_name(&window).contains("FPS").then_some(())
    });
    x.xdotool(&["windowfocus", "--sync", &window]).unwrap();
    Running {
        name,
        child,
        window,
        out,
        log,
        shots: 0,
    }
}

impl Running {
    /// Presses F12 and returns the screenshot it wrote.
    fn screenshot(&mut self, x: &Xvfb) -> RgbaImage {
        self.shots += 1;
        let path = self
            .out
            .join(format!("screenshot-{}-{}.png", self.name, self.shots));
        x.xdotool(&["key", "F12"]).unwrap();
        wait_for("the screenshot", Duration::from_secs(30), || {
            path.exists().then_some(())
        });
        image::open(&path).unwrap().to_rgba8()
    }

    fn alive(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }

    fn quit(mut self, x: &Xvfb) {
        x.xdotool(&["windowfocus", "--sync", &self.window]).unwrap();
        x.xdotool(&["key", "Escape"]).unwrap();
        let status = wait_for(
            "the program to exit on Escape",
            Duration::from_secs(30),
            || self.child.try_wait().unwrap(),
        );
        let stderr = std::fs::read_to_string(&self.log).unwrap();
        assert_eq!(status.code(), Some(0), "{stderr}");
        assert!(!stderr.contains("validation"), "{stderr}");
    }
}

fn green_share(image: &RgbaImage) -> f64 {
    let green = image
        .pixels()
        .filter(|p| {
            let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
            g > r + 25 && g > b + 25
        })
        .count();
    green as f64 / f64::from(image.width() * image.height())
}

fn mean_difference(a: &RgbaImage, b: &RgbaImage) -> f64 {
    support::compare::difference(a, b, 40).mean
}

fn resident_kib(pid: u32) -> u64 {
    let status =
        std::fs::read_to_string(Path::new("/proc").join(pid.to_string()).join("status")).unwrap();
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .unwrap()
}

#[test]
fn keys_drag_wheel_resizes_minimise_and_screenshots_in_a_real_window() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let mut app = start(&x, "windowed-interface");
    let w = app.window.clone();

    let first = app.screenshot(&x);
    assert_eq!(
        first.dimensions(),
        (640, 360),
        "F12 captures exactly the window"
    );
    assert!(green_share(&first) > 0.3, "the screenshot shows the scene");

    x.xdotool(&["key", "F2"]).unwrap();
    let lines = app.screenshot(&x);
    assert!(
        green_share(&lines) < 0.5 * green_share(&first),
        "F2 leaves most of the plane unfilled"
    );
    x.xdotool(&["key", "F1"]).unwrap();
    let filled = app.screenshot(&x);
    assert!(mean_difference(&filled, &first) < 1.0, "F1 fills again");

    x.xdotool(&["mousemove", "--window", &w, "200", "150"])
        .unwrap();
    x.xdotool(&["mousedown", "1"]).unwrap();
    for step in 1..=5 {
        x.xdotool(&[
            "mousemove",
            "--window",
            &w,
            &(200 + 20 * step).to_string(),
            "150",
        ])
        .unwrap();
    }
    x.xdotool(&["mouseup", "1"]).unwrap();
    let dragged = app.screenshot(&x);
    assert!(
        mean_difference(&dragged, &filled) > 3.0,
        "the drag turned the view"
    );

    for _ in 0..3 {
        x.xdotool(&["click", "4"]).unwrap();
    }
    let wheeled = app.screenshot(&x);
    assert!(
        mean_difference(&wheeled, &dragged) > 3.0,
        "the wheel moved the camera"
    );

    x.xdotool(&["windowfocus", "--sync", &w]).unwrap();
    x.xdotool(&["keydown", "Left"]).unwrap();
    std::thread::sleep(Duration::from_millis(400));
    x.xdotool(&["keyup", "Left"]).unwrap();
    let turned = app.screenshot(&x);
    assert!(
        mean_difference(&turned, &wheeled) > 3.0,
        "a held arrow key turned the camera"
    );

    for (width, height) in [(800, 600), (1, 1), (1280, 720), (333, 201), (640, 360)] {
        x.xdotool(&["windowsize", &w, &width.to_string(), &height.to_string()])
            .unwrap();
        std::thread::sleep(Duration::from_millis(300));
        assert!(app.alive(), "ex1 died after a resize to {width}x{height}");
    }
    // Without a window manager iconifying is a request nobody answers, so unmapping
    // stands in for it (the window is not visible, then comes back).
    let _ = x.xdotool(&["windowminimize", &w]);
    x.xdotool(&["windowunmap", "--sync", &w]).unwrap();
    std::thread::sleep(Duration::from_millis(500));
    x.xdotool(&["windowmap", "--sync", &w]).unwrap();
    std::thread::sleep(Duration::from_millis(500));
    assert!(app.alive(), "ex1 died after minimise and restore");
    x.xdotool(&["windowfocus", "--sync", &w]).unwrap();
    let restored = app.screenshot(&x);
    assert_eq!(restored.dimensions(), (640, 360));
    assert!(green_share(&restored) > 0.2);
    app.quit(&x);
}

/// The overlay in a window: its corner panel is there, a drag that starts on it is
/// the overlay's (the view does not turn), the same drag elsewhere turns the view,
/// and H brings up the help.
#[test]
fn the_overlay_takes_what_lands_on_it_and_h_shows_the_help() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let mut app = start(&x, "windowed-overlay");
    let w = app.window.clone();
    let drag = |from: (u32, u32)| {
        x.xdotool(&[
            "mousemove",
            "--window",
            &w,
            &from.0.to_string(),
            &from.1.to_string(),
        ])
        .unwrap();
        x.xdotool(&["mousedown", "1"]).unwrap();
        for step in 1..=5 {
            let to = (from.0 + 20 * step).to_string();
            x.xdotool(&["mousemove", "--window", &w, &to, &from.1.to_string()])
                .unwrap();
        }
        x.xdotool(&["mouseup", "1"]).unwrap();
    };
    let first = app.screenshot(&x);
    // The panel's dark frame over the top-left corner, where the scene is lighter.
    let dark = (20..120)
        .flat_map(|x| (20..60).map(move |y| (x, y)))
        .filter(|&(x, y)| first.get_pixel(x, y)[0] < 40)
        .count();
    assert!(dark > 2000, "the corner panel is drawn: {dark} dark pixels");

    drag((60, 30));
    let on_panel = app.screenshot(&x);
    // Right of the corner panel: the towers and the plane.
    let scene = |image: &RgbaImage| image::imageops::crop_imm(image, 260, 0, 380, 360).to_image();
    assert!(
        mean_difference(&scene(&on_panel), &scene(&first)) < 1.0,
        "a drag on the panel does not turn the view"
    );
    drag((300, 250));
    let elsewhere = app.screenshot(&x);
    assert!(
        mean_difference(&scene(&elsewhere), &scene(&on_panel)) > 3.0,
        "the same drag on the scene does"
    );

    x.xdotool(&["windowfocus", "--sync", &w]).unwrap();
    x.xdotool(&["key", "h"]).unwrap();
    let help = app.screenshot(&x);
    let right = |image: &RgbaImage| image::imageops::crop_imm(image, 400, 0, 240, 150).to_image();
    assert!(
        mean_difference(&right(&help), &right(&elsewhere)) > 3.0,
        "H shows the help on the right"
    );
    app.quit(&x);
}

#[test]
fn a_resize_storm_leaves_a_working_window_and_no_growth() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let mut app = start(&x, "windowed-storm");
    let w = app.window.clone();
    app.screenshot(&x);
    let storm = |offset: u32| {
        let mut last = (0, 0);
        for i in 0..100u32 {
            let k = i + offset;
            last = (200 + (k * 37) % 900, 150 + (k * 53) % 600);
            x.xdotool(&["windowsize", &w, &last.0.to_string(), &last.1.to_string()])
                .unwrap();
        }
        std::thread::sleep(Duration::from_millis(1500));
        last
    };
    // Two storms of 100. A leaked swapchain or set of attachments would cost at least
    // 0.3 MiB a resize (30 MiB a storm); what is measured is the heap settling: about
    // 16 MiB a storm with the validation layer tracking objects, about 2 MiB without
    // it, levelling off over ten storms. Vulkan objects are checked by the layer at exit.
    let start = resident_kib(app.child.id());
    storm(0);
    let middle = resident_kib(app.child.id());
    let last = storm(100);
    let end = resident_kib(app.child.id());
    assert!(app.alive(), "ex1 died in the resize storm");
    x.xdotool(&["windowfocus", "--sync", &w]).unwrap();
    let shot = app.screenshot(&x);
    assert_eq!(shot.dimensions(), last, "the screenshot has the last size");
    assert!(green_share(&shot) > 0.2, "and shows the scene, not garbage");
    let mib = |kib: u64| kib as f64 / 1024.0;
    eprintln!(
        "resident memory: {:.1} MiB before, {:.1} after 100 resizes, {:.1} after 200",
        mib(start),
        mib(middle),
        mib(end)
    );
    assert!(
        mib(end.saturating_sub(middle)) < 28.0,
        "the second 100 resizes grew memory by {:.1} MiB",
        mib(end.saturating_sub(middle))
    );
    assert!(mib(end.saturating_sub(start)) < 64.0);
    app.quit(&x);
}

#[test]
fn every_program_takes_keys_a_resize_and_screenshots_in_a_window() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    for (name, _) in PROGRAMS {
        let mut app = start_program(&x, &format!("windowed-{name}"), name);
        let w = app.window.clone();
        let first = app.screenshot(&x);
        assert_eq!(first.dimensions(), (640, 360), "{name}");
        let shown = content_share(name, &first);
        assert!(
            shown > 0.05,
            "{name}: the screenshot shows the scene ({shown})"
        );
        x.xdotool(&["key", "F2"]).unwrap();
        let lines = app.screenshot(&x);
        // storm's cloud mesh is finer than the pixels: its wireframe fills it.
        assert!(
            name == "storm" || content_share(name, &lines) < 0.5 * shown,
            "{name}: F2 leaves most of the plane unfilled"
        );
        for key in ["F1", "o", "o", "l", "k", "c", "c"] {
            x.xdotool(&["key", key]).unwrap();
        }
        x.xdotool(&["windowsize", &w, "500", "300"]).unwrap();
        std::thread::sleep(Duration::from_millis(500));
        assert!(app.alive(), "{name} died after a resize");
        x.xdotool(&["windowfocus", "--sync", &w]).unwrap();
        let resized = app.screenshot(&x);
        assert_eq!(
            resized.dimensions(),
            (500, 300),
            "{name}: F12 after the resize"
        );
        assert!(content_share(name, &resized) > 0.05, "{name}: filled again");
        if name.starts_with("ex5") {
            // G: the compute glow over the frame, with the spark lighting the scene
            // (quit checks that the validation layer stayed silent).
            x.xdotool(&["key", "g"]).unwrap();
            let glowing = app.screenshot(&x);
            assert_eq!(glowing.dimensions(), (500, 300), "{name} with the glow on");
        }
        if name == "storm" {
            // J grows the cloud and T moves the threshold, in the window too.
            for key in ["j", "t", "shift+t"] {
                x.xdotool(&["key", key]).unwrap();
            }
            // They run off the frame thread, one after the other: the cloud settles
            // when two screenshots in a row agree.
            let mut share = content_share(name, &app.screenshot(&x));
            for _ in 0..20 {
                std::thread::sleep(Duration::from_millis(100));
                let next = content_share(name, &app.screenshot(&x));
                if next == share {
                    break;
                }
                share = next;
            }
            assert!(share > 0.05, "storm after J and T");
            // A click in the sky places a ball, + grows it, U twice takes both back.
            x.xdotool(&["mousemove", "--window", &w, "440", "40"])
                .unwrap();
            x.xdotool(&["click", "1"]).unwrap();
            x.xdotool(&["key", "equal"]).unwrap();
            let placed = app.screenshot(&x);
            assert!(
                content_share(name, &placed) > share,
                "storm: the clicked ball shows"
            );
            for key in ["Next", "Prior", "Tab", "u", "u"] {
                x.xdotool(&["key", key]).unwrap();
            }
            // U re-meshes off the frame thread: the undone cloud shows a frame or
            // a few later.
            let mut undone = f64::NAN;
            for _ in 0..20 {
                undone = content_share(name, &app.screenshot(&x));
                if (undone - share).abs() < 1e-3 {
                    break;
                }
                std::thread::sleep(Duration::from_millis(100));
            }
            assert!((undone - share).abs() < 1e-3, "storm: U undid the ball");
        }
        app.quit(&x);
    }
}

/// A screenshot that cannot be saved (its folder cannot be made, stdout is full) is
/// reported and the session goes on.
#[test]
fn a_failed_screenshot_is_reported_and_the_window_stays() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let dir = support::output_dir().join("windowed-failed-f12");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let log = dir.join("stderr.txt");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ex1"))
        .args([
            "--size",
            "320x180",
            "--out",
            "/proc/frankenlab-cannot-write",
        ])
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("FRANKENLAB_VALIDATION", "1")
        .stdout(std::fs::File::create("/dev/full").unwrap())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let window = x.wait_for_window("^ex1");
    wait_for("a rendered frame", Duration::from_secs(60), || {
        x.window_name(&window).contains("FPS").then_some(())
    });
    x.xdotool(&["windowfocus", "--sync", &window]).unwrap();
    x.xdotool(&["key", "F12"]).unwrap();
    wait_for("the report", Duration::from_secs(30), || {
        std::fs::read_to_string(&log)
            .unwrap()
            .contains("the screenshot was not saved")
            .then_some(())
    });
    std::thread::sleep(Duration::from_millis(300));
    assert!(
        child.try_wait().unwrap().is_none(),
        "ex1 ended after a failed F12"
    );
    x.xdotool(&["windowfocus", "--sync", &window]).unwrap();
    x.xdotool(&["key", "Escape"]).unwrap();
    let status = wait_for("ex1 to exit on Escape", Duration::from_secs(30), || {
        child.try_wait().unwrap()
    });
    let stderr = std::fs::read_to_string(&log).unwrap();
    assert_eq!(status.code(), Some(0), "{stderr}");
    assert!(
        !stderr.contains("validation") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

/// The cloud file of one ball of radius 1 at the origin, or of `count` such balls
/// on top of each other (their field at every grid point is a long sum), in `dir`.
fn ball_file(dir: &Path, name: &str, count: usize, grid: u32) -> PathBuf {
    let ball = r#"{"center": [0, 0, 0], "radius": 1}"#;
    let text = format!(
        r#"{{"function": "wyvill", "grid": {grid}, "balls": [{}]}}"#,
        vec![ball; count].join(",")
    );
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// The radius of each ball of the first cloud in a saved storm file.
fn saved_radii(path: &Path) -> Vec<f64> {
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    doc["clouds"][0]["balls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| b["radius"].as_f64().unwrap())
        .collect()
}

/// Ten wheel notches (xdotool's button 4, a press and a release each) scale the
/// selected ball by 1.1^10: winit 0.30 makes two notches of each on X11, and
/// `WheelEcho` drops the release's.
#[test]
fn a_wheel_notch_in_a_window_resizes_once() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let dir = support::output_dir().join("windowed-wheel-files");
    std::fs::create_dir_all(&dir).unwrap();
    let cloud = ball_file(&dir, "one.json", 1, 32);
    let saved = dir.join("saved.json");
    let _ = std::fs::remove_file(&saved);
    let mut app = start_with(
        &x,
        "windowed-wheel",
        "storm",
        &[
            "--cloud",
            cloud.to_str().unwrap(),
            "--save",
            saved.to_str().unwrap(),
        ],
    );
    let w = app.window.clone();
    x.xdotool(&["mousemove", "--window", &w, "320", "180"])
        .unwrap();
    x.xdotool(&["click", "3"]).unwrap();
    x.xdotool(&["click", "--repeat", "10", "--delay", "30", "4"])
        .unwrap();
    x.xdotool(&["key", "F5"]).unwrap();
    wait_for("the save", Duration::from_secs(30), || {
        let log = std::fs::read_to_string(&app.log).unwrap();
        log.contains("storm: saved").then_some(())
    });
    let radius = saved_radii(&saved)[0];
    let expected = 1.1f64.powi(10);
    assert!(
        (radius - expected).abs() < 1e-3,
        "10 notches gave a radius of {radius}, not {expected}"
    );
    assert!(app.alive());
    app.quit(&x);
}

/// F6 in a window exports the medium as OpenVDB off the frame thread, and the file
/// reads back (with `vdb-rs`) with the cloud's voxels in it.
#[test]
fn f6_exports_the_medium_as_openvdb_from_a_window() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let dir = support::output_dir().join("windowed-vdb-files");
    std::fs::create_dir_all(&dir).unwrap();
    let cloud = ball_file(&dir, "one.json", 1, 32);
    let vdb = dir.join("one.vdb");
    let args = [
        "--cloud",
        cloud.to_str().unwrap(),
        "--export-vdb",
        vdb.to_str().unwrap(),
    ];
    let mut app = start_with(&x, "windowed-vdb", "storm", &args);
    // The flag exported it once before the first frame: F6 must write it again.
    std::fs::remove_file(&vdb).unwrap();
    x.xdotool(&["key", "F6"]).unwrap();
    wait_for("the export", Duration::from_secs(30), || {
        let log = std::fs::read_to_string(&app.log).unwrap();
        log.contains("storm: exported").then_some(())
    });
    let bytes = std::fs::read(&vdb).unwrap();
    let mut reader = vdb_rs::VdbReader::new(std::io::Cursor::new(bytes)).unwrap();
    let voxels = reader.read_grid::<f32>("density").unwrap().iter().count();
    assert!(voxels > 1000, "{voxels} voxels of the ball");
    assert!(app.alive());
    app.quit(&x);
}

/// J on a cloud whose growth takes seconds: the window goes on drawing while it runs
/// (a screenshot is taken meanwhile), Escape cancels it instead of quitting, and the
/// clouds are as they were (F5 saves the 200 balls, not the grown cloud).
#[test]
fn escape_cancels_a_growth_round_and_the_window_goes_on() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let dir = support::output_dir().join("windowed-job-files");
    std::fs::create_dir_all(&dir).unwrap();
    let cloud = ball_file(&dir, "heavy.json", 200, 200);
    let saved = dir.join("saved.json");
    let _ = std::fs::remove_file(&saved);
    let mut app = start_with(
        &x,
        "windowed-job",
        "storm",
        &[
            "--cloud",
            cloud.to_str().unwrap(),
            "--save",
            saved.to_str().unwrap(),
        ],
    );
    x.xdotool(&["key", "j"]).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let during = app.screenshot(&x);
    assert_eq!(
        during.dimensions(),
        (640, 360),
        "frames go on during the round"
    );
    x.xdotool(&["key", "Escape", "F5"]).unwrap();
    let log = wait_for("the save", Duration::from_secs(30), || {
        let log = std::fs::read_to_string(&app.log).unwrap();
        log.contains("storm: saved").then_some(log)
    });
    assert!(log.contains("growing the clouds was cancelled"), "{log}");
    assert_eq!(saved_radii(&saved).len(), 200, "the round was cancelled");
    assert!(app.alive(), "Escape cancelled the round, and did not quit");
    app.quit(&x);
}

/// The spline mode in a window: M switches to it (the view stays), N starts a spline
/// under the cursor, a click adds a point after the selected one, a Shift drag moves
/// that point away along the view axis, F5 saves; M twice goes round the modes and F9
/// loads the save. The panel shows the spline's numbers; the validation layer stays
/// silent (it would fail the exit code).
#[test]
fn the_spline_mode_edits_in_depth_in_a_window() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let dir = support::output_dir().join("windowed-spline-files");
    std::fs::create_dir_all(&dir).unwrap();
    let saved = dir.join("storm.json");
    let _ = std::fs::remove_file(&saved);
    let mut app = start_with(
        &x,
        "windowed-spline",
        "storm",
        &["--save", saved.to_str().unwrap()],
    );
    let w = app.window.clone();
    let cloud_mode = app.screenshot(&x);
    x.xdotool(&["key", "m"]).unwrap();
    let spline_mode = app.screenshot(&x);
    let sky = |image: &RgbaImage| *image.get_pixel(320, 40);
    assert_eq!(sky(&cloud_mode), sky(&spline_mode), "M keeps the view");
    x.xdotool(&["mousemove", "--window", &w, "80", "60"])
        .unwrap();
    x.xdotool(&["key", "n"]).unwrap();
    x.xdotool(&["mousemove", "--window", &w, "120", "150"])
        .unwrap();
    x.xdotool(&["click", "1"]).unwrap();
    x.xdotool(&["keydown", "shift"]).unwrap();
    x.xdotool(&["mousedown", "1"]).unwrap();
    for y in ["130", "110", "90"] {
        x.xdotool(&["mousemove", "--window", &w, "120", y]).unwrap();
        std::thread::sleep(Duration::from_millis(50));
    }
    x.xdotool(&["mouseup", "1"]).unwrap();
    x.xdotool(&["keyup", "shift"]).unwrap();
    let edited = app.screenshot(&x);
    x.xdotool(&["key", "F5"]).unwrap();
    wait_for("the save", Duration::from_secs(30), || {
        let log = std::fs::read_to_string(&app.log).unwrap();
        log.contains("storm: saved").then_some(())
    });
    let storm: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&saved).unwrap()).unwrap();
    let point = |k: usize| {
        let p = &storm["splines"][0]["control"][k];
        glam::Vec3::new(
            p[0].as_f64().unwrap() as f32,
            p[1].as_f64().unwrap() as f32,
            p[2].as_f64().unwrap() as f32,
        )
    };
    let camera = |key: &str| {
        let p = &storm["camera"][key];
        glam::Vec3::new(
            p[0].as_f64().unwrap() as f32,
            p[1].as_f64().unwrap() as f32,
            p[2].as_f64().unwrap() as f32,
        )
    };
    let (eye, target) = (camera("eye"), camera("target"));
    let depth = |p: glam::Vec3| (p - eye).dot((target - eye).normalize());
    assert_eq!(storm["splines"][0]["control"].as_array().unwrap().len(), 4);
    assert!(
        depth(point(1)) > depth(point(0)) + 1.0,
        "the Shift drag moved the clicked point away: {} against {}",
        depth(point(1)),
        depth(point(0))
    );
    let changed = edited
        .pixels()
        .zip(spline_mode.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert!(
        changed > 500,
        "the spline and its bolt show: {changed} pixels"
    );
    // The panel's numbers fold open on a click on their header.
    x.xdotool(&["mousemove", "--window", &w, "50", "313"])
        .unwrap();
    x.xdotool(&["click", "1"]).unwrap();
    let open = app.screenshot(&x);
    let panel_changed = open
        .enumerate_pixels()
        .filter(|(_, y, _)| *y < 250)
        .zip(edited.enumerate_pixels().filter(|(_, y, _)| *y < 250))
        .filter(|((_, _, a), (_, _, b))| a != b)
        .count();
    assert!(
        panel_changed > 2000,
        "the numbers opened: {panel_changed} pixels"
    );
    x.xdotool(&["mousemove", "--window", &w, "600", "40"])
        .unwrap();
    x.xdotool(&["key", "m", "m", "F9"]).unwrap();
    let log = wait_for("the load", Duration::from_secs(30), || {
        let log = std::fs::read_to_string(&app.log).unwrap();
        log.contains("loaded 1 clouds and 1 splines").then_some(log)
    });
    assert!(!log.contains("not made"), "{log}");
    assert!(app.alive());
    app.quit(&x);
}

/// How blocky `image` is within `area` (x0, y0, x1, y1): the mean step between
/// horizontal neighbours across the edges of the 4 x 4 blocks over the mean step
/// within them. The render mode's preview while the view moves writes a block whole
/// (then dithered by a step at most): about 2.6 measured; a refined image about 0.8.
fn blockiness(image: &RgbaImage, (x0, y0, x1, y1): (u32, u32, u32, u32)) -> f64 {
    let (mut across, mut within) = ((0.0, 0usize), (0.0, 0usize));
    for y in y0..y1 {
        for x in x0..x1 - 1 {
            let (a, b) = (image.get_pixel(x, y), image.get_pixel(x + 1, y));
            let step: f64 = (0..3).map(|c| f64::from(a[c].abs_diff(b[c]))).sum::<f64>() / 3.0;
            let sum = if x % 4 == 3 { &mut across } else { &mut within };
            sum.0 += step;
            sum.1 += 1;
        }
    }
    (across.0 / across.1 as f64) / (within.0 / within.1 as f64 + 0.1)
}

#[test]
fn the_render_mode_previews_while_moving_refines_when_still_and_resizes() {
    if !support::vulkan_available() {
        return;
    }
    let _serial = serial();
    let Some(x) = Xvfb::start() else { return };
    let mut app = start_with(
        &x,
        "windowed-render",
        "storm",
        &["--mode", "render", "--strike", "ground"],
    );
    let w = app.window.clone();
    // Sixteen still frames refine the image; then it stays as it is.
    std::thread::sleep(Duration::from_millis(1500));
    let still = app.screenshot(&x);
    std::thread::sleep(Duration::from_millis(500));
    let again = app.screenshot(&x);
    assert!(
        mean_difference(&still, &again) < 0.5,
        "a still view stays: {}",
        mean_difference(&still, &again)
    );
    let cloud = (200, 60, 440, 240);
    x.xdotool(&["keydown", "Left"]).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let moving = app.screenshot(&x);
    x.xdotool(&["keyup", "Left"]).unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let refined = app.screenshot(&x);
    let (preview, whole) = (blockiness(&moving, cloud), blockiness(&refined, cloud));
    // The glow is laid per pixel by the composite, not over the preview's blocks:
    // measured 1.43 to 1.47 moving against 0.81 to 0.87 still.
    assert!(
        preview > 1.3 && preview > 1.5 * whole,
        "4 x 4 blocks while moving ({preview:.2}), not once still ({whole:.2})"
    );
    assert!(mean_difference(&still, &refined) > 1.0, "the view turned");
    for (width, height) in [(500, 300), (1, 1), (800, 450)] {
        x.xdotool(&["windowsize", &w, &width.to_string(), &height.to_string()])
            .unwrap();
        std::thread::sleep(Duration::from_millis(500));
        assert!(app.alive(), "storm died after a resize to {width}x{height}");
    }
    x.xdotool(&["windowfocus", "--sync", &w]).unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    let resized = app.screenshot(&x);
    assert_eq!(resized.dimensions(), (800, 450));
    let sky = resized.get_pixel(760, 20);
    assert!(sky[2] > sky[0] + 40, "the sky after the resizes: {sky:?}");
    app.quit(&x);
}
