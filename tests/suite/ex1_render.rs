//! ex1 rendered offscreen on the real Vulkan driver (lavapipe in CI), validation on.

use crate::support;

use frankenlab::logic::camera::Projection;
use frankenlab::logic::detail::Detail;
use frankenlab::programs::towers::{self, Ex1};
use frankenlab::render::{Frame, GpuSetup, RasterPass};
use frankenlab::shell::{NoFlags, Program, Stage};
use glam::{Vec3, Vec4Swizzles};
use image::RgbaImage;
use support::compare::{Tolerance, assert_matches_reference};

/// The pixel a world point lands on with ex1's default camera.
fn project(point: Vec3, width: u32, height: u32) -> (u32, u32) {
    let camera = towers::default_camera();
    let clip = Projection::default().matrix(width, height) * camera.view() * point.extend(1.0);
    let ndc = clip.xyz() / clip.w;
    let x = (ndc.x + 1.0) * 0.5 * width as f32;
    let y = (ndc.y + 1.0) * 0.5 * height as f32;
    (x as u32, y as u32)
}

fn pixel(image: &RgbaImage, point: Vec3) -> [u8; 3] {
    let (x, y) = project(point, image.width(), image.height());
    let p = image.get_pixel(x, y);
    [p[0], p[1], p[2]]
}

/// A point on the surface of an object at `centre` with radius `r`, on the side that
/// faces the camera.
fn facing_point(centre: Vec3, r: f32) -> Vec3 {
    let to_eye = (towers::default_camera().eye() - centre).normalize();
    centre + to_eye * r * 0.9
}

fn assert_scene_colours(image: &RgbaImage) {
    let [r, g, b] = pixel(image, Vec3::new(0.0, 0.0, 5.0));
    assert!(
        g > r + 30 && g > b + 30,
        "the plane in front should be green, got {r},{g},{b}"
    );

    for centre in towers::TOWER_CENTRES {
        let top = centre + Vec3::Y * towers::sphere_height();
        let [r, g, b] = pixel(image, facing_point(top, towers::SPHERE_RADIUS));
        let spread = r.max(g).max(b) - r.min(g).min(b);
        assert!(
            spread < 16 && r > 25,
            "sphere at {centre} should be grey, got {r},{g},{b}"
        );
    }

    for centre in &towers::TOWER_CENTRES[2..] {
        for ring in towers::rings().iter().take(5) {
            let at = centre + Vec3::Y * ring.height;
            let to_eye = (towers::default_camera().eye() - at) * Vec3::new(1.0, 0.0, 1.0);
            let point = at + to_eye.normalize() * (ring.major() + 0.8 * ring.minor());
            let [r, g, b] = pixel(image, point);
            assert!(
                b > r + 30 && b > g + 30,
                "torus at {point} should be blue, got {r},{g},{b}"
            );
        }
    }
}

fn luminance_spread(image: &RgbaImage) -> f64 {
    let lum: Vec<f64> = image
        .pixels()
        .map(|p| 0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2]))
        .collect();
    let mean = lum.iter().sum::<f64>() / lum.len() as f64;
    (lum.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / lum.len() as f64).sqrt()
}

#[test]
fn ex1_matches_its_reference_and_shows_the_scene() {
    if !support::vulkan_available() {
        return;
    }
    let image = support::render(support::program::<Ex1>(0), &support::headless(640, 360)).remove(0);
    assert_scene_colours(&image);
    assert!(luminance_spread(&image) > 20.0, "the image looks flat");
    assert_matches_reference("ex1", &image, Tolerance::default());
}

