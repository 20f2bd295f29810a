//! The `raytrace` program: bolts rendered as the lightning paper does (channel, glow
//! and the bolt lighting a scene), on the GPU by a compute pass, or on the CPU with
//! `--cpu`. Prints `render_ms=<milliseconds>` for every image: the GPU time of the
//! dispatch from timestamps, or the CPU time.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{Context, bail};
use clap::Parser;
use glam::Vec3;
use lightning::dbm::{DbmParams, Shape, Start};
use lightning::{PaperParams, Target};
use raytrace::{
    Camera, Growth, Method, Primitive, RenderParams, Scene, TraceSegment, clip_around, segments_of,
};

use crate::programs::gltf;
use crate::render::bolt_trace::BoltTracer;
use crate::shell::cli::Size;
use crate::shell::context::{self, Validation};
use crate::shell::run::BadParameters;
use crate::shell::{files, stdout};

const AFTER_HELP: &str = "\
Bolt files are the JSON that `bolt` prints. --scene paper builds the paper's figure: two
strikes of the paper's model in its 3-D variant (fixed seeds) on a ground plane with two
spheres and a box, each aimed at the nearest primitive, seen from its own camera unless
--camera is given.

Every rendered image prints render_ms=<milliseconds>: the GPU time of its dispatches
(timestamps), or the CPU time with --cpu.

Exit codes: 0 success, 1 runtime error (no Vulkan, I/O), 2 bad input (arguments, bolt
files, parameters).";

#[derive(Parser, Debug)]
#[command(
    name = "raytrace",
    about = "Renders lightning bolts as the Atkinson-Chamberlain paper does, as a Vulkan compute pass",
    after_help = AFTER_HELP
)]
pub struct RaytraceArgs {
    /// A bolt to render (the JSON of `bolt`); repeatable
    #[arg(long = "bolt", value_name = "FILE")]
    pub bolts: Vec<PathBuf>,
    /// A built-in scene
    #[arg(long, value_enum)]
    pub scene: Option<BuiltIn>,
    /// The model of --scene paper's two strikes: the paper's, or the dielectric
    /// breakdown model grown around the scene's other primitives
    #[arg(long, value_enum, default_value_t = FigureModel::Paper, requires = "scene")]
    pub model: FigureModel,
    /// Pinhole camera: eye, target, up and the vertical field of view in degrees
    #[arg(long, value_name = "EX,EY,EZ:TX,TY,TZ:UX,UY,UZ:FOVY", value_parser = camera, allow_hyphen_values = true)]
    pub camera: Option<Camera>,
    /// The image's width and height in pixels
    #[arg(long, value_name = "WxH", default_value = "700x700")]
    pub size: Size,
    /// The channel's colour, each part 0 or more (above 1 brightens) [default: 1,1,1]
    #[arg(long, value_name = "R,G,B", value_parser = colour, allow_hyphen_values = true)]
    pub channel_color: Option<Vec3>,
    /// The glow's colour, each part 0 or more [default: 0.55,0.5,1]
    #[arg(long, value_name = "R,G,B", value_parser = colour, allow_hyphen_values = true)]
    pub glow_color: Option<Vec3>,
    /// Only the channel and glow, on black
    #[arg(long)]
    pub no_scene: bool,
    /// A filmic tone curve of the exposed value instead of clamping (E above 0)
    #[arg(long, value_name = "E", allow_hyphen_values = true)]
    pub exposure: Option<f32>,
    /// sRGB-encode the output (else 8-bit linear, as the paper)
    #[arg(long)]
    pub srgb: bool,
    /// Points on the bolt each lit pixel samples with a shadow ray [default: 16, or 4
    /// with --shared-light]
    #[arg(long, value_name = "N")]
    pub light_samples: Option<u32>,
    /// Share each pixel's light with the pixels of its 2x2 quad on the same surface:
    /// the noise of 16 samples a pixel from 4, in grain of 2x2 pixels
    #[arg(long)]
    pub shared_light: bool,
    /// Seed of the light samples and of the --scene paper bolts
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u32,
    /// Render on the CPU (the reference, all threads) instead of the GPU
    #[arg(long)]
    pub cpu: bool,
    /// Threads of the CPU reference (0: all), at most 256 [default: all]
    #[arg(long, value_name = "N", requires = "cpu",
          value_parser = clap::value_parser!(u16).range(0..=i64::from(MAX_THREADS)))]
    pub threads: Option<u16>,
    /// Every pixel visits every segment (no tiles), for comparison
    #[arg(long)]
    pub brute_force: bool,
    /// Write N frames of the bolt growing from its start into the --out folder
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=10000))]
    pub animate: Option<u32>,
    /// Encode the animation's frames into this video with ffmpeg
    #[arg(long, value_name = "FILE.mp4", requires = "animate")]
    pub video: Option<PathBuf>,
    /// Render the image N times, printing each render_ms, and write it once (for
    /// timing and profiling)
    #[arg(long, value_name = "N", default_value_t = 1, conflicts_with = "animate",
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub repeat: u32,
    /// The image (FILE.png or FILE.ppm), or the folder of an animation
    #[arg(long, value_name = "FILE|DIR", required_unless_present = "export_gltf")]
    pub out: Option<PathBuf>,
    /// Write the scene's primitives, the bolts and the camera as glTF 2.0
    /// (FILE.glb binary, FILE.gltf JSON), so the scene can be reopened in other tools;
    /// without --out nothing is rendered
    #[arg(long, value_name = "FILE")]
    pub export_gltf: Option<PathBuf>,
    #[command(flatten)]
    pub gltf: crate::programs::gltf::GltfFlags,
}

