//! `--benchmark`: frames rendered offscreen with no readback and no window, the
//! warm-up dropped (lavapipe compiles shaders on the first submits), then median and
//! 95th-percentile wall time per frame, GPU time per pass and CPU recording time.
//! `benches/frame.rs` runs programs through the same `Benchmark`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

use crate::logic::input::Script;
use crate::shell::cli::{BENCHMARK_FRAMES, Common};
use crate::shell::context::Validation;
use crate::shell::frame_loop::Finished;
use crate::shell::headless::Headless;
use crate::shell::program::Program;

/// The fewest frames `--benchmark` takes: fewer leave no frame-to-frame time with
/// the frames in flight (1 frame measured none, 2 measured one that was not waited
/// for).
pub const MIN_BENCHMARK_FRAMES: u32 = 10;

/// The longest `Benchmark::settle` renders frames waiting for a program's work.
pub const SETTLE_LIMIT: Duration = Duration::from_secs(120);

/// Frames dropped before measuring: a fifth of the run, at most 30.
pub fn warmup_frames(frames: u32) -> u32 {
    (frames / 5).min(30)
}

/// Frame-time samples of one configuration.
#[derive(Clone, Debug, Default)]
pub struct Samples {
    pub wall: Vec<Duration>,
    pub cpu: Vec<Duration>,
    /// GPU time of the whole frame (the sum of its passes).
    pub gpu: Vec<Duration>,
    /// GPU time of each named pass.
    pub passes: BTreeMap<&'static str, Vec<Duration>>,
}

/// The median and 95th percentile of `values`, in milliseconds.
pub fn median_p95(values: &[Duration]) -> Option<(f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort();
    let at = |q: f64| {
        let index = ((sorted.len() - 1) as f64 * q).round() as usize;
        sorted[index].as_secs_f64() * 1000.0
    };
    Some((at(0.5), at(0.95)))
}

impl Samples {
    fn add(&mut self, finished: &Finished) {
        self.cpu.push(finished.record_time);
        if !finished.passes.is_empty() {
            self.gpu.push(finished.passes.iter().map(|(_, t)| *t).sum());
        }
        for (name, time) in &finished.passes {
            self.passes.entry(name).or_default().push(*time);
        }
    }

    /// A Markdown table of median and p95 per measure, and the summary line
    /// `frame_ms=<median> gpu_ms=<median> cpu_ms=<median>` last.
    pub fn report(&self, name: &str) -> String {
        let mut out = format!(
            "{name}: {} frames measured\n\n| measure | median ms | p95 ms |\n|---|---|---|\n",
            self.wall.len()
        );
        let mut row = |label: &str, values: &[Duration]| {
            if let Some((median, p95)) = median_p95(values) {
                let _ = writeln!(out, "| {label} | {median:.3} | {p95:.3} |");
            }
        };
        row("wall (frame to frame)", &self.wall);
        row("GPU (all passes)", &self.gpu);
        for (pass, values) in &self.passes {
            row(&format!("GPU pass `{pass}`"), values);
        }
        row("CPU recording", &self.cpu);
        let median = |v: &[Duration]| median_p95(v).map_or(f64::NAN, |(m, _)| m);
        let _ = write!(
            out,
            "\nframe_ms={:.3} gpu_ms={:.3} cpu_ms={:.3}",
            median(&self.wall),
            median(&self.gpu),
            median(&self.cpu)
        );
        out
    }
}

/// A program being benchmarked: its headless run, fed frames in blocks so that
/// several configurations can be interleaved in one run.
pub struct Benchmark<P: Program> {
    headless: Headless<P>,
    last: Option<Instant>,
    /// Frames (by serial) dropped as warm-up.
    warmup: u32,
    steps: u32,
    pub samples: Samples,
}

impl<P: Program> Benchmark<P> {
    pub fn new(
        program: P,
        common: &Common,
        validation: Validation,
        samples: Option<u32>,
        warmup: u32,
    ) -> anyhow::Result<Self> {
        Self::with_script(
            program,
            common,
            Script::default(),
            validation,
            samples,
            warmup,
        )
    }

    /// `new`, with `script`'s events fed to the frames as a headless run feeds them
    /// (a script that holds a key down turns the camera every frame).
    pub fn with_script(
        program: P,
        common: &Common,
        script: Script,
        validation: Validation,
        samples: Option<u32>,
        warmup: u32,
    ) -> anyhow::Result<Self> {
        Ok(Self {
            headless: Headless::new(program, common, script, validation, samples)?,
            last: None,
            warmup,
            steps: 0,
            samples: Samples::default(),
        })
    }

