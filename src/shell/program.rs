//! The program interface: what a program is to the frame loop. Every binary is one
//! type implementing [`Program`] handed to [`crate::shell::run()`], which parses its
//! flags, then runs it in a window, headless to PNG or as a benchmark.
//!
//! The calls, in order: `new` (pure: flags and seed, no GPU), `build` (its passes on
//! the device), then each frame `input` for every event before the camera controls
//! see it (headless, `settle` after each), `update` to the simulated time, and `record`. `resize` follows a change
//! of the output's size.

use crate::logic::camera::{CameraView, SphericalCamera};
use crate::logic::input::InputEvent;
use crate::logic::scene::{Scene, ViewOptions};
use crate::render::{Frame, GpuSetup};

/// Where the camera controls start: the spherical camera and the movable light's own
/// spherical camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stage {
    pub camera: SphericalCamera,
    pub light: SphericalCamera,
    /// What is drawn besides the scene at the start (O, L, K and F1 to F3 change it).
    pub view: ViewOptions,
}

impl Stage {
    /// The starting camera and light of `scene`.
    pub fn of(scene: &Scene) -> Self {
        Self {
            camera: scene.camera,
            light: scene.lights.movable,
            view: ViewOptions::default(),
        }
    }
}

/// The modifiers held, each in either spelling (Ctrl or Z, Shift or S, Alt or X).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Modifiers {
    pub shift: bool,
    pub ctrl: bool,
    pub alt: bool,
}

/// What a program's `input` may look at: the camera of the current frame, the
/// output's size in pixels (to turn a cursor position into a ray) and the modifiers
/// held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InputContext {
    pub camera: CameraView,
    pub width: u32,
    pub height: u32,
    pub modifiers: Modifiers,
}

/// A program with no flags of its own.
#[derive(clap::Args, Clone, Debug, Default, PartialEq)]
pub struct NoFlags {}

pub trait Program: Sized {
    /// The program's own command-line flags, parsed beside the common ones.
    type Flags: clap::Args + clap::FromArgMatches;
    /// Its GPU resources and passes.
    type Gpu;

    /// Short name used in window titles, file names and `--help` (`ex1`).
    const NAME: &'static str;
    /// One line for `--help`.
    const ABOUT: &'static str;
    /// What the program needs from the device beyond the base: by default the
    /// raster pass's (every program draws with it). A device that lacks any of it is
    /// refused, naming the program and everything missing (exit code 2).
    const REQUIREMENTS: gpu::Requirements = crate::render::RasterPass::REQUIREMENTS;

    /// The program's state for `flags` and `seed`. Bad parameters are errors here,
    /// before anything is rendered (exit code 2).
    fn new(flags: Self::Flags, seed: u64) -> anyhow::Result<Self>;

    /// Writes the files the flags asked for (exports, saves) once the program is
    /// built, before the first frame; a failure is a runtime error (exit code 1), not
    /// bad input.
    fn write_outputs(&self) -> anyhow::Result<()> {
        Ok(())
    }

    /// A run of its own length that the flags ask for (storm's `--animate N`): a
    /// headless run renders that many frames at that rate, in place of `--frames`
    /// and `--fps`.
    fn animation(&self) -> Option<(u32, f64)> {
        None
    }

    /// Where the camera controls start.
    fn stage(&self) -> Stage;

    /// Builds the program's passes and resources on `setup.device`.
    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<Self::Gpu>;

    /// The output changed size (the device is idle): rebuild size-dependent images.
    fn resize(&self, _gpu: &mut Self::Gpu, _setup: &GpuSetup<'_>) -> anyhow::Result<()> {
        Ok(())
    }

    /// Sees every input event before the camera controls; returns true when it used
    /// the event, which the controls then do not see. The release of a key whose
    /// press it used is kept from the controls too.
    fn input(&mut self, _event: &InputEvent, _context: &InputContext) -> bool {
        false
    }

    /// Waits for the work the last `input` started (headless and benchmark runs call
    /// it after every event, so that their frames do not depend on how long the work
    /// takes; a window never does, and its frames go on while the work runs).
    fn settle(&mut self) {}

    /// Whether work the program runs off the frame thread, which its frames will
    /// show when it lands, is still under way (storm's bakes in a window). Benchmarks
    /// render frames until it is done before they measure (`Benchmark::settle`).
    fn working(&self) -> bool {
        false
    }

    /// Adds the program's own panels to the overlay (windows, and headless `--ui`).
    fn ui(&mut self, _ctx: &egui::Context) {}

    /// Moves the program to simulated time `time` (seconds from the start). All that
    /// is animated is a function of time and seed, never of the frame count.
    fn update(&mut self, _time: f64) {}

    /// Records the frame; leaves `frame.output` in `ColorAttachment` use.
    fn record(&mut self, gpu: &mut Self::Gpu, frame: &mut Frame<'_>) -> anyhow::Result<()>;
}
