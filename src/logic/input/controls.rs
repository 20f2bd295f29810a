use std::collections::BTreeSet;

use glam::Vec2;

use super::{InputEvent, Key, MouseButton};
use crate::logic::camera::{ActiveCamera, CameraRig, SphericalCamera};
use crate::logic::scene::{PolygonMode, ViewOptions};

/// Rates of the held keys, per second of simulated time.
pub const ANGLE_RATE: f32 = 1.2;
pub const RADIUS_RATE: f32 = 6.0;
pub const MOVE_RATE: f32 = 4.0;
/// Mouse drags, per window pixel.
pub const ANGLE_PER_PIXEL: f32 = 0.008;
pub const RADIUS_PER_PIXEL: f32 = 0.04;
pub const MOVE_PER_PIXEL: f32 = 0.02;
/// The wheel, per notch.
pub const RADIUS_PER_NOTCH: f32 = 0.8;
pub const MOVE_PER_NOTCH: f32 = 0.8;

/// What the app has to do because of an input (the rest the controls do themselves).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AppCommand {
    Quit,
    Screenshot,
    /// F4: the 60 FPS cap is now on (`true`) or off.
    FpsCap(bool),
    /// H: the overlay's help on or off.
    ToggleHelp,
}

/// The interface of docs/CONTROLS.md as plain state: which keys and buttons are held,
/// the two cameras, the view toggles. Events change it at once; held keys change it
/// in `advance`, at a rate per second, so a run moves the same whatever its frame rate.
#[derive(Clone, Debug)]
pub struct Controls {
    pub rig: CameraRig,
    pub view: ViewOptions,
    pub fps_cap: bool,
    held: BTreeSet<Key>,
    left_button: bool,
    cursor: Option<Vec2>,
}

impl Controls {
    pub fn new(rig: CameraRig) -> Self {
        Self {
            rig,
            view: ViewOptions::default(),
            fps_cap: true,
            held: BTreeSet::new(),
            left_button: false,
            cursor: None,
        }
    }

    /// Forgets held keys and buttons (the window lost focus: their releases will not come).
    pub fn release_all(&mut self) {
        self.held.clear();
        self.left_button = false;
    }

    fn held(&self, key: Key) -> bool {
        self.held.contains(&key)
    }

    pub fn ctrl(&self) -> bool {
        self.held(Key::Ctrl) || self.held(Key::Z)
    }

    pub fn shift(&self) -> bool {
        self.held(Key::Shift) || self.held(Key::S)
    }

    pub fn alt(&self) -> bool {
        self.held(Key::Alt) || self.held(Key::X)
    }

    /// Applies one event at once (mouse motion, wheel and toggles act immediately).
    pub fn handle(&mut self, event: InputEvent) -> Option<AppCommand> {
        let command = self.apply(event);
        self.rig.spherical.clamp();
        self.rig.ypr.clamp();
        command
    }

    fn apply(&mut self, event: InputEvent) -> Option<AppCommand> {
        match event {
            InputEvent::KeyDown(key) => {
                let first = self.held.insert(key);
                if first { self.press(key) } else { None }
            }
            InputEvent::KeyUp(key) => {
                self.held.remove(&key);
                None
            }
            InputEvent::Button { button, pressed } => {
                if button == MouseButton::Left {
                    self.left_button = pressed;
                }
                None
            }
            InputEvent::MouseMove { x, y } => {
                let at = Vec2::new(x, y);
                if !at.is_finite() {
                    return None;
                }
                if let Some(last) = self.cursor.replace(at)
                    && self.left_button
                {
                    self.drag(at - last);
                }
                None
            }
            InputEvent::Wheel { dy } => {
                if dy.is_finite() {
                    self.wheel(dy);
                }
                None
            }
        }
    }

    fn press(&mut self, key: Key) -> Option<AppCommand> {
        match key {
            Key::Escape => return Some(AppCommand::Quit),
            Key::F12 => return Some(AppCommand::Screenshot),
            Key::H => return Some(AppCommand::ToggleHelp),
            Key::F4 => {
                self.fps_cap = !self.fps_cap;
                return Some(AppCommand::FpsCap(self.fps_cap));
            }
            Key::C => self.rig.switch(),
            Key::O => self.view.outline = !self.view.outline,
            Key::L => self.view.axes = !self.view.axes,
            Key::K => self.view.light_markers = !self.view.light_markers,
            Key::F1 => self.view.polygon_mode = PolygonMode::Fill,
            Key::F2 => self.view.polygon_mode = PolygonMode::Line,
            Key::F3 => self.view.polygon_mode = PolygonMode::Point,
            _ => {}
        }
        None
    }

