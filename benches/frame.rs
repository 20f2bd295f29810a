//! Headless frame cost of ex1 at 1280x720 beside a clear-only frame on the same
//! target (the floor), without MSAA and with 4x MSAA, measured in one run with the
//! frames interleaved in blocks so machine noise hits all alike.
//!
//! `cargo bench --bench frame [-- --frames N --size WxH]`; prints medians as a
//! Markdown table for docs/PERFORMANCE.md.

use std::time::{Duration, Instant};

use frankenlab::context::Validation;
use frankenlab::headless::{FrameContent, Headless};
use frankenlab::scene::ViewOptions;

const WARMUP: u32 = 30;
const BLOCKS: u32 = 6;

#[derive(Default)]
struct Samples {
    wall: Vec<Duration>,
    record: Vec<Duration>,
    gpu: Vec<Duration>,
}

fn median(values: &mut [Duration]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    values.sort();
    Some(values[values.len() / 2].as_secs_f64() * 1000.0)
}

fn main() -> anyhow::Result<()> {
    let mut frames = 300u32;
    let (mut width, mut height) = (1280u32, 720u32);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--frames" => frames = args.next().and_then(|v| v.parse().ok()).unwrap_or(frames),
            "--size" => {
                if let Some((w, h)) = args.next().as_deref().and_then(|s| s.split_once('x')) {
                    width = w.parse()?;
                    height = h.parse()?;
                }
            }
            _ => {}
        }
    }

    let scene = frankenlab::scenes::towers::scene()?;
    let mut targets = [
        Headless::with_samples(&scene, width, height, Validation::Off, Some(1))?,
        Headless::with_samples(&scene, width, height, Validation::Off, Some(4))?,
    ];
    let camera = targets[0].camera_view(&scene);
    let view = ViewOptions::default();
    let contents = [
        ("ex1", 0, FrameContent::Scene(&view)),
        ("clear only", 0, FrameContent::ClearOnly),
        ("ex1, 4x MSAA", 1, FrameContent::Scene(&view)),
        ("clear only, 4x MSAA", 1, FrameContent::ClearOnly),
    ];
    let mut samples: Vec<Samples> = contents.iter().map(|_| Samples::default()).collect();

    // Lavapipe compiles shaders on first use: keep those frames out of the figures.
    for &(_, target, content) in &contents {
        for _ in 0..WARMUP {
            targets[target].submit(&scene, &camera, content, false)?;
        }
        targets[target].finish()?;
    }

    let per_block = frames.div_ceil(BLOCKS);
    for _ in 0..BLOCKS {
        for (index, &(_, target, content)) in contents.iter().enumerate() {
            let headless = &mut targets[target];
            // The first frame of a block pays for the switch; time from the second on.
            headless.submit(&scene, &camera, content, false)?;
            let mut last = Instant::now();
            for _ in 0..per_block {
                let (_, finished) = headless.submit(&scene, &camera, content, false)?;
                let now = Instant::now();
                let s = &mut samples[index];
                s.wall.push(now - last);
                s.record.push(headless.last_record_time);
                if let Some(gpu) = finished.and_then(|f| f.gpu_time) {
                    s.gpu.push(gpu);
                }
                last = now;
            }
            headless.finish()?;
        }
    }

    let device = targets[0].device().info().name.clone();
    println!(
        "device: {device}; {width}x{height}; {} frames each, medians\n",
        per_block * BLOCKS
    );
    println!("| frame | wall ms/frame | GPU ms/frame (timestamps) | CPU recording ms/frame |");
    println!("|---|---|---|---|");
    let mut walls = Vec::new();
    for ((name, _, _), s) in contents.iter().zip(samples.iter_mut()) {
        let wall = median(&mut s.wall).unwrap_or(f64::NAN);
        let gpu = median(&mut s.gpu).map_or("n/a".to_string(), |g| format!("{g:.2}"));
        let record = median(&mut s.record).unwrap_or(f64::NAN);
        println!("| {name} | {wall:.2} | {gpu} | {record:.3} |");
        walls.push(wall);
    }
    println!(
        "\nex1 / clear-only wall-time ratio: {:.2} (no MSAA), {:.2} (4x MSAA); 4x MSAA / no MSAA for ex1: {:.2}",
        walls[0] / walls[1],
        walls[2] / walls[3],
        walls[2] / walls[0]
    );
    Ok(())
}
