//! storm's render mode: the clouds as a volumetric medium lit by the sun and the
//! bolts inside them (`look` holds how), its bakes made when the world says they are
//! out of date (`bake`), uploaded and marched by `render::volume_pass`, with the
//! bolts' glow kept for the march to lay by depth. The mode owns what its recording
//! keeps between frames: the bake running on its thread, the bakes waiting to be
//! uploaded and what the kept glow shows.

use std::hash::{DefaultHasher, Hash, Hasher};

use crate::logic::input::InputEvent;
use crate::render::Frame;
use crate::render::spark_glow::GlowTo;
use crate::render::volume_pass::{Brightness, KeptGlow};
use crate::shell::InputContext;
use crate::shell::stdout::note;

use super::bake;
use super::gpu::StormGpu;
use super::modes::{ModeCommand, StormMode};
use super::pointer::Pointer;
use super::world::{Rebaked, World};

/// The render mode's state between frames.
#[derive(Default)]
pub struct RenderMode {
    /// The bake on a thread of its own (in a window).
    baking: Option<bake::Baking>,
    /// New bakes wait to be uploaded.
    uploads: Rebaked,
    /// What the kept glow shows, and at what scale.
    glow_shown: Option<(GlowKey, u32)>,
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

impl RenderMode {
    /// Whether a bake is running.
    pub fn working(&self) -> bool {
        self.baking.is_some()
    }

    /// Makes the bakes that are out of date: here, or in a window on a thread of
    /// their own (the frames go on with the last bake until it lands).
    fn bake(&mut self, world: &mut World, gpu: &StormGpu) {
        if let Some(baking) = self.baking.take() {
            match baking.finished() {
                Ok(outputs) => self.install(world, outputs),
                Err(running) => {
                    self.baking = Some(running);
                    return;
                }
            }
        }
        let Some(inputs) = world.take_bake() else {
            return;
        };
        if gpu.interactive {
            self.baking = Some(bake::Baking::start(inputs, gpu.field.clone()));
        } else {
            let mut field = gpu.field.lock().unwrap_or_else(|p| p.into_inner());
            let outputs = bake::run(inputs, &mut *field);
            drop(field);
            self.install(world, outputs);
        }
    }

    fn install(&mut self, world: &mut World, outputs: anyhow::Result<bake::Outputs>) {
        let outputs = match outputs {
            Ok(outputs) => outputs,
            Err(e) => {
                note(format_args!(
                    "storm: the render mode's bake failed ({e:#}); the last one is kept"
                ));
                return;
            }
        };
        let done = world.install_bake(outputs);
        self.uploads.medium |= done.medium;
        self.uploads.lighting |= done.lighting;
    }

    /// The bolts' glow, kept for the march. In a window, a view that changes keeps
    /// it at a quarter of the resolution (as the clouds' preview); once the view is
    /// still, the glow is made whole once and then kept as it is. Whether there is
    /// one.
    fn record_glow(
        &mut self,
        world: &World,
        gpu: &mut StormGpu,
        frame: &mut Frame<'_>,
    ) -> anyhow::Result<bool> {
        let bolts = world.glow_bolts();
        if bolts.is_empty() {
            return Ok(false);
        }
        let key = GlowKey {
            view_proj: frame.camera.view_proj().to_cols_array(),
            extent: (frame.extent().width, frame.extent().height),
            generation: world.generation,
            view: frame.view,
        };
        let scale = match self.glow_shown {
            _ if !gpu.interactive => 1,
            Some((shown, 1)) if shown == key => return Ok(true),
            Some((shown, _)) if shown == key => 1,
            _ => crate::render::refine::BLOCK,
        };
        self.glow_shown = Some((key, scale));
        let drawn = gpu.glow(frame, bolts, GlowTo::Kept(scale))?;
        if !drawn {
            self.glow_shown = None;
        }
        Ok(drawn)
    }

    /// The glow of a flash's leader while it grows, at the kept glow's scale: drawn
    /// every frame (it grows every frame), laid in place of the whole bolts' glow.
    fn record_leader(
        &self,
        world: &World,
        gpu: &mut StormGpu,
        frame: &mut Frame<'_>,
    ) -> anyhow::Result<Option<gpu::ImageHandle>> {
        let bolts = world.leader_bolts();
        if bolts.is_empty() {
            return Ok(None);
        }
        let scale = self.glow_shown.map_or(1, |(_, scale)| scale);
        gpu.leader_glow(frame, bolts, scale)
    }
}

impl StormMode for RenderMode {
    fn input(
        &mut self,
        _world: &World,
        _event: &InputEvent,
        _pointer: &Pointer,
        _context: &InputContext,
    ) -> Option<ModeCommand> {
        None
    }

    fn click(&mut self) -> Option<ModeCommand> {
        None
    }

    fn ui(&mut self, world: &World, ui: &mut egui::Ui) -> Option<ModeCommand> {
        super::look::ui(world, ui).map(ModeCommand::Render)
    }

    fn record(
        &mut self,
        world: &mut World,
        gpu: &mut StormGpu,
        frame: &mut Frame<'_>,
    ) -> anyhow::Result<()> {
        let glowed = self.record_glow(world, gpu, frame)?;
        self.bake(world, gpu);
        let uploads = std::mem::take(&mut self.uploads);
        if uploads.medium {
            gpu.volume.upload(world.baked())?;
        }
        if uploads.lighting {
            gpu.volume.upload_lighting(world.lighting())?;
        }
        let glow = match glowed.then(|| gpu.kept_glow()).flatten() {
            Some(depth) => Some(KeptGlow {
                depth,
                shown: self.record_leader(world, gpu, frame)?.unwrap_or(depth),
            }),
            None => None,
        };
        // What the march reads beyond the view: the raster frame and the glow.
        let mut shown = DefaultHasher::new();
        (world.generation, frame.view, glow.is_some()).hash(&mut shown);
        // A leader lights the clouds not at all (see `World::set_flash`).
        let flash = world.flash();
        let brightness = Brightness {
            exposure: world.look.exposure,
            light: if flash.grown < 1.0 {
                0.0
            } else {
                flash.brightness
            },
            glow: flash.brightness,
        };
        gpu.volume
            .record(frame, &world.look.volume, brightness, glow, shown.finish())
    }
}
