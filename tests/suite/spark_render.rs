//! ex5a to ex5c rendered: a bright spark joins the spheres, seeds pick different
//! sparks, and ex5c's spark is gone while it is off.

use crate::support;

use frankenlab::logic::camera::Projection;
use frankenlab::logic::detail::Detail;
use frankenlab::programs::sparks::{self, Ex5a, Ex5b, Ex5c, OnOff, SparkKind, SparkShow};
use frankenlab::render::spark_glow::{GlowBolt, GlowTo, Glowed};
use frankenlab::render::{Frame, GpuSetup};
use frankenlab::shell::{Program, Stage};
use glam::{Vec3, Vec4Swizzles};
use image::RgbaImage;

const W: u32 = 640;
const H: u32 = 360;

fn frame(kind: SparkKind, seed: u64, t: f64) -> RgbaImage {
    let mut options = support::headless(W, H);
    options.at = t;
    options.seed = seed;
    let images = match kind {
        SparkKind::Single => support::render(support::program::<Ex5a>(seed), &options),
        SparkKind::Branching => support::render(support::program::<Ex5b>(seed), &options),
        SparkKind::Blinking => support::render(support::program::<Ex5c>(seed), &options),
    };
    images.into_iter().next().expect("one frame")
}

fn project(point: Vec3) -> (f32, f32) {
    let camera = SparkShow::new(SparkKind::Single, 0).unwrap().scene.camera;
    let clip = Projection::default().matrix(W, H) * camera.view() * point.extend(1.0);
    let ndc = clip.xyz() / clip.w;
    (
        (ndc.x + 1.0) * 0.5 * W as f32,
        (ndc.y + 1.0) * 0.5 * H as f32,
    )
}

fn spark_pixel(p: &image::Rgba<u8>) -> bool {
    p[0] > 215 && p[1] > 220 && p[2] > 235
}

/// Spark-coloured pixels in the gap between the spheres (the spheres excluded).
fn in_gap(image: &RgbaImage) -> Vec<(u32, u32)> {
    let (a, b) = sparks::spark_ends();
    let ((ax, ay), (bx, _)) = (project(a), project(b));
    image
        .enumerate_pixels()
        .filter(|(x, y, p)| {
            (*x as f32) > ax + 3.0
                && (*x as f32) < bx - 3.0
                && (*y as f32 - ay).abs() < 90.0
                && spark_pixel(p)
        })
        .map(|(x, y, _)| (x, y))
        .collect()
}

fn near(image: &RgbaImage, point: Vec3, radius: i32) -> bool {
    let (px, py) = project(point);
    (-radius..=radius).any(|dx| {
        (-radius..=radius).any(|dy| {
            let (x, y) = (px as i32 + dx, py as i32 + dy);
            x >= 0
                && y >= 0
                && (x as u32) < W
                && (y as u32) < H
                && spark_pixel(image.get_pixel(x as u32, y as u32))
        })
    })
}

#[test]
fn a_bright_spark_joins_the_spheres_and_seeds_differ() {
    if !support::vulkan_available() {
        return;
    }
    let (a, b) = sparks::spark_ends();
    for kind in [SparkKind::Single, SparkKind::Branching] {
        let one = frame(kind, 1, 0.3);
        let two = frame(kind, 2, 0.3);
        let gap = in_gap(&one);
        assert!(
            gap.len() > 40,
            "{kind:?}: a spark crosses the gap ({} pixels)",
            gap.len()
        );
        assert!(
            near(&one, a, 6) && near(&one, b, 6),
            "{kind:?}: the spark touches both spheres"
        );
        let other = in_gap(&two);
        let only_one = gap.iter().filter(|p| !other.contains(p)).count();
        assert!(
            only_one > gap.len() / 4,
            "{kind:?}: another seed draws another spark"
        );
        one.save(support::output_dir().join(format!("spark-{kind:?}.png")))
            .unwrap();
    }
}

#[test]
fn ex5c_shows_nothing_while_off_and_a_spark_while_on() {
    if !support::vulkan_available() {
        return;
    }
    let schedule = OnOff::new(0);
    let on = (0..400)
        .map(|i| f64::from(i) * 0.01)
        .find(|&t| schedule.on_since(t).is_some() && t > 1.0)
        .unwrap();
    let off = (0..400)
        .map(|i| f64::from(i) * 0.01)
        .find(|&t| schedule.on_since(t).is_none() && t > 1.0)
        .unwrap();
    assert!(
        in_gap(&frame(SparkKind::Blinking, 0, on)).len() > 40,
        "on at {on} s"
    );
    assert!(
        in_gap(&frame(SparkKind::Blinking, 0, off)).is_empty(),
        "off at {off} s"
    );
}

#[test]
fn sparks_reuse_their_line_buffers() {
    if !support::vulkan_available() {
        return;
    }
    let program = support::program::<Ex5b>(0);
    let mut capacities = Vec::new();
    let mut meshes = Vec::new();
    support::animate(program, 64, 64, 40, 10.0, |headless| {
        capacities.push(headless.frame_loop.gpu.raster.line_capacity());
        meshes.push(headless.frame_loop.gpu.raster.mesh_count());
    });
    assert!(meshes.iter().all(|&m| m == meshes[0]), "no mesh per spark");
    let last = capacities.last().unwrap();
    assert!(
        last.iter().all(|&c| c > 0),
        "each frame in flight has its buffer"
    );
    assert_eq!(
        &capacities[20], last,
        "buffers are reused once large enough"
    );
}