fn numbers(text: &str, count: usize, what: &str) -> Result<Vec<f32>, String> {
    let values: Vec<f32> = text
        .split(',')
        .map(|v| v.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("expected {what}, got {text:?}"))?;
    if values.len() != count || values.iter().any(|v| !v.is_finite()) {
        return Err(format!("expected {what} of finite numbers, got {text:?}"));
    }
    Ok(values)
}

fn colour(text: &str) -> Result<Vec3, String> {
    let v = numbers(text, 3, "R,G,B")?;
    if v.iter().any(|c| *c < 0.0) {
        return Err(format!("colours are 0 or more, got {text:?}"));
    }
    Ok(Vec3::new(v[0], v[1], v[2]))
}

fn camera(text: &str) -> Result<Camera, String> {
    let parts: Vec<&str> = text.split(':').collect();
    let [eye, target, up, fovy] = parts[..] else {
        return Err(format!(
            "expected EX,EY,EZ:TX,TY,TZ:UX,UY,UZ:FOVY, got {text:?}"
        ));
    };
    let point = |p: &str| numbers(p, 3, "X,Y,Z").map(|v| Vec3::new(v[0], v[1], v[2]));
    let camera = Camera {
        eye: point(eye)?,
        target: point(target)?,
        up: point(up)?,
        fovy_deg: numbers(fovy, 1, "FOVY")?[0],
    };
    camera.basis().map_err(|e| e.to_string())?;
    Ok(camera)
}

/// The most threads `--threads` takes: more than any machine these renders are for
/// has cores (thousands of threads cost far more than they share out).
pub const MAX_THREADS: u16 = 256;

/// Where the figure's two strikes start.
const FIGURE_STARTS: [Vec3; 2] = [Vec3::new(-1.3, 5.0, 0.2), Vec3::new(1.1, 5.0, -0.5)];

/// The bolt seeds of the figure's first `--seed`: chosen so that `--seed 0` has 425
/// segments, near the paper's 417 (other seeds give 300 to 590).
const FIGURE_BOLT_SEEDS: u64 = 27;

/// The built-in scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum BuiltIn {
    /// The paper's figure: two strikes over a ground plane, two spheres and a box
    Paper,
}

/// Which model grows the figure's strikes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FigureModel {
    Paper,
    Dbm,
}

/// The grid of the figure's DBM strikes, cells along the longest side.
pub const FIGURE_DBM_GRID: u32 = 96;

/// The paper's figure: its scene, its camera and two strikes at the nearest primitive.
pub fn paper_figure(seed: u32) -> anyhow::Result<(Scene, Camera, Vec<lightning::Bolt>)> {
    figure(seed, FigureModel::Paper)
}

