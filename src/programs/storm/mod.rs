//! storm: the seed's metaball clouds and lightning among them. Clouds load from JSON
//! files (or a default cumulus), grow by `--grow K` rounds, and are drawn by the
//! raster pass with the seed's normal-based shading: light from straight above, a dim
//! one from below and one from a diagonal. The editor (`editor`) re-meshes only the
//! chunks an edit touches and the mesh is replaced at once. Bolts follow 3-D
//! B-splines (`splines`), placed among the clouds as strikes (`strike`), drawn with
//! the live glow and lighting the scene. The whole storm is one file (`document`).
//!
//! What every mode shares is the `World` (the scene and its one camera, the editor
//! and its undo history, the bolts); each mode has its own input and panel (`Modes`):
//! the cloud mode (`cloud_mode`), the spline mode (`spline_mode`) and the render mode
//! (`render_mode`: the clouds as a volumetric medium lit by the sun and the bolts,
//! baked by `bake`, its strikes animated by `flash`), keys in docs/CONTROLS.md; M goes
//! round them.

mod bake;
mod cloud_mode;
pub mod document;
mod editor;
pub mod flash;
mod job;
mod render_mode;
mod spline_lines;
mod spline_mode;
pub mod splines;
pub mod strike;
mod world;

use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use anyhow::Context;
use clouds::{Cloud, CloudMesh, FieldFunction, GrowthParams, Metaball};
use glam::{Vec2, Vec3};

pub use cloud_mode::{CloudMode, Command, THRESHOLD_STEP};
pub use editor::{Editor, RESIZE_STEP, Selection};
pub use job::{Job, MAX_QUEUED, Pending};
pub use render_mode::RenderLook;
pub use spline_mode::SplineMode;
pub use world::World;

use document::CameraDocument;
use splines::Splines;
use strike::StrikeModel;

use crate::logic::camera::SphericalCamera;
use crate::logic::input::{InputEvent, Key, MouseButton};
use crate::logic::light::{Lights, PointLight};
use crate::logic::scene::Scene;
use crate::render::field_bake::FieldBake;
use crate::render::spark_glow::{GlowTo, Glowed, SparkGlow};
use crate::render::volume_pass::VolumePass;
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

/// What storm shows; M cycles them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Mode {
    /// Metaball clouds: load, grow, edit, save
    Cloud,
    /// 3-D B-splines and their bolts among the clouds: edit, strike, save
    Spline,
    /// Volumetric clouds lit by the sun, the sky and the bolts inside them
    Render,
}

impl Mode {
    /// The mode M switches to.
    fn next(self) -> Self {
        match self {
            Self::Cloud => Self::Spline,
            Self::Spline => Self::Render,
            Self::Render => Self::Cloud,
        }
    }
}

/// What `--strike` strikes from the first cloud.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum StrikeTo {
    /// The ground below it
    Ground,
    /// The second cloud (cloud-to-cloud lightning)
    Cloud,
}

