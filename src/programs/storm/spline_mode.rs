//! storm's spline mode: a 3-D B-spline editor for lightning among the clouds. A click
//! adds a control point on a plane facing the camera through the selected point
//! (PageUp and PageDown move that plane), a right click selects the nearest point
//! under the cursor, a left drag on the selected point moves it in the view plane and
//! Shift + drag along the view axis; Delete removes it, + and - change the order, `.`
//! and `,` the resolution, N starts a spline, Tab selects the next, R draws a new seed;
//! S proposes a strike from the selected cloud to the target (T picks it: the ground
//! or another cloud); U undoes, in either mode. Every spline's bolt is regenerated on
//! every edit and drawn with the live glow.

use clouds::Cloud;
use glam::{Vec2, Vec3};
use lightning::SplineModel;

use super::editor::Editor;
use super::job::Job;
use super::panel;
use super::splines::{PICK_ANGLE, Splines, angle, on_plane};
use super::strike::{self, GROUND_Y, Target};
use super::world::World;
use super::{Action, Pointer};
use crate::logic::input::{InputEvent, Key, MouseButton};
use crate::shell::InputContext;
use lightning::spline_document::{SplineColors, SplineDocument};

/// How far a pixel of vertical Shift + drag moves a point along the view axis, as a
/// share of its distance from the eye.
const DEPTH_PER_PIXEL: f32 = 0.004;

/// What an event asks of the spline mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Command {
    /// Add a point under the cursor (a click).
    Add,
    /// Select the point under the cursor.
    Pick,
    /// A left press on the selected point: a drag of it begins.
    Grab,
    /// The cursor moved while a point is held: in the view plane, or with `depth`
    /// (Shift) along the view axis.
    Drag {
        depth: bool,
    },
    /// The held point is let go.
    Release,
    Delete,
    Order(i32),
    Resolution(i32),
    New,
    Next,
    Reseed,
    Strike,
    /// A strike grown by DBM (long work: a job).
    Grow,
    /// The next strike target: the ground, then each other cloud.
    Target,
    /// Move the placement plane away (+1) or nearer (-1).
    Depth(i32),
    /// The panel's numbers for the selected spline.
    Set {
        order: usize,
        resolution: usize,
        seed: u64,
        params: SplineModel,
    },
    /// The panel's channel and glow colours for the selected spline's bolt.
    Colors {
        channel: Vec3,
        glow: Vec3,
    },
    /// Taken from the camera controls, and nothing done: the release of the right
    /// button that picked.
    Nothing,
}

/// A drag of the selected point: the splines as they were when it began (one undo
/// step for the whole drag) and the cursor at the last move.
#[derive(Clone, Debug)]
struct Held {
    before: Splines,
    last: Vec2,
    moved: bool,
}

#[derive(Clone, Debug, Default)]
pub struct SplineMode {
    /// Whether a press on the selected point was read (the events after it drag it).
    holding: bool,
    held: Option<Held>,
    /// The strike target: `None` the ground, else a cloud.
    target: Option<usize>,
    /// Strikes and new splines so far (each seeds the next).
    drawn: u64,
}

impl SplineMode {
    /// The mode with the strike target given (`--strike cloud` sets cloud 1).
    pub fn new(target: Option<usize>) -> Self {
        Self {
            target,
            ..Self::default()
        }
    }

    /// The strike target: `None` for the ground.
    pub fn target(&self) -> Option<usize> {
        self.target
    }

