//! Every row of docs/CONTROLS.md, as a table.

use super::*;
use crate::logic::camera::YawPitchRollCamera;

fn controls(active: ActiveCamera) -> (Controls, SphericalCamera) {
    let mut c = Controls::new(CameraRig::new(SphericalCamera::new(0.3, 0.4, 10.0)));
    c.rig.active = active;
    (c, SphericalCamera::new(1.0, 0.5, 6.0))
}

fn hold(c: &mut Controls, light: &mut SphericalCamera, keys: &[Key], seconds: f32) {
    for &k in keys {
        c.handle(InputEvent::KeyDown(k));
    }
    c.advance(seconds, light);
    for &k in keys {
        c.handle(InputEvent::KeyUp(k));
    }
}

/// What changed, with the sign of the change.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Change {
    Theta(f32),
    Psi(f32),
    Radius(f32),
    Yaw(f32),
    Pitch(f32),
    Roll(f32),
    Forward(f32),
    Strafe(f32),
    Rise(f32),
    LightTheta(f32),
    LightPsi(f32),
    LightRadius(f32),
}

fn changes(
    before: (&Controls, &SphericalCamera),
    after: (&Controls, &SphericalCamera),
    ypr: &YawPitchRollCamera,
) -> Vec<Change> {
    let (b, bl) = before;
    let (a, al) = after;
    let mut out = Vec::new();
    let mut push = |delta: f32, make: fn(f32) -> Change| {
        if delta.abs() > 1e-5 {
            out.push(make(delta.signum()));
        }
    };
    push(a.rig.spherical.theta - b.rig.spherical.theta, Change::Theta);
    push(a.rig.spherical.psi - b.rig.spherical.psi, Change::Psi);
    push(
        a.rig.spherical.radius - b.rig.spherical.radius,
        Change::Radius,
    );
    push(a.rig.ypr.yaw - b.rig.ypr.yaw, Change::Yaw);
    push(a.rig.ypr.pitch - b.rig.ypr.pitch, Change::Pitch);
    push(a.rig.ypr.roll - b.rig.ypr.roll, Change::Roll);
    let moved = a.rig.ypr.position - b.rig.ypr.position;
    push(moved.dot(ypr.forward()), Change::Forward);
    push(moved.dot(ypr.right()), Change::Strafe);
    push(moved.dot(ypr.up()), Change::Rise);
    push(al.theta - bl.theta, Change::LightTheta);
    push(al.psi - bl.psi, Change::LightPsi);
    push(al.radius - bl.radius, Change::LightRadius);
    out
}

use ActiveCamera::{Spherical as Sph, YawPitchRoll as Ypr};
use Change::*;
use Key::*;

#[test]
fn every_held_key_row() {
    let rows: &[(ActiveCamera, &[Key], Change)] = &[
        (Sph, &[Left], Theta(1.0)),
        (Sph, &[Right], Theta(-1.0)),
        (Sph, &[Up], Psi(1.0)),
        (Sph, &[Down], Psi(-1.0)),
        (Sph, &[Ctrl, Up], Radius(-1.0)),
        (Sph, &[Z, Up], Radius(-1.0)),
        (Sph, &[Ctrl, Down], Radius(1.0)),
        (Sph, &[Z, Down], Radius(1.0)),
        (Ypr, &[Left], Yaw(1.0)),
        (Ypr, &[Right], Yaw(-1.0)),
        (Ypr, &[Up], Pitch(1.0)),
        (Ypr, &[Down], Pitch(-1.0)),
        (Ypr, &[Ctrl, Left], Roll(1.0)),
        (Ypr, &[Z, Right], Roll(-1.0)),
        (Ypr, &[Ctrl, Up], Forward(1.0)),
        (Ypr, &[Z, Down], Forward(-1.0)),
        (Ypr, &[Shift, Left], Strafe(-1.0)),
        (Ypr, &[S, Right], Strafe(1.0)),
        (Ypr, &[Shift, Up], Rise(1.0)),
        (Ypr, &[S, Down], Rise(-1.0)),
        (Sph, &[Alt, Left], LightTheta(1.0)),
        (Ypr, &[X, Right], LightTheta(-1.0)),
        (Sph, &[Alt, Up], LightPsi(1.0)),
        (Sph, &[X, Down], LightPsi(-1.0)),
        (Sph, &[Alt, Ctrl, Up], LightRadius(-1.0)),
        (Ypr, &[X, Z, Down], LightRadius(1.0)),
    ];
    for &(active, keys, expected) in rows {
        let (mut c, mut light) = controls(active);
        let (before, before_light, ypr) = (c.clone(), light, c.rig.ypr);
        hold(&mut c, &mut light, keys, 0.25);
        assert_eq!(
            changes((&before, &before_light), (&c, &light), &ypr),
            vec![expected],
            "{active:?} {keys:?}"
        );
    }
}

