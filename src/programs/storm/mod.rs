//! storm: the seed's metaball clouds and, in the modes to come, lightning among
//! them. Clouds load from JSON files (or a default cumulus), grow by `--grow K`
//! rounds, and are drawn by the raster pass with the seed's normal-based shading:
//! light from straight above, a dim one from below and one from a diagonal. The
//! editor (`editor`) re-meshes only the chunks an edit touches and the mesh is
//! replaced at once.
//!
//! What every mode shares is the `World` (the scene and its one camera, the clouds,
//! the bolts); each mode (`ModeState`) has its own input, panel and record. Built so
//! far: the cloud mode (`cloud_mode`, keys in docs/CONTROLS.md). The spline editor and
//! the volumetric render are the next modes.

mod cloud_mode;
mod editor;
mod job;
mod world;

use std::path::{Path, PathBuf};

use anyhow::Context;
use clouds::{Cloud, CloudMesh, FieldFunction, GrowthParams, Metaball};
use glam::{Vec2, Vec3};

pub use cloud_mode::{CloudMode, Command, THRESHOLD_STEP};
pub use editor::{Editor, RESIZE_STEP, Selection};
pub use job::{Job, MAX_QUEUED, Pending};
pub use world::{World, numbered};

use crate::logic::camera::SphericalCamera;
use crate::logic::input::{InputEvent, Key, MouseButton};
use crate::logic::light::{Lights, PointLight};
use crate::logic::scene::Scene;
use crate::render::{Frame, GpuSetup, RasterPass};
use crate::shell::stdout::note;
use crate::shell::{InputContext, Program, Stage};

/// The most growth rounds `--grow` takes (each may add thousands of balls).
pub const MAX_ROUNDS: u32 = 12;
/// Growth: the share of triangles that grow a ball, and the size of the new balls.
pub const GROWTH: GrowthParams = GrowthParams {
    share: 0.015,
    factor: 0.5,
};

/// What storm starts in. The spline editor and the volumetric render come next.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Mode {
    /// Metaball clouds: load, grow, edit, save
    Cloud,
}

#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct StormFlags {
    /// What storm shows (only the cloud mode is built so far)
    #[arg(long, value_enum, default_value_t = Mode::Cloud)]
    pub mode: Mode,
    /// A cloud file (JSON); repeatable [default: a built-in cumulus]
    #[arg(long = "cloud", value_name = "FILE")]
    pub clouds: Vec<PathBuf>,
    /// Growth rounds before the first frame
    #[arg(long, value_name = "K", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_ROUNDS)))]
    pub grow: u32,
    /// Write the clouds' mesh, after growth, as OBJ with normals
    #[arg(long, value_name = "FILE")]
    pub export_obj: Option<PathBuf>,
    /// Write the clouds, after growth, as JSON (cloud k from 2 as FILE-k); F5 in the
    /// window saves there too and F9 loads [default for F5 and F9: storm-cloud.json]
    #[arg(long, value_name = "FILE")]
    pub save: Option<PathBuf>,
    /// A bolt among the clouds (the JSON of `bolt`), drawn as lines; repeatable
    #[arg(long = "bolt", value_name = "FILE")]
    pub bolts: Vec<PathBuf>,
    /// Write the clouds (after growth) and the bolts as one glTF 2.0 scene with named
    /// nodes: FILE.glb binary, FILE.gltf JSON
    #[arg(long, value_name = "FILE")]
    pub export_gltf: Option<PathBuf>,
    #[command(flatten)]
    pub gltf: crate::programs::gltf::GltfFlags,
}

/// The built-in cumulus: a flat base of large balls and a few on top.
pub fn default_cloud(seed: u64) -> Cloud {
    let mut cloud = Cloud::new(FieldFunction::Wyvill);
    cloud.seed = seed;
    cloud.grid = 72;
    for (x, y, z, r) in [
        (-1.6, 0.0, 0.0, 1.0),
        (-0.4, 0.1, 0.3, 1.25),
        (0.9, 0.0, -0.2, 1.1),
        (2.0, -0.1, 0.2, 0.85),
        (-0.8, 0.9, 0.0, 0.9),
        (0.5, 1.1, 0.1, 1.0),
        (0.0, 0.3, -0.9, 0.9),
    ] {
        cloud.balls.push(Metaball {
            center: Vec3::new(x, y, z),
            radius: r,
        });
    }
    cloud
}