    /// What a key or button asks for; `None` for events it leaves to the camera.
    pub fn command(
        &mut self,
        world: &World,
        event: &InputEvent,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Option<Command> {
        let shift = context.modifiers.shift;
        let command = match *event {
            InputEvent::Button {
                button: MouseButton::Left,
                pressed: true,
            } if self.on_selected_point(world, pointer, context) => {
                self.holding = true;
                Command::Grab
            }
            InputEvent::MouseMove { .. } if self.holding => Command::Drag { depth: shift },
            InputEvent::Button {
                button: MouseButton::Left,
                pressed: false,
            } if self.holding => {
                self.holding = false;
                Command::Release
            }
            InputEvent::KeyDown(Key::Delete) => Command::Delete,
            InputEvent::KeyDown(Key::Plus) => Command::Order(1),
            InputEvent::KeyDown(Key::Minus) => Command::Order(-1),
            InputEvent::KeyDown(Key::Period) => Command::Resolution(1),
            InputEvent::KeyDown(Key::Comma) => Command::Resolution(-1),
            InputEvent::KeyDown(Key::N) => Command::New,
            InputEvent::KeyDown(Key::Tab) => Command::Next,
            InputEvent::KeyDown(Key::R) => Command::Reseed,
            InputEvent::KeyDown(Key::S) => Command::Strike,
            InputEvent::KeyDown(Key::D) => Command::Grow,
            InputEvent::KeyDown(Key::T) => Command::Target,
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

    /// The command of a click: a release that ends a hold, or a point added.
    pub fn click(&mut self) -> Command {
        if std::mem::take(&mut self.holding) {
            Command::Release
        } else {
            Command::Add
        }
    }

    /// Whether the cursor is on the selected control point.
    fn on_selected_point(&self, world: &World, pointer: &Pointer, context: &InputContext) -> bool {
        let (origin, direction, _) = pointer.ray(context);
        world
            .editor
            .splines()
            .point_position()
            .is_some_and(|p| angle(direction, p - origin) < PICK_ANGLE)
    }

    /// Carries `command` out on `world`.
    pub fn apply(
        &mut self,
        command: Command,
        world: &mut World,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Action {
        let (eye, direction, forward) = pointer.ray(context);
        let centre = world.centre();
        let editor = &mut world.editor;
        let result = match command {
            Command::Add => editor
                .edit_splines(|s| s.add_point(eye, direction, forward, centre))
                .map(drop),
            Command::Pick => {
                editor.splines_mut().pick(eye, direction);
                Ok(())
            }
            Command::Grab => {
                self.held = Some(Held {
                    before: editor.splines().clone(),
                    last: pointer.cursor,
                    moved: false,
                });
                Ok(())
            }
            Command::Drag { depth } => self.drag(editor, pointer, context, depth),
            Command::Release => {
                if let Some(held) = self.held.take().filter(|h| h.moved) {
                    editor.record_splines(held.before);
                }
                Ok(())
            }
            Command::Delete => editor.edit_splines(Splines::delete_point),
            Command::Order(step) => editor.edit_splines(|s| s.step_order(step)),
            Command::Resolution(step) => editor.edit_splines(|s| s.step_resolution(step)),
            Command::New | Command::Reseed | Command::Strike | Command::Grow => {
                return self.draw(command, editor, (eye, direction, forward), centre);
            }
            Command::Next => {
                editor.splines_mut().next();
                Ok(())
            }
            Command::Target => {
                let clouds = editor.clouds().count();
                let from = editor.selected_cloud();
                self.target = next_target(self.target, from, clouds);
                Ok(())
            }
            Command::Depth(steps) => {
                let reach = (centre - eye).dot(forward) + 2.0 * world_size(editor);
                editor
                    .splines_mut()
                    .move_depth(eye, forward, centre, steps, reach);
                Ok(())
            }
            Command::Set {
                order,
                resolution,
                seed,
                params,
            } => editor.edit_splines(|s| {
                s.set_order(order)?;
                s.set_resolution(resolution)?;
                s.set_model(seed, params)
            }),
            Command::Colors { channel, glow } => editor
                .splines_mut()
                .set_colors(SplineColors { channel, glow }),
            Command::Nothing => Ok(()),
        };
        Action::Edited(result)
    }

    /// The commands that draw a seed: a new spline, a new seed for the selected one,
    /// a strike proposed or grown by DBM (a job).
    fn draw(
        &mut self,
        command: Command,
        editor: &mut Editor,
        (eye, direction, forward): (Vec3, Vec3, Vec3),
        centre: Vec3,
    ) -> Action {
        self.drawn += 1;
        let seed = self.seed(editor);
        let from = editor.selected_cloud();
        let target = self.target.filter(|&t| t != from);
        let result = match command {
            Command::New => {
                let depth = editor.splines().placement_depth(eye, forward, centre);
                let top = on_plane(eye, direction, forward, depth);
                editor.edit_splines(|s| s.start(top, seed)).map(drop)
            }
            Command::Reseed => editor.edit_splines(|s| {
                let params = s
                    .selected()
                    .map(|d| d.document().params)
                    .unwrap_or_default();
                s.set_model(seed, params)
            }),
            Command::Strike => {
                propose(editor, from, target, seed).and_then(|d| editor.edit_splines(|s| s.push(d)))
            }
            Command::Grow => {
                let e = editor.clone();
                return Action::Start(Job::spawn("growing a strike (DBM)", move |_| {
                    let document = grow(&e, from, target, seed)?;
                    let mut e = e;
                    e.edit_splines(|s| s.push_strike(document))?;
                    Ok((e, None))
                }));
            }
            _ => Ok(()),
        };
        Action::Edited(result)
    }

    /// The selected point moved with the cursor: where the ray now meets the view
    /// plane through it, or (`depth`) along the view axis by the vertical motion (up
    /// moves it away).
    fn drag(
        &mut self,
        editor: &mut Editor,
        pointer: &Pointer,
        context: &InputContext,
        depth: bool,
    ) -> anyhow::Result<()> {
        let Some(held) = self.held.as_mut() else {
            return Ok(());
        };
        let Some(at) = editor.splines().point_position() else {
            return Ok(());
        };
        let (eye, direction, forward) = pointer.ray(context);
        let distance = (at - eye).dot(forward);
        let to = if depth {
            let dy = pointer.cursor.y - held.last.y;
            at - forward * (dy * DEPTH_PER_PIXEL * distance.abs().max(0.1))
        } else {
            on_plane(eye, direction, forward, distance.max(0.1))
        };
        held.last = pointer.cursor;
        editor.splines_mut().move_point(to)?;
        held.moved = true;
        Ok(())
    }

    fn seed(&self, editor: &Editor) -> u64 {
        editor.seed().wrapping_add(self.drawn)
    }

    /// The panel: the splines, the selected one's numbers (editable), the strike
    /// target and the keys. Returns the command of a changed number.
    pub fn ui(&self, world: &World, ui: &mut egui::Ui) -> Option<Command> {
        let editor = &world.editor;
        let splines = editor.splines();
        ui.strong("spline mode");
        let target = match self.target {
            Some(t) if t != editor.selected_cloud() => format!("cloud {t}"),
            _ => "the ground".into(),
        };
        ui.label(format!(
            "{} splines, {} grown strikes · strike from cloud {} to {target} (S a spline, D \
             grown by DBM, T changes the target)",
            splines.len(),
            splines.strikes().count(),
            editor.selected_cloud()
        ));
        let mut changed = None;
        if let Some(spline) = splines.selected() {
            let d = spline.document();
            ui.label(format!(
                "spline {} of {}: {} points, bolt of {} segments{}",
                splines.selected_index().unwrap_or(0) + 1,
                splines.len(),
                d.control.len(),
                spline.bolt().segments.len(),
                splines
                    .point()
                    .map_or(String::new(), |r| format!(", point {} selected", r.point))
            ));
            egui::CollapsingHeader::new("numbers")
                .default_open(false)
                .show(ui, |ui| {
                    changed = numbers(ui, d);
                    changed = colors(ui, spline.colors()).or(changed);
                });
        }
        ui.small(
            "click add · right-click select · drag move · Shift+drag depth · PageUp/PageDown \
             plane · Del\n+/- order · ,/. resolution · N new · Tab next · R seed · S strike · \
             D DBM strike · T target · U undo · M mode · F5 save · F6 VDB · F9 load",
        );
        changed
    }
}

/// The selected spline's numbers, two to a row; the command of a change.
fn numbers(ui: &mut egui::Ui, d: &SplineDocument) -> Option<Command> {
    let (mut order, mut resolution, mut seed, mut p) = (d.order, d.resolution, d.seed, d.params);
    let rows = vec![
        vec![
            ("order", egui::DragValue::new(&mut order).range(2..=8)),
            (
                "resolution",
                egui::DragValue::new(&mut resolution).range(2..=20_000),
            ),
        ],
        vec![
            ("seed", egui::DragValue::new(&mut seed)),
            (
                "segment length",
                egui::DragValue::new(&mut p.segment_length)
                    .range(0.005..=2.0)
                    .speed(0.002),
            ),
        ],
        vec![
            (
                "angle mean",
                egui::DragValue::new(&mut p.mean_angle)
                    .range(0.0..=180.0)
                    .speed(0.2),
            ),
            (
                "angle spread",
                egui::DragValue::new(&mut p.angle_sd)
                    .range(0.0..=90.0)
                    .speed(0.05),
            ),
        ],
        vec![
            (
                "branch probability",
                egui::DragValue::new(&mut p.branch_prob)
                    .range(0.0..=1.0)
                    .speed(0.005),
            ),
            (
                "height share",
                egui::DragValue::new(&mut p.low_share)
                    .range(0.0..=1.0)
                    .speed(0.01),
            ),
        ],
    ];
    let edited = egui::Grid::new("spline numbers")
        .show(ui, |ui| panel::rows(ui, rows))
        .inner;
    edited.then_some(Command::Set {
        order,
        resolution,
        seed,
        params: p,
    })
}

/// The channel and glow colour buttons; the command of a change.
fn colors(ui: &mut egui::Ui, now: SplineColors) -> Option<Command> {
    let (mut channel, mut glow) = (now.channel.to_array(), now.glow.to_array());
    let recolored = ui
        .horizontal(|ui| {
            ui.label("channel");
            let a = ui.color_edit_button_rgb(&mut channel).changed();
            ui.label("glow");
            a | ui.color_edit_button_rgb(&mut glow).changed()
        })
        .inner;
    recolored.then(|| Command::Colors {
        channel: channel.into(),
        glow: glow.into(),
    })
}

/// Checks the clouds a strike starts in and ends on (`None`: the ground).
fn check_ends(clouds: &[&Cloud], from: usize, target: Option<usize>) -> anyhow::Result<()> {
    anyhow::ensure!(
        from < clouds.len(),
        "there is no cloud {from} to strike from"
    );
    if let Some(t) = target {
        anyhow::ensure!(t < clouds.len(), "there is no cloud {t} to strike");
    }
    Ok(())
}

/// The strike's spline from cloud `from` to cloud `target` (the ground when `None`).
pub fn propose(
    editor: &Editor,
    from: usize,
    target: Option<usize>,
    seed: u64,
) -> anyhow::Result<lightning::SplineDocument> {
    let clouds: Vec<&Cloud> = editor.clouds().collect();
    check_ends(&clouds, from, target)?;
    let to = target.map_or(Target::Ground, |t| Target::Cloud(clouds[t]));
    strike::propose(clouds[from], to, seed)
        .map_err(|e| e.context(format!("no strike from cloud {from}")))
}

/// The strike from cloud `from` to cloud `target` (the ground when `None`) grown by
/// DBM, around every other cloud.
pub fn grow(
    editor: &Editor,
    from: usize,
    target: Option<usize>,
    seed: u64,
) -> anyhow::Result<lightning::document::BoltDocument> {
    let clouds: Vec<&Cloud> = editor.clouds().collect();
    check_ends(&clouds, from, target)?;
    let to = target.map_or(Target::Ground, |t| Target::Cloud(clouds[t]));
    let obstacles: Vec<&Cloud> = (0..clouds.len())
        .filter(|&k| k != from && Some(k) != target)
        .map(|k| clouds[k])
        .collect();
    strike::grow(clouds[from], to, &obstacles, seed)
        .map_err(|e| e.context(format!("no strike grown from cloud {from}")))
}

/// The target after `now`: the ground, then each cloud but `from`, in order.
fn next_target(now: Option<usize>, from: usize, clouds: usize) -> Option<usize> {
    let start = now.map_or(0, |t| t + 1);
    (start..clouds).find(|&t| t != from)
}

/// The size of the clouds' box, for how far the placement plane may go.
fn world_size(editor: &Editor) -> f32 {
    editor
        .clouds()
        .map(|c| {
            let (lo, hi) = c.bounds();
            (hi - lo).length()
        })
        .fold(1.0, f32::max)
        .max((GROUND_Y).abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::logic::camera::{CameraRig, CameraView, SphericalCamera};
    use crate::logic::scene::Scene;
    use crate::shell::program::Modifiers;

    const SIZE: (u32, u32) = (640, 360);

    /// A world of the default cumulus and one spline with its top point selected, seen
    /// by the default camera.
    fn world() -> (World, InputContext) {
        let camera = SphericalCamera::new(0.3, 0.25, 10.0);
        let mut editor = Editor::new(&[super::super::default_cloud(0)], 1).unwrap();
        editor
            .splines_mut()
            .start(Vec3::new(-3.0, 1.0, 0.0), 2)
            .unwrap();
        let world = World::new(
            Scene::new(camera),
            editor,
            Vec::new(),
            "unused.json".into(),
            super::super::Mode::Spline,
        );
        let context = InputContext {
            camera: CameraView::of(&CameraRig::new(camera), SIZE.0, SIZE.1),
            width: SIZE.0,
            height: SIZE.1,
            modifiers: Modifiers::default(),
        };
        (world, context)
    }

    /// Where `p` is on the output, in pixels.
    fn pixel(context: &InputContext, p: Vec3) -> Vec2 {
        let ndc = context.camera.view_proj().project_point3(p);
        Vec2::new(
            (ndc.x + 1.0) * 0.5 * SIZE.0 as f32,
            (ndc.y + 1.0) * 0.5 * SIZE.1 as f32,
        )
    }

    /// Reads `event` as the mode would and carries its command out.
    fn send(
        mode: &mut SplineMode,
        world: &mut World,
        pointer: &mut Pointer,
        context: &InputContext,
        event: InputEvent,
    ) -> Option<Command> {
        if let InputEvent::MouseMove { x, y } = event {
            pointer.cursor = Vec2::new(x, y);
        }
        let command = mode.command(world, &event, pointer, context)?;
        let Action::Edited(result) = mode.apply(command, world, pointer, context) else {
            panic!("{command:?} started a job");
        };
        result.unwrap();
        Some(command)
    }

    #[test]
    fn a_drag_on_the_selected_point_moves_it_in_the_view_plane_and_with_shift_in_depth() {
        let (mut world, mut context) = world();
        let mut mode = SplineMode::default();
        let mut pointer = Pointer::default();
        let forward = context.camera.forward();
        let depth = |w: &World| {
            (w.editor.splines().point_position().unwrap() - context.camera.eye).dot(forward)
        };
        let start = world.editor.splines().point_position().unwrap();
        let at = pixel(&context, start);
        let (before, steps) = (depth(&world), world.editor.undo_len());
        let press = InputEvent::Button {
            button: MouseButton::Left,
            pressed: true,
        };
        let release = InputEvent::Button {
            button: MouseButton::Left,
            pressed: false,
        };
        let moved = |x: f32, y: f32| InputEvent::MouseMove { x, y };

        // Away from the point a press is the camera's.
        pointer.cursor = at + Vec2::new(100.0, 0.0);
        assert_eq!(mode.command(&world, &press, &pointer, &context), None);
        pointer.cursor = at;
        assert_eq!(
            send(&mut mode, &mut world, &mut pointer, &context, press),
            Some(Command::Grab)
        );
        let dragged = send(
            &mut mode,
            &mut world,
            &mut pointer,
            &context,
            moved(at.x + 40.0, at.y),
        );
        assert_eq!(dragged, Some(Command::Drag { depth: false }));
        let now = world.editor.splines().point_position().unwrap();
        assert!((depth(&world) - before).abs() < 1e-3, "in the view plane");
        assert!(
            pixel(&context, now).abs_diff_eq(at + Vec2::new(40.0, 0.0), 0.05),
            "under the cursor"
        );

        context.modifiers.shift = true;
        let deeper = send(
            &mut mode,
            &mut world,
            &mut pointer,
            &context,
            moved(at.x + 40.0, at.y - 50.0),
        );
        assert_eq!(deeper, Some(Command::Drag { depth: true }));
        let expected = before * (1.0 + 50.0 * DEPTH_PER_PIXEL);
        assert!(
            (depth(&world) - expected).abs() < 1e-3,
            "{} against {expected}",
            depth(&world)
        );
        assert_eq!(
            send(&mut mode, &mut world, &mut pointer, &context, release),
            Some(Command::Release)
        );
        assert_eq!(
            world.editor.undo_len(),
            steps + 1,
            "the whole drag is one edit"
        );
        let (undone, _) = world
            .editor
            .clone()
            .undone(&clouds::Progress::new())
            .unwrap();
        assert_eq!(
            undone.splines().point_position(),
            Some(start),
            "undo puts it back"
        );
    }

    #[test]
    fn the_target_cycles_through_the_ground_and_the_other_clouds() {
        assert_eq!(next_target(None, 0, 3), Some(1));
        assert_eq!(next_target(Some(1), 0, 3), Some(2));
        assert_eq!(next_target(Some(2), 0, 3), None);
        assert_eq!(next_target(None, 0, 1), None, "one cloud: the ground only");
        assert_eq!(next_target(None, 1, 3), Some(0));
        assert_eq!(next_target(Some(0), 1, 3), Some(2));
    }
}
