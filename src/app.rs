//! The program entry every binary calls: parse the command line, then run headless
//! or in a window. Exit codes: 0 success, 1 runtime error (no Vulkan, no display,
//! I/O), 2 bad arguments, 3 the validation layer reported something.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use gpu::ValidationLog;

use crate::cli::{self, Command, Options};
use crate::context::Validation;
use crate::exercise::Exercise;
use crate::headless::{FrameContent, Headless};
use crate::scene::ViewOptions;

/// Errors that get their own exit code.
#[derive(Debug, thiserror::Error)]
#[error("the Vulkan validation layer reported {count} message(s); first: {first}")]
pub struct ValidationFailed {
    pub count: u32,
    pub first: String,
}

pub fn run(mut exercise: impl Exercise) -> ExitCode {
    let name = exercise.name();
    match cli::parse(std::env::args().skip(1)) {
        Ok(Command::Help) => {
            println!("{}", cli::usage(name));
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{name}: {e}\n\n{}", cli::usage(name));
            ExitCode::from(2)
        }
        Ok(Command::Run(options)) => {
            let result = if options.headless {
                write_headless(&mut exercise, &options)
            } else {
                crate::windowed::run(&mut exercise, &options)
            };
            match result {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("{name}: error: {e:#}");
                    if e.is::<ValidationFailed>() {
                        ExitCode::from(3)
                    } else {
                        ExitCode::from(1)
                    }
                }
            }
        }
    }
}

/// An error if the validation layer said anything.
pub fn check_validation(log: &ValidationLog) -> anyhow::Result<()> {
    match log.count() {
        0 => Ok(()),
        count => Err(ValidationFailed {
            count,
            first: log.messages().first().cloned().unwrap_or_default(),
        }
        .into()),
    }
}

/// Renders `options.frames` frames (default 1) at simulated times `at + i / fps` and
/// hands each to `sink` in order. Returns the validation log once every GPU object is
/// destroyed, so it includes leak reports.
pub fn render_headless(
    exercise: &mut dyn Exercise,
    options: &Options,
    validation: Validation,
    mut sink: impl FnMut(u64, &image::RgbaImage) -> anyhow::Result<()>,
) -> anyhow::Result<Arc<ValidationLog>> {
    let mut scene = exercise.scene(options.seed)?;
    let mut headless = Headless::new(&scene, options.width, options.height, validation)?;
    let log = headless.validation_log();
    let view = ViewOptions::default();
    let mut deliver = |finished: crate::headless::Finished| match finished.image {
        Some(image) => sink(finished.id, &image),
        None => Ok(()),
    };
    for i in 0..options.frames.unwrap_or(1) {
        exercise.update(&mut scene, options.at + f64::from(i) / options.fps);
        let camera = headless.camera_view(&scene);
        let (_, finished) = headless.submit(&scene, &camera, FrameContent::Scene(&view), true)?;
        if let Some(f) = finished {
            deliver(f)?;
        }
    }
    for f in headless.finish()? {
        deliver(f)?;
    }
    drop(headless);
    Ok(log)
}

/// The path of headless frame `index` of `exercise` in `out`.
pub fn frame_path(out: &std::path::Path, exercise: &str, index: u64) -> PathBuf {
    out.join(format!("{exercise}-{index:04}.png"))
}

fn write_headless(exercise: &mut dyn Exercise, options: &Options) -> anyhow::Result<()> {
    let name = exercise.name();
    std::fs::create_dir_all(&options.out)
        .with_context(|| format!("creating {}", options.out.display()))?;
    let log = render_headless(exercise, options, Validation::from_env(), |index, image| {
        let path = frame_path(&options.out, name, index);
        crate::png::write_rgba(&path, image.width(), image.height(), image.as_raw())?;
        println!("{}", path.display());
        Ok(())
    })?;
    check_validation(&log)
}