/// The sphere the start camera frames: about the box of the clouds' balls (their
/// visible extent, centre plus and minus radius), at least a unit in radius. Bolts are
/// left out: they hang among and below the clouds, and a view that moved with every
/// `--bolt` would make frames with and without them incomparable.
fn framed_sphere(clouds: &[Cloud]) -> (Vec3, f32) {
    let (lo, hi) = clouds
        .iter()
        .flat_map(|c| &c.balls)
        .flat_map(|b| {
            [
                b.center - Vec3::splat(b.radius),
                b.center + Vec3::splat(b.radius),
            ]
        })
        .fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(p), hi.max(p)),
        );
    if !lo.is_finite() || !hi.is_finite() {
        return (Vec3::ZERO, 1.0);
    }
    ((lo + hi) * 0.5, (0.5 * (hi - lo).length()).max(1.0))
}

/// The files storm writes once it is built (after `--grow`).
#[derive(Clone, Debug, Default, PartialEq)]
struct StormOutputs {
    obj: Option<PathBuf>,
    save: Option<PathBuf>,
    gltf: Option<(PathBuf, export::BoltStyle)>,
}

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
    /// Follows the cursor and the left button: true when `event` ends a click. The
    /// events go on to the camera controls either way (a drag turns the camera).
    fn track(&mut self, event: &InputEvent) -> bool {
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

/// What a mode made of a command: an edit done (or refused), or long work started.
pub enum Action {
    Edited(anyhow::Result<()>),
    Start(Job),
}

/// What an event asks of a mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModeCommand {
    Cloud(Command),
}

/// The mode storm is in, with its own state: what it does with input, the panel it
/// shows and what it records.
#[derive(Clone, Copy, Debug)]
pub enum ModeState {
    Cloud(CloudMode),
}

impl ModeState {
    fn new(mode: Mode) -> Self {
        match mode {
            Mode::Cloud => Self::Cloud(CloudMode),
        }
    }

    /// Which `Mode` this is.
    pub fn mode(&self) -> Mode {
        match self {
            Self::Cloud(_) => Mode::Cloud,
        }
    }

    /// What `event` asks of the mode: `None` for events it leaves to the camera.
    fn command(
        &self,
        world: &World,
        event: &InputEvent,
        context: &InputContext,
    ) -> Option<ModeCommand> {
        match self {
            Self::Cloud(mode) => mode.command(world, event, context).map(ModeCommand::Cloud),
        }
    }

    /// The command of a click (`Pointer::track`).
    fn click(&self) -> ModeCommand {
        match self {
            Self::Cloud(_) => ModeCommand::Cloud(Command::Place),
        }
    }

    fn apply(
        &mut self,
        command: ModeCommand,
        world: &mut World,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Action {
        match (self, command) {
            (Self::Cloud(mode), ModeCommand::Cloud(c)) => mode.apply(c, world, pointer, context),
        }
    }

    fn ui(&self, world: &World, ui: &mut egui::Ui) {
        match self {
            Self::Cloud(mode) => mode.ui(world, ui),
        }
    }

    fn record(
        &mut self,
        world: &World,
        pass: &mut RasterPass,
        frame: &mut Frame<'_>,
    ) -> anyhow::Result<()> {
        match self {
            Self::Cloud(_) => Ok(pass.record(frame, &world.scene)?),
        }
    }
}

/// A command waiting for a job, with the cursor and camera of its event.
type Queued = (ModeCommand, Pointer, InputContext);

pub struct Storm {
    world: World,
    mode: ModeState,
    pointer: Pointer,
    /// Long work on a copy of the editor (`job`), and the commands given since.
    pending: Pending<Queued>,
    /// The last refusal said, not said again until an edit is made.
    refused: Option<String>,
    /// Written once the program is built: `--export-obj`, `--save`, `--export-gltf`.
    outputs: StormOutputs,
}

impl Storm {
    /// The clouds as they are now.
    pub fn clouds(&self) -> impl Iterator<Item = &Cloud> {
        self.world.editor.clouds()
    }