#[test]
fn held_keys_move_at_a_rate_per_second_not_per_event() {
    let (mut a, mut la) = controls(Sph);
    hold(&mut a, &mut la, &[Left], 1.0);
    let (mut b, mut lb) = controls(Sph);
    b.handle(InputEvent::KeyDown(Left));
    for _ in 0..10 {
        // Key-repeat events change nothing by themselves.
        b.handle(InputEvent::KeyDown(Left));
        b.advance(0.1, &mut lb);
    }
    assert!((a.rig.spherical.theta - b.rig.spherical.theta).abs() < 1e-5);
    assert!((a.rig.spherical.theta - 0.3 - ANGLE_RATE).abs() < 1e-5);
}

fn drag(c: &mut Controls, modifiers: &[Key], dx: f32, dy: f32) {
    for &k in modifiers {
        c.handle(InputEvent::KeyDown(k));
    }
    c.handle(InputEvent::MouseMove { x: 100.0, y: 100.0 });
    c.handle(InputEvent::Button {
        button: MouseButton::Left,
        pressed: true,
    });
    c.handle(InputEvent::MouseMove {
        x: 100.0 + dx,
        y: 100.0 + dy,
    });
    c.handle(InputEvent::Button {
        button: MouseButton::Left,
        pressed: false,
    });
    for &k in modifiers {
        c.handle(InputEvent::KeyUp(k));
    }
}

#[test]
fn every_mouse_row() {
    type Row = (ActiveCamera, &'static [Key], (f32, f32), &'static [Change]);
    let rows: &[Row] = &[
        // Grab the world: dragging right turns the scene right, so the camera goes left.
        (Sph, &[], (20.0, 0.0), &[Theta(-1.0)]),
        (Sph, &[], (0.0, 20.0), &[Psi(1.0)]),
        (Sph, &[Ctrl], (0.0, 20.0), &[Radius(1.0)]),
        (Sph, &[Ctrl], (0.0, -20.0), &[Radius(-1.0)]),
        (Ypr, &[], (20.0, 0.0), &[Yaw(1.0)]),
        (Ypr, &[], (0.0, 20.0), &[Pitch(1.0)]),
        (Ypr, &[Ctrl], (0.0, -20.0), &[Forward(1.0)]),
        (Ypr, &[Ctrl], (0.0, 20.0), &[Forward(-1.0)]),
        (Ypr, &[Shift], (20.0, 0.0), &[Strafe(-1.0)]),
        (Ypr, &[Shift], (0.0, 20.0), &[Rise(1.0)]),
        (Ypr, &[Shift, Ctrl], (20.0, 0.0), &[Roll(1.0)]),
    ];
    for &(active, modifiers, (dx, dy), expected) in rows {
        let (mut c, light) = controls(active);
        let (before, before_light, ypr) = (c.clone(), light, c.rig.ypr);
        drag(&mut c, modifiers, dx, dy);
        assert_eq!(
            changes((&before, &before_light), (&c, &light), &ypr),
            expected.to_vec(),
            "{active:?} {modifiers:?} {dx},{dy}"
        );
    }
}

#[test]
fn moving_without_the_button_does_nothing() {
    let (mut c, _) = controls(Sph);
    let before = c.rig;
    c.handle(InputEvent::MouseMove { x: 1.0, y: 1.0 });
    c.handle(InputEvent::MouseMove { x: 90.0, y: 40.0 });
    assert_eq!(c.rig, before);
}

