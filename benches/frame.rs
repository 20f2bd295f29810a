//! Headless frame cost in one run, through the same `Benchmark` as `--benchmark`:
//! ex1 beside a clear-only frame on the same target (the floor), ex1 with 4x MSAA
//! beside its clear, ex4 (glow and two beams a frame, animated) beside ex1, and ex5b
//! with a 100,000-segment spark beside ex5b with its own. Frames run in interleaved
//! blocks so machine noise hits every configuration alike; each configuration's
//! warm-up frames are dropped.
//!
//! `cargo bench --bench frame [-- --frames N --size WxH]`; prints medians as a
//! Markdown table for docs/PERFORMANCE.md.

use clap::Parser;
use frankenlab::programs::sparks::{self, Ex5b, SparkFlags, SparkGpu, SparkModel};
use frankenlab::programs::tower_show::Ex4;
use frankenlab::programs::towers::Ex1;
use frankenlab::render::{Frame, GpuSetup, RasterPass};
use frankenlab::shell::benchmark::{Benchmark, Measured, median_p95};
use frankenlab::shell::cli::{Common, Size};
use frankenlab::shell::context::Validation;
use frankenlab::shell::{NoFlags, Program, Stage};
use gpu::LoadOp;
use mesh::LineVertex;

const WARMUP: u32 = 30;
const BLOCKS: u32 = 6;

#[derive(Parser)]
struct Args {
    /// Measured frames per configuration
    #[arg(long, default_value_t = 300)]
    frames: u32,
    #[arg(long, default_value = "1280x720")]
    size: Size,
    /// Ignored: cargo bench passes it
    #[arg(long)]
    bench: bool,
}

/// ex1's target with nothing drawn but the clear: the floor of a frame.
struct ClearOnly(Ex1);

impl Program for ClearOnly {
    type Flags = NoFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "clear";
    const ABOUT: &'static str = "a cleared frame";

    fn new(flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        Ok(Self(Ex1::new(flags, seed)?))
    }

    fn stage(&self) -> Stage {
        self.0.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        self.0.build(setup)
    }

    fn record(&mut self, _pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        frame.begin_pass("clear")?;
        frame.recorder.begin_rendering(
            frame.targets,
            frame.output,
            LoadOp::Clear([0.02, 0.02, 0.03, 1.0]),
        )?;
        frame.recorder.end_rendering()?;
        frame.end_pass()?;
        Ok(())
    }
}

/// ex5b with its spark replaced by one of 100,000 segments, written into the frame's
/// line buffer every frame (the upload) and drawn.
struct HugeSpark(Ex5b);

impl Program for HugeSpark {
    type Flags = NoFlags;
    type Gpu = SparkGpu;
    const NAME: &'static str = "ex5b-huge";
    const ABOUT: &'static str = "ex5b with a 100,000-segment spark";

    fn new(_flags: NoFlags, seed: u64) -> anyhow::Result<Self> {
        let mut program = Ex5b::new(
            SparkFlags {
                glow: false,
                model: SparkModel::Walk,
            },
            seed,
        )?;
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
        program.show.scene.lines = bolt.segments[..100_000]
            .iter()
            .flat_map(|s| [s.start, s.end])
            .map(|p| LineVertex {
                position: p.to_array(),
                color: sparks::SPARK_COLOR.to_array(),
            })
            .collect();
        Ok(Self(program))
    }

    fn stage(&self) -> Stage {
        self.0.stage()
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<SparkGpu> {
        self.0.build(setup)
    }

    fn record(&mut self, gpu: &mut SparkGpu, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.0.record(gpu, frame)
    }
}

fn bench<P: Program + 'static>(common: &Common, samples: u32) -> anyhow::Result<Box<dyn Measured>> {
    let (_, flags) = frankenlab::shell::cli::parse::<P::Flags>(P::NAME, P::ABOUT, Vec::new())?;
    Ok(Box::new(Benchmark::new(
        P::new(flags, 0)?,
        common,
        Validation::Off,
        Some(samples),
        WARMUP,
    )?))
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let common = Common {
        size: args.size,
        ..Common::headless(args.size.width, args.size.height)
    };
    let mut configurations: Vec<(&str, Box<dyn Measured>)> = vec![
        ("ex1", bench::<Ex1>(&common, 1)?),
        ("clear only", bench::<ClearOnly>(&common, 1)?),
        ("ex1, 4x MSAA", bench::<Ex1>(&common, 4)?),
        ("clear only, 4x MSAA", bench::<ClearOnly>(&common, 4)?),
        ("ex4 (glow, 2 beams)", bench::<Ex4>(&common, 1)?),
        ("ex5b, its spark", bench::<Ex5b>(&common, 1)?),
        (
            "ex5b, 100,000-segment spark",
            bench::<HugeSpark>(&common, 1)?,
        ),
    ];
    let per_block = args.frames.div_ceil(BLOCKS);
    for (_, measured) in configurations.iter_mut() {
        measured.run(WARMUP)?;
    }
    for _ in 0..BLOCKS {
        for (_, measured) in configurations.iter_mut() {
            measured.run(per_block)?;
        }
    }

    let median = |v: &[std::time::Duration]| median_p95(v).map(|(m, _)| m);
    println!(
        "device: {}; {}x{}; {} frames each, medians\n",
        configurations[0].1.device(),
        args.size.width,
        args.size.height,
        per_block * BLOCKS
    );
    println!("| frame | wall ms/frame | GPU ms/frame (timestamps) | CPU recording ms/frame |");
    println!("|---|---|---|---|");
    let mut walls = Vec::new();
    let mut records = Vec::new();
    for (name, measured) in &configurations {
        let s = measured.samples();
        let wall = median(&s.wall).unwrap_or(f64::NAN);
        let gpu = median(&s.gpu).map_or("n/a".to_string(), |g| format!("{g:.2}"));
        let record = median(&s.cpu).unwrap_or(f64::NAN);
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