    /// The mode storm is in.
    pub fn mode(&self) -> Mode {
        self.mode.mode()
    }

    /// Every cloud's mesh in one.
    pub fn mesh(&self) -> CloudMesh {
        self.world.mesh()
    }

    /// `World::save`.
    pub fn save(&self, path: &Path) -> anyhow::Result<Vec<PathBuf>> {
        self.world.save(path)
    }

    /// The long work running, if any: what it does and the share done.
    pub fn job(&self) -> Option<(&str, f32)> {
        self.pending.job().map(|j| (j.label(), j.fraction()))
    }

    /// Applies the waiting commands in order, until one starts a job.
    fn run_queue(&mut self) {
        while let Some((command, pointer, context)) = self.pending.next_command() {
            let action = self
                .mode
                .apply(command, &mut self.world, &pointer, &context);
            self.act(action);
        }
    }

    /// Says `text` on stderr unless it was the last thing refused.
    fn refuse(&mut self, text: String) {
        if self.refused.as_ref() != Some(&text) {
            note(format_args!("storm: {text}"));
            self.refused = Some(text);
        }
    }

    fn act(&mut self, action: Action) {
        match action {
            Action::Edited(Ok(())) => {
                self.refused = None;
                self.world.refresh();
            }
            Action::Edited(Err(e)) => {
                self.refuse(format!("the edit was not made: {e:#}"));
                self.world.refresh();
            }
            Action::Start(job) => self.pending.start(job),
        }
    }

    /// Installs a finished job's editor, or says why there is none.
    fn land(&mut self, outcome: job::Outcome) {
        match outcome {
            Ok((editor, said)) => {
                self.world.install(editor);
                self.refused = None;
                if let Some(said) = said {
                    note(said);
                }
            }
            Err(e) => self.refuse(format!("the edit was not made: {e:#}")),
        }
    }

    /// The bolts given with `--bolt`.
    pub fn bolts(&self) -> &[lightning::Bolt] {
        self.world.bolts()
    }

    /// `World::to_gltf`.
    pub fn to_gltf(&self, style: &export::BoltStyle) -> anyhow::Result<export::Export> {
        self.world.to_gltf(style)
    }
}

impl Program for Storm {
    type Flags = StormFlags;
    type Gpu = RasterPass;
    const NAME: &'static str = "storm";
    const ABOUT: &'static str = "Metaball clouds grown by repeated marching cubes (cloud mode)";

    fn new(flags: StormFlags, seed: u64) -> anyhow::Result<Self> {
        let clouds: Vec<Cloud> = if flags.clouds.is_empty() {
            vec![default_cloud(seed)]
        } else {
            flags
                .clouds
                .iter()
                .map(|p| world::load_cloud(p))
                .collect::<anyhow::Result<_>>()?
        };
        let bolts = flags
            .bolts
            .iter()
            .map(|p| crate::programs::raytrace::load_bolt(p))
            .collect::<anyhow::Result<Vec<_>>>()?;
        if let Some(path) = &flags.export_gltf {
            crate::programs::gltf::format_of(path)?;
        }
        let style = flags
            .gltf
            .style(raytrace::CHANNEL_COLOR, raytrace::GLOW_COLOR);
        if flags.export_gltf.is_some() {
            export::check_bolts(&bolts, &style)?;
        }
        let mut scene = Scene::new(SphericalCamera::new(0.3, 0.25, 10.0));
        scene.clear_color = Vec3::new(0.32, 0.48, 0.72);
        scene.lights = Lights {
            fixed: [
                PointLight {
                    position: Vec3::new(0.0, 60.0, 0.0),
                    color: Vec3::splat(0.75),
                },
                PointLight {
                    position: Vec3::new(0.0, -60.0, 0.0),
                    color: Vec3::new(0.12, 0.14, 0.22),
                },
            ],
            movable_color: Vec3::splat(0.45),
            movable: SphericalCamera::new(0.8, 0.6, 60.0),
        };
        let (centre, radius) = framed_sphere(&clouds);
        scene.camera = SphericalCamera::framing(
            0.3,
            0.25,
            centre,
            radius,
            crate::logic::camera::Projection::default().vertical_fov,
        );
        let (mut editor, _) = Job::spawn("meshing the clouds", move |p| {
            Ok((Editor::with_progress(&clouds, seed, p)?, None))
        })
        .wait()?;
        for round in 1..=flags.grow {
            let copy = editor.clone();
            let label = format!("growth round {round} of {}", flags.grow);
            match Job::spawn(label, move |p| Ok((copy.grown(GROWTH, p)?, None))).wait() {
                Ok((grown, _)) => editor = grown,
                Err(e) if crate::shell::run::is_interrupted(&e) => return Err(e),
                Err(e) => {
                    note(format_args!(
                        "storm: growth round {round} of {} was not run: {e:#}; the clouds after \
                         round {} are kept",
                        flags.grow,
                        round - 1
                    ));
                    break;
                }
            }
        }
        let save_path = flags
            .save
            .clone()
            .unwrap_or_else(|| PathBuf::from("storm-cloud.json"));
        let world = World::new(scene, editor, bolts, save_path);
        for (k, cloud) in world.editor.clouds().enumerate() {
            if !cloud.balls.is_empty() && !world.has_surface(k) {
                note(format_args!(
                    "storm: cloud {k} has no surface at grid {}: its balls are smaller than \
                     the grid's cells (raise \"grid\" in the cloud file)",
                    cloud.grid
                ));
            }
        }
        Ok(Self {
            world,
            mode: ModeState::new(flags.mode),
            pointer: Pointer::default(),
            pending: Pending::default(),
            refused: None,
            outputs: StormOutputs {
                obj: flags.export_obj.clone(),
                save: flags.save.clone(),
                gltf: flags.export_gltf.clone().map(|path| (path, style)),
            },
        })
    }

