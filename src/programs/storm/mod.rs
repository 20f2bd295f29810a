//! storm: the seed's metaball clouds and lightning among them. Clouds load from JSON
//! files (or a default cumulus), grow by `--grow K` rounds, and are drawn by the
//! raster pass with the seed's normal-based shading: light from straight above, a dim
//! one from below and one from a diagonal. The editor (`editor`) re-meshes only the
//! chunks an edit touches and the mesh is replaced at once. Bolts follow 3-D
//! B-splines (`splines`), placed among the clouds as strikes (`strike`), drawn with
//! the live glow and lighting the scene. The whole storm is one file (`document`,
//! which reads and writes it).
//!
//! The layout, by what each part does:
//! - `flags`: the command line; `setup`: the world built from it (`StormSetup`);
//! - `world`: what every mode shares (the scene and its one camera, the editor and
//!   its undo history, the bolts, the state of the render mode's bakes);
//! - `modes`: the `StormMode` trait (input, panel, recording) and the commands; the
//!   modes are `cloud_mode`, `spline_mode` and `render_mode` (the clouds as a
//!   volumetric medium lit by the sun and the bolts, its look in `look`, its bakes
//!   in `bake`, its strikes animated by `flash`), keys in docs/CONTROLS.md; M goes
//!   round them;
//! - `pointer`: the cursor and clicks; `job`: long work off the frame thread;
//! - `gpu`: the passes, built once for the device.

mod bake;
mod cloud_mode;
pub mod document;
mod editor;
mod flags;
pub mod flash;
mod gpu;
mod job;
mod look;
mod modes;
mod panel;
mod pointer;
mod render_mode;
mod setup;
mod spline_lines;
mod spline_mode;
pub mod splines;
pub mod strike;
mod vdb_export;
mod world;

use std::path::Path;

use anyhow::Context;
use clouds::{Cloud, CloudMesh};

pub use cloud_mode::{CloudMode, Command, THRESHOLD_STEP};
pub use editor::{Editor, RESIZE_STEP, Selection};
pub use flags::{GROWTH, MAX_ROUNDS, Mode, StormFlags, StrikeTo};
pub use gpu::StormGpu;
pub use job::{Job, MAX_QUEUED, Pending};
pub use look::{RenderFlags, RenderLook};
pub use modes::{Action, ModeCommand, Shared, StormMode};
pub use pointer::Pointer;
pub use setup::{StormSetup, default_cloud};
pub use spline_mode::SplineMode;
pub use world::World;

use document::CameraDocument;
use modes::Modes;
use setup::StormOutputs;
use splines::Splines;
use vdb_export::VdbExport;

use crate::logic::input::{InputEvent, Key};
use crate::render::{Frame, GpuSetup};
use crate::shell::stdout::note;
use crate::shell::{InputContext, Program, Stage};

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
    /// `--animate`: the flash and its frames.
    flash: Option<(flash::Flash, u32)>,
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
        document::save(&self.world.document(Some(self.start_camera)), path)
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
        let setup = StormSetup::new(&flags, seed)?;
        Ok(Self {
            world: setup.world,
            modes: Modes::new(flags.mode, setup.spline_mode),
            pointer: Pointer::default(),
            pending: Pending::default(),
            refused: None,
            outputs: setup.outputs,
            start_camera: setup.start_camera,
            last_context: None,
            flash: flags
                .animate
                .map(|frames| (flash::Flash::new(seed), frames)),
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
            document::export_bolts(self.world.editor.splines(), dir)?;
        }
        if let Some(path) = &self.outputs.vdb {
            VdbExport::of(&self.world, self.world.vdb_light).write(path)?;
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

    /// The axes are off when storm starts in the render mode (L shows them): they
    /// would be drawn through the clouds.
    fn stage(&self) -> Stage {
        let mut stage = Stage::of(&self.world.scene);
        stage.view.axes = self.world.shows != Mode::Render;
        stage
    }

    fn build(&self, setup: &GpuSetup<'_>) -> anyhow::Result<StormGpu> {
        StormGpu::new(setup, &self.world)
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
            (self.modes.shown().click(), false)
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
        self.modes.render.working() || self.world.bake_due()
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
                        let changed = self.modes.shown().ui(&self.world, ui);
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
        self.modes.shown().record(&mut self.world, gpu, frame)
    }
}