/// The paper's figure with its strikes grown by `model`. With DBM, each strike's
/// target is the primitive nearest its start, and the spheres and the box it does not
/// strike are obstacles it grows around.
pub fn figure(
    seed: u32,
    model: FigureModel,
) -> anyhow::Result<(Scene, Camera, Vec<lightning::Bolt>)> {
    if model == FigureModel::Dbm {
        let (scene, camera, _) = figure(seed, FigureModel::Paper)?;
        let mut bolts = Vec::new();
        for (k, start) in FIGURE_STARTS.into_iter().enumerate() {
            let nearest = scene
                .primitives
                .iter()
                .min_by(|a, b| {
                    a.closest_point(start)
                        .distance(start)
                        .total_cmp(&b.closest_point(start).distance(start))
                })
                .expect("the figure has primitives");
            let shape = |p: &Primitive| match *p {
                Primitive::Sphere { centre, radius, .. } => Shape::Sphere { centre, radius },
                Primitive::Plane { offset, .. } => Shape::Ground { y: offset },
                Primitive::Box { min, max, .. } => Shape::Box { min, max },
            };
            let params = DbmParams {
                start: Start::Point(start),
                target: shape(nearest),
                obstacles: scene
                    .primitives
                    .iter()
                    .filter(|p| *p != nearest && !matches!(p, Primitive::Plane { .. }))
                    .map(shape)
                    .collect(),
                grid: FIGURE_DBM_GRID,
                eta: 2.5,
                radius: 0.04,
                ..DbmParams::default()
            };
            let seed = u64::from(seed) * 2 + k as u64;
            bolts.push(lightning::dbm::dbm(&params, seed)?.bolt);
        }
        return Ok((scene, camera, bolts));
    }
    let scene = Scene::paper();
    let camera = Camera {
        eye: Vec3::new(0.0, 2.4, 8.5),
        target: Vec3::new(0.0, 1.9, 0.0),
        up: Vec3::Y,
        fovy_deg: 45.0,
    };
    let mut bolts = Vec::new();
    for (k, start) in FIGURE_STARTS.into_iter().enumerate() {
        let target = nearest_point(&scene.primitives, start);
        let params = PaperParams {
            start,
            target: Target::Point(target),
            branch_range: Some((2, 40)),
            three_d: true,
            ..PaperParams::default()
        };
        bolts.push(lightning::paper(
            &params,
            u64::from(seed) * 2 + k as u64 + FIGURE_BOLT_SEEDS,
        )?);
    }
    Ok((scene, camera, bolts))
}

/// The closest point of the scene to `p`: where a bolt from `p` strikes.
pub fn nearest_point(primitives: &[Primitive], p: Vec3) -> Vec3 {
    primitives
        .iter()
        .map(|q| q.closest_point(p))
        .min_by(|a, b| a.distance(p).total_cmp(&b.distance(p)))
        .unwrap_or(p - Vec3::Y)
}

enum Renderer {
    Gpu(Box<BoltTracer>, std::sync::Arc<gpu::Device>),
    Cpu(Option<usize>),
}

impl Renderer {
    fn render(
        &self,
        params: &RenderParams,
        segments: &[TraceSegment],
        method: Method,
    ) -> anyhow::Result<(Vec<u8>, f64)> {
        match self {
            Self::Gpu(tracer, _) => {
                let started = Instant::now();
                let traced = tracer.render(params, segments, method)?;
                let ms = traced
                    .gpu_ms
                    .unwrap_or_else(|| started.elapsed().as_secs_f64() * 1000.0);
                Ok((traced.rgb, ms))
            }
            Self::Cpu(threads) => {
                let started = Instant::now();
                let rgb = raytrace::render(params, segments, method, *threads)?;
                Ok((rgb, started.elapsed().as_secs_f64() * 1000.0))
            }
        }
    }
}

/// Runs `raytrace` with `args`.
pub fn run(args: &RaytraceArgs) -> anyhow::Result<()> {
    // The same environment checks as every other program, before any work.
    context::check_environment()?;
    let (mut params, bolts) = prepare(args).map_err(BadParameters::of)?;
    if params.scene.is_none() {
        params.light_samples = 1;
    }
    let floor = params.scene.as_ref().and_then(|s| {
        s.primitives.iter().find_map(|p| match *p {
            Primitive::Plane { normal, offset, .. } if normal == Vec3::Y => Some(offset),
            _ => None,
        })
    });
    let segments = clip_around(segments_of(&bolts, floor), params.camera.eye);
    params
        .validate(&segments)
        .map_err(|e| BadParameters(e.into()))?;
    check_outputs(args, &params, &bolts)?;
    if let Some(path) = &args.export_gltf {
        export_gltf(path, args, &params, &bolts)?;
        let line = path.display().to_string();
        match &args.out {
            Some(out) if stdout::is_stdout(out) => stdout::note(line),
            _ => stdout::say(line)?,
        }
    }
    let Some(out) = &args.out else {
        return Ok(());
    };
    let method = if args.brute_force {
        Method::BruteForce
    } else {
        Method::Tiled
    };
    let renderer = Renderer::for_args(args)?;
    match args.animate {
        None => still(args.repeat, out, &renderer, &params, &segments, method)?,
        Some(frames) => {
            let animation = Animation {
                dir: out,
                frames,
                video: args.video.as_deref(),
            };
            animate(animation, &renderer, &params, &bolts, floor, method)?;
        }
    }
    if let Renderer::Gpu(_, device) = &renderer {
        let log = device.instance().validation_log().clone();
        drop(renderer);
        crate::shell::run::check_validation(&log)?;
    }
    Ok(())
}

