//! The entry every binary calls: parse the command line, build the program, then
//! run it in a window, headless to PNG, or as a benchmark.
//!
//! Exit codes: 0 success (also when stdout's reader went away: `| head`), 1 runtime
//! error (no Vulkan, no display, I/O, a full disk), 2 bad input (arguments, script
//! files, parameters, environment variables, a device that lacks what the program
//! needs), 3 the validation layer reported
//! something, 130 interrupted by SIGINT or SIGTERM (the frames finished by then are
//! written whole).

use std::process::ExitCode;

use anyhow::Context;
use gpu::ValidationLog;

use crate::logic::input::{Script, ScriptError};
use crate::shell::cli::{self, Common};
use crate::shell::context::{self, EnvError, Validation};
use crate::shell::input_file::{self, InputError};
use crate::shell::program::Program;
use crate::shell::stdout::{self, StdoutClosed};
use crate::shell::{benchmark, headless, screenshot, signals, window};

/// The validation layer said something: exit code 3.
#[derive(Debug, thiserror::Error)]
#[error("the Vulkan validation layer reported {count} message(s); first: {first}")]
pub struct ValidationFailed {
    pub count: u32,
    pub first: String,
}

/// The program refused its parameters: exit code 2.
#[derive(Debug, thiserror::Error)]
#[error("{0:#}")]
pub struct BadParameters(pub anyhow::Error);

impl BadParameters {
    /// `e` as bad input, unless a signal stopped the work (the read of an input
    /// file): that stays an interruption, exit 130.
    pub fn of(e: anyhow::Error) -> anyhow::Error {
        if is_interrupted(&e) {
            e
        } else {
            Self(e).into()
        }
    }
}

/// The exit status of a run of program `name` that ended with `result`: success also
/// when stdout's reader went away; otherwise the error on stderr and its exit code.
/// Every binary ends through here.
pub fn finish(name: &str, result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is::<StdoutClosed>() => ExitCode::SUCCESS,
        Err(e) => {
            crate::shell::stdout::note(format_args!("{name}: error: {e:#}"));
            ExitCode::from(exit_code(&e))
        }
    }
}

/// Runs program `P` with the process's arguments.
pub fn run<P: Program>() -> ExitCode {
    let name = P::NAME;
    let (common, flags) = match cli::parse::<P::Flags>(name, P::ABOUT, std::env::args().skip(1)) {
        Ok(parsed) => parsed,
        Err(e) => return ExitCode::from(stdout::print_clap(&e)),
    };
    let result = context::check_environment()
        .map_err(anyhow::Error::from)
        .and_then(|()| {
            init_logging();
            signals::install();
            P::new(flags, common.seed).map_err(BadParameters::of)
        })
        .and_then(|program| program.write_outputs().map(|()| program))
        .and_then(|program| run_program(program, &common));
    finish(name, result)
}

/// With validation on, warnings of the libraries below (gpu-allocator's leak report
/// among them) go to stderr through the `log` crate; `RUST_LOG` sets the level.
fn init_logging() {
    if Validation::from_env().is_ok_and(|v| v != Validation::Off) {
        let _ = env_logger::Builder::new()
            .filter_level(log::LevelFilter::Warn)
            .parse_default_env()
            .try_init();
    }
}

/// Whether SIGINT or SIGTERM ended the work that failed with `e` (a run, or the read
/// of an input file).
pub fn is_interrupted(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.is::<signals::Interrupted>()
            || c.is::<signals::InterruptedWhile>()
            || matches!(c.downcast_ref(), Some(InputError::Interrupted { .. }))
    })
}

/// The exit code of an error that ended a run (see the module's list).
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if is_interrupted(e) {
        130
    } else if e.is::<ValidationFailed>() {
        3
    } else if e.is::<ScriptError>()
        || e.is::<BadParameters>()
        || e.is::<EnvError>()
        || e.is::<context::NoSuchDevice>()
        || e.is::<context::DeviceLacks>()
    {
        2
    } else {
        1
    }
}

/// Runs a program already built from its flags, in the mode `common` asks for.
pub fn run_program<P: Program>(program: P, common: &Common) -> anyhow::Result<()> {
    let script = load_script(common)?;
    if common.benchmark {
        stdout::say(benchmark::run(
            program,
            common,
            script,
            Validation::from_env()?,
        )?)
    } else if common.headless {
        write_headless(program, common, script)
    } else {
        window::run(program, common, script)
    }
}

/// The `--script` file, read bounded and interruptible (`input_file`) and parsed
/// before anything is rendered.
pub fn load_script(common: &Common) -> anyhow::Result<Script> {
    let Some(path) = &common.script else {
        return Ok(Script::default());
    };
    let name = path.display().to_string();
    let bytes = match input_file::read_input(path) {
        Ok(bytes) => bytes,
        Err(e @ InputError::Interrupted { .. }) => return Err(e.into()),
        Err(e) => return Err(ScriptError::Io(e.reason(), name).into()),
    };
    Ok(Script::parse_bytes(&bytes, &name)?)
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

fn write_headless<P: Program>(program: P, common: &Common, script: Script) -> anyhow::Result<()> {
    let out = common.frames_dir();
    if let Some(video) = &common.video {
        crate::shell::video::check_parent(video)?;
    }
    let fps = program.animation().map_or(common.fps, |(_, fps)| fps);
    std::fs::create_dir_all(&out).with_context(|| format!("creating {}", out.display()))?;
    let log = headless::render(program, common, script, Validation::from_env()?, |frame| {
        let path = screenshot::frame_path(&out, P::NAME, frame.index);
        let image = frame.image;
        crate::shell::files::write_rgba(&path, image.width(), image.height(), image.as_raw())?;
        stdout::say(path.display())?;
        if frame.screenshot {
            let shot = screenshot::write_next(&common.screenshot_dir(), P::NAME, image)?;
            stdout::say(format!("screenshot: {}", shot.display()))?;
        }
        Ok(())
    })?;
    check_validation(&log)?;
    if let Some(video) = &common.video {
        crate::shell::video::encode(&out, P::NAME, fps, video)?;
        stdout::say(video.display())?;
    }
    Ok(())
}
