//! What a run is apart from its output: the exercise's scene at the current time, the
//! controls, and the script feeding them. Shared by the headless and windowed loops.

use crate::camera::{CameraRig, Projection};
use crate::exercise::Exercise;
use crate::input::{AppCommand, Controls, InputEvent, Script};
use crate::renderer::CameraView;
use crate::scene::Scene;

pub struct Session<'a> {
    pub exercise: &'a mut dyn Exercise,
    pub scene: Scene,
    pub controls: Controls,
    script: Script,
    /// Simulated time of the run's start (`--at`).
    start: f64,
    /// Seconds from the start already simulated.
    elapsed: Option<f64>,
}

impl<'a> Session<'a> {
    pub fn new(
        exercise: &'a mut dyn Exercise,
        seed: u64,
        start: f64,
        script: Script,
    ) -> anyhow::Result<Self> {
        let scene = exercise.scene(seed)?;
        let controls = Controls::new(CameraRig::new(scene.camera));
        Ok(Self {
            exercise,
            scene,
            controls,
            script,
            start,
            elapsed: None,
        })
    }

    /// Simulates up to `elapsed` seconds from the start: the script's events in
    /// order, held keys in between them (so the result does not depend on how the
    /// time is cut into frames), then the exercise's animation. Returns the commands
    /// the events gave, in order.
    pub fn advance_to(&mut self, elapsed: f64) -> Vec<AppCommand> {
        let mut commands = Vec::new();
        let mut last = self.elapsed.unwrap_or(0.0);
        let from = self.elapsed.unwrap_or(f64::NEG_INFINITY);
        let due: Vec<_> = self.script.between(from, elapsed).copied().collect();
        for timed in due {
            self.controls.advance(
                (timed.time - last).max(0.0) as f32,
                &mut self.scene.lights.movable,
            );
            last = last.max(timed.time);
            commands.extend(self.controls.handle(timed.event));
        }
        self.controls.advance(
            (elapsed - last).max(0.0) as f32,
            &mut self.scene.lights.movable,
        );
        self.elapsed = Some(elapsed);
        self.exercise.update(&mut self.scene, self.start + elapsed);
        commands
    }

    /// Applies a live event (from a window) at once.
    pub fn handle(&mut self, event: InputEvent) -> Option<AppCommand> {
        self.controls.handle(event)
    }

    pub fn camera_view(&self, width: u32, height: u32) -> CameraView {
        CameraView {
            view: self.controls.rig.view(),
            projection: Projection::default().matrix(width, height),
            eye: self.controls.rig.eye(),
        }
    }
}