/// Refuses, before any work, outputs that cannot be written: a glTF file of a bad
/// format or in a missing folder, an image of an unknown format, an animation's
/// folder that is a file.
fn check_outputs(
    args: &RaytraceArgs,
    params: &RenderParams,
    bolts: &[lightning::Bolt],
) -> anyhow::Result<()> {
    if let Some(path) = &args.export_gltf {
        crate::shell::video::check_parent(path)?;
        gltf::format_of(path).map_err(BadParameters)?;
        let style = args.gltf.style(params.channel_color, params.glow_color);
        export::check_bolts(bolts, &style).map_err(|e| BadParameters(e.into()))?;
    }
    match (args.animate, &args.video, &args.out) {
        (_, _, None) => {}
        (None, _, Some(out)) => {
            crate::shell::video::check_parent(out)?;
            files::rgb_format(out).map_err(BadParameters)?;
        }
        (Some(_), video, Some(out)) => {
            if out.exists() && !out.is_dir() {
                return Err(BadParameters(anyhow::anyhow!(
                    "{} is a file, not a folder for the frames",
                    out.display()
                ))
                .into());
            }
            if let Some(video) = video {
                crate::shell::video::check_parent(video)?;
            }
        }
    }
    Ok(())
}

impl Renderer {
    /// The renderer `args` ask for: the CPU's (`--cpu`) or a GPU device's.
    fn for_args(args: &RaytraceArgs) -> anyhow::Result<Self> {
        Ok(if args.cpu {
            Renderer::Cpu(args.threads.map(usize::from))
        } else {
            let instance = context::create_instance(Vec::new(), Validation::from_env()?)?;
            let device =
                context::create_device(&instance, None, "raytrace", &BoltTracer::REQUIREMENTS)?;
            Renderer::Gpu(Box::new(BoltTracer::new(&device)?), device)
        })
    }
}

/// Renders one image `repeat` times (Ctrl+C between repeats stops them; the last
/// image is still written) and writes it to `out`.
fn still(
    repeat: u32,
    out: &Path,
    renderer: &Renderer,
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
) -> anyhow::Result<()> {
    // An image written to stdout (`--out /dev/stdout`) is all that goes there:
    // the render_ms lines and the path go to stderr instead.
    let to_stdout = stdout::is_stdout(out);
    let report = |line: String| {
        if to_stdout {
            stdout::note(line);
            Ok(())
        } else {
            stdout::say(line)
        }
    };
    // Ctrl+C between repeats stops them; the last image is still written. Each
    // render's time is printed as the next one starts, the last once its image
    // is written: a single render that cannot be written prints nothing.
    let mut rgb = Vec::new();
    let mut last = None;
    for _ in 0..repeat {
        if let Some(line) = last.take() {
            report(line)?;
        }
        let (image, ms) = renderer.render(params, segments, method)?;
        last = Some(format!("render_ms={ms:.3}"));
        rgb = image;
        if crate::shell::signals::stop_requested() {
            break;
        }
    }
    files::write_rgb(out, params.width, params.height, &rgb)?;
    if let Some(line) = last {
        report(line)?;
    }
    report(out.display().to_string())?;
    if crate::shell::signals::stop_requested() {
        return Err(crate::shell::signals::Interrupted.into());
    }
    Ok(())
}