    /// Moves by the held keys over `dt` seconds of simulated time; `light` is the
    /// movable light's spherical camera.
    pub fn advance(&mut self, dt: f32, light: &mut SphericalCamera) {
        self.steer(dt, light);
        self.rig.spherical.clamp();
        self.rig.ypr.clamp();
        light.clamp();
    }

    fn steer(&mut self, dt: f32, light: &mut SphericalCamera) {
        let axis = |plus: Key, minus: Key| {
            f32::from(u8::from(self.held(plus))) - f32::from(u8::from(self.held(minus)))
        };
        let left_right = axis(Key::Left, Key::Right);
        let up_down = axis(Key::Up, Key::Down);
        if left_right == 0.0 && up_down == 0.0 {
            return;
        }
        let (ctrl, shift) = (self.ctrl(), self.shift());
        if self.alt() {
            steer_spherical(light, left_right, up_down, ctrl, dt);
            return;
        }
        match self.rig.active {
            ActiveCamera::Spherical => {
                steer_spherical(&mut self.rig.spherical, left_right, up_down, ctrl, dt)
            }
            ActiveCamera::YawPitchRoll => {
                let camera = &mut self.rig.ypr;
                if shift {
                    camera.translate_local(
                        0.0,
                        -left_right * MOVE_RATE * dt,
                        up_down * MOVE_RATE * dt,
                    );
                } else if ctrl {
                    camera.roll += left_right * ANGLE_RATE * dt;
                    camera.translate_local(up_down * MOVE_RATE * dt, 0.0, 0.0);
                } else {
                    camera.yaw += left_right * ANGLE_RATE * dt;
                    camera.pitch += up_down * ANGLE_RATE * dt;
                }
            }
        }
    }

    /// A left-button drag of `delta` window pixels (y down). The spherical camera is
    /// "grab the world": the scene follows the cursor.
    fn drag(&mut self, delta: Vec2) {
        let (ctrl, shift) = (self.ctrl(), self.shift());
        match self.rig.active {
            ActiveCamera::Spherical => {
                let camera = &mut self.rig.spherical;
                if ctrl {
                    camera.radius += delta.y * RADIUS_PER_PIXEL;
                } else {
                    camera.theta -= delta.x * ANGLE_PER_PIXEL;
                    camera.psi += delta.y * ANGLE_PER_PIXEL;
                }
                camera.clamp();
            }
            ActiveCamera::YawPitchRoll => {
                let camera = &mut self.rig.ypr;
                if shift && ctrl {
                    camera.roll += delta.x * ANGLE_PER_PIXEL;
                } else if shift {
                    camera.translate_local(
                        0.0,
                        -delta.x * MOVE_PER_PIXEL,
                        delta.y * MOVE_PER_PIXEL,
                    );
                } else if ctrl {
                    camera.translate_local(-delta.y * MOVE_PER_PIXEL, 0.0, 0.0);
                } else {
                    camera.yaw += delta.x * ANGLE_PER_PIXEL;
                    camera.pitch += delta.y * ANGLE_PER_PIXEL;
                }
            }
        }
    }

    fn wheel(&mut self, notches: f32) {
        match self.rig.active {
            ActiveCamera::Spherical => {
                self.rig.spherical.radius -= notches * RADIUS_PER_NOTCH;
                self.rig.spherical.clamp();
            }
            ActiveCamera::YawPitchRoll => {
                self.rig
                    .ypr
                    .translate_local(notches * MOVE_PER_NOTCH, 0.0, 0.0)
            }
        }
    }
}

/// Held arrows on a spherical camera (the view's or the light's): theta and psi, or
/// with Ctrl the radius.
fn steer_spherical(
    camera: &mut SphericalCamera,
    left_right: f32,
    up_down: f32,
    ctrl: bool,
    dt: f32,
) {
    if ctrl {
        camera.radius -= up_down * RADIUS_RATE * dt;
    } else {
        camera.theta += left_right * ANGLE_RATE * dt;
        camera.psi += up_down * ANGLE_RATE * dt;
    }
    camera.clamp();
}

#[cfg(test)]
#[path = "controls_tests.rs"]
mod tests;
