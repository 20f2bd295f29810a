//! What storm's modes have in common: the `StormMode` trait each mode implements
//! (its input, its panel and what it records over the raster frame), the commands
//! they read (`ModeCommand`), the commands every mode has (`Shared`: undo, save,
//! load) and `Modes`, the mode shown and every mode's state.

use crate::logic::input::{InputEvent, Key};
use crate::render::Frame;
use crate::render::spark_glow::GlowTo;
use crate::shell::InputContext;
use crate::shell::stdout::note;

use super::cloud_mode::{self, CloudMode};
use super::flags::Mode;
use super::gpu::StormGpu;
use super::job::Job;
use super::look::RenderLook;
use super::pointer::Pointer;
use super::render_mode::RenderMode;
use super::spline_mode::{self, SplineMode};
use super::splines::Splines;
use super::world::World;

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
    /// F6: the medium as OpenVDB.
    ExportVdb,
}

/// What an event asks of a mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModeCommand {
    Cloud(cloud_mode::Command),
    Spline(spline_mode::Command),
    /// The render mode's panel: a new look.
    Render(RenderLook),
    Shared(Shared),
}

/// One of storm's modes: what it makes of input, the panel it shows and what it
/// records over the raster frame.
pub trait StormMode {
    /// What `event` asks of the mode: `None` for events it leaves to the camera.
    fn input(
        &mut self,
        world: &World,
        event: &InputEvent,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Option<ModeCommand>;

    /// The command of a click (`Pointer::track`).
    fn click(&mut self) -> Option<ModeCommand>;

    /// The mode's panel: the command it gave, if any.
    fn ui(&mut self, world: &World, ui: &mut egui::Ui) -> Option<ModeCommand>;

    /// Records what the mode draws after the raster pass: by default the bolts'
    /// glow over the frame.
    fn record(
        &mut self,
        world: &mut World,
        gpu: &mut StormGpu,
        frame: &mut Frame<'_>,
    ) -> anyhow::Result<()> {
        let bolts = world.glow_bolts();
        if !bolts.is_empty() {
            gpu.glow(frame, bolts, GlowTo::Frame)?;
        }
        Ok(())
    }
}

impl StormMode for CloudMode {
    fn input(
        &mut self,
        world: &World,
        event: &InputEvent,
        _pointer: &Pointer,
        context: &InputContext,
    ) -> Option<ModeCommand> {
        self.command(world, event, context).map(ModeCommand::Cloud)
    }

    fn click(&mut self) -> Option<ModeCommand> {
        Some(ModeCommand::Cloud(cloud_mode::Command::Place))
    }

    fn ui(&mut self, world: &World, ui: &mut egui::Ui) -> Option<ModeCommand> {
        CloudMode::ui(self, world, ui);
        None
    }
}

impl StormMode for SplineMode {
    fn input(
        &mut self,
        world: &World,
        event: &InputEvent,
        pointer: &Pointer,
        context: &InputContext,
    ) -> Option<ModeCommand> {
        self.command(world, event, pointer, context)
            .map(ModeCommand::Spline)
    }

    fn click(&mut self) -> Option<ModeCommand> {
        Some(ModeCommand::Spline(SplineMode::click(self)))
    }

    fn ui(&mut self, world: &World, ui: &mut egui::Ui) -> Option<ModeCommand> {
        SplineMode::ui(self, world, ui).map(ModeCommand::Spline)
    }
}

/// The mode storm shows and every mode's own state. A command is applied by the
/// mode that read it, even when it waited for a job across a switch.
pub struct Modes {
    pub shows: Mode,
    cloud: CloudMode,
    spline: SplineMode,
    pub render: RenderMode,
}

impl Modes {
    /// `shows` first, with the spline mode's state `spline`.
    pub fn new(shows: Mode, spline: SplineMode) -> Self {
        Self {
            shows,
            cloud: CloudMode,
            spline,
            render: RenderMode::default(),
        }
    }

    /// The mode shown.
    pub fn shown(&mut self) -> &mut dyn StormMode {
        match self.shows {
            Mode::Cloud => &mut self.cloud,
            Mode::Spline => &mut self.spline,
            Mode::Render => &mut self.render,
        }
    }

    /// What `event` asks: a command every mode has, or the shown mode's.
    pub fn command(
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
            InputEvent::KeyDown(Key::F6) => Some(Shared::ExportVdb),
            _ => None,
        };
        match shared {
            Some(shared) => Some(ModeCommand::Shared(shared)),
            None => self.shown().input(world, event, pointer, context),
        }
    }

    /// Carries out `command` in the mode that read it.
    pub fn apply(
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
                super::document::save(&world.document(Some(camera)), &path)
                    .map(|()| note(format_args!("storm: saved {}", path.display()))),
            )
        }
        Shared::ExportVdb => {
            let path = world.vdb_path.clone();
            let export = super::vdb_export::VdbExport::of(world, world.vdb_light);
            let e = world.editor.clone();
            Action::Start(Job::spawn(
                format!("exporting {}", path.display()),
                // An export edits nothing: its failure is said as such, not as an
                // edit refused, and the editor comes back as it was.
                move |_| {
                    let said = match export.write(&path) {
                        Ok(()) => format!("storm: exported {}", path.display()),
                        Err(error) => format!("storm: the export failed: {error:#}"),
                    };
                    Ok((e, Some(said)))
                },
            ))
        }
        Shared::Load => {
            let path = world.save_path.clone();
            let e = world.editor.clone();
            Action::Start(Job::spawn(
                format!("loading {}", path.display()),
                move |p| {
                    let storm = super::document::load_storm(&path)?;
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
