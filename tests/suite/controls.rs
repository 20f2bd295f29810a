//! The interface end to end, headless: scripts drive the controls, and each action
//! changes the rendered frame the way it should. Expected cameras come from the same
//! session logic run without a GPU.

use crate::support;

use frankenlab::logic::camera::CameraView;
use frankenlab::logic::input::Script;
use frankenlab::programs::towers::{self, Ex1};
use frankenlab::shell::session::Session;
use glam::{Vec3, Vec4Swizzles};
use image::RgbaImage;

const W: u32 = 480;
const H: u32 = 270;

/// Frame 0 at t=0 and frame 1 at t=1 with `script`.
fn two_frames(script: &str) -> (RgbaImage, RgbaImage) {
    let mut options = support::headless(W, H);
    options.frames = Some(2);
    options.fps = 1.0;
    let mut frames = support::render_script(support::program::<Ex1>(0), &options, script);
    let second = frames.remove(1);
    (frames.remove(0), second)
}

/// The camera the controls reach at t=1 with `script`, computed without Vulkan.
fn camera_after(script: &str) -> CameraView {
    let script = Script::parse(script, "test").unwrap();
    let mut session = Session::new(support::program::<Ex1>(0), 0.0, script, true);
    session.advance_to(0.0, W, H);
    session.advance_to(1.0, W, H);
    session.camera_view(W, H)
}

fn project(camera: &CameraView, point: Vec3) -> Option<(u32, u32)> {
    let clip = camera.view_proj() * point.extend(1.0);
    if clip.w <= 0.0 {
        return None;
    }
    let ndc = clip.xyz() / clip.w;
    let (x, y) = (
        (ndc.x + 1.0) * 0.5 * W as f32,
        (ndc.y + 1.0) * 0.5 * H as f32,
    );
    (x >= 0.0 && y >= 0.0 && x < W as f32 && y < H as f32).then_some((x as u32, y as u32))
}

fn sphere_centres() -> Vec<Vec3> {
    towers::TOWER_CENTRES
        .iter()
        .map(|c| *c + Vec3::Y * towers::sphere_height())
        .collect()
}

fn is_grey(p: &image::Rgba<u8>) -> bool {
    let (lo, hi) = (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]));
    // The background is a dark blue-grey near 40: spheres are lighter.
    hi - lo < 16 && lo > 60
}

/// How many tower spheres show grey where `camera` puts them.
fn spheres_where_expected(image: &RgbaImage, camera: &CameraView) -> usize {
    sphere_centres()
        .into_iter()
        .filter_map(|c| project(camera, c))
        .filter(|&(x, y)| is_grey(image.get_pixel(x, y)))
        .count()
}

fn share(image: &RgbaImage, pick: impl Fn(&image::Rgba<u8>) -> bool) -> f64 {
    image.pixels().filter(|p| pick(p)).count() as f64 / f64::from(image.width() * image.height())
}

fn green(p: &image::Rgba<u8>) -> bool {
    let [r, g, b] = [p[0], p[1], p[2]].map(i32::from);
    g > r + 25 && g > b + 25
}

/// The camera a script reaches is the camera the picture was taken with, and it is
/// not the starting one.
fn assert_camera_motion(script: &str) {
    if !support::vulkan_available() {
        return;
    }
    let (before, after) = two_frames(script);
    let start = camera_after("");
    let moved = camera_after(script);
    let shift: f32 = sphere_centres()
        .into_iter()
        .filter_map(|c| Some((project(&start, c)?, project(&moved, c)?)))
        .map(|((ax, ay), (bx, by))| (ax as f32 - bx as f32).hypot(ay as f32 - by as f32))
        .sum();
    assert!(
        shift > 20.0,
        "{script:?}: the spheres should move on screen ({shift} px)"
    );
    assert!(spheres_where_expected(&before, &start) >= 3);
    assert!(
        spheres_where_expected(&after, &moved) >= 3,
        "{script:?}: the rendered spheres are not where the controls put the camera"
    );
    assert!(
        spheres_where_expected(&after, &start) < 3,
        "{script:?}: the frame did not change"
    );
}

#[test]
fn arrow_keys_turn_the_spherical_camera() {
    assert_camera_motion("0.05 down Left\n0.6 up Left\n0.05 down Up\n0.3 up Up");
}

#[test]
fn ctrl_up_moves_the_spherical_camera_in() {
    assert_camera_motion("0.05 down Z\n0.05 down Up\n0.5 up Up\n0.5 up Z");
}

#[test]
fn c_switches_to_the_free_camera_which_turns_differently() {
    let script = "0.05 key C\n0.05 down Up\n0.3 up Up\n0.05 down Left\n0.3 up Left";
    assert_camera_motion(script);
    let spherical = camera_after("0.05 down Up\n0.3 up Up\n0.05 down Left\n0.3 up Left");
    assert!(
        !camera_after(script).view.abs_diff_eq(spherical.view, 1e-3),
        "C changed nothing"
    );
}

#[test]
fn dragging_grabs_the_world() {
    let drag = "0.05 move 200 150\n0.05 button left down\n0.1 move 300 150\n0.2 button left up";
    assert_camera_motion(drag);
    // Dragging right carries the scene right: the front-right sphere moves right.
    let front_right = towers::TOWER_CENTRES[3] + Vec3::Y * towers::sphere_height();
    let (x0, _) = project(&camera_after(""), front_right).unwrap();
    let (x1, _) = project(&camera_after(drag), front_right).unwrap();
    assert!(x1 > x0 + 20, "{x0} -> {x1}");
}

