//! The cursor every mode shares, and whether a left press and release was a click
//! (a longer one is the camera's drag).

use glam::{Vec2, Vec3};

use crate::logic::input::{InputEvent, MouseButton};
use crate::shell::InputContext;

/// Cursor travel, in pixels, under which a left press and release is a click (a
/// longer one is the camera's drag).
const CLICK_SLOP: f32 = 4.0;

/// The cursor, and whether a left press and release was a click: every mode's.
#[derive(Clone, Copy, Debug, Default)]
pub struct Pointer {
    pub cursor: Vec2,
    pressed_at: Option<Vec2>,
}

impl Pointer {
    /// The eye, the ray through the cursor and the view direction.
    pub fn ray(&self, context: &InputContext) -> (Vec3, Vec3, Vec3) {
        let (origin, direction) =
            context
                .camera
                .ray(self.cursor.x, self.cursor.y, context.width, context.height);
        (origin, direction, context.camera.forward())
    }

    /// Follows the cursor and the left button: true when `event` ends a click. The
    /// events go on to the camera controls either way (a drag turns the camera).
    pub fn track(&mut self, event: &InputEvent) -> bool {
        match *event {
            InputEvent::MouseMove { x, y } => self.cursor = Vec2::new(x, y),
            InputEvent::Button {
                button: MouseButton::Left,
                pressed: true,
            } => self.pressed_at = Some(self.cursor),
            InputEvent::Button {
                button: MouseButton::Left,
                pressed: false,
            } => {
                return self
                    .pressed_at
                    .take()
                    .is_some_and(|at| at.distance(self.cursor) < CLICK_SLOP);
            }
            _ => {}
        }
        false
    }
}
