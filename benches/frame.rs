//! Headless frame cost at 1280x720 in one run: ex1 beside a clear-only frame on the
//! same target (the floor), ex1 with 4x MSAA beside its clear, and ex4 (glow and two
//! beams a frame, animated) beside ex1, and ex5b with a 100,000-segment spark beside
//! ex5b with its own. Frames are interleaved in blocks so machine
//! noise hits every configuration alike.
//!
//! `cargo bench --bench frame [-- --frames N --size WxH]`; prints medians as a
//! Markdown table for docs/PERFORMANCE.md.

use std::time::Duration;
use std::time::Instant;

use frankenlab::context::Validation;
use frankenlab::exercise::Exercise;
use frankenlab::headless::{FrameContent, Headless};
use frankenlab::scene::{Scene, ViewOptions};
use frankenlab::scenes::show::TowerShow;
use frankenlab::scenes::sparks::{self, SparkKind, SparkShow};
use mesh::LineVertex;

const WARMUP: u32 = 30;
const BLOCKS: u32 = 6;
const STEP: f64 = 1.0 / 60.0;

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

struct Target {
    headless: Headless,
    scene: Scene,
    show: Option<TowerShow>,
    time: f64,
}

impl Target {
    fn frame(&mut self, content: FrameContent<'_>) -> anyhow::Result<Option<Duration>> {
        if let Some(show) = self.show.as_mut() {
            self.time += STEP;
            show.update(&mut self.scene, self.time);
        }
        let camera = self.headless.camera_view(&self.scene);
        let (_, finished) = self.headless.submit(&self.scene, &camera, content, false)?;
        Ok(finished.and_then(|f| f.gpu_time))
    }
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

    let ex1 = frankenlab::scenes::towers::scene()?;
    let mut show = TowerShow::ex4();
    let ex4 = show.scene(0)?;
    let target = |scene: &Scene, samples, show| -> anyhow::Result<Target> {
        Ok(Target {
            headless: Headless::with_samples(scene, width, height, Validation::Off, Some(samples))?,
            scene: scene.clone(),
            show,
            time: 0.0,
        })
    };
    // ex5b with its usual spark, and with one of 100,000 segments written into the
    // frame's line buffer every frame (the upload) and drawn.
    let mut spark_show = SparkShow::new(SparkKind::Branching);
    let mut ex5b = spark_show.scene(0)?;
    spark_show.update(&mut ex5b, 0.3);
    let mut huge = ex5b.clone();
    let (a, b) = sparks::spark_ends();
    let params = lightning::SparkParams {
        start: a,
        end: b,
        mean_length: 0.000_01,
        budget: 400_000,
        ..Default::default()
    };
    let bolt = lightning::spark(&params, 0)?;
    anyhow::ensure!(
        bolt.segments.len() >= 100_000,
        "the spark has only {} segments",
        bolt.segments.len()
    );
    huge.lines = bolt.segments[..100_000]
        .iter()
        .flat_map(|s| [s.start, s.end])
        .map(|p| LineVertex {
            position: p.to_array(),
            color: sparks::SPARK_COLOR.to_array(),
        })
        .collect();
    let mut targets = [
        target(&ex1, 1, None)?,
        target(&ex1, 4, None)?,
        target(&ex4, 1, Some(show))?,
        target(&ex5b, 1, None)?,
        target(&huge, 1, None)?,
    ];
    let view = ViewOptions::default();
    let configurations = [
        ("ex1", 0, FrameContent::Scene(&view)),
        ("clear only", 0, FrameContent::ClearOnly),
        ("ex1, 4x MSAA", 1, FrameContent::Scene(&view)),
        ("clear only, 4x MSAA", 1, FrameContent::ClearOnly),
        ("ex4 (glow, 2 beams)", 2, FrameContent::Scene(&view)),
        ("ex5b, its spark", 3, FrameContent::Scene(&view)),
        ("ex5b, 100,000-segment spark", 4, FrameContent::Scene(&view)),
    ];
    let mut samples: Vec<Samples> = configurations.iter().map(|_| Samples::default()).collect();

    // Lavapipe compiles shaders on first use: keep those frames out of the figures.
    for &(_, t, content) in &configurations {
        for _ in 0..WARMUP {
            targets[t].frame(content)?;
        }
        targets[t].headless.finish()?;
    }

    let per_block = frames.div_ceil(BLOCKS);
    for _ in 0..BLOCKS {
        for (index, &(_, t, content)) in configurations.iter().enumerate() {
            let target = &mut targets[t];
            // The first frame of a block pays for the switch; time from the second on.
            target.frame(content)?;
            let mut last = Instant::now();
            for _ in 0..per_block {
                let gpu = target.frame(content)?;
                let now = Instant::now();
                let s = &mut samples[index];
                s.wall.push(now - last);
                s.record.push(target.headless.last_record_time);
                s.gpu.extend(gpu);
                last = now;
            }
            target.headless.finish()?;
        }
    }

    let device = targets[0].headless.device().info().name.clone();
    println!(
        "device: {device}; {width}x{height}; {} frames each, medians\n",
        per_block * BLOCKS
    );
    println!("| frame | wall ms/frame | GPU ms/frame (timestamps) | CPU recording ms/frame |");
    println!("|---|---|---|---|");
    let mut walls = Vec::new();
    let mut records = Vec::new();
    for ((name, _, _), s) in configurations.iter().zip(samples.iter_mut()) {
        let wall = median(&mut s.wall).unwrap_or(f64::NAN);
        let gpu = median(&mut s.gpu).map_or("n/a".to_string(), |g| format!("{g:.2}"));
        let record = median(&mut s.record).unwrap_or(f64::NAN);
        println!("| {name} | {wall:.2} | {gpu} | {record:.3} |");
        walls.push(wall);
        records.push(record);
    }
    println!(
        "\nratios: ex1 / clear {:.2}; ex1 4x MSAA / ex1 {:.2}; ex4 / ex1 {:.2} (wall), {:.2} (CPU recording); 100,000-segment spark: +{:.2} ms wall, +{:.3} ms CPU recording (upload included) over ex5b's own",
        walls[0] / walls[1],
        walls[2] / walls[0],
        walls[4] / walls[0],
        records[4] / records[0],
        walls[6] - walls[5],
        records[6] - records[5]
    );
    Ok(())
}
