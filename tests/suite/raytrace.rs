//! `raytrace` on the real driver against the CPU reference: the compute pass matches
//! it within 2/255 on 99.5% of pixels (channel and glow alone, and the full scene),
//! tiled matches brute force, bolts crossing behind the camera and zero-length
//! segments included; PNG and PPM hold the same pixels; the growth animation grows
//! to the still image; bad input is refused with nothing written.

use crate::support;

use std::process::{Command, Output};

use frankenlab::programs::raytrace::paper_figure;
use frankenlab::render::bolt_trace::{BoltTracer, MAX_GPU_PRIMITIVES};
use frankenlab::shell::context::{Validation, create_instance};
use glam::Vec3;
use raytrace::{Camera, Method, RenderParams, TraceSegment, segments_of};

/// Share of the channels of `a` and `b` more than 2/255 apart, and the largest gap.
fn mismatch(a: &[u8], b: &[u8]) -> (f64, u8) {
    assert_eq!(a.len(), b.len());
    let off = a.iter().zip(b).filter(|(x, y)| x.abs_diff(**y) > 2).count();
    let worst = a
        .iter()
        .zip(b)
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0);
    (off as f64 / a.len() as f64, worst)
}

struct Gpu {
    tracer: BoltTracer,
    device: std::sync::Arc<gpu::Device>,
}

impl Gpu {
    fn new() -> Option<Self> {
        if !support::vulkan_available() {
            return None;
        }
        let instance = create_instance(Vec::new(), Validation::Required).unwrap();
        let device = gpu::Device::new(
            &instance,
            None,
            &gpu::DeviceChoice::Best,
            &BoltTracer::REQUIREMENTS,
        )
        .unwrap();
        Some(Self {
            tracer: BoltTracer::new(&device).unwrap(),
            device,
        })
    }

    fn assert_silent(self) {
        let log = self.device.instance().validation_log().clone();
        drop(self.tracer);
        drop(self.device);
        assert_eq!(log.count(), 0, "{:#?}", log.messages());
    }
}

fn figure(size: u32) -> (RenderParams, Vec<TraceSegment>) {
    let (scene, camera, bolts) = paper_figure(0).unwrap();
    let mut params = RenderParams::new(size, size, camera);
    params.scene = Some(scene);
    (params, segments_of(&bolts, Some(0.0)))
}

/// The figure's segments plus ones that pass behind the camera and ones of zero length.
fn hostile_segments(camera: &Camera, mut segments: Vec<TraceSegment>) -> Vec<TraceSegment> {
    let eye = camera.eye;
    segments.push(TraceSegment::new(
        eye + Vec3::new(-0.5, 0.2, 2.0),
        eye + Vec3::new(0.4, -0.1, -3.0),
        0.03,
    ));
    segments.push(TraceSegment::new(
        eye + Vec3::new(0.0, 0.0, 1.0),
        eye + Vec3::new(0.0, 0.0, 1.0),
        0.05,
    ));
    segments.push(TraceSegment::new(
        Vec3::new(0.3, 2.0, 0.0),
        Vec3::new(0.3, 2.0, 0.0),
        0.04,
    ));
    segments.push(TraceSegment::new(
        eye + Vec3::new(-2.0, -0.3, -0.5),
        eye + Vec3::new(2.0, -0.3, -0.5),
        0.02,
    ));
    segments
}

fn save(name: &str, params: &RenderParams, rgb: &[u8]) {
    let path = support::output_dir().join(format!("{name}.png"));
    frankenlab::shell::files::write_rgb(&path, params.width, params.height, rgb).unwrap();
}

