//! The egui overlay on headless frames (`--ui`): the corner panel and the help are
//! drawn over the frame and nothing else changes; the same run gives the same
//! pixels; without `--ui` a frame has no overlay. Validation stays silent throughout
//! (windows draw the overlay in every window test too).

use crate::support;

use frankenlab::programs::towers::Ex1;
use frankenlab::shell::cli::Common;

const W: u32 = 480;
const H: u32 = 270;

fn common(ui: bool, frames: u32) -> Common {
    Common {
        ui,
        frames: Some(frames),
        fps: 20.0,
        ..support::headless(W, H)
    }
}

/// Pixels that differ between `a` and `b` inside and outside `rect` (x0, y0, x1, y1).
fn differing(a: &image::RgbaImage, b: &image::RgbaImage, rect: (u32, u32, u32, u32)) -> (u32, u32) {
    let (mut inside, mut outside) = (0, 0);
    for (x, y, p) in a.enumerate_pixels() {
        if p == b.get_pixel(x, y) {
            continue;
        }
        if (rect.0..rect.2).contains(&x) && (rect.1..rect.3).contains(&y) {
            inside += 1;
        } else {
            outside += 1;
        }
    }
    (inside, outside)
}

#[test]
fn the_corner_panel_is_drawn_over_the_frame_and_nothing_else_changes() {
    if !support::vulkan_available() {
        return;
    }
    let plain = support::render(support::program::<Ex1>(0), &common(false, 1));
    let with_ui = support::render(support::program::<Ex1>(0), &common(true, 1));
    let (inside, outside) = differing(&plain[0], &with_ui[0], (0, 0, 260, 130));
    assert!(
        inside > 2000,
        "the panel covers the corner: {inside} pixels changed"
    );
    assert_eq!(outside, 0, "nothing outside the top-left corner changes");
    let again = support::render(support::program::<Ex1>(0), &common(true, 1));
    assert_eq!(with_ui[0], again[0], "--ui frames are deterministic");
    with_ui[0]
        .save(support::output_dir().join("overlay-corner.png"))
        .unwrap();
}

#[test]
fn h_shows_the_help_and_hides_it_again() {
    if !support::vulkan_available() {
        return;
    }
    // Frames at 0, 0.05, 0.1 s: H at 0 shows the help, H at 0.05 hides it.
    let script = "0 key H\n0.05 key H\n";
    let frames = support::render_script(support::program::<Ex1>(0), &common(true, 3), script);
    let without = support::render(support::program::<Ex1>(0), &common(true, 3));
    let right_half = (W / 2, 0, W, H);
    let (shown, _) = differing(&frames[0], &without[0], right_half);
    assert!(shown > 5000, "the help on the right: {shown} pixels");
    let (hidden, _) = differing(&frames[1], &without[1], right_half);
    assert_eq!(hidden, 0, "and gone after the second H");
    frames[0]
        .save(support::output_dir().join("overlay-help.png"))
        .unwrap();
}