/// The reference holds at both details: CI's lavapipe draws the reduced one, a
/// GPU the full one.
#[test]
fn ex1_at_full_detail_matches_the_same_reference() {
    if !support::vulkan_available() {
        return;
    }
    let image = support::render(
        support::program::<FullDetail>(0),
        &support::headless(640, 360),
    )
    .remove(0);
    assert_scene_colours(&image);
    let reference = image::open(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/ex1.png"
    ))
    .unwrap()
    .to_rgba8();
    let tolerance = Tolerance::default();
    let diff = support::compare::difference(&image, &reference, tolerance.pixel);
    image
        .save(support::output_dir().join("ex1-full-detail.png"))
        .unwrap();
    assert!(
        diff.mean <= tolerance.mean && diff.outliers <= tolerance.outliers,
        "ex1 at full detail is off its reference: mean {} outliers {}",
        diff.mean,
        diff.outliers
    );
}

#[test]
fn plane_is_lit_unevenly_by_point_lights() {
    if !support::vulkan_available() {
        return;
    }
    let image = support::render(support::program::<Ex1>(0), &support::headless(640, 360)).remove(0);
    let greens: Vec<u8> = [
        (-5.0, 5.0),
        (5.0, 5.0),
        (-5.0, -5.0),
        (5.0, -5.0),
        (0.0, 5.5),
    ]
    .iter()
    .map(|&(x, z)| pixel(&image, Vec3::new(x, 0.0, z))[1])
    .collect();
    let (lo, hi) = (greens.iter().min().unwrap(), greens.iter().max().unwrap());
    assert!(
        hi - lo > 8,
        "point lights should light the plane unevenly: {greens:?}"
    );
}

#[test]
fn odd_sizes_read_back_without_shearing() {
    if !support::vulkan_available() {
        return;
    }
    for (w, h) in [(333, 187), (97, 61)] {
        let image = support::render(support::program::<Ex1>(0), &support::headless(w, h)).remove(0);
        assert_eq!(image.dimensions(), (w, h));
        if w > 300 {
            assert_scene_colours(&image);
        }
        image
            .save(support::output_dir().join(format!("ex1-{w}x{h}.png")))
            .unwrap();
    }
}

#[test]
fn same_seed_same_image_and_several_frames() {
    if !support::vulkan_available() {
        return;
    }
    let mut options = support::headless(160, 90);
    options.frames = Some(3);
    let first = support::render(support::program::<Ex1>(0), &options);
    let second = support::render(support::program::<Ex1>(0), &options);
    assert_eq!(first.len(), 3);
    assert!(
        first == second,
        "the same seed and times should give identical frames"
    );
}

/// ex1 built at full detail whatever the device.
struct FullDetail(Ex1);

impl Program for FullDetail {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "ex1-full-detail";
    const ABOUT: &'static str = "ex1 at full detail";

    fn new(flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self(Ex1::new(flags, seed)?))
    }

    fn stage(&self) -> Stage {
        self.0.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        self.0.build(&GpuSetup {
            detail: Detail::Full,
            ..*setup
        })
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.0.record(pass, frame)
    }
}

/// ex1 seen from a slightly different angle: the reference comparison must notice.
struct TurnedTowers(Ex1);

impl Program for TurnedTowers {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "ex1-turned";
    const ABOUT: &'static str = "ex1, turned";

    fn new(flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self(Ex1::new(flags, seed)?))
    }

    fn stage(&self) -> Stage {
        let mut stage = self.0.stage();
        stage.camera.theta += 0.15;
        stage
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        self.0.build(setup)
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.0.record(pass, frame)
    }
}

#[test]
fn the_reference_comparison_notices_a_changed_view() {
    if !support::vulkan_available() {
        return;
    }
    let turned = support::render(
        support::program::<TurnedTowers>(0),
        &support::headless(640, 360),
    )
    .remove(0);
    let reference = image::open(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/ex1.png"
    ))
    .unwrap()
    .to_rgba8();
    let tolerance = Tolerance::default();
    let diff = support::compare::difference(&turned, &reference, tolerance.pixel);
    assert!(
        diff.mean > tolerance.mean || diff.outliers > tolerance.outliers,
        "a turned camera passed as the reference: {diff:?}"
    );
}
