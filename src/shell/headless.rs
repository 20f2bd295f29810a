//! Headless runs: the program's frames rendered offscreen at simulated times
//! `--at + i / --fps`, with the script driving the controls, each frame read back
//! and handed on in order (to PNG files, or to a test).

use std::sync::Arc;

use gpu::{ValidationLog, vk};

use crate::logic::input::{AppCommand, Script};
use crate::shell::cli::Common;
use crate::shell::context::{self, Settings, Validation};
use crate::shell::frame_loop::{Finished, FrameLoop, FrameView, Step};
use crate::shell::offscreen::{OFFSCREEN_FORMAT, Offscreen};
use crate::shell::overlay::{self, Status, Ui};
use crate::shell::program::Program;
use crate::shell::session::Session;
use crate::shell::signals;

/// A program, its session and its frame loop on an offscreen output. Fields drop in
/// order: the loop waits for the GPU before anything GPU-side goes.
pub struct Headless<P: Program> {
    pub frame_loop: FrameLoop<P>,
    output: Offscreen,
    pub session: Session<P>,
    log: Arc<ValidationLog>,
    fps: f64,
    frames_started: u64,
    /// The overlay, with `--ui`.
    ui: Option<Ui>,
}

impl<P: Program> Headless<P> {
    /// Creates the device and builds `program` for `common`'s size, with `samples`
    /// MSAA samples when given (else `context::msaa_samples`' choice).
    pub fn new(
        program: P,
        common: &Common,
        script: Script,
        validation: Validation,
        samples: Option<u32>,
    ) -> anyhow::Result<Self> {
        let instance = context::create_instance(Vec::new(), validation)?;
        let log = instance.validation_log().clone();
        let device = context::create_device(&instance, None, P::NAME, &P::REQUIREMENTS)?;
        let settings = Settings {
            interactive: common.benchmark,
            ..Settings::choose(&device, samples)?
        };
        crate::shell::stdout::note(format_args!("{}: {}", P::NAME, settings.describe(&device)));
        let extent = vk::Extent2D {
            width: common.width(),
            height: common.height(),
        };
        let frame_loop = FrameLoop::new(
            &device,
            &program,
            OFFSCREEN_FORMAT,
            extent,
            settings,
            common.ui,
        )?;
        Ok(Self {
            frame_loop,
            output: Offscreen::new(&device, extent)?,
            session: Session::new(program, common.at, script, true),
            log,
            fps: common.fps,
            frames_started: 0,
            ui: common.ui.then(Ui::new),
        })
    }

    /// What the validation layer said; keep a clone to read it after dropping `self`
    /// (leaks are reported when the device is destroyed).
    pub fn validation_log(&self) -> Arc<ValidationLog> {
        self.log.clone()
    }

    /// Advances the session to the next frame's time and renders that frame, read
    /// back when `readback`. Returns the script's commands (the frame is not
    /// rendered when they include `Quit`, or when SIGINT or SIGTERM came meanwhile)
    /// and what the loop did.
    pub fn step(&mut self, readback: bool) -> anyhow::Result<(Vec<AppCommand>, Option<Step>)> {
        let extent = self.frame_loop.extent();
        let elapsed = self.frames_started as f64 / self.fps;
        self.frames_started += 1;
        let commands = self
            .session
            .advance_to(elapsed, extent.width, extent.height);
        // A stop that came while the events' work ran (`Program::settle`) renders
        // nothing more: that frame would not show what its events asked for.
        if commands.contains(&AppCommand::Quit) || signals::stop_requested() {
            return Ok((commands, None));
        }
        let view = FrameView {
            camera: self.session.camera_view(extent.width, extent.height),
            light: self.session.light,
            view: self.session.controls.view,
        };
        let mut ui = match self.ui.as_mut() {
            Some(ui) => {
                if commands.contains(&AppCommand::ToggleHelp) {
                    ui.toggle_help();
                }
                let status = Status {
                    program: P::NAME,
                    device: self.frame_loop.device().info().name.clone(),
                    rate: format!("{:.1} FPS (simulated)", self.fps),
                    camera: overlay::camera_line(self.session.controls.rig.name(), view.camera.eye),
                };
                let raw = overlay::headless_input(extent.width, extent.height, elapsed, self.fps);
                Some(ui.frame(raw, &status, &mut self.session.program).0)
            }
            None => None,
        };
        let step = self.frame_loop.frame(
            &mut self.session.program,
            &mut self.output,
            &view,
            readback,
            ui.as_mut(),
        )?;
        Ok((commands, Some(step)))
    }

    /// Waits for the frames in flight and returns them in order.
    pub fn finish(&mut self) -> anyhow::Result<Vec<Finished>> {
        self.frame_loop.finish()
    }
}

/// A finished headless frame.
pub struct RenderedFrame<'a> {
    pub index: u64,
    pub image: &'a image::RgbaImage,
    /// F12 was pressed (by the script) for this frame.
    pub screenshot: bool,
}

/// Renders up to `common.frames` frames (default 1; or the program's own
/// `Program::animation`, at its rate), feeding `script` to the
/// controls, and hands each frame to `sink` in order. Escape in the script ends the
/// run early; so does SIGINT or SIGTERM, after the frames in flight are handed on
/// (then the result is `signals::Interrupted`). Returns the validation log once every GPU object is destroyed, so it
/// includes leak reports.
pub fn render<P: Program>(
    program: P,
    common: &Common,
    script: Script,
    validation: Validation,
    mut sink: impl FnMut(RenderedFrame<'_>) -> anyhow::Result<()>,
) -> anyhow::Result<Arc<ValidationLog>> {
    let animation = program.animation();
    let mut headless = Headless::new(program, common, script, validation, None)?;
    let log = headless.validation_log();
    let frames = match animation {
        Some((frames, fps)) => {
            headless.fps = fps;
            frames
        }
        None => common.frames.unwrap_or(1),
    };
    let mut screenshots = Vec::new();
    let mut deliver = |finished: Finished, screenshots: &[u64]| match &finished.image {
        Some(image) => sink(RenderedFrame {
            index: finished.serial,
            image,
            screenshot: screenshots.contains(&finished.serial),
        }),
        None => Ok(()),
    };
    let mut interrupted = false;
    for _ in 0..frames {
        if signals::stop_requested() {
            interrupted = true;
            break;
        }
        let (commands, step) = headless.step(true)?;
        let Some(step) = step else {
            interrupted = signals::stop_requested();
            break;
        };
        if let Some(serial) = step.submitted
            && commands.contains(&AppCommand::Screenshot)
        {
            screenshots.push(serial);
        }
        if let Some(finished) = step.finished {
            deliver(finished, &screenshots)?;
        }
    }
    for finished in headless.finish()? {
        deliver(finished, &screenshots)?;
    }
    drop(headless);
    if interrupted {
        return Err(signals::Interrupted.into());
    }
    Ok(log)
}
