//! storm's cloud mode: the seed's metaball editor. A click places a ball on a plane
//! facing the camera (PageUp and PageDown move that plane away and nearer), a right
//! click selects the ball under the cursor, the wheel or + and - grow and shrink it,
//! Delete removes it, Tab selects the next cloud; J a growth round, R three random
//! balls, T and Shift+T the threshold up and down (U, F5 and F9 are every mode's:
//! `super::Shared`). Events are first read as a `Command` (pure), then applied: the
//! long ones (growth, threshold) as a `Job` off the frame thread, and none while a job
//! runs.

use glam::Vec3;

use super::editor::RESIZE_STEP;
use super::job::Job;
use super::world::World;
use super::{Action, GROWTH, Pointer};
use crate::logic::input::{InputEvent, Key, MouseButton};
use crate::shell::InputContext;

/// How much T and Shift+T move the threshold.
pub const THRESHOLD_STEP: f32 = 1.1;

/// The cloud mode (it keeps no state of its own: the clouds are the world's).
#[derive(Clone, Copy, Debug, Default)]
pub struct CloudMode;

/// What an event asks of the cloud mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    Grow,
    AddRandom,
    /// Scale every threshold by this.
    Threshold(f32),
    /// Scale the selected ball's radius by this.
    Resize(f32),
    Delete,
    NextCloud,
    /// Move the placement plane away (+1) or nearer (-1).
    Depth(i32),
    /// Select the ball under the cursor.
    Pick,
    /// Place a ball under the cursor (a click).
    Place,
    /// Taken from the camera controls, and nothing done: the release of the right
    /// button that picked, so that the controls never see half a press.
    Nothing,
}

/// An editor call's outcome as an edit's: done or why not (whether anything was
/// selected or left to undo does not matter here).
fn done<T>(result: Result<T, clouds::CloudError>) -> Action {
    Action::Edited(result.map(drop).map_err(Into::into))
}

impl CloudMode {
    /// What a key or button asks for; `None` for events it leaves to the camera
    /// controls (the wheel zooms unless a ball is selected).
    pub fn command(
        &self,
        world: &World,
        event: &InputEvent,
        context: &InputContext,
    ) -> Option<Command> {
        let command = match *event {
            InputEvent::KeyDown(Key::J) => Command::Grow,
            InputEvent::KeyDown(Key::R) => Command::AddRandom,
            InputEvent::KeyDown(Key::T) => Command::Threshold(if context.modifiers.shift {
                1.0 / THRESHOLD_STEP
            } else {
                THRESHOLD_STEP
            }),
            InputEvent::KeyDown(Key::Plus) => Command::Resize(RESIZE_STEP),
            InputEvent::KeyDown(Key::Minus) => Command::Resize(1.0 / RESIZE_STEP),
            InputEvent::Wheel { dy } if world.editor.selection().is_some() => {
                Command::Resize(RESIZE_STEP.powf(dy))
            }
            InputEvent::KeyDown(Key::Delete) => Command::Delete,
            InputEvent::KeyDown(Key::Tab) => Command::NextCloud,
            InputEvent::KeyDown(Key::PageUp) => Command::Depth(1),
            InputEvent::KeyDown(Key::PageDown) => Command::Depth(-1),
            InputEvent::Button {
                button: MouseButton::Right,
                pressed: true,
            } => Command::Pick,
            InputEvent::Button {
                button: MouseButton::Right,
                pressed: false,
            } => Command::Nothing,
            _ => return None,
        };
        Some(command)
    }

    /// Carries `command` out on `world`.
    pub fn apply(
        &mut self,
        command: Command,
        world: &mut World,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Action {
        let editor = &mut world.editor;
        match command {
            Command::Grow => {
                let e = editor.clone();
                Action::Start(Job::spawn("growing the clouds", move |p| {
                    Ok((e.grown(GROWTH, p)?, None))
                }))
            }
            Command::Threshold(factor) => {
                let e = editor.clone();
                Action::Start(Job::spawn("re-meshing at the new threshold", move |p| {
                    Ok((e.threshold_scaled(factor, p)?, None))
                }))
            }
            Command::AddRandom => done(editor.add_random()),
            Command::Resize(factor) => done(editor.resize_selected(factor)),
            Command::Delete => done(editor.delete_selected()),
            Command::NextCloud => {
                editor.next_cloud();
                Action::Edited(Ok(()))
            }
            Command::Nothing => Action::Edited(Ok(())),
            Command::Depth(steps) => {
                let (eye, _, forward) = pointer.ray(context);
                editor.move_depth(eye, forward, steps);
                Action::Edited(Ok(()))
            }
            Command::Pick => {
                let (origin, direction, _) = pointer.ray(context);
                editor.pick(origin, direction);
                Action::Edited(Ok(()))
            }
            Command::Place => {
                let (origin, direction, forward) = pointer.ray(context);
                done(editor.place(origin, direction, forward))
            }
        }
    }

    /// The panel: each cloud, the selection and the keys.
    pub fn ui(&self, world: &World, ui: &mut egui::Ui) {
        let editor = &world.editor;
        ui.strong("cloud mode");
        for (i, cloud) in editor.clouds().enumerate() {
            let mark = if i == editor.selected_cloud() {
                ">"
            } else {
                " "
            };
            ui.monospace(format!(
                "{mark} cloud {i}: {} balls, grid {}, threshold {:.3}",
                cloud.balls.len(),
                cloud.grid,
                cloud.threshold(),
            ));
        }
        let selected = match editor.selection() {
            Some(s) => format!("ball {} of cloud {} selected", s.ball, s.cloud),
            None => "no ball selected (right-click picks one)".into(),
        };
        ui.label(selected);
        ui.small(
            "J grow · R random ball · T/Shift+T threshold · click place · \
             +/- or wheel resize · Del · Tab next cloud · U undo · M mode · F5 save · F6 VDB · F9 load",
        );
    }
}

/// Three circles around a ball (in the xy, yz and zx planes), as line vertices: the
/// selected ball's outline.
pub fn selection_rings(center: Vec3, radius: f32) -> Vec<mesh::LineVertex> {
    const SEGMENTS: usize = 32;
    let color = Vec3::new(1.0, 0.75, 0.2);
    let r = radius * 1.05;
    let mut lines = Vec::with_capacity(3 * SEGMENTS * 2);
    for (a, b) in [(Vec3::X, Vec3::Y), (Vec3::Y, Vec3::Z), (Vec3::Z, Vec3::X)] {
        let at = |i: usize| {
            let t = i as f32 / SEGMENTS as f32 * std::f32::consts::TAU;
            center + (a * t.cos() + b * t.sin()) * r
        };
        for i in 0..SEGMENTS {
            for end in [at(i), at(i + 1)] {
                lines.push(mesh::LineVertex {
                    position: end.to_array(),
                    color: color.to_array(),
                });
            }
        }
    }
    lines
}