/// The scene (unless --no-scene), the bolts and the camera as glTF.
fn export_gltf(
    path: &Path,
    args: &RaytraceArgs,
    params: &RenderParams,
    bolts: &[lightning::Bolt],
) -> anyhow::Result<()> {
    let mut scene = export::Export::new();
    for (k, primitive) in params.scene.iter().flat_map(|s| &s.primitives).enumerate() {
        let kind = match primitive {
            Primitive::Sphere { .. } => "sphere",
            Primitive::Plane { .. } => "plane",
            Primitive::Box { .. } => "box",
        };
        scene.primitive(&format!("{kind} {}", k + 1), primitive)?;
    }
    let style = args.gltf.style(params.channel_color, params.glow_color);
    for (k, bolt) in bolts.iter().enumerate() {
        scene.bolt(&format!("bolt {}", k + 1), bolt, &style)?;
    }
    let aspect = params.width as f32 / params.height as f32;
    scene.camera("camera", &params.camera, aspect)?;
    gltf::write(path, scene)
}

fn prepare(args: &RaytraceArgs) -> anyhow::Result<(RenderParams, Vec<lightning::Bolt>)> {
    let (scene, default_camera, mut bolts) = match args.scene {
        Some(BuiltIn::Paper) => {
            let (scene, camera, bolts) = figure(args.seed, args.model)?;
            (Some(scene), Some(camera), bolts)
        }
        None => (Some(Scene::paper()), None, Vec::new()),
    };
    for path in &args.bolts {
        bolts.push(crate::programs::files::load_bolt(path)?);
    }
    if bolts.is_empty() {
        bail!("nothing to render: give --bolt FILE (from `bolt`) or --scene paper");
    }
    let camera = args.camera.or(default_camera).unwrap_or(Camera {
        eye: Vec3::new(0.0, 0.5, 7.0),
        target: Vec3::ZERO,
        up: Vec3::Y,
        fovy_deg: 45.0,
    });
    let mut params = RenderParams::new(args.size.width, args.size.height, camera);
    if let Some(c) = args.channel_color {
        params.channel_color = c;
    }
    if let Some(c) = args.glow_color {
        params.glow_color = c;
    }
    params.scene = if args.no_scene { None } else { scene };
    params.exposure = args.exposure;
    params.srgb = args.srgb;
    params.light_samples = args
        .light_samples
        .unwrap_or(if args.shared_light { 4 } else { 16 });
    params.shared_light = args.shared_light;
    params.seed = args.seed;
    Ok((params, bolts))
}

/// Where a growth animation goes: its frames' folder, their number and the video.
struct Animation<'a> {
    dir: &'a Path,
    frames: u32,
    video: Option<&'a Path>,
}

fn animate(
    Animation { dir, frames, video }: Animation<'_>,
    renderer: &Renderer,
    params: &RenderParams,
    bolts: &[lightning::Bolt],
    floor: Option<f32>,
    method: Method,
) -> anyhow::Result<()> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let growth = Growth::new(bolts, frames);
    let bar = indicatif::ProgressBar::new(u64::from(frames));
    let mut total_ms = 0.0;
    for frame in 0..frames {
        if crate::shell::signals::stop_requested() {
            bar.finish_and_clear();
            return Err(crate::shell::signals::Interrupted.into());
        }
        let segments = clip_around(segments_of(&growth.frame(frame), floor), params.camera.eye);
        let (rgb, ms) = renderer.render(params, &segments, method)?;
        total_ms += ms;
        let path = dir.join(format!("raytrace-{frame:04}.png"));
        files::write_rgb(&path, params.width, params.height, &rgb)?;
        bar.suspend(|| stdout::say(format!("render_ms={ms:.3}")))?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    stdout::say(format!(
        "{frames} frames in {} ({total_ms:.3} ms of rendering in all)",
        dir.display()
    ))?;
    if let Some(video) = video {
        crate::shell::video::encode(dir, "raytrace", 15.0, video)?;
        stdout::say(video.display())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_help_gives_the_renderers_default_colours() {
        let help = RaytraceArgs::command().render_long_help().to_string();
        let camera = Camera {
            eye: Vec3::Z,
            target: Vec3::ZERO,
            up: Vec3::Y,
            fovy_deg: 45.0,
        };
        let params = RenderParams::new(1, 1, camera);
        for (name, c) in [
            ("channel", params.channel_color),
            ("glow", params.glow_color),
        ] {
            let default = format!("[default: {},{},{}]", c.x, c.y, c.z);
            assert!(
                help.contains(&default),
                "the {name}'s {default} in:\n{help}"
            );
        }
    }
}
