//! ex2 to ex4 rendered: the glow climbs by simulated time, beams appear where and
//! when they should, and the beam is one mesh on the GPU.

use crate::support;

use frankenlab::logic::camera::Projection;
use frankenlab::logic::glow::GlowSchedule;
use frankenlab::programs::tower_show::{Beams, Ex2, Ex3, Ex4, TowerShow};
use frankenlab::programs::towers;
use frankenlab::shell::Program;
use glam::{Vec3, Vec4Swizzles};
use image::RgbaImage;

const W: u32 = 480;
const H: u32 = 270;

fn at<P: Program>(t: f64) -> RgbaImage {
    let mut options = support::headless(W, H);
    options.at = t;
    support::render(support::program::<P>(0), &options).remove(0)
}

fn project(point: Vec3) -> (u32, u32) {
    let camera = towers::default_camera();
    let clip = Projection::default().matrix(W, H) * camera.view() * point.extend(1.0);
    let ndc = clip.xyz() / clip.w;
    (
        ((ndc.x + 1.0) * 0.5 * W as f32) as u32,
        ((ndc.y + 1.0) * 0.5 * H as f32) as u32,
    )
}

fn rgb(image: &RgbaImage, point: Vec3) -> [i32; 3] {
    let (x, y) = project(point);
    let p = image.get_pixel(x, y);
    [p[0], p[1], p[2]].map(i32::from)
}

fn red(c: [i32; 3]) -> bool {
    c[0] > c[1] + 80 && c[0] > c[2] + 60
}

/// The point of ring `level` of the front-left tower that faces the camera.
fn ring_point(level: usize) -> Vec3 {
    let centre = towers::TOWER_CENTRES[2];
    let ring = towers::rings()[level];
    let at = centre + Vec3::Y * ring.height;
    let to_eye = (towers::default_camera().eye() - at) * Vec3::new(1.0, 0.0, 1.0);
    at + to_eye.normalize() * (ring.major() + 0.8 * ring.minor())
}

fn sphere_point() -> Vec3 {
    let centre = towers::TOWER_CENTRES[2] + Vec3::Y * towers::sphere_height();
    centre + (towers::default_camera().eye() - centre).normalize() * towers::SPHERE_RADIUS * 0.9
}

fn red_rows(image: &RgbaImage) -> f64 {
    let rows: Vec<f64> = image
        .enumerate_pixels()
        .filter(|(_, _, p)| red([p[0], p[1], p[2]].map(i32::from)))
        .map(|(_, y, _)| f64::from(y))
        .collect();
    assert!(!rows.is_empty(), "something glows");
    rows.iter().sum::<f64>() / rows.len() as f64
}

#[test]
fn the_glow_climbs_level_by_level() {
    if !support::vulkan_available() {
        return;
    }
    let bottom = at::<Ex2>(0.5);
    assert!(
        red(rgb(&bottom, ring_point(0))),
        "at 0.5 s the bottom ring is red: {:?}",
        rgb(&bottom, ring_point(0))
    );
    for level in 1..towers::RINGS {
        assert!(
            !red(rgb(&bottom, ring_point(level))),
            "ring {level} is not red at 0.5 s"
        );
    }
    assert!(!red(rgb(&bottom, sphere_point())));
    let top = at::<Ex2>(7.5);
    assert!(
        red(rgb(&top, sphere_point())),
        "at 7.5 s the spheres are red"
    );
    assert!(!red(rgb(&top, ring_point(0))));
    let heights: Vec<f64> = [0.5, 2.5, 4.5, 6.5]
        .iter()
        .map(|&t| red_rows(&at::<Ex2>(t)))
        .collect();
    assert!(
        heights.windows(2).all(|w| w[1] < w[0]),
        "the red climbs the screen: rows {heights:?}"
    );
    let boundary = at::<Ex2>(3.0);
    assert!(
        !red(rgb(&boundary, ring_point(2))) && !red(rgb(&boundary, ring_point(3))),
        "nothing glows at a level boundary"
    );
}

#[test]
fn the_frame_at_a_time_does_not_depend_on_the_frame_rate() {
    if !support::vulkan_available() {
        return;
    }
    let last_frame = |fps: f64| {
        let mut options = support::headless(160, 90);
        options.fps = fps;
        options.frames = Some((2.5 * fps) as u32 + 1);
        support::render(support::program::<Ex4>(0), &options)
            .pop()
            .unwrap()
    };
    assert!(
        last_frame(24.0) == last_frame(96.0),
        "2.5 s stepped at 24 and at 96 fps"
    );
}

fn beam_midpoints(beams: Beams, t: f64) -> Vec<Vec3> {
    let show = TowerShow::new(beams, GlowSchedule::default(), 0).unwrap();
    show.beams_at(t)
        .into_iter()
        .map(|(a, b)| (a + b) * 0.5)
        .collect()
}

#[test]
fn ex3_joins_two_spheres_only_while_they_glow() {
    if !support::vulkan_available() {
        return;
    }
    let glowing = at::<Ex3>(7.5);
    let midpoints = beam_midpoints(Beams::Spheres, 7.5);
    assert_eq!(midpoints.len(), 1);
    assert!(
        red(rgb(&glowing, midpoints[0])),
        "a beam at 7.5 s: {:?}",
        rgb(&glowing, midpoints[0])
    );
    let quiet = at::<Ex3>(3.5);
    assert!(beam_midpoints(Beams::Spheres, 3.5).is_empty());
    assert!(!red(rgb(&quiet, midpoints[0])), "no beam at 3.5 s");
}

#[test]
fn ex4_beams_at_the_glowing_level() {
    if !support::vulkan_available() {
        return;
    }
    for t in [0.5, 2.5, 5.5] {
        let image = at::<Ex4>(t);
        let midpoints = beam_midpoints(Beams::EveryLevel, t);
        assert_eq!(midpoints.len(), 2);
        let level = (t as u32) as f32;
        for m in &midpoints {
            assert!((m.y - towers::level_height(level as u32)).abs() < 1e-5);
        }
        let hits = midpoints.iter().filter(|m| red(rgb(&image, **m))).count();
        assert!(hits >= 1, "at {t} s a beam shows at the level's height");
    }
}

#[test]
fn one_cylinder_mesh_serves_every_beam() {
    if !support::vulkan_available() {
        return;
    }
    let program = support::program::<Ex4>(0);
    let cylinders = program
        .show
        .scene
        .meshes()
        .filter(|(_, m)| m.mesh.vertices.len() == 16 * 2 + 2 * 17)
        .count();
    assert_eq!(cylinders, 1);
    let expected = towers::towers().unwrap().scene.meshes().count() + 1 + 1;
    let mut counts = Vec::new();
    support::animate(program, 64, 64, 20, 2.5, |headless| {
        counts.push(headless.frame_loop.gpu.mesh_count());
    });
    assert!(
        counts.iter().all(|&c| c == expected),
        "plane, torus, sphere, cylinder and the light marker, and no mesh added per frame: {counts:?}"
    );
}