    /// Renders `frames` more frames; frames after the warm-up are measured. A block
    /// ends with the frames in flight finished, so the next block (of this or another
    /// configuration) starts on an idle device; its first frame has no wall time.
    pub fn run(&mut self, frames: u32) -> anyhow::Result<()> {
        self.last = None;
        for _ in 0..frames {
            if crate::shell::signals::stop_requested() {
                break;
            }
            let (_, step) = self.headless.step(false)?;
            let now = Instant::now();
            if let Some(finished) = step.and_then(|s| s.finished) {
                self.add(&finished);
            }
            if let Some(last) = self.last.replace(now)
                && self.steps >= self.warmup
            {
                self.samples.wall.push(now - last);
            }
            self.steps += 1;
        }
        for finished in self.headless.finish()? {
            self.add(&finished);
        }
        Ok(())
    }

    /// Renders frames, unmeasured, until the program's work off the frame thread has
    /// landed (`Program::working`: storm's first bake in a window), so that the
    /// measured frames show it; an error past `SETTLE_LIMIT`. Returns the frames.
    pub fn settle(&mut self) -> anyhow::Result<u32> {
        let started = Instant::now();
        let mut frames = 0;
        while self.headless.session.program.working() {
            if started.elapsed() > SETTLE_LIMIT {
                anyhow::bail!(
                    "the program's work was still under way after {} s of frames",
                    SETTLE_LIMIT.as_secs()
                );
            }
            self.headless.step(false)?;
            frames += 1;
        }
        self.headless.finish()?;
        // The frames were warm-up: the measure starts after as many more.
        self.warmup += frames;
        self.steps += frames;
        self.last = None;
        Ok(frames)
    }

    fn add(&mut self, finished: &Finished) {
        if finished.serial >= u64::from(self.warmup) {
            self.samples.add(finished);
        }
    }

    pub fn headless(&self) -> &Headless<P> {
        &self.headless
    }
}

/// A benchmark of any program, for runs that interleave several.
pub trait Measured {
    /// Renders `frames` more frames (see `Benchmark::run`).
    fn run(&mut self, frames: u32) -> anyhow::Result<()>;
    fn samples(&self) -> &Samples;
    /// The device's name.
    fn device(&self) -> String;
}

impl<P: Program> Measured for Benchmark<P> {
    fn run(&mut self, frames: u32) -> anyhow::Result<()> {
        Benchmark::run(self, frames)
    }

    fn samples(&self) -> &Samples {
        &self.samples
    }

    fn device(&self) -> String {
        self.headless.frame_loop.device().info().name.clone()
    }
}

/// `--benchmark` of `program`: `--frames` frames (default 300) at `--size`, with
/// `--script`'s events; prints the report and returns it.
pub fn run<P: Program>(
    program: P,
    common: &Common,
    script: Script,
    validation: Validation,
) -> anyhow::Result<String> {
    let frames = common.frames.unwrap_or(BENCHMARK_FRAMES);
    if frames < MIN_BENCHMARK_FRAMES {
        return Err(crate::shell::run::BadParameters(anyhow::anyhow!(
            "--benchmark measures frame to frame once two frames are in flight: give \
             --frames {MIN_BENCHMARK_FRAMES} or more (got {frames})"
        ))
        .into());
    }
    let mut bench = Benchmark::with_script(
        program,
        common,
        script,
        validation,
        None,
        warmup_frames(frames),
    )?;
    bench.settle()?;
    bench.run(frames)?;
    let log = bench.headless().validation_log();
    drop(bench.headless);
    crate::shell::run::check_validation(&log)?;
    Ok(bench.samples.report(&format!(
        "{} at {}x{}",
        P::NAME,
        common.width(),
        common.height()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles() {
        let ms = |v: u64| Duration::from_millis(v);
        let values: Vec<_> = (1..=100).map(ms).collect();
        let (median, p95) = median_p95(&values).unwrap();
        assert!((median - 51.0).abs() < 1e-9 || (median - 50.0).abs() < 1e-9);
        assert!((p95 - 95.0).abs() <= 1.0);
        assert_eq!(median_p95(&[]), None);
    }

    #[test]
    fn the_report_ends_with_the_summary_line() {
        let samples = Samples {
            wall: vec![Duration::from_millis(10); 3],
            cpu: vec![Duration::from_micros(50); 3],
            gpu: vec![Duration::from_millis(8); 3],
            passes: BTreeMap::from([("raster", vec![Duration::from_millis(8); 3])]),
        };
        let report = samples.report("ex1");
        let last = report.lines().last().unwrap();
        assert_eq!(last, "frame_ms=10.000 gpu_ms=8.000 cpu_ms=0.050");
        assert!(report.contains("GPU pass `raster`"));
    }

    #[test]
    fn warmup_is_a_fifth_up_to_thirty() {
        assert_eq!(warmup_frames(300), 30);
        assert_eq!(warmup_frames(20), 4);
        assert_eq!(warmup_frames(1), 0);
    }
}