#[test]
fn the_compute_pass_matches_the_cpu_reference() {
    let Some(gpu) = Gpu::new() else { return };
    let (full, segments) = figure(160);
    let segments = hostile_segments(&full.camera, segments);
    let mut glow_only = full.clone();
    glow_only.scene = None;
    glow_only.light_samples = 1;
    // Light shared in 2 x 2 quads, on an odd size: the last column and row of quads
    // are half empty.
    let mut shared = full.clone();
    shared.shared_light = true;
    shared.light_samples = 4;
    (shared.width, shared.height) = (157, 93);
    for (name, params) in [
        ("raytrace-glow", &glow_only),
        ("raytrace-scene", &full),
        ("raytrace-shared", &shared),
    ] {
        let gpu_image = gpu
            .tracer
            .render(params, &segments, Method::Tiled)
            .unwrap()
            .rgb;
        let cpu_image = raytrace::render(params, &segments, Method::Tiled, None).unwrap();
        save(&format!("{name}-gpu"), params, &gpu_image);
        save(&format!("{name}-cpu"), params, &cpu_image);
        let (share, worst) = mismatch(&gpu_image, &cpu_image);
        assert!(
            share <= 0.005,
            "{name}: {:.3}% off by more than 2/255 (worst {worst})",
            share * 100.0
        );
        let lit = gpu_image.iter().filter(|&&c| c > 40).count();
        assert!(
            lit > gpu_image.len() / 50,
            "{name}: the image is nearly black"
        );
    }
    gpu.assert_silent();
}

#[test]
fn tiles_match_brute_force_on_the_gpu() {
    let Some(gpu) = Gpu::new() else { return };
    let (params, segments) = figure(128);
    let segments = hostile_segments(&params.camera, segments);
    let tiled = gpu
        .tracer
        .render(&params, &segments, Method::Tiled)
        .unwrap();
    let brute = gpu
        .tracer
        .render(&params, &segments, Method::BruteForce)
        .unwrap();
    let (share, worst) = mismatch(&tiled.rgb, &brute.rgb);
    assert!(share <= 0.005, "{:.3}% off (worst {worst})", share * 100.0);
    assert!(
        tiled.pairs * 5 < brute.pairs,
        "tiles visit fewer pairs: {} against {}",
        tiled.pairs,
        brute.pairs
    );
    gpu.assert_silent();
}

fn raytrace_command(args: &[&str]) -> Output {
    support::bin::run("raytrace", args)
}

/// `bolt` alone on black at 64x64, seen from 7 units in front, written to `png`.
fn render_bolt(bolt: &std::path::Path, png: &std::path::Path) -> Output {
    raytrace_command(&[
        "--bolt",
        bolt.to_str().unwrap(),
        "--no-scene",
        "--size",
        "64x64",
        "--camera",
        "0,0,7:0,0,0:0,1,0:45",
        "--out",
        png.to_str().unwrap(),
    ])
}

/// `--shared-light` takes 4 samples a pixel unless told otherwise, on the GPU as on the
/// CPU.
#[test]
fn shared_light_from_the_command_line_takes_four_samples_on_both_renderers() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("raytrace-shared");
    let render = |name: &str, extra: &[&str]| -> Vec<u8> {
        let path = dir.join(name);
        let mut args = vec!["--scene", "paper", "--size", "90x61", "--shared-light"];
        args.extend(extra);
        args.extend(["--out", path.to_str().unwrap()]);
        let out = raytrace_command(&args);
        support::bin::assert_success(&out);
        std::fs::read(&path).unwrap()
    };
    let gpu = render("gpu.ppm", &[]);
    assert_eq!(gpu, render("gpu-4.ppm", &["--light-samples", "4"]));
    assert_ne!(gpu, render("gpu-16.ppm", &["--light-samples", "16"]));
    let cpu = render("cpu.ppm", &["--cpu"]);
    let (share, worst) = mismatch(&gpu, &cpu);
    assert!(share <= 0.005, "{:.3}% off (worst {worst})", share * 100.0);
}