#[derive(clap::Args, Clone, Debug, PartialEq)]
pub struct StormFlags {
    /// What storm shows (M switches in the window)
    #[arg(long, value_enum, default_value_t = Mode::Cloud)]
    pub mode: Mode,
    /// A storm file (JSON: clouds, splines, bolts, camera), as F5 saves it
    #[arg(long, value_name = "FILE", conflicts_with = "clouds")]
    pub storm: Option<PathBuf>,
    /// A cloud file (JSON); repeatable [default: a built-in cumulus]
    #[arg(long = "cloud", value_name = "FILE")]
    pub clouds: Vec<PathBuf>,
    /// A spline file (JSON: order, resolution, control, seed, params); repeatable
    #[arg(long = "spline", value_name = "FILE")]
    pub splines: Vec<PathBuf>,
    /// Propose a strike from the first cloud, after growth: to the ground, or to the
    /// second cloud
    #[arg(long, value_enum, value_name = "TO")]
    pub strike: Option<StrikeTo>,
    /// How `--strike` makes the strike: a spline to edit, or grown by the dielectric
    /// breakdown model around the other clouds
    #[arg(long, value_enum, value_name = "MODEL", default_value_t = StrikeModel::Spline)]
    pub strike_model: StrikeModel,
    /// Growth rounds before the first frame
    #[arg(long, value_name = "K", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=i64::from(MAX_ROUNDS)))]
    pub grow: u32,
    /// Write the clouds' mesh, after growth, as OBJ with normals
    #[arg(long, value_name = "FILE")]
    pub export_obj: Option<PathBuf>,
    /// Write the storm file (clouds, splines, bolts, camera), after growth and the
    /// strike; F5 in the window saves there too and F9 loads [default for F5 and F9:
    /// storm.json]
    #[arg(long, value_name = "FILE")]
    pub save: Option<PathBuf>,
    /// Write each spline's bolt into DIR as bolt-K.json (the `bolt` program's format)
    #[arg(long, value_name = "DIR")]
    pub export_bolts: Option<PathBuf>,
    /// A bolt among the clouds (the JSON of `bolt`), drawn as lines; repeatable
    #[arg(long = "bolt", value_name = "FILE")]
    pub bolts: Vec<PathBuf>,
    /// Write the clouds (after growth) and the bolts as one glTF 2.0 scene with named
    /// nodes: FILE.glb binary, FILE.gltf JSON
    #[arg(long, value_name = "FILE")]
    pub export_gltf: Option<PathBuf>,
    #[command(flatten)]
    pub gltf: crate::programs::gltf::GltfFlags,
    #[command(flatten)]
    pub look: render_mode::RenderFlags,
    /// The strikes' flash in N frames (headless: N frames over 0.6 s; in a window it
    /// comes again every 2 s): the leader growing through the cloud, then two to four
    /// return strokes (seeded)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(2..=10000))]
    pub animate: Option<u32>,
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
/// visible extent, centre plus and minus radius) and of `points` (the splines'
/// control points), at least a unit in radius. `--bolt` bolts are left out: a view
/// that moved with every `--bolt` would make frames with and without them
/// incomparable.
fn framed_sphere<'a>(clouds: impl Iterator<Item = &'a Cloud>, points: &[Vec3]) -> (Vec3, f32) {
    let (lo, hi) = clouds
        .flat_map(|c| &c.balls)
        .flat_map(|b| {
            [
                b.center - Vec3::splat(b.radius),
                b.center + Vec3::splat(b.radius),
            ]
        })
        .chain(points.iter().copied())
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
    bolts: Option<PathBuf>,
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

/// Every mode's commands: undo (one history for clouds and splines), save and load
/// the storm file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shared {
    Undo,
    Save,
    Load,
}

/// What an event asks of a mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModeCommand {
    Cloud(Command),
    Spline(spline_mode::Command),
    /// The render mode's panel: a new look.
    Render(render_mode::RenderLook),
    Shared(Shared),
}

/// The mode storm shows and every mode's own state: what each does with input and
/// the panel it shows. A command is applied by the mode that read it, even when it
/// waited for a job across a switch.
#[derive(Clone, Debug)]
pub struct Modes {
    shows: Mode,
    cloud: CloudMode,
    spline: SplineMode,
}

