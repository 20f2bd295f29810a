//! storm's render mode, the volumetric issue's three figures in one run, at 800x600
//! (or `--size`) with the default cumulus and a strike to the ground:
//! - a moving frame: the camera turned every frame (the Left key held), through the
//!   same `Benchmark` as `--benchmark`, in a window's progressive refinement;
//! - the still image refined to full quality: the time from the view's last change to
//!   the sixteenth still frame's end (the preview, then sixteen refining frames);
//! - the bolt's light after an edit of the bolt: the light bake (the bolts' light
//!   through the cloud and the ground's), on the CPU, with the medium's bake and a
//!   local re-bake beside it.
//!
//! `cargo bench --bench volume [-- --size WxH --runs N]`. Mesa compiles lavapipe's
//! shader variants into its disk cache on the first run after a shader changes;
//! measure a second run.

use std::time::{Duration, Instant};

use clap::Parser;
use clouds::Mesher;
use clouds::volume::{LIGHT_VOXELS, MAX_EMITTERS, Volume, chords};
use frankenlab::logic::input::Script;
use frankenlab::programs::storm::strike::{GROUND_Y, Target, propose};
use frankenlab::programs::storm::{RenderLook, Storm, StormFlags, default_cloud};
use frankenlab::shell::Program;
use frankenlab::shell::benchmark::{Benchmark, Measured, median_p95};
use frankenlab::shell::cli::{Common, Size};
use frankenlab::shell::context::Validation;
use glam::Vec3;

#[derive(Parser)]
struct Args {
    #[arg(long, default_value = "800x600")]
    size: Size,
    /// Runs of each measure (the median is printed)
    #[arg(long, default_value_t = 5)]
    runs: usize,
    /// Only the bakes (no frames)
    #[arg(long)]
    bakes: bool,
    /// Ignored: cargo bench passes it
    #[arg(long)]
    bench: bool,
}

fn storm() -> anyhow::Result<Storm> {
    let args = ["--mode", "render", "--strike", "ground"];
    let (_, flags) =
        frankenlab::shell::cli::parse::<StormFlags>("storm", "", args.map(String::from))?;
    Storm::new(flags, 0)
}

fn median_ms(mut v: Vec<Duration>) -> f64 {
    v.sort();
    v[v.len() / 2].as_secs_f64() * 1000.0
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    if !args.bakes {
        frames(&args)?;
    }
    bakes(args.runs)
}

/// The moving frame and the still image's refinement.
fn frames(args: &Args) -> anyhow::Result<()> {
    let common = Common {
        benchmark: true,
        ..Common::headless(args.size.width, args.size.height)
    };
    let turning = Script::parse("0 down Left\n", "turning")?;

    // Moving frames: 30 of warm-up, then 90 measured.
    let mut moving = Benchmark::with_script(storm()?, &common, turning, Validation::Off, None, 30)?;
    moving.run(120)?;
    let s = &moving.samples;
    let median = |v: &[Duration]| median_p95(v).map_or(f64::NAN, |(m, _)| m);
    println!(
        "device: {}; {}x{}",
        moving.device(),
        args.size.width,
        args.size.height
    );
    println!("\n| measure | median ms |\n|---|---|");
    println!(
        "| moving frame (wall, frame to frame) | {:.2} |",
        median(&s.wall)
    );
    for (pass, times) in &s.passes {
        println!("| moving frame, GPU pass `{pass}` | {:.2} |", median(times));
    }

    // The still image: the camera turns for half a second (the warm-up), then the
    // time to the end of the preview and sixteen refining frames.
    let mut refined = Vec::new();
    for _ in 0..args.runs {
        let stop = Script::parse("0 down Left\n0.5 up Left\n", "turn, then stop")?;
        let mut still = Benchmark::with_script(storm()?, &common, stop, Validation::Off, None, 0)?;
        still.run(30)?;
        let started = Instant::now();
        still.run(17)?;
        refined.push(started.elapsed());
    }
    println!(
        "| still image refined to full quality (preview and 16 frames) | {:.1} |",
        median_ms(refined)
    );
    Ok(())
}

/// The medium's bake, a local re-bake and the bolts' light, `runs` times each.
fn bakes(runs: usize) -> anyhow::Result<()> {
    // The bakes, on the CPU (the medium's is made again only when the clouds or the
    // medium change; the light's when a bolt does).
    let cloud = default_cloud(0);
    let meshers = [Mesher::new(&cloud)?];
    let look = RenderLook::default();
    let volume = Volume::sampled(&meshers, look.volume);
    let bolt = propose(&cloud, Target::Ground, 0)?.bolt()?;
    let segments: Vec<(Vec3, Vec3, Vec3)> = bolt
        .segments
        .iter()
        .map(|s| (s.start, s.end, Vec3::splat(look.bolt_power)))
        .collect();
    let emitters = chords(&segments, MAX_EMITTERS);
    let time = |f: &mut dyn FnMut()| {
        median_ms(
            (0..runs)
                .map(|_| {
                    let t = Instant::now();
                    f();
                    t.elapsed()
                })
                .collect(),
        )
    };
    let baked = volume.bake(look.voxels).expect("a cloud");
    let whole = time(&mut || {
        volume.bake(look.voxels);
    });
    let ball = cloud.balls[2];
    let reach = Vec3::splat(cloud.function.support(ball.radius));
    let local = time(&mut || {
        volume.rebake(
            &baked,
            (ball.center - reach, ball.center + reach),
            look.voxels,
        );
    });
    let light = time(&mut || {
        baked.bolt_light(&look.volume, &emitters, LIGHT_VOXELS);
        baked.ground(&look.volume, &emitters, GROUND_Y);
    });
    let [w, h, d] = baked.grid.dims;
    println!("| medium bake, {w} x {h} x {d} voxels | {whole:.1} |");
    println!("| local re-bake (one ball's reach) | {local:.1} |");
    println!(
        "| bolt light after an edit of the bolt ({} segments as {} emitters, {LIGHT_VOXELS} voxels and the ground map) | {light:.1} |",
        bolt.segments.len(),
        emitters.len()
    );
    Ok(())
}