    fn write_outputs(&self) -> anyhow::Result<()> {
        if let Some(path) = &self.outputs.obj {
            let obj = self.mesh().to_obj();
            crate::shell::files::write_bytes(path, obj.as_bytes())
                .with_context(|| format!("exporting {}", path.display()))?;
        }
        if let Some(path) = &self.outputs.save {
            self.save(path)?;
        }
        if let Some((path, style)) = &self.outputs.gltf {
            crate::programs::gltf::write(path, self.to_gltf(style)?)?;
        }
        Ok(())
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.world.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<RasterPass> {
        Ok(RasterPass::new(setup, &self.world.scene)?)
    }

    fn input(&mut self, event: &InputEvent, context: &InputContext) -> bool {
        if *event == InputEvent::KeyDown(Key::Escape)
            && let Some((label, dropped)) = self.pending.cancel()
        {
            note(format_args!(
                "storm: {label} was cancelled, and the {dropped} edits after it; the clouds \
                 are as they were"
            ));
            return true;
        }
        // A click's release goes on to the camera controls too (it ends their drag).
        let (command, used) = if self.pointer.track(event) {
            (Some(self.mode.click()), false)
        } else {
            let command = self.mode.command(&self.world, event, context);
            (command, command.is_some())
        };
        let Some(command) = command else {
            return false;
        };
        if self.pending.push((command, self.pointer, *context)) {
            self.run_queue();
        } else {
            let label = self.pending.job().map_or("", Job::label).to_string();
            self.refuse(format!(
                "the edit was not made: {MAX_QUEUED} edits are waiting for {label}; Escape \
                 cancels them"
            ));
        }
        used
    }

    fn settle(&mut self) {
        while let Some(outcome) = self.pending.wait() {
            self.land(outcome);
            self.run_queue();
        }
    }

    fn update(&mut self, _time: f64) {
        if let Some(outcome) = self.pending.poll() {
            self.land(outcome);
            self.run_queue();
        }
    }

    fn ui(&mut self, ctx: &egui::Context) {
        egui::Area::new(egui::Id::new("storm"))
            .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(8.0, -8.0))
            .movable(false)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    self.mode.ui(&self.world, ui);
                    if let Some((label, done)) = self.job() {
                        ui.add(
                            egui::ProgressBar::new(done)
                                .show_percentage()
                                .text(format!("{label}: Escape cancels")),
                        );
                    }
                });
            });
    }

    fn record(&mut self, pass: &mut RasterPass, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        self.mode.record(&self.world, pass, frame)
    }
}