fn brightness(image: &RgbaImage) -> f64 {
    image
        .pixels()
        .map(|p| f64::from(p[0]) + f64::from(p[1]) + f64::from(p[2]))
        .sum::<f64>()
        / f64::from(image.width() * image.height())
}

/// G turns on the compute glow over the raster frame, and the spark lights the
/// scene; headless with validation (and synchronization validation) silent, and
/// toggled by a script as in a window.
#[test]
fn g_adds_the_compute_glow_and_the_spark_lights_the_scene() {
    if !support::vulkan_available() {
        return;
    }
    let mut options = support::headless(W, H);
    options.at = 0.3;
    let plain = support::render(support::program::<Ex5b>(0), &options).remove(0);
    let mut glowing = support::program::<Ex5b>(0);
    glowing.glow = true;
    let glow = support::render(glowing, &options).remove(0);
    glow.save(support::output_dir().join("ex5b-glow.png"))
        .unwrap();
    assert!(
        brightness(&glow) > brightness(&plain) * 1.02,
        "the glow and the spark's light brighten the frame: {} against {}",
        brightness(&glow),
        brightness(&plain)
    );
    let gap = in_gap(&glow).len();
    assert!(gap > in_gap(&plain).len(), "the glow widens the spark");

    options.frames = Some(3);
    options.fps = 10.0;
    options.at = 0.1;
    let toggled = support::render_script(support::program::<Ex5b>(0), &options, "0.15 key G");
    assert!(
        brightness(&toggled[2]) > brightness(&toggled[0]),
        "G in a script"
    );
    let mut animated = support::program::<Ex5c>(0);
    animated.glow = true;
    support::animate(animated, 96, 64, 12, 10.0, |_| {});
}

/// ex5b with the glow on, built at one detail whatever the device.
struct GlowAt<const FULL: bool>(Ex5b);

impl<const FULL: bool> Program for GlowAt<FULL> {
    type Flags = <Ex5b as Program>::Flags;
    type Gpu = <Ex5b as Program>::Gpu;
    const NAME: &'static str = "ex5b-glow-at";
    const ABOUT: &'static str = "ex5b with the glow, at a chosen detail";

    fn new(flags: Self::Flags, seed: u64) -> anyhow::Result<Self> {
        let mut ex5b = Ex5b::new(flags, seed)?;
        ex5b.glow = true;
        Ok(Self(ex5b))
    }

    fn stage(&self) -> Stage {
        self.0.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<Self::Gpu> {
        let detail = if FULL { Detail::Full } else { Detail::Reduced };
        self.0.build(&GpuSetup { detail, ..*setup })
    }

    fn update(&mut self, time: f64) {
        self.0.update(time);
    }

    fn record(&mut self, gpu: &mut Self::Gpu, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.0.record(gpu, frame)
    }
}

/// At reduced detail the lights, the spark's included, are summed per vertex, at full
/// detail per fragment: the frames agree but for a few pixels.
#[test]
fn the_spark_lights_per_vertex_and_per_fragment_agree() {
    if !support::vulkan_available() {
        return;
    }
    let mut options = support::headless(W, H);
    options.at = 0.3;
    let full = support::render(support::program::<GlowAt<true>>(0), &options).remove(0);
    let reduced = support::render(support::program::<GlowAt<false>>(0), &options).remove(0);
    reduced
        .save(support::output_dir().join("ex5b-glow-reduced.png"))
        .unwrap();
    let diff = support::compare::difference(&reduced, &full, 40);
    assert!(
        diff.mean < 1.0 && diff.outliers < 0.005,
        "mean {} outliers {}",
        diff.mean,
        diff.outliers
    );
}

/// ex5b with the glow of a list far larger than the spark's: a million and a half
/// segments at the eye, each reaching every tile.
struct CrowdedGlow(Ex5b);

const CROWD: usize = 1_500_000;

impl Program for CrowdedGlow {
    type Flags = <Ex5b as Program>::Flags;
    type Gpu = <Ex5b as Program>::Gpu;
    const NAME: &'static str = "ex5b-crowded-glow";
    const ABOUT: &'static str = "ex5b with an oversized glow list";

    fn new(flags: Self::Flags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self(Ex5b::new(flags, seed)?))
    }

    fn stage(&self) -> Stage {
        self.0.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<Self::Gpu> {
        self.0.build(setup)
    }

    fn update(&mut self, time: f64) {
        self.0.update(time);
    }

    fn record(&mut self, gpu: &mut Self::Gpu, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        gpu.raster.record(frame, &self.0.show.scene)?;
        let eye = frame.camera.eye;
        let segment = raytrace::TraceSegment::new(eye + Vec3::X * 0.01, eye - Vec3::X * 0.01, 0.01);
        let crowd = GlowBolt {
            segments: vec![segment; CROWD],
            channel: Vec3::ONE,
            glow: Vec3::ONE,
        };
        let glowed = gpu.glow.record(frame, &[crowd], GlowTo::Frame)?;
        let Glowed::LeftOut(why) = glowed else {
            panic!("a glow list of {CROWD} segments in every tile was drawn");
        };
        assert!(why.contains("glow tile indices"), "{why}");
        Ok(())
    }
}

/// Tile lists longer than the device's storage buffers leave the glow out of the
/// frame, with a warning: no error, and validation stays silent.
#[test]
fn a_glow_too_large_for_the_device_is_left_out_of_the_frame() {
    if !support::vulkan_available() {
        return;
    }
    let options = support::headless(96, 64);
    let plain = support::render(support::program::<Ex5b>(0), &options).remove(0);
    let crowded = support::render(support::program::<CrowdedGlow>(0), &options).remove(0);
    assert_eq!(crowded, plain, "the frame without the glow");
}