#[test]
fn png_and_ppm_hold_the_same_pixels_and_render_ms_is_printed_for_each_render() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("raytrace-formats");
    for (name, repeat) in [("figure.png", "1"), ("figure.ppm", "3")] {
        let path = dir.join(name);
        let out = raytrace_command(&[
            "--scene",
            "paper",
            "--size",
            "96x80",
            "--repeat",
            repeat,
            "--out",
            path.to_str().unwrap(),
        ]);
        let stdout = String::from_utf8_lossy(&out.stdout);
        support::bin::assert_success(&out);
        let times: Vec<f64> = stdout
            .lines()
            .filter_map(|l| l.strip_prefix("render_ms="))
            .map(|ms| ms.parse().unwrap())
            .collect();
        assert_eq!(times.len().to_string(), repeat, "{stdout}");
        assert!(times.iter().all(|&ms| ms > 0.0), "{times:?}");
    }
    let png = image::open(dir.join("figure.png"))
        .unwrap()
        .to_rgb8()
        .into_raw();
    let ppm = std::fs::read(dir.join("figure.ppm")).unwrap();
    let header = b"P6\n96 80\n255\n";
    assert!(ppm.starts_with(header));
    assert!(png == ppm[header.len()..], "PNG and PPM differ");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_image_written_to_stdout_is_all_that_stdout_holds() {
    if !support::vulkan_available() {
        return;
    }
    let out = raytrace_command(&[
        "--scene",
        "paper",
        "--size",
        "40x30",
        "--repeat",
        "2",
        "--out",
        "/dev/stdout",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    support::bin::assert_success(&out);
    let image = image::load_from_memory(&out.stdout).expect("stdout is one PNG");
    assert_eq!((image.width(), image.height()), (40, 30));
    assert!(
        out.stdout.starts_with(b"\x89PNG"),
        "nothing before the image"
    );
    assert!(out.stdout.ends_with(b"IEND\xaeB`\x82"), "nothing after it");
    assert_eq!(stderr.matches("render_ms=").count(), 2, "{stderr}");
    assert!(stderr.contains("/dev/stdout"), "{stderr}");
}

#[test]
fn bolt_files_from_bolt_render_and_bad_input_writes_nothing() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("raytrace-bad");
    let bolt = dir.join("bolt.json");
    let printed = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args(["--model", "paper", "--seed", "4"])
        .output()
        .unwrap();
    std::fs::write(&bolt, &printed.stdout).unwrap();
    let out_path = dir.join("bolt.png");
    let out = render_bolt(&bolt, &out_path);
    support::bin::assert_success(&out);
    assert!(out_path.exists());

    let nan = dir.join("nan.json");
    let mut document: serde_json::Value = serde_json::from_slice(&printed.stdout).unwrap();
    document["segments"][0]["radius"] = serde_json::json!(1e39);
    std::fs::write(&nan, document.to_string()).unwrap();
    let orphan = dir.join("orphan.json");
    let mut document: serde_json::Value = serde_json::from_slice(&printed.stdout).unwrap();
    document["segments"][3]["parent"] = serde_json::json!(999_999);
    std::fs::write(&orphan, document.to_string()).unwrap();
    let truncated = dir.join("truncated.json");
    std::fs::write(&truncated, "{\"model\":\"spark\",\"params\":").unwrap();
    let target = dir.join("never.png");
    let t = target.to_str().unwrap();
    let (jpeg, frames) = (dir.join("never.jpg"), dir.join("never-frames"));
    for (args, expected) in [
        (
            vec!["--bolt", "/nonexistent/bolt.json", "--out", t],
            "reading",
        ),
        (
            vec!["--bolt", truncated.to_str().unwrap(), "--out", t],
            "not a bolt file",
        ),
        (
            vec!["--bolt", nan.to_str().unwrap(), "--out", t],
            "not finite",
        ),
        (
            vec![
                "--bolt",
                orphan.to_str().unwrap(),
                "--animate",
                "2",
                "--out",
                t,
            ],
            "not an earlier one",
        ),
        (
            vec!["--scene", "paper", "--size", "0x10", "--out", t],
            "--size",
        ),
        (
            vec![
                "--scene",
                "paper",
                "--camera",
                "0,0,5:0,0,0:0,0,1:45",
                "--out",
                t,
            ],
            "parallel",
        ),
        (
            vec!["--scene", "paper", "--out", "/nonexistent/folder/x.png"],
            "does not exist",
        ),
        (
            vec![
                "--bolt",
                bolt.to_str().unwrap(),
                "--animate",
                "2",
                "--out",
                bolt.to_str().unwrap(),
            ],
            "not a folder for the frames",
        ),
        (
            vec!["--scene", "moon", "--out", t],
            "invalid value 'moon' for '--scene",
        ),
        (
            vec!["--scene", "paper", "--channel-color", "-1,0,0", "--out", t],
            "colours are 0 or more",
        ),
        (
            vec!["--scene", "paper", "--out", jpeg.to_str().unwrap()],
            "neither FILE.png nor FILE.ppm",
        ),
        (
            vec![
                "--scene",
                "paper",
                "--animate",
                "2",
                "--out",
                frames.to_str().unwrap(),
                "--video",
                "/nonexistent/folder/growth.mp4",
            ],
            "does not exist",
        ),
        (vec!["--out", t], "nothing to render"),
    ] {
        let out = raytrace_command(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(expected),
            "{args:?}: expected {expected:?} in {err}"
        );
        for never in [&target, &jpeg, &frames] {
            assert!(!never.exists(), "{args:?} wrote {}", never.display());
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--animate N` writes N frames of the bolt growing from its start to the still
/// image, each with its `render_ms` line; with `--no-scene` no pixel ever darkens as
/// segments are added. `--video` makes a video with ffmpeg, or says it cannot.
/// raytrace checks the environment as every program does: a bad FRANKENLAB_MSAA or
/// FRANKENLAB_DETAIL is bad input, before any work.
#[test]
fn a_bad_environment_value_is_refused_as_by_every_program() {
    for (name, value) in [("FRANKENLAB_MSAA", "7"), ("FRANKENLAB_DETAIL", "bogus")] {
        let out = support::bin::command("raytrace")
            .args(["--scene", "paper", "--size", "8x8", "--out", "/dev/null"])
            .env(name, value)
            .output()
            .unwrap();
        let err = support::bin::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{name}={value}: {err}");
        assert!(err.contains(name), "{err}");
    }
}

/// A bolt made by another tool: plain segments, with nothing but their ends (and a
/// byte-order mark), render as the channel on black.
#[test]
fn a_file_of_plain_segments_renders() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("raytrace-plain");
    let bolt = dir.join("plain.json");
    std::fs::write(
        &bolt,
        "\u{feff}{\"segments\": [{\"start\": [0, 2, 0], \"end\": [0.2, 0, 0]},\n\
         {\"start\": [0.2, 0, 0], \"end\": [0, -2, 0], \"radius\": 0.05}]}",
    )
    .unwrap();
    let png = dir.join("plain.png");
    let out = render_bolt(&bolt, &png);
    support::bin::assert_success(&out);
    let image = image::open(&png).unwrap().to_rgb8();
    let lit = image.pixels().filter(|p| p[0] > 128).count();
    assert!((20..2000).contains(&lit), "{lit} bright pixels");
}

#[test]
fn the_growth_animation_grows_from_the_start_to_the_still_image() {
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("raytrace-growth");
    let frames_dir = dir.join("frames");
    let video = dir.join("growth.mp4");
    let view = ["--scene", "paper", "--no-scene", "--size", "64x64"];
    let mut args = view.to_vec();
    let (frames_arg, video_arg) = (frames_dir.to_str().unwrap(), video.to_str().unwrap());
    args.extend(["--animate", "4", "--out", frames_arg, "--video", video_arg]);
    let out = raytrace_command(&args);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(stdout.matches("render_ms=").count(), 4, "{stdout}");
    assert!(stdout.contains("4 frames in"), "{stdout}");
    if stderr.contains("ffmpeg is not installed") {
        assert_eq!(out.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains(frames_arg),
            "names the frames' folder: {stderr}"
        );
    } else {
        support::bin::assert_success(&out);
        assert!(std::fs::metadata(&video).unwrap().len() > 0);
    }
    let frames: Vec<Vec<u8>> = (0..4)
        .map(|f| {
            let path = frames_dir.join(format!("raytrace-{f:04}.png"));
            image::open(path).unwrap().to_rgb8().into_raw()
        })
        .collect();
    for (f, pair) in frames.windows(2).enumerate() {
        assert!(
            pair[0].iter().zip(&pair[1]).all(|(a, b)| a <= b),
            "frame {f} has a pixel brighter than frame {}",
            f + 1
        );
    }
    // The bolts start at the top of the view: the first frame is lit higher up.
    let lit_row = |rgb: &[u8]| {
        let rows: Vec<usize> = rgb
            .chunks(3)
            .enumerate()
            .filter(|(_, p)| p[0] > 100)
            .map(|(i, _)| i / 64)
            .collect();
        assert!(!rows.is_empty(), "something is lit");
        rows.iter().sum::<usize>() as f64 / rows.len() as f64
    };
    assert!(lit_row(&frames[0]) + 5.0 < lit_row(&frames[3]));
    let still = dir.join("still.png");
    let mut args = view.to_vec();
    args.extend(["--out", still.to_str().unwrap()]);
    assert_eq!(raytrace_command(&args).status.code(), Some(0));
    let still = image::open(still).unwrap().to_rgb8().into_raw();
    assert!(still == frames[3], "the last frame is the still image");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scene_past_the_uniform_block_is_refused_and_one_at_it_renders() {
    let Some(gpu) = Gpu::new() else { return };
    let (mut params, segments) = figure(32);
    let sphere = |k: usize| raytrace::Primitive::Sphere {
        centre: Vec3::new(k as f32 * 0.01 - 2.0, -5.0, 0.0),
        radius: 0.001,
        albedo: Vec3::ONE,
    };
    let scene = params.scene.as_mut().unwrap();
    let room = MAX_GPU_PRIMITIVES - scene.primitives.len();
    scene.primitives.extend((0..room).map(sphere));
    let full = gpu
        .tracer
        .render(&params, &segments, Method::Tiled)
        .unwrap();
    assert_eq!(full.rgb.len(), 32 * 32 * 3);
    params.scene.as_mut().unwrap().primitives.push(sphere(room));
    let error = gpu
        .tracer
        .render(&params, &segments, Method::Tiled)
        .err()
        .expect("one primitive too many is refused");
    assert!(
        error
            .to_string()
            .contains(&format!("at most {MAX_GPU_PRIMITIVES} primitives")),
        "{error}"
    );
    gpu.assert_silent();
}

/// An image whose pixels pass the device's largest storage buffer is refused with a
/// message, before anything is bound (lavapipe's 128 MiB hold 33.5 million pixels;
/// 16384 x 16384 was a validation error).
#[test]
fn an_image_past_the_storage_buffer_range_is_refused() {
    let Some(gpu) = Gpu::new() else { return };
    let (mut params, segments) = figure(32);
    let most = u64::from(gpu.device.info().max_storage_buffer_range) / 4;
    let side = 16384; // the largest --size

    if u64::from(side) * u64::from(side) <= most {
        return; // this device takes the largest image
    }
    (params.width, params.height) = (side, side);
    let error = gpu
        .tracer
        .render(&params, &segments, Method::Tiled)
        .err()
        .expect("too large an image is refused");
    let message = error.to_string();
    assert!(
        message.contains(&format!("{side}x{side}")) && message.contains("--cpu"),
        "{message}"
    );
    gpu.assert_silent();
}

#[test]
fn ctrl_c_stops_repeated_renders_and_the_last_image_is_written() {
    use std::io::{BufRead, BufReader};
    if !support::vulkan_available() {
        return;
    }
    let dir = support::temp_dir("raytrace-interrupt");
    let path = dir.join("figure.png");
    let mut child = Command::new(env!("CARGO_BIN_EXE_raytrace"))
        .args([
            "--scene", "paper", "--size", "64x64", "--repeat", "1000", "--out",
        ])
        .arg(&path)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stdout.take().unwrap()).lines();
    for _ in 0..2 {
        let line = lines.next().expect("a render_ms line").unwrap();
        assert!(line.starts_with("render_ms="), "{line}");
    }
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let rest: Vec<String> = lines.map(Result::unwrap).collect();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("interrupted"), "{stderr}");
    assert!(rest.len() < 990, "stopped early: {} more lines", rest.len());
    assert_eq!(rest.last().map(String::as_str), path.to_str());
    let image = image::open(&path).unwrap();
    assert_eq!((image.width(), image.height()), (64, 64));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--export-gltf` without `--out` writes the paper's scene, its bolts and camera as
/// glTF, renders nothing and needs no GPU.
#[test]
fn the_paper_figure_exports_to_gltf_without_rendering() {
    let dir = support::temp_dir("raytrace-gltf");
    let path = dir.join("paper.glb");
    let out = raytrace_command(&["--scene", "paper", "--export-gltf", path.to_str().unwrap()]);
    support::bin::assert_success(&out);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("render_ms"));
    let gltf = gltf::Gltf::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    let top = support::gltf_top_names(&gltf);
    assert_eq!(
        top,
        [
            "plane 1", "sphere 2", "sphere 3", "box 4", "bolt 1", "bolt 2", "camera"
        ]
    );
    // The figure's own bolts, as the export crate makes them.
    let (_, camera, bolts) = paper_figure(0).unwrap();
    let mut want = export::Export::new();
    for (k, bolt) in bolts.iter().enumerate() {
        want.bolt(
            &format!("bolt {}", k + 1),
            bolt,
            &export::BoltStyle::default(),
        )
        .unwrap();
    }
    let want = gltf::Gltf::from_slice(&want.finish(export::Format::Glb).unwrap()).unwrap();
    let triangles = |g: &gltf::Gltf, name: &str| -> usize {
        g.nodes()
            .filter(|n| n.name() == Some(name))
            .filter_map(|n| n.mesh())
            .map(|m| m.primitives().next().unwrap().indices().unwrap().count())
            .sum()
    };
    for name in ["bolt 1 channel", "bolt 2 channel"] {
        assert_eq!(triangles(&gltf, name), triangles(&want, name), "{name}");
        assert!(triangles(&gltf, name) > 0);
    }
    let eye = gltf.nodes().find(|n| n.camera().is_some()).unwrap();
    assert_eq!(eye.transform().decomposed().0, camera.eye.to_array());

    // A name that is not .glb or .gltf is bad input, and nothing is written.
    let bad = dir.join("paper.obj");
    let out = raytrace_command(&["--scene", "paper", "--export-gltf", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!bad.exists());
    // So is a bolt file whose tubes would pass the export's buffer budget: refused
    // before any tube is built.
    let long = dir.join("long.json");
    let made = Command::new(env!("CARGO_BIN_EXE_bolt"))
        .args(["--model", "spark", "--mean-length", "1e-5", "--seed", "1"])
        .args(["--out", long.to_str().unwrap()])
        .output()
        .unwrap();
    support::bin::assert_success(&made);
    let huge = dir.join("huge.glb");
    let out = raytrace_command(&[
        "--bolt",
        long.to_str().unwrap(),
        "--sides",
        "64",
        "--glow-shell",
        "--growth-animation",
        "1",
        "--export-gltf",
        huge.to_str().unwrap(),
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("past the limit"), "{stderr}");
    assert!(!huge.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--scene paper --model dbm`: each strike grows to the primitive nearest its start
/// and around the other spheres and the box (no GPU needed to check the bolts).
#[test]
fn the_paper_figure_grown_by_dbm_strikes_its_targets_around_the_rest() {
    use frankenlab::programs::raytrace::{FigureModel, figure};
    let (scene, _, bolts) = figure(0, FigureModel::Dbm).unwrap();
    assert_eq!(bolts.len(), 2);
    for bolt in &bolts {
        let end = bolt.main_channel().last().unwrap().end;
        let struck = scene
            .primitives
            .iter()
            .filter(|p| p.closest_point(end).distance(end) < 1e-3)
            .count();
        assert_eq!(struck, 1, "ends on one primitive: {end}");
        for s in &bolt.segments {
            for k in 0..=4 {
                let p = s.start.lerp(s.end, k as f32 / 4.0);
                let inside = scene.primitives.iter().any(|q| match *q {
                    raytrace::Primitive::Sphere { centre, radius, .. } => {
                        p.distance(centre) < radius - 1e-3
                    }
                    raytrace::Primitive::Box { min, max, .. } => {
                        p.cmpgt(min + 1e-3).all() && p.cmplt(max - 1e-3).all()
                    }
                    raytrace::Primitive::Plane { .. } => p.y < -1e-3,
                });
                assert!(!inside, "{p} is inside a primitive");
            }
        }
    }
    assert_eq!(bolts, figure(0, FigureModel::Dbm).unwrap().2, "seeded");
}
