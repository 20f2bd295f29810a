//! The lightning paper's workloads, timed side by side in one run: the paper's figure
//! (two strikes on the ground plane, two spheres and a box, channel, glow and scene)
//! at 700x700 rendered by the tiled compute pass, the brute-force compute pass, the
//! CPU reference on all threads and a single-thread brute-force CPU render (the
//! paper's method); then the paper's table (100x100, 300x300, 600x600) and its
//! 45-frame growth animation, tiled on the GPU. GPU figures are timestamps of the
//! dispatch, after a warm-up dispatch (lavapipe compiles shaders on first use).
//!
//! Brute force against tiled is also the median ratio of alternated pairs of renders.
//! The same three figures follow with `--shared-light` (4 light samples a pixel,
//! shared in 2 x 2 quads: about the noise of the default 16 a pixel).
//!
//! `cargo bench --bench raytrace [-- --runs N]`; prints Markdown for
//! docs/PERFORMANCE.md.

use std::time::Instant;

use clap::Parser;
use frankenlab::programs::raytrace::paper_figure;
use frankenlab::render::bolt_trace::BoltTracer;
use frankenlab::shell::context::{Validation, create_instance};
use raytrace::{Growth, Method, RenderParams, TraceSegment, segments_of};

#[derive(Parser)]
struct Args {
    /// Timed runs of each GPU configuration (the median is reported)
    #[arg(long, default_value_t = 7)]
    runs: usize,
    /// Ignored: cargo bench passes it
    #[arg(long)]
    bench: bool,
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn gpu(
    tracer: &BoltTracer,
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
    runs: usize,
) -> anyhow::Result<(f64, u64)> {
    let warm = tracer.render(params, segments, method)?;
    let mut times = Vec::new();
    for _ in 0..runs {
        times.push(
            tracer
                .render(params, segments, method)?
                .gpu_ms
                .unwrap_or(f64::NAN),
        );
    }
    Ok((median(times), warm.pairs))
}

/// The median over `runs` pairs of one `slow` render's time divided by one `fast`
/// render's, the two alternated: steadier than a ratio of medians taken seconds apart
/// on a noisy machine.
fn paired_ratio(
    tracer: &BoltTracer,
    params: &RenderParams,
    segments: &[TraceSegment],
    (fast, slow): (Method, Method),
    runs: usize,
) -> anyhow::Result<f64> {
    let ms = |method| -> anyhow::Result<f64> {
        Ok(tracer
            .render(params, segments, method)?
            .gpu_ms
            .unwrap_or(f64::NAN))
    };
    let mut ratios = Vec::new();
    for _ in 0..runs {
        let f = ms(fast)?;
        ratios.push(ms(slow)? / f);
    }
    Ok(median(ratios))
}

fn cpu(
    params: &RenderParams,
    segments: &[TraceSegment],
    method: Method,
    threads: Option<usize>,
    runs: usize,
) -> anyhow::Result<f64> {
    let mut times = Vec::new();
    for _ in 0..runs {
        let started = Instant::now();
        raytrace::render(params, segments, method, threads)?;
        times.push(started.elapsed().as_secs_f64() * 1000.0);
    }
    Ok(median(times))
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let instance = create_instance(Vec::new(), Validation::Off)?;
    let device = gpu::Device::new(
        &instance,
        None,
        &gpu::DeviceChoice::Best,
        &BoltTracer::REQUIREMENTS,
    )?;
    let tracer = BoltTracer::new(&device)?;
    let (scene, camera, bolts) = paper_figure(0)?;
    let segments = segments_of(&bolts, Some(0.0));
    let mut params = RenderParams::new(700, 700, camera);
    params.scene = Some(scene);
    println!(
        "device: {}; the paper's figure: {} segments, {} light samples a pixel\n",
        device.info().name,
        segments.len(),
        params.light_samples
    );
    let (tiled, tiled_pairs) = gpu(&tracer, &params, &segments, Method::Tiled, args.runs)?;
    let (brute, brute_pairs) = gpu(&tracer, &params, &segments, Method::BruteForce, 3)?;
    let pairs = (Method::Tiled, Method::BruteForce);
    let paired = paired_ratio(&tracer, &params, &segments, pairs, args.runs)?;
    let cpu_all = cpu(&params, &segments, Method::Tiled, None, 3)?;
    let cpu_one = cpu(&params, &segments, Method::BruteForce, Some(1), 1)?;
    let mut no_scene = params.clone();
    no_scene.scene = None;
    let (glow_only, _) = gpu(&tracer, &no_scene, &segments, Method::Tiled, args.runs)?;
    println!("| 700x700, channel + glow + scene | ms | against tiled |");
    println!("|---|---|---|");
    println!("| tiled compute (GPU timestamps) | {tiled:.1} | 1.0 |");
    println!(
        "| brute-force compute | {brute:.1} | {:.1}x |",
        brute / tiled
    );
    println!(
        "| brute force / tiled, median of {} alternated pairs | | {paired:.1}x |",
        args.runs
    );
    println!(
        "| CPU reference, all threads (tiled) | {cpu_all:.1} | {:.1}x |",
        cpu_all / tiled
    );
    println!(
        "| CPU, one thread, brute force (the paper's method) | {cpu_one:.1} | {:.1}x |",
        cpu_one / tiled
    );
    println!(
        "| the paper: 302.87 s on one core | 302870 | {:.0}x |",
        302_870.0 / tiled
    );
    let mut shared = params.clone();
    (shared.light_samples, shared.shared_light) = (4, true);
    let (shared_tiled, _) = gpu(&tracer, &shared, &segments, Method::Tiled, args.runs)?;
    let (shared_brute, _) = gpu(&tracer, &shared, &segments, Method::BruteForce, 3)?;
    let shared_paired = paired_ratio(&tracer, &shared, &segments, pairs, args.runs)?;
    println!(
        "\n| 700x700, --shared-light (4 samples a pixel, shared in 2x2 quads) | ms | against tiled |"
    );
    println!("|---|---|---|");
    println!("| tiled compute (GPU timestamps) | {shared_tiled:.1} | 1.0 |");
    println!(
        "| brute-force compute | {shared_brute:.1} | {:.1}x |",
        shared_brute / shared_tiled
    );
    println!(
        "| brute force / tiled, median of {} alternated pairs | | {shared_paired:.1}x |",
        args.runs
    );
    println!(
        "\npixel-segment pairs: tiled {tiled_pairs}, brute force {brute_pairs} ({:.0}x fewer); channel and glow alone (--no-scene), tiled: {glow_only:.1} ms\n",
        brute_pairs as f64 / tiled_pairs as f64
    );

    println!("| size | tiled compute ms | the paper |");
    println!("|---|---|---|");
    for (side, paper) in [(100, "3.10 s"), (300, "20.90 s"), (600, "95.06 s")] {
        let mut p = params.clone();
        p.width = side;
        p.height = side;
        let (ms, _) = gpu(&tracer, &p, &segments, Method::Tiled, args.runs)?;
        println!("| {side}x{side} | {ms:.1} | {paper} |");
    }

    let growth = Growth::new(&bolts, 45);
    let mut total = 0.0;
    for frame in 0..45u32 {
        let grown = growth.frame(frame);
        let (ms, _) = gpu(
            &tracer,
            &params,
            &segments_of(&grown, Some(0.0)),
            Method::Tiled,
            1,
        )?;
        total += ms;
    }
    println!(
        "\n45-frame growth animation at 700x700, tiled: {total:.0} ms of dispatches in all (the paper: 48 min 51 s)"
    );
    Ok(())
}
