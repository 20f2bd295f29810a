//! What a run is apart from its output: the program at the current simulated time,
//! the camera controls and the movable light, and the script feeding them. Shared by
//! the headless, benchmark and windowed runs.

use crate::logic::camera::{CameraRig, CameraView, SphericalCamera};
use std::collections::BTreeSet;

use crate::logic::input::{AppCommand, Controls, InputEvent, Key, Script};
use crate::shell::program::{InputContext, Modifiers, Program};

pub struct Session<P> {
    pub program: P,
    pub controls: Controls,
    /// The movable light's spherical camera, steered by Alt/X + arrows.
    pub light: SphericalCamera,
    script: Script,
    /// Simulated time of the run's start (`--at`).
    start: f64,
    /// Seconds from the start already simulated.
    elapsed: Option<f64>,
    /// Keys whose press the program used: their releases are its too.
    taken: BTreeSet<Key>,
    /// Whether each event waits for the work it started (`Program::settle`):
    /// headless and benchmark runs, whose frames must not depend on how long work
    /// takes. A window never waits.
    waits: bool,
}

impl<P: Program> Session<P> {
    pub fn new(program: P, start: f64, script: Script, waits: bool) -> Self {
        let stage = program.stage();
        let mut controls = Controls::new(CameraRig::new(stage.camera));
        controls.view = stage.view;
        Self {
            program,
            controls,
            light: stage.light,
            script,
            start,
            elapsed: None,
            taken: BTreeSet::new(),
            waits,
        }
    }

    /// Simulates up to `elapsed` seconds from the start: the script's events in
    /// order, held keys in between them (so the result does not depend on how the
    /// time is cut into frames), then the program's animation. Returns the commands
    /// the events gave, in order. `width` x `height` is the output's size.
    pub fn advance_to(&mut self, elapsed: f64, width: u32, height: u32) -> Vec<AppCommand> {
        let mut commands = Vec::new();
        let mut last = self.elapsed.unwrap_or(0.0);
        let from = self.elapsed.unwrap_or(f64::NEG_INFINITY);
        let due: Vec<_> = self.script.between(from, elapsed).copied().collect();
        for timed in due {
            self.controls
                .advance((timed.time - last).max(0.0) as f32, &mut self.light);
            last = last.max(timed.time);
            commands.extend(self.handle(timed.event, width, height));
        }
        self.controls
            .advance((elapsed - last).max(0.0) as f32, &mut self.light);
        self.elapsed = Some(elapsed);
        self.program.update(self.start + elapsed);
        commands
    }

    /// Applies an event at once: the program sees it first, the controls get it
    /// when the program did not use it (nor the press of the key it releases).
    pub fn handle(&mut self, event: InputEvent, width: u32, height: u32) -> Option<AppCommand> {
        let context = InputContext {
            camera: self.camera_view(width, height),
            width,
            height,
            modifiers: Modifiers {
                shift: self.controls.shift(),
                ctrl: self.controls.ctrl(),
                alt: self.controls.alt(),
            },
        };
        let used = self.program.input(&event, &context);
        if self.waits {
            self.program.settle();
        }
        match event {
            InputEvent::KeyDown(key) if used => {
                self.taken.insert(key);
                None
            }
            InputEvent::KeyUp(key) if self.taken.remove(&key) => None,
            _ if used => None,
            _ => self.controls.handle(event),
        }
    }

    pub fn camera_view(&self, width: u32, height: u32) -> CameraView {
        CameraView::of(&self.controls.rig, width, height)
    }
}