#[test]
fn the_wheel_moves_the_camera_in() {
    assert_camera_motion("0.05 wheel 3");
    let spread = |camera: &CameraView| {
        let a = project(camera, sphere_centres()[2]).unwrap();
        let b = project(camera, sphere_centres()[3]).unwrap();
        (a.0 as f32 - b.0 as f32).abs()
    };
    assert!(spread(&camera_after("0.05 wheel 3")) > spread(&camera_after("")) * 1.1);
}

#[test]
fn f2_leaves_most_of_the_plane_unfilled_and_f3_more() {
    if !support::vulkan_available() {
        return;
    }
    let (fill, line) = two_frames("0.5 key F2");
    let (_, point) = two_frames("0.5 key F3");
    let (g_fill, g_line, g_point) = (
        share(&fill, green),
        share(&line, green),
        share(&point, green),
    );
    assert!(
        g_fill > 0.3,
        "the filled plane covers much of the frame: {g_fill}"
    );
    assert!(
        g_line < 0.5 * g_fill,
        "F2 leaves most of the plane unfilled: {g_line} of the frame is green, filled {g_fill}"
    );
    assert!(
        g_point < g_line,
        "F3 draws less than F2: {g_point} vs {g_line}"
    );
    assert!(g_point > 0.0005, "F3 still draws the vertices");
    let (_, back) = two_frames("0.2 key F2\n0.5 key F1");
    assert!(
        (share(&back, green) - g_fill).abs() < 0.01,
        "F1 fills again"
    );
}

#[test]
fn l_and_k_hide_the_axes_and_the_light_markers() {
    if !support::vulkan_available() {
        return;
    }
    let red_axis = |p: &image::Rgba<u8>| p[0] > 120 && p[1] < 60 && p[2] < 60;
    let marker = |p: &image::Rgba<u8>| p[0] > 235 && p[1] > 235 && p[2] > 225;
    let (with, without) = two_frames("0.5 key L\n0.5 key K");
    assert!(share(&with, red_axis) > 0.0, "the x axis is drawn at first");
    assert_eq!(share(&without, red_axis), 0.0, "L hides the axes");
    assert!(
        share(&with, marker) > 0.0003,
        "the light markers are drawn at first"
    );
    assert_eq!(share(&without, marker), 0.0, "K hides the markers");
}

#[test]
fn o_draws_edges_over_a_flat_fill() {
    if !support::vulkan_available() {
        return;
    }
    let srgb = |c: f32| {
        let c = c.clamp(0.0, 1.0);
        let v = if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        (v * 255.0).round() as i32
    };
    let near = |colour: Vec3| {
        move |p: &image::Rgba<u8>| (0..3).all(|i| (i32::from(p[i]) - srgb(colour[i])).abs() <= 3)
    };
    let green = frankenlab::logic::material::palette::DULL_GREEN;
    let edge = near(frankenlab::render::raster::outline_edge(&green));
    let fill = near(frankenlab::render::raster::outline_fill(&green));
    let (lit, outlined) = two_frames("0.05 key K\n0.5 key O");
    assert!(
        share(&lit, edge) < 0.001 && share(&lit, fill) < 0.01,
        "the lit plane has shading, not flat colours"
    );
    assert!(
        share(&outlined, edge) > 0.02,
        "O draws the plane's edges: {}",
        share(&outlined, edge)
    );
    assert!(
        share(&outlined, fill) > 0.1,
        "over its flat fill: {}",
        share(&outlined, fill)
    );
}

#[test]
fn moving_the_light_moves_the_brightest_part_of_the_plane() {
    if !support::vulkan_available() {
        return;
    }
    let script = "0.05 down X\n0.05 down Left\n1 up Left\n1 up X";
    let (before, after) = two_frames(&format!("0.05 key K\n0.05 key L\n{script}"));
    let start = camera_after("");
    let light_before = camera_light_after("");
    let light_after = camera_light_after(script);
    assert!((light_before - light_after).length() > 2.0);
    let ground = |p: Vec3| Vec3::new(p.x, 0.0, p.z);
    let brightness = |image: &RgbaImage, p: Vec3| {
        let (x, y) = project(&start, ground(p)).expect("on screen");
        image.get_pixel(x, y)[1]
    };
    assert!(
        brightness(&after, light_after) > brightness(&before, light_after) + 3,
        "the plane under the light's new place brightens"
    );
    assert!(
        brightness(&after, light_before) + 3 < brightness(&before, light_before),
        "the plane under its old place darkens"
    );
}

fn camera_light_after(script: &str) -> Vec3 {
    let script = Script::parse(script, "test").unwrap();
    let mut session = Session::new(support::program::<Ex1>(0), 0.0, script, true);
    session.advance_to(0.0, W, H);
    session.advance_to(1.0, W, H);
    session.light.eye()
}

#[test]
fn a_scripted_run_is_the_same_at_any_frame_rate() {
    if !support::vulkan_available() {
        return;
    }
    let script = "0.1 down Left\n0.7 up Left\n0.2 wheel 1";
    let at = |fps: f64, frames: u32| {
        let mut options = support::headless(160, 90);
        options.fps = fps;
        options.frames = Some(frames);
        support::render_script(support::program::<Ex1>(0), &options, script)
            .pop()
            .unwrap()
    };
    // The last frame of both runs is at t = 1 s.
    assert!(
        at(4.0, 5) == at(20.0, 21),
        "held keys must act per second, not per frame"
    );
}