#[test]
fn wheel_rows() {
    let (mut c, _) = controls(Sph);
    c.handle(InputEvent::Wheel { dy: 1.0 });
    assert!(
        c.rig.spherical.radius < 10.0,
        "wheel away from the user moves in"
    );
    let (mut c, _) = controls(Ypr);
    let ypr = c.rig.ypr;
    c.handle(InputEvent::Wheel { dy: 1.0 });
    assert!((c.rig.ypr.position - ypr.position).dot(ypr.forward()) > 0.0);
    c.handle(InputEvent::Wheel { dy: -3.0 });
    assert!((c.rig.ypr.position - ypr.position).dot(ypr.forward()) < 0.0);
}

#[test]
fn toggles_and_commands() {
    let (mut c, _) = controls(Sph);
    let press = |c: &mut Controls, k: Key| {
        let r = c.handle(InputEvent::KeyDown(k));
        c.handle(InputEvent::KeyUp(k));
        r
    };
    assert_eq!(press(&mut c, Escape), Some(AppCommand::Quit));
    assert_eq!(press(&mut c, F12), Some(AppCommand::Screenshot));
    assert_eq!(press(&mut c, F4), Some(AppCommand::FpsCap(false)));
    assert_eq!(press(&mut c, F4), Some(AppCommand::FpsCap(true)));
    assert_eq!(press(&mut c, C), None);
    assert_eq!(c.rig.active, Ypr);
    let view = c.view;
    press(&mut c, O);
    press(&mut c, L);
    press(&mut c, K);
    assert_eq!(
        (c.view.outline, c.view.axes, c.view.light_markers),
        (!view.outline, !view.axes, !view.light_markers)
    );
    press(&mut c, F2);
    assert_eq!(c.view.polygon_mode, PolygonMode::Line);
    press(&mut c, F3);
    assert_eq!(c.view.polygon_mode, PolygonMode::Point);
    press(&mut c, F1);
    assert_eq!(c.view.polygon_mode, PolygonMode::Fill);
}

#[test]
fn a_held_toggle_key_toggles_once() {
    let (mut c, _) = controls(Sph);
    for _ in 0..5 {
        c.handle(InputEvent::KeyDown(L));
    }
    assert!(!c.view.axes);
}

#[test]
fn spherical_limits_hold_under_input() {
    let (mut c, mut light) = controls(Sph);
    hold(&mut c, &mut light, &[Up], 100.0);
    assert!(c.rig.spherical.psi < std::f32::consts::FRAC_PI_2);
    hold(&mut c, &mut light, &[Ctrl, Up], 100.0);
    assert!(c.rig.spherical.radius > 0.0);
    hold(&mut c, &mut light, &[Alt, Ctrl, Up], 100.0);
    assert!(light.radius > 0.0);
}

/// Whatever the events, both cameras and the light stay finite and in range.
#[test]
fn extreme_input_leaves_every_camera_finite() {
    for active in [ActiveCamera::Spherical, ActiveCamera::YawPitchRoll] {
        let (mut c, mut light) = controls(active);
        for _ in 0..3 {
            c.handle(InputEvent::Wheel { dy: -3e38 });
        }
        c.handle(InputEvent::MouseMove { x: 3e38, y: 3e38 });
        c.handle(InputEvent::Button {
            button: MouseButton::Left,
            pressed: true,
        });
        c.handle(InputEvent::MouseMove { x: -3e38, y: -3e38 });
        c.handle(InputEvent::MouseMove {
            x: f32::NAN,
            y: f32::INFINITY,
        });
        for modifiers in [
            &[][..],
            &[Key::Ctrl],
            &[Key::Shift],
            &[Key::Shift, Key::Ctrl],
        ] {
            for &k in modifiers {
                c.handle(InputEvent::KeyDown(k));
            }
            c.handle(InputEvent::MouseMove { x: 3e38, y: -3e38 });
            c.handle(InputEvent::Wheel { dy: 3e38 });
            hold(&mut c, &mut light, &[Key::Left, Key::Up], 1e30);
            for &k in modifiers {
                c.handle(InputEvent::KeyUp(k));
            }
        }
        hold(
            &mut c,
            &mut light,
            &[Key::Alt, Key::Ctrl, Key::Up],
            f32::MAX,
        );
        let finite = |m: glam::Mat4| m.is_finite();
        assert!(finite(c.rig.view()), "{active:?}: {:?}", c.rig);
        assert!(
            c.rig.eye().is_finite() && light.eye().is_finite(),
            "{active:?}"
        );
        assert!(c.rig.spherical.radius <= crate::logic::camera::MAX_RADIUS);
    }
}
