//! storm's render mode, the volumetric issue's three figures in one run, at 800x600
//! (or `--size`) with the default cumulus and a strike to the ground:
//! - a moving frame: the camera turned every frame (the Left key held), through the
//!   same `Benchmark` as `--benchmark`, in a window's progressive refinement;
//! - the still image refined to full quality: the time from the view's last change to
//!   the sixteenth still frame's end (the preview, then sixteen refining frames);
//! - the bolt's light after an edit of the bolt: the light bake (the bolts' light
//!   through the cloud and the ground's), on the CPU, with the medium's bake and a
//!   local re-bake beside it: their densities by the GPU's field bake (what storm
//!   runs), by the CPU reference (every ball summed at each voxel) and interpolated
//!   in the meshers' sampled fields (what storm ran before the field bake).
//!
//! `cargo bench --bench volume [-- --size WxH --runs N]`. Mesa compiles lavapipe's
//! shader variants into its disk cache on the first run after a shader changes;
//! measure a second run.

use std::time::{Duration, Instant};

use clap::Parser;
use clouds::volume::{Grid, LIGHT_VOXELS, MAX_EMITTERS, Volume, chords};
use clouds::{Cloud, Mesher, Metaball};
use frankenlab::logic::input::Script;
use frankenlab::programs::storm::strike::{GROUND_Y, Target, propose};
use frankenlab::programs::storm::{RenderLook, Storm, StormFlags, default_cloud};
use frankenlab::render::field_bake::FieldBake;
use frankenlab::shell::Program;
use frankenlab::shell::benchmark::{Benchmark, Measured, median_p95};
use frankenlab::shell::cli::{Common, Size};
use frankenlab::shell::context::{Validation, create_instance};
use glam::Vec3;
use rand::{RngExt, SeedableRng};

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
    moving.settle()?;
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

    // The still image: the camera turns for half a second (30 frames at 60 FPS),
    // then the time from the view's last change (or the first bake's landing, if
    // later: the first frame that shows the clouds) to the end of the preview and
    // sixteen refining frames.
    let mut refined = Vec::new();
    let mut passes = Vec::new();
    for _ in 0..args.runs {
        let stop = Script::parse("0 down Left\n0.5 up Left\n", "turn, then stop")?;
        let mut still = Benchmark::with_script(storm()?, &common, stop, Validation::Off, None, 0)?;
        let mut frames = 0;
        let started = loop {
            let started = Instant::now();
            still.run(1)?;
            frames += 1;
            if frames > 30 && !still.headless().session.program.working() {
                break started;
            }
        };
        still.samples = Default::default();
        still.run(16)?;
        refined.push(started.elapsed());
        passes = still.samples.passes.into_iter().collect();
    }
    println!(
        "| still image refined to full quality (preview and 16 frames) | {:.1} |",
        median_ms(refined)
    );
    for (pass, times) in passes {
        let total: Duration = times.iter().sum();
        println!(
            "| of it, GPU pass `{pass}`: {} frames, in all | {:.1} |",
            times.len(),
            total.as_secs_f64() * 1000.0
        );
    }
    Ok(())
}

/// `cloud` with `n` balls of 0.1 to 0.3 strewn over its box (seeded, the same each
/// run): a cloud grown many rounds has thousands.
fn many_balls(cloud: &Cloud, n: usize) -> Cloud {
    let (lo, hi) = cloud.bounds();
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(7);
    let mut grown = cloud.clone();
    grown.balls = (0..n)
        .map(|_| Metaball {
            center: lo + (hi - lo) * Vec3::new(rng.random(), rng.random(), rng.random()),
            radius: rng.random_range(0.1..0.3),
        })
        .collect();
    grown
}

/// The medium's bake, a local re-bake and the bolts' light, `runs` times each.
fn bakes(runs: usize) -> anyhow::Result<()> {
    // The medium's bake is made again only when the clouds or the medium change; the
    // light's when a bolt does.
    let cloud = default_cloud(0);
    let clouds = [cloud.clone()];
    let meshers = [Mesher::new(&cloud)?];
    let look = RenderLook::default();
    let volume = Volume::new(&clouds, look.volume);
    let sampled = Volume::sampled(&meshers, look.volume);
    let instance = create_instance(Vec::new(), Validation::Off)?;
    let device = gpu::Device::new(
        &instance,
        None,
        &gpu::DeviceChoice::Best,
        &gpu::Requirements::NONE,
    )?;
    let mut field = FieldBake::new(&device)?;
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
    let mut densities = |grid: &Grid, voxels| field.densities(&clouds, &look.volume, grid, voxels);
    let baked = volume.bake(look.voxels).expect("a cloud");
    let ball = cloud.balls[2];
    let reach = Vec3::splat(cloud.function.support(ball.radius));
    let changed = (ball.center - reach, ball.center + reach);
    let gpu_whole = time(&mut || {
        volume.bake_by(look.voxels, &mut densities).expect("a bake");
    });
    let gpu_local = time(&mut || {
        volume
            .rebake_by(&baked, changed, look.voxels, &mut densities)
            .expect("a bake");
    });
    let whole = time(&mut || {
        volume.bake(look.voxels);
    });
    let local = time(&mut || {
        volume.rebake(&baked, changed, look.voxels);
    });
    let sampled_whole = time(&mut || {
        sampled.bake(look.voxels);
    });
    let light = time(&mut || {
        baked.bolt_light(&look.volume, &emitters, LIGHT_VOXELS);
        baked.ground(&look.volume, &emitters, GROUND_Y);
    });
    let [w, h, d] = baked.grid.dims;
    // The densities alone (no depth towards the sun), of the cumulus and of a cloud
    // of many balls, where summing only the balls near each voxel tells.
    for clouds in [clouds.to_vec(), vec![many_balls(&cloud, 2000)]] {
        let volume = Volume::new(&clouds, look.volume);
        let grid = volume.grid(look.voxels).expect("balls");
        let gpu = time(&mut || {
            field
                .densities(&clouds, &look.volume, &grid, grid.whole())
                .expect("a bake");
        });
        let cpu = time(&mut || {
            volume.densities(&grid, grid.whole());
        });
        println!(
            "| densities alone, {} balls: GPU field bake / CPU reference | {gpu:.1} / {cpu:.1} |",
            clouds[0].balls.len()
        );
    }
    println!(
        "| medium bake, {w} x {h} x {d} voxels ({} balls), GPU field bake | {gpu_whole:.1} |",
        cloud.balls.len()
    );
    println!("| medium bake, CPU reference (every ball at each voxel) | {whole:.1} |");
    println!("| medium bake, CPU from the mesher's sampled field | {sampled_whole:.1} |");
    println!("| local re-bake (one ball's reach), GPU / CPU | {gpu_local:.1} / {local:.1} |");
    println!(
        "| bolt light after an edit of the bolt ({} segments as {} emitters, {LIGHT_VOXELS} voxels and the ground map) | {light:.1} |",
        bolt.segments.len(),
        emitters.len()
    );
    Ok(())
}