impl Modes {
    /// What `event` asks of the mode shown: `None` for events it leaves to the camera.
    fn command(
        &mut self,
        world: &World,
        event: &InputEvent,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Option<ModeCommand> {
        let shared = match event {
            InputEvent::KeyDown(Key::U) => Some(Shared::Undo),
            InputEvent::KeyDown(Key::F5) => Some(Shared::Save),
            InputEvent::KeyDown(Key::F9) => Some(Shared::Load),
            _ => None,
        };
        if let Some(shared) = shared {
            return Some(ModeCommand::Shared(shared));
        }
        match self.shows {
            Mode::Cloud => self
                .cloud
                .command(world, event, context)
                .map(ModeCommand::Cloud),
            Mode::Spline => self
                .spline
                .command(world, event, pointer, context)
                .map(ModeCommand::Spline),
            Mode::Render => None,
        }
    }

    /// The command of a click (`Pointer::track`).
    fn click(&mut self) -> Option<ModeCommand> {
        match self.shows {
            Mode::Cloud => Some(ModeCommand::Cloud(Command::Place)),
            Mode::Spline => Some(ModeCommand::Spline(self.spline.click())),
            Mode::Render => None,
        }
    }

    fn apply(
        &mut self,
        command: ModeCommand,
        world: &mut World,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Action {
        match command {
            ModeCommand::Cloud(c) => self.cloud.apply(c, world, pointer, context),
            ModeCommand::Spline(c) => self.spline.apply(c, world, pointer, context),
            ModeCommand::Render(look) => {
                world.set_look(look);
                Action::Edited(Ok(()))
            }
            ModeCommand::Shared(c) => shared(c, world, context),
        }
    }

    fn ui(&self, world: &World, ui: &mut egui::Ui) -> Option<ModeCommand> {
        match self.shows {
            Mode::Cloud => {
                self.cloud.ui(world, ui);
                None
            }
            Mode::Spline => self.spline.ui(world, ui).map(ModeCommand::Spline),
            Mode::Render => render_mode::ui(world, ui).map(ModeCommand::Render),
        }
    }
}

/// Carries out a command every mode has.
fn shared(command: Shared, world: &mut World, context: &InputContext) -> Action {
    match command {
        Shared::Undo => {
            let e = world.editor.clone();
            Action::Start(Job::spawn("undoing", move |p| Ok((e.undone(p)?.0, None))))
        }
        Shared::Save => {
            let path = world.save_path.clone();
            let camera = world.camera_of(&context.camera);
            Action::Edited(
                world
                    .save(&path, Some(camera))
                    .map(|()| note(format_args!("storm: saved {}", path.display()))),
            )
        }
        Shared::Load => {
            let path = world.save_path.clone();
            let e = world.editor.clone();
            Action::Start(Job::spawn(
                format!("loading {}", path.display()),
                move |p| {
                    let storm = world::load_storm(&path)?;
                    let said = format!(
                        "storm: loaded {} clouds and {} splines from {} (the view stays)",
                        storm.clouds.len(),
                        storm.splines.len(),
                        path.display()
                    );
                    let splines = Splines::new(storm.splines, storm.strikes)?;
                    Ok((e.replaced(&storm.clouds, splines, p)?, Some(said)))
                },
            ))
        }
    }
}

/// A command waiting for a job, with the cursor and camera of its event.
type Queued = (ModeCommand, Pointer, InputContext);

pub struct Storm {
    world: World,
    modes: Modes,
    pointer: Pointer,
    /// Long work on a copy of the editor (`job`), and the commands given since.
    pending: Pending<Queued>,
    /// The last refusal said, not said again until an edit is made.
    refused: Option<String>,
    /// Written once the program is built: `--export-obj`, `--save`, `--export-bolts`,
    /// `--export-gltf`.
    outputs: StormOutputs,
    /// The start view as a storm file holds it: the file's own when it gave one (so
    /// that a load and a save write it back bit for bit), else the framing's.
    start_camera: CameraDocument,
    /// The camera and cursor of the last event, for the panel's commands.
    last_context: Option<InputContext>,
    /// Frames drawn without the glow because its lists did not fit (said once).
    glow_left_out: u64,
    /// New bakes wait to be uploaded (the render mode).
    uploads: world::Rebaked,
    /// What the render mode's kept glow shows, and at what scale.
    glow_shown: Option<(GlowKey, u32)>,
    /// `--animate`: the flash and its frames.
    flash: Option<(flash::Flash, u32)>,
    /// The render mode's bake on a thread of its own (in a window).
    baking: Option<bake::Baking>,
}

impl Storm {
    /// The clouds as they are now.
    pub fn clouds(&self) -> impl Iterator<Item = &Cloud> {
        self.world.editor.clouds()
    }

    /// The mode storm is in.
    pub fn mode(&self) -> Mode {
        self.modes.shows
    }

    /// The splines and their bolts.
    pub fn splines(&self) -> &Splines {
        self.world.editor.splines()
    }

    /// Every cloud's mesh in one.
    pub fn mesh(&self) -> CloudMesh {
        self.world.mesh()
    }

    /// Writes the storm file to `path`, with the start camera.
    pub fn save(&self, path: &Path) -> anyhow::Result<()> {
        self.world.save(path, Some(self.start_camera))
    }

    /// The long work running, if any: what it does and the share done.
    pub fn job(&self) -> Option<(&str, f32)> {
        self.pending.job().map(|j| (j.label(), j.fraction()))
    }

    /// Applies the waiting commands in order, until one starts a job.
    fn run_queue(&mut self) {
        while let Some((command, pointer, context)) = self.pending.next_command() {
            let action = self
                .modes
                .apply(command, &mut self.world, &pointer, &context);
            self.act(action);
        }
    }

    /// Applies `command` now, or after the running job; refused when too many wait.
    fn queue(&mut self, command: ModeCommand, context: InputContext) {
        self.last_context = Some(context);
        if self.pending.push((command, self.pointer, context)) {
            self.run_queue();
        } else {
            let label = self.pending.job().map_or("", Job::label).to_string();
            self.refuse(format!(
                "the edit was not made: {MAX_QUEUED} edits are waiting for {label}; Escape \
                 cancels them"
            ));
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
    type Gpu = StormGpu;
    const NAME: &'static str = "storm";
    const ABOUT: &'static str = "Metaball clouds grown by repeated marching cubes, and lightning \
                                 along 3-D B-splines among them";

    fn new(flags: StormFlags, seed: u64) -> anyhow::Result<Self> {
        let storm = flags.storm.as_deref().map(world::load_storm).transpose()?;
        let clouds: Vec<Cloud> = match &storm {
            Some(storm) => storm.clouds.clone(),
            None if flags.clouds.is_empty() => vec![default_cloud(seed)],
            None => flags
                .clouds
                .iter()
                .map(|p| world::load_cloud(p))
                .collect::<anyhow::Result<_>>()?,
        };
        let mut documents = storm.as_ref().map_or_else(Vec::new, |s| s.splines.clone());
        for path in &flags.splines {
            documents.push(world::load_spline(path)?);
        }
        let strikes = storm.as_ref().map_or_else(Vec::new, |s| s.strikes.clone());
        let splines = Splines::new(documents, strikes)?;
        if flags.strike == Some(StrikeTo::Cloud) && clouds.len() < 2 {
            anyhow::bail!(
                "--strike cloud strikes from the first cloud to the second: give two clouds \
                 (--cloud twice, or a storm file with two)"
            );
        }
        let bolts = flags
            .bolts
            .iter()
            .map(|p| crate::programs::raytrace::load_bolt(p))
            .collect::<anyhow::Result<Vec<_>>>()?;
        let segments: usize = bolts.iter().map(|b| b.segments.len()).sum();
        if segments > splines::MAX_SEGMENTS {
            anyhow::bail!(
                "the --bolt files hold {segments} segments; a storm holds at most {} (the \
                 glow and the clouds' light are made from them)",
                splines::MAX_SEGMENTS
            );
        }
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
        scene.clear_color = render_mode::DAY_SKY;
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
        // Framed as loaded (growth rounds leave the view as it was).
        let loaded = clouds.clone();
        let (mut editor, _) = Job::spawn("meshing the clouds", move |p| {
            Ok((Editor::with_progress(&clouds, splines, seed, p)?, None))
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
        let spline_mode = SplineMode::new((flags.strike == Some(StrikeTo::Cloud)).then_some(1));
        if let Some(to) = flags.strike {
            let target = (to == StrikeTo::Cloud).then_some(1);
            let refused = |e: anyhow::Error| e.context("--strike");
            match flags.strike_model {
                StrikeModel::Spline => {
                    let strike = spline_mode::propose(&editor, 0, target, seed).map_err(refused)?;
                    editor.splines_mut().push(strike)?;
                }
                StrikeModel::Dbm => {
                    let copy = editor.clone();
                    let job = Job::spawn("growing the strike (DBM)", move |_| {
                        let document = spline_mode::grow(&copy, 0, target, seed)?;
                        let mut grown = copy;
                        grown.splines_mut().push_strike(document)?;
                        Ok((grown, None))
                    });
                    editor = match job.wait() {
                        Ok((grown, _)) => grown,
                        Err(e) if crate::shell::run::is_interrupted(&e) => return Err(e),
                        Err(e) => return Err(refused(e)),
                    };
                }
            }
        }
        if flags.export_gltf.is_some() && !editor.splines().is_empty() {
            // With the splines' bolts too, once they are made: the glTF holds them all.
            let all: Vec<lightning::Bolt> =
                editor.splines().bolts().chain(&bolts).cloned().collect();
            export::check_bolts(&all, &style)?;
        }
        let points: Vec<Vec3> = editor
            .splines()
            .iter()
            .flat_map(|s| s.document().control.iter().copied())
            .collect();
        let (centre, radius) = framed_sphere(loaded.iter(), &points);
        let start_camera = match storm.as_ref().and_then(|s| s.camera) {
            Some(camera) => {
                scene.camera = camera.spherical();
                camera
            }
            None => {
                scene.camera = SphericalCamera::framing(
                    0.3,
                    0.25,
                    centre,
                    radius,
                    crate::logic::camera::Projection::default().vertical_fov,
                );
                CameraDocument {
                    eye: scene.camera.eye(),
                    target: scene.camera.target,
                }
            }
        };
        let save_path = flags
            .save
            .clone()
            .unwrap_or_else(|| PathBuf::from("storm.json"));
        let mut world = World::new(scene, editor, bolts, save_path, flags.mode);
        world.set_look(flags.look.look());
        world.check_volume()?;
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
            modes: Modes {
                shows: flags.mode,
                cloud: CloudMode,
                spline: spline_mode,
            },
            pointer: Pointer::default(),
            pending: Pending::default(),
            refused: None,
            start_camera,
            last_context: None,
            glow_left_out: 0,
            uploads: world::Rebaked::default(),
            glow_shown: None,
            flash: flags
                .animate
                .map(|frames| (flash::Flash::new(seed), frames)),
            baking: None,
            outputs: StormOutputs {
                obj: flags.export_obj.clone(),
                save: flags.save.clone(),
                bolts: flags.export_bolts.clone(),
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
        if let Some(dir) = &self.outputs.bolts {
            self.world.export_bolts(dir)?;
        }
        if let Some((path, style)) = &self.outputs.gltf {
            crate::programs::gltf::write(path, self.to_gltf(style)?)?;
        }
        Ok(())
    }

    fn animation(&self) -> Option<(u32, f64)> {
        let (_, frames) = self.flash.as_ref()?;
        Some((*frames, f64::from(frames - 1) / f64::from(flash::DURATION)))
    }

    fn stage(&self) -> Stage {
        Stage::of(&self.world.scene)
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<StormGpu> {
        render_mode::fits_device(
            self.world.look.voxels,
            setup.device.info().max_image_dimension_3d,
        )
        .map_err(crate::shell::run::BadParameters)?;
        Ok(StormGpu {
            raster: RasterPass::new(setup, &self.world.scene)?,
            glow: SparkGlow::new(setup)?,
            volume: VolumePass::new(setup)?,
            field: Arc::new(Mutex::new(FieldBake::new(setup.device)?)),
            interactive: setup.interactive,
        })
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
        if *event == InputEvent::KeyDown(Key::M) {
            self.modes.shows = self.modes.shows.next();
            self.world.shows = self.modes.shows;
            self.world.refresh();
            return true;
        }
        // A click's release goes on to the camera controls too (it ends their drag).
        let (command, used) = if self.pointer.track(event) {
            (self.modes.click(), false)
        } else {
            let command = self
                .modes
                .command(&self.world, event, &self.pointer, context);
            (command, command.is_some())
        };
        let Some(command) = command else {
            return false;
        };
        self.queue(command, *context);
        used
    }

    fn settle(&mut self) {
        while let Some(outcome) = self.pending.wait() {
            self.land(outcome);
            self.run_queue();
        }
    }

    fn working(&self) -> bool {
        self.baking.is_some() || self.world.bake_due()
    }

    fn update(&mut self, time: f64) {
        if let Some((flash, _)) = &self.flash {
            let t = (time % f64::from(flash::PERIOD)) as f32;
            self.world.set_flash(Some(flash.at(t)));
        }
        if let Some(outcome) = self.pending.poll() {
            self.land(outcome);
            self.run_queue();
        }
    }

    fn ui(&mut self, ctx: &egui::Context) {
        let changed = egui::Area::new(egui::Id::new("storm"))
            .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(8.0, -8.0))
            .movable(false)
            .show(ctx, |ui| {
                egui::Frame::popup(ui.style())
                    .show(ui, |ui| {
                        let changed = self.modes.ui(&self.world, ui);
                        if let Some((label, done)) = self.job() {
                            ui.add(
                                egui::ProgressBar::new(done)
                                    .show_percentage()
                                    .text(format!("{label}: Escape cancels")),
                            );
                        }
                        changed
                    })
                    .inner
            })
            .inner;
        if let (Some(command), Some(context)) = (changed, self.last_context) {
            self.queue(command, context);
        }
    }

    fn record(&mut self, gpu: &mut StormGpu, frame: &mut Frame<'_>) -> anyhow::Result<()> {
        gpu.raster.record(frame, &self.world.scene)?;
        let render = self.world.shows == Mode::Render;
        let glowed = self.record_glow(gpu, frame, render)?;
        if render {
            self.bake(gpu);
            let uploads = std::mem::take(&mut self.uploads);
            if uploads.medium {
                gpu.volume.upload(self.world.baked())?;
            }
            if uploads.lighting {
                gpu.volume.upload_lighting(self.world.lighting())?;
            }
            let glow = glowed.then(|| gpu.glow.kept()).flatten();
            // What the march reads beyond the view: the raster frame and the glow.
            let mut shown = DefaultHasher::new();
            (self.world.generation, frame.view, glow.is_some()).hash(&mut shown);
            gpu.volume.record(
                frame,
                &self.world.look.volume,
                self.world.look.exposure,
                self.world.bolt_brightness(),
                glow,
                shown.finish(),
            )?;
        }
        Ok(())
    }
}

impl Storm {
    /// Makes the render mode's bakes that are out of date: here, or in a window on a
    /// thread of their own (the frames go on with the last bake until it lands).
    fn bake(&mut self, gpu: &StormGpu) {
        if let Some(baking) = self.baking.take() {
            match baking.finished() {
                Ok(outputs) => self.install(outputs),
                Err(running) => {
                    self.baking = Some(running);
                    return;
                }
            }
        }
        let Some(inputs) = self.world.take_bake() else {
            return;
        };
        if gpu.interactive {
            self.baking = Some(bake::Baking::start(inputs, gpu.field.clone()));
        } else {
            let mut field = gpu.field.lock().unwrap_or_else(|p| p.into_inner());
            let outputs = bake::run(inputs, &mut *field);
            drop(field);
            self.install(outputs);
        }
    }

    fn install(&mut self, outputs: anyhow::Result<bake::Outputs>) {
        let outputs = match outputs {
            Ok(outputs) => outputs,
            Err(e) => {
                note(format_args!(
                    "storm: the render mode's bake failed ({e:#}); the last one is kept"
                ));
                return;
            }
        };
        let done = self.world.install_bake(outputs);
        self.uploads.medium |= done.medium;
        self.uploads.lighting |= done.lighting;
    }

    /// The bolts' glow: over the raster frame, or kept for the clouds' march to lay
    /// by depth when `kept` (the render mode). Whether it was drawn.
    fn record_glow(
        &mut self,
        gpu: &mut StormGpu,
        frame: &mut Frame<'_>,
        kept: bool,
    ) -> anyhow::Result<bool> {
        let bolts = self.world.glow_bolts();
        if bolts.is_empty() {
            return Ok(false);
        }
        let to = if kept {
            // In a window, a view that changes keeps the glow at a quarter of the
            // resolution (as the clouds' preview);
            // once it is still, the glow is made whole once and then kept as it is.
            let key = GlowKey {
                view_proj: frame.camera.view_proj().to_cols_array(),
                extent: (frame.extent().width, frame.extent().height),
                generation: self.world.generation,
                view: frame.view,
            };
            let scale = match self.glow_shown {
                _ if !gpu.interactive => 1,
                Some((shown, 1)) if shown == key => return Ok(true),
                Some((shown, _)) if shown == key => 1,
                _ => crate::render::refine::BLOCK,
            };
            self.glow_shown = Some((key, scale));
            GlowTo::Kept(scale)
        } else {
            self.glow_shown = None;
            GlowTo::Frame
        };
        if let Glowed::LeftOut(why) = gpu.glow.record(frame, bolts, to)? {
            self.glow_shown = None;
            self.glow_left_out += 1;
            if self.glow_left_out == 1 {
                note(format_args!(
                    "storm: the glow is left out of this frame, and of later ones like it: {why}"
                ));
            }
            return Ok(false);
        }
        Ok(true)
    }
}

/// storm's passes: the raster pass, the bolts' glow over it and the volumetric
/// clouds (render mode).
pub struct StormGpu {
    pub raster: RasterPass,
    pub glow: SparkGlow,
    pub volume: VolumePass,
    /// The clouds' densities, baked by a compute pass (on the bake's thread in a
    /// window).
    pub field: bake::SharedDensities,
    /// Frames are shown as they come (`GpuSetup::interactive`).
    pub interactive: bool,
}

/// What a kept glow was drawn for: the view, the frame's size, the bolts and raster
/// frame (`World::generation`) and the view options.
#[derive(Clone, Copy, Debug, PartialEq)]
struct GlowKey {
    view_proj: [f32; 16],
    extent: (u32, u32),
    generation: u64,
    view: crate::logic::scene::ViewOptions,
}
