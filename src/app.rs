//! The program entry every binary calls: parse the command line, then run headless
//! or in a window. Exit codes: 0 success, 1 runtime error (no Vulkan, no display,
//! I/O), 2 bad input (arguments, script files), 3 the validation layer reported
//! something.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use anyhow::Context;
use gpu::ValidationLog;

use crate::cli::{self, Command, Options};
use crate::context::Validation;
use crate::exercise::Exercise;
use crate::headless::{FrameContent, Headless};
use crate::input::{AppCommand, Script, ScriptError};
use crate::session::Session;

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
            let result = load_script(&options).and_then(|script| {
                if options.headless {
                    write_headless(&mut exercise, &options, script)
                } else {
                    crate::windowed::run(&mut exercise, &options, script)
                }
            });
            match result {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("{name}: error: {e:#}");
                    if e.is::<ValidationFailed>() {
                        ExitCode::from(3)
                    } else if e.is::<ScriptError>() {
                        ExitCode::from(2)
                    } else {
                        ExitCode::from(1)
                    }
                }
            }
        }
    }
}

/// The `--script` file, parsed before anything is rendered.
pub fn load_script(options: &Options) -> anyhow::Result<Script> {
    Ok(match &options.script {
        Some(path) => Script::load(path)?,
        None => Script::default(),
    })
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

/// A finished headless frame.
pub struct RenderedFrame<'a> {
    pub index: u64,
    pub image: &'a image::RgbaImage,
    /// F12 was pressed (by the script) for this frame.
    pub screenshot: bool,
}

/// Renders up to `options.frames` frames (default 1) at simulated times `at + i / fps`,
/// feeding `script` to the controls, and hands each frame to `sink` in order. Escape
/// in the script ends the run early. Returns the validation log once every GPU
/// object is destroyed, so it includes leak reports.
pub fn render_headless(
    exercise: &mut dyn Exercise,
    options: &Options,
    script: Script,
    validation: Validation,
    mut sink: impl FnMut(RenderedFrame<'_>) -> anyhow::Result<()>,
) -> anyhow::Result<Arc<ValidationLog>> {
    let mut session = Session::new(exercise, options.seed, options.at, script)?;
    let mut headless = Headless::new(&session.scene, options.width, options.height, validation)?;
    let log = headless.validation_log();
    let mut screenshots = Vec::new();
    let mut deliver =
        |finished: crate::headless::Finished, screenshots: &[u64]| match finished.image {
            Some(image) => sink(RenderedFrame {
                index: finished.id,
                image: &image,
                screenshot: screenshots.contains(&finished.id),
            }),
            None => Ok(()),
        };
    for i in 0..options.frames.unwrap_or(1) {
        let commands = session.advance_to(f64::from(i) / options.fps);
        if commands.contains(&AppCommand::Quit) {
            break;
        }
        let camera = session.camera_view(options.width, options.height);
        let view = session.controls.view;
        let (id, finished) =
            headless.submit(&session.scene, &camera, FrameContent::Scene(&view), true)?;
        if commands.contains(&AppCommand::Screenshot) {
            screenshots.push(id);
        }
        if let Some(f) = finished {
            deliver(f, &screenshots)?;
        }
    }
    for f in headless.finish()? {
        deliver(f, &screenshots)?;
    }
    drop(headless);
    Ok(log)
}

/// The path of headless frame `index` of `exercise` in `out`.
pub fn frame_path(out: &Path, exercise: &str, index: u64) -> PathBuf {
    out.join(format!("{exercise}-{index:04}.png"))
}

/// `dir/screenshot-<exercise>-<n>.png` for the first n from 1 not taken yet.
pub fn next_screenshot_path(dir: &Path, exercise: &str) -> PathBuf {
    (1..)
        .map(|n| dir.join(format!("screenshot-{exercise}-{n}.png")))
        .find(|p| !p.exists())
        .expect("some screenshot number is free")
}

fn write_headless(
    exercise: &mut dyn Exercise,
    options: &Options,
    script: Script,
) -> anyhow::Result<()> {
    let name = exercise.name();
    let out = options.frames_dir();
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let log = render_headless(exercise, options, script, Validation::from_env(), |frame| {
        let path = frame_path(&out, name, frame.index);
        let image = frame.image;
        crate::png::write_rgba(&path, image.width(), image.height(), image.as_raw())?;
        println!("{}", path.display());
        if frame.screenshot {
            let dir = options.screenshot_dir();
            std::fs::create_dir_all(&dir).with_context(|| format!("creating {}", dir.display()))?;
            let shot = next_screenshot_path(&dir, name);
            crate::png::write_rgba(&shot, image.width(), image.height(), image.as_raw())?;
            println!("screenshot: {}", shot.display());
        }
        Ok(())
    })?;
    check_validation(&log)
}
