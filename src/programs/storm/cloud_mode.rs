//! storm's cloud mode: the seed's metaball editor. A click places a ball on a plane
//! facing the camera (PageUp and PageDown move that plane away and nearer), a right
//! click selects the ball under the cursor, the wheel or + and - grow and shrink it,
//! Delete removes it, Tab selects the next cloud, U undoes; J a growth round, R three
//! random balls, T and Shift+T the threshold up and down; F5 saves the clouds and F9
//! loads them.

use glam::Vec3;

use super::editor::RESIZE_STEP;
use super::world::World;
use super::{GROWTH, Pointer};
use crate::logic::input::{InputEvent, Key, MouseButton};
use crate::shell::InputContext;

/// How much T and Shift+T move the threshold.
pub const THRESHOLD_STEP: f32 = 1.1;

/// The cloud mode (it keeps no state of its own: the clouds are the world's).
#[derive(Clone, Copy, Debug, Default)]
pub struct CloudMode;

/// The eye, the ray through the cursor and the view direction.
fn ray(pointer: &Pointer, context: &InputContext) -> (Vec3, Vec3, Vec3) {
    let cursor = pointer.cursor;
    let (origin, direction) = context
        .camera
        .ray(cursor.x, cursor.y, context.width, context.height);
    (origin, direction, context.camera.forward())
}

/// An editor call's outcome as an edit's: done or why not (whether anything was
/// selected or left to undo does not matter here).
fn done<T>(result: Result<T, clouds::CloudError>) -> anyhow::Result<()> {
    result.map(drop).map_err(Into::into)
}

impl CloudMode {
    /// What a key or button does; `None` for events it leaves to the camera controls.
    pub fn input(
        &mut self,
        world: &mut World,
        pointer: &Pointer,
        event: &InputEvent,
        context: &InputContext,
    ) -> Option<anyhow::Result<()>> {
        let editor = &mut world.editor;
        let result: anyhow::Result<()> = match *event {
            InputEvent::KeyDown(Key::J) => done(editor.grow_round(GROWTH)),
            InputEvent::KeyDown(Key::R) => done(editor.add_random()),
            InputEvent::KeyDown(Key::T) => {
                let step = if context.modifiers.shift {
                    1.0 / THRESHOLD_STEP
                } else {
                    THRESHOLD_STEP
                };
                done(editor.scale_threshold(step))
            }
            InputEvent::KeyDown(Key::Plus) => done(editor.resize_selected(RESIZE_STEP)),
            InputEvent::KeyDown(Key::Minus) => done(editor.resize_selected(1.0 / RESIZE_STEP)),
            InputEvent::Wheel { dy } if editor.selection().is_some() => {
                done(editor.resize_selected(RESIZE_STEP.powf(dy)))
            }
            InputEvent::KeyDown(Key::Delete) => done(editor.delete_selected()),
            InputEvent::KeyDown(Key::U) => done(editor.undo()),
            InputEvent::KeyDown(Key::Tab) => {
                editor.next_cloud();
                Ok(())
            }
            InputEvent::KeyDown(key @ (Key::PageUp | Key::PageDown)) => {
                let (eye, _, forward) = ray(pointer, context);
                let steps = if key == Key::PageUp { 1 } else { -1 };
                editor.move_depth(eye, forward, steps);
                Ok(())
            }
            InputEvent::KeyDown(Key::F5) => world.save(&world.save_path).map(|paths| {
                for path in paths {
                    crate::shell::stdout::note(format_args!("storm: saved {}", path.display()));
                }
            }),
            InputEvent::KeyDown(Key::F9) => {
                let path = world.save_path.clone();
                world.load(&path).map(|n| {
                    crate::shell::stdout::note(format_args!(
                        "storm: loaded {n} clouds from {}",
                        path.display()
                    ))
                })
            }
            InputEvent::Button {
                button: MouseButton::Right,
                pressed: true,
            } => {
                let (origin, direction, _) = ray(pointer, context);
                editor.pick(origin, direction);
                Ok(())
            }
            InputEvent::Button {
                button: MouseButton::Right,
                pressed: false,
            } => Ok(()),
            _ => return None,
        };
        Some(result)
    }

    /// A click (`Pointer::track`) places a ball where the cursor points.
    pub fn click(&mut self, world: &mut World, pointer: &Pointer, context: &InputContext) {
        let (origin, direction, forward) = ray(pointer, context);
        if let Err(e) = world.editor.place(origin, direction, forward) {
            crate::shell::stdout::note(format_args!("storm: the ball was not placed: {e}"));
        }
        world.refresh();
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
             +/- or wheel resize · Del · U undo · Tab next cloud · F5 save · F9 load",
        );
    }
}
