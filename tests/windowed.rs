//! ex1 in a real window under Xvfb, driven by xdotool: it renders, survives resizes
//! (down to 1x1) and a minimise, and exits 0 on Escape with validation silent.

mod support;

use std::process::{Command, Stdio};
use std::time::Duration;

use support::xvfb::{Xvfb, wait_for};

#[test]
fn ex1_window_survives_resizes_and_minimise_and_quits_on_escape() {
    if !support::vulkan_available() {
        return;
    }
    let Some(x) = Xvfb::start() else { return };
    let log = support::output_dir().join("windowed-ex1.stderr");
    let mut child = Command::new(env!("CARGO_BIN_EXE_ex1"))
        .args(["--size", "640x360"])
        .env("DISPLAY", &x.display)
        .env_remove("WAYLAND_DISPLAY")
        .env("FRANKENLAB_VALIDATION", "1")
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .expect("starting ex1");

    let window = x.wait_for_window("^ex1");
    // The title gains its FPS figure only once frames have been presented.
    wait_for("a rendered frame", Duration::from_secs(60), || {
        x.window_name(&window).contains("FPS").then_some(())
    });

    for (w, h) in [(800, 600), (1, 1), (1280, 720), (333, 201), (640, 360)] {
        x.xdotool(&["windowsize", &window, &w.to_string(), &h.to_string()])
            .unwrap();
        std::thread::sleep(Duration::from_millis(300));
        assert!(
            child.try_wait().unwrap().is_none(),
            "ex1 died after a resize to {w}x{h}"
        );
    }
    // Without a window manager iconifying is a request nobody answers, so unmapping
    // stands in for it (the window is not visible, then comes back).
    let _ = x.xdotool(&["windowminimize", &window]);
    x.xdotool(&["windowunmap", "--sync", &window]).unwrap();
    std::thread::sleep(Duration::from_millis(500));
    x.xdotool(&["windowmap", "--sync", &window]).unwrap();
    std::thread::sleep(Duration::from_millis(500));
    assert!(
        child.try_wait().unwrap().is_none(),
        "ex1 died after minimise and restore"
    );

    x.xdotool(&["windowfocus", "--sync", &window]).unwrap();
    x.xdotool(&["key", "Escape"]).unwrap();
    let status = wait_for("ex1 to exit on Escape", Duration::from_secs(30), || {
        child.try_wait().unwrap()
    });
    let stderr = std::fs::read_to_string(&log).unwrap();
    assert_eq!(status.code(), Some(0), "{stderr}");
    assert!(!stderr.contains("validation"), "{stderr}");
}
